//! Time to figure: a fixed fraction of `qmep figure fig2` at the paper's settings (16×16, the
//! paper preset, 𝒩_T = 10⁴, master seed 2024: the first R of fig2's 1000 glasses), run by one or
//! two `qmep` binaries as subprocesses with the same command line, on all cores, in alternating
//! rounds; wall and CPU (user + system) time of every run, and whether every run wrote the same
//! figure data.
//!
//! Both binaries are driven through `figure fig2`, a command every version of qmep has, with
//! explicit model flags rather than defaults, so that a binary from before this benchmark
//! existed does exactly the same work as this one; this binary runs as a subprocess too, so the
//! two are measured alike.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use serde::Serialize;

use super::compare::{median, ratio_range};

/// The master seed of fig2 at the paper's settings.
pub const SEED: u64 = 2024;
/// The training budget 𝒩_T of the paper.
pub const CYCLES: usize = 10_000;
/// The realizations of fig2 at the paper's settings, for the extrapolation.
pub const FULL: usize = 1000;

/// The fraction of fig2 every run computes.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Fraction {
    /// Glasses: the first R of fig2's.
    pub realizations: usize,
    /// The training budget (the paper's [`CYCLES`] for the time to figure; fewer only to test
    /// the benchmark itself).
    pub cycles: usize,
    /// Worker threads of every run (`RAYON_NUM_THREADS`; `None`: all cores).
    pub threads: Option<usize>,
}

/// One timed run.
#[derive(Debug, Clone, Serialize)]
pub struct Run {
    /// 0 for this binary, 1 for the other.
    pub binary: usize,
    /// Round, from 0.
    pub round: usize,
    /// Wall-clock seconds.
    pub wall: f64,
    /// CPU seconds (user + system) of the subprocess and its threads.
    pub cpu: f64,
}

/// What a measurement found.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// The binaries: this one first, then the other (if any).
    pub binaries: Vec<PathBuf>,
    /// The fraction.
    pub fraction: Fraction,
    /// The command line every binary ran (the output directory aside).
    pub command: String,
    /// Every run in the order it ran.
    pub runs: Vec<Run>,
    /// Per binary: the median wall and CPU seconds.
    pub medians: Vec<(f64, f64)>,
    /// Whether every run of each binary wrote the same figure data (summary.json but for its
    /// wall time, every CSV) as that binary's first run: false is nondeterminism, an error.
    pub repeatable: bool,
    /// The first difference between two runs of one binary, when not repeatable.
    pub difference: Option<String>,
    /// The files whose data differ between this binary and the other (empty: the same figure;
    /// a deliberate change of the figure's analysis between the two versions shows here, the
    /// work timed being the same).
    pub differ_between: Vec<String>,
}

impl Report {
    /// The other binary's median over this one's: (wall, CPU); `None` without a comparison.
    pub fn ratios(&self) -> Option<(f64, f64)> {
        let (t, o) = (self.medians.first()?, self.medians.get(1)?);
        Some((o.0 / t.0, o.1 / t.1))
    }

    /// The other binary's time over this one's within each round, smallest and largest:
    /// ((wall lo, wall hi), (CPU lo, CPU hi)); `None` without a comparison.
    pub fn round_ratios(&self) -> Option<((f64, f64), (f64, f64))> {
        let side = |b: usize, f: fn(&Run) -> f64| -> Vec<f64> {
            let mut v: Vec<&Run> = self.runs.iter().filter(|r| r.binary == b).collect();
            v.sort_by_key(|r| r.round);
            v.into_iter().map(f).collect()
        };
        let (tw, ow) = (side(0, |r| r.wall), side(1, |r| r.wall));
        let (tc, oc) = (side(0, |r| r.cpu), side(1, |r| r.cpu));
        if tw.is_empty() || ow.len() != tw.len() {
            return None;
        }
        Some((ratio_range(&ow, &tw), ratio_range(&oc, &tc)))
    }
}

/// What went wrong.
#[derive(Debug)]
pub struct FigureBenchError(pub String);

/// The arguments of `figure fig2` for the fraction (the output directory goes first).
fn fig2_args(out: &Path, realizations: usize, cycles: usize) -> Vec<String> {
    let mut v: Vec<String> = vec!["figure".into(), "fig2".into(), "--out".into()];
    v.push(out.display().to_string());
    for a in [
        "--strength",
        "1.65",
        "--prep",
        "aged:1.5:0.5",
        "--realizations",
        &realizations.to_string(),
        "--cycles",
        &cycles.to_string(),
        "--seed",
        &SEED.to_string(),
        "--no-progress",
        "--fresh",
    ] {
        v.push(a.to_string());
    }
    v
}

/// The command line of the fraction, for reports.
pub fn command_line(realizations: usize, cycles: usize) -> String {
    let mut a = fig2_args(Path::new("DIR"), realizations, cycles);
    a.insert(0, "qmep".into());
    a.join(" ")
}

