//! Fuzzing the state loader: random bytes, truncations, byte- and token-level mutations of the
//! valid seed files in `tests/valid/`, and structured edits of a parsed state must all end in
//! `Ok` or a diagnostic, never a panic or a hang.
//!
//! Bounded for CI (a few hundred cases per property, seconds in all). For a longer manual run:
//! `QMEP_FUZZ_CASES=200000 cargo test --release --test integration fuzz_state`.

use std::path::Path;

use proptest::prelude::*;
use qmep::io::Format;
use qmep::io::diag::text_from_bytes;
use qmep::io::state::{StateFile, load_str, parse_state};

use crate::common::fuzz::{apply, cases, edit};

/// The seed corpus: every valid state file, with its format.
fn corpus() -> Vec<(String, Format)> {
    let mut v = Vec::new();
    for e in std::fs::read_dir("tests/valid").unwrap() {
        let p = e.unwrap().path();
        let n = p.file_name().unwrap().to_string_lossy().into_owned();
        if !n.starts_with("state-") {
            continue;
        }
        let f = Format::from_path(&p).unwrap();
        v.push((std::fs::read_to_string(&p).unwrap(), f));
    }
    v.sort_by(|a, b| a.0.cmp(&b.0));
    assert!(!v.is_empty());
    v
}

/// Loads bytes as the CLI would: text check, then the full loader. Never panics; when it
/// accepts, the rebuilt lattice agrees with the file.
fn check(bytes: Vec<u8>, format: Format) {
    let Ok(text) = text_from_bytes(bytes, Some(Path::new("fuzz"))) else {
        return;
    };
    if let Ok(l) = load_str(&text, format, Some(Path::new("fuzz"))) {
        assert_eq!(l.lattice.hash(), l.state.hash);
        assert_eq!(l.lattice.configuration(), l.state.ell.as_slice());
    }
}

proptest! {
    #![proptest_config(cases(256))]

    #[test]
    fn random_bytes_are_refused(bytes in prop::collection::vec(any::<u8>(), 0..2048),
                                json in any::<bool>()) {
        let f = if json { Format::Json } else { Format::Ron };
        check(bytes, f);
    }

    #[test]
    fn random_text_is_refused(text in "[{}\\[\\]():,\"a-z0-9 .\\-\n]{0,400}", json in any::<bool>()) {
        let f = if json { Format::Json } else { Format::Ron };
        check(text.into_bytes(), f);
    }

    #[test]
    fn mutated_seed_files_never_panic(which in any::<prop::sample::Index>(),
                                      edits in prop::collection::vec(edit(), 1..6)) {
        let corpus = corpus();
        let (src, f) = &corpus[which.index(corpus.len())];
        let mut bytes = src.clone().into_bytes();
        for e in &edits {
            bytes = apply(&bytes, e);
        }
        check(bytes, *f);
    }

    #[test]
    fn every_truncation_is_refused(which in any::<prop::sample::Index>(),
                                   cut in any::<prop::sample::Index>()) {
        let corpus = corpus();
        let (src, f) = &corpus[which.index(corpus.len())];
        let at = cut.index(src.len());
        let text = String::from_utf8_lossy(&src.as_bytes()[..at]).into_owned();
        prop_assert!(parse_state(&text, *f, None).is_err(), "a truncated file loaded");
    }

    #[test]
    fn structured_edits_never_panic(ell in prop::collection::vec((0usize..16, -40i32..40), 0..4),
                                    first in prop::collection::vec((0usize..16, -100i32..100), 0..3),
                                    size in prop::option::of(0usize..2000),
                                    strain in prop::option::of(any::<i64>()),
                                    pop in any::<bool>()) {
        let src = std::fs::read_to_string("tests/valid/state-fresh.json").unwrap();
        let mut st: StateFile = serde_json::from_str(&src).unwrap();
        for (i, l) in ell {
            st.ell[i] = l;
            st.hash = qmep::model::config_hash(&st.ell);
        }
        for (i, f) in first {
            st.landscape[i].first = f;
        }
        if let Some(s) = size {
            st.params.size = s;
        }
        if let Some(e) = strain {
            st.strain_fixed = e;
            st.strain = st.params.scale().strain_of(e);
        }
        if pop {
            st.landscape[3].increment.pop();
        }
        let text = serde_json::to_string(&st).unwrap();
        check(text.into_bytes(), Format::Json);
    }
}
