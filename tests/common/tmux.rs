//! The explorer end to end in tmux: a detached session running the real binary at a given size,
//! keys sent to it, its screen read back; the session is killed when its handle drops.

use std::process::Command;
use std::thread::sleep;
use std::time::{Duration, Instant};

/// Runs tmux with `args` and returns what it printed.
pub fn tmux(args: &[&str]) -> String {
    let out = Command::new("tmux").args(args).output().expect("tmux runs");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Reads the screen of `session` until it shows `what`, at most `secs` seconds.
pub fn wait_for(session: &str, what: &str, secs: u64) -> String {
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

/// Kills the tmux session it names when dropped.
pub struct Kill(pub String);
impl Drop for Kill {
    fn drop(&mut self) {
        let _ = Command::new("tmux")
            .args(["kill-session", "-t", &self.0])
            .output();
    }
}

/// A tmux session running the explorer with `args`, at `w`×`h`, in an empty output folder.
pub struct Explorer {
    /// The tmux session's name.
    pub session: String,
    _kill: Kill,
    /// The output folder (its `qmep.toml` is the config).
    pub dir: tempfile::TempDir,
}

impl Explorer {
    /// The explorer on a 16² glass; `None` (the test is skipped, with a message) without tmux.
    pub fn start(name: &str, w: u16, h: u16, args: &str) -> Option<Explorer> {
        Explorer::start_sized(name, w, h, 16, args)
    }

    /// As [`Explorer::start`], on a `size`² glass.
    pub fn start_sized(name: &str, w: u16, h: u16, size: usize, args: &str) -> Option<Explorer> {
        if Command::new("tmux").arg("-V").output().is_err() {
            eprintln!("SKIPPED: tmux is not installed");
            return None;
        }
        let dir = tempfile::tempdir().unwrap();
        let cfg = dir.path().join("qmep.toml");
        std::fs::write(
            &cfg,
            format!(
                "[defaults]\nsize = {size}\n[ui]\noutput_dir = \"{}\"\n",
                dir.path().display()
            ),
        )
        .unwrap();
        let session = format!("qmep-{name}-{}", std::process::id());
        let cmd = format!(
            "{} tui --config {} {args}; echo EXIT=$?; sleep 30",
            env!("CARGO_BIN_EXE_qmep"),
            cfg.display()
        );
        // Tests run in parallel, and two `new-session`s that both find no tmux server may race
        // to start it: the loser fails at once (seen once in a full run). A retry joins the
        // server the winner started.
        let started = (0..5).any(|attempt| {
            if attempt > 0 {
                sleep(Duration::from_millis(200));
            }
            Command::new("tmux")
                .args([
                    "new-session",
                    "-d",
                    "-s",
                    &session,
                    "-x",
                    &w.to_string(),
                    "-y",
                    &h.to_string(),
                    &cmd,
                ])
                .env("COLORTERM", "truecolor")
                .status()
                .unwrap()
                .success()
        });
        assert!(started, "tmux new-session {session} failed five times");
        Some(Explorer {
            _kill: Kill(session.clone()),
            session,
            dir,
        })
    }

    /// Sends `keys`, one every 150 ms.
    pub fn keys(&self, keys: &[&str]) {
        for k in keys {
            // "--" so that keys such as "-1" are not read as options.
            tmux(&["send-keys", "-t", &self.session, "--", k]);
            sleep(Duration::from_millis(150));
        }
    }

    /// Reads the screen until it shows `what` ([`wait_for`]).
    pub fn wait(&self, what: &str, secs: u64) -> String {
        wait_for(&self.session, what, secs)
    }

    /// The screen now.
    pub fn screen(&self) -> String {
        tmux(&["capture-pane", "-t", &self.session, "-p"])
    }

    /// q, which asks, then y: the explorer ends with code 0.
    pub fn quit(&self) {
        self.keys(&["q"]);
        self.wait("Quit qmep?", 10);
        self.keys(&["y"]);
        self.wait("EXIT=0", 10);
    }
}
