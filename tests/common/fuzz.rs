//! Shared pieces of the fuzz tests: the case budget (`QMEP_FUZZ_CASES`), a seed corpus reader
//! and byte/token-level mutations of seed files.

#![allow(dead_code)]

use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence};

/// The proptest configuration: `default` cases, or `QMEP_FUZZ_CASES` for a long manual run.
/// Failures are not persisted to files: each crash found becomes an explicit regression test.
pub fn cases(default: u32) -> Config {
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

/// The files of `dir` whose name starts with `prefix`, sorted, as (name, bytes).
pub fn corpus(dir: &str, prefix: &str) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            let n = p.file_name().unwrap().to_string_lossy();
            n.starts_with(prefix) && !n.ends_with(".expected") && !n.ends_with(".md")
        })
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read(&p).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

/// One edit of a file.
#[derive(Debug, Clone)]
pub enum Edit {
    Flip(usize, u8),
    Insert(usize, u8),
    Delete(usize, usize),
    Duplicate(usize, usize, usize),
    Number(usize, String),
    Truncate(usize),
}

pub fn edit() -> impl Strategy<Value = Edit> {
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
pub fn apply(src: &[u8], e: &Edit) -> Vec<u8> {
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

/// The seed chosen by `which` with every edit applied in turn.
pub fn mutate(seeds: &[Vec<u8>], which: prop::sample::Index, edits: &[Edit]) -> Vec<u8> {
    let mut bytes = seeds[which.index(seeds.len())].clone();
    for e in edits {
        bytes = apply(&bytes, e);
    }
    bytes
}

/// The seed chosen by `which`, cut at the position chosen by `cut` (anywhere, ends included).
pub fn truncate(
    seeds: &[Vec<u8>],
    which: prop::sample::Index,
    cut: prop::sample::Index,
) -> Vec<u8> {
    let b = &seeds[which.index(seeds.len())];
    b[..cut.index(b.len() + 1)].to_vec()
}

/// The fuzz tests of a loader of text files: random bytes, random text `$text` of the format's
/// characters (`$alphabet`, a proptest regex), and mutations and truncations of the seed files
/// `$seeds()`; each input is handed to `$check(Vec<u8>)`, which must not panic. Cases:
/// [`cases`]`(256)`.
macro_rules! text_loader_fuzz {
    ($check:ident, $seeds:ident, $text:ident, $alphabet:literal) => {
        ::proptest::proptest! {
            #![proptest_config($crate::common::fuzz::cases(256))]

            #[test]
            fn random_bytes(
                bytes in ::proptest::collection::vec(::proptest::prelude::any::<u8>(), 0..1024),
            ) {
                $check(bytes);
            }

            #[test]
            fn $text(text in $alphabet) {
                $check(text.into_bytes());
            }

            #[test]
            fn mutated_seeds(
                which in ::proptest::prelude::any::<::proptest::sample::Index>(),
                edits in ::proptest::collection::vec($crate::common::fuzz::edit(), 1..6),
            ) {
                $check($crate::common::fuzz::mutate(&$seeds(), which, &edits));
            }

            #[test]
            fn truncations(
                which in ::proptest::prelude::any::<::proptest::sample::Index>(),
                cut in ::proptest::prelude::any::<::proptest::sample::Index>(),
            ) {
                $check($crate::common::fuzz::truncate(&$seeds(), which, cut));
            }
        }
    };
}

pub(crate) use text_loader_fuzz;
