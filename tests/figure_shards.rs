//! `qmep figure --shard K/N` + `qmep merge` reproduce the unsharded figure bit for bit, and bad
//! input is refused with a message and exit code 2.

use std::path::Path;

use crate::common::command;

const SMALL: [&str; 10] = [
    "--size",
    "8",
    "--realizations",
    "5",
    "--cycles",
    "100",
    "--amps",
    "0.02,0.05",
    "--readout-amps",
    "0.01,0.02,0.04",
];

/// Every CSV panel of fig2.
const FIG2_CSV: [&str; 6] = [
    "fig2_regimes.csv",
    "fig2A_sequential.csv",
    "fig2B_parallel.csv",
    "fig2C_dmin.csv",
    "fig2D_eps_min.csv",
    "fig2_transient.csv",
];

fn run_ok(args: &[&str]) {
    let out = command().args(args).arg("--no-progress").output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn sharded_figure_equals_unsharded() {
    let d = tempfile::tempdir().unwrap();
    let whole = d.path().join("whole");
    let shards = d.path().join("shards");
    let merged = d.path().join("merged");
    let w = whole.to_str().unwrap();
    run_ok(&[&["figure", "fig2", "--out", w], &SMALL[..]].concat());
    for k in ["1/3", "2/3", "3/3"] {
        run_ok(
            &[
                &[
                    "figure",
                    "fig2",
                    "--out",
                    shards.to_str().unwrap(),
                    "--shard",
                    k,
                ],
                &SMALL[..],
            ]
            .concat(),
        );
    }
    let files: Vec<String> = (1..=3)
        .map(|k| {
            shards
                .join(format!("shard-{k}-of-3.json"))
                .to_str()
                .unwrap()
                .to_string()
        })
        .collect();
    let mut cmd = command();
    cmd.arg("merge")
        .args(&files)
        .args(["--out", merged.to_str().unwrap()]);
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in FIG2_CSV {
        assert_eq!(read(&whole.join(f)), read(&merged.join(f)), "{f}");
    }
    let strip = |p: &Path| -> serde_json::Value {
        let mut v: serde_json::Value = serde_json::from_str(&read(p)).unwrap();
        v.as_object_mut().unwrap().remove("wall_seconds");
        v
    };
    let s = strip(&whole.join("summary.json"));
    assert_eq!(s, strip(&merged.join("summary.json")));
    for k in ["eps_hys", "eps_irr", "sigma_ini"] {
        assert!(s.get(k).is_some(), "summary lacks {k}");
    }
    // A missing shard is refused.
    let out = command()
        .arg("merge")
        .args(&files[..2])
        .args(["--out", merged.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing"));
}

#[test]
fn bad_input_is_refused_clearly() {
    let d = tempfile::tempdir().unwrap();
    let o = d.path().to_str().unwrap();
    for (args, needle) in [
        (vec!["figure", "fig9", "--out", o], "unknown figure"),
        (
            vec!["figure", "fig2", "--out", o, "--amps", "0.05,0.02"],
            "increasing",
        ),
        (vec!["figure", "fig2", "--out", o, "--shard", "4/3"], "K/N"),
        (
            vec!["figure", "fig2", "--out", o, "--strength", "strong"],
            "--strength",
        ),
        (vec!["train", "--amp", "0.05", "--prep", "old"], "--prep"),
        (vec!["train", "--amp", "0", "--size", "8"], "--amp"),
        (vec!["train", "--amp", "0.05", "--size", "2"], "size"),
    ] {
        let out = command().args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn train_json_reports_the_limit_cycle() {
    let out = command()
        .args([
            "train", "--size", "8", "--seed", "3", "--amp", "0.03", "--cycles", "500", "--json",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for k in [
        "transient",
        "period",
        "slips_per_cycle",
        "class",
        "cycles_run",
    ] {
        assert!(v.get(k).is_some(), "{k} missing: {v}");
    }
    let class = v["class"].as_str().unwrap();
    assert!(["elastic", "plastic1", "multi", "none"].contains(&class));
    if class != "none" {
        assert_eq!(
            v["cycles_run"].as_u64().unwrap(),
            v["transient"].as_u64().unwrap() + v["period"].as_u64().unwrap()
        );
    }
}

#[test]
fn the_first_shards_of_a_run_merge_into_the_shorter_run() {
    // Shards 1 and 2 of a 6-realization run hold realizations 0..3: merged with --partial they
    // are the 4-realization figure, bit for bit; a gap (shards 1 and 3) is refused.
    let d = tempfile::tempdir().unwrap();
    let short = d.path().join("short");
    let shards = d.path().join("shards");
    let merged = d.path().join("merged");
    let with = |reals: &str| -> Vec<String> {
        let mut v: Vec<String> = SMALL.iter().map(|s| s.to_string()).collect();
        v[3] = reals.into();
        v
    };
    let mut a = vec!["figure".to_string(), "fig2".into(), "--out".into()];
    a.push(short.to_str().unwrap().into());
    a.extend(with("4"));
    run_ok(&a.iter().map(String::as_str).collect::<Vec<_>>());
    for k in ["1/3", "2/3", "3/3"] {
        let mut a = vec!["figure".to_string(), "fig2".into(), "--out".into()];
        a.push(shards.to_str().unwrap().into());
        a.extend(["--shard".to_string(), k.into()]);
        a.extend(with("6"));
        run_ok(&a.iter().map(String::as_str).collect::<Vec<_>>());
    }
    let file = |k: usize| shards.join(format!("shard-{k}-of-3.json"));
    let out = command()
        .arg("merge")
        .args([file(1), file(2)])
        .args(["--partial", "--out", merged.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("first 4 of 6"));
    for f in ["fig2_regimes.csv", "fig2B_parallel.csv", "fig2C_dmin.csv"] {
        assert_eq!(read(&short.join(f)), read(&merged.join(f)), "{f}");
    }
    let strip = |p: &Path| -> serde_json::Value {
        let mut v: serde_json::Value = serde_json::from_str(&read(p)).unwrap();
        v.as_object_mut().unwrap().remove("wall_seconds");
        v
    };
    assert_eq!(
        strip(&short.join("summary.json")),
        strip(&merged.join("summary.json"))
    );
    let out = command()
        .arg("merge")
        .args([file(1), file(3)])
        .args(["--partial", "--out", merged.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("realization 2 is missing"), "{err}");
}

#[test]
fn the_multiple_memory_figure_shards_and_merges_and_refuses_its_option_elsewhere() {
    let d = tempfile::tempdir().unwrap();
    let whole = d.path().join("whole");
    let shards = d.path().join("shards");
    let merged = d.path().join("merged");
    let mem = |out: &Path, extra: &[&str]| {
        let mut a = vec!["figure", "memories", "--out", out.to_str().unwrap()];
        a.extend_from_slice(&SMALL);
        a.extend_from_slice(&["--alternate", "0.015"]);
        a.extend_from_slice(extra);
        run_ok(&a);
    };
    mem(&whole, &[]);
    for k in ["1/2", "2/2"] {
        mem(&shards, &["--shard", k]);
    }
    let files: Vec<String> = ["shard-1-of-2.json", "shard-2-of-2.json"]
        .iter()
        .map(|f| shards.join(f).to_string_lossy().into_owned())
        .collect();
    let out = command()
        .arg("merge")
        .args(&files)
        .arg("--out")
        .arg(&merged)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in [
        "memoriesA_sequential.csv",
        "memoriesB_parallel.csv",
        "memoriesC_dips.csv",
    ] {
        assert_eq!(read(&whole.join(f)), read(&merged.join(f)), "{f}");
    }
    let s = read(&merged.join("summary.json"));
    assert!(
        s.contains("\"eps_2\": 0.015") && s.contains("verdict"),
        "{s}"
    );
    // The option belongs to this figure only.
    let out = command()
        .args([
            "figure",
            "fig2",
            "--out",
            d.path().join("x").to_str().unwrap(),
        ])
        .args(SMALL)
        .args(["--alternate", "0.015", "--no-progress"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--alternate applies to `qmep figure memories` only"),
        "{err}"
    );
    // And is a driving amplitude.
    let out = command()
        .args([
            "figure",
            "memories",
            "--out",
            d.path().join("y").to_str().unwrap(),
        ])
        .args(SMALL)
        .args(["--alternate", "-0.01", "--no-progress"])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn shards_of_figure_all_count_toward_a_larger_run_of_one_figure() {
    // `figure all` at 2 realizations, with the default amplitudes (fig2's are a subset of
    // all's) and fig2 at 4 realizations: the all shard gives realizations 0-1 of fig2's run,
    // fig2's shard 2/2 gives 2-3, and `merge --figure fig2` of the two is fig2 at 4 itself.
    let d = tempfile::tempdir().unwrap();
    let p = |s: &str| d.path().join(s).to_str().unwrap().to_string();
    let base = ["--size", "8", "--cycles", "100"];
    let go = |args: &[&str]| run_ok(&[args, &base[..]].concat());
    go(&[
        "figure",
        "all",
        "--realizations",
        "2",
        "--shard",
        "1/1",
        "--out",
        &p("all"),
    ]);
    go(&[
        "figure",
        "fig2",
        "--realizations",
        "4",
        "--shard",
        "2/2",
        "--out",
        &p("tail"),
    ]);
    go(&[
        "figure",
        "fig2",
        "--realizations",
        "4",
        "--out",
        &p("whole"),
    ]);
    let all_shard = p("all/shard-1-of-1.json");
    let fig2_shard = p("tail/shard-2-of-2.json");
    let out = command()
        .args([
            "merge",
            "--figure",
            "fig2",
            &all_shard,
            &fig2_shard,
            "--out",
            &p("merged"),
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(
        err.contains("2 realizations of the all run count toward fig2"),
        "{err}"
    );
    let (whole, merged) = (d.path().join("whole"), d.path().join("merged"));
    for f in FIG2_CSV {
        assert_eq!(read(&whole.join(f)), read(&merged.join(f)), "{f}");
    }
    // Without a fig2 shard there is no fig2 run to count toward; without --figure the two
    // figures do not mix; a run of another model does not count.
    go(&[
        "figure",
        "all",
        "--realizations",
        "2",
        "--shard",
        "1/1",
        "--seed",
        "9",
        "--out",
        &p("other"),
    ]);
    let other_shard = p("other/shard-1-of-1.json");
    for (args, needle) in [
        (
            vec!["merge", "--figure", "fig2", &all_shard],
            "none of the files",
        ),
        (
            vec!["merge", &all_shard, &fig2_shard],
            "is a shard of figure",
        ),
        (
            vec!["merge", "--figure", "fig2", &other_shard, &fig2_shard],
            "master seed",
        ),
    ] {
        let out = command()
            .args(&args)
            .args(["--out", &p("refused")])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}
