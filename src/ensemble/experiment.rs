//! Running an ensemble experiment ([`ExperimentSpec`]): prepare each realization, train it at every
//! amplitude, and measure at the trained state only what the figures asked for ([`Needs`]).
//! Per-realization records are kept in realization order; integer histograms are pooled per
//! amplitude. Shards of an experiment merge into exactly the unsharded result.

use std::collections::BTreeMap;
use std::sync::Arc;

use rayon::prelude::*;

use super::journal::{Entry, Journal, JournalError};
use super::{Progress, Shard, realization_seed, run_until};
use crate::io::Interrupt;
use crate::model::{Lattice, ModelError, NoObserver, Physics, prepare};
use crate::observe::{AvalancheSizes, BranchMeans, LoopTrace, StateHistograms, WeakSites};
use crate::protocol::{
    AmplitudeError, Phase, check_amplitude, full_cycle, half_cycle, named_states, readout::readout,
    train_alternating, train_to,
};

pub use super::record::{AmpRecord, Outcome, Pool, Record};
pub use super::spec::{ExperimentSpec, Needs, ReadoutSpec, Start};

/// Runs the realizations of `shard` of the experiment in parallel.
pub fn run_experiment(
    cfg: &ExperimentSpec,
    shard: Shard,
    progress: &dyn Progress,
) -> Result<Outcome, RunError> {
    run_resumable(cfg, shard, progress, None, &Interrupt::detached())
}

/// Why a run stopped without a result.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// A realization failed.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// An amplitude of the experiment is not a driving amplitude.
    #[error(transparent)]
    Amplitude(#[from] AmplitudeError),
    /// The journal could not be written.
    #[error(transparent)]
    Journal(JournalError),
    /// Stopped by the interrupt; `done` of `total` realizations are in the journal.
    #[error("interrupted with {done} of {total} realizations finished")]
    Interrupted {
        /// Realizations finished (in this run and earlier ones).
        done: usize,
        /// Realizations in the shard.
        total: usize,
    },
}

/// Why shard outcomes do not merge.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum MergeError {
    /// Nothing to merge.
    #[error("no shards to merge")]
    Empty,
    /// The shards come from different experiments.
    #[error("the shards come from different experiments (their configs differ)")]
    DifferentExperiments,
    /// A realization is in two shards.
    #[error("realization {0} appears in two shards")]
    Duplicate(usize),
}

