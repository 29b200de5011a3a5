//! Ensembles of realizations on all cores, with per-realization seeds derived from a master
//! seed: realization k always gets the same seed, whatever the thread count or the shard it runs
//! in, and results are collected in realization order. So a run, a sharded run and a run on
//! another machine give bit-identical results.

pub mod experiment;
pub mod journal;
pub mod project;
mod record;
mod spec;
pub mod stats;

use std::ops::Range;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::io::Interrupt;
use crate::model::rng::mix64;

/// The landscape seed of realization `index` of an ensemble with master seed `master`.
pub fn realization_seed(master: u64, index: usize) -> u64 {
    mix64(
        mix64(master ^ 0x5171_6d65_7065_6e73) ^ (index as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15),
    )
}

/// A shard that is not "K/N" with 1 ≤ K ≤ N.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("shard {0:?}: expected K/N with 1 ≤ K ≤ N, e.g. 3/8")]
pub struct ShardError(pub String);

/// Shard K of N (1-based): a contiguous block of the realizations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// Which shard, 1..=count.
    pub index: usize,
    /// How many shards.
    pub count: usize,
}

impl Shard {
    /// The whole ensemble as one shard.
    pub const WHOLE: Shard = Shard { index: 1, count: 1 };

    /// Parses "K/N" with 1 ≤ K ≤ N.
    pub fn parse(s: &str) -> Result<Shard, ShardError> {
        let bad = || ShardError(s.to_string());
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        if n == 0 || k == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { index: k, count: n })
    }

    /// The realizations of this shard out of `total`.
    pub fn range(&self, total: usize) -> Range<usize> {
        let lo = (self.index - 1) * total / self.count;
        let hi = self.index * total / self.count;
        lo..hi
    }
}

/// Receives an ensemble run's progress. Called from the worker threads, so it takes `&self`: the
/// CLI implements it with a progress bar, a test or a headless caller with `()`.
pub trait Progress: Sync {
    /// The run covers `total` realizations, of which `done` were finished before it started (read
    /// back from a journal).
    fn start(&self, _total: u64, _done: u64) {}
    /// One more realization finished.
    fn finished_one(&self) {}
    /// The run is over, complete or interrupted.
    fn end(&self) {}
}

/// No progress report.
impl Progress for () {}

/// Runs `job(k)` for every realization k of `indices`, in parallel, until `stop` is set: from
/// then on no new realization starts (the running ones finish). Returns the finished ones as
/// (k, result) in the order of `indices`, or the first error in that order.
pub fn run_until<T, E, F>(
    indices: &[usize],
    job: F,
    progress: &dyn Progress,
    stop: &Interrupt,
) -> Result<Vec<(usize, T)>, E>
where
    T: Send,
    E: Send,
    F: Fn(usize) -> Result<T, E> + Sync + Send,
{
    let out: Vec<Option<Result<T, E>>> = indices
        .par_iter()
        .map(|&k| {
            if stop.is_set() {
                return None;
            }
            let r = job(k);
            progress.finished_one();
            Some(r)
        })
        .collect();
    let mut done = Vec::with_capacity(out.len());
    for (&k, r) in indices.iter().zip(out) {
        if let Some(r) = r {
            done.push((k, r?));
        }
    }
    Ok(done)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_differ_and_are_stable() {
        let a: Vec<u64> = (0..100).map(|k| realization_seed(7, k)).collect();
        let mut s = a.clone();
        s.sort_unstable();
        s.dedup();
        assert_eq!(s.len(), 100);
        assert_eq!(a[3], realization_seed(7, 3));
        assert_ne!(realization_seed(7, 3), realization_seed(8, 3));
    }

    #[test]
    fn shards_partition_the_ensemble() {
        for total in [0, 1, 7, 100] {
            for n in 1..6 {
                let mut all = Vec::new();
                for k in 1..=n {
                    all.extend(Shard { index: k, count: n }.range(total));
                }
                assert_eq!(all, (0..total).collect::<Vec<_>>());
            }
        }
        assert_eq!(Shard::parse("2/5"), Ok(Shard { index: 2, count: 5 }));
        for bad in ["0/3", "4/3", "x", "1/0", "1-2"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn results_do_not_depend_on_the_thread_count() {
        let job = |k: usize| -> Result<u64, crate::protocol::ProtocolError> {
            let (mut lat, _) = crate::model::build(
                crate::model::ModelParams::with_size(8),
                realization_seed(1, k),
                crate::model::Preparation::POORLY_AGED,
            )?;
            let o = crate::protocol::train(&mut lat, 0.05, 300, &mut crate::model::NoObserver)?;
            Ok(lat.hash() ^ o.total_slips)
        };
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let three = rayon::ThreadPoolBuilder::new()
            .num_threads(3)
            .build()
            .unwrap();
        let all: Vec<usize> = (0..12).collect();
        let go = Interrupt::detached();
        let a = one.install(|| run_until(&all, job, &(), &go)).unwrap();
        let b = three.install(|| run_until(&all, job, &(), &go)).unwrap();
        assert_eq!(a, b);
    }
}
