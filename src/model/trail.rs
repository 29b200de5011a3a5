//! The lazy minimum of the trailing distance: why a slip need not read every branch width.
//!
//! Under a drive in one direction only the leading distance (a = σ⁺ − s when the strain rises,
//! b = σ⁻ + s when it falls) decides where the next instability is. The trailing one matters
//! only if some cell is close to its threshold on the other side, which after a few slips in
//! the driving direction is rare. The engine therefore stores the leading distance, L, with
//! the branch width w (the trailing distance is T = w − L), and keeps for each block of rows
//! (about 256 cells, see `pass::rows_per_block`) a lower bound on min T instead of the exact
//! minimum.
//!
//! A slip of amplitude d at cell j changes T_i by the term of d and G(r_i − r_j) (see
//! `fixed::term`), so a block's minimum drops by at most about |d| · max_{i in block, i ≠ j}
//! |G(r_i − r_j)| (the reach table of `pass::KernelLayout`; [`drop_bound`] adds the rounding);
//! the slipping cell itself gets a new branch and its T is known exactly. A pass computes the
//! exact minimum only for blocks whose bound has fallen below a cut, the value below which the
//! exact minimum could matter (a cell unstable in the trailing direction at the current
//! strain); elsewhere it reads neither w nor the trailing minimum. The bounds are conservative,
//! so every decision the dynamics takes is the one the exact minima would give: results are bit
//! for bit those of the exact pass (tested in `tests/engine_lazy_trail.rs`).
//!
//! Frames: the lattice holds the leads as 32-bit lanes, lead = base + lane. The bounds here are
//! physical (engine stress units); a pass reports lane-frame minima (w − lane), and the
//! functions that read the lanes take the base.

#[cfg(test)]
use super::pass::reach_fixed;
use super::pass::{MAX_BLOCKS, Minima, block_cells, block_of, blocks_of, scan};

/// An upper bound on how far a slip of amplitude `abs_d` (applied in pieces of at most
/// `limit`) lowers any value whose kernel entry is at most `reach` in magnitude, given as
/// `reach_q` = `pass::reach_fixed(reach)` ≥ reach·(1 + 2⁻²⁴)·2³² (units of 2⁻³²): each piece p
/// adds a term of at most |g·p|·(1 + 2⁻²⁴) + ½ (an `f32` product, then rounding), so the drop
/// is at most reach·(1 + 2⁻²⁴)·|d| + ½ per piece, which ⌊reach_q·|d| / 2³²⌋ + 1 + pieces
/// covers. Integer arithmetic (one 64×64 → 128-bit product), exact for every input.
#[cfg(test)]
#[inline]
pub(crate) fn drop_bound(reach_q: u64, abs_d: u64, limit: u64) -> i64 {
    drop_bound_with(reach_q, abs_d, 1 + pieces_of(abs_d, limit))
}

/// Pieces of a slip of amplitude `abs_d` (at most one more than `fixed::pieces` gives).
#[inline]
fn pieces_of(abs_d: u64, limit: u64) -> i64 {
    // One piece is the engine's case; the division is for the rare wide slips.
    if abs_d < limit {
        1
    } else {
        (abs_d / limit + 1) as i64
    }
}

/// [`drop_bound`] with 1 + pieces already worked out.
#[inline(always)]
fn drop_bound_with(reach_q: u64, abs_d: u64, extra: i64) -> i64 {
    let v = (reach_q as u128 * abs_d as u128) >> 32;
    (v.min(i64::MAX as u128) as i64).saturating_add(extra)
}

/// The trailing minimum after a pass: its value, and whether the value is exact (then `idx` is
/// its lowest index) or only a lower bound (then `idx` is `usize::MAX`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Trail {
    /// min T, or a lower bound on it.
    pub value: i64,
    /// Lowest index attaining it (exact only).
    pub idx: usize,
    /// Whether `value` is the exact minimum.
    pub exact: bool,
}