/// Runs the realizations of `shard` that `journal` does not hold yet, appending each one to it
/// as it finishes, and stops starting new ones once `stop` is set. `done` holds what the journal
/// already had (from [`Journal::open`]). The result equals [`run_experiment`]'s bit for bit
/// (except `seconds`, which counts this run only), however often the run was interrupted.
pub fn run_resumable(
    cfg: &ExperimentSpec,
    shard: Shard,
    progress: &dyn Progress,
    journal: Option<(&Journal, BTreeMap<usize, Entry>)>,
    stop: &Interrupt,
) -> Result<Outcome, RunError> {
    let phys = Physics::new(cfg.params)?;
    for &a in &cfg.amps {
        check_amplitude("training amplitude", a, cfg.params.scale())?;
    }
    for &a in &cfg.readout_amps {
        check_amplitude("read-out amplitude", a, cfg.params.scale())?;
    }
    if let Some(a) = cfg.alternate {
        check_amplitude("second training amplitude", a, cfg.params.scale())?;
    }
    let range = shard.range(cfg.realizations);
    let (journal, mut done) = match journal {
        Some((j, d)) => (Some(j), d),
        None => (None, BTreeMap::new()),
    };
    done.retain(|k, _| range.contains(k));
    let todo: Vec<usize> = range.clone().filter(|k| !done.contains_key(k)).collect();
    progress.start(range.len() as u64, done.len() as u64);
    let t0 = std::time::Instant::now();
    let job = |k: usize| -> Result<Entry, RunError> {
        let (record, pools) = realization(cfg, &phys, k)?;
        let e = Entry { record, pools };
        if let Some(j) = journal {
            j.append(&e).map_err(RunError::Journal)?;
        }
        Ok(e)
    };
    let fresh = run_until(&todo, job, progress, stop);
    progress.end();
    let fresh = fresh?;
    done.extend(fresh);
    if done.len() < range.len() {
        return Err(RunError::Interrupted {
            done: done.len(),
            total: range.len(),
        });
    }
    let mut pools = vec![Pool::default(); cfg.amps.len()];
    let mut records = Vec::with_capacity(done.len());
    for (_, e) in done {
        for (p, q) in pools.iter_mut().zip(&e.pools) {
            p.merge(q);
        }
        records.push(e.record);
    }
    Ok(Outcome {
        config: cfg.clone(),
        records,
        pools,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

/// Merges shard outcomes of the same experiment (in any order) into one.
pub fn merge(mut parts: Vec<Outcome>) -> Result<Outcome, MergeError> {
    let first = parts.first().ok_or(MergeError::Empty)?.config.clone();
    if parts.iter().any(|p| p.config != first) {
        return Err(MergeError::DifferentExperiments);
    }
    parts.sort_by_key(|p| p.records.first().map(|r| r.index).unwrap_or(usize::MAX));
    let mut pools = vec![Pool::default(); first.amps.len()];
    let mut records = Vec::new();
    let mut seconds = 0.0;
    for p in parts {
        for (a, b) in pools.iter_mut().zip(&p.pools) {
            a.merge(b);
        }
        records.extend(p.records);
        seconds += p.seconds;
    }
    for w in records.windows(2) {
        if w[1].index <= w[0].index {
            return Err(MergeError::Duplicate(w[1].index));
        }
    }
    Ok(Outcome {
        config: first,
        records,
        pools,
        seconds,
    })
}

/// What one amplitude of a realization gives: its record, its pooled histograms and its loop
/// traces (realization 0 only).
type AmpResult = (AmpRecord, Pool, Vec<LoopTrace>);

fn realization(
    cfg: &ExperimentSpec,
    phys: &Arc<Physics>,
    k: usize,
) -> Result<(Record, Vec<Pool>), ModelError> {
    let seed = realization_seed(cfg.seed, k);
    let (glass, rep) = prepare(phys, seed, cfg.prep)?;
    let sc = glass.scale();
    // Every amplitude of the glass is a task of its own, so that an idle core takes over the
    // amplitudes of a glass still running instead of waiting for it. The largest amplitudes
    // go first: they train the longest (no limit cycle within 𝒩_T), and starting them last
    // would leave one core alone with them at the end. Results are placed by amplitude index,
    // so they do not depend on the order or the thread count.
    let mut order: Vec<usize> = (0..cfg.amps.len()).collect();
    order.sort_by(|&x, &y| cfg.amps[y].total_cmp(&cfg.amps[x]).then(x.cmp(&y)));
    let done: Vec<(usize, Result<AmpResult, ModelError>)> = order
        .par_iter()
        .map(|&i| {
            let run = || -> Result<AmpResult, ModelError> {
                let r_amps: Vec<i64> = cfg
                    .readout_grid(i)
                    .iter()
                    .map(|&e| sc.strain_to_fixed(e))
                    .collect();
                let a = sc.strain_to_fixed(cfg.amps[i]);
                let mut lat = glass.clone();
                let obs = &mut NoObserver;
                let tr = match cfg.alternate {
                    None => train_to(&mut lat, a, cfg.cycles, cfg.t_state, obs)?,
                    Some(e2) => {
                        let b = sc.strain_to_fixed(e2);
                        train_alternating(&mut lat, a, b, cfg.cycles, cfg.t_state, obs)?
                    }
                };
                let mut loops = Vec::new();
                let (rec, pool) = measure(cfg, &lat, a, &r_amps, tr, k == 0, &mut loops)?;
                Ok((rec, pool, loops))
            };
            (i, run())
        })
        .collect();
    let mut slots: Vec<Option<Result<AmpResult, ModelError>>> =
        (0..cfg.amps.len()).map(|_| None).collect();
    for (i, r) in done {
        slots[i] = Some(r);
    }
    let mut amps = Vec::with_capacity(cfg.amps.len());
    let mut pools = Vec::with_capacity(cfg.amps.len());
    let mut loops = Vec::new();
    // The first error in amplitude order, as when the amplitudes ran one after the other.
    for r in slots {
        let (rec, pool, l) = r.expect("every amplitude ran")?;
        amps.push(rec);
        pools.push(pool);
        loops.extend(l);
    }
    if cfg.needs.histograms
        && let Some(p) = pools.first_mut()
    {
        let mut h = StateHistograms::new();
        h.add(&glass);
        p.hist_ini = Some(h);
    }
    Ok((
        Record {
            index: k,
            seed,
            sigma_ini: rep.sigma_ini,
            amps,
            loops: (cfg.needs.loop_trace && k == 0).then_some(loops),
        },
        pools,
    ))
}

fn measure(
    cfg: &ExperimentSpec,
    t: &Lattice,
    a: i64,
    r_amps: &[i64],
    tr: crate::protocol::Trained,
    first: bool,
    loops: &mut Vec<LoopTrace>,
) -> Result<(AmpRecord, Pool), ModelError> {
    let nd = &cfg.needs;
    let o = tr.outcome;
    let obs = &mut NoObserver;
    let need_tp = nd.means || nd.histograms || nd.readouts.iter().any(|r| r.from == Start::TPrime);
    let need_tt = nd.readouts.iter().any(|r| r.from == Start::TTilde);
    let tp = if need_tp {
        let mut x = t.clone();
        half_cycle(&mut x, a, Phase::In, obs)?;
        Some(x)
    } else {
        None
    };
    let tt = if need_tt {
        let mut x = t.clone();
        half_cycle(&mut x, a, Phase::Out, obs)?;
        Some(x)
    } else {
        None
    };
    let mut readouts = Vec::with_capacity(nd.readouts.len());
    for spec in &nd.readouts {
        let start = match spec.from {
            Start::T => t,
            Start::TPrime => tp.as_ref().expect("T′ computed"),
            Start::TTilde => tt.as_ref().expect("T̃ computed"),
        };
        readouts.push(readout(start, r_amps, spec.phase, spec.kind)?);
    }
    let rpm = if nd.rpm {
        // X₋ exists whenever a cycle was run, and the budget is at least one cycle.
        let x_before = tr.x_before.as_deref().unwrap_or(t.configuration());
        Some(named_states(t, a, x_before)?.distances())
    } else {
        None
    };
    let mut pool = Pool::default();
    if nd.histograms {
        let mut h = StateHistograms::new();
        h.add(t);
        pool.hist_t = Some(h);
        let mut h = StateHistograms::new();
        h.add(tp.as_ref().expect("T′ computed"));
        pool.hist_tp = Some(h);
    }
    if nd.avalanches {
        let mut sizes = AvalancheSizes::default();
        full_cycle(&mut t.clone(), a, Phase::In, &mut sizes)?;
        pool.avalanches = Some(sizes);
    }
    if nd.loop_trace && first {
        let mut tr = LoopTrace::default();
        let mut x = t.clone();
        tr.mark(&x);
        for q in [Phase::In, Phase::Out] {
            crate::protocol::quarter_cycle(&mut x, a, q, &mut tr)?;
            tr.mark(&x);
            x.drive_to_fixed(0, &mut tr)?;
            tr.mark(&x);
        }
        loops.push(tr);
    }
    Ok((
        AmpRecord {
            class: o.limit.class,
            transient: o.limit.transient,
            period: o.limit.period,
            slips_per_cycle: o.limit.slips_per_cycle,
            cycles_run: o.cycles_run,
            readouts,
            rpm,
            means_t: nd.means.then(|| BranchMeans::of(t)),
            means_tp: if nd.means {
                tp.as_ref().map(BranchMeans::of)
            } else {
                None
            },
            weak_t: nd
                .weak_sites
                .then(|| WeakSites::of(t, 2.0 * t.scale().strain_of(a))),
        },
        pool,
    ))
}

#[cfg(test)]
mod tests {
    use super::super::journal;
    use super::*;
    use crate::model::{ModelParams, Preparation};
    use crate::protocol::ReadoutKind;

    pub(crate) fn small(needs: Needs) -> ExperimentSpec {
        ExperimentSpec {
            params: ModelParams::with_size(8),
            prep: Preparation::POORLY_AGED,
            seed: 11,
            realizations: 6,
            cycles: 200,
            t_state: crate::protocol::TState::Entry,
            amps: vec![0.02, 0.05],
            readout_amps: vec![0.01, 0.02, 0.04],
            readout_at_eps_t: false,
            alternate: None,
            needs,
        }
    }

    fn all_needs() -> Needs {
        Needs {
            readouts: vec![
                ReadoutSpec {
                    from: Start::T,
                    kind: ReadoutKind::Parallel,
                    phase: Phase::In,
                },
                ReadoutSpec {
                    from: Start::TPrime,
                    kind: ReadoutKind::Sequential,
                    phase: Phase::Out,
                },
                ReadoutSpec {
                    from: Start::TTilde,
                    kind: ReadoutKind::Parallel,
                    phase: Phase::In,
                },
            ],
            rpm: true,
            means: true,
            histograms: true,
            avalanches: true,
            loop_trace: true,
            weak_sites: true,
        }
    }

    #[test]
    fn shards_merge_into_the_unsharded_result() {
        let cfg = small(all_needs());
        let whole = run_experiment(&cfg, Shard::WHOLE, &()).unwrap();
        assert!(whole.is_complete());
        let parts: Vec<Outcome> = (1..=3)
            .rev()
            .map(|k| run_experiment(&cfg, Shard { index: k, count: 3 }, &()).unwrap())
            .collect();
        let mut merged = merge(parts).unwrap();
        merged.seconds = whole.seconds;
        assert_eq!(merged, whole);
        // And through JSON, as the shard files carry it.
        let txt = serde_json::to_string(&whole).unwrap();
        let back: Outcome = serde_json::from_str(&txt).unwrap();
        assert_eq!(back, whole);
    }

    #[test]
    fn an_interrupted_run_resumes_from_its_journal_without_recomputing() {
        let cfg = small(all_needs());
        let whole = run_experiment(&cfg, Shard::WHOLE, &()).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("j.jsonl");
        // Stopped before anything ran: nothing is computed, nothing but the header written.
        let stop = Interrupt::detached();
        stop.trigger();
        let (j, done) = Journal::open(&path, "t", &cfg, Shard::WHOLE).unwrap();
        assert!(done.is_empty());
        let e = run_resumable(&cfg, Shard::WHOLE, &(), Some((&j, done)), &stop).unwrap_err();
        assert!(
            matches!(e, RunError::Interrupted { done: 0, total: 6 }),
            "{e}"
        );
        // A full run through the journal.
        let go = Interrupt::detached();
        let full = run_resumable(&cfg, Shard::WHOLE, &(), Some((&j, BTreeMap::new())), &go);
        assert_eq!(full.unwrap().records, whole.records);
        drop(j);
        // Keep the header and three realizations, plus half of a fourth line, as a kill during
        // an append leaves it.
        let text = std::fs::read_to_string(&path).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 7);
        let mut cut = lines[..4].join("\n");
        cut.push('\n');
        cut.push_str(&lines[4][..lines[4].len() / 2]);
        std::fs::write(&path, &cut).unwrap();
        let (j, done) = Journal::open(&path, "t", &cfg, Shard::WHOLE).unwrap();
        assert_eq!(done.len(), 3);
        let mut resumed = run_resumable(&cfg, Shard::WHOLE, &(), Some((&j, done)), &go).unwrap();
        resumed.seconds = whole.seconds;
        assert_eq!(resumed, whole);
        drop(j);
        // Exactly the three missing realizations were appended: a recomputed one would appear
        // twice, which reopening rejects.
        let (_, done) = Journal::open(&path, "t", &cfg, Shard::WHOLE).unwrap();
        assert_eq!(done.len(), 6);
        assert_eq!(std::fs::read_to_string(&path).unwrap().lines().count(), 7);
    }

    #[test]
    fn a_journal_of_another_experiment_is_refused() {
        let cfg = small(Needs::default());
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("j.jsonl");
        drop(Journal::open(&path, "t", &cfg, Shard::WHOLE).unwrap());
        let mut other = cfg.clone();
        other.cycles += 1;
        let e = Journal::open(&path, "t", &other, Shard::WHOLE).unwrap_err();
        assert!(
            e.to_string()
                .contains("j.jsonl:1: the journal belongs to a different experiment"),
            "{e}"
        );
        assert_ne!(
            journal::journal_name("t", &cfg, Shard::WHOLE),
            journal::journal_name("t", &other, Shard::WHOLE)
        );
        // A corrupt complete line is an error with its line number, never silently dropped.
        let mut text = std::fs::read_to_string(&path).unwrap();
        text.push_str("{\"record\": 3}\n");
        std::fs::write(&path, text).unwrap();
        let e = Journal::open(&path, "t", &cfg, Shard::WHOLE).unwrap_err();
        assert!(
            e.to_string()
                .contains("j.jsonl:2: expected a finished realization"),
            "{e}"
        );
    }

    #[test]
    fn an_experiment_does_not_depend_on_the_thread_count() {
        // Amplitudes are tasks of their own, run costliest first: the outcome must still be
        // the same whatever the threads, in realization and amplitude order.
        let cfg = small(all_needs());
        let on = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let mut o = pool.install(|| run_experiment(&cfg, Shard::WHOLE, &()).unwrap());
            o.seconds = 0.0;
            o
        };
        let one = on(1);
        assert_eq!(one.records.len(), cfg.realizations);
        for r in &one.records {
            assert_eq!(r.amps.len(), cfg.amps.len());
        }
        assert_eq!(on(3), one);
    }

    #[test]
    fn only_what_is_needed_is_measured() {
        let cfg = small(Needs::default());
        let o = run_experiment(&cfg, Shard { index: 1, count: 3 }, &()).unwrap();
        let a = &o.records[0].amps[0];
        assert!(a.readouts.is_empty() && a.rpm.is_none() && a.means_t.is_none());
        assert!(o.pools[0].hist_t.is_none());
        assert!(o.records[0].loops.is_none());
    }

    #[test]
    fn each_training_amplitude_is_read_out_at_itself_and_nothing_else_changes() {
        // 0.02 is on the read-out grid 0.01, 0.02, 0.04; 0.05 is not.
        let mut cfg = small(all_needs());
        cfg.realizations = 2;
        let off = run_experiment(&cfg, Shard::WHOLE, &()).unwrap();
        cfg.readout_at_eps_t = true;
        let on = run_experiment(&cfg, Shard::WHOLE, &()).unwrap();
        for (a, b) in off.records.iter().zip(&on.records) {
            // On the grid: bit-identical.
            assert_eq!(a.amps[0], b.amps[0]);
            // Off the grid: one more point, at ε_R = ε_T; the parallel read-outs (0 and 2) keep
            // their other points, the sequential one (1) its points before ε_T.
            for r in 0..3 {
                let (x, y) = (&a.amps[1].readouts[r], &b.amps[1].readouts[r]);
                assert_eq!(y.len(), 4);
                assert!((y[3].amp - 0.05).abs() < 1e-7);
                if r == 1 {
                    assert_eq!(x[..3], y[..3]);
                } else {
                    assert_eq!(x[..], y[..3]);
                }
            }
            assert_eq!(a.amps[1].rpm, b.amps[1].rpm);
        }
    }

    #[test]
    fn merging_different_experiments_fails() {
        let a =
            run_experiment(&small(Needs::default()), Shard { index: 1, count: 3 }, &()).unwrap();
        let mut c = small(Needs::default());
        c.seed = 12;
        let b = run_experiment(&c, Shard { index: 2, count: 3 }, &()).unwrap();
        assert!(merge(vec![a.clone(), b]).is_err());
        assert!(merge(vec![a.clone(), a]).is_err(), "a shard twice");
    }
}
