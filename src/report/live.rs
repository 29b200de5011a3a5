//! Fig. 2's regimes and memory minima read point by point while the ensemble runs: an experiment
//! swept over its training amplitudes one at a time ([`run_by_amplitude`]), each amplitude an
//! experiment of its own whose outcome joins the ones before ([`join`]), and after each the
//! numbers of the paper's Fig. 2B and C ([`reading`]): the limit-cycle fractions, d_st^min and
//! ε_hys, ε_irr, by the same rules the figures use. The explorer's in-app sweep runs this on a
//! helper thread; nothing here knows of a terminal.
//!
//! A realization's glass and seed do not depend on the amplitudes of its experiment, and every
//! amplitude trains its own copy of it, so the joined outcome equals the one run of all the
//! amplitudes record for record, at any thread count.

use crate::ensemble::experiment::{ExperimentSpec, Outcome, RunError, run_resumable};
use crate::ensemble::stats::{Crossing, ReadoutMinimum};
use crate::ensemble::{Progress, Shard};
use crate::io::Interrupt;
use crate::model::{ModelParams, Preparation};
use crate::protocol::TState;

use super::figures;

/// The experiment of a small in-app sweep: `glasses` realizations of the model `params` (at side
/// `size`) prepared as `prep`, master seed `seed`, trained for `cycles` at each of `amps`, with
/// what Fig. 2 needs (the sequential and parallel in-phase read-outs from T, on the quick figure
/// grid of ε_R, every ε_T read out at itself), T taken as `qmep figure` takes it.
pub fn config(
    params: ModelParams,
    prep: Preparation,
    seed: u64,
    glasses: usize,
    cycles: usize,
    amps: Vec<f64>,
) -> ExperimentSpec {
    ExperimentSpec {
        params,
        prep,
        seed,
        realizations: glasses,
        cycles,
        t_state: TState::Budget,
        amps,
        readout_amps: figures::default_readout_amps(true),
        readout_at_eps_t: true,
        alternate: None,
        needs: figures::needs("fig2").unwrap_or_default(),
    }
}

/// The experiment of amplitude `i` of `cfg` alone.
pub fn part(cfg: &ExperimentSpec, i: usize) -> ExperimentSpec {
    ExperimentSpec {
        amps: vec![cfg.amps[i]],
        ..cfg.clone()
    }
}

/// Joins outcomes of [`part`]s of one experiment, in amplitude order, into the outcome of the
/// amplitudes they cover: each record holds the amplitudes of every part. The pooled histogram of
/// the prepared glasses (measured by every part alike) is kept once, at the first amplitude, as a
/// run of all the amplitudes keeps it. None when `parts` is empty or their realizations differ.
pub fn join(parts: &[Outcome]) -> Option<Outcome> {
    let first = parts.first()?;
    let mut out = Outcome {
        config: ExperimentSpec {
            amps: parts.iter().flat_map(|p| p.config.amps.clone()).collect(),
            ..first.config.clone()
        },
        records: first.records.clone(),
        pools: Vec::new(),
        seconds: 0.0,
    };
    for (k, p) in parts.iter().enumerate() {
        if p.records.len() != out.records.len() {
            return None;
        }
        if k > 0 {
            for (r, q) in out.records.iter_mut().zip(&p.records) {
                if r.index != q.index || r.seed != q.seed {
                    return None;
                }
                r.amps.extend(q.amps.iter().cloned());
                if let (Some(l), Some(m)) = (r.loops.as_mut(), q.loops.as_ref()) {
                    l.extend(m.iter().cloned());
                }
            }
        }
        for (a, pool) in p.pools.iter().enumerate() {
            let mut pool = pool.clone();
            if k > 0 && a == 0 {
                pool.hist_ini = None;
            }
            out.pools.push(pool);
        }
        out.seconds += p.seconds;
    }
    Some(out)
}

/// Runs the amplitudes of `cfg` one after the other, from the first that `done` (outcomes of the
/// parts before it, in order) does not hold, until `stop` is set. After each amplitude,
/// `on_point` gets the joined outcome so far and the new part. Returns the parts done, those of
/// `done` included: all of them, or as many as finished before `stop` (then the last error is
/// [`RunError::Interrupted`]).
pub fn run_by_amplitude(
    cfg: &ExperimentSpec,
    mut done: Vec<Outcome>,
    progress: &dyn Progress,
    stop: &Interrupt,
    on_point: &mut dyn FnMut(&Outcome, &Outcome),
) -> Result<Vec<Outcome>, (Vec<Outcome>, RunError)> {
    for i in done.len()..cfg.amps.len() {
        match run_resumable(&part(cfg, i), Shard::WHOLE, progress, None, stop) {
            Ok(o) => {
                done.push(o);
                if let Some(j) = join(&done) {
                    on_point(&j, &done[i]);
                }
            }
            Err(e) => return Err((done, e)),
        }
    }
    Ok(done)
}

