//! Play by whole cycles at a strain rate (issue 24 item 7): `y` sets ε̇, space plays, the clock
//! paces the cycles (drawn as they go), `<` `>` halve and double it, esc and space stop it, and
//! what it ran replays exactly. The clock is driven here with made-up instants, so every test
//! is deterministic and takes no wall time.

use std::time::{Duration, Instant};

use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::crossterm::event::{KeyCode, KeyEvent};

use qmep::session::{Session, Step};
use qmep::tui::action::Typed;
use qmep::tui::{Action, App, Context, Keymap};

use crate::common::tui::app;

fn screen(app: &App, w: u16, h: u16) -> String {
    let mut t = Terminal::new(TestBackend::new(w, h)).unwrap();
    t.draw(|f| f.render_widget(app, f.area())).unwrap();
    qmep::tui::run::buffer_text(t.backend().buffer())
}

/// `y`, the text, Enter: through the keymap and `update`, as the terminal would (no settling:
/// play by cycles works on the clock the test drives).
fn set_rate(a: &mut App, text: &str) {
    let km = a.keymap().clone();
    let press = |a: &mut App, k: KeyEvent| {
        let act = km.lookup(a.context(), k).expect("the key does something");
        a.update(act);
    };
    press(a, KeyEvent::from(KeyCode::Char('y')));
    assert_eq!(a.context(), Context::Prompt);
    for c in text.chars() {
        press(a, KeyEvent::from(KeyCode::Char(c)));
    }
    press(a, KeyEvent::from(KeyCode::Enter));
}

/// Ticks every 50 ms of the clock from `from` to `to` seconds after `t0` (each tick may use
/// up to `budget` of real time).
fn play(a: &mut App, t0: Instant, from: f64, to: f64, budget: Duration) {
    let mut t = from;
    while t <= to + 1e-9 {
        a.tick(budget, t0 + Duration::from_secs_f64(t));
        t += 0.05;
    }
}

const LONG: Duration = Duration::from_secs(5);

#[test]
fn y_maps_to_the_rate_prompt_and_the_help_lists_it() {
    let km = Keymap::default();
    assert_eq!(
        km.lookup(Context::Main, KeyEvent::from(KeyCode::Char('y'))),
        Some(Action::PromptPlayRate)
    );
    assert!(
        km.help()
            .iter()
            .any(|(_, k, d)| k == "y" && d.contains("strain rate"))
    );
}

#[test]
fn cycles_go_at_the_strain_rate_and_pause_where_they_are() {
    // ε_T = 0.03: a cycle is 0.12 of strain, so 0.12 a second is one cycle a second.
    let mut a = app(16, 4);
    set_rate(&mut a, "0.12");
    assert!(a.play().playing());
    assert_eq!(a.play().strain_rate(), Some(0.12));
    assert!(
        a.status()
            .starts_with("playing cycles at ε̇ 0.120/s, 1.00 cycles/s"),
        "{}",
        a.status()
    );
    let t0 = Instant::now();
    // The strain goes by engine events (a slip, a quarter's end) and is at most one event
    // ahead of the clock. A third of a second: past +ε_T (quarter 1, or already at the zero
    // that ends it when the way back is elastic), not further.
    let at = |a: &App| (a.session().cycle(), a.session().quarter());
    play(&mut a, t0, 0.0, 0.3, LONG);
    assert!(matches!(at(&a), (0, 1 | 2)), "{:?}", at(&a));
    assert!(a.session().busy(), "mid-cycle: the command runs on");
    // It waits for the clock: the next event is due later, not now.
    assert!(a.wait(t0 + Duration::from_secs_f64(0.3)).unwrap() > Duration::ZERO);
    play(&mut a, t0, 0.35, 2.3, LONG);
    assert!(matches!(at(&a), (2, 1 | 2)), "{:?}", at(&a));
    play(&mut a, t0, 2.35, 10.05, LONG);
    assert!(matches!(at(&a), (10, 0 | 1)), "{:?}", at(&a));
    // The status says the rate; the engine keeps up, so nothing about falling behind.
    let s = screen(&a, 120, 40);
    assert!(s.contains("PLAYING ε̇ 0.120/s, 1.00 cycles/s │"), "{s}");
    // One command a cycle here (a second's worth), each recorded whole.
    let log = a.session().log().to_vec();
    assert!(log.iter().all(|d| d.step == Step::Cycles(1)), "{log:?}");
    // Space pauses at once, mid-cycle: the part that ran is recorded and replays exactly.
    play(&mut a, t0, 10.1, 10.4, LONG);
    a.update(Action::TogglePlay);
    assert!(!a.play().playing() && !a.session().busy());
    assert!(
        a.status().starts_with("paused at cycle 10, ε = "),
        "{}",
        a.status()
    );
    assert!(matches!(at(&a), (10, 1 | 2)), "{:?}", at(&a));
    let d = *a.session().log().last().unwrap();
    assert!(d.units.is_some(), "{d:?}");
    let mut b = Session::new(*a.session().setup()).unwrap();
    for d in a.session().log() {
        b.apply(*d).unwrap();
    }
    assert_eq!(b.state_hash(), a.session().state_hash());
    // Nothing runs on after the pause.
    let paused = a.session().state_hash();
    play(&mut a, t0, 10.45, 11.0, LONG);
    assert_eq!(a.session().state_hash(), paused);
}