/// CPU seconds (user + system) of every child process waited for so far.
#[cfg(unix)]
fn children_cpu() -> f64 {
    let mut u = std::mem::MaybeUninit::<libc::rusage>::zeroed();
    // SAFETY: getrusage writes a whole `rusage` into the pointer it is given, which points to
    // storage of that type owned by this frame; RUSAGE_CHILDREN is a valid `who`.
    let rc = unsafe { libc::getrusage(libc::RUSAGE_CHILDREN, u.as_mut_ptr()) };
    if rc != 0 {
        return f64::NAN;
    }
    // SAFETY: getrusage succeeded, so it initialized the struct (and it was zeroed before).
    let u = unsafe { u.assume_init() };
    let s = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    s(u.ru_utime) + s(u.ru_stime)
}

/// Not measured on this platform.
#[cfg(not(unix))]
fn children_cpu() -> f64 {
    f64::NAN
}

/// Runs `exe` on the fraction into `out`; returns (wall, CPU) seconds.
fn run_once(exe: &Path, out: &Path, fraction: &Fraction) -> Result<(f64, f64), FigureBenchError> {
    let mut cmd = Command::new(exe);
    cmd.args(fig2_args(out, fraction.realizations, fraction.cycles));
    let threads = fraction.threads;
    match threads {
        Some(t) => cmd.env("RAYON_NUM_THREADS", t.to_string()),
        None => cmd.env_remove("RAYON_NUM_THREADS"),
    };
    let cpu0 = children_cpu();
    let t0 = Instant::now();
    let res = cmd
        .output()
        .map_err(|e| FigureBenchError(format!("cannot run {}: {e}", exe.display())))?;
    let wall = t0.elapsed().as_secs_f64();
    let cpu = children_cpu() - cpu0;
    if !res.status.success() {
        return Err(FigureBenchError(format!(
            "{} figure fig2 failed ({}): {}",
            exe.display(),
            res.status,
            String::from_utf8_lossy(&res.stderr).trim()
        )));
    }
    Ok((wall, cpu))
}

/// What a run wrote, by file name: summary.json without its wall time, and every CSV.
type FigureData = BTreeMap<String, Vec<u8>>;

/// The figure data a run wrote (see [`FigureData`]).
fn figure_data(dir: &Path) -> Result<FigureData, FigureBenchError> {
    let err = |what: &str, p: &Path, e: &dyn std::fmt::Display| {
        FigureBenchError(format!("{what} {}: {e}", p.display()))
    };
    let mut data = BTreeMap::new();
    let rd = std::fs::read_dir(dir).map_err(|e| err("cannot list", dir, &e))?;
    for entry in rd {
        let p = entry.map_err(|e| err("cannot list", dir, &e))?.path();
        let name = p
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        if name == "summary.json" {
            let text = std::fs::read(&p).map_err(|e| err("cannot read", &p, &e))?;
            let mut v: serde_json::Value =
                serde_json::from_slice(&text).map_err(|e| err("cannot parse", &p, &e))?;
            if let Some(m) = v.as_object_mut() {
                m.remove("wall_seconds");
            }
            data.insert(name, v.to_string().into_bytes());
        } else if name.ends_with(".csv") {
            data.insert(
                name,
                std::fs::read(&p).map_err(|e| err("cannot read", &p, &e))?,
            );
        }
    }
    if !data.contains_key("summary.json") {
        return Err(FigureBenchError(format!(
            "{}: the run wrote no summary.json",
            dir.display()
        )));
    }
    Ok(data)
}

