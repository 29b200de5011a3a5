//! The scorecard (docs/scorecard.md): every claim of the paper that can be a number or a sign,
//! measured on one ensemble, with the paper's value, ours with a 95 % interval, the pass rule
//! written down before any variant was scored, and the verdict.
//!
//! Each claim is a statistic of a set of glasses (`View`), so the same code gives the point
//! value (all glasses) and its bootstrap interval (resamples of whole glasses, seeded by the
//! master seed: deterministic at any thread count).

mod anisotropy;
mod headline;
mod preisach;
mod readouts;
mod rpm;
mod view;

use serde::Serialize;
use serde_json::{Value, json};

use super::readouts::{PAR_T_IN, PAR_T_OUT, SEQ_T_IN};
use crate::ensemble::experiment::{Needs, Outcome};
use crate::ensemble::stats::Moments;
use view::View;

/// The training amplitudes the claims need (docs/scorecard.md, "The experiment").
pub const AMPS: [f64; 27] = [
    0.0175, 0.02, 0.0225, 0.025, 0.0275, 0.028, 0.03, 0.035, 0.038, 0.04, 0.044, 0.045, 0.046,
    0.05, 0.054, 0.055, 0.06, 0.0625, 0.064, 0.065, 0.0675, 0.07, 0.0725, 0.074, 0.075, 0.08, 0.09,
];

/// Bootstrap resamples per interval.
const RESAMPLES: usize = 1000;

/// What the scorecard measures at every amplitude.
pub fn needs() -> Needs {
    Needs {
        readouts: vec![PAR_T_IN, PAR_T_OUT, SEQ_T_IN],
        rpm: true,
        means: true,
        histograms: true,
        weak_sites: true,
        ..Default::default()
    }
}

/// One scored claim.
#[derive(Debug, Clone, Serialize)]
pub struct Claim {
    /// Its id in docs/scorecard.md.
    pub id: &'static str,
    /// The claim, in short.
    pub claim: &'static str,
    /// The paper's value or statement.
    pub paper: &'static str,
    /// The pass rule.
    pub rule: &'static str,
    /// Ours, in words and numbers (with intervals).
    pub ours: String,
    /// The headline statistic (what the interval is of), when there is one.
    pub value: Option<f64>,
    /// Its 95 % interval.
    pub ci95: Option<[f64; 2]>,
    /// The numbers behind `ours`, machine-readable.
    pub detail: Value,
    /// The verdict; None when this experiment cannot measure the claim (an amplitude or a
    /// measurement is missing).
    pub pass: Option<bool>,
}

/// Mean ± 1.96 s.e.
fn mci(v: &[f64]) -> (f64, [f64; 2]) {
    let m = Moments::of(v);
    (m.mean, [m.mean - 1.96 * m.sem, m.mean + 1.96 * m.sem])
}

fn f4(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.4}")
    } else {
        "—".into()
    }
}

fn fo(x: Option<f64>) -> String {
    x.map(f4).unwrap_or_else(|| "none".into())
}

fn ci(c: Option<[f64; 2]>) -> String {
    c.map(|[a, b]| format!(" [{}, {}]", f4(a), f4(b)))
        .unwrap_or_else(|| " [open]".into())
}

fn mci_text(v: &[f64]) -> String {
    let (m, [a, b]) = mci(v);
    format!("{} [{}, {}]", f4(m), f4(a), f4(b))
}

/// The largest grid amplitude e such that `ok` holds at every grid amplitude ≤ e (None when it
/// fails at the first).
fn edge(v: &View, ok: &dyn Fn(usize) -> bool) -> Option<f64> {
    let x = &v.o.config.amps;
    (0..x.len()).take_while(|&a| ok(a)).last().map(|a| x[a])
}

/// The ε_T of the largest `f` over the grid amplitudes `on` that the experiment has.
fn argmax(v: &View, on: &[f64], f: &dyn Fn(usize) -> f64) -> Option<f64> {
    on.iter()
        .filter_map(|&e| v.amp(e).map(|a| (e, f(a))))
        .filter(|(_, y)| y.is_finite())
        .max_by(|p, q| p.1.total_cmp(&q.1))
        .map(|p| p.0)
}

const SIGN_AMPS: [f64; 5] = [0.04, 0.05, 0.06, 0.07, 0.08];

fn peak_grid() -> Vec<f64> {
    (0..=10).map(|k| 0.03 + 0.005 * k as f64).collect()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

/// Scores every claim of docs/scorecard.md on `o`.
pub fn score(o: &Outcome) -> Vec<Claim> {
    let all = View::all(o);
    let v = &all;
    let mut out = Vec::new();
    headline::headline(o, v, &mut out);
    headline::regimes(o, v, &mut out);
    anisotropy::anisotropy(o, v, &mut out);
    anisotropy::gap_and_parity(o, v, &mut out);
    readouts::readouts(o, v, &mut out);
    rpm::rpm(o, v, &mut out);
    preisach::preisach(o, v, &mut out);
    out
}

/// How many claims passed, of how many that could be scored.
pub fn tally(claims: &[Claim]) -> (usize, usize) {
    let scored = claims.iter().filter(|c| c.pass.is_some()).count();
    let passed = claims.iter().filter(|c| c.pass == Some(true)).count();
    (passed, scored)
}

fn verdict(p: Option<bool>) -> &'static str {
    match p {
        Some(true) => "PASS",
        Some(false) => "FAIL",
        None => "not measured",
    }
}

