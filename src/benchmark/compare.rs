//! Side-by-side speed ratios: this binary and another `qmep` run `bench engine --json`
//! alternately, so that drifts of a shared machine hit both alike, and the medians per row are
//! compared.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde::Serialize;

/// One (size, protocol) row of a comparison.
#[derive(Debug, Clone, Serialize)]
pub struct CompareRow {
    /// Lattice side N.
    pub size: u64,
    /// Loading protocol.
    pub protocol: String,
    /// Median over the rounds of the other binary's best-trial slips per second.
    pub other: f64,
    /// The same for this binary.
    pub this: f64,
    /// this / other.
    pub ratio: f64,
    /// The smallest and largest ratio of one round's runs (this / other): how far one round
    /// can be from the median on this machine.
    pub round_ratios: (f64, f64),
    /// Every round's value of the other binary, in order.
    pub other_rounds: Vec<f64>,
    /// Every round's value of this binary, in order.
    pub this_rounds: Vec<f64>,
}

/// What went wrong running a binary.
#[derive(Debug)]
pub struct CompareError(pub String);

/// Runs `exe bench engine --json ARGS` and returns (size, protocol, slips/s) per row.
fn run_once(exe: &Path, args: &[String]) -> Result<Vec<(u64, String, f64)>, CompareError> {
    let out = Command::new(exe)
        .args(["bench", "engine", "--json"])
        .args(args)
        .output()
        .map_err(|e| CompareError(format!("cannot run {}: {e}", exe.display())))?;
    if !out.status.success() {
        return Err(CompareError(format!(
            "{} bench engine failed: {}",
            exe.display(),
            String::from_utf8_lossy(&out.stderr).trim()
        )));
    }
    let rows: Vec<serde_json::Value> = serde_json::from_slice(&out.stdout).map_err(|e| {
        CompareError(format!(
            "{} did not print the JSON of bench engine: {e}",
            exe.display()
        ))
    })?;
    rows.iter()
        .map(|r| {
            let size = r["size"].as_u64();
            let protocol = r["protocol"].as_str();
            let sps = r["slips_per_sec"].as_f64();
            match (size, protocol, sps) {
                (Some(s), Some(p), Some(v)) => Ok((s, p.to_string(), v)),
                _ => Err(CompareError(format!(
                    "{}: a row without size, protocol or slips_per_sec: {r}",
                    exe.display()
                ))),
            }
        })
        .collect()
}

/// The smallest and largest of the ratios a[k] / b[k] of paired rounds (both not empty, of
/// one length).
pub(crate) fn ratio_range(a: &[f64], b: &[f64]) -> (f64, f64) {
    a.iter()
        .zip(b)
        .map(|(x, y)| x / y)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), r| {
            (lo.min(r), hi.max(r))
        })
}

/// The median of `v` (not empty).
pub(crate) fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let m = s.len() / 2;
    if s.len() % 2 == 1 {
        s[m]
    } else {
        0.5 * (s[m - 1] + s[m])
    }
}

/// `rounds` alternating runs of `this` and `other` (the order flips every round) with the same
/// `args` (passed to `bench engine --json`), compared row by row. `progress` is told of each run.
pub fn compare(
    this: &Path,
    other: &Path,
    args: &[String],
    rounds: usize,
    mut progress: impl FnMut(usize, &Path),
) -> Result<Vec<CompareRow>, CompareError> {
    let mut runs: [Vec<Vec<(u64, String, f64)>>; 2] = [Vec::new(), Vec::new()];
    let exes: [PathBuf; 2] = [this.to_path_buf(), other.to_path_buf()];
    for round in 0..rounds {
        let order = if round % 2 == 0 { [1, 0] } else { [0, 1] };
        for k in order {
            progress(round, &exes[k]);
            runs[k].push(run_once(&exes[k], args)?);
        }
    }
    let keys: Vec<(u64, String)> = runs[0][0].iter().map(|r| (r.0, r.1.clone())).collect();
    let pick = |k: usize, key: &(u64, String)| -> Result<Vec<f64>, CompareError> {
        runs[k]
            .iter()
            .map(|rows| {
                rows.iter()
                    .find(|r| r.0 == key.0 && r.1 == key.1)
                    .map(|r| r.2)
                    .ok_or_else(|| {
                        CompareError(format!(
                            "{} printed no row for N = {} {}",
                            exes[k].display(),
                            key.0,
                            key.1
                        ))
                    })
            })
            .collect()
    };
    keys.iter()
        .map(|key| {
            let this_rounds = pick(0, key)?;
            let other_rounds = pick(1, key)?;
            let (t, o) = (median(&this_rounds), median(&other_rounds));
            Ok(CompareRow {
                size: key.0,
                protocol: key.1.clone(),
                other: o,
                this: t,
                ratio: t / o,
                round_ratios: ratio_range(&this_rounds, &other_rounds),
                other_rounds,
                this_rounds,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn medians() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
    }

    #[test]
    fn round_ratios_pair_the_rounds() {
        // Round by round, not the smallest of one over the largest of the other.
        assert_eq!(ratio_range(&[2.0, 3.0, 4.0], &[1.0, 3.0, 5.0]), (0.8, 2.0));
        assert_eq!(ratio_range(&[1.5], &[1.0]), (1.5, 1.5));
    }
}
