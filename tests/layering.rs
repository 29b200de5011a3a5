//! The engine's layering, checked on the source (what a workspace with the engine as its own
//! crate would make the compiler check): `src/model/` names nothing of ours outside itself and
//! nothing of terminals, files, threads or progress bars.

use std::path::Path;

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

fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

#[test]
fn the_engine_imports_nothing_of_ours_and_no_terminal_file_or_thread() {
    let mut files = Vec::new();
    rust_files(Path::new("src/model"), &mut files);
    assert!(files.len() > 10, "src/model found");
    let mut bad = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        for (k, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            let mut rest = code;
            while let Some(i) = rest.find("crate::") {
                let after = &rest[i + "crate::".len()..];
                if !after.starts_with("model") {
                    bad.push(format!("{}:{}: {}", f.display(), k + 1, line.trim()));
                }
                rest = after;
            }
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
    assert!(bad.is_empty(), "layering broken:\n{}", bad.join("\n"));
}
