//! The floors of ARCHITECTURE.md, checked on the source (what a workspace of one crate per floor
//! would make the compiler check). Every path that a file of `src/` names to a module of ours —
//! `crate::…` (also inside `use crate::{…}` groups), `super::…` resolved from the file's place
//! in the module tree, `qmep::…` in `main.rs` — must be an arrow that [`ALLOWED`] holds; the
//! arrows there must point down, floor by floor; and `src/model/` names nothing of terminals,
//! files, threads or progress bars. `docs/floors.json` is the same picture as parts, arrows and
//! what must never be, and is held against [`ALLOWED`] too.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Every top-level module of `src/` (and `main`, the binary) with the modules it may import.
/// A new arrow is a new entry here, and it must point to a lower floor.
const ALLOWED: &[(&str, &[&str])] = &[
    ("model", &[]),
    ("text", &[]),
    ("protocol", &["model"]),
    ("observe", &["model"]),
    ("graph", &["model", "protocol"]),
    ("preisach", &["model", "observe", "protocol"]),
    ("io", &["model"]),
    ("ensemble", &["model", "protocol", "observe", "io"]),
    ("session", &["model", "protocol", "preisach", "text"]),
    (
        "report",
        &["model", "protocol", "observe", "preisach", "io", "ensemble"],
    ),
    ("scenario", &["model", "io", "session", "text"]),
    ("config", &["model", "io", "session"]),
    ("benchmark", &["model", "protocol", "preisach", "ensemble"]),
    (
        "tui",
        &[
            "model", "protocol", "observe", "graph", "io", "ensemble", "session", "scenario",
            "config", "report", "text",
        ],
    ),
    (
        "cli",
        &[
            "model",
            "protocol",
            "graph",
            "io",
            "ensemble",
            "session",
            "scenario",
            "config",
            "report",
            "benchmark",
            "tui",
        ],
    ),
    ("main", &["cli"]),
];

/// Paths a line of `src/model/` may not contain, and why.
const FORBIDDEN: [(&str, &str); 10] = [
    ("ratatui", "a terminal"),
    ("crossterm", "a terminal"),
    ("indicatif", "a progress bar"),
    ("plotters", "plotting"),
    ("rayon", "threads"),
    ("std::thread", "threads"),
    ("std::fs", "files"),
    ("std::io", "files"),
    ("std::process", "processes"),
    ("std::env", "the environment"),
];

fn allowed() -> BTreeMap<&'static str, BTreeSet<&'static str>> {
    ALLOWED
        .iter()
        .map(|(m, deps)| (*m, deps.iter().copied().collect()))
        .collect()
}

/// The floor of every module: 0 for one that imports nothing of ours, else one above the
/// highest it may import. Panics on a circle.
fn floors() -> BTreeMap<&'static str, usize> {
    fn floor(
        m: &'static str,
        a: &BTreeMap<&'static str, BTreeSet<&'static str>>,
        done: &mut BTreeMap<&'static str, usize>,
        path: &mut Vec<&'static str>,
    ) -> usize {
        if let Some(&f) = done.get(m) {
            return f;
        }
        assert!(
            !path.contains(&m),
            "the allowed arrows run in a circle: {path:?} -> {m}"
        );
        path.push(m);
        let deps = a
            .get(m)
            .unwrap_or_else(|| panic!("{m} is allowed but not listed"));
        let f = deps
            .iter()
            .map(|d| floor(d, a, done, path) + 1)
            .max()
            .unwrap_or(0);
        path.pop();
        done.insert(m, f);
        f
    }
    let a = allowed();
    let mut done = BTreeMap::new();
    for m in a.keys() {
        floor(m, &a, &mut done, &mut Vec::new());
    }
    done
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The module path of a file under `src/`: `src/a/b.rs` and `src/a/b/mod.rs` are `a::b`,
/// `src/lib.rs` is the crate root (empty), `src/main.rs` is `main`.
fn module_of(file: &Path) -> Vec<String> {
    let rel = file.strip_prefix("src").unwrap();
    let mut parts: Vec<String> = rel
        .iter()
        .map(|s| s.to_string_lossy().trim_end_matches(".rs").to_string())
        .collect();
    if parts.last().is_some_and(|l| l == "mod" || l == "lib") {
        parts.pop();
    }
    parts
}

