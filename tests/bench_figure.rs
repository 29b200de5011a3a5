//! `qmep bench figure`: the time-to-figure runner, on a fraction shortened to a few cycles (the
//! hidden `--cycles`) so that it takes a second; speed itself is never asserted here.

use crate::common::{QMEP, qmep};

#[test]
fn compare_alternates_both_binaries_and_checks_their_figure_data() {
    // The binary against itself: two rounds, each binary once per round, the other one first
    // in round 1, and the same figure data in every run.
    let o = qmep(&[
        "bench",
        "figure",
        "--realizations",
        "1",
        "--cycles",
        "10",
        "--rounds",
        "2",
        "--compare",
        QMEP,
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(r["repeatable"], serde_json::Value::Bool(true), "{r}");
    assert_eq!(r["differ_between"], serde_json::json!([]), "{r}");
    let runs = r["runs"].as_array().unwrap();
    let order: Vec<(u64, u64)> = runs
        .iter()
        .map(|x| (x["round"].as_u64().unwrap(), x["binary"].as_u64().unwrap()))
        .collect();
    assert_eq!(order, [(0, 1), (0, 0), (1, 0), (1, 1)]);
    for x in runs {
        assert!(x["wall"].as_f64().unwrap() > 0.0, "{x}");
        assert!(x["cpu"].as_f64().unwrap() > 0.0, "{x}");
    }
    assert_eq!(r["medians"].as_array().unwrap().len(), 2, "{r}");
    let cmd = r["command"].as_str().unwrap();
    assert!(
        cmd.contains("figure fig2") && cmd.contains("--realizations 1"),
        "{cmd}"
    );
    // The table says plainly that a shortened fraction is not the time to figure.
    let o = qmep(&["bench", "figure", "--realizations", "1", "--cycles", "5"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(table.contains("NOT the time to figure"), "{table}");
    assert!(table.contains("the same in every run"), "{table}");
}

#[test]
fn bad_arguments_are_refused_with_a_message() {
    for (args, want) in [
        (
            &["bench", "figure", "--realizations", "0"][..],
            "--realizations 0: expected 1 to 1000",
        ),
        (
            &["bench", "figure", "--rounds", "0"][..],
            "--rounds must be",
        ),
        (
            &["bench", "figure", "--compare", "/nonexistent/qmep-old"][..],
            "--compare /nonexistent/qmep-old: no such file",
        ),
    ] {
        let o = qmep(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {o:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(want), "{args:?}: {err}");
    }
}
