//! Readable when crowded or projected (issue 24 item 7): many read-outs on the distance plot
//! (the latest stands out, the others dim, `i` and `I`), distinct markers under NO_COLOR, and
//! large captions for a projector (`Z`).

use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::buffer::Buffer;
use ratatui::crossterm::event::{KeyCode, KeyEvent};
use ratatui::style::Modifier;

use qmep::session::Step;
use qmep::tui::theme::{ColorMode, Theme};
use qmep::tui::{Action, App, Context, Keymap, View};

use crate::common::tui::{app, key};

fn draw(app: &App, w: u16, h: u16) -> Buffer {
    let mut t = Terminal::new(TestBackend::new(w, h)).unwrap();
    t.draw(|f| f.render_widget(app, f.area())).unwrap();
    t.backend().buffer().clone()
}

fn text(b: &Buffer) -> String {
    qmep::tui::run::buffer_text(b)
}

fn mono(a: App) -> App {
    let theme = Theme {
        mode: ColorMode::Mono,
        ..*a.theme()
    };
    a.with_theme(theme)
}

/// Four read-outs of a trained 16² glass, as tour 07 takes them: T+, T−, then T′− and T′+.
fn four_readouts() -> App {
    let mut a = app(16, 6);
    for c in ['t', 'r', 'P', 'r', '2', 'r', 'P', 'r'] {
        key(&mut a, c);
    }
    assert_eq!(a.session().readouts().len(), 4);
    // A read-out brings its distance curves on screen.
    assert_eq!(a.look().view(), View::Distances);
    a
}

/// The (x, y) of the first cell whose symbol is `s` inside the rows `rows`.
fn find(b: &Buffer, s: &str, rows: std::ops::Range<u16>) -> Option<(u16, u16)> {
    rows.flat_map(|y| (0..b.area.width).map(move |x| (x, y)))
        .find(|&(x, y)| b[(x, y)].symbol() == s)
}

#[test]
fn the_readability_keys_map_to_their_actions() {
    let km = Keymap::default();
    let k = |c| km.lookup(Context::Main, KeyEvent::from(KeyCode::Char(c)));
    assert_eq!(k('i'), Some(Action::NextHighlight));
    assert_eq!(k('I'), Some(Action::ToggleSolo));
    assert_eq!(k('Z'), Some(Action::ToggleLargeCaption));
    km.check_duplicates().unwrap();
}

#[test]
fn the_latest_readout_stands_out_and_the_others_dim_with_their_own_markers() {
    let a = mono(four_readouts());
    let b = draw(&a, 120, 40);
    let s = text(&b);
    insta::assert_snapshot!("distances_four_mono", s);
    assert!(
        s.contains("distances to the start state (#1 T, #2 T, #3 T′, #4 T′)"),
        "{s}"
    );
    // The latest in full, bold; each earlier one a single entry with both its markers.
    for e in [
        "◆ d_st #4 T′+",
        "◇ d_m #4 T′+",
        "● ○ #1 T+",
        "■ □ #2 T−",
        "▲ △ #3 T′−",
    ] {
        assert!(s.contains(e), "{e}:\n{s}");
    }
    let title = s
        .lines()
        .position(|l| l.contains("distances to the start state"))
        .unwrap() as u16;
    let legend = title + 1..title + 3;
    let (x, y) = find(&b, "◆", legend.clone()).expect("the latest's marker in the legend");
    assert!(b[(x, y)].modifier.contains(Modifier::BOLD));
    let (x, y) = find(&b, "■", legend).expect("#2's marker in the legend");
    assert!(b[(x, y)].modifier.contains(Modifier::DIM));
    // The highlighted read-out is drawn on top: each one's d_st markers show on the plot once
    // `i` highlights it (here #1 and #3 lie under #4 where they coincide).
    let mut a = a;
    for m in ["◆", "▲", "■", "●"] {
        let s = text(&draw(&a, 120, 40));
        assert!(s.matches(m).count() >= 3, "{m} on the plot:\n{s}");
        a.update(Action::NextHighlight);
    }
}

