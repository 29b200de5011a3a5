//! Rendering with TestBackend: text snapshots of each panel, the help, the small-screen notice,
//! and a resize sweep that must never panic.

use ratatui::Terminal;
use ratatui::backend::TestBackend;

use qmep::session::Step;
use qmep::tui::theme::{ColorMode, Theme};
use qmep::tui::{Action, App, Field, Keymap, View};

use crate::common;

/// The test app on an `n`² glass, with read-outs of 6 points.
fn app(n: usize) -> App {
    common::tui::app(n, 6)
}

fn screen(app: &App, w: u16, h: u16) -> String {
    let mut t = Terminal::new(TestBackend::new(w, h)).unwrap();
    t.draw(|f| f.render_widget(app, f.area())).unwrap();
    qmep::tui::run::buffer_text(t.backend().buffer())
}

fn trained() -> App {
    let mut a = app(16);
    a.update(Action::Sim(Step::UntilLimitCycle));
    a.settle();
    a.update(Action::Sim(Step::Readout));
    a.settle();
    a
}

#[test]
fn snapshot_start_screen() {
    insta::assert_snapshot!(screen(&app(16), 110, 34));
}

#[test]
fn snapshot_each_panel() {
    let mut a = trained();
    // The read-out brought its curves on screen; v goes round the others.
    assert_eq!(a.look().view(), View::Distances);
    insta::assert_snapshot!("distances", screen(&a, 110, 34));
    while a.look().view() != View::Histograms {
        a.update(Action::NextView);
    }
    insta::assert_snapshot!("histograms", screen(&a, 110, 34));
    while a.look().view() != View::Log {
        a.update(Action::NextView);
    }
    insta::assert_snapshot!("log", screen(&a, 110, 34));
    a.update(Action::NextField);
    insta::assert_snapshot!("delta_map", screen(&a, 110, 34));
}

#[test]
fn snapshot_help_and_too_small() {
    let mut a = app(16);
    a.update(Action::ToggleHelp);
    insta::assert_snapshot!("help", screen(&a, 110, 34));
    insta::assert_snapshot!("too_small", screen(&app(16), 60, 12));
    // Even at 40×10 the notice keeps the size it needs.
    let small = screen(&app(16), 40, 10);
    assert!(
        small.contains("need 80×24") && small.contains("have 40×10"),
        "{small}"
    );
}

#[test]
fn at_80x24_the_hints_keep_help_and_quit_and_the_help_scrolls() {
    let mut a = app(16);
    let s = screen(&a, 80, 24);
    insta::assert_snapshot!("start_80x24", s);
    let hints = s.lines().last().unwrap();
    assert!(
        hints.contains("? help") && hints.contains("q quit"),
        "{hints}"
    );
    // The status bar fits 80 columns with the mode, the play speed, ε and the cycle.
    let status = s.lines().nth(21).unwrap();
    assert!(status.chars().count() <= 80);
    for want in ["PAUSED", "10/s", "ε +0.0000", "cycle 0"] {
        assert!(status.contains(want), "{want}: {status}");
    }
    a.update(Action::ToggleHelp);
    let first = screen(&a, 80, 24);
    assert!(first.contains("↓ for more"), "{first}");
    assert!(first.contains("one whole avalanche"));
    // Every line is reachable by scrolling: the last group of keys, the notes, and the
    // glossary after them, its last term at the end of the list.
    let mut seen = first.clone();
    for _ in 0..80 {
        a.update(Action::Scroll(3));
        seen.push_str(&screen(&a, 80, 24));
    }
    for want in [
        "quit",
        "Rebind keys",
        "on the screen now",
        "d_st",
        "U and D edges",
    ] {
        assert!(seen.contains(want), "{want} never shown");
    }
    a.update(Action::Scroll(10_000));
    let last = screen(&a, 80, 24);
    assert!(last.contains("end of the list"), "{last}");
    // The default lower panel is the histograms: the graph's term is among "more terms", last.
    assert!(last.contains("U and D edges"), "{last}");
}

#[test]
fn a_tour_at_80x24_shows_its_title_caption_and_next_key() {
    let sc =
        qmep::scenario::Scenario::load("scenarios/01-first-plastic-event.ron".as_ref()).unwrap();
    let a = App::with_scenario(sc, Keymap::default(), Theme::default()).unwrap();
    let s = screen(&a, 80, 24);
    insta::assert_snapshot!("tour_80x24", s);
    assert!(s.starts_with(" The first plastic event"), "{s}");
    assert!(s.contains("tour step 0/5 · paused · n next step"), "{s}");
    // The whole caption is on screen: its last words show.
    assert!(s.contains("slips."), "{s}");
    assert!(s.lines().last().unwrap().starts_with("n next step"), "{s}");
}