/// Per-block lower bounds on the trailing distance T = w − L.
#[derive(Debug, Clone, Default)]
pub(crate) struct TrailBounds {
    /// Lattice side.
    n: usize,
    /// Cells per block (`pass::block_cells`), so that a cell's block is one division (the
    /// generic `pass::block_of` takes four, a fifth of `finish` at N = 64).
    block_len: usize,
    /// Lower bound on min T for each block (physical).
    lb: Vec<i64>,
    /// Exact block minima written by the last pass for the blocks it computed (lane frame).
    pub(crate) scratch: Vec<i64>,
}

impl TrailBounds {
    /// Bounds for an N×N lattice (all unknown until [`TrailBounds::reset_exact`]).
    pub(crate) fn new(n: usize) -> TrailBounds {
        let blocks = blocks_of(n);
        assert!(
            blocks <= MAX_BLOCKS,
            "{blocks} blocks exceed the block mask"
        );
        TrailBounds {
            n,
            block_len: block_cells(n, 0).len().max(1),
            lb: vec![i64::MIN; blocks],
            scratch: vec![i64::MAX; blocks],
        }
    }

    /// Number of blocks.
    #[cfg(test)]
    pub(crate) fn blocks(&self) -> usize {
        self.lb.len()
    }

    /// Sets every bound to its block's exact minimum and returns the global exact minimum.
    pub(crate) fn reset_exact(&mut self, lead: &[i32], w: &[i32], base: i64) -> Trail {
        let mut best = (i64::MAX, usize::MAX);
        for b in 0..self.lb.len() {
            let (v, i) = self.block_min(lead, w, base, b);
            self.lb[b] = v;
            if v < best.0 {
                best = (v, i);
            }
        }
        Trail {
            value: best.0,
            idx: best.1,
            exact: true,
        }
    }

    /// The mask flagging every block.
    pub(crate) fn all_blocks(&self) -> u64 {
        u64::MAX >> (64 - self.lb.len())
    }

    /// Takes the exact block minima a pass with [`TrailBounds::all_blocks`] left in `scratch`
    /// (lane frame, leads at `base`) as the bounds.
    pub(crate) fn adopt_scratch(&mut self, base: i64) {
        for (lb, &s) in self.lb.iter_mut().zip(&self.scratch) {
            *lb = s - base;
        }
    }

    /// Loosens every bound for a slip of amplitude `abs_d` (pieces of at most `limit`) at a
    /// cell whose row of the fixed-point reach table is `reach_q` (`KernelLayout::reach_q`),
    /// and returns the mask of blocks whose bound
    /// is now below `cut`: the blocks the pass must compute exactly.
    #[inline]
    pub(crate) fn loosen(&mut self, reach_q: &[u64], abs_d: u64, limit: u64, cut: i64) -> u64 {
        let extra = 1 + pieces_of(abs_d, limit);
        let mut need = 0u64;
        for (b, (lb, &r)) in self.lb.iter_mut().zip(reach_q).enumerate() {
            *lb = lb.saturating_sub(drop_bound_with(r, abs_d, extra));
            need |= ((*lb < cut) as u64) << b;
        }
        need
    }

