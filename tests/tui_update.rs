//! Keys to actions and `App::update`, with no terminal.

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

use qmep::model::Preparation;
use qmep::scenario::Scenario;
use qmep::session::{Session, Step};
use qmep::tui::action::Typed;
use qmep::tui::theme::Theme;

use crate::common::tui::{app, in_dir, key};
use qmep::tui::{Action, App, Context, Field, Keymap, View};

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
        Some(Action::QuitNow)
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
    let mut a = app(8, 4);
    key(&mut a, 'e');
    assert_eq!(a.session().lattice().slips(), 1);
    key(&mut a, 'a');
    assert!(!a.session().avalanches().is_empty());
    key(&mut a, 't');
    assert!(
        matches!(
            a.session().cycle_state(),
            qmep::session::CycleState::Limit { .. }
        ),
        "{}",
        a.status()
    );
    let trained = a.session().state_hash();
    let cycles = a.session().cycle();
    let start = a.session().lattice().clone();
    key(&mut a, 'r');
    let r = &a.session().readouts()[0];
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
    assert!(a.status().starts_with("read-out done"), "{}", a.status());
    key(&mut a, '3');
    assert_eq!(a.session().cycle(), cycles + 1);
    // Jump back to the trained cycle: the state is exactly the trained one.
    a.update(Action::JumpToCycle(cycles));
    a.settle();
    assert_eq!(a.session().cycle(), cycles);
    assert_eq!(a.session().lattice().hash(), {
        let mut b = Session::new(*a.session().setup()).unwrap();
        for d in a.session().log().to_vec() {
            b.apply(d).unwrap();
        }
        b.lattice().hash()
    });
    let _ = trained;
    // Step back one avalanche, then rewind to the start.
    // Step back: first to the end of the last avalanche (the strain moved on since), then to
    // the end of the one before it.
    let (before, ticks) = (a.session().avalanches().len(), a.session().ticks());
    key(&mut a, 'u');
    assert!(a.session().ticks() < ticks);
    assert_eq!(
        a.session().avalanches().last().unwrap().tick,
        a.session().ticks()
    );
    key(&mut a, 'u');
    assert_eq!(a.session().avalanches().len(), before - 1);
    a.update(Action::RewindStart);
    assert_eq!(a.session().ticks(), 0);
    assert_eq!(a.session().lattice().slips(), 0);
}

#[test]
fn parameters_change_from_inside() {
    let mut a = app(8, 4);
    key(&mut a, ']');
    assert!((a.session().protocol().amplitude - 0.035).abs() < 1e-12);
    key(&mut a, 'p');
    assert_eq!(a.session().protocol().phase, -1);
    key(&mut a, 'P');
    assert_eq!(a.session().protocol().readout_phase, -1);
    key(&mut a, 'A');
    for c in "0.05".chars() {
        a.update(Action::Type(Typed::Char(c)));
    }
    a.update(Action::Type(Typed::Enter));
    assert_eq!(a.session().protocol().amplitude, 0.05);
    key(&mut a, 'R');
    for c in "0.06 5".chars() {
        a.update(Action::Type(Typed::Char(c)));
    }
    a.update(Action::Type(Typed::Enter));
    assert_eq!(a.session().protocol().readout_max, 0.06);
    assert_eq!(a.session().protocol().readout_points, 5);
    // A bad value is refused with a message in the prompt, which stays open with the text.
    key(&mut a, 'A');
    a.update(Action::Type(Typed::Char('.')));
    a.update(Action::Type(Typed::Enter));
    let p = a.prompt().expect("the prompt stays open");
    assert_eq!(p.text, ".");
    assert!(
        p.error.as_deref().unwrap().contains("not a number"),
        "{p:?}"
    );
    assert_eq!(a.session().protocol().amplitude, 0.05);
}

fn type_in(a: &mut App, text: &str) {
    for c in text.chars() {
        a.update(Action::Type(Typed::Char(c)));
    }
}

