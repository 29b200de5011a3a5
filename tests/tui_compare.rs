//! Compare mode (`C`): its keys, two glasses driven one at a time and in lockstep through
//! `App::update`, the save that records both and replays verified, what it refuses, and its
//! screen at 120×40 and 80×24, in colour and in NO_COLOR.

use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::crossterm::event::{KeyCode, KeyEvent};

use qmep::scenario::replay::Verdict;
use qmep::scenario::{Scenario, replay};
use qmep::session::Step;
use qmep::tui::app::Glass;
use qmep::tui::theme::{ColorMode, Theme};
use qmep::tui::{Action, App, Context, Keymap};

use crate::common;
use crate::common::tmux::Explorer;

fn screen(app: &App, w: u16, h: u16) -> String {
    let mut t = Terminal::new(TestBackend::new(w, h)).unwrap();
    t.draw(|f| f.render_widget(app, f.area())).unwrap();
    qmep::tui::run::buffer_text(t.backend().buffer())
}

/// Trained to its limit cycle at 0.03, then compared: B trained at 0.07 (above ε_irr for this
/// glass), both read out.
fn compared(dir: &std::path::Path) -> App {
    let mut a = common::tui::app(16, 6).with_options(common::tui::in_dir(dir));
    a.update(Action::Sim(Step::UntilLimitCycle));
    a.settle();
    a.update(Action::Compare);
    a.update(Action::CompareFocus);
    a.update(Action::Sim(Step::SetAmplitude(0.07)));
    a.update(Action::Sim(Step::Cycles(20)));
    a.settle();
    a.update(Action::CompareLockstep);
    a.update(Action::Sim(Step::Readout));
    a.settle();
    a
}

#[test]
fn c_d_and_shift_d_are_bound_listed_in_the_help_and_hinted() {
    let km = Keymap::default();
    let look = |c| km.lookup(Context::Main, KeyEvent::from(KeyCode::Char(c)));
    assert_eq!(look('C'), Some(Action::Compare));
    assert_eq!(look('d'), Some(Action::CompareFocus));
    assert_eq!(look('D'), Some(Action::CompareLockstep));
    let help = km.help();
    for (key, word) in [("C", "compare"), ("d", "other glass"), ("D", "lockstep")] {
        assert!(
            help.iter()
                .any(|(g, k, d)| *g == "compare" && k == key && d.contains(word)),
            "{help:?}"
        );
    }
    let dir = tempfile::tempdir().unwrap();
    let mut a = common::tui::app(16, 6).with_options(common::tui::in_dir(dir.path()));
    let (h, _) = qmep::tui::view::hints(&a);
    assert!(h.iter().any(|(k, d)| k == "C" && *d == "compare"), "{h:?}");
    // After a draw at 80×24 (one plot in the normal layout), compare still shows the distances.
    let _ = screen(&a, 80, 24);
    common::tui::key(&mut a, 'C');
    assert_eq!(a.look().view(), qmep::tui::View::Distances);
    let (h, _) = qmep::tui::view::hints(&a);
    assert_eq!(h[0], ("d".to_string(), "drive B"), "{h:?}");
    assert!(h.iter().any(|(k, d)| k == "C" && *d == "leave"), "{h:?}");
    common::tui::key(&mut a, 'd');
    let (h, _) = qmep::tui::view::hints(&a);
    assert_eq!(h[0], ("d".to_string(), "drive A"), "{h:?}");
}