/// A line of code without its comment and the contents of its string literals.
fn code_of(line: &str) -> String {
    let mut out = String::new();
    let mut in_str = false;
    let mut prev = ' ';
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        if in_str {
            if c == '"' && prev != '\\' {
                in_str = false;
                out.push('"');
            }
            prev = if prev == '\\' && c == '\\' { ' ' } else { c };
            continue;
        }
        if c == '/' && chars.peek() == Some(&'/') {
            break;
        }
        if c == '"' && prev != '\'' {
            in_str = true;
        }
        out.push(c);
        prev = c;
    }
    out
}

/// The first path segments named by the text after `prefix::` (one name, or every entry of a
/// `{…}` group).
fn heads(rest: &str) -> Vec<String> {
    let ident = |s: &str| -> String {
        s.trim_start()
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect()
    };
    let Some(group) = rest.strip_prefix('{') else {
        return vec![ident(rest)];
    };
    let (mut depth, mut start, mut out) = (0usize, 0usize, Vec::new());
    for (i, c) in group.char_indices() {
        match c {
            '{' => depth += 1,
            '}' if depth == 0 => {
                out.push(ident(&group[start..i]));
                break;
            }
            '}' => depth -= 1,
            ',' if depth == 0 => {
                out.push(ident(&group[start..i]));
                start = i + 1;
            }
            _ => {}
        }
    }
    out.retain(|h| !h.is_empty());
    out
}

/// Every top-level module of ours that `code` (a line of the file of module `here`, inside
/// `inline` nested inline modules) names, with the path as written.
/// Only paths that start in the first `own` bytes count (the rest of `code` is the statement's
/// continuation, read for its `{…}` groups).
fn arrows(code: &str, own: usize, here: &[String], inline: usize) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let bytes = code.as_bytes();
    let starts_word =
        |i: usize| i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_');
    for prefix in ["crate::", "qmep::", "super::"] {
        let mut from = 0;
        while let Some(k) = code[from..].find(prefix) {
            let i = from + k;
            if i >= own {
                break;
            }
            from = i + prefix.len();
            if !starts_word(i) || (prefix == "super::" && code[..i].ends_with("super::")) {
                continue;
            }
            let written: String = code[i..]
                .chars()
                .take_while(|c| !c.is_whitespace() && *c != ';' && *c != '(')
                .collect();
            match prefix {
                "super::" => {
                    let mut rest = &code[i..];
                    let mut up: usize = 0;
                    while let Some(r) = rest.strip_prefix("super::") {
                        up += 1;
                        rest = r;
                    }
                    // Inside an inline module, the first `super`s climb out of it only.
                    let up_in_file = up.saturating_sub(inline);
                    if up <= inline || rest.starts_with('*') {
                        continue;
                    }
                    assert!(
                        up_in_file <= here.len(),
                        "{written}: more super:: than the module {here:?} is deep"
                    );
                    let base = &here[..here.len() - up_in_file];
                    match base.first() {
                        Some(top) => out.push((top.clone(), written)),
                        None => {
                            for h in heads(rest) {
                                out.push((h, written.clone()));
                            }
                        }
                    }
                }
                _ => {
                    for h in heads(&code[from..]) {
                        out.push((h, written.clone()));
                    }
                }
            }
        }
    }
    out
}

