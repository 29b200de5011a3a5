//! The terminal is restored after a panic and after SIGTERM/SIGHUP. The test re-runs this test
//! binary inside a pseudo-terminal (util-linux `script`), where a child test enters explorer
//! mode and then panics or receives a signal; the parent reads what reached the terminal.

use std::process::Command;

const CHILD_ENV: &str = "QMEP_TERMINAL_CHILD";

/// The child side: does nothing unless run by `run_child`.
#[test]
fn terminal_child() {
    let Ok(mode) = std::env::var(CHILD_ENV) else {
        return;
    };
    let guard = qmep::io::terminal::enter().expect("a pseudo-terminal");
    match mode.as_str() {
        "panic" => {
            let r = std::panic::catch_unwind(|| panic!("boom in the explorer"));
            assert!(r.is_err());
            // The hook restored the terminal before printing the message.
            let raw = ratatui::crossterm::terminal::is_raw_mode_enabled().unwrap();
            println!(
                "\r\nafter-panic raw={raw} active={}",
                qmep::io::terminal::is_active()
            );
        }
        "sigterm" | "sighup" => {
            let sig = if mode == "sigterm" {
                signal_hook::consts::SIGTERM
            } else {
                signal_hook::consts::SIGHUP
            };
            signal_hook::low_level::raise(sig).unwrap();
            std::thread::sleep(std::time::Duration::from_secs(5));
            println!("signal was ignored");
        }
        _ => {}
    }
    drop(guard);
}

/// Runs the child test under a pseudo-terminal and returns what it wrote, or None if `script`
/// is not installed.
fn run_child(mode: &str) -> Option<String> {
    let exe = std::env::current_exe().unwrap();
    let cmd = format!(
        "{} inputs_terminal::terminal_child --exact --nocapture --test-threads=1",
        exe.display()
    );
    let out = Command::new("script")
        .args(["-qec", &cmd, "/dev/null"])
        .env(CHILD_ENV, mode)
        .output()
        .ok()?;
    Some(String::from_utf8_lossy(&out.stdout).into_owned())
}

fn check_restored(out: &str) {
    let enter = out
        .find("\x1b[?1049h")
        .expect("entered the alternate screen");
    let leave = out.rfind("\x1b[?1049l").expect("left the alternate screen");
    assert!(leave > enter, "{out:?}");
    assert!(
        out[enter..].contains("\x1b[?25h"),
        "cursor shown again: {out:?}"
    );
    assert!(
        out[enter..].contains("\x1b[?1000l"),
        "mouse capture off: {out:?}"
    );
}

fn have_script() -> bool {
    let ok = Command::new("script").arg("--version").output().is_ok();
    if !ok {
        eprintln!("util-linux `script` is not installed: the pseudo-terminal checks cannot run");
    }
    ok
}

#[test]
fn panic_restores_the_terminal() {
    if !have_script() {
        return;
    }
    let out = run_child("panic").unwrap();
    check_restored(&out);
    assert!(out.contains("boom in the explorer"), "{out:?}");
    assert!(
        out.contains("after-panic raw=false active=false"),
        "{out:?}"
    );
    // The panic message comes after the screen was restored, so the user can read it.
    let leave = out.find("\x1b[?1049l").unwrap();
    assert!(out.find("boom in the explorer").unwrap() > leave, "{out:?}");
}

#[test]
fn sigterm_and_sighup_restore_the_terminal() {
    if !have_script() {
        return;
    }
    for mode in ["sigterm", "sighup"] {
        let out = run_child(mode).unwrap();
        check_restored(&out);
        assert!(!out.contains("signal was ignored"), "{mode}: {out:?}");
    }
}
