//! Going back by pointing or by searching: a click on a row of the avalanche log or a point of
//! the stress–strain loop, or a match of `/` ("largest avalanche", "most slips", "limit", words
//! of a row), goes there through the rewind `u` uses (the state equals the session cut at that
//! tick, and the cut history replays exactly); `;` and `,` visit the other matches.

use ratatui::Terminal;
use ratatui::backend::TestBackend;
use ratatui::crossterm::event::{
    Event, KeyCode, KeyEvent, KeyModifiers, MouseButton, MouseEvent, MouseEventKind,
};

use qmep::session::{Session, Step};
use qmep::tui::action::Typed;
use qmep::tui::app::nearest_loop_point;
use qmep::tui::{Action, App, Context, Keymap, View};

use crate::common::tui::{app, key};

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

fn type_text(a: &mut App, text: &str) {
    for c in text.chars() {
        a.update(Action::Type(Typed::Char(c)));
    }
}

fn search(a: &mut App, text: &str) {
    key(a, '/');
    assert_eq!(a.context(), Context::Prompt);
    type_text(a, text);
    a.update(Action::Type(Typed::Enter));
    a.settle();
}

#[test]
fn the_search_keys_are_bound() {
    let km = Keymap::default();
    let k = |c| km.lookup(Context::Main, KeyEvent::from(KeyCode::Char(c)));
    assert_eq!(k('/'), Some(Action::PromptSearch));
    assert_eq!(k(';'), Some(Action::NextMatch(1)));
    assert_eq!(k(','), Some(Action::NextMatch(-1)));
    let help = km.help();
    assert!(
        help.iter()
            .any(|(g, keys, d)| *g == "time" && keys == "/" && d.starts_with("search the log"))
    );
}

#[test]
fn slash_goes_to_the_largest_avalanche_and_semicolon_to_the_next() {
    let mut a = with_avalanches();
    let end = a.session().clone();
    let av = end.avalanches().to_vec();
    let first = end.avalanche_count() - av.len() as u64 + 1;
    // Largest first, the earlier of two as large first.
    let mut order: Vec<usize> = (0..av.len()).collect();
    order.sort_by(|&i, &j| av[j].size.cmp(&av[i].size).then(i.cmp(&j)));
    key(&mut a, '/');
    type_text(&mut a, "Largest  avalanche");
    let s = draw(&a, 110, 34);
    let flat = s.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(
        flat.contains(&format!(
            "enter: go to the end of avalanche #{}, {} slip",
            first + order[0] as u64,
            av[order[0]].size
        )),
        "{s}"
    );
    insta::assert_snapshot!("search_prompt_80x24", draw(&a, 80, 24));
    // At 110×34 there is room for the loop and a lower panel: the log becomes the lower one.
    draw(&a, 110, 34);
    a.update(Action::Type(Typed::Enter));
    a.settle();
    assert_eq!(a.prompt(), None);
    assert_eq!(a.look().view(), View::Log, "the log shows the match");
    assert!(
        a.status()
            .contains(&format!("match 1/{} for largest avalanche", av.len())),
        "{}",
        a.status()
    );
    let at = |a: &App, i: usize| {
        let mut cut = end.clone();
        cut.rewind_to_tick(av[i].tick).unwrap();
        assert_eq!(a.session().state_hash(), cut.state_hash(), "avalanche {i}");
    };
    at(&a, order[0]);
    // ; the next largest (forward or back through what the rewinds left), , back again, and
    // , once more wraps to the smallest.
    key(&mut a, ';');
    at(&a, order[1]);
    assert!(a.status().contains("match 2/"), "{}", a.status());
    key(&mut a, ',');
    at(&a, order[0]);
    key(&mut a, ',');
    at(&a, *order.last().unwrap());
    // The cut history replays exactly.
    let s = a.session();
    let mut replay = Session::new(*s.setup()).unwrap();
    for d in s.log().to_vec() {
        replay.apply(d).unwrap();
    }
    assert_eq!(replay.state_hash(), s.state_hash());
}