/// The scorecard of one variant as a markdown table.
pub fn markdown_one(variant: &str, o: &Outcome, claims: &[Claim]) -> String {
    let (p, n) = tally(claims);
    let mut s = format!(
        "### {variant}\n\n{} glasses, 𝒩_T = {}, master seed {}, T = `{}`; {p} of {n} claims pass.\n\n\
         | id | claim | paper | ours [95 %] | pass rule | verdict |\n|---|---|---|---|---|---|\n",
        o.records.len(),
        o.config.cycles,
        o.config.seed,
        o.config.t_state.name()
    );
    for c in claims {
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} |\n",
            c.id,
            c.claim,
            c.paper,
            c.ours.replace('|', "\\|"),
            c.rule.replace('|', "\\|"),
            verdict(c.pass)
        ));
    }
    s
}

/// The claim × variant summary table (a row per claim, a column per variant).
pub fn markdown_summary(rows: &[(String, Vec<Claim>)]) -> String {
    let Some((_, first)) = rows.first() else {
        return String::new();
    };
    let mut s = String::from("| claim |");
    for (name, _) in rows {
        s.push_str(&format!(" {} |", name.replace('|', "\\|")));
    }
    s.push_str("\n|---|");
    s.push_str(&"---|".repeat(rows.len()));
    s.push_str("\n| **passed** |");
    for (_, claims) in rows {
        let (p, n) = tally(claims);
        s.push_str(&format!(" **{p}/{n}** |"));
    }
    s.push('\n');
    for (i, c) in first.iter().enumerate() {
        s.push_str(&format!("| {} |", c.id));
        for (_, claims) in rows {
            s.push_str(match claims.get(i).and_then(|c| c.pass) {
                Some(true) => " ✓ |",
                Some(false) => " ✗ |",
                None => " · |",
            });
        }
        s.push('\n');
    }
    s
}

/// The scorecard of one variant as JSON.
pub fn json_one(variant: &str, o: &Outcome, claims: &[Claim], cpu_seconds: f64) -> Value {
    let (p, n) = tally(claims);
    json!({
        "variant": variant,
        "realizations": o.records.len(),
        "cycles": o.config.cycles,
        "seed": o.config.seed,
        "t_state": o.config.t_state,
        "params": o.config.params,
        "preparation": o.config.prep,
        "wall_seconds": o.seconds,
        "cpu_seconds": cpu_seconds,
        "passed": p,
        "scored": n,
        "claims": claims,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ensemble::Shard;
    use crate::ensemble::experiment::{ExperimentSpec, run_experiment};
    use crate::model::{ModelParams, Preparation};
    use crate::protocol::TState;

    fn small(seed: u64) -> Outcome {
        let cfg = ExperimentSpec {
            params: ModelParams::with_size(8),
            prep: Preparation::POORLY_AGED,
            seed,
            realizations: 6,
            cycles: 60,
            t_state: TState::Budget,
            amps: vec![0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08],
            readout_amps: vec![0.01, 0.02, 0.03, 0.04, 0.05, 0.06],
            readout_at_eps_t: true,
            alternate: None,
            needs: needs(),
        };
        run_experiment(&cfg, Shard::WHOLE, &()).unwrap()
    }

    #[test]
    fn every_claim_of_the_doc_is_scored_once_and_deterministically() {
        let o = small(3);
        let a = score(&o);
        let ids: Vec<&str> = a.iter().map(|c| c.id).collect();
        let doc = include_str!("../../../../docs/scorecard.md");
        for id in &ids {
            assert!(
                doc.contains(&format!("| {id} |")),
                "{id} is not in docs/scorecard.md"
            );
            assert_eq!(ids.iter().filter(|x| *x == id).count(), 1, "{id} twice");
        }
        // Every claim id of the doc's tables is scored.
        for line in doc
            .lines()
            .filter(|l| l.starts_with("| ") && !l.starts_with("| id"))
        {
            let id = line[2..].split(' ').next().unwrap();
            assert!(ids.contains(&id), "{id} of docs/scorecard.md is not scored");
        }
        let b = score(&o);
        assert_eq!(
            serde_json::to_string(&a).unwrap(),
            serde_json::to_string(&b).unwrap()
        );
        // Amplitudes this small grid lacks make their claims unmeasured, not failed.
        let c = a.iter().find(|c| c.id == "preisach_out_low").unwrap();
        assert_eq!(c.pass, None);
        let md = markdown_one("test", &o, &a);
        assert!(md.contains("| sigma_ini |") && md.contains("claims pass"));
        let n = a.len();
        let sum = markdown_summary(&[("test".into(), a)]);
        assert_eq!(sum.lines().count(), 3 + n, "{sum}");
    }

    #[test]
    fn the_thread_count_does_not_change_the_scorecard() {
        let pool = |n| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .unwrap()
        };
        let one = pool(1).install(|| serde_json::to_string(&score(&small(4))).unwrap());
        let two = pool(2).install(|| serde_json::to_string(&score(&small(4))).unwrap());
        assert_eq!(one, two);
    }
}