#[test]
fn i_moves_the_highlight_back_then_to_none_and_capital_i_draws_it_alone() {
    let mut a = mono(four_readouts());
    a.update(Action::NextHighlight);
    assert_eq!(a.look().highlight(), Some(1));
    assert!(a.status().contains("#3 T′− stands out"), "{}", a.status());
    let s = text(&draw(&a, 120, 40));
    assert!(
        s.contains("▲ d_st #3 T′−") && s.contains("◆ ◇ #4 T′+"),
        "{s}"
    );
    a.update(Action::ToggleSolo);
    let s = text(&draw(&a, 120, 40));
    let panel = &s[s
        .find("distances to the start state")
        .expect("the distances")..];
    assert!(
        panel.starts_with("distances to the start state (#3 T′) vs ε_R"),
        "{s}"
    );
    assert!(
        !panel.contains("#4") && !panel.contains('◆') && !panel.contains('●'),
        "{s}"
    );
    assert!(panel.matches('▲').count() >= 2, "{s}");
    // On to #2, #1, then none: every read-out is drawn alike, in full.
    for want in [Some(2), Some(3), None] {
        a.update(Action::NextHighlight);
        assert_eq!(a.look().highlight(), want);
    }
    assert!(
        a.status().contains("every read-out drawn alike"),
        "{}",
        a.status()
    );
    assert!(!a.look().solo(), "nothing to draw alone");
    let s = text(&draw(&a, 120, 40));
    for e in [
        "● d_st #1 T+",
        "■ d_st #2 T−",
        "▲ d_st #3 T′−",
        "◆ d_st #4 T′+",
    ] {
        assert!(s.contains(e), "{e}:\n{s}");
    }
    a.update(Action::NextHighlight);
    assert_eq!(a.look().highlight(), Some(0));
}

#[test]
fn more_readouts_than_markers_show_the_latest_six() {
    let mut a = app(16, 4);
    key(&mut a, 't');
    for _ in 0..7 {
        a.update(Action::Sim(Step::Readout));
        a.settle();
    }
    assert_eq!(a.look().view(), View::Distances);
    let s = text(&draw(&mono(a), 120, 40));
    assert!(s.contains("the last 6 of 7"), "{s}");
    assert!(s.contains("d_st #7 T+") && s.contains("● ○ #2 T+"), "{s}");
    assert!(!s.contains("#1 T"), "{s}");
}

#[test]
fn large_captions_are_bold_spaced_and_taller() {
    let sc =
        qmep::scenario::Scenario::load("scenarios/01-first-plastic-event.ron".as_ref()).unwrap();
    let mut a = App::with_scenario(sc, Keymap::default(), Theme::default()).unwrap();
    // Step 1 has a caption of two paragraphs.
    key(&mut a, 'n');
    let caption_rows = |b: &Buffer| {
        let bg = ratatui::style::Color::LightYellow;
        (0..b.area.height)
            .filter(|&y| b[(1, y)].bg == bg)
            .collect::<Vec<_>>()
    };
    for (w, h) in [(80, 24), (120, 40)] {
        let normal = draw(&a, w, h);
        key(&mut a, 'Z');
        assert!(a.look().large_caption());
        let large = draw(&a, w, h);
        key(&mut a, 'Z');
        let (n, l) = (caption_rows(&normal), caption_rows(&large));
        assert!(
            l.len() > n.len(),
            "{w}×{h}: {} rows, large {}",
            n.len(),
            l.len()
        );
        assert!(
            l.len() <= (h / 2) as usize,
            "{w}×{h}: at most half the screen"
        );
        // The text is bold (every written cell of the caption's text rows).
        let written: Vec<(u16, u16)> = l
            .iter()
            .flat_map(|&y| (2..w - 2).map(move |x| (x, y)))
            .filter(|&(x, y)| large[(x, y)].symbol() != " " && large[(x, y)].symbol() != "─")
            .collect();
        assert!(written.len() > 40, "{w}×{h}: {} letters", written.len());
        let bold = written
            .iter()
            .filter(|&&p| large[p].modifier.contains(Modifier::BOLD))
            .count();
        assert!(bold * 10 >= written.len() * 9, "{w}×{h}:\n{}", text(&large));
        // The panels keep ten rows.
        let t = text(&large);
        assert!(t.contains("stress–strain loop"), "{t}");
    }
}

