//! End to end: the real binary in a real terminal emulator (tmux). Start, step, open the help,
//! save, quit with exit code 0, terminal restored. Skipped, with a message, only without tmux.
//! Also: without a terminal the explorer says so and exits non-zero.

use std::path::Path;
use std::process::{Command, Stdio};
use std::thread::sleep;
use std::time::{Duration, Instant};

fn tmux(args: &[&str]) -> String {
    let out = Command::new("tmux").args(args).output().expect("tmux runs");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn wait_for(session: &str, what: &str, secs: u64) -> String {
    let t0 = Instant::now();
    loop {
        let screen = tmux(&["capture-pane", "-t", session, "-p"]);
        if screen.contains(what) {
            return screen;
        }
        if t0.elapsed() > Duration::from_secs(secs) {
            panic!("waited {secs}s for {what:?}; the screen was:\n{screen}");
        }
        sleep(Duration::from_millis(100));
    }
}

struct Kill(String);
impl Drop for Kill {
    fn drop(&mut self) {
        let _ = Command::new("tmux")
            .args(["kill-session", "-t", &self.0])
            .output();
    }
}

#[test]
fn explorer_in_tmux_start_step_help_save_quit() {
    if Command::new("tmux").arg("-V").output().is_err() {
        eprintln!("SKIPPED: tmux is not installed, so the end-to-end explorer test cannot run");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("qmep.toml");
    std::fs::write(
        &cfg,
        format!(
            "[defaults]\nsize = 16\n[ui]\noutput_dir = \"{}\"\n",
            dir.path().display()
        ),
    )
    .unwrap();
    let session = format!("qmep-e2e-{}", std::process::id());
    let _kill = Kill(session.clone());
    let cmd = format!(
        "{} tui --config {}; echo EXIT=$?; sleep 30",
        env!("CARGO_BIN_EXE_qmep"),
        cfg.display()
    );
    let st = Command::new("tmux")
        .args([
            "new-session",
            "-d",
            "-s",
            &session,
            "-x",
            "110",
            "-y",
            "34",
            &cmd,
        ])
        .env("COLORTERM", "truecolor")
        .status()
        .unwrap();
    assert!(st.success());
    wait_for(&session, "PAUSED", 20);
    assert_eq!(
        tmux(&["display", "-p", "-t", &session, "#{alternate_on}"]).trim(),
        "1"
    );
    tmux(&["send-keys", "-t", &session, "?"]);
    wait_for(&session, "esc closes", 10);
    tmux(&["send-keys", "-t", &session, "Escape"]);
    tmux(&["send-keys", "-t", &session, "a"]);
    wait_for(&session, "avalanche of", 10);
    tmux(&["send-keys", "-t", &session, "s"]);
    wait_for(&session, "saved 1 step to", 10);
    tmux(&["send-keys", "-t", &session, "q"]);
    let screen = wait_for(&session, "EXIT=", 10);
    assert!(screen.contains("EXIT=0"), "{screen}");
    assert_eq!(
        tmux(&["display", "-p", "-t", &session, "#{alternate_on}"]).trim(),
        "0"
    );
    // The saved scenario replays.
    let saved = std::fs::read_dir(dir.path())
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .find(|p| p.to_string_lossy().ends_with(".run.ron"))
        .expect("a saved scenario");
    let out = Command::new(env!("CARGO_BIN_EXE_qmep"))
        .args(["replay".as_ref(), saved.as_os_str()])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let _ = Path::new(&saved);
}

#[test]
fn without_a_terminal_it_says_so_and_exits_non_zero() {
    for args in [&[][..], &["tui"][..]] {
        let out = Command::new(env!("CARGO_BIN_EXE_qmep"))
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
    let out = Command::new(env!("CARGO_BIN_EXE_qmep"))
        .args(["tui".as_ref(), "--config".as_ref(), cfg.as_os_str()])
        .stdin(Stdio::null())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.toml:2:1"), "{err}");
    assert!(err.contains("palete") && err.contains("palette"), "{err}");
}