#[test]
fn prompts_take_numbers_as_rust_parses_them_and_never_drop_characters() {
    let mut a = app(8, 4);
    key(&mut a, 'A');
    type_in(&mut a, "4e-2");
    assert_eq!(a.prompt().unwrap().text, "4e-2");
    a.update(Action::Type(Typed::Enter));
    assert!(a.prompt().is_none());
    assert_eq!(a.session().protocol().amplitude, 0.04);
    key(&mut a, 'A');
    type_in(&mut a, ".05");
    a.update(Action::Type(Typed::Enter));
    assert_eq!(a.session().protocol().amplitude, 0.05);
    // A negative amplitude parses but is refused, with the reason; nothing changes.
    key(&mut a, 'A');
    type_in(&mut a, "-0.03");
    a.update(Action::Type(Typed::Enter));
    let p = a.prompt().unwrap();
    assert_eq!(p.text, "-0.03");
    assert!(p.error.as_deref().unwrap().contains("≥ 0"), "{p:?}");
    assert_eq!(a.session().protocol().amplitude, 0.05);
    // Out of the engine's range: the session's refusal stays in the prompt.
    a.update(Action::Type(Typed::Clear));
    type_in(&mut a, "1e9");
    a.update(Action::Type(Typed::Enter));
    assert!(a.prompt().unwrap().error.is_some());
    a.update(Action::Cancel);
    assert!(a.prompt().is_none());
    // "-1" is no cycle number.
    key(&mut a, 'g');
    type_in(&mut a, "-1");
    a.update(Action::Type(Typed::Enter));
    let p = a.prompt().unwrap();
    assert_eq!(p.text, "-1");
    assert!(p.error.is_some());
    a.update(Action::Cancel);
    // The training budget has its key now.
    key(&mut a, 'B');
    type_in(&mut a, "2e3");
    a.update(Action::Type(Typed::Enter));
    assert_eq!(a.session().protocol().max_cycles, 2000);
    assert_eq!(
        a.session().log().last().unwrap().step,
        Step::SetMaxCycles(2000)
    );
    // Too long: refused with a message, the text stays as it was.
    key(&mut a, 'A');
    type_in(&mut a, &"1".repeat(45));
    let p = a.prompt().unwrap();
    assert_eq!(p.text.len(), qmep::tui::app::MAX_PROMPT);
    assert!(p.error.as_deref().unwrap().contains("at most"));
}

#[test]
fn messages_read_as_english() {
    let mut a = app(8, 4);
    key(&mut a, 'e');
    assert!(a.status().starts_with("one slip at ε"), "{}", a.status());
    key(&mut a, 'a');
    let size = a.session().avalanches().last().unwrap().size;
    let want = if size == 1 {
        "avalanche of 1 slip ".to_string()
    } else {
        format!("avalanche of {size} slips ")
    };
    assert!(a.status().starts_with(&want), "{}", a.status());
    key(&mut a, 't');
    assert!(
        a.status().starts_with("limit cycle of period"),
        "{}",
        a.status()
    );
    assert!(!a.status().contains("plastic1"), "{}", a.status());
    a.update(Action::Sim(Step::SetReadout {
        max: 0.08,
        points: 200,
    }));
    a.update(Action::Sim(Step::Readout));
    a.tick(std::time::Duration::ZERO, std::time::Instant::now());
    a.update(Action::Cancel);
    assert!(
        a.status().starts_with("read-out cancelled after") && a.status().ends_with("of 200 points"),
        "{}",
        a.status()
    );
    a.update(Action::Sim(Step::Cycles(50)));
    a.tick(std::time::Duration::ZERO, std::time::Instant::now());
    a.update(Action::Cancel);
    assert!(
        a.status().starts_with("50 cycles cancelled at ε"),
        "{}",
        a.status()
    );
    assert!(!a.status().contains("engine"), "{}", a.status());
}

#[test]
fn view_actions() {
    let mut a = app(8, 4);
    key(&mut a, 'f');
    assert_eq!(a.look().field(), Field::Delta);
    key(&mut a, 'F');
    assert_eq!(a.look().field(), Field::Branch);
    key(&mut a, 'v');
    assert_eq!(a.look().view(), View::Distances);
    let c = a.look().cursor();
    key(&mut a, 'l');
    assert_eq!(a.look().cursor(), ((c.0 + 1) % 8, c.1));
    key(&mut a, '?');
    assert!(a.help().is_open());
    a.update(Action::Cancel);
    assert!(!a.help().is_open());
    key(&mut a, 'q');
    assert!(a.quitting() || a.question().is_some());
}

#[test]
fn q_asks_and_says_what_is_lost() {
    let mut a = app(8, 4);
    key(&mut a, 'q');
    assert_eq!(a.context(), Context::Confirm);
    let q = a.question().unwrap().text.clone();
    assert!(q.contains("Nothing is lost"), "{q}");
    // n (or esc) stays; stray keys do nothing while it asks.
    press_if_bound(&mut a, KeyCode::Char('a'));
    a.settle();
    assert_eq!(a.session().log().len(), 0, "a stray key runs nothing");
    assert!(a.question().is_some());
    key(&mut a, 'n');
    assert!(!a.quitting() && a.question().is_none());
    key(&mut a, 'a');
    key(&mut a, 'q');
    let q = a.question().unwrap().text.clone();
    assert!(q.contains("The session has 1 step no save holds"), "{q}");
    press_if_bound(&mut a, KeyCode::Esc);
    assert!(!a.quitting() && a.question().is_none());
    // q q quits, and so does y.
    key(&mut a, 'q');
    key(&mut a, 'q');
    assert!(a.quitting());
    let mut b = app(8, 4);
    key(&mut b, 'q');
    key(&mut b, 'y');
    assert!(b.quitting());
    // ctrl+c quits at once.
    let mut c = app(8, 4);
    c.update(
        c.keymap()
            .lookup(
                Context::Main,
                KeyEvent::new(KeyCode::Char('c'), KeyModifiers::CONTROL),
            )
            .unwrap(),
    );
    assert!(c.quitting());
}

