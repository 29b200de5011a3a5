//! Fuzzing the state loader: random bytes, truncations, byte- and token-level mutations of the
//! valid seed files in `tests/valid/`, and structured edits of a parsed state must all end in
//! `Ok` or a diagnostic, never a panic or a hang.
//!
//! Bounded for CI (a few hundred cases per property, seconds in all). For a longer manual run:
//! `QMEP_FUZZ_CASES=200000 cargo test --release --test fuzz_state`.

use std::path::Path;

use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence};
use qmep::io::Format;
use qmep::io::diag::text_from_bytes;
use qmep::io::state::{StateFile, load_str, parse_state};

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

fn cases(default: u32) -> Config {
    let n = std::env::var("QMEP_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default);
    Config {
        cases: n,
        failure_persistence: Some(Box::new(FileFailurePersistence::Off)),
        ..Config::default()
    }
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

/// One edit of a file.
#[derive(Debug, Clone)]
enum Edit {
    Flip(usize, u8),
    Insert(usize, u8),
    Delete(usize, usize),
    Duplicate(usize, usize, usize),
    Number(usize, String),
    Truncate(usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    let pos = any::<prop::sample::Index>();
    prop_oneof![
        (pos.clone(), any::<u8>()).prop_map(|(i, b)| Edit::Flip(i.index(usize::MAX), b)),
        (
            pos.clone(),
            prop::sample::select(b"{}[](),:\"-.0123456789eE\n aN".to_vec())
        )
            .prop_map(|(i, b)| Edit::Insert(i.index(usize::MAX), b)),
        (pos.clone(), 1usize..64).prop_map(|(i, n)| Edit::Delete(i.index(usize::MAX), n)),
        (pos.clone(), 1usize..200, pos.clone()).prop_map(|(i, n, j)| Edit::Duplicate(
            i.index(usize::MAX),
            n,
            j.index(usize::MAX)
        )),
        (
            pos.clone(),
            prop_oneof![
                Just("-1".to_string()),
                Just("0".to_string()),
                Just("1e308".to_string()),
                Just("-9223372036854775808".to_string()),
                Just("18446744073709551615".to_string()),
                Just("4294967296".to_string()),
                Just("NaN".to_string()),
                Just("inf".to_string()),
                any::<i64>().prop_map(|v| v.to_string()),
                any::<f64>().prop_map(|v| v.to_string()),
            ]
        )
            .prop_map(|(i, s)| Edit::Number(i.index(usize::MAX), s)),
        pos.prop_map(|i| Edit::Truncate(i.index(usize::MAX))),
    ]
}

/// Applies an edit; `Number` replaces the run of digits at or after the position.
fn apply(src: &[u8], e: &Edit) -> Vec<u8> {
    let n = src.len().max(1);
    let mut v = src.to_vec();
    match e {
        Edit::Flip(i, b) => {
            if !v.is_empty() {
                v[i % n] ^= b | 1;
            }
        }
        Edit::Insert(i, b) => v.insert(i % (v.len() + 1), *b),
        Edit::Delete(i, k) => {
            let a = i % n;
            let b = (a + k).min(v.len());
            v.drain(a.min(v.len())..b);
        }
        Edit::Duplicate(i, k, j) => {
            let a = (i % n).min(v.len());
            let b = (a + k).min(v.len());
            let chunk = v[a..b].to_vec();
            let at = j % (v.len() + 1);
            v.splice(at..at, chunk);
        }
        Edit::Number(i, s) => {
            let start = (i % n..v.len()).find(|&k| v[k].is_ascii_digit());
            if let Some(a) = start {
                let b = (a..v.len())
                    .find(|&k| !(v[k].is_ascii_digit() || b".eE-+".contains(&v[k])))
                    .unwrap_or(v.len());
                v.splice(a..b, s.bytes());
            }
        }
        Edit::Truncate(i) => v.truncate(i % n),
    }
    v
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