/// Measures `fraction` with every binary of `binaries` (this one first), `rounds` rounds, the
/// order flipping every round (the other binary first in round 0), in scratch directories under
/// `work`. `progress` hears of every run before it starts and after it ends.
pub fn measure(
    binaries: &[PathBuf],
    fraction: Fraction,
    rounds: usize,
    work: &Path,
    mut progress: impl FnMut(&str),
) -> Result<Report, FigureBenchError> {
    let mut runs = Vec::new();
    // Per binary, its first run's label and data.
    let mut first: Vec<Option<(String, FigureData)>> = vec![None; binaries.len()];
    let mut difference = None;
    for round in 0..rounds {
        let mut order: Vec<usize> = (0..binaries.len()).collect();
        if round % 2 == 0 {
            order.reverse();
        }
        for b in order {
            let exe = &binaries[b];
            let out = work.join(format!("run-{round}-{b}"));
            progress(&format!(
                "round {}/{rounds}: {} …",
                round + 1,
                exe.display()
            ));
            let (wall, cpu) = run_once(exe, &out, &fraction)?;
            progress(&format!("  wall {wall:.1} s, CPU {cpu:.1} s"));
            let data = figure_data(&out)?;
            let label = format!("{} (round {})", exe.display(), round + 1);
            match &first[b] {
                None => first[b] = Some((label, data)),
                Some((l0, want)) => {
                    if difference.is_none() && &data != want {
                        let file = differing(want, &data)
                            .into_iter()
                            .next()
                            .unwrap_or_default();
                        difference = Some(format!("{file} differs between {l0} and {label}"));
                    }
                }
            }
            // The data are compared; the directory is not needed any more.
            let _ = std::fs::remove_dir_all(&out);
            runs.push(Run {
                binary: b,
                round,
                wall,
                cpu,
            });
        }
    }
    let medians = (0..binaries.len())
        .map(|b| {
            let of = |f: fn(&Run) -> f64| {
                let v: Vec<f64> = runs.iter().filter(|r| r.binary == b).map(f).collect();
                median(&v)
            };
            (of(|r| r.wall), of(|r| r.cpu))
        })
        .collect();
    let differ_between = match (first.first(), first.get(1)) {
        (Some(Some((_, a))), Some(Some((_, b)))) => differing(a, b),
        _ => Vec::new(),
    };
    Ok(Report {
        binaries: binaries.to_vec(),
        fraction,
        command: command_line(fraction.realizations, fraction.cycles),
        runs,
        medians,
        repeatable: difference.is_none(),
        difference,
        differ_between,
    })
}

/// The files whose data differ between two runs (present in one only, or different).
fn differing(a: &FigureData, b: &FigureData) -> Vec<String> {
    let mut v: Vec<String> = a
        .keys()
        .chain(b.keys())
        .filter(|k| a.get(*k) != b.get(*k))
        .cloned()
        .collect();
    v.sort();
    v.dedup();
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_command_names_the_paper_settings() {
        let c = command_line(8, CYCLES);
        for part in [
            "figure fig2",
            "--strength 1.65",
            "--prep aged:1.5:0.5",
            "--realizations 8",
            "--cycles 10000",
            "--seed 2024",
        ] {
            assert!(c.contains(part), "{c} lacks {part}");
        }
    }

    #[test]
    fn round_ratios_pair_each_round_of_the_two_binaries() {
        let run = |binary, round, wall, cpu| Run {
            binary,
            round,
            wall,
            cpu,
        };
        let mut rep = Report {
            binaries: vec![PathBuf::from("a"), PathBuf::from("b")],
            fraction: Fraction {
                realizations: 1,
                cycles: CYCLES,
                threads: None,
            },
            command: String::new(),
            // Runs in their order of running: the other binary first in round 0.
            runs: vec![
                run(1, 0, 12.0, 30.0),
                run(0, 0, 10.0, 20.0),
                run(0, 1, 8.0, 20.0),
                run(1, 1, 12.0, 25.0),
            ],
            medians: vec![(9.0, 20.0), (12.0, 27.5)],
            repeatable: true,
            difference: None,
            differ_between: Vec::new(),
        };
        assert_eq!(rep.round_ratios(), Some(((1.2, 1.5), (1.25, 1.5))));
        rep.runs.truncate(2);
        rep.runs[0].binary = 0;
        assert_eq!(rep.round_ratios(), None);
    }

    #[test]
    fn figure_data_ignores_the_wall_time_only() {
        let dir = tempfile::tempdir().unwrap();
        let write = |sub: &str, wall: f64, eps: f64| {
            let d = dir.path().join(sub);
            std::fs::create_dir_all(&d).unwrap();
            let s = serde_json::json!({"wall_seconds": wall, "eps_hys": eps});
            std::fs::write(d.join("summary.json"), s.to_string()).unwrap();
            std::fs::write(d.join("a.csv"), "x,y\n1,2\n").unwrap();
            std::fs::write(d.join("a.png"), [wall as u8]).unwrap();
            figure_data(&d).unwrap()
        };
        let a = write("a", 1.0, 0.025);
        assert_eq!(a, write("b", 2.0, 0.025), "wall time and PNG ignored");
        assert_ne!(a, write("c", 1.0, 0.026), "a headline number counts");
        assert!(figure_data(&dir.path().join("missing")).is_err());
    }

    #[test]
    fn differing_files_are_listed_once_each() {
        let m = |v: &[(&str, &[u8])]| -> BTreeMap<String, Vec<u8>> {
            v.iter().map(|(k, d)| (k.to_string(), d.to_vec())).collect()
        };
        let a = m(&[("a.csv", b"1"), ("b.csv", b"2"), ("summary.json", b"s")]);
        let b = m(&[
            ("a.csv", b"1"),
            ("b.csv", b"3"),
            ("c.csv", b"4"),
            ("summary.json", b"s"),
        ]);
        assert_eq!(differing(&a, &b), ["b.csv", "c.csv"]);
        assert!(differing(&a, &a).is_empty());
    }
}