    /// Completes a pass: blocks in `need` take the exact minima the pass left in `scratch`
    /// (`exact_min` and `exact_idx`, physical, are the smallest of them), the slipping cell
    /// `j`, whose trailing distance is now `t_j`, tightens its block, and the trailing minimum
    /// is exact when it is below every bound of the skipped blocks. If a skipped block would
    /// still be undecided against `cut` (only when the slipping cell itself lands below the
    /// cut), it is computed here from the lanes.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn finish(
        &mut self,
        need: u64,
        exact_min: i64,
        exact_idx: usize,
        j: usize,
        t_j: i64,
        cut: i64,
        lead: &[i32],
        w: &[i32],
        base: i64,
    ) -> Trail {
        let bj = j / self.block_len;
        debug_assert_eq!(bj, block_of(self.n, j));
        let mut best = (exact_min, exact_idx);
        // Blocks whose minimum is exact after this call: the flagged ones, and the slipping
        // cell's block if the slip left that cell below the cut.
        let mut exact = need;
        if need >> bj & 1 == 0 {
            let lb = self.lb[bj].min(t_j);
            self.lb[bj] = lb;
            if lb < cut {
                let (v, i) = self.block_min(lead, w, base, bj);
                self.lb[bj] = v;
                if v < best.0 || (v == best.0 && i < best.1) {
                    best = (v, i);
                }
                exact |= 1 << bj;
            }
        }
        // Without branches on the mask (which the predictor cannot learn): flagged blocks take
        // the pass's minima, the others keep their bounds and count towards the skipped minimum.
        let mut skipped_min = i64::MAX;
        for (b, (lb, &s)) in self.lb.iter_mut().zip(&self.scratch).enumerate() {
            // All ones where flagged (the compiler made a branch of an `if` here).
            let take = ((need >> b) & 1).wrapping_neg() as i64;
            let v = (s.wrapping_sub(base) & take) | (*lb & !take);
            *lb = v;
            let keep = ((exact >> b) & 1).wrapping_neg() as i64;
            skipped_min = skipped_min.min((v & !keep) | (i64::MAX & keep));
        }
        decide(best, skipped_min)
    }

    /// Makes the minimum decided against `cut`: computes exactly every block whose bound is
    /// below it (reading the lanes) and returns the trailing minimum as [`finish`] would.
    ///
    /// [`finish`]: TrailBounds::finish
    pub(crate) fn refine(&mut self, lead: &[i32], w: &[i32], base: i64, cut: i64) -> Trail {
        let mut best = (i64::MAX, usize::MAX);
        let mut skipped_min = i64::MAX;
        for b in 0..self.lb.len() {
            if self.lb[b] < cut {
                let (v, i) = self.block_min(lead, w, base, b);
                self.lb[b] = v;
                if v < best.0 {
                    best = (v, i);
                }
            } else {
                skipped_min = skipped_min.min(self.lb[b]);
            }
        }
        decide(best, skipped_min)
    }

    /// Whether every bound is at most its block's exact minimum (for the self-check of
    /// `Lattice::recompute`).
    pub(crate) fn valid(&self, lead: &[i32], w: &[i32], base: i64) -> bool {
        (0..self.lb.len()).all(|b| self.lb[b] <= self.block_min(lead, w, base, b).0)
    }

    /// The exact minimum of T = w − (base + lane) over block `b`, with its lowest index.
    fn block_min(&self, lead: &[i32], w: &[i32], base: i64, b: usize) -> (i64, usize) {
        let cells = block_cells(self.n, b);
        let lo = cells.start;
        // `scan` reads the trailing distance as its "b" = w − lane.
        let m = scan(&lead[cells.clone()], &w[cells]);
        (m.b - base, lo + m.b_idx)
    }
}

/// The trailing minimum from the smallest exactly computed value (with its index) and the
/// smallest bound of the blocks left out: exact only when strictly below every such bound (a
/// skipped block could hold an equal value at a lower index).
fn decide(best: (i64, usize), skipped_min: i64) -> Trail {
    if best.0 < skipped_min {
        Trail {
            value: best.0,
            idx: best.1,
            exact: true,
        }
    } else {
        Trail {
            value: skipped_min,
            idx: usize::MAX,
            exact: false,
        }
    }
}

