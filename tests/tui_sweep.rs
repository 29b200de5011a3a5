//! The in-app ε_T sweep (`E`): its key, its start, stop and resumption through `App::update`,
//! that it finds what the ensemble run of the same experiment finds, and its panel.

use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::crossterm::event::{KeyCode, KeyEvent};

use qmep::ensemble::Shard;
use qmep::ensemble::experiment::run_experiment;
use qmep::report::live;
use qmep::tui::app::Options;
use qmep::tui::app::SweepPlan;
use qmep::tui::{Action, App, Context, Keymap, View};

use crate::common;

/// A sweep small enough for a test: 6 glasses of 8×8, 150 cycles, three amplitudes.
fn plan() -> SweepPlan {
    SweepPlan {
        size: 8,
        glasses: 6,
        cycles: 150,
        amps: vec![0.02, 0.05, 0.09],
    }
}

fn app() -> App {
    common::tui::app(16, 6).with_options(Options {
        sweep: plan(),
        ..Options::default()
    })
}

/// The screen's text, the sweep's seconds (which depend on the machine) replaced by `…`.
fn screen(app: &App, w: u16, h: u16) -> String {
    let mut t = Terminal::new(TestBackend::new(w, h)).unwrap();
    t.draw(|f| f.render_widget(app, f.area())).unwrap();
    let s = qmep::tui::run::buffer_text(t.backend().buffer());
    let mut s = s;
    for what in ["sweep done in ", "first point after "] {
        if let Some((a, b)) = s.split_once(what) {
            let rest = b.trim_start_matches(|c: char| c.is_ascii_digit() || c == '.');
            s = format!("{a}{what}…{rest}");
        }
    }
    s
}

#[test]
fn e_starts_the_sweep_and_it_is_in_the_help_and_the_hints() {
    let km = Keymap::default();
    assert_eq!(
        km.lookup(Context::Main, KeyEvent::from(KeyCode::Char('E'))),
        Some(Action::Sweep)
    );
    assert!(
        km.help()
            .iter()
            .any(|(_, keys, desc)| keys == "E" && desc.contains("sweep")),
        "{:?}",
        km.help()
    );
    let a = app();
    let (hints, _) = qmep::tui::view::hints(&a);
    assert!(hints.iter().any(|(k, d)| k == "E" && d.contains("sweep")));
    // The panel cycle reaches the sweep panel.
    assert!(View::ALL.contains(&View::Sweep));
}

#[test]
fn the_sweep_fills_stops_goes_on_and_finds_what_the_ensemble_run_finds() {
    let mut a = app();
    a.update(Action::Sweep);
    assert!(a.sweep().running());
    assert_eq!(a.look().view(), View::Sweep);
    assert!(a.status().contains("sweep over 3 values"), "{}", a.status());
    // A second E while it runs changes nothing.
    a.update(Action::Sweep);
    assert!(a.status().contains("is running"), "{}", a.status());
    // The session stays the explorer's own: a step runs beside the sweep.
    a.update(Action::Sim(qmep::session::Step::Avalanche));
    assert!(a.session().busy() || !a.session().log().is_empty());
    // Esc first cancels the session's step (if it is still running), then the sweep.
    while a.sweep().running() {
        a.update(Action::Cancel);
    }
    assert!(a.status().contains("sweep stopped at"), "{}", a.status());
    let (done, n) = a.sweep().points();
    assert!(done < n || a.sweep().complete());
    // E goes on from the points done, and settles to the end.
    a.update(Action::Sweep);
    a.settle();
    assert!(a.sweep().complete() && !a.sweep().running());
    assert!(a.status().starts_with("sweep done"), "{}", a.status());
    // The same numbers as one ensemble run of the same experiment.
    let cfg = plan().config(a.session().setup());
    let whole = run_experiment(&cfg, Shard::WHOLE, &()).unwrap();
    // (Debug text: a minimum of no depth has NaN standard errors, which == refuses.)
    assert_eq!(
        format!("{:?}", a.sweep().reading()),
        format!("{:?}", Some(live::reading(&whole)))
    );
    // The sweep is a view: the session has only its own steps.
    assert!(a.session().log().len() <= 1);
}

#[test]
fn snapshot_sweep_panel() {
    let mut a = app();
    let empty = screen(&a, 110, 34);
    a.update(Action::Sweep);
    a.settle();
    insta::assert_snapshot!("sweep_panel", screen(&a, 110, 34));
    // Before the first sweep the panel says what E does.
    assert!(!empty.contains("no sweep yet"));
    while a.look().view() != View::Histograms {
        a.update(Action::NextView);
    }
    let mut b = app();
    while b.look().view() != View::Sweep {
        b.update(Action::NextView);
    }
    let s = screen(&b, 110, 34);
    assert!(s.contains("no sweep yet: E trains 6 glasses of 8×8"), "{s}");
    // At 80×24 it is there too, and the presentation layout gives it the screen.
    a.update(Action::TogglePresent);
    while a.look().present_view() != Some(View::Sweep) {
        a.update(Action::NextView);
    }
    insta::assert_snapshot!("sweep_present_80x24", screen(&a, 80, 24));
}