#[test]
fn many_cycles_a_second_log_one_command_a_second() {
    // 12 a second at ε_T 0.03: 100 cycles a second, in commands of 100 cycles.
    let mut a = app(16, 4);
    set_rate(&mut a, "12");
    let t0 = Instant::now();
    play(&mut a, t0, 0.0, 3.0, LONG);
    let c = a.session().cycle();
    assert!((299..=301).contains(&c), "{c} cycles after 3 s");
    let log = a.session().log();
    assert!(log.len() <= 4, "{log:?}");
    assert!(log.iter().all(|d| d.step == Step::Cycles(100)), "{log:?}");
    // Esc stops it like any step; what ran replays.
    a.update(Action::Cancel);
    assert!(!a.play().playing() && !a.session().busy());
    let mut b = Session::new(*a.session().setup()).unwrap();
    for d in a.session().log() {
        b.apply(*d).unwrap();
    }
    assert_eq!(b.state_hash(), a.session().state_hash());
}

#[test]
fn a_slow_engine_plays_as_fast_as_it_can_and_says_so() {
    // Budget zero: one engine event a slice, far behind 100 cycles a second.
    let mut a = app(16, 4);
    set_rate(&mut a, "12");
    let t0 = Instant::now();
    play(&mut a, t0, 0.0, 2.0, Duration::ZERO);
    let label = a.play().label_at(0.03);
    assert!(label.contains("(does "), "{label}");
    let s = screen(&a, 120, 40);
    assert!(s.contains("(does "), "{s}");
}

#[test]
fn faster_and_slower_double_and_halve_the_rate() {
    let mut a = app(16, 4);
    set_rate(&mut a, "0.12");
    a.update(Action::Faster);
    assert_eq!(a.play().strain_rate(), Some(0.24));
    assert_eq!(a.status(), "play by cycles at ε̇ 0.240/s, 2.00 cycles/s");
    a.update(Action::Slower);
    a.update(Action::Slower);
    assert_eq!(a.play().strain_rate(), Some(0.06));
    for _ in 0..30 {
        a.update(Action::Slower);
    }
    assert_eq!(a.play().strain_rate(), Some(1e-4));
}

#[test]
fn absurd_rates_are_refused_in_the_prompt_and_0_plays_avalanches() {
    let mut a = app(16, 4);
    set_rate(&mut a, "1e9");
    let p = a.prompt().expect("the prompt stays open");
    let e = p.error.clone().unwrap();
    assert!(
        e.contains("from 0.0001 to 100 a second") && e.contains("faster than any lattice runs"),
        "{e}"
    );
    assert!(!a.play().playing());
    // Clear it and type 0: play by avalanches.
    a.update(Action::Type(Typed::Clear));
    a.update(Action::Type(Typed::Char('0')));
    a.update(Action::Type(Typed::Enter));
    assert!(a.prompt().is_none());
    assert_eq!(a.play().strain_rate(), None);
    assert!(
        a.status().contains("plays avalanches again"),
        "{}",
        a.status()
    );
}

#[test]
fn snapshot_play_by_cycles_at_80x24() {
    let mut a = app(16, 4);
    // The prompt, with what Enter would do.
    a.update(Action::PromptPlayRate);
    for c in "0.06".chars() {
        a.update(Action::Type(Typed::Char(c)));
    }
    insta::assert_snapshot!("play_rate_prompt_80x24", screen(&a, 80, 24));
    a.update(Action::Type(Typed::Enter));
    play(&mut a, Instant::now(), 0.0, 2.2, LONG);
    insta::assert_snapshot!("play_by_cycles_80x24", screen(&a, 80, 24));
}