#[test]
fn two_glasses_are_driven_apart_then_together_saved_and_replayed_verified() {
    let dir = tempfile::tempdir().unwrap();
    let mut a = compared(dir.path());
    let (sa, sb) = (a.glass(Glass::A), a.glass(Glass::B));
    assert_eq!(sa.protocol().amplitude, 0.03);
    assert_eq!(sb.protocol().amplitude, 0.07);
    assert_eq!(sa.readouts().len(), 1, "lockstep read A out");
    assert_eq!(sb.readouts().len(), 1, "and B");
    assert!(sb.cycle() >= sa.cycle() + 20);
    assert!(
        a.status().contains("A: ") && a.status().contains("B: "),
        "{}",
        a.status()
    );
    assert!(a.unsaved() && a.b_unsaved());
    let (ha, hb) = (sa.state_hash(), sb.state_hash());
    a.update(Action::Save);
    assert!(a.status().contains("and glass B's"), "{}", a.status());
    assert!(!a.unsaved() && !a.b_unsaved());
    let path = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.to_string_lossy().ends_with(".run.ron"))
        .expect("a save");
    let sc = Scenario::load(&path).unwrap();
    let b = sc.compare.as_ref().expect("glass B is in the file");
    assert_eq!(b.protocol.amplitude, 0.03, "B starts from A's protocol");
    let rep = replay(&sc).unwrap();
    assert_eq!(rep.verdict(), Verdict::Verified, "{}", rep.summary());
    assert_eq!(rep.final_hash, format!("{ha:016x}"));
    assert_eq!(
        rep.compare.as_ref().unwrap().final_hash,
        format!("{hb:016x}")
    );
    assert!(
        rep.summary().contains("glass B verified"),
        "{}",
        rep.summary()
    );
    // A changed step of B is found, and named as B's.
    let mut bad = sc.clone();
    let b = bad.compare.as_mut().unwrap();
    let i = b
        .actions
        .iter()
        .position(|d| matches!(d.step, Step::Cycles(20)))
        .unwrap();
    b.actions[i].step = Step::Cycles(19);
    let rep = replay(&bad).unwrap();
    assert_eq!(rep.verdict(), Verdict::Diverged);
    assert!(
        rep.summary().contains("glass B DIVERGED"),
        "{}",
        rep.summary()
    );
    // A compare glass of a compare glass is refused with the file's name.
    let mut nested = sc.clone();
    let inner = nested.compare.clone();
    nested.compare.as_mut().unwrap().compare = inner;
    let err = Scenario::parse(&nested.to_ron(), "n.ron")
        .unwrap_err()
        .to_string();
    assert!(err.contains("n.ron") && err.contains("compare"), "{err}");
}

#[test]
fn a_lockstep_jump_takes_both_glasses_to_the_same_cycle() {
    let dir = tempfile::tempdir().unwrap();
    let mut a = compared(dir.path());
    let target = a.glass(Glass::B).cycle() + 5;
    a.update(Action::JumpToCycle(target));
    a.settle();
    // B has the keys (it was focused last): both arrive at the cycle asked for.
    assert_eq!(a.glass(Glass::A).cycle(), target);
    assert_eq!(a.glass(Glass::B).cycle(), target);
}

#[test]
fn compare_refuses_what_would_replace_a_glass_and_the_tour_waits() {
    let mut a = App::with_scenario(
        Scenario::load(std::path::Path::new("scenarios/01-first-plastic-event.ron")).unwrap(),
        Keymap::default(),
        Theme::default(),
    )
    .unwrap();
    a.update(Action::Compare);
    assert!(a.compare().is_open());
    for act in [Action::TourNext, Action::PromptSeed, Action::Undo] {
        a.update(act);
        assert!(a.status().contains("compar"), "{act:?}: {}", a.status());
        assert!(a.prompt().is_none() && a.picker().is_none(), "{act:?}");
    }
    // Home rewinds the driven glass, not the tour.
    a.update(Action::Sim(Step::Avalanche));
    a.settle();
    a.update(Action::RewindStart);
    a.settle();
    assert_eq!(a.session().ticks(), 0, "{}", a.status());
    a.update(Action::Compare);
    assert!(!a.compare().is_open(), "{}", a.status());
    assert!(a.detoured(), "back from compare: the tour is one n away");
}

