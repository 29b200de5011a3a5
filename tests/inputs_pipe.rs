//! Output into a pipe whose reader has gone (`qmep replay -v FILE | head -0`) ends the command
//! quietly with exit code 0, never with the panic `println!` raises on a broken pipe.

use std::process::{Command, Stdio};

fn closed_reader(args: &[&str]) -> (Option<i32>, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_qmep"))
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
