//! The outcome of one experiment seen as the outcome of a smaller one: [`project`] keeps the
//! training amplitudes, read-outs and measurements that `target` asks for, and drops the rest.
//!
//! Why this is exact: a realization's glass depends only on the master seed and its index, each
//! training amplitude trains its own copy of that glass, and every measurement at a trained state
//! starts from its own copy of that state (docs/model.md §9). So what one (glass, amplitude)
//! gives for a measurement does not depend on which other amplitudes or measurements the run
//! also had: the run of `qmep figure all` holds, for each of its realizations, exactly what a run
//! of `qmep figure fig2` with the same model would have written. A sequential read-out is the one
//! measurement that depends on its grid (each point starts where the previous one ended), so the
//! read-out grids must be the same, not merely contain the target's.
//!
//! The use: the shards of a `figure all` run count toward a larger run of one of its figures
//! (`qmep merge --figure fig2`), which saves their realizations' CPU time (about a quarter of
//! fig2 at 1000 glasses when `all` ran at 300).

use super::record::{AmpRecord, Outcome, Pool, Record};
use super::spec::ExperimentSpec;

/// Why an outcome cannot be seen as that of the target experiment.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProjectError {
    /// A setting that determines every result differs.
    #[error(
        "the runs differ in {0}: their realizations are not the same glasses trained the same way"
    )]
    Setting(&'static str),
    /// A training amplitude of the target was not trained.
    #[error("training amplitude {0} of the target was not trained in the run")]
    Amplitude(f64),
    /// The read-out grids differ (a sequential read-out depends on its whole grid).
    #[error("the read-out amplitudes differ (they must be the same grid)")]
    ReadoutGrid,
    /// A read-out of the target was not measured.
    #[error("read-out {0} of the target was not measured in the run")]
    Readout(String),
    /// A measurement of the target was not made.
    #[error("the target needs {0}, which the run did not measure")]
    Measurement(&'static str),
    /// A realization of the run lies beyond the target's ensemble.
    #[error("realization {index} of the run lies beyond the target's {realizations} realizations")]
    Beyond {
        /// The realization.
        index: usize,
        /// The target's ensemble size.
        realizations: usize,
    },
}

/// `o` as the outcome of `target`: its records and pools cut down to `target`'s amplitudes,
/// read-outs and measurements, with `target`'s configuration. Each realization of `o` stays
/// under its index, so the result merges with shards of `target` run directly
/// ([`super::experiment::merge`]). Errors when `o`'s run does not contain `target`'s.
pub fn project(o: &Outcome, target: &ExperimentSpec) -> Result<Outcome, ProjectError> {
    let src = &o.config;
    check_settings(src, target)?;
    // Index in `src.amps` of each target amplitude (to 10⁻⁹, as the read-out grid matches).
    let amp_at: Vec<usize> = target
        .amps
        .iter()
        .map(|&a| {
            src.amps
                .iter()
                .position(|&b| (a - b).abs() < 1e-9)
                .ok_or(ProjectError::Amplitude(a))
        })
        .collect::<Result<_, _>>()?;
    for (t, &s) in amp_at.iter().enumerate() {
        if target.readout_grid(t) != src.readout_grid(s) {
            return Err(ProjectError::ReadoutGrid);
        }
    }
    let readout_at: Vec<usize> = target
        .needs
        .readouts
        .iter()
        .map(|r| {
            src.needs.readout_index(r).ok_or_else(|| {
                ProjectError::Readout(format!("{:?} {:?} from {}", r.kind, r.phase, r.from.name()))
            })
        })
        .collect::<Result<_, _>>()?;
    let (tn, sn) = (&target.needs, &src.needs);
    for (want, have, what) in [
        (tn.rpm, sn.rpm, "the named states (rpm)"),
        (tn.means, sn.means, "the branch means"),
        (tn.histograms, sn.histograms, "the histograms"),
        (tn.avalanches, sn.avalanches, "the avalanche sizes"),
        (tn.loop_trace, sn.loop_trace, "the loop trace"),
        (tn.weak_sites, sn.weak_sites, "the weak sites"),
    ] {
        if want && !have {
            return Err(ProjectError::Measurement(what));
        }
    }
    let mut records = Vec::with_capacity(o.records.len());
    for r in &o.records {
        if r.index >= target.realizations {
            return Err(ProjectError::Beyond {
                index: r.index,
                realizations: target.realizations,
            });
        }
        records.push(Record {
            index: r.index,
            seed: r.seed,
            sigma_ini: r.sigma_ini,
            amps: amp_at
                .iter()
                .map(|&s| amp_record(&r.amps[s], &readout_at, target))
                .collect(),
            loops: if tn.loop_trace {
                r.loops
                    .as_ref()
                    .map(|l| amp_at.iter().map(|&s| l[s].clone()).collect())
            } else {
                None
            },
        });
    }
    let mut pools: Vec<Pool> = amp_at
        .iter()
        .map(|&s| {
            let p = &o.pools[s];
            Pool {
                hist_t: p.hist_t.clone().filter(|_| tn.histograms),
                hist_tp: p.hist_tp.clone().filter(|_| tn.histograms),
                avalanches: p.avalanches.clone().filter(|_| tn.avalanches),
                hist_ini: None,
            }
        })
        .collect();
    // The untrained glass's histograms sit in the first amplitude's pool, whichever it is.
    if tn.histograms
        && let Some(p) = pools.first_mut()
    {
        p.hist_ini = o.pools.first().and_then(|q| q.hist_ini.clone());
    }
    Ok(Outcome {
        config: target.clone(),
        records,
        pools,
        seconds: o.seconds,
    })
}

/// The settings that make realization k the same glass trained the same way in both runs.
fn check_settings(src: &ExperimentSpec, target: &ExperimentSpec) -> Result<(), ProjectError> {
    let same = [
        (src.params == target.params, "the model parameters"),
        (src.prep == target.prep, "the preparation"),
        (src.seed == target.seed, "the master seed"),
        (src.cycles == target.cycles, "the training budget"),
        (src.t_state == target.t_state, "the trained state T"),
        (
            src.alternate == target.alternate,
            "the second training amplitude",
        ),
        (
            src.readout_at_eps_t == target.readout_at_eps_t,
            "the read-out at eps_R = eps_T",
        ),
    ];
    match same.iter().find(|(ok, _)| !ok) {
        Some((_, what)) => Err(ProjectError::Setting(what)),
        None => Ok(()),
    }
}

fn amp_record(a: &AmpRecord, readout_at: &[usize], target: &ExperimentSpec) -> AmpRecord {
    let n = &target.needs;
    AmpRecord {
        class: a.class,
        transient: a.transient,
        period: a.period,
        slips_per_cycle: a.slips_per_cycle,
        cycles_run: a.cycles_run,
        readouts: readout_at.iter().map(|&k| a.readouts[k].clone()).collect(),
        rpm: a.rpm.filter(|_| n.rpm),
        means_t: a.means_t.filter(|_| n.means),
        means_tp: a.means_tp.filter(|_| n.means),
        weak_t: a.weak_t.filter(|_| n.weak_sites),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ensemble::Shard;
    use crate::ensemble::experiment::{Needs, ReadoutSpec, Start, merge, run_experiment};
    use crate::model::{ModelParams, Preparation};
    use crate::protocol::{Phase, ReadoutKind, TState};

    fn spec(amps: Vec<f64>, needs: Needs, realizations: usize) -> ExperimentSpec {
        ExperimentSpec {
            params: ModelParams::with_size(8),
            prep: Preparation::POORLY_AGED,
            seed: 5,
            realizations,
            cycles: 150,
            t_state: TState::Budget,
            amps,
            readout_amps: vec![0.01, 0.02, 0.04],
            readout_at_eps_t: true,
            alternate: None,
            needs,
        }
    }

    fn ro(from: Start, kind: ReadoutKind, phase: Phase) -> ReadoutSpec {
        ReadoutSpec { from, kind, phase }
    }

    /// A run measuring everything at three amplitudes, and a smaller one (two of the amplitudes,
    /// not the first; two of the read-outs, in another order; some measurements).
    fn big_and_small(realizations: usize) -> (ExperimentSpec, ExperimentSpec) {
        let seq = ro(Start::T, ReadoutKind::Sequential, Phase::In);
        let par = ro(Start::T, ReadoutKind::Parallel, Phase::In);
        let tp = ro(Start::TPrime, ReadoutKind::Parallel, Phase::Out);
        let all = Needs {
            readouts: vec![tp, par, seq],
            rpm: true,
            means: true,
            histograms: true,
            avalanches: true,
            loop_trace: true,
            weak_sites: true,
        };
        let some = Needs {
            readouts: vec![seq, par],
            histograms: true,
            loop_trace: true,
            ..Needs::default()
        };
        (
            spec(vec![0.015, 0.03, 0.05], all, 3),
            spec(vec![0.03, 0.05], some, realizations),
        )
    }

    #[test]
    fn a_projected_run_equals_the_smaller_run_itself() {
        let (big, small) = big_and_small(3);
        let ran = run_experiment(&big, Shard::WHOLE, &()).unwrap();
        let mut seen = project(&ran, &small).unwrap();
        let direct = run_experiment(&small, Shard::WHOLE, &()).unwrap();
        seen.seconds = direct.seconds;
        assert_eq!(seen, direct);
        // Nothing the small run does not measure is left in it.
        assert!(seen.pools.iter().all(|p| p.avalanches.is_none()));
        assert!(seen.pools[0].hist_ini.is_some());
    }

    #[test]
    fn projected_shards_merge_with_the_target_run_into_its_whole() {
        // The big run covers realizations 0-2 of a target of 5; shards of the target give 3-4.
        let (big, small) = big_and_small(5);
        let ran = run_experiment(&big, Shard::WHOLE, &()).unwrap();
        let head = project(&ran, &small).unwrap();
        let tail: Vec<Outcome> = [(4, 5), (5, 5)]
            .iter()
            .map(|&(index, count)| run_experiment(&small, Shard { index, count }, &()).unwrap())
            .collect();
        let mut parts = vec![head];
        parts.extend(tail);
        let mut merged = merge(parts).unwrap();
        let whole = run_experiment(&small, Shard::WHOLE, &()).unwrap();
        merged.seconds = whole.seconds;
        assert_eq!(merged, whole);
    }

    #[test]
    fn a_run_that_does_not_contain_the_target_is_refused() {
        let (big, small) = big_and_small(3);
        let ran = run_experiment(&big, Shard { index: 1, count: 3 }, &()).unwrap();
        let mut other = small.clone();
        other.seed = 6;
        assert_eq!(
            project(&ran, &other),
            Err(ProjectError::Setting("the master seed"))
        );
        let mut other = small.clone();
        other.amps = vec![0.03, 0.04];
        assert_eq!(project(&ran, &other), Err(ProjectError::Amplitude(0.04)));
        let mut other = small.clone();
        other.readout_amps = vec![0.01, 0.04];
        assert_eq!(project(&ran, &other), Err(ProjectError::ReadoutGrid));
        let mut other = small.clone();
        other
            .needs
            .readouts
            .push(ro(Start::TTilde, ReadoutKind::Parallel, Phase::In));
        assert!(matches!(
            project(&ran, &other),
            Err(ProjectError::Readout(_))
        ));
        let mut other = small.clone();
        other.realizations = 0;
        assert_eq!(
            project(&ran, &other),
            Err(ProjectError::Beyond {
                index: 0,
                realizations: 0
            })
        );
        // The other way round: the small run lacks what the big one measures.
        let small_run = run_experiment(&small, Shard { index: 1, count: 3 }, &()).unwrap();
        assert!(matches!(
            project(&small_run, &big),
            Err(ProjectError::Amplitude(_))
        ));
        let mut same_amps = big.clone();
        same_amps.amps = small.amps.clone();
        same_amps.needs.readouts = small.needs.readouts.clone();
        assert_eq!(
            project(&small_run, &same_amps),
            Err(ProjectError::Measurement("the named states (rpm)"))
        );
    }
}
