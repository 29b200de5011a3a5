//! `qmep bench engine`: the JSON the speed tables of docs/performance.md are made from (a smoke test of the
//! format and the flags, with tiny budgets; speed itself is never asserted here).

use std::process::Output;

use crate::common::{QMEP, qmep};

fn rows(o: &Output) -> Vec<serde_json::Value> {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice::<Vec<serde_json::Value>>(&o.stdout).expect("a JSON array")
}

#[test]
fn engine_json_has_one_row_per_size_and_protocol() {
    let o = qmep(&[
        "bench",
        "engine",
        "--sizes",
        "16,32",
        "--seconds",
        "0.02",
        "--json",
    ]);
    let rows = rows(&o);
    let keys: Vec<(u64, String)> = rows
        .iter()
        .map(|r| {
            (
                r["size"].as_u64().unwrap(),
                r["protocol"].as_str().unwrap().to_string(),
            )
        })
        .collect();
    let want: Vec<(u64, String)> = [16u64, 32]
        .iter()
        .flat_map(|&n| ["monotonic", "cycling"].map(|p| (n, p.to_string())))
        .collect();
    assert_eq!(keys, want);
    for r in &rows {
        assert!(r["slips_per_sec"].as_f64().unwrap() > 0.0, "{r}");
        assert!(r["slips"].as_u64().unwrap() > 0, "{r}");
        assert_eq!(r["lazy_trail"], serde_json::Value::Bool(true), "{r}");
    }
}

#[test]
fn exact_trail_is_reported_in_every_row() {
    let o = qmep(&[
        "bench",
        "engine",
        "--sizes",
        "32",
        "--seconds",
        "0.02",
        "--json",
        "--exact-trail",
    ]);
    for r in rows(&o) {
        assert_eq!(r["lazy_trail"], serde_json::Value::Bool(false), "{r}");
    }
}

#[test]
fn a_bad_budget_is_refused_with_a_message() {
    let o = qmep(&["bench", "engine", "--seconds", "0"]);
    assert_eq!(o.status.code(), Some(2), "{o:?}");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--seconds must be in (0, 600]"), "{err}");
}

#[test]
fn compare_runs_both_binaries_alternately_and_prints_ratios() {
    // The binary against itself: every row is there, with one value per round on each side
    // and the ratio of the medians.
    let me = QMEP;
    let o = qmep(&[
        "bench",
        "engine",
        "--sizes",
        "16",
        "--seconds",
        "0.02",
        "--rounds",
        "3",
        "--compare",
        me,
        "--json",
    ]);
    let rows = rows(&o);
    let protocols: Vec<&str> = rows
        .iter()
        .map(|r| r["protocol"].as_str().unwrap())
        .collect();
    assert_eq!(protocols, ["monotonic", "cycling"]);
    for r in &rows {
        assert_eq!(r["size"].as_u64(), Some(16), "{r}");
        assert_eq!(r["this_rounds"].as_array().unwrap().len(), 3, "{r}");
        assert_eq!(r["other_rounds"].as_array().unwrap().len(), 3, "{r}");
        let (this, other) = (r["this"].as_f64().unwrap(), r["other"].as_f64().unwrap());
        assert!(this > 0.0 && other > 0.0, "{r}");
        assert!(
            (r["ratio"].as_f64().unwrap() - this / other).abs() < 1e-9,
            "{r}"
        );
        // One round's ratios: the smallest and largest of this_k / other_k.
        let per_round: Vec<f64> = (0..3)
            .map(|k| r["this_rounds"][k].as_f64().unwrap() / r["other_rounds"][k].as_f64().unwrap())
            .collect();
        let (lo, hi) = (
            r["round_ratios"][0].as_f64().unwrap(),
            r["round_ratios"][1].as_f64().unwrap(),
        );
        assert_eq!(
            lo,
            per_round.iter().copied().fold(f64::INFINITY, f64::min),
            "{r}"
        );
        assert_eq!(
            hi,
            per_round.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            "{r}"
        );
    }
    // The table form names both binaries.
    let o = qmep(&[
        "bench",
        "engine",
        "--sizes",
        "16",
        "--seconds",
        "0.02",
        "--rounds",
        "1",
        "--compare",
        me,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(
        table.contains("| N | protocol | other | this | this / other | one round's |"),
        "{table}"
    );
    assert!(table.contains("| 16 | cycling |"), "{table}");
}

#[test]
fn compare_with_a_missing_binary_is_refused_with_a_message() {
    let o = qmep(&["bench", "engine", "--compare", "/nonexistent/qmep-old"]);
    assert_eq!(o.status.code(), Some(2), "{o:?}");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("--compare /nonexistent/qmep-old: no such file"),
        "{err}"
    );
}

#[test]
fn pass_prints_one_time_per_size_and_variant() {
    let o = qmep(&["bench", "pass", "--sizes", "8,16"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.contains("ns per bare pass"), "{text}");
    for n in ["8", "16"] {
        let row = text
            .lines()
            .find(|l| l.starts_with(&format!("| {n} |")))
            .unwrap_or_else(|| panic!("no row for N = {n} in {text}"));
        // The portable pass runs everywhere: a positive time; the others a time or "n/a".
        let cells: Vec<&str> = row.split('|').map(str::trim).collect();
        let portable: f64 = cells[2].parse().expect("a time in ns");
        assert!(portable > 0.0, "{row}");
        for c in &cells[3..5] {
            assert!(
                *c == "n/a" || c.parse::<f64>().is_ok_and(|t| t > 0.0),
                "{row}"
            );
        }
    }
}

#[test]
fn pass_refuses_a_size_out_of_range() {
    let o = qmep(&["bench", "pass", "--sizes", "2"]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("outside 4..=1024"), "{err}");
}
