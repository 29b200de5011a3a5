//! Tours written in the explorer (`W`): keys to actions, the editor's edits, and the round trip
//! from a session to a saved tour that plays back and replays verified.

use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

use qmep::scenario::replay::replay;
use qmep::scenario::{Scenario, Watch};
use qmep::tui::action::{AuthorKey, Typed};
use qmep::tui::theme::Theme;
use qmep::tui::{Action, App, Context, Keymap};

use crate::common;
use crate::common::tui::{code, in_dir, key, press};

/// The test app saving into `dir`.
fn app(dir: &std::path::Path) -> App {
    common::tui::app(8, 4).with_options(in_dir(dir))
}

/// Types `text` (a newline is Enter).
fn type_text(app: &mut App, text: &str) {
    for c in text.chars() {
        match c {
            '\n' => code(app, KeyCode::Enter),
            c => key(app, c),
        }
    }
}

#[test]
fn the_editor_keys_map_to_its_actions_and_text_is_typed() {
    let km = Keymap::default();
    let main = |c| km.lookup(Context::Main, KeyEvent::from(KeyCode::Char(c)));
    assert_eq!(main('W'), Some(Action::Author(AuthorKey::Open)));
    let ed = |k: KeyEvent| km.lookup(Context::Author, k);
    let ch = |c| ed(KeyEvent::from(KeyCode::Char(c)));
    assert_eq!(ch('1'), Some(Action::Author(AuthorKey::Watch(0))));
    assert_eq!(ch('9'), Some(Action::Author(AuthorKey::Watch(8))));
    assert_eq!(ch('0'), Some(Action::Author(AuthorKey::Watch(9))));
    assert_eq!(ch('c'), Some(Action::Author(AuthorKey::Caption)));
    assert_eq!(ch('d'), Some(Action::Author(AuthorKey::DeleteStep)));
    assert_eq!(ch('K'), Some(Action::Author(AuthorKey::MoveUp)));
    assert_eq!(ch('J'), Some(Action::Author(AuthorKey::MoveDown)));
    assert_eq!(ch('s'), Some(Action::Author(AuthorKey::Save)));
    assert_eq!(ch('q'), Some(Action::Quit));
    assert_eq!(ch('a'), None, "a simulation key does nothing in the editor");
    assert_eq!(ed(KeyEvent::from(KeyCode::Esc)), Some(Action::Cancel));
    assert_eq!(
        ed(KeyEvent::from(KeyCode::Up)),
        Some(Action::Author(AuthorKey::Up))
    );
    // While typing every key types; Esc finishes, Ctrl+C still quits.
    let t = |k: KeyEvent| km.lookup(Context::AuthorText, k);
    assert_eq!(
        t(KeyEvent::from(KeyCode::Char('q'))),
        Some(Action::Type(Typed::Char('q')))
    );
    assert_eq!(
        t(KeyEvent::from(KeyCode::Enter)),
        Some(Action::Type(Typed::Enter))
    );
    assert_eq!(t(KeyEvent::from(KeyCode::Esc)), Some(Action::Cancel));
    assert_eq!(
        t(KeyEvent::new(KeyCode::Char('c'), KeyModifiers::CONTROL)),
        Some(Action::QuitNow)
    );
}

/// The three-step tour of the round trip: two avalanches and a cycle, a two-line caption at the
/// start watching slips and the limit cycle, one at step 1 that plays on, a title and a
/// description; saved.
fn author_three_steps(a: &mut App) {
    key(a, 'a');
    key(a, 'a');
    key(a, '3');
    key(a, 'W');
    assert_eq!(a.context(), Context::Author);
    let d = a.author().draft().expect("a draft of the session");
    assert_eq!(d.actions, a.session().log());
    assert!(d.captions.is_empty() && d.name.is_empty());
    assert_eq!(a.author().pos(), 3, "the editor opens where the session is");
    for _ in 0..3 {
        code(a, KeyCode::Up);
    }
    key(a, 'c');
    assert_eq!(a.context(), Context::AuthorText);
    type_text(a, "Two avalanches and a cycle.\nWatch the slips counter.");
    code(a, KeyCode::Esc);
    assert_eq!(a.context(), Context::Author);
    assert!(
        a.status().contains("caption at step 0 written"),
        "{}",
        a.status()
    );
    key(a, '4');
    key(a, '7');
    assert!(a.status().contains("watches limit_cycle"), "{}", a.status());
    code(a, KeyCode::Down);
    key(a, 'c');
    type_text(a, "One avalanche done.");
    code(a, KeyCode::Esc);
    key(a, 'p');
    assert!(a.status().contains("plays on"), "{}", a.status());
    key(a, 't');
    type_text(a, "Three steps\n");
    key(a, 'D');
    type_text(a, "Written in the explorer\n");
    assert!(a.author().unsaved());
    key(a, 's');
}

