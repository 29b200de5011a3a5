//! `qmep replay` names the first divergence and exits non-zero; bad files get clear errors.

use std::process::Command;

use qmep::scenario::{Scenario, replay};

fn qmep() -> Command {
    Command::new(env!("CARGO_BIN_EXE_qmep"))
}

#[test]
fn a_changed_hash_is_reported_at_its_step() {
    let mut sc = Scenario::load("scenarios/01-first-plastic-event.ron".as_ref()).unwrap();
    sc.checkpoints[2].hash = "0123456789abcdef".into();
    let rep = replay(&sc).unwrap();
    let (step, want, _) = rep.divergence.clone().unwrap();
    assert_eq!(step, 3);
    assert_eq!(want, "0123456789abcdef");
    assert_eq!(rep.matched, 2);

    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("bad.ron");
    sc.save(&f).unwrap();
    let out = qmep().arg("replay").arg(&f).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("DIVERGED at step 3 (one avalanche)"),
        "{text}"
    );
}

#[test]
fn shipped_scenarios_pass_the_cli() {
    let out = qmep()
        .arg("replay")
        .arg("scenarios/01-first-plastic-event.ron")
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("5 of 5 checkpoints match"));
}

#[test]
fn bad_input_is_a_clear_error_not_a_panic() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("typo.ron");
    std::fs::write(&f, "(\n  format_version: 1,\n  sed: 3,\n)\n").unwrap();
    let out = qmep().arg("replay").arg(&f).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("typo.ron:3:"), "{err}");
    assert!(err.contains("seed"), "{err}");

    let out = qmep()
        .arg("replay")
        .arg(dir.path().join("missing.ron"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing.ron"));

    // A step that cannot run names itself.
    let mut sc = Scenario::load("scenarios/01-first-plastic-event.ron".as_ref()).unwrap();
    sc.actions.push(qmep::scenario::Done {
        step: qmep::scenario::Step::Readout,
        units: None,
    });
    sc.checkpoints.clear();
    let e = replay(&sc).unwrap_err();
    assert!(e.contains("step 6 (read-out sweep)"), "{e}");
}