/// Puts a (lead, trail) pair in the physical a/b slots: when `flipped` the lead is b.
pub(super) fn to_minima(lead: i64, lead_idx: usize, trail: Trail, flipped: bool) -> Minima {
    if flipped {
        Minima {
            a: trail.value,
            a_idx: trail.idx,
            b: lead,
            b_idx: lead_idx,
        }
    } else {
        Minima {
            a: lead,
            a_idx: lead_idx,
            b: trail.value,
            b_idx: trail.idx,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 32×32 lattice: four blocks of 256 cells.
    const N: usize = 32;

    #[test]
    fn loosening_flags_exactly_the_blocks_below_the_cut() {
        let lead = vec![0i32; N * N];
        let w: Vec<i32> = (0..N * N).map(|i| 1000 + (i / 256) as i32 * 256).collect();
        let mut tb = TrailBounds::new(N);
        assert_eq!(tb.blocks(), 4);
        let t = tb.reset_exact(&lead, &w, 0);
        assert_eq!((t.value, t.idx, t.exact), (1000, 0, true));
        // Block minima 1000, 1256, 1512, 1768; a slip of 10 with reaches 30, 0, 10, 0: drops
        // of 300, 0, 100, 0 plus the rounding allowance (see `drop_bound`).
        let limit = 1 << 24;
        let q = |r: &[f32]| r.iter().map(|&r| reach_fixed(r)).collect::<Vec<_>>();
        assert_eq!(drop_bound(reach_fixed(30.0), 10, limit), 302);
        assert_eq!(drop_bound(reach_fixed(0.0), 10, limit), 2);
        let need = tb.loosen(&q(&[30.0, 0.0, 10.0, 0.0]), 10, limit, 1300);
        assert_eq!(need, 0b0011);
        assert_eq!(tb.lb, vec![698, 1254, 1410, 1766]);
        // Saturation instead of overflow.
        let big = q(&[f32::MAX, 0.0, 0.0, 0.0]);
        let need = tb.loosen(&big, u64::MAX, limit, i64::MIN + 1000);
        assert_eq!(need, 0b0001);
        assert_eq!(tb.lb[0], 698 - i64::MAX);
        tb.loosen(&big, u64::MAX, limit, 0);
        assert_eq!(tb.lb[0], i64::MIN);
    }

    #[test]
    fn the_drop_bound_covers_every_term() {
        use crate::model::fixed::{piece_limit, pieces, term};
        let mut s = 7u64;
        let mut next = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            s >> 11
        };
        for k in 0..200_000 {
            // Kernel-like magnitudes, and ones near 1 and beyond (the test tables' range).
            let g = match k % 3 {
                0 => (next() % (1 << 24)) as f32 / (1 << 24) as f32,
                1 => 1.0 - (next() % 1000) as f32 * f32::EPSILON,
                _ => (next() % 1_000_000) as f32 / 8000.0,
            };
            let limit = piece_limit(g) as u64;
            // One piece mostly (the engine's case), several sometimes.
            let d = match k % 4 {
                0 => next() % 64,
                1 | 2 => next() % (limit + 1),
                _ => next() % (8 * limit),
            };
            let drop: i64 = pieces(d as i64, limit as i64)
                .map(|p| term(g, p).unsigned_abs() as i64)
                .sum();
            assert!(drop <= drop_bound(reach_fixed(g), d, limit), "g {g} d {d}");
            assert!(drop <= drop_bound(reach_fixed(-g), d, limit), "g {g} d {d}");
        }
    }

    #[test]
    fn a_skipped_block_below_every_exact_one_leaves_the_minimum_a_bound() {
        let lead = vec![0i32; N * N];
        let mut w: Vec<i32> = vec![5000; N * N];
        w[300] = 100;
        let mut tb = TrailBounds::new(N);
        // A base of 40 moves every T down by 40.
        tb.reset_exact(&lead, &w, 40);
        // Block 1 (min 60) is skipped, block 0 computed exactly at 4960.
        tb.scratch[0] = 5000;
        let t = tb.finish(0b0001, 4960, 0, 0, 4960, 50, &lead, &w, 40);
        assert_eq!((t.value, t.exact), (60, false));
        // With the cut above it, refining computes block 1 and the minimum is exact.
        let t = tb.refine(&lead, &w, 40, 200);
        assert_eq!((t.value, t.idx, t.exact), (60, 300, true));
        assert!(tb.valid(&lead, &w, 40));
        assert!(!tb.valid(&lead, &w, 1000));
    }

    #[test]
    fn the_slipping_cell_below_the_cut_makes_its_block_exact() {
        let lead = vec![0i32; N * N];
        let mut w: Vec<i32> = vec![5000; N * N];
        let mut tb = TrailBounds::new(N);
        tb.reset_exact(&lead, &w, 0);
        w[9] = -7;
        let t = tb.finish(0, i64::MAX, usize::MAX, 9, -7, 0, &lead, &w, 0);
        assert_eq!((t.value, t.idx, t.exact), (-7, 9, true));
    }
}
