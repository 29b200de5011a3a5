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

use super::pass::{MAX_BLOCKS, Minima, block_cells, block_of, blocks_of, scan};

/// An upper bound on how far a slip of amplitude `abs_d` (applied in pieces of at most
/// `limit`) lowers any value whose kernel entry is at most `reach` in magnitude: each piece p
/// adds a term of at most |g·p|·(1 + 2⁻²⁴) + ½ (an `f32` product, then rounding), so
/// |d|·reach·(1 + 2⁻²⁰) + 2 per piece covers it with room for the `f64` arithmetic here.
#[inline]
pub fn drop_bound(reach: f32, abs_d: u64, limit: u64) -> i64 {
    const SLACK: f64 = 1.0 + 1.0 / (1u64 << 20) as f64;
    let pieces = abs_d / limit + 1;
    let v = reach as f64 * SLACK * abs_d as f64;
    // `as` truncates (and saturates far beyond any stress the engine accepts): one more unit
    // covers the fraction, without a call to `ceil`.
    (v as i64).saturating_add(1 + 2 * pieces as i64)
}

/// The trailing minimum after a pass: its value, and whether the value is exact (then `idx` is
/// its lowest index) or only a lower bound (then `idx` is `usize::MAX`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Trail {
    /// min T, or a lower bound on it.
    pub value: i64,
    /// Lowest index attaining it (exact only).
    pub idx: usize,
    /// Whether `value` is the exact minimum.
    pub exact: bool,
}

/// Per-block lower bounds on the trailing distance T = w − L.
#[derive(Debug, Clone, Default)]
pub struct TrailBounds {
    /// Lattice side.
    n: usize,
    /// Lower bound on min T for each block (physical).
    lb: Vec<i64>,
    /// Exact block minima written by the last pass for the blocks it computed (lane frame).
    pub(crate) scratch: Vec<i64>,
}

impl TrailBounds {
    /// Bounds for an N×N lattice (all unknown until [`TrailBounds::reset_exact`]).
    pub fn new(n: usize) -> TrailBounds {
        let blocks = blocks_of(n);
        assert!(
            blocks <= MAX_BLOCKS,
            "{blocks} blocks exceed the block mask"
        );
        TrailBounds {
            n,
            lb: vec![i64::MIN; blocks],
            scratch: vec![i64::MAX; blocks],
        }
    }

    /// Number of blocks.
    pub fn blocks(&self) -> usize {
        self.lb.len()
    }

    /// Sets every bound to its block's exact minimum and returns the global exact minimum.
    pub fn reset_exact(&mut self, lead: &[i32], w: &[i32], base: i64) -> Trail {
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
    pub fn all_blocks(&self) -> u64 {
        u64::MAX >> (64 - self.lb.len())
    }

    /// Takes the exact block minima a pass with [`TrailBounds::all_blocks`] left in `scratch`
    /// (lane frame, leads at `base`) as the bounds.
    pub fn adopt_scratch(&mut self, base: i64) {
        for (lb, &s) in self.lb.iter_mut().zip(&self.scratch) {
            *lb = s - base;
        }
    }

    /// Loosens every bound for a slip of amplitude `abs_d` (pieces of at most `limit`) at a
    /// cell whose row of the reach table is `reach`, and returns the mask of blocks whose bound
    /// is now below `cut`: the blocks the pass must compute exactly.
    #[inline]
    pub fn loosen(&mut self, reach: &[f32], abs_d: u64, limit: u64, cut: i64) -> u64 {
        let mut need = 0u64;
        for (b, (lb, &r)) in self.lb.iter_mut().zip(reach).enumerate() {
            *lb = lb.saturating_sub(drop_bound(r, abs_d, limit));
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
    pub fn finish(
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
        let bj = block_of(self.n, j);
        let mut skipped_min = i64::MAX;
        let mut best = (exact_min, exact_idx);
        for b in 0..self.lb.len() {
            if need >> b & 1 == 1 {
                self.lb[b] = self.scratch[b] - base;
                continue;
            }
            if b == bj {
                self.lb[b] = self.lb[b].min(t_j);
                if self.lb[b] < cut {
                    // The slip left its own cell below the cut: this block must be exact.
                    let (v, i) = self.block_min(lead, w, base, b);
                    self.lb[b] = v;
                    if v < best.0 || (v == best.0 && i < best.1) {
                        best = (v, i);
                    }
                    continue;
                }
            }
            skipped_min = skipped_min.min(self.lb[b]);
        }
        decide(best, skipped_min)
    }

    /// Makes the minimum decided against `cut`: computes exactly every block whose bound is
    /// below it (reading the lanes) and returns the trailing minimum as [`finish`] would.
    ///
    /// [`finish`]: TrailBounds::finish
    pub fn refine(&mut self, lead: &[i32], w: &[i32], base: i64, cut: i64) -> Trail {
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
    pub fn valid(&self, lead: &[i32], w: &[i32], base: i64) -> bool {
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
pub fn to_minima(lead: i64, lead_idx: usize, trail: Trail, flipped: bool) -> Minima {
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
        assert_eq!(drop_bound(30.0, 10, limit), 303);
        assert_eq!(drop_bound(0.0, 10, limit), 3);
        let need = tb.loosen(&[30.0, 0.0, 10.0, 0.0], 10, limit, 1300);
        assert_eq!(need, 0b0011);
        assert_eq!(tb.lb, vec![697, 1253, 1409, 1765]);
        // Saturation instead of overflow.
        let big = [f32::MAX, 0.0, 0.0, 0.0];
        let need = tb.loosen(&big, u64::MAX, limit, i64::MIN + 1000);
        assert_eq!(need, 0b0001);
        assert_eq!(tb.lb[0], 697 - i64::MAX);
        tb.loosen(&big, u64::MAX, limit, 0);
        assert_eq!(tb.lb[0], i64::MIN);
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
