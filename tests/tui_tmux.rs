//! End to end: the real binary in a real terminal emulator (tmux). Start, step, open the help,
//! save, quit with exit code 0, terminal restored. Skipped, with a message, only without tmux.
//! Also: without a terminal the explorer says so and exits non-zero.

use std::process::{Command, Stdio};

use crate::common::command;
use crate::common::tmux::{Explorer, tmux};

#[test]
fn explorer_in_tmux_start_step_help_save_quit() {
    let Some(e) = Explorer::start("e2e", 110, 34, "") else {
        return;
    };
    e.wait("PAUSED", 20);
    let alternate = || tmux(&["display", "-p", "-t", &e.session, "#{alternate_on}"]);
    assert_eq!(alternate().trim(), "1");
    e.keys(&["?"]);
    e.wait("esc closes", 10);
    e.keys(&["Escape", "a"]);
    e.wait("avalanche of", 10);
    e.keys(&["s"]);
    e.wait("saved 1 step to", 10);
    // q asks first (nothing is lost: the step was saved); y quits.
    e.keys(&["q"]);
    let screen = e.wait("Quit qmep?", 10);
    assert!(screen.contains("Nothing is lost"), "{screen}");
    e.keys(&["y"]);
    let screen = e.wait("EXIT=", 10);
    assert!(screen.contains("EXIT=0"), "{screen}");
    assert_eq!(alternate().trim(), "0");
    // The saved scenario replays.
    let saved = std::fs::read_dir(e.dir.path())
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .find(|p| p.to_string_lossy().ends_with(".run.ron"))
        .expect("a saved scenario");
    let out = command()
        .args(["replay".as_ref(), saved.as_os_str()])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
}

#[test]
fn without_a_terminal_it_says_so_and_exits_non_zero() {
    for args in [&[][..], &["tui"][..]] {
        let out = command()
            .args(args)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("needs a terminal"), "{err}");
    }
}

#[test]
fn a_bad_config_is_reported_before_anything_else() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("bad.toml");
    std::fs::write(&cfg, "[theme]\npalete = \"cividis\"\n").unwrap();
    let out = command()
        .args(["tui".as_ref(), "--config".as_ref(), cfg.as_os_str()])
        .stdin(Stdio::null())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.toml:2:1"), "{err}");
    assert!(err.contains("palete") && err.contains("palette"), "{err}");
}

#[test]
fn a_tour_in_tmux_at_80x24_survives_stray_keys() {
    let Some(e) = Explorer::start("tour", 80, 24, "scenarios/01-first-plastic-event.ron") else {
        return;
    };
    let s = e.wait("tour step 0/5", 20);
    let hints = s.lines().rfind(|l| !l.trim().is_empty()).unwrap();
    assert!(
        hints.starts_with("n next step") && hints.ends_with("q quit"),
        "{hints}"
    );
    assert!(hints.contains("? help"), "{hints}");
    e.keys(&["n"]);
    e.wait("tour step 1/5", 10);
    // Stray keys: Enter, a, 1, Esc, u, Home are detours or restarts, never the end of the tour.
    e.keys(&["Enter", "a", "1", "Escape"]);
    e.wait("detour", 10);
    e.keys(&["u"]);
    let s = e.wait("n back to the tour", 10);
    assert!(s.contains("tour step 1/5"), "{s}");
    e.keys(&["n"]);
    e.wait("tour step 1/5 · paused", 10);
    e.keys(&["n", "n"]);
    e.wait("tour step 3/5", 10);
    e.keys(&["N"]);
    e.wait("tour step 2/5 · paused", 10);
    e.keys(&["Home"]);
    e.wait("tour step 0/5 · paused", 10);
    e.quit();
}

#[test]
fn prompts_in_tmux_take_4e_minus_2() {
    let Some(e) = Explorer::start("prompt", 80, 24, "") else {
        return;
    };
    e.wait("PAUSED", 20);
    e.keys(&["A"]);
    e.wait("training amplitude ε_T", 10);
    e.keys(&["4e-2"]);
    e.wait("4e-2▏", 10);
    e.wait("enter: amplitude ε_T = 0.04", 10);
    e.keys(&["Enter"]);
    e.wait("set amplitude ε_T = 0.04", 10);
    e.keys(&["A", "-1", "Enter"]);
    let s = e.wait("≥ 0", 10);
    assert!(s.contains("-1▏"), "the text stays: {s}");
    e.keys(&["Escape"]);
    e.quit();
}

