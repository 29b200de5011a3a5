//! Output into a pipe whose reader has gone (`qmep replay -v FILE | head -0`) ends the command
//! quietly with exit code 0, never with the panic `println!` raises on a broken pipe; a closed
//! stderr loses only the diagnostics.

use std::process::Stdio;

use crate::common::command;

fn closed_reader(args: &[&str]) -> (Option<i32>, String) {
    let mut child = command()
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Close the reading end before the command writes anything.
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

#[test]
fn a_reader_that_goes_away_ends_the_command_quietly() {
    let scenario = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/02-elastic-limit-cycle.ron"
    );
    for args in [
        vec!["replay", "-v", scenario],
        vec![
            "train", "--size", "8", "--seed", "3", "--amp", "0.03", "--cycles", "200", "--json",
        ],
    ] {
        let (code, err) = closed_reader(&args);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert_eq!(code, Some(0), "{args:?}: {err}");
    }
}

/// Runs `qmep ARGS` with its stderr closed before it writes anything; returns the exit code and
/// stdout.
fn closed_stderr(args: &[&str]) -> (Option<i32>, String) {
    let mut child = command()
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stderr.take());
    let out = child.wait_with_output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into(),
    )
}

#[test]
fn a_closed_stderr_loses_the_diagnostics_not_the_run() {
    // A figure shard reports "wrote FILE" on stderr after writing it: with the log gone the
    // shard file must still be there and the exit code 0 (not a panic's 101).
    let d = tempfile::tempdir().unwrap();
    let out = d.path().to_str().unwrap();
    let (code, _) = closed_stderr(&[
        "figure",
        "fig2",
        "--size",
        "8",
        "--realizations",
        "2",
        "--cycles",
        "50",
        "--amps",
        "0.02",
        "--readout-amps",
        "0.01,0.02",
        "--shard",
        "1/1",
        "--no-progress",
        "--out",
        out,
    ]);
    assert_eq!(code, Some(0));
    let shard = d.path().join("shard-1-of-1.json");
    assert!(std::fs::metadata(&shard).unwrap().len() > 0);
    // An input error keeps its exit code (2) when its message cannot be written.
    let (code, _) = closed_stderr(&["train", "--amp", "0", "--size", "8"]);
    assert_eq!(code, Some(2));
}
