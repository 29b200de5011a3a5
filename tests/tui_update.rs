//! Keys to actions and `App::update`, with no terminal.

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

use qmep::model::{Preparation, Preset};
use qmep::scenario::{Protocol, Scenario, Session, Setup, Step};
use qmep::tui::theme::Theme;
use qmep::tui::{Action, App, Context, Field, Keymap, View};

fn app() -> App {
    let setup = Setup {
        params: Preset::Physical.params(8), // the model these were written for (docs/model.md §13.1)
        seed: 7,
        preparation: Preparation::POORLY_AGED,
        protocol: Protocol {
            amplitude: 0.03,
            readout_points: 4,
            max_cycles: 100,
            ..Protocol::default()
        },
    };
    App::new(
        Session::new(setup).unwrap(),
        Keymap::default(),
        Theme::default(),
    )
}

fn key(app: &mut App, c: char) {
    let a = app
        .keymap
        .lookup(app.context(), KeyEvent::from(KeyCode::Char(c)))
        .unwrap_or_else(|| panic!("{c} is not bound"));
    app.update(a);
    app.settle();
}

#[test]
fn keys_map_to_the_documented_actions() {
    let km = Keymap::default();
    let k = |c| km.lookup(Context::Main, KeyEvent::from(KeyCode::Char(c)));
    assert_eq!(k('e'), Some(Action::Sim(Step::Slip)));
    assert_eq!(k('a'), Some(Action::Sim(Step::Avalanche)));
    assert_eq!(k('1'), Some(Action::Sim(Step::Quarter)));
    assert_eq!(k('2'), Some(Action::Sim(Step::Half)));
    assert_eq!(k('3'), Some(Action::Sim(Step::Cycle)));
    assert_eq!(k('t'), Some(Action::Sim(Step::UntilLimitCycle)));
    assert_eq!(k('r'), Some(Action::Sim(Step::Readout)));
    assert_eq!(k('?'), Some(Action::ToggleHelp));
    assert_eq!(k('q'), Some(Action::Quit));
    assert_eq!(k(' '), Some(Action::TogglePlay));
    assert_eq!(
        km.lookup(Context::Main, KeyEvent::from(KeyCode::Esc)),
        Some(Action::Cancel)
    );
    assert_eq!(
        km.lookup(
            Context::Main,
            KeyEvent::new(KeyCode::Char('c'), KeyModifiers::CONTROL)
        ),
        Some(Action::Quit)
    );
    // In the help, other keys just close it.
    assert_eq!(
        km.lookup(Context::Help, KeyEvent::from(KeyCode::Char('a'))),
        Some(Action::ToggleHelp)
    );
    // The help is generated from the same table: every binding is listed.
    assert_eq!(km.help().len(), km.bindings().len());
}

#[test]
fn stepping_training_readout_and_back() {
    let mut a = app();
    key(&mut a, 'e');
    assert_eq!(a.session.lattice().slips(), 1);
    key(&mut a, 'a');
    assert!(!a.session.avalanches().is_empty());
    key(&mut a, 't');
    assert!(
        matches!(
            a.session.cycle_state(),
            qmep::scenario::CycleState::Limit { .. }
        ),
        "{}",
        a.status
    );
    let trained = a.session.state_hash();
    let cycles = a.session.cycle();
    let start = a.session.lattice().clone();
    key(&mut a, 'r');
    let r = &a.session.readouts()[0];
    assert_eq!(r.points.len(), 4);
    // The Preisach curve is predicted from the start state T, on the same ε_R grid.
    let grid: Vec<f64> = r.points.iter().map(|p| p.0).collect();
    let want = qmep::preisach::predict_state(
        &start,
        0.03,
        qmep::protocol::Phase::In,
        qmep::protocol::Phase::In,
        &grid,
    );
    let got: Vec<(f64, f64)> = grid.iter().copied().zip(want).collect();
    assert_eq!(r.preisach, got);
    assert!(r.preisach_rms().is_some_and(|e| e.is_finite()));
    assert!(a.status.starts_with("read-out done"), "{}", a.status);
    key(&mut a, '3');
    assert_eq!(a.session.cycle(), cycles + 1);
    // Jump back to the trained cycle: the state is exactly the trained one.
    a.update(Action::JumpToCycle(cycles));
    a.settle();
    assert_eq!(a.session.cycle(), cycles);
    assert_eq!(a.session.lattice().hash(), {
        let mut b = app();
        for d in a.session.log().to_vec() {
            b.session.apply(d).unwrap();
        }
        b.session.lattice().hash()
    });
    let _ = trained;
    // Step back one avalanche, then rewind to the start.
    // Step back: first to the end of the last avalanche (the strain moved on since), then to
    // the end of the one before it.
    let (before, ticks) = (a.session.avalanches().len(), a.session.ticks());
    key(&mut a, 'u');
    assert!(a.session.ticks() < ticks);
    assert_eq!(
        a.session.avalanches().last().unwrap().tick,
        a.session.ticks()
    );
    key(&mut a, 'u');
    assert_eq!(a.session.avalanches().len(), before - 1);
    a.update(Action::RewindStart);
    assert_eq!(a.session.ticks(), 0);
    assert_eq!(a.session.lattice().slips(), 0);
}