/// What Fig. 2B and C show of an outcome, per training amplitude.
#[derive(Debug, Clone, PartialEq)]
pub struct Reading {
    /// The training amplitudes ε_T.
    pub amps: Vec<f64>,
    /// Realizations per amplitude.
    pub glasses: usize,
    /// The training budget 𝒩_T.
    pub cycles: usize,
    /// Fraction of realizations in an elastic limit cycle.
    pub elastic: Vec<f64>,
    /// Fraction in a limit cycle of period 1 (elastic ones included).
    pub period1: Vec<f64>,
    /// Fraction in a multiperiodic limit cycle.
    pub multi: Vec<f64>,
    /// Fraction without a limit cycle within 𝒩_T.
    pub none: Vec<f64>,
    /// The memory minimum of the mean sequential read-out from T (None: no minimum).
    pub min_sequential: Vec<Option<ReadoutMinimum>>,
    /// The memory minimum of the mean parallel read-out from T.
    pub min_parallel: Vec<Option<ReadoutMinimum>>,
    /// ε_hys: where the elastic fraction falls through one half.
    pub eps_hys: Crossing,
    /// ε_irr: where the fraction with a limit cycle falls through one half.
    pub eps_irr: Crossing,
}

/// The numbers of Fig. 2B and C of `o` (the figures' own rules: [`figures::transitions`], the
/// memory minimum of [`crate::ensemble::stats::readout_minimum`]).
pub fn reading(o: &Outcome) -> Reading {
    let r = figures::regimes(o);
    let (eps_hys, eps_irr) = figures::transitions(o);
    Reading {
        amps: o.config.amps.clone(),
        glasses: o.records.len(),
        cycles: o.config.cycles,
        elastic: r.elastic,
        period1: r.period1,
        multi: r.multi,
        none: r.none,
        min_sequential: figures::minima(o, &figures::SEQ_T_IN),
        min_parallel: figures::minima(o, &figures::PAR_T_IN),
        eps_hys,
        eps_irr,
    }
}

/// The finished realizations counted across the parts of a sweep, for a progress display:
/// [`Progress`] with atomic counters, readable from another thread.
#[derive(Debug, Default)]
pub struct Counter {
    total: std::sync::atomic::AtomicU64,
    done: std::sync::atomic::AtomicU64,
}

impl Counter {
    /// (finished, total) of the amplitude running now.
    pub fn get(&self) -> (u64, u64) {
        use std::sync::atomic::Ordering::Relaxed;
        (self.done.load(Relaxed), self.total.load(Relaxed))
    }
}

impl Progress for Counter {
    fn start(&self, total: u64, done: u64) {
        use std::sync::atomic::Ordering::Relaxed;
        self.total.store(total, Relaxed);
        self.done.store(done, Relaxed);
    }

    fn finished_one(&self) {
        self.done.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ensemble::experiment::run_experiment;

    fn small() -> ExperimentSpec {
        let mut c = config(
            ModelParams::with_size(8),
            Preparation::POORLY_AGED,
            5,
            6,
            150,
            vec![0.02, 0.04, 0.08],
        );
        c.readout_amps = vec![0.01, 0.03, 0.05];
        c
    }

    #[test]
    fn the_sweep_joins_into_the_run_of_all_amplitudes_at_any_thread_count() {
        let cfg = small();
        let mut whole = run_experiment(&cfg, Shard::WHOLE, &()).unwrap();
        whole.seconds = 0.0;
        let on = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let mut seen = Vec::new();
            let parts = pool
                .install(|| {
                    run_by_amplitude(
                        &cfg,
                        Vec::new(),
                        &(),
                        &Interrupt::detached(),
                        &mut |j, p| seen.push((j.config.amps.len(), p.config.amps[0])),
                    )
                })
                .unwrap();
            assert_eq!(seen, vec![(1, 0.02), (2, 0.04), (3, 0.08)]);
            let mut j = join(&parts).unwrap();
            j.seconds = 0.0;
            j
        };
        assert_eq!(on(1), whole);
        assert_eq!(on(3), whole);
        // (Debug text: a minimum of no depth has NaN standard errors, which == refuses.)
        assert_eq!(
            format!("{:?}", reading(&on(2))),
            format!("{:?}", reading(&whole))
        );
    }

    #[test]
    fn a_stopped_sweep_goes_on_from_its_parts() {
        let cfg = small();
        let stop = Interrupt::detached();
        let mut n = 0;
        let (parts, e) = run_by_amplitude(&cfg, Vec::new(), &(), &stop, &mut |_, _| {
            n += 1;
            if n == 1 {
                stop.trigger();
            }
        })
        .unwrap_err();
        assert!(matches!(e, RunError::Interrupted { done: 0, .. }), "{e}");
        assert_eq!(parts.len(), 1);
        let counter = Counter::default();
        let all = run_by_amplitude(
            &cfg,
            parts,
            &counter,
            &Interrupt::detached(),
            &mut |_, _| {},
        )
        .unwrap();
        assert_eq!(counter.get(), (6, 6));
        let mut j = join(&all).unwrap();
        j.seconds = 0.0;
        let mut whole = run_experiment(&cfg, Shard::WHOLE, &()).unwrap();
        whole.seconds = 0.0;
        assert_eq!(j, whole);
    }

    #[test]
    fn a_reading_has_the_figure_numbers() {
        let cfg = small();
        let o = run_experiment(&cfg, Shard::WHOLE, &()).unwrap();
        let r = reading(&o);
        assert_eq!(r.amps, cfg.amps);
        assert_eq!(r.glasses, 6);
        for a in 0..3 {
            // Every glass is in exactly one class: period 1 (elastic included), multi, none.
            let sum = r.period1[a] + r.multi[a] + r.none[a];
            assert!((sum - 1.0).abs() < 1e-12, "{sum}");
            assert!(r.elastic[a] <= r.period1[a]);
        }
        assert_eq!(r.eps_irr, figures::transitions(&o).1);
        assert!(join(&[]).is_none());
    }
}
