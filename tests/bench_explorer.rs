//! `qmep bench explorer`, run tiny: it measures what it says (memory and frame time at each
//! count, a rate against the replay on the same final state) and refuses bad counts.

use crate::common::qmep;

#[test]
fn bench_explorer_reports_memory_frames_and_rate() {
    let out = qmep(&[
        "bench",
        "explorer",
        "--size",
        "8",
        "--cycles",
        "5,40",
        "--frames",
        "2",
        "--rate-cycles",
        "10",
        "--rounds",
        "1",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let mem = v["memory"].as_array().expect("memory rows");
    let cycles: Vec<u64> = mem.iter().map(|m| m["cycles"].as_u64().unwrap()).collect();
    assert_eq!(cycles, [5, 40]);
    for m in mem {
        assert!(m["resident_mb"].as_f64().unwrap() > 1.0, "{m}");
        let f = m["frame_ms"].as_f64().unwrap();
        assert!(f > 0.0 && f <= m["frame_max_ms"].as_f64().unwrap(), "{m}");
        assert!(m["curve_points"].as_u64().unwrap() >= 1);
        assert!(m["avalanches_kept"].as_u64().unwrap() <= m["avalanches"].as_u64().unwrap());
    }
    let r = &v["rate"];
    assert_eq!(r["cycles"], 10);
    let ratio = r["ratio"].as_f64().unwrap();
    assert!(ratio.is_finite() && ratio > 0.0, "{r}");
    assert!(r["frames"].as_u64().unwrap() >= 1);
    assert_eq!(v["size"], 8);
}

#[test]
fn bench_explorer_refuses_decreasing_counts() {
    let out = qmep(&["bench", "explorer", "--cycles", "100,10"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--cycles must be increasing"), "{err}");
}