#[test]
fn x_exports_the_sweep_panel_its_table_and_its_plot() {
    let dir = tempfile::tempdir().unwrap();
    let mut a = app(8, 4).with_options(qmep::tui::app::Options {
        out_dir: dir.path().to_path_buf(),
        // Small enough for a test: 4 glasses of 8×8, 100 cycles, three amplitudes.
        sweep: qmep::tui::app::SweepPlan {
            size: 8,
            glasses: 4,
            cycles: 100,
            amps: vec![0.02, 0.05, 0.09],
        },
        ..qmep::tui::app::Options::default()
    });
    // Before a sweep there is no sweep table.
    key(&mut a, 'x');
    assert!(!dir.path().join("export-001/sweep.csv").exists());
    a.update(Action::Sweep);
    a.settle();
    assert_eq!(a.look().view(), View::Sweep);
    draw(&a, 100, 30);
    key(&mut a, 'x');
    assert!(a.status().contains("export-002"), "{}", a.status());
    let d = dir.path().join("export-002");
    let t = std::fs::read_to_string(d.join("sweep.csv")).unwrap();
    let rows: Vec<&str> = t.lines().collect();
    assert!(
        rows[0].starts_with("eps_t,glasses,elastic,period1,multiperiodic,none,"),
        "{t}"
    );
    assert_eq!(rows.len(), 1 + 3, "{t}");
    let r = a.sweep().reading().unwrap();
    for (row, (eps, el)) in rows[1..].iter().zip(r.amps.iter().zip(&r.elastic)) {
        let f: Vec<&str> = row.split(',').collect();
        assert_eq!(f.len(), 10, "{row}");
        assert_eq!(f[0].parse::<f64>().unwrap(), *eps);
        assert_eq!(f[1], "4");
        assert_eq!(f[2].parse::<f64>().unwrap(), *el);
    }
    let tr = std::fs::read_to_string(d.join("sweep_transitions.csv")).unwrap();
    assert!(
        tr.starts_with("name,value,lo,hi,resamples,no_crossing\neps_hys,"),
        "{tr}"
    );
    assert!(tr.contains("\neps_irr,"), "{tr}");
    let png = std::fs::read(d.join("view.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
}

/// Presses `v` until the 80×24 screen shows `what` (at most once round the panels).
fn screen_with(a: &mut App, what: &str) -> String {
    for _ in 0..8 {
        let s = text(&draw(a, 80, 24));
        if s.contains(what) {
            return s;
        }
        a.update(Action::NextView);
    }
    panic!("no panel shows {what:?}:\n{}", text(&draw(a, 80, 24)));
}

/// The panel texts of an empty session at 80×24 (the lead's walk found the compare distances'
/// "no read-out yet: r runs one on the gla…" cut): a plot's note wraps instead.
#[test]
fn empty_panels_keep_their_notes_whole_at_80x24() {
    // Compare mode's distances: the note on two lines.
    let mut a = app(16, 4);
    a.update(Action::Compare);
    let s = screen_with(&mut a, "no read-out yet: r runs one on the");
    assert!(s.contains("driven glass (D lockstep: both)"), "{s}");
    insta::assert_snapshot!("compare_empty_distances_80x24", s);
    // The normal screen's one plot: the distances and the sweep.
    let mut a = app(16, 4);
    let s = screen_with(&mut a, "no read-out yet: r runs one from a");
    assert!(s.contains("│zero-strain state "), "{s}");
    insta::assert_snapshot!("empty_distances_80x24", s);
    let s = screen_with(&mut a, "no sweep yet: E trains 24 glasses");
    assert!(s.contains("│at 16 values of ε_T "), "{s}");
}