#[test]
fn no_color_legends_tell_series_apart_by_marker() {
    let mut a = trained();
    a.update(Action::Sim(Step::Half));
    a.settle();
    a.update(Action::Sim(Step::Readout));
    a.settle();
    let theme = Theme {
        mode: ColorMode::Mono,
        ..*a.theme()
    };
    let mut a = a.with_theme(theme);
    assert_eq!(
        a.look().view(),
        View::Distances,
        "the read-out shows its curves"
    );
    let s = screen(&a, 120, 40);
    insta::assert_snapshot!("distances_mono", s);
    // Every read-out in the legend, each with its own markers: the latest (highlighted) with
    // one entry a series, the earlier one (dimmed) with one entry for both its markers.
    for (m, name) in [('●', "○ #1 T+"), ('■', "d_st #2 T′+"), ('□', "d_m #2 T′+")] {
        assert!(s.contains(&format!("{m} {name}")), "{m} {name}:\n{s}");
    }
    // On the plot too (here d_st of #2 lies within a cell of #1's at every ε_R, and where
    // points coincide the highlighted read-out is drawn on top: `i` brings #1 up).
    for m in ['■', '□'] {
        assert!(s.matches(m).count() >= 2, "{m} is drawn on the plot too");
    }
    a.update(Action::NextHighlight);
    let t = screen(&a, 120, 40);
    for m in ['●', '○'] {
        assert!(
            t.matches(m).count() >= 2,
            "{m} is drawn on top after i:\n{t}"
        );
    }
    assert!(
        s.contains("distances to the start state (#1 T, #2 T′)"),
        "{s}"
    );
    assert!(s.contains("ε_R") && s.contains(" d"), "axis titles");
}

#[test]
fn the_map_scales_to_its_panel_and_the_presentation_gives_it_the_screen() {
    let a = app(32);
    let zoom_of = |s: &str| {
        s.lines()
            .find_map(|l| {
                l.split_whitespace()
                    .find(|w| w.starts_with('×') || w.starts_with("1/"))
                    .map(str::to_string)
            })
            .unwrap()
    };
    assert_eq!(zoom_of(&screen(&a, 120, 40)), "×1");
    assert_eq!(zoom_of(&screen(&a, 200, 60)), "×2");
    let mut b = app(32);
    b.update(Action::TogglePresent);
    let s = screen(&b, 200, 60);
    insta::assert_snapshot!("present_200x60", s);
    assert_eq!(zoom_of(&s), "×3");
    assert!(!s.contains("cell ("), "no inspector in the presentation");
}

#[test]
fn heat_map_colours_follow_the_field() {
    let mut a = app(8);
    a.update(Action::Sim(Step::Avalanche));
    a.settle();
    while a.look().field() != Field::Footprint {
        a.update(Action::NextField);
    }
    let mut t = Terminal::new(TestBackend::new(100, 30)).unwrap();
    t.draw(|f| f.render_widget(&a, f.area())).unwrap();
    let buf = t.backend().buffer();
    // The map starts inside the left panel's border, under the header line; its cells are half
    // blocks in colour.
    let (mut colours, mut blocks) = (std::collections::BTreeSet::new(), 0);
    for y in 2..20 {
        for x in 1..40 {
            let c = &buf[(x, y)];
            if c.symbol() == "▀" {
                blocks += 1;
                colours.insert(format!("{:?}", c.fg));
            }
        }
    }
    assert!(blocks >= 28, "{blocks}");
    assert!(
        colours.len() >= 2,
        "the trigger cell stands out: {colours:?}"
    );
}

#[test]
fn mono_and_256_colour_modes_render() {
    for mode in [ColorMode::Mono, ColorMode::Indexed] {
        let theme = Theme {
            mode,
            ..Theme::default()
        };
        let a = app(8).with_theme(theme);
        let s = screen(&a, 100, 30);
        if mode == ColorMode::Mono {
            // The map becomes a shade ramp, not blank half blocks.
            assert!(!s.contains('▀'));
        }
        assert!(s.contains("branch ℓ"));
    }
}