#[test]
fn a_compare_save_reopens_with_its_glass_b_and_the_picker_puts_a_saved_one_in_bs_place() {
    let dir = tempfile::tempdir().unwrap();
    let mut a = compared(dir.path());
    let hb = a.glass(Glass::B).state_hash();
    a.update(Action::Save);
    let path = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.to_string_lossy().ends_with(".run.ron"))
        .expect("a save");
    // Reopened as a tour, C builds the file's glass B beside it, at its last step.
    let sc = Scenario::load(&path).unwrap();
    let mut t = App::with_scenario(sc, Keymap::default(), Theme::default())
        .unwrap()
        .with_options(common::tui::in_dir(dir.path()));
    assert!(
        t.status().contains("saved in compare mode"),
        "{}",
        t.status()
    );
    t.update(Action::Compare);
    assert!(t.status().contains("building glass B"), "{}", t.status());
    t.settle();
    assert!(t.compare().is_open());
    assert_eq!(t.glass(Glass::B).state_hash(), hb);
    assert!(
        t.status().contains("matches the file's last checkpoint"),
        "{}",
        t.status()
    );
    assert_eq!(t.session().ticks(), 0, "A is the tour, at its start");
    // In compare mode O opens the picker, and the chosen scenario becomes glass B.
    t.update(Action::OpenPicker);
    assert!(
        t.picker().is_some() && t.status().contains("glass B"),
        "{}",
        t.status()
    );
    t.update(Action::Scroll(-10_000));
    t.update(Action::Confirm);
    t.settle();
    assert!(
        t.status().contains("glass B is \"The first plastic event"),
        "{}",
        t.status()
    );
    let first =
        Scenario::load(std::path::Path::new("scenarios/01-first-plastic-event.ron")).unwrap();
    let rep = replay(&first).unwrap();
    assert_eq!(
        format!("{:016x}", t.glass(Glass::B).state_hash()),
        rep.final_hash
    );
    // Esc stops a build half way, and B stays as it was.
    t.update(Action::OpenPicker);
    t.update(Action::Confirm);
    t.update(Action::Cancel);
    assert!(t.status().contains("stopped building"), "{}", t.status());
    assert_eq!(
        format!("{:016x}", t.glass(Glass::B).state_hash()),
        rep.final_hash
    );
}

#[test]
fn snapshot_compare_120x40_80x24_and_no_color() {
    let dir = tempfile::tempdir().unwrap();
    let a = compared(dir.path());
    let wide = screen(&a, 120, 40);
    insta::assert_snapshot!("compare_120x40", wide);
    for s in [&wide] {
        for want in [
            " A · ε_T 0.0300",
            " B · ε_T 0.0700",
            "glass B, lockstep on",
            "keys",
        ] {
            assert!(s.contains(want), "{want}: {s}");
        }
    }
    let small = screen(&a, 80, 24);
    insta::assert_snapshot!("compare_80x24", small);
    assert!(small.contains("glass B, lockstep on"), "{small}");
    let mono = Theme {
        mode: ColorMode::Mono,
        ..*a.theme()
    };
    let a = a.with_theme(mono);
    let s = screen(&a, 120, 40);
    insta::assert_snapshot!("compare_mono", s);
    // Without colour the glasses differ by marker, in both legends.
    for want in [
        "● A",
        "■ B",
        "◆ A now",
        "◇ B now",
        "● A d_st",
        "■ B d_st",
        "○ A d_m",
        "□ B d_m",
    ] {
        assert!(s.contains(want), "{want}: {s}");
    }
}

#[test]
fn compare_in_tmux_at_80x24_no_color_lockstep_stray_keys_leave_and_quit() {
    let Some(e) = Explorer::start("compare", 80, 24, "--colors mono") else {
        return;
    };
    e.wait("PAUSED", 20);
    e.keys(&["C"]);
    e.wait("glass A, lockstep off", 10);
    e.keys(&["d", "A", "0", ".", "0", "8", "Enter"]);
    e.wait("B: set", 10);
    e.keys(&["D"]);
    e.wait("glass B, lockstep on", 10);
    e.keys(&["g", "2", "0", "0", "Enter"]);
    // Both glasses arrive (in either order; the message may wrap).
    let t0 = std::time::Instant::now();
    let s = loop {
        let s = e.screen();
        let flat = s.replace('\n', " ");
        if flat.contains("A: 200 cycles done") && flat.contains("B: 200 cycles done") {
            break s;
        }
        assert!(
            t0.elapsed().as_secs() < 90,
            "both glasses at 200 cycles:\n{s}"
        );
        std::thread::sleep(std::time::Duration::from_millis(200));
    };
    assert!(s.contains("cycle 200") && s.contains("PAUSED"), "{s}");
    // Stray keys: nothing breaks, the question and compare stay until answered.
    e.keys(&["Z", "%", "w", "y", "Escape", "C"]);
    let s = e.wait("Leave compare mode?", 10);
    assert!(s.contains("Glass A stays"), "{s}");
    e.keys(&["n"]);
    e.wait("not done", 10);
    e.keys(&["C", "y"]);
    e.wait("left compare mode", 10);
    e.quit();
}