#[test]
fn the_limit_most_slips_words_and_nothing() {
    let mut a = app(16, 6);
    key(&mut a, ';');
    assert!(a.status().starts_with("no search yet"), "{}", a.status());
    a.update(Action::Sim(Step::UntilLimitCycle));
    a.settle();
    let end = a.session().clone();
    let (begins, found, _) = end.limit_cycles().expect("a limit cycle");
    search(&mut a, "limit");
    assert_eq!(a.session().ticks(), end.cycle_tick(begins).unwrap());
    assert_eq!(a.session().cycle(), begins);
    assert!(
        a.status().contains(&format!(
            "where the limit cycle begins (period {}, found at the end of cycle {found})",
            found - begins
        )),
        "{}",
        a.status()
    );
    // Most slips: the cycle whose avalanches slipped most, at its last avalanche.
    let av = end.avalanches().to_vec();
    let mut per = std::collections::BTreeMap::<u64, (u64, u64)>::new();
    for x in &av {
        let e = per.entry(x.cycle).or_default();
        *e = (e.0 + x.size, x.tick);
    }
    let most = per.values().map(|v| v.0).max().unwrap();
    let (_, &(_, tick)) = per.iter().find(|(_, v)| v.0 == most).unwrap();
    search(&mut a, "most slips");
    assert_eq!(a.session().ticks(), tick, "{}", a.status());
    assert!(
        a.status().contains(&format!(", {most} slip")),
        "{}",
        a.status()
    );
    // Words of a row: the first avalanche of cycle 1 in the log.
    if let Some(x) = av.iter().find(|x| x.cycle == 1) {
        search(&mut a, "cycle 1");
        assert_eq!(a.session().ticks(), x.tick, "{}", a.status());
    }
    // Nothing found: the prompt stays open and says so; nothing moves.
    let t = a.session().ticks();
    key(&mut a, '/');
    type_text(&mut a, "size 99999");
    let s = draw(&a, 110, 34);
    assert!(s.contains("no row of the log matches"), "{s}");
    a.update(Action::Type(Typed::Enter));
    let p = a.prompt().expect("the prompt stays");
    assert!(
        p.error
            .as_deref()
            .unwrap_or("")
            .starts_with("no row of the log matches \"size 99999\""),
        "{p:?}"
    );
    a.update(Action::Type(Typed::Clear));
    a.update(Action::Type(Typed::Enter));
    assert!(
        a.prompt()
            .unwrap()
            .error
            .as_deref()
            .unwrap_or("")
            .starts_with("type what to find"),
        "{:?}",
        a.prompt()
    );
    a.update(Action::Cancel);
    assert_eq!(a.session().ticks(), t);
}

#[test]
fn a_search_says_when_the_log_no_longer_holds_every_avalanche() {
    let mut a = app(16, 6);
    a.update(Action::Sim(Step::SetAmplitude(0.08)));
    // Cycles until the bounded log drops its oldest avalanches.
    for _ in 0..200 {
        let s = a.session();
        if s.avalanche_count() > s.avalanches().len() as u64 {
            break;
        }
        a.update(Action::Sim(Step::Cycles(20)));
        a.settle();
    }
    let s = a.session();
    let (kept, total) = (s.avalanches().len() as u64, s.avalanche_count());
    assert!(total > kept, "the log dropped some: {kept} of {total}");
    let scope = format!(
        "(the log keeps avalanches #{}–#{total} of {total})",
        total - kept + 1
    );
    search(&mut a, "largest");
    assert!(a.status().contains(&scope), "{}", a.status());
    key(&mut a, '/');
    type_text(&mut a, "size 99999");
    a.update(Action::Type(Typed::Enter));
    let err = a.prompt().and_then(|p| p.error.clone()).unwrap_or_default();
    assert!(err.contains(&scope), "{err}");
}
