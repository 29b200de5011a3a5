//! Going back by pointing: a click on a row of the avalanche log or a point of the stress–strain
//! loop goes there through the rewind `u` uses (the state equals a replay cut at that tick, and
//! the cut history replays exactly).

use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::crossterm::event::{Event, KeyModifiers, MouseButton, MouseEvent, MouseEventKind};

use qmep::session::{Session, Step};
use qmep::tui::app::nearest_loop_point;
use qmep::tui::{Action, App, View};

use crate::common::tui::app;

fn draw(a: &App, w: u16, h: u16) -> String {
    let mut t = Terminal::new(TestBackend::new(w, h)).unwrap();
    t.draw(|f| f.render_widget(a, f.area())).unwrap();
    qmep::tui::run::buffer_text(t.backend().buffer())
}

fn click(a: &mut App, column: u16, row: u16) {
    qmep::tui::run::handle(
        a,
        Event::Mouse(MouseEvent {
            kind: MouseEventKind::Down(MouseButton::Left),
            column,
            row,
            modifiers: KeyModifiers::NONE,
        }),
    );
    a.settle();
}

/// The session replayed from its own log, and the same glass cut at tick `t` by a rewind.
fn check_exact(a: &App, t: u64, before: &Session) {
    let s = a.session();
    let mut replay = Session::new(*s.setup()).unwrap();
    for d in s.log().to_vec() {
        replay.apply(d).unwrap();
    }
    assert_eq!(
        replay.state_hash(),
        s.state_hash(),
        "the cut history replays"
    );
    let mut cut = before.clone();
    cut.rewind_to_tick(t).unwrap();
    assert_eq!(cut.state_hash(), s.state_hash(), "as `u` would have cut it");
    assert_eq!(s.ticks(), t);
}

fn with_avalanches() -> App {
    let mut a = app(16, 6);
    a.update(Action::Sim(Step::Cycles(2)));
    a.settle();
    assert!(a.session().avalanches().len() >= 4, "a few avalanches");
    a
}

#[test]
fn a_click_on_a_log_row_goes_to_the_end_of_that_avalanche() {
    let mut a = with_avalanches();
    a.update(Action::NextView);
    a.update(Action::NextView);
    assert_eq!(a.look().view(), View::Log);
    let screen = draw(&a, 110, 34);
    let rows = a.targets().log_rows().expect("the log was drawn");
    let av = a.session().avalanches().to_vec();
    let all = a.session().avalanche_count();
    // The third row: the third newest avalanche, its number in the first column.
    let line = screen.lines().nth(rows.y as usize + 2).unwrap();
    let number = all - 2;
    assert!(
        line[line.char_indices().nth(rows.x as usize).unwrap().0..]
            .trim_start()
            .starts_with(&number.to_string()),
        "{line}"
    );
    let target = av[av.len() - 3];
    let before = a.session().clone();
    click(&mut a, rows.x + 1, rows.y + 2);
    assert!(
        a.status().starts_with(&format!(
            "back to the end of avalanche #{number}, {} slip",
            target.size
        )),
        "{}",
        a.status()
    );
    check_exact(&a, target.tick, &before);
    assert_eq!(a.session().avalanches().len(), av.len() - 2);
    // The newest row now is that avalanche: a click there says so and does nothing.
    draw(&a, 110, 34);
    let t = a.session().ticks();
    click(&mut a, rows.x + 1, rows.y);
    assert!(a.status().starts_with("already at"), "{}", a.status());
    assert_eq!(a.session().ticks(), t);
    // A row below the last avalanche, and the log once another panel took its place: nothing.
    click(&mut a, rows.x + 1, rows.y + 30);
    assert_eq!(a.session().ticks(), t);
    a.update(Action::NextView);
    draw(&a, 110, 34);
    assert!(a.targets().log_rows().is_none(), "the graph took its place");
    click(&mut a, rows.x + 1, rows.y + 1);
    assert_eq!(a.session().ticks(), t, "a panel not drawn is no target");
    // `g` forward goes through what the rewind left.
    a.update(Action::JumpToCycle(2));
    a.settle();
    assert_eq!(a.session().state_hash(), before.state_hash());
}

#[test]
fn a_click_on_a_loop_point_goes_to_its_tick() {
    let mut a = with_avalanches();
    draw(&a, 110, 34);
    let l = a.targets().loop_area().expect("the loop was drawn");
    let mut points = a.session().curve().to_vec();
    let here = a.session().ticks();
    // A point of the current cycle halfway through the curve, and the cell it is drawn in.
    let p = points[points.len() / 2];
    let col = l.area.x + ((p.strain - l.x.0) / (l.x.1 - l.x.0) * l.area.width as f64) as u16;
    let row = l.area.y + ((l.y.1 - p.stress) / (l.y.1 - l.y.0) * l.area.height as f64) as u16;
    let lat = a.session().lattice();
    points.push(qmep::session::LoopPoint {
        strain: lat.strain(),
        stress: lat.macro_stress(),
        cycle: a.session().cycle(),
        tick: here,
    });
    let want = nearest_loop_point(&l, &points, col, row).expect("a point under the click");
    assert!(
        (want.strain - p.strain).abs() <= (l.x.1 - l.x.0) * 4.0 / l.area.width as f64,
        "the nearest is near: {want:?} {p:?}"
    );
    assert!(want.tick < here);
    let before = a.session().clone();
    click(&mut a, col, row);
    assert!(a.status().starts_with("back to ε = "), "{}", a.status());
    check_exact(&a, want.tick, &before);
    // A cell of the plot far from the curve: said, nothing moves.
    draw(&a, 110, 34);
    let l = a.targets().loop_area().unwrap();
    let t = a.session().ticks();
    let pts = a.session().curve().to_vec();
    let empty = (l.area.top()..l.area.bottom())
        .flat_map(|r| (l.area.left()..l.area.right()).map(move |c| (c, r)))
        .find(|&(c, r)| nearest_loop_point(&l, &pts, c, r).is_none())
        .expect("the loop does not fill its plot");
    click(&mut a, empty.0, empty.1);
    assert!(
        a.status().starts_with("no point of the loop there"),
        "{}",
        a.status()
    );
    assert_eq!(a.session().ticks(), t);
}

#[test]
fn clicks_go_nowhere_while_a_popup_is_open_or_a_step_runs() {
    let mut a = with_avalanches();
    a.update(Action::NextView);
    a.update(Action::NextView);
    draw(&a, 110, 34);
    let rows = a.targets().log_rows().unwrap();
    let t = a.session().ticks();
    a.update(Action::ToggleHelp);
    draw(&a, 110, 34);
    a.update(Action::Click(rows.x + 1, rows.y + 2));
    assert_eq!(a.session().ticks(), t, "the help is open");
    a.update(Action::ToggleHelp);
    draw(&a, 110, 34);
    a.update(Action::Sim(Step::Cycles(50)));
    assert!(a.session().busy());
    a.update(Action::Click(rows.x + 1, rows.y + 2));
    assert!(a.status().contains("esc stops it"), "{}", a.status());
    a.update(Action::Cancel);
}