#[test]
fn a_tour_written_in_the_app_saves_plays_back_and_replays_verified() {
    let dir = tempfile::tempdir().unwrap();
    let mut a = app(dir.path());
    author_three_steps(&mut a);
    let path = dir.path().join("three-steps.tour.ron");
    assert!(
        a.status()
            .starts_with(&format!("saved the tour to {}", path.display())),
        "{}",
        a.status()
    );
    assert!(a.status().contains("3 steps, 2 captions"), "{}", a.status());
    assert!(!a.author().unsaved());
    // The file: title, description, captions with their watches, a full checkpoint a step.
    let sc = Scenario::load(&path).unwrap();
    assert_eq!(sc.name, "Three steps");
    assert_eq!(sc.description, "Written in the explorer");
    assert_eq!(sc.actions, a.session().log());
    assert_eq!(sc.captions.len(), 2);
    assert_eq!(
        sc.captions[0].text,
        "Two avalanches and a cycle.\nWatch the slips counter."
    );
    assert_eq!(sc.captions[0].watch, vec![Watch::Slips, Watch::LimitCycle]);
    assert!(sc.captions[0].pause);
    assert_eq!(
        (sc.captions[1].at, sc.captions[1].pause),
        (1, false),
        "{:?}",
        sc.captions[1]
    );
    assert_eq!(sc.checkpoints.len(), 4);
    assert!(sc.checkpoints.iter().all(|c| c.cells.is_some()));
    // It replays verified: every checkpoint matches.
    let rep = replay(&sc).unwrap();
    assert!(rep.divergence.is_none(), "{rep:?}");
    assert_eq!((rep.steps_run, rep.matched), (3, 4));
    // And it plays back as a tour: its captions at their steps, the same glass at the end.
    let hash = a.session().state_hash();
    let mut b = App::with_scenario(sc, Keymap::default(), Theme::default()).unwrap();
    b.settle();
    let c = b.caption().expect("the first caption");
    assert!(c.text.starts_with("Two avalanches"));
    assert_eq!(c.watch, vec![Watch::Slips, Watch::LimitCycle]);
    for _ in 0..3 {
        b.update(Action::TourNext);
        b.settle();
    }
    assert!(b.tour().unwrap().finished());
    assert_eq!(b.session().state_hash(), hash);
    // Saving again writes the same file, not a second one.
    key(&mut a, 's');
    assert!(
        a.status().contains("three-steps.tour.ron"),
        "{}",
        a.status()
    );
    let files: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(files.len(), 1, "{files:?}");
}

#[test]
fn steps_are_deleted_and_moved_with_their_captions_and_u_undoes() {
    let dir = tempfile::tempdir().unwrap();
    let mut a = app(dir.path());
    for c in ['a', '1', '1'] {
        key(&mut a, c);
    }
    let log = a.session().log().to_vec();
    key(&mut a, 'W');
    // A caption before each step: "A" before step 1, "B" before 2, "C" before 3.
    for _ in 0..3 {
        code(&mut a, KeyCode::Up);
    }
    for t in ["A", "B", "C"] {
        key(&mut a, 'c');
        type_text(&mut a, t);
        code(&mut a, KeyCode::Esc);
        code(&mut a, KeyCode::Down);
    }
    let texts = |a: &App| {
        let d = a.author().draft().unwrap();
        d.captions
            .iter()
            .map(|c| (c.at, c.text.clone()))
            .collect::<Vec<_>>()
    };
    assert_eq!(
        texts(&a),
        [(0, "A".into()), (1, "B".into()), (2, "C".into())]
    );
    // K at step 3 moves it up, with its caption.
    code(&mut a, KeyCode::Up);
    key(&mut a, 'K');
    assert!(a.status().contains("step moved to 2"), "{}", a.status());
    let d = a.author().draft().unwrap();
    assert_eq!(d.actions, [log[0], log[2], log[1]]);
    assert_eq!(
        texts(&a),
        [(0, "A".into()), (1, "C".into()), (2, "B".into())]
    );
    // d deletes the step at the position (now step 2); its caption joins the next one.
    key(&mut a, 'd');
    let d = a.author().draft().unwrap();
    assert_eq!(d.actions, [log[0], log[1]]);
    assert_eq!(texts(&a), [(0, "A".into()), (1, "C\nB".into())]);
    // u takes back the delete, then the move.
    key(&mut a, 'u');
    key(&mut a, 'u');
    let d = a.author().draft().unwrap();
    assert_eq!(d.actions, log);
    assert_eq!(
        texts(&a),
        [(0, "A".into()), (1, "B".into()), (2, "C".into())]
    );
    // An emptied caption is removed.
    code(&mut a, KeyCode::Up);
    key(&mut a, 'c');
    press(
        &mut a,
        KeyEvent::new(KeyCode::Char('u'), KeyModifiers::CONTROL),
    );
    code(&mut a, KeyCode::Esc);
    assert!(a.status().contains("removed"), "{}", a.status());
    assert_eq!(texts(&a), [(1, "B".into()), (2, "C".into())]);
}