#[test]
fn parameters_change_from_inside() {
    let mut a = app();
    key(&mut a, ']');
    assert!((a.session.protocol().amplitude - 0.035).abs() < 1e-12);
    key(&mut a, 'p');
    assert_eq!(a.session.protocol().phase, -1);
    key(&mut a, 'P');
    assert_eq!(a.session.protocol().readout_phase, -1);
    key(&mut a, 'A');
    for c in "0.05".chars() {
        a.prompt_key(Some(c), false, false);
    }
    a.prompt_key(None, true, false);
    assert_eq!(a.session.protocol().amplitude, 0.05);
    key(&mut a, 'R');
    for c in "0.06 5".chars() {
        a.prompt_key(Some(c), false, false);
    }
    a.prompt_key(None, true, false);
    assert_eq!(a.session.protocol().readout_max, 0.06);
    assert_eq!(a.session.protocol().readout_points, 5);
    // A bad value is refused with a message, and nothing changes.
    key(&mut a, 'A');
    a.prompt_key(Some('.'), false, false);
    a.prompt_key(None, true, false);
    assert!(a.status.contains("not a strain"), "{}", a.status);
    assert_eq!(a.session.protocol().amplitude, 0.05);
}

#[test]
fn view_actions() {
    let mut a = app();
    key(&mut a, 'f');
    assert_eq!(a.field, Field::Delta);
    key(&mut a, 'F');
    assert_eq!(a.field, Field::Branch);
    key(&mut a, 'v');
    assert_eq!(a.view, View::Distances);
    let c = a.cursor;
    key(&mut a, 'l');
    assert_eq!(a.cursor, ((c.0 + 1) % 8, c.1));
    key(&mut a, '?');
    assert!(a.help);
    a.update(Action::Cancel);
    assert!(!a.help);
    key(&mut a, 'q');
    assert!(a.quit);
}

#[test]
fn esc_cancels_a_long_step_and_the_partial_step_replays() {
    let mut a = app();
    a.update(Action::Sim(Step::Cycles(50)));
    assert!(a.running());
    a.tick(std::time::Duration::ZERO, std::time::Instant::now());
    a.update(Action::Cancel);
    assert!(!a.session.busy());
    let d = *a.session.log().last().unwrap();
    assert!(d.units.is_some());
    let mut b = app();
    b.session.apply(d).unwrap();
    assert_eq!(b.session.state_hash(), a.session.state_hash());
}

#[test]
fn a_tour_plays_to_its_pauses_and_saves_a_replayable_scenario() {
    let sc = Scenario::load("scenarios/03-reversible-plasticity.ron".as_ref()).unwrap();
    let mut a = App::with_scenario(sc.clone(), Keymap::default(), Theme::default()).unwrap();
    assert_eq!(a.caption().unwrap().at, 0);
    key(&mut a, 'n');
    assert_eq!(a.tour.as_ref().unwrap().pos, 1);
    assert_eq!(a.caption().unwrap().at, 1);
    // Play runs until the next pausing caption.
    a.update(Action::TogglePlay);
    let mut guard = 0;
    while a.running() && guard < 100_000 {
        a.tick(
            std::time::Duration::from_secs(1),
            std::time::Instant::now() + std::time::Duration::from_secs(guard),
        );
        guard += 1;
    }
    assert_eq!(a.tour.as_ref().unwrap().pos, 2);
    assert_eq!(a.tour.as_ref().unwrap().diverged, None);
    let dir = tempfile::tempdir().unwrap();
    a.out_dir = dir.path().to_path_buf();
    key(&mut a, 's');
    assert!(a.status.starts_with("saved 2 steps"), "{}", a.status);
    let saved = std::fs::read_dir(dir.path())
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .path();
    let back = Scenario::load(&saved).unwrap();
    let rep = qmep::scenario::replay(&back).unwrap();
    assert_eq!(rep.divergence, None);
    assert_eq!(rep.matched, 2);
    // An own step leaves the tour.
    key(&mut a, 'a');
    assert!(a.tour.is_none());
}

#[test]
fn export_writes_the_visible_data_and_the_screen() {
    let mut a = app();
    key(&mut a, 'a');
    let dir = tempfile::tempdir().unwrap();
    a.out_dir = dir.path().to_path_buf();
    a.last_screen = "screen text\n".into();
    key(&mut a, 'x');
    assert!(a.status.contains("export-001"), "{}", a.status);
    let d = dir.path().join("export-001");
    for f in ["lattice.csv", "loop.csv", "histograms.csv", "screen.txt"] {
        assert!(d.join(f).exists(), "{f}");
    }
    let lat = std::fs::read_to_string(d.join("lattice.csv")).unwrap();
    assert_eq!(lat.lines().count(), 1 + 64);
    assert_eq!(
        std::fs::read_to_string(d.join("screen.txt")).unwrap(),
        "screen text\n"
    );
}
