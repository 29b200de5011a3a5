//! Ctrl-C during a long `qmep state` training stops it cleanly between half-cycles: exit code
//! 130, a message, and no (partial) output file.

use std::process::Command;
use std::time::{Duration, Instant};

use crate::common::command;

#[test]
fn ctrl_c_stops_training_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("never.json");
    let mut child = command()
        .args(["state", "--size", "16", "--prep", "fresh", "--amp", "0.2"])
        .args(["--cycles", "100000000", "--out"])
        .arg(&out)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Preparation of a fresh 16×16 glass takes milliseconds; then the handler is in place.
    std::thread::sleep(Duration::from_millis(700));
    let sent = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        assert!(
            start.elapsed() < Duration::from_secs(30),
            "qmep did not stop after Ctrl-C"
        );
        std::thread::sleep(Duration::from_millis(10));
    };
    let mut err = String::new();
    std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err).unwrap();
    assert_eq!(status.code(), Some(130), "{err}");
    assert!(err.contains("interrupted during training cycle"), "{err}");
    assert!(!out.exists());
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}