/// `(file:line, from, to, path)` for every arrow between top-level modules in `src/`.
fn every_arrow() -> Vec<(String, String, String, String)> {
    let mut files = Vec::new();
    rust_files(Path::new("src"), &mut files);
    files.sort();
    let mut found = Vec::new();
    for f in &files {
        let here = module_of(f);
        let Some(top) = here.first().cloned() else {
            continue; // lib.rs only declares the modules
        };
        let text = std::fs::read_to_string(f).unwrap();
        // The code of each line, and how many inline `mod name {` blocks it sits in.
        let mut lines: Vec<(String, usize)> = Vec::new();
        let mut open: Vec<usize> = Vec::new(); // their indentation
        for line in text.lines() {
            let indent = line.len() - line.trim_start().len();
            let trimmed = line.trim();
            if trimmed == "}" && open.last() == Some(&indent) {
                open.pop();
            }
            lines.push((code_of(line), open.len()));
            let decl = trimmed
                .trim_start_matches("pub(crate) ")
                .trim_start_matches("pub ");
            if decl.starts_with("mod ") && decl.ends_with('{') {
                open.push(indent);
            }
        }
        // A path can run over lines (`use crate::{` … `};`), so each line is read with the
        // lines after it up to the end of its statement.
        for (k, (code, inline)) in lines.iter().enumerate() {
            let mut statement = code.clone();
            let grouped = code.contains("::{");
            for (next, _) in lines.iter().skip(k + 1).filter(|_| grouped) {
                if statement.contains(';')
                    || statement.matches('{').count() <= statement.matches('}').count()
                {
                    break;
                }
                statement.push(' ');
                statement.push_str(next);
            }
            for (to, path) in arrows(&statement, code.len(), &here, *inline) {
                if to != top {
                    found.push((format!("{}:{}", f.display(), k + 1), top.clone(), to, path));
                }
            }
        }
    }
    found
}

#[test]
fn every_top_level_module_is_on_a_floor() {
    let mut on_disk = BTreeSet::new();
    for e in std::fs::read_dir("src").unwrap() {
        let p = e.unwrap().path();
        let name = p.file_stem().unwrap().to_string_lossy().to_string();
        if p.is_dir() || (p.extension().is_some_and(|x| x == "rs") && name != "lib") {
            on_disk.insert(name);
        }
    }
    let listed: BTreeSet<String> = ALLOWED.iter().map(|(m, _)| m.to_string()).collect();
    assert_eq!(
        on_disk, listed,
        "src/ and the floors of tests/layering.rs list other modules"
    );
}

#[test]
fn the_allowed_arrows_point_down_floor_by_floor() {
    let f = floors();
    for (m, deps) in ALLOWED {
        for d in *deps {
            assert!(
                f[d] < f[m],
                "{m} (floor {}) may import {d} (floor {})",
                f[m],
                f[d]
            );
        }
    }
    // The floors of ARCHITECTURE.md.
    let by_floor = |n: usize| -> Vec<&str> {
        let mut v: Vec<&str> = f
            .iter()
            .filter(|(_, x)| **x == n)
            .map(|(m, _)| *m)
            .collect();
        v.sort();
        v
    };
    assert_eq!(by_floor(0), ["model", "text"]);
    assert_eq!(by_floor(1), ["io", "observe", "protocol"]);
    assert_eq!(by_floor(2), ["ensemble", "graph", "preisach"]);
    assert_eq!(by_floor(3), ["benchmark", "report", "session"]);
    assert_eq!(by_floor(4), ["config", "scenario"]);
    assert_eq!(by_floor(5), ["tui"]);
    assert_eq!(by_floor(6), ["cli"]);
    assert_eq!(by_floor(7), ["main"]);
}

