//! Fuzzing the scenario loader: random bytes, truncations and mutations of the valid seed
//! scenarios (`tests/valid/scenario-*`, `scenarios/*.ron`) and of the invalid fixtures must end
//! in `Ok` or a message, never a panic or a hang; an accepted scenario must re-serialize stably
//! and, when small, open as a session.
//!
//! Bounded for CI; `QMEP_FUZZ_CASES=100000 cargo test --release --test integration fuzz_scenario` for a long
//! run.

use qmep::scenario::Scenario;
use qmep::session::Session;

use crate::common::fuzz::{corpus, text_loader_fuzz};

fn seeds() -> Vec<Vec<u8>> {
    let mut v: Vec<Vec<u8>> = corpus("tests/valid", "scenario-")
        .into_iter()
        .chain(corpus("tests/invalid", "scenario-"))
        .map(|(_, b)| b)
        .collect();
    if std::path::Path::new("scenarios").is_dir() {
        v.extend(corpus("scenarios", "").into_iter().map(|(_, b)| b));
    }
    assert!(v.len() >= 3);
    v
}

/// Parses as `Scenario::load` does after reading the file; never panics.
fn check(bytes: Vec<u8>) {
    let Ok(text) = qmep::io::diag::text_from_bytes(bytes, None) else {
        return;
    };
    if let Ok(sc) = Scenario::parse(&text, "fuzz.ron") {
        let once = sc.to_ron();
        let again = Scenario::parse(&once, "again.ron").expect("a saved scenario loads back");
        assert_eq!(again.to_ron(), once);
        if sc.params.size <= 16 {
            let _ = Session::new(sc.setup());
        }
    }
}

text_loader_fuzz!(
    check,
    seeds,
    random_ron_like_text,
    "[()\\[\\]:,\"a-z_0-9 .\\-\n]{0,300}"
);