#[test]
fn esc_cancels_a_long_step_and_the_partial_step_replays() {
    let mut a = app(8, 4);
    a.update(Action::Sim(Step::Cycles(50)));
    assert!(a.running());
    a.tick(std::time::Duration::ZERO, std::time::Instant::now());
    a.update(Action::Cancel);
    assert!(!a.session().busy());
    let d = *a.session().log().last().unwrap();
    assert!(d.units.is_some());
    let mut b = Session::new(*a.session().setup()).unwrap();
    b.apply(d).unwrap();
    assert_eq!(b.state_hash(), a.session().state_hash());
}

#[test]
fn a_tour_plays_to_its_pauses_and_saves_a_replayable_scenario() {
    let sc = Scenario::load("scenarios/03-reversible-plasticity.ron".as_ref()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let mut a = App::with_scenario(sc.clone(), Keymap::default(), Theme::default())
        .unwrap()
        .with_options(in_dir(dir.path()));
    assert_eq!(a.caption().unwrap().at, 0);
    key(&mut a, 'n');
    assert_eq!(a.tour().unwrap().pos, 1);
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
    assert_eq!(a.tour().unwrap().pos, 2);
    assert_eq!(a.tour().unwrap().diverged, None);
    key(&mut a, 's');
    assert!(a.status().starts_with("saved 2 steps"), "{}", a.status());
    let saved = std::fs::read_dir(dir.path())
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .path();
    let back = Scenario::load(&saved).unwrap();
    let rep = qmep::scenario::replay(&back).unwrap();
    assert_eq!(rep.divergence, None);
    assert_eq!(rep.matched, 3, "the prepared glass and two steps");
    // An own step is a detour: the tour stays, and n goes back to its exact state.
    let at_tour = a.session().state_hash();
    key(&mut a, 'a');
    assert!(a.tour().is_some() && a.detoured());
    key(&mut a, 'n');
    assert!(!a.detoured());
    assert_eq!(a.tour().unwrap().pos, 2);
    assert_eq!(a.session().state_hash(), at_tour);
}

fn tour(name: &str) -> App {
    let sc = Scenario::load(format!("scenarios/{name}").as_ref()).unwrap();
    App::with_scenario(sc, Keymap::default(), Theme::default()).unwrap()
}

/// Presses `code` if the keymap binds it in the app's context (a stray key), without settling.
fn press_if_bound(a: &mut App, code: KeyCode) {
    let act = a.keymap().lookup(a.context(), KeyEvent::from(code));
    if let Some(act) = act {
        a.update(act);
    }
}

#[test]
fn a_tour_survives_every_stray_key() {
    let mut a = tour("01-first-plastic-event.ron");
    key(&mut a, 'n');
    key(&mut a, 'n');
    let pos = a.tour().unwrap().pos;
    let at = a.session().state_hash();
    // Stray keys while paused on the tour: each leaves a detour, never the tour.
    for c in ['a', '1', '2', '3', 'u', 'e', ']', 'p', 'b'] {
        key(&mut a, c);
        assert!(a.tour().is_some(), "{c} ended the tour");
    }
    for code in [KeyCode::Enter, KeyCode::Esc, KeyCode::Backspace] {
        press_if_bound(&mut a, code);
        a.settle();
        assert!(a.tour().is_some(), "{code:?} ended the tour");
    }
    assert!(a.detoured());
    key(&mut a, 'n');
    assert_eq!(a.tour().unwrap().pos, pos);
    assert_eq!(a.session().state_hash(), at, "back on the tour, exactly");
    // Stray keys while a tour step runs: refused or cancelling, the tour stays.
    a.update(Action::TourNext);
    for c in ['a', 't', '3', 'u', 'g'] {
        key(&mut a, c);
        assert!(a.tour().is_some());
    }
    a.update(Action::Cancel);
    a.update(Action::Cancel);
    press_if_bound(&mut a, KeyCode::Home);
    a.settle();
    let t = a.tour().unwrap();
    assert_eq!(t.pos, 0, "home restarts the tour");
    assert!(!a.detoured());
    assert_eq!(a.session().log().len(), 0);
    // Previous step: back to exactly the state after the step before.
    key(&mut a, 'n');
    let one = a.session().state_hash();
    key(&mut a, 'n');
    key(&mut a, 'N');
    assert_eq!(a.tour().unwrap().pos, 1);
    assert_eq!(a.session().state_hash(), one);
    // Only quitting leaves (after a yes).
    key(&mut a, 'q');
    assert!(!a.quitting() && a.tour().is_some());
    key(&mut a, 'y');
    assert!(a.quitting());
}

#[test]
fn the_picker_opens_a_shipped_tour() {
    let dir = tempfile::tempdir().unwrap();
    let mut a = app(8, 4).with_options(in_dir(dir.path()));
    key(&mut a, 'a');
    let mine = (a.session().state_hash(), a.session().log().to_vec());
    key(&mut a, 'O');
    assert_eq!(a.context(), Context::Picker);
    let p = a.picker().unwrap();
    let k = p
        .entries
        .iter()
        .position(|e| e.file.starts_with("06-"))
        .unwrap();
    for _ in 0..k {
        press_if_bound(&mut a, KeyCode::Down);
    }
    press_if_bound(&mut a, KeyCode::Enter);
    assert!(a.picker().is_none());
    // Its glass is prepared beside the screen; then the session and the tour are the scenario's.
    assert!(a.jobs().rebuild().is_some());
    assert!(
        a.tour().is_none(),
        "until it is ready the screen shows what it had"
    );
    a.settle();
    let t = a.tour().unwrap();
    assert!(
        t.scenario.name.to_lowercase().contains("amplitude"),
        "{}",
        t.scenario.name
    );
    assert_eq!(a.session().lattice().size(), t.scenario.params.size);
    assert_eq!(*a.session().setup(), t.scenario.setup());
    assert!(a.on_tour());
    assert!(a.status().starts_with("opened \""), "{}", a.status());
    // u has nothing to step back to in the new glass, and says which key brings the old back.
    key(&mut a, 'u');
    assert!(
        a.status()
            .ends_with("(U brings back the session before the new sample)"),
        "{}",
        a.status()
    );
    // U brings back the session the scenario replaced, history and all; ctrl+r the tour again.
    key(&mut a, 'U');
    assert!(a.tour().is_none(), "{}", a.status());
    assert_eq!((a.session().state_hash(), a.session().log().to_vec()), mine);
    assert!(a.status().starts_with("undone"), "{}", a.status());
    a.update(Action::Redo);
    assert!(a.on_tour());
    assert_eq!(*a.session().setup(), a.tour().unwrap().scenario.setup());
}

#[test]
fn esc_then_a_key_typed_fast_is_both_keys() {
    use ratatui::crossterm::event::Event;
    let mut a = app(8, 4);
    key(&mut a, '?');
    // The terminal reports "Esc a" typed fast as Alt+a.
    qmep::tui::run::handle(
        &mut a,
        Event::Key(KeyEvent::new(KeyCode::Char('a'), KeyModifiers::ALT)),
    );
    a.settle();
    assert!(!a.help().is_open(), "esc closed the help");
    assert_eq!(a.session().avalanches().len(), 1, "and a ran an avalanche");
}

#[test]
fn help_scrolls_within_its_bounds() {
    let mut a = app(8, 4);
    key(&mut a, '?');
    a.help().set_max_scroll(12);
    press_if_bound(&mut a, KeyCode::Down);
    press_if_bound(&mut a, KeyCode::Down);
    assert_eq!(a.help().scroll(), 2);
    press_if_bound(&mut a, KeyCode::PageDown);
    assert_eq!(a.help().scroll(), 12);
    press_if_bound(&mut a, KeyCode::PageUp);
    press_if_bound(&mut a, KeyCode::PageUp);
    assert_eq!(a.help().scroll(), 0);
    // Any other key closes it.
    key(&mut a, 'a');
    assert!(!a.help().is_open());
}

#[test]
fn mouse_clicks_reach_every_row_and_the_wheel_zooms() {
    use ratatui::crossterm::event::{Event, MouseButton, MouseEvent, MouseEventKind};
    let mut a = app(8, 4);
    // As the map was drawn: at (1, 1), zoom ×1, so one terminal row holds two lattice rows.
    a.look()
        .set_map_area((ratatui::layout::Rect::new(1, 1, 8, 4), 1, 0, 0));
    let click = |a: &mut App, col, row| {
        qmep::tui::run::handle(
            a,
            Event::Mouse(MouseEvent {
                kind: MouseEventKind::Down(MouseButton::Left),
                column: col,
                row,
                modifiers: KeyModifiers::NONE,
            }),
        );
    };
    click(&mut a, 3, 2);
    assert_eq!(a.look().cursor(), (2, 2));
    click(&mut a, 3, 2);
    assert_eq!(
        a.look().cursor(),
        (2, 3),
        "a second click reaches the lower row"
    );
    click(&mut a, 3, 2);
    assert_eq!(a.look().cursor(), (2, 2));
    let wheel = |a: &mut App, kind| {
        qmep::tui::run::handle(
            a,
            Event::Mouse(MouseEvent {
                kind,
                column: 0,
                row: 0,
                modifiers: KeyModifiers::NONE,
            }),
        );
    };
    wheel(&mut a, MouseEventKind::ScrollUp);
    assert_eq!(a.look().zoom(), 2);
    wheel(&mut a, MouseEventKind::ScrollDown);
    wheel(&mut a, MouseEventKind::ScrollDown);
    assert_eq!(a.look().zoom(), -2);
}

#[test]
fn c_offers_diverging_maps_on_signed_fields() {
    let mut a = app(8, 4);
    assert!(a.look().field().signed());
    let seq = a.theme().palette;
    key(&mut a, 'c');
    assert_eq!(a.theme().palette, seq, "the sequential map is left alone");
    assert!(a.status().contains("purple–orange"), "{}", a.status());
    while a.look().field() != Field::Slips {
        a.update(Action::NextField);
    }
    key(&mut a, 'c');
    assert_ne!(a.theme().palette, seq);
}

#[test]
fn export_writes_every_panel_a_png_and_the_screen() {
    let dir = tempfile::tempdir().unwrap();
    let mut a = app(8, 4).with_options(in_dir(dir.path()));
    key(&mut a, 't');
    key(&mut a, 'r');
    let mut term = ratatui::Terminal::new(ratatui::backend::TestBackend::new(100, 30)).unwrap();
    // The draw keeps the screen for the export.
    let done = term.draw(|f| f.render_widget(&a, f.area())).unwrap();
    assert_eq!(a.last_screen().as_ref(), Some(done.buffer));
    key(&mut a, 'x');
    assert!(a.status().starts_with("exported to"), "{}", a.status());
    assert!(a.status().contains("export-001"), "{}", a.status());
    let d = dir.path().join("export-001");
    for f in [
        "lattice.csv",
        "loop.csv",
        "histograms.csv",
        "distances.csv",
        "avalanches.csv",
        "what_if.csv",
        "screen.txt",
        "screen.ans",
        "view.png",
    ] {
        assert!(d.join(f).exists(), "{f}");
    }
    let lat = std::fs::read_to_string(d.join("lattice.csv")).unwrap();
    assert_eq!(lat.lines().count(), 1 + 64);
    assert!(lat.starts_with("x,y,branch,"), "{lat}");
    let ava = std::fs::read_to_string(d.join("avalanches.csv")).unwrap();
    assert!(ava.starts_with("index,cycle,strain,size,trigger_x,trigger_y"));
    // Read-out amplitudes are the grid's numbers: 0.02, 0.04, 0.06, 0.08.
    let dist = std::fs::read_to_string(d.join("distances.csv")).unwrap();
    let eps: Vec<&str> = dist
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(4).unwrap())
        .collect();
    assert_eq!(eps, ["0.02", "0.04", "0.06", "0.08"]);
    let screen = std::fs::read_to_string(d.join("screen.txt")).unwrap();
    assert!(screen.contains("stress–strain loop"), "{screen}");
    let ans = std::fs::read_to_string(d.join("screen.ans")).unwrap();
    assert!(ans.contains("\x1b[") && ans.contains("stress–strain loop"));
    let png = std::fs::read(d.join("view.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
}

#[test]
fn a_read_out_grows_point_by_point_at_the_pace() {
    use std::time::{Duration, Instant};
    let mut a = app(8, 4);
    a.update(Action::Sim(Step::SetReadout {
        max: 0.08,
        points: 6,
    }));
    // 1 point per second: one tick starts the sweep and finishes its first point (8×8 is fast),
    // then the explorer waits for the pace, however much time a slice has.
    for _ in 0..qmep::tui::app::SPEEDS.len() {
        a.update(Action::Slower);
    }
    assert_eq!(a.play().rate(), 1);
    a.update(Action::Sim(Step::Readout));
    let t0 = Instant::now();
    a.tick(Duration::from_secs(5), t0);
    assert_eq!(a.session().progress(), Some((1, Some(6))));
    a.tick(Duration::from_secs(5), t0 + Duration::from_millis(500));
    assert_eq!(
        a.session().progress(),
        Some((1, Some(6))),
        "not before its time"
    );
    let w = a.wait(t0 + Duration::from_millis(500)).unwrap();
    assert!(
        w > Duration::from_millis(400) && w <= Duration::from_millis(500),
        "{w:?}"
    );
    a.tick(Duration::from_secs(5), t0 + Duration::from_millis(1001));
    assert_eq!(a.session().progress(), Some((2, Some(6))));
    // The progress line says the point and the pace, and how to change it.
    let (label, frac) = qmep::tui::view::progress::progress(&a).unwrap();
    assert!(label.contains("point 3 of 6 at 1/s (>/< pace)"), "{label}");
    assert!(frac.is_some_and(|f| (f - 2.0 / 6.0).abs() < 1e-9));
    // Faster: the next point comes sooner; max: no waiting at all.
    a.update(Action::Faster);
    assert!(a.status().starts_with("pace 2/s"), "{}", a.status());
    for _ in 0..qmep::tui::app::SPEEDS.len() {
        a.update(Action::Faster);
    }
    assert_eq!(a.play().rate(), 0);
    a.tick(Duration::from_secs(5), t0 + Duration::from_millis(1002));
    assert!(
        !a.session().busy(),
        "at max the sweep runs to its end within a long slice"
    );
    assert_eq!(a.session().readouts()[0].points.len(), 6);
    // Paced or not, the points are the same: only when they come changes.
    let mut b = app(8, 4);
    b.update(Action::Sim(Step::SetReadout {
        max: 0.08,
        points: 6,
    }));
    b.update(Action::Sim(Step::Readout));
    b.settle();
    assert_eq!(
        b.session().readouts()[0].points,
        a.session().readouts()[0].points
    );
    assert_eq!(b.session().state_hash(), a.session().state_hash());
}

#[test]
fn a_new_sample_from_inside_is_recorded_in_the_saved_scenario() {
    let dir = tempfile::tempdir().unwrap();
    let mut a = app(8, 4).with_options(in_dir(dir.path()));
    key(&mut a, ']');
    key(&mut a, 'a');
    // S: another seed. The glass is prepared beside the screen; the protocol settings stay.
    key(&mut a, 'S');
    assert_eq!(a.prompt().unwrap().kind, qmep::tui::app::PromptKind::Seed);
    type_in(&mut a, "11");
    a.update(Action::Type(Typed::Enter));
    assert!(a.prompt().is_none());
    assert!(a.jobs().rebuild().is_some(), "prepared in the background");
    a.settle();
    assert!(
        a.status().starts_with("new sample: 8×8, seed 11"),
        "{}",
        a.status()
    );
    assert_eq!(a.session().setup().seed, 11);
    assert!((a.session().protocol().amplitude - 0.035).abs() < 1e-12);
    assert!(
        a.session().log().is_empty(),
        "a new glass starts a new record"
    );
    // L: another size; a bad one is refused in the prompt, which keeps the text.
    key(&mut a, 'L');
    type_in(&mut a, "3");
    a.update(Action::Type(Typed::Enter));
    let p = a.prompt().unwrap();
    assert_eq!(p.text, "3");
    assert!(
        p.error.as_deref().unwrap().contains("from 4 to 256"),
        "{p:?}"
    );
    a.update(Action::Type(Typed::Clear));
    type_in(&mut a, "12");
    a.update(Action::Type(Typed::Enter));
    a.settle();
    assert_eq!(a.session().lattice().size(), 12);
    assert_eq!(
        a.look().cursor(),
        (6, 6),
        "the cursor moves to the new centre"
    );
    // G: another preparation; nonsense is refused.
    key(&mut a, 'G');
    type_in(&mut a, "very old");
    a.update(Action::Type(Typed::Enter));
    assert!(
        a.prompt()
            .as_ref()
            .unwrap()
            .error
            .as_deref()
            .unwrap()
            .contains("not a preparation")
    );
    a.update(Action::Type(Typed::Clear));
    type_in(&mut a, "fresh");
    a.update(Action::Type(Typed::Enter));
    a.settle();
    assert_eq!(a.session().setup().preparation, Preparation::Fresh);
    // Steps on the new sample, then save: the file holds the new sample and replays exactly.
    key(&mut a, '3');
    let hash = a.session().state_hash();
    key(&mut a, 's');
    let saved = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.to_string_lossy().ends_with(".run.ron"))
        .expect("a saved scenario");
    let sc = Scenario::load(&saved).unwrap();
    let setup = sc.setup();
    assert_eq!(
        (setup.seed, setup.params.size, setup.preparation),
        (11, 12, Preparation::Fresh)
    );
    let rep = qmep::scenario::replay(&sc).unwrap();
    assert_eq!(rep.divergence, None);
    let mut b = Session::new(sc.setup()).unwrap();
    for d in sc.actions.clone() {
        b.apply(d).unwrap();
    }
    assert_eq!(b.state_hash(), hash);
    // Esc while a new glass is prepared keeps the sample on screen.
    a.update(Action::NewSample(qmep::tui::action::SampleChange::Seed(12)));
    a.update(Action::Cancel);
    assert!(a.jobs().rebuild().is_none());
    assert!(a.status().contains("stopped preparing"), "{}", a.status());
    assert_eq!(a.session().setup().seed, 11);
}

#[test]
fn a_new_sample_in_a_tour_is_a_detour() {
    let mut a = tour("01-first-plastic-event.ron");
    key(&mut a, 'n');
    let at = a.session().state_hash();
    let seed = a.session().setup().seed;
    a.update(Action::NewSample(qmep::tui::action::SampleChange::Seed(
        seed + 1,
    )));
    a.settle();
    assert!(a.tour().is_some() && a.detoured(), "{}", a.status());
    assert!(a.status().contains("goes back to it"), "{}", a.status());
    // n rebuilds the tour's own glass and steps.
    key(&mut a, 'n');
    assert!(!a.detoured());
    assert_eq!(a.session().setup().seed, seed);
    assert_eq!(a.session().state_hash(), at);
    // Even at the tour's start: Home on another sample goes back to the tour's glass.
    a.update(Action::NewSample(qmep::tui::action::SampleChange::Seed(
        seed + 1,
    )));
    a.settle();
    press_if_bound(&mut a, KeyCode::Home);
    a.settle();
    assert_eq!(a.session().setup().seed, seed);
    assert_eq!(a.tour().unwrap().pos, 0);
}

#[test]
fn undo_gives_back_the_trained_glass_after_a_new_sample() {
    // The trial of issue 24: t, G fresh, then undo; the trained glass was gone.
    let mut a = app(8, 4);
    key(&mut a, 't');
    key(&mut a, 'r');
    let trained = (
        a.session().state_hash(),
        a.session().log().to_vec(),
        a.session().readouts().len(),
        a.session().curve().len(),
    );
    key(&mut a, 'G');
    type_in(&mut a, "fresh");
    a.update(Action::Type(Typed::Enter));
    a.settle();
    assert_eq!(a.session().setup().preparation, Preparation::Fresh);
    key(&mut a, 'S');
    type_in(&mut a, "11");
    a.update(Action::Type(Typed::Enter));
    a.settle();
    assert_eq!(a.session().setup().seed, 11);
    assert_eq!(a.undo_depth(), (2, 0));
    // U twice: the fresh glass, then the trained one with its whole history.
    key(&mut a, 'U');
    assert_eq!(a.session().setup().preparation, Preparation::Fresh);
    key(&mut a, 'U');
    let back = (
        a.session().state_hash(),
        a.session().log().to_vec(),
        a.session().readouts().len(),
        a.session().curve().len(),
    );
    assert_eq!(back, trained);
    assert_eq!(a.undo_depth(), (0, 2));
    let again = a.status().to_string();
    key(&mut a, 'U');
    assert!(
        a.status().starts_with("nothing to undo"),
        "{again} / {}",
        a.status()
    );
    // The history is whole: it rewinds and replays like before.
    key(&mut a, 'u');
    assert!(a.session().ticks() > 0);
    // Redo goes forward again.
    a.update(Action::Redo);
    assert_eq!(a.session().setup().preparation, Preparation::Fresh);
    assert_eq!(a.undo_depth(), (1, 1));
}

#[test]
fn absurd_requests_ask_first_with_the_estimated_time() {
    let mut a = app(8, 4);
    key(&mut a, '3');
    // g 1e9: about a billion cycles; it asks, says how long, and n runs nothing.
    key(&mut a, 'g');
    type_in(&mut a, "1e9");
    a.update(Action::Type(Typed::Enter));
    assert!(a.prompt().is_none());
    let q = a.question().expect("it asks").text.clone();
    assert!(q.contains("999999999 cycles at 8×8 take about"), "{q}");
    assert!(!q.contains("  "), "one space between words: {q}");
    assert!(
        ["minutes", "hours", "days", "years"]
            .iter()
            .any(|u| q.contains(u)),
        "{q}"
    );
    key(&mut a, 'n');
    assert!(!a.session().busy() && a.session().cycle() == 1);
    // A 150: valid for the engine at this λ? If so it asks; the yes sets it.
    key(&mut a, 'A');
    type_in(&mut a, "0.5");
    a.update(Action::Type(Typed::Enter));
    let q = a
        .question()
        .expect("far beyond the physical range")
        .text
        .clone();
    assert!(q.contains("far beyond anything physical"), "{q}");
    assert!(q.contains("One cycle at it takes about"), "{q}");
    assert!(!q.contains("  "), "one space between words: {q}");
    key(&mut a, 'y');
    assert_eq!(a.session().protocol().amplitude, 0.5);
    // A yes lets through that request only: the next absurd one asks again.
    key(&mut a, 'A');
    type_in(&mut a, "0.6");
    a.update(Action::Type(Typed::Enter));
    assert!(a.question().is_some());
    press_if_bound(&mut a, KeyCode::Esc);
    assert_eq!(a.session().protocol().amplitude, 0.5);
    // Ordinary requests do not ask.
    key(&mut a, 'A');
    type_in(&mut a, "0.04");
    a.update(Action::Type(Typed::Enter));
    assert!(a.question().is_none());
    a.update(Action::JumpToCycle(5));
    a.settle();
    assert!(a.question().is_none());
    assert_eq!(a.session().cycle(), 5);
}

#[test]
fn n_pauses_play_and_no_caption_is_skipped() {
    // The trial of issue 24: in tour 02, n a space n jumped from step 1 to step 3.
    let mut a = tour("02-elastic-limit-cycle.ron");
    key(&mut a, 'n');
    assert_eq!(a.tour().unwrap().pos, 1);
    key(&mut a, 'a');
    assert!(a.detoured());
    a.update(Action::TogglePlay);
    assert!(a.play().playing());
    key(&mut a, 'n');
    assert!(!a.play().playing(), "n pauses play");
    // Back on the tour where it was, caption 1 on screen, and nothing plays on.
    let t0 = std::time::Instant::now();
    for k in 0..50 {
        a.tick(
            std::time::Duration::from_millis(50),
            t0 + std::time::Duration::from_secs(k),
        );
    }
    assert!(a.on_tour());
    assert_eq!(a.tour().unwrap().pos, 1);
    assert_eq!(a.caption().unwrap().at, 1);
    // While the tour plays, n pauses it at the step it reached.
    a.update(Action::TogglePlay);
    a.tick(
        std::time::Duration::from_secs(5),
        t0 + std::time::Duration::from_secs(100),
    );
    key(&mut a, 'n');
    assert!(!a.play().playing());
    a.settle();
    let pos = a.tour().unwrap().pos;
    assert_eq!(pos, 2, "one step, then paused");
    // At the end of the tour, space does not leave it (no avalanches played), n says it is over.
    while !a.tour().unwrap().finished() {
        key(&mut a, 'n');
    }
    a.update(Action::TogglePlay);
    assert!(!a.play().playing());
    assert!(a.status().starts_with("the tour is over"), "{}", a.status());
    key(&mut a, 'n');
    assert!(a.on_tour());
}

#[test]
fn a_forward_jump_after_a_rewind_goes_back_into_the_history_and_esc_undoes_a_rewind() {
    let mut a = app(8, 4);
    a.update(Action::JumpToCycle(30));
    a.settle();
    let at30 = a.session().state_hash();
    a.update(Action::JumpToCycle(3));
    a.settle();
    assert_eq!(a.session().cycle(), 3);
    // g 20 goes forward into the history the rewind left, from its nearest checkpoint: the
    // state is the one a run to cycle 20 gives, and the log still ends at cycle 30's step.
    a.update(Action::JumpToCycle(20));
    assert!(
        a.status().starts_with("forward to the end of cycle 20"),
        "{}",
        a.status()
    );
    a.settle();
    assert_eq!(a.session().cycle(), 20);
    let mut fresh = Session::new(*a.session().setup()).unwrap();
    fresh.run(Step::Cycles(20)).unwrap();
    assert_eq!(a.session().lattice().hash(), fresh.lattice().hash());
    a.update(Action::JumpToCycle(30));
    a.settle();
    assert_eq!(a.session().state_hash(), at30);
    // Esc during a rewind returns to where it started, not to a state on the way.
    a.update(Action::JumpToCycle(1));
    assert!(a.session().busy() || a.session().cycle() == 1);
    if a.session().busy() {
        a.update(Action::Cancel);
        assert_eq!(a.session().state_hash(), at30, "{}", a.status());
        assert!(
            a.status().contains("back where it started"),
            "{}",
            a.status()
        );
    }
    // An own step makes the kept history stale: forward is simulated again.
    a.update(Action::JumpToCycle(2));
    a.settle();
    key(&mut a, 'a');
    a.update(Action::JumpToCycle(5));
    assert!(!a.status().starts_with("forward"), "{}", a.status());
    a.settle();
    assert_eq!(a.session().cycle(), 5);
}

#[test]
fn step_back_says_where_it_goes() {
    let mut a = app(8, 4);
    key(&mut a, 'u');
    assert!(
        a.status().starts_with("already at the prepared glass"),
        "{}",
        a.status()
    );
    key(&mut a, 'e');
    key(&mut a, 'u');
    assert!(
        a.status().starts_with("back to the prepared glass"),
        "{}",
        a.status()
    );
    key(&mut a, 'a');
    key(&mut a, 'a');
    key(&mut a, 'u');
    assert!(
        a.status()
            .starts_with("back to the end of the previous avalanche"),
        "{}",
        a.status()
    );
}

#[test]
fn a_step_brings_on_screen_what_it_fills() {
    // A pinned reference is seen on the Δℓ map, a read-out on the distances panel: each comes
    // on screen when the step starts, whatever was shown before.
    let mut a = app(8, 4);
    assert_eq!(a.look().field(), Field::Branch);
    key(&mut a, 'b');
    assert_eq!(a.look().field(), Field::Delta, "{}", a.status());
    assert_ne!(a.look().view(), View::Distances);
    key(&mut a, 'r');
    a.settle();
    assert_eq!(a.look().view(), View::Distances, "{}", a.status());
    // The teacher's own choice stands until the next such step.
    a.update(Action::NextView);
    a.update(Action::NextField);
    key(&mut a, '3');
    a.settle();
    assert_ne!(a.look().view(), View::Distances);
    assert_ne!(a.look().field(), Field::Delta);
}
