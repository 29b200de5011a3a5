//! The fixture suite: every file in `tests/invalid/` is one failure mode and must be refused
//! with exactly the message in its `.expected` file; every file in `tests/valid/` must load.
//!
//! File names choose the loader: `state-*` (state files, `io::state::load`), `scenario-*`
//! (`Scenario::load`), `config-*` (`tui::settings::load`: the file as the explorer reads it), `cli-*.args` (a `qmep` command line, one
//! argument per line; the `.expected` file starts with `exit CODE`).
//! Run with `QMEP_BLESS=1` to rewrite the `.expected` files after reviewing a wording change.

use std::path::{Path, PathBuf};

use crate::common::command;

fn files(dir: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            let ext = p.extension().and_then(|e| e.to_str()).unwrap_or("");
            !matches!(ext, "expected" | "md")
        })
        .collect();
    v.sort();
    v
}

fn name(p: &Path) -> String {
    p.file_name().unwrap().to_string_lossy().into_owned()
}

/// What the loader (or the binary) says about an invalid fixture.
fn refusal(p: &Path) -> String {
    let n = name(p);
    if n.starts_with("state-") {
        match qmep::io::state::load(p) {
            Ok(_) => panic!("{n}: accepted, but it is in tests/invalid"),
            Err(d) => d.to_string(),
        }
    } else if n.starts_with("scenario-") {
        match qmep::scenario::Scenario::load(p) {
            Ok(_) => panic!("{n}: accepted, but it is in tests/invalid"),
            Err(e) => e.to_string(),
        }
    } else if n.starts_with("config-") {
        match qmep::tui::settings::load(p) {
            Ok(_) => panic!("{n}: accepted, but it is in tests/invalid"),
            Err(e) => e.to_string(),
        }
    } else if n.starts_with("cli-") {
        let text = std::fs::read_to_string(p).unwrap();
        let args: Vec<&str> = text.lines().filter(|l| !l.is_empty()).collect();
        let out = command().args(&args).output().unwrap();
        assert!(!out.status.success(), "{n}: qmep {args:?} succeeded");
        let code = out.status.code().expect("an exit code, not a signal");
        format!(
            "exit {code}\n{}",
            String::from_utf8_lossy(&out.stderr).trim_end()
        )
    } else {
        panic!("{n}: no loader for this prefix (state-, scenario-, config-, cli-)")
    }
}

#[test]
fn every_invalid_file_is_refused_with_its_message() {
    let bless = std::env::var_os("QMEP_BLESS").is_some();
    let mut failures = Vec::new();
    let all = files("tests/invalid");
    assert!(all.len() >= 20, "the suite lost fixtures");
    for p in all {
        let got = refusal(&p);
        assert!(!got.contains("panicked"), "{}: {got}", name(&p));
        let exp_path = PathBuf::from(format!("{}.expected", p.display()));
        if bless {
            std::fs::write(&exp_path, format!("{got}\n")).unwrap();
            continue;
        }
        let want = std::fs::read_to_string(&exp_path)
            .unwrap_or_else(|_| panic!("{} has no .expected file", name(&p)));
        if want.trim_end() != got.trim_end() {
            failures.push(format!(
                "{}:\n--- expected\n{}\n--- got\n{}",
                name(&p),
                want.trim_end(),
                got
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn every_valid_file_loads() {
    let all = files("tests/valid");
    assert!(!all.is_empty());
    for p in all {
        let n = name(&p);
        if n.starts_with("state-") {
            let l = qmep::io::state::load(&p).unwrap_or_else(|d| panic!("{n}: {d}"));
            assert_eq!(l.lattice.hash(), l.state.hash, "{n}");
            assert_eq!(l.lattice.configuration(), l.state.ell.as_slice(), "{n}");
        } else if n.starts_with("scenario-") {
            let sc = qmep::scenario::Scenario::load(&p).unwrap_or_else(|e| panic!("{n}: {e}"));
            let back = qmep::scenario::Scenario::parse(&sc.to_ron(), &n).unwrap();
            assert_eq!(back, sc, "{n}: does not round-trip");
        } else if n.starts_with("config-") {
            qmep::tui::settings::load(&p).unwrap_or_else(|e| panic!("{n}: {e}"));
        } else if n.starts_with("cli-") {
            let text = std::fs::read_to_string(&p).unwrap();
            let args: Vec<&str> = text.lines().filter(|l| !l.is_empty()).collect();
            let out = command().args(&args).output().unwrap();
            assert!(
                out.status.success(),
                "{n}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
        } else {
            panic!("{n}: no loader for this prefix (state-, scenario-, config-, cli-)");
        }
    }
}