#[test]
fn resize_sweep_never_panics() {
    let mut a = trained();
    assert_eq!(a.look().view(), View::Distances);
    let mut t = Terminal::new(TestBackend::new(1, 1)).unwrap();
    for w in 1..=200u16 {
        for h in 1..=60u16 {
            t.backend_mut().resize(w, h);
            t.resize(ratatui::layout::Rect::new(0, 0, w, h)).unwrap();
            t.draw(|f| f.render_widget(&a, f.area())).unwrap();
        }
    }
    // The help popup and a prompt at every height of the widest terminal.
    a.update(Action::ToggleHelp);
    a.update(Action::PromptJump);
    for h in 1..=60u16 {
        t.backend_mut().resize(200, h);
        t.resize(ratatui::layout::Rect::new(0, 0, 200, h)).unwrap();
        t.draw(|f| f.render_widget(&a, f.area())).unwrap();
    }
}

#[test]
fn a_large_lattice_zooms_and_pans() {
    let mut a = app(128);
    let s = screen(&a, 100, 30);
    assert!(s.contains("1/"), "a 128² lattice is shrunk to fit");
    a.update(Action::ZoomIn);
    a.update(Action::ZoomIn);
    a.update(Action::ZoomIn);
    a.update(Action::Move(60, 60));
    let s = screen(&a, 100, 30);
    assert!(s.contains("×1") || s.contains("×2"), "{s}");
}

#[test]
fn the_preisach_overlay_shows_and_hides_with_o() {
    let mut a = trained();
    let on = screen(&a, 110, 34);
    assert!(on.contains("Preisach #1 T+ rms"), "{on}");
    let key = a
        .keymap()
        .lookup(
            qmep::tui::Context::Main,
            ratatui::crossterm::event::KeyEvent::from(ratatui::crossterm::event::KeyCode::Char(
                'o',
            )),
        )
        .unwrap();
    a.update(key);
    let off = screen(&a, 110, 34);
    assert!(!off.contains("Preisach #1"), "{off}");
    assert!(off.contains("Preisach prediction hidden"), "{off}");
    assert!(off.contains("d_st #1 T+"), "{off}");
}

#[test]
fn captions_repeat_what_they_point_to_and_messages_wrap() {
    // Tour 02 at 80×24 and 120×40: the caption names the slips counter, and it is on screen.
    let sc =
        qmep::scenario::Scenario::load("scenarios/02-elastic-limit-cycle.ron".as_ref()).unwrap();
    let mut a = App::with_scenario(sc, Keymap::default(), Theme::default()).unwrap();
    a.update(Action::TourNext);
    a.settle();
    let slips = a.session().lattice().slips();
    assert!(slips > 0);
    for (w, h) in [(80, 24), (120, 40)] {
        let s = screen(&a, w, h);
        assert!(
            s.contains(&format!("watch: slips {slips}")),
            "{w}×{h}:\n{s}"
        );
        // The whole caption is there: its last words too.
        assert!(
            s.contains("Δℓ map.") || s.contains("│map."),
            "{w}×{h}:\n{s}"
        );
    }
    // A message longer than the line wraps onto the next one instead of being cut.
    a.update(Action::TourNext);
    a.update(Action::TourNext);
    a.settle();
    let msg = a.status().to_string();
    assert!(msg.chars().count() > 60, "{msg}");
    let s = screen(&a, 80, 24);
    let last_word = msg.split_whitespace().last().unwrap();
    assert!(s.contains(last_word), "{msg}\n{s}");
}

#[test]
fn prompt_errors_wrap_and_the_help_cuts_no_description() {
    let mut a = app(16);
    a.update(Action::PromptPreparation);
    for c in "very old".chars() {
        a.update(Action::Type(qmep::tui::action::Typed::Char(c)));
    }
    a.update(Action::Type(qmep::tui::action::Typed::Enter));
    let err = a.prompt().unwrap().error.clone().unwrap();
    assert!(err.chars().count() > 70, "{err}");
    let s = screen(&a, 80, 24);
    let last_word = err.split_whitespace().last().unwrap();
    assert!(
        s.contains(last_word),
        "the end of the error ({last_word}) is on screen:\n{s}"
    );
    // The help at 120×40 and 200×60: every description's last word is on screen (scrolling
    // through it).
    let mut b = app(16);
    b.update(Action::ToggleHelp);
    for (w, h) in [(120u16, 40u16), (200, 60)] {
        let mut seen = String::new();
        for _ in 0..6 {
            seen.push_str(&screen(&b, w, h));
            b.update(Action::Scroll(20));
        }
        b.update(Action::Scroll(-1000));
        for (_, _, desc) in b.keymap().help() {
            let last = desc.split_whitespace().last().unwrap();
            assert!(seen.contains(last), "{w}×{h}: {desc}");
        }
    }
}