#[test]
fn a_read_out_in_tmux_shows_its_progress_and_esc_stops_it() {
    let Some(e) = Explorer::start_sized("readout", 100, 30, 64, "") else {
        return;
    };
    e.wait("PAUSED", 30);
    // Many points on a large lattice, so the sweep runs for a while.
    e.keys(&["R", "0.08 1000", "Enter"]);
    e.wait("read-out 1000 × up to 0.08", 10);
    e.keys(&["r"]);
    e.wait("read-out: point", 20);
    e.keys(&["Escape"]);
    let s = e.wait("read-out cancelled after", 10);
    assert!(s.contains("of 1000 points"), "{s}");
    e.quit();
}

#[test]
fn sigterm_restores_the_terminal_and_exits_143() {
    let Some(e) = Explorer::start("term", 80, 24, "") else {
        return;
    };
    e.wait("PAUSED", 20);
    let shell = tmux(&["display", "-p", "-t", &e.session, "#{pane_pid}"]);
    let shell = shell.trim();
    // The explorer is the shell's child.
    let children = std::fs::read_dir(format!("/proc/{shell}/task"))
        .unwrap()
        .filter_map(|t| t.ok())
        .flat_map(|t| {
            std::fs::read_to_string(t.path().join("children"))
                .unwrap_or_default()
                .split_whitespace()
                .map(str::to_string)
                .collect::<Vec<_>>()
        })
        .collect::<Vec<_>>();
    assert_eq!(children.len(), 1, "{children:?}");
    let st = Command::new("kill")
        .args(["-TERM", &children[0]])
        .status()
        .unwrap();
    assert!(st.success());
    let s = e.wait("EXIT=", 10);
    assert!(s.contains("EXIT=143"), "{s}");
    assert_eq!(
        tmux(&["display", "-p", "-t", &e.session, "#{alternate_on}"]).trim(),
        "0"
    );
    let _ = e.screen();
    let _ = e.dir.path();
}

#[test]
fn a_scenario_file_as_the_command_names_qmep_tui() {
    let out = command()
        .arg("scenarios/01-first-plastic-event.ron")
        .stdin(Stdio::null())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("qmep tui scenarios/01-first-plastic-event.ron"),
        "{err}"
    );
}

#[test]
fn a_read_out_in_tmux_grows_point_by_point_at_its_pace() {
    let Some(e) = Explorer::start("pace", 100, 30, "") else {
        return;
    };
    e.wait("PAUSED", 30);
    // From 10 points a second down to 1: a 16×16 point takes far less than that, so the pace
    // alone decides when the next one comes.
    e.keys(&["<", "<", "<"]);
    e.wait("pace 1/s", 10);
    e.keys(&["r"]);
    e.wait("read-out: point 2 of 16 at 1/s", 10);
    let s = e.screen();
    assert!(!s.contains("point 4 of 16"), "one point a second: {s}");
    e.wait("read-out: point 3 of 16", 10);
    // Faster to the maximum: the rest comes at once.
    e.keys(&[">", ">", ">", ">", ">", ">", ">"]);
    // Under load the read-out may end before the last keys, whose pace messages then replace
    // "read-out done": the status bar says it is over (paused, not running) at full pace.
    e.wait("PAUSED · play max", 20);
    e.quit();
}

#[test]
fn new_sample_keys_in_tmux_refuse_bad_input_and_prepare_the_glass() {
    let Some(e) = Explorer::start("sample", 100, 30, "") else {
        return;
    };
    e.wait("PAUSED", 30);
    e.keys(&["L", "3", "Enter"]);
    let s = e.wait("goes from 4 to 256, not 3", 10);
    assert!(s.contains("3▏"), "the text stays: {s}");
    e.keys(&["BSpace", "24", "Enter"]);
    e.wait("new sample: 24×24, seed", 30);
    e.keys(&["S", "9", "Enter"]);
    e.wait("new sample: 24×24, seed 9", 30);
    e.keys(&["G", "old", "Enter"]);
    e.wait("is not a preparation", 10);
    e.keys(&["C-u", "fresh", "Enter"]);
    let s = e.wait("new sample: 24×24, seed 9, fresh glass", 30);
    assert!(
        s.contains("qmep explorer — 24×24, seed 9, fresh glass"),
        "{s}"
    );
    e.quit();
}

