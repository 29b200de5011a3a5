//! `qmep replay` names the first divergence and exits non-zero; bad files get clear errors.

use qmep::scenario::{Scenario, replay};

use crate::common::command;

#[test]
fn a_changed_hash_is_reported_at_its_step() {
    let mut sc = Scenario::load("scenarios/01-first-plastic-event.ron".as_ref()).unwrap();
    assert_eq!(sc.checkpoints[3].after, 3);
    sc.checkpoints[3].hash = "0123456789abcdef".into();
    let rep = replay(&sc).unwrap();
    let d = rep.divergence.clone().unwrap();
    assert_eq!(d.after, 3);
    assert_eq!(d.expected, "0123456789abcdef");
    assert_eq!(rep.matched, 3, "the prepared glass and steps 1 and 2");

    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("bad.ron");
    sc.save(&f).unwrap();
    let out = command().arg("replay").arg(&f).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("DIVERGED at step 3 (one avalanche)"),
        "{text}"
    );
}

#[test]
fn shipped_scenarios_pass_the_cli() {
    let out = command()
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
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("verified: the prepared glass and 5 of 5 steps match their checkpoints"),
        "{text}"
    );
}

#[test]
fn bad_input_is_a_clear_error_not_a_panic() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("typo.ron");
    std::fs::write(&f, "(\n  format_version: 1,\n  sed: 3,\n)\n").unwrap();
    let out = command().arg("replay").arg(&f).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("typo.ron:3:"), "{err}");
    assert!(err.contains("seed"), "{err}");

    let out = command()
        .arg("replay")
        .arg(dir.path().join("missing.ron"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing.ron"));

    // A step that cannot run names itself.
    let mut sc = Scenario::load("scenarios/01-first-plastic-event.ron".as_ref()).unwrap();
    sc.actions.push(qmep::session::Done {
        step: qmep::session::Step::Readout,
        units: None,
    });
    sc.checkpoints.clear();
    let e = replay(&sc).unwrap_err().to_string();
    assert!(e.contains("step 6 (read-out sweep)"), "{e}");
}

/// A copy of shipped scenario 01 in a temporary directory, changed by `edit`.
fn edited(edit: impl FnOnce(&mut Scenario)) -> (tempfile::TempDir, std::path::PathBuf) {
    let mut sc = Scenario::load("scenarios/01-first-plastic-event.ron".as_ref()).unwrap();
    edit(&mut sc);
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("edited.ron");
    sc.save(&f).unwrap();
    (dir, f)
}

#[test]
fn a_changed_seed_or_kappa_fails_at_step_0_and_names_the_cells() {
    for (what, edit) in [
        (
            "seed",
            Box::new(|sc: &mut Scenario| sc.seed += 1) as Box<dyn Fn(&mut Scenario)>,
        ),
        ("kappa", Box::new(|sc: &mut Scenario| sc.params.kappa = 3.0)),
    ] {
        let mut sc = Scenario::load("scenarios/01-first-plastic-event.ron".as_ref()).unwrap();
        edit(&mut sc);
        let rep = replay(&sc).unwrap();
        let d = rep.divergence.clone().expect(what);
        assert_eq!(d.after, 0, "{what}");
        assert_eq!(d.step, None);
        assert_eq!(rep.steps_run, 0, "{what}: no step runs on the wrong glass");
        let cells = d
            .differences
            .iter()
            .find(|l| l.starts_with("cells: "))
            .expect(what);
        assert!(cells.contains("first at (x, y) ("), "{cells}");
        assert!(
            rep.summary()
                .starts_with("DIVERGED at step 0 (the prepared glass)")
        );
    }
    let (_dir, f) = edited(|sc| sc.seed += 1);
    let out = command().arg("replay").arg(&f).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("DIVERGED at step 0 (the prepared glass)"),
        "{text}"
    );
    assert!(text.contains("cells: "), "{text}");
}

#[test]
fn a_divergence_names_what_differs() {
    // The second step (an avalanche) drives a quarter cycle instead: the glass and step 1 agree.
    let mut sc = Scenario::load("scenarios/01-first-plastic-event.ron".as_ref()).unwrap();
    assert_eq!(sc.actions[1].step, qmep::session::Step::Avalanche);
    sc.actions[1].step = qmep::session::Step::Quarter;
    let rep = replay(&sc).unwrap();
    let d = rep.divergence.unwrap();
    assert_eq!(d.after, 2);
    assert_eq!(rep.initial, qmep::scenario::replay::Initial::Matched);
    assert!(
        d.differences
            .iter()
            .any(|l| l.starts_with("strain: expected ") || l.starts_with("slips: expected ")),
        "{:?}",
        d.differences
    );
}

#[test]
fn old_files_without_checkpoint_0_load_and_say_step_0_is_unchecked() {
    let (_dir, f) = edited(|sc| sc.checkpoints.retain(|c| c.after > 0));
    let out = command().arg("replay").arg(&f).output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("step 0 (the prepared glass) unchecked"),
        "{text}"
    );
}

#[test]
fn no_checkpoints_is_unverified_and_fails_unless_allowed() {
    let (_dir, f) = edited(|sc| sc.checkpoints.clear());
    let out = command().arg("replay").arg(&f).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("UNVERIFIED"), "{text}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--allow-unverified"), "{err}");
    let out = command()
        .args(["replay", "--allow-unverified"])
        .arg(&f)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
}

#[test]
fn the_summary_is_plain_text_and_json_is_available() {
    let out = command()
        .args(["replay", "scenarios/02-elastic-limit-cycle.ron"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("elastic limit cycle of period 1"), "{text}");
    for debug in ["Limit {", "Training(", "NoLimit(", "Some(", "class:"] {
        assert!(!text.contains(debug), "Rust debug text {debug:?} in {text}");
    }
    let out = command()
        .args(["replay", "--json", "scenarios/02-elastic-limit-cycle.ron"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let r = &v[0];
    assert_eq!(r["verdict"], "verified");
    assert_eq!(r["initial"], "matched");
    assert_eq!(r["matched"], r["checkpoints"]);
    assert!(r["cycle_state"].as_str().unwrap().contains("limit cycle"));
    assert!(r["divergence"].is_null());
}