#[test]
fn every_import_between_modules_is_an_allowed_arrow() {
    let a = allowed();
    let found = every_arrow();
    assert!(
        found.len() > 100,
        "the scan reads the imports ({} found)",
        found.len()
    );
    let tops: BTreeSet<&str> = a.keys().copied().collect();
    let bad: Vec<String> = found
        .iter()
        .filter(|(_, from, to, _)| {
            tops.contains(to.as_str()) && !a[from.as_str()].contains(to.as_str())
        })
        .map(|(at, from, to, path)| format!("{at}: {from} -> {to} ({path}) is not allowed"))
        .collect();
    assert!(
        bad.is_empty(),
        "arrows against the floors:\n{}",
        bad.join("\n")
    );
    // Every name a path reaches at the crate root is one of our modules (or the crate's own
    // items, which lib.rs does not define: none), so nothing slips past as unknown.
    let unknown: Vec<String> = found
        .iter()
        .filter(|(_, _, to, _)| !tops.contains(to.as_str()))
        .map(|(at, _, to, path)| format!("{at}: {path} reaches {to}, not a module of ours"))
        .collect();
    assert!(
        unknown.is_empty(),
        "paths the scan cannot place:\n{}",
        unknown.join("\n")
    );
}

#[test]
fn the_engine_imports_no_terminal_file_or_thread() {
    let mut files = Vec::new();
    rust_files(Path::new("src/model"), &mut files);
    assert!(files.len() > 10, "src/model found");
    let mut bad = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        for (k, line) in text.lines().enumerate() {
            let code = code_of(line);
            for (path, what) in FORBIDDEN {
                if code.contains(path) {
                    bad.push(format!(
                        "{}:{}: {what}: {}",
                        f.display(),
                        k + 1,
                        line.trim()
                    ));
                }
            }
        }
    }
    assert!(
        bad.is_empty(),
        "the engine reaches out:\n{}",
        bad.join("\n")
    );
}

#[test]
fn the_picture_of_the_floors_is_the_table_of_arrows() {
    let text = std::fs::read_to_string("docs/floors.json").expect("docs/floors.json");
    let v: serde_json::Value = serde_json::from_str(&text).expect("docs/floors.json is JSON");
    let f = floors();
    let top = f.values().copied().max().unwrap();
    let part = |n: usize| format!("floor{n}");
    // One part per floor, holding that floor's modules.
    let parts = v["parts"].as_object().expect("parts");
    assert_eq!(parts.len(), top + 1, "one part per floor");
    for n in 0..=top {
        let mut want: Vec<String> = f
            .iter()
            .filter(|(_, x)| **x == n)
            .map(|(m, _)| {
                if Path::new(&format!("src/{m}")).is_dir() {
                    format!("src/{m}/")
                } else {
                    format!("src/{m}.rs")
                }
            })
            .collect();
        want.sort();
        let mut got: Vec<String> = parts[&part(n)]["is"]
            .as_array()
            .unwrap_or_else(|| panic!("part {}", part(n)))
            .iter()
            .map(|x| x.as_str().unwrap().to_string())
            .collect();
        got.sort();
        assert_eq!(got, want, "the modules of {}", part(n));
    }
    let pairs = |key: &str| -> BTreeSet<(String, String)> {
        v[key]
            .as_array()
            .unwrap_or_else(|| panic!("{key}"))
            .iter()
            .map(|a| (a[0].as_str().unwrap().into(), a[1].as_str().unwrap().into()))
            .collect()
    };
    // Its arrows: a floor to a lower one wherever a module of the first may import one of the
    // second.
    let arrows: BTreeSet<(String, String)> = ALLOWED
        .iter()
        .flat_map(|(m, deps)| deps.iter().map(|d| (part(f[m]), part(f[d]))))
        .collect();
    assert_eq!(
        pairs("arrows"),
        arrows,
        "docs/floors.json draws the arrows of ALLOWED"
    );
    // What must never be: a floor reaching a higher one (none reaches its own: a module sits
    // above all it imports).
    let never: BTreeSet<(String, String)> = (0..=top)
        .flat_map(|a| (a + 1..=top).map(move |b| (part(a), part(b))))
        .collect();
    assert_eq!(
        pairs("never"),
        never,
        "docs/floors.json forbids every arrow up"
    );
}