#[test]
fn in_tmux_q_asks_and_undo_gives_back_a_discarded_glass() {
    let Some(e) = Explorer::start("undo", 80, 24, "") else {
        return;
    };
    e.wait("PAUSED", 30);
    e.keys(&["a"]);
    e.wait("avalanche of", 10);
    // q asks, says what is lost; n stays.
    e.keys(&["q"]);
    let s = e.wait("Quit qmep?", 10);
    assert!(s.contains("1 step no save holds"), "{s}");
    e.keys(&["n"]);
    e.wait("not done", 10);
    // G fresh throws the glass away; U brings it back with its step.
    e.keys(&["G", "fresh", "Enter"]);
    e.wait("new sample: 16×16", 30);
    e.keys(&["U"]);
    let s = e.wait("undone: back to 16×16", 10);
    assert!(!s.contains("fresh glass"), "{s}");
    // An absurd request asks, with the time it would take; n runs nothing.
    e.keys(&["g", "1e9", "Enter"]);
    let s = e.wait("take about", 10);
    assert!(s.contains("Start 1000000000 cycles?"), "{s}");
    e.keys(&["n"]);
    e.wait("PAUSED", 10);
    e.quit();
}

#[test]
fn in_tmux_a_three_step_tour_is_written_saved_reopened_and_replayed() {
    let Some(e) = Explorer::start("author", 80, 24, "") else {
        return;
    };
    e.wait("PAUSED", 30);
    e.keys(&["a", "a", "3"]);
    e.wait("cycle 1", 20);
    e.keys(&["W"]);
    e.wait("writing a tour · 3 steps", 10);
    // A caption before step 1 that watches the slips, one at the end; a title.
    e.keys(&[
        "Up",
        "Up",
        "Up",
        "c",
        "Two avalanches, then a cycle.",
        "Enter",
        "Watch slips.",
    ]);
    e.keys(&["Escape", "4"]);
    let s = e.wait("watches slips", 10);
    assert!(s.contains("4 ■ slips"), "{s}");
    e.keys(&["Down", "Down", "Down", "c", "One cycle later.", "Escape"]);
    e.keys(&["t", "Tmux tour", "Enter", "s"]);
    let s = e.wait("saved the tour to", 30);
    assert!(s.contains("3 steps, 2 captions"), "{s}");
    // It opens from the picker as a tour, with its first caption and what it watches.
    e.keys(&["Escape", "O"]);
    e.wait("tmux-tour.tour.ron", 10);
    e.keys(&["End", "Enter"]);
    let s = e.wait("Two avalanches, then a cycle.", 30);
    assert!(s.contains("tour step 0/3"), "{s}");
    assert!(s.contains("slips"), "{s}");
    e.keys(&["n", "n", "n"]);
    e.wait("One cycle later.", 20);
    e.quit();
    let file = e.dir.path().join("tmux-tour.tour.ron");
    let out = command()
        .args(["replay".as_ref(), file.as_os_str()])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn the_sweep_starts_takes_stray_keys_stops_goes_on_and_quits() {
    let Some(e) = Explorer::start("sweep", 80, 24, "") else {
        return;
    };
    e.wait("PAUSED", 20);
    e.keys(&["E"]);
    e.wait("sweep over 16 values of ε_T started", 10);
    e.wait("esc stop the sweep", 10);
    // Keys of the session work while it runs; the help opens and closes without stopping it.
    e.keys(&["a"]);
    e.wait("avalanche of", 10);
    e.keys(&["?", "Escape"]);
    e.wait("esc stop the sweep", 10);
    e.keys(&["Escape"]);
    e.wait("sweep stopped at", 10);
    e.keys(&["E"]);
    // The message wraps at 80 columns where its length puts the break ("started" when no
    // point was done yet, on a loaded machine, is longer than "goes on from point N"), and
    // its last word can fall off (the message line's height misses its leading space): wait
    // for the hint bar instead, and read the words with the line breaks folded.
    let s = e.wait("esc stop the sweep", 10);
    let words = s.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(
        words.contains("sweep goes on from point") || words.contains("started"),
        "{s}"
    );
    // q says that the sweep stops with it.
    e.keys(&["q"]);
    let s = e.wait("Quit qmep?", 10);
    assert!(s.contains("sweep running stops"), "{s}");
    e.keys(&["y"]);
    e.wait("EXIT=0", 10);
}