#[test]
fn the_draft_follows_the_session_and_quitting_names_it() {
    let dir = tempfile::tempdir().unwrap();
    let mut a = app(dir.path());
    key(&mut a, 'a');
    key(&mut a, 'W');
    key(&mut a, 'c');
    type_text(&mut a, "first");
    code(&mut a, KeyCode::Esc);
    // Esc closes the editor; the draft stays; the keys are the explorer's again.
    code(&mut a, KeyCode::Esc);
    assert_eq!(a.context(), Context::Main);
    assert!(a.status().contains("not yet saved"), "{}", a.status());
    key(&mut a, 'a');
    key(&mut a, 'W');
    assert!(
        a.status().contains("gained the session's 1 new step"),
        "{}",
        a.status()
    );
    let d = a.author().draft().unwrap();
    assert_eq!(d.actions.len(), 2);
    assert_eq!(d.captions[0].text, "first");
    assert_eq!(a.author().pos(), 2);
    // q asks, and says the draft is not saved.
    key(&mut a, 'q');
    let q = a.question().expect("q asks").text.clone();
    assert!(q.contains("The tour being written is not saved"), "{q}");
    code(&mut a, KeyCode::Esc);
    assert!(!a.quitting());
    assert_eq!(a.context(), Context::Author, "no answers the question only");
}

#[test]
fn the_editor_is_drawn_at_80x24() {
    let dir = tempfile::tempdir().unwrap();
    let mut a = app(dir.path());
    key(&mut a, 'a');
    key(&mut a, '1');
    key(&mut a, 'W');
    code(&mut a, KeyCode::Up);
    key(&mut a, 'c');
    type_text(&mut a, "A first slip.\nWatch the stress drop.");
    code(&mut a, KeyCode::Esc);
    key(&mut a, '2');
    let mut term = ratatui::Terminal::new(ratatui::backend::TestBackend::new(80, 24)).unwrap();
    term.draw(|f| f.render_widget(&a, f.area())).unwrap();
    let buf = term.backend().buffer().clone();
    let text: String = (0..buf.area.height)
        .map(|y| {
            let mut l: String = (0..buf.area.width)
                .map(|x| buf[(x, y)].symbol().to_string())
                .collect();
            l.push('\n');
            l
        })
        .collect();
    // Every key of the editor is on screen at 80 columns.
    for k in ["c caption", "s save", "d delete", "u undo", "t title"] {
        assert!(text.contains(k), "{k}:\n{text}");
    }
    insta::assert_snapshot!("author_80x24", text);
}

#[test]
fn a_session_save_keeps_the_captions_written_for_its_steps() {
    let dir = tempfile::tempdir().unwrap();
    let mut a = app(dir.path());
    key(&mut a, 'a');
    key(&mut a, 'W');
    code(&mut a, KeyCode::Up);
    key(&mut a, 'c');
    type_text(&mut a, "Watch the first avalanche.");
    code(&mut a, KeyCode::Esc);
    key(&mut a, 't');
    type_text(&mut a, "Mine\n");
    code(&mut a, KeyCode::Esc);
    // More steps after the draft's: the session's save still carries the captions.
    key(&mut a, 'a');
    key(&mut a, 's');
    let path = dir.path().join("session-001.run.ron");
    assert!(a.status().contains("session-001.run.ron"), "{}", a.status());
    let sc = Scenario::load(&path).unwrap();
    assert_eq!(sc.name, "Mine");
    assert_eq!(sc.actions.len(), 2);
    assert_eq!(sc.captions.len(), 1);
    assert_eq!(sc.captions[0].text, "Watch the first avalanche.");
}
