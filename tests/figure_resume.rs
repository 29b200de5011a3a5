//! Ctrl-C during `qmep figure` keeps every finished realization in the run's journal; running
//! the same command again computes only the rest, and the figure equals an uninterrupted run's
//! byte for byte.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::common::command;

/// Slow enough per realization (amplitudes beyond ε_irr run all their cycles) that the run is
/// still going when the test interrupts it.
const ARGS: [&str; 13] = [
    "figure",
    "fig3",
    "--size",
    "16",
    "--realizations",
    "30",
    "--cycles",
    "400",
    "--amps",
    "0.03,0.12",
    "--readout-amps",
    "0.02,0.04",
    "--no-progress",
];

fn journals(dir: &Path) -> Vec<PathBuf> {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    rd.filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with("partial-"))
        })
        .collect()
}

fn csvs(dir: &Path) -> Vec<(String, String)> {
    let mut v: Vec<(String, String)> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "csv"))
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read_to_string(&p).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

/// `qmep figure ARGS EXTRA --out DIR`, ready to run.
fn figure(dir: &Path, extra: &[&str]) -> Command {
    let mut c = command();
    c.args(ARGS).args(extra).arg("--out").arg(dir);
    c
}

/// The figure command in the background, stderr captured.
fn spawn(dir: &Path) -> std::process::Child {
    figure(dir, &[]).stderr(Stdio::piped()).spawn().unwrap()
}

fn wait(child: &mut std::process::Child) -> (Option<i32>, String) {
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "qmep did not stop"
        );
        std::thread::sleep(Duration::from_millis(10));
    };
    let mut err = String::new();
    std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err).unwrap();
    (status.code(), err)
}

#[test]
fn an_interrupted_figure_resumes_without_recomputing() {
    let d = tempfile::tempdir().unwrap();
    let reference = d.path().join("reference");
    let out = figure(&reference, &[]).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        journals(&reference).is_empty(),
        "a finished run removes its journal"
    );

    let run = d.path().join("run");
    let mut child = spawn(&run);
    // Wait for two finished realizations in the journal (header + 2 lines), then press Ctrl-C.
    let start = Instant::now();
    loop {
        let lines = journals(&run)
            .first()
            .and_then(|p| std::fs::read_to_string(p).ok())
            .map_or(0, |t| t.lines().count());
        if lines >= 3 {
            break;
        }
        assert!(start.elapsed() < Duration::from_secs(60), "no progress");
        std::thread::sleep(Duration::from_millis(5));
    }
    let sent = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
    let (code, err) = wait(&mut child);
    assert_eq!(code, Some(130), "{err}");
    assert!(err.contains("realizations are saved in"), "{err}");
    let j = journals(&run);
    assert_eq!(j.len(), 1);
    let saved = std::fs::read_to_string(&j[0]).unwrap().lines().count() - 1;
    assert!(
        (2..30).contains(&saved),
        "{saved} realizations saved at the interrupt"
    );
    assert!(
        !run.join("summary.json").exists(),
        "no figure from half a run"
    );

    // The same command again: resumes, computes the rest, and writes the same figure.
    let mut child = spawn(&run);
    let (code, err) = wait(&mut child);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        err.contains(&format!("{saved} of 30 realizations already finished")),
        "{err}"
    );
    assert!(journals(&run).is_empty());
    let (a, b) = (csvs(&reference), csvs(&run));
    assert!(!a.is_empty());
    assert_eq!(a, b);
}

#[test]
fn a_killed_run_keeps_its_journal_and_a_corrupt_one_is_refused_with_its_line() {
    let d = tempfile::tempdir().unwrap();
    let mut child = figure(d.path(), &[]).stderr(Stdio::null()).spawn().unwrap();
    let start = Instant::now();
    // Wait for the journal's whole header line, not only for the file: killed between the
    // file's creation and its first write, the run would leave an empty journal.
    let has_header =
        |p: &std::path::Path| std::fs::read_to_string(p).is_ok_and(|t| t.contains('\n'));
    while !journals(d.path()).first().is_some_and(|j| has_header(j)) {
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "no journal header"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let j = journals(d.path()).remove(0);
    let mut text = std::fs::read_to_string(&j).unwrap();
    assert!(text.starts_with("{\"qmep_journal\":1,"), "{text}");
    // Whatever the kill left (the header, maybe some lines, maybe half of one), a complete line
    // of junk after it is corruption, reported with its line number.
    if !text.ends_with('\n') {
        text.truncate(text.rfind('\n').map_or(0, |i| i + 1));
    }
    let junk_line = text.lines().count() + 1;
    text.push_str("{\"record\": \"junk\"}\n");
    std::fs::write(&j, text).unwrap();
    let out = figure(d.path(), &[]).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    let at = format!(
        "{}:{junk_line}: expected a finished realization",
        j.display()
    );
    assert!(err.contains(&at), "{err}");
    assert!(err.contains("--fresh"), "{err}");
    // --fresh discards it and runs to the end.
    let out = figure(d.path(), &["--fresh"]).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(journals(d.path()).is_empty());
    assert!(d.path().join("summary.json").exists());
}
