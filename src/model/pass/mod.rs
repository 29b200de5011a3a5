//! The one pass every slip needs: add the slip's stress to all N² cells and find, in the same
//! sweep, the weakest cell in each direction.
//!
//! The engine keeps, per cell, the distance to the threshold in the driving direction at zero
//! applied strain (the "lead": a_i = σ⁺_i − s_i, or b_i = σ⁻_i + s_i after the strain turned
//! back) and the width of the elastic branch, w_i = σ⁺_i + σ⁻_i, so the other ("trailing")
//! distance is w_i − lead_i. A slip of amplitude d at cell j adds the term
//! `fixed::term(G(r_i − r_j), d)` to s_i (a_i −= term, b_i += term), and w changes only at the
//! slipping cell (a new branch). The minima of both distances give the next instability in both
//! directions. Why w and not the trailing distance: w is read-only in the pass, so a pass writes
//! one array instead of two.
//!
//! Lanes: the leads are held as 32-bit offsets from a 64-bit base the lattice keeps
//! (`Lattice::base`), w as 32 bits; `fixed` shows why every value a pass touches fits. So a
//! 512-bit vector holds 16 cells, and a cell costs 8 bytes of state. The terms are an `f32`
//! product rounded half to even, which every variant computes alike (the explicit ones with
//! `vcvtps2dq` in the default rounding mode, the portable one with `fixed::round_half_even`):
//! all agree bit for bit, tested against an independent reference below.
//!
//! Layout of the kernel ([`KernelLayout`]): a target row needs N consecutive kernel values of
//! one kernel row, shifted by the source column. Up to N = [`SHIFTED_MAX`] the table holds N
//! pre-shifted copies of the kernel (one per source column, rows doubled), so a slip reads one
//! contiguous, aligned run of N² values; beyond, each kernel row is stored twice, only for
//! dy = 0..=N/2 when the kernel is even in dy (about N² values: 16 kB at N = 64, 64 kB at
//! N = 128, so it stays in L1 or L2), and a slip reads N runs of N.
//!
//! The trailing minimum is taken only over flagged blocks of rows (the lazy pass, see `trail`
//! for why the result stays exact); per block the pass keeps lane-wise minima only, and the
//! lowest index is recovered afterwards from the first block that holds the minimum (the AVX2
//! pass at N = 16 instead keeps, beside each lane's minimum, the group of 32 cells where it was
//! first met, and locates both minima in the lanes it just wrote, see `x86_64::avx2`).

mod isa;
mod portable;
#[cfg(target_arch = "x86_64")]
mod x86_64;

pub use isa::{Isa, IsaKind};

use super::aligned::Aligned;
use super::fixed::{piece_limit, pieces, term};

/// The largest number of blocks of the lazy trailing minimum: blocks are flagged in a 64-bit
/// mask.
pub(crate) const MAX_BLOCKS: usize = 64;

/// Largest N that uses the pre-shifted kernel copies (2N³ values, 256 kB at N = 32). Measured
/// side by side: at N = 32 they are faster than doubled rows, at N = 64 (2 MB, the size of L2)
/// slower by about 15 %.
pub(super) const SHIFTED_MAX: usize = 32;

/// The weakest cell in each direction after a pass or scan: min over i of the lead and of the
/// trailing distance w − lead, with the lowest index among ties. Values are in the frame of the
/// slices they were taken from (the lattice adds its base).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Minima {
    /// min_i of the lead (a, or b when the lattice is flipped).
    pub a: i64,
    /// Its lowest index.
    pub a_idx: usize,
    /// min_i of the trailing distance.
    pub b: i64,
    /// Its lowest index.
    pub b_idx: usize,
}

impl Minima {
    /// No cell at all.
    pub const NONE: Minima = Minima {
        a: i64::MAX,
        a_idx: usize::MAX,
        b: i64::MAX,
        b_idx: usize::MAX,
    };
}

/// What a pass found: the exact leading minimum and the trailing minimum over the flagged
/// blocks (`i64::MAX` and index `usize::MAX` when none was flagged). The trailing minimum's
/// index is located when the minimum is below the pass's `locate_below`; above it, it is
/// `usize::MAX` unless the variant found it at no extra cost (the AVX2 pass at N = 16 locates
/// both minima as it goes): a stable trailing minimum's index is rarely read, and locating it
/// after a pass was a quarter of the pass at N = 16 (see `Lattice::locate_trail`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Lazy {
    /// min of the lead over all cells.
    pub lead: i64,
    /// Its lowest index.
    pub lead_idx: usize,
    /// min of w − lead over the flagged blocks.
    pub trail: i64,
    /// Its lowest index.
    pub trail_idx: usize,
}

impl Lazy {
    const NONE: Lazy = Lazy {
        lead: i64::MAX,
        lead_idx: usize::MAX,
        trail: i64::MAX,
        trail_idx: usize::MAX,
    };
}

/// Where the kernel values of each target row start: row iy reads N values from
/// first + m((iy + shift) mod N)·stride, where m(r) = min(r, N − r) for a mirrored table (rows
/// r and N − r of a kernel even in dy are equal, so only rows 0..=N/2 are stored) and r
/// otherwise. A table of pre-shifted copies is contiguous (shift 0, stride N): the whole slice
/// is one run.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Runs {
    pub(crate) n: usize,
    pub(crate) first: usize,
    pub(crate) shift: usize,
    pub(crate) stride: usize,
    pub(crate) mirror: bool,
}

impl Runs {
    /// Whether the rows follow each other in the table, so a block is one run.
    #[inline(always)]
    pub(crate) fn contiguous(&self) -> bool {
        self.shift == 0 && self.stride == self.n && !self.mirror
    }

    /// The start of the values for table row r (0 ≤ r < N).
    #[inline(always)]
    pub(crate) fn offset(&self, r: usize) -> usize {
        let m = if self.mirror && r > self.n / 2 {
            self.n - r
        } else {
            r
        };
        self.first + m * self.stride
    }

    /// One past the last kernel value any row reads.
    pub(crate) fn end(&self) -> usize {
        let top = if self.mirror { self.n / 2 } else { self.n - 1 };
        self.first + top * self.stride + self.n
    }
}

/// One pass over an N×N lattice: lead[i] −= term(g[run(iy) + ix], d) for every cell
/// i = iy·N + ix (see [`Runs`]), with the minima (see [`Lazy`]).
pub(crate) struct Pass<'a> {
    pub(crate) lead: &'a mut [i32],
    pub(crate) w: &'a [i32],
    pub(crate) g: &'a [f32],
    pub(crate) runs: Runs,
    pub(crate) n: usize,
    pub(crate) rows_per_block: usize,
    pub(crate) d: f32,
    pub(crate) need: u64,
    /// The trailing minimum's index is located only when the minimum (lane frame) is below
    /// this (see [`Lazy`]).
    pub(crate) locate_below: i64,
}

/// Rows per block of the lazy trailing minimum for side N: about 256 cells, and at most
/// [`MAX_BLOCKS`] blocks.
pub(super) fn rows_per_block(n: usize) -> usize {
    256usize.div_ceil(n).max(n.div_ceil(MAX_BLOCKS)).max(1)
}

/// Number of blocks for side N.
pub(super) fn blocks_of(n: usize) -> usize {
    n.div_ceil(rows_per_block(n))
}

/// The block of cell `i` for side N.
#[inline]
pub(super) fn block_of(n: usize, i: usize) -> usize {
    i / n / rows_per_block(n)
}

/// The cells of block `b` for side N, as a range of indices.
#[inline]
pub(super) fn block_cells(n: usize, b: usize) -> std::ops::Range<usize> {
    let r = rows_per_block(n);
    (b * r * n).min(n * n)..((b + 1) * r * n).min(n * n)
}

/// The kernel laid out so the update for any source cell is made of contiguous runs (see the
/// module docs), with what the lazy pass needs.
#[derive(Debug, Clone)]
pub(crate) struct KernelLayout {
    n: usize,
    shifted: bool,
    /// Doubled rows stored only for dy = 0..=N/2 (the kernel is even in dy, checked bit for
    /// bit when the layout is built).
    mirror: bool,
    /// On a cache line, so that the runs of pre-shifted copies load aligned.
    data: Aligned<f32>,
    /// The largest increment one pass carries (`fixed::piece_limit`).
    limit: i64,
    rows_per_block: usize,
    blocks: usize,
    /// N = 16 on pre-shifted copies: one run of 256 values per source cell and one block, the
    /// case `KernelLayout::pass` sends straight to the AVX2 pass's N = 16 sweep.
    direct16: bool,
    /// `[jy * blocks + b]`: max over the cells i of block b other than the source j (on row jy)
    /// of |G(r_i − r_j)|, how far a slip can lower the block's trailing minimum (see `trail`).
    /// The engine uses only its fixed-point form; the tests check this one against the kernel.
    #[cfg(test)]
    reach: Vec<f32>,
    /// The reach table in fixed point ([`reach_fixed`]), for the lazy pass's integer bounds.
    reach_q: Vec<u64>,
}

impl KernelLayout {
    /// The layout for an N×N kernel table (index dy·N + dx): pre-shifted copies up to
    /// N = [`SHIFTED_MAX`], doubled rows beyond.
    pub(crate) fn for_size(n: usize, g: &[f32]) -> KernelLayout {
        KernelLayout::new(n, g, n <= SHIFTED_MAX)
    }

    /// Lays out an N×N kernel table (index dy·N + dx) with pre-shifted copies (`shifted`) or
    /// doubled rows. Both give the same results.
    pub(crate) fn new(n: usize, g: &[f32], shifted: bool) -> KernelLayout {
        assert_eq!(g.len(), n * n);
        let limit = piece_limit(g.iter().fold(0.0f32, |m, v| m.max(v.abs())));
        let even_in_dy = (0..n).all(|dy| g[dy * n..dy * n + n] == g[(n - dy) % n * n..][..n]);
        let mirror = !shifted && even_in_dy;
        let data = if shifted {
            // Copy jx: rows r = 0..2N, entry (r, x) = G((x − jx) mod N, r mod N).
            let mut data = Vec::with_capacity(2 * n * n * n);
            for jx in 0..n {
                for r in 0..2 * n {
                    let row = &g[(r % n) * n..(r % n) * n + n];
                    data.extend((0..n).map(|x| row[(x + n - jx) % n]));
                }
            }
            data
        } else {
            let rows = if mirror { n / 2 + 1 } else { n };
            let mut data = Vec::with_capacity(2 * n * rows + 16);
            for r in 0..rows {
                let row = &g[r * n..r * n + n];
                data.extend_from_slice(row);
                data.extend_from_slice(row);
            }
            // The AVX-512 pass reads each run from the aligned address below it up to 16
            // values past it (read, never used).
            data.extend_from_slice(&[0.0; 16]);
            data
        };
        let reach = reach_table(n, g);
        KernelLayout {
            n,
            shifted,
            mirror,
            data: Aligned::from_slice(&data),
            limit,
            rows_per_block: rows_per_block(n),
            blocks: blocks_of(n),
            direct16: n == 16 && shifted && rows_per_block(n) == n,
            reach_q: reach.iter().map(|&r| reach_fixed(r)).collect(),
            #[cfg(test)]
            reach,
        }
    }

    /// Column and row of cell `j`. The source cell of the next slip is known only when the
    /// previous pass ends, so this sits on the chain from pass to pass: for the usual powers of
    /// two it is a mask and a shift instead of a division.
    #[inline(always)]
    fn column_row(&self, j: usize) -> (usize, usize) {
        if self.n.is_power_of_two() {
            (j & (self.n - 1), j >> self.n.trailing_zeros())
        } else {
            (j % self.n, j / self.n)
        }
    }

    /// The runs for source cell `j` (see [`Runs`]).
    #[inline]
    fn runs(&self, j: usize) -> Runs {
        let n = self.n;
        let (jx, jy) = self.column_row(j);
        if self.shifted {
            // Row iy of the target needs kernel row (iy − jy) mod N = row iy + N − jy of copy jx.
            Runs {
                n,
                first: jx * 2 * n * n + (n - jy) * n,
                shift: 0,
                stride: n,
                mirror: false,
            }
        } else {
            Runs {
                n,
                first: n - jx,
                shift: n - jy,
                stride: 2 * n,
                mirror: self.mirror,
            }
        }
    }

    /// Whether [`KernelLayout::pass`] runs the direct N = 16 sweep with `isa`, which locates
    /// both minima whatever it is asked.
    #[inline]
    pub(crate) fn direct(&self, isa: Isa) -> bool {
        cfg!(target_arch = "x86_64") && self.direct16 && isa.kind() == IsaKind::Avx2
    }

    /// One piece of a slip of amplitude `d` (increment units, at most [`KernelLayout::limit`])
    /// at cell `j`: every lead loses its term; returns the exact leading minimum and the
    /// trailing minimum over the blocks flagged in `need`, whose exact minima go to
    /// `block_min` (one entry per block). The trailing minimum's index is located when the
    /// minimum is below `locate_below` (lane frame; `i64::MAX`: always).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub(crate) fn pass(
        &self,
        isa: Isa,
        lead: &mut [i32],
        w: &[i32],
        j: usize,
        d: f32,
        need: u64,
        locate_below: i64,
        block_min: &mut [i64],
    ) -> Lazy {
        #[cfg(target_arch = "x86_64")]
        if self.direct16 && isa.kind() == IsaKind::Avx2 {
            // The commonest pass (every glass of the paper's figures), without building the
            // general one's description: the run of source cell j in the pre-shifted copies
            // (as `runs`), then the N = 16 sweep directly (it checks the lengths itself).
            let g = &self.data[(j & 15) * 2 * 256 + (16 - (j >> 4)) * 16..];
            // SAFETY: an `Isa` of kind Avx2 exists only if the processor supports AVX2.
            return unsafe {
                if need & 1 == 1 {
                    x86_64::avx2::run16::<true>(lead, w, g, d, block_min)
                } else {
                    x86_64::avx2::run16::<false>(lead, w, g, d, block_min)
                }
            };
        }
        let n = self.n;
        assert!(lead.len() == n * n && w.len() == n * n && block_min.len() >= self.blocks);
        let p = Pass {
            lead,
            w,
            g: &self.data,
            runs: self.runs(j),
            n,
            rows_per_block: self.rows_per_block,
            d,
            need,
            locate_below,
        };
        match isa.kind() {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: an `Isa` of kind Avx512 exists only if the processor supports AVX-512 F
            // (see `isa`).
            IsaKind::Avx512 if n.is_multiple_of(16) => unsafe { x86_64::avx512::run(p, block_min) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: likewise for AVX2.
            IsaKind::Avx2 if n.is_multiple_of(8) => unsafe { x86_64::avx2::run(p, block_min) },
            _ => portable::run(p, block_min),
        }
    }

    /// Applies one piece of a slip (amplitude `d`, at most [`KernelLayout::limit`]) at cell `j`
    /// and returns both minima over all cells.
    pub(crate) fn apply(&self, isa: Isa, lead: &mut [i32], w: &[i32], j: usize, d: f32) -> Minima {
        let mut scratch = [0i64; MAX_BLOCKS];
        let r = self.pass(isa, lead, w, j, d, u64::MAX, i64::MAX, &mut scratch);
        Minima {
            a: r.lead,
            a_idx: r.lead_idx,
            b: r.trail,
            b_idx: r.trail_idx,
        }
    }

    /// As [`KernelLayout::pass`] for any 64-bit amplitude, in the pieces of `fixed::pieces`
    /// (the common case is one).
    #[cfg(test)]
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub(crate) fn apply_lazy(
        &self,
        isa: Isa,
        lead: &mut [i32],
        w: &[i32],
        j: usize,
        d: i64,
        need: u64,
        block_min: &mut [i64],
    ) -> Lazy {
        if d.abs() <= self.limit {
            return self.pass(isa, lead, w, j, d as f32, need, i64::MAX, block_min);
        }
        let mut r = Lazy::NONE;
        for p in pieces(d, self.limit) {
            r = self.pass(isa, lead, w, j, p, need, i64::MAX, block_min);
        }
        r
    }

    /// As [`KernelLayout::apply`] for any 64-bit amplitude, in pieces, on 64-bit leads and
    /// without minima: the engine's path for
    /// increments of several pieces, where 32-bit lanes could overflow (scalar code).
    pub(crate) fn apply_i64(&self, lead: &mut [i64], j: usize, d: i64) {
        let n = self.n;
        assert_eq!(lead.len(), n * n);
        let runs = self.runs(j);
        for p in pieces(d, self.limit) {
            for iy in 0..n {
                let off = runs.offset((iy + runs.shift) % n);
                let g = &self.data[off..off + n];
                for (x, &gv) in lead[iy * n..iy * n + n].iter_mut().zip(g) {
                    *x = x.wrapping_sub(term(gv, p) as i64);
                }
            }
        }
    }

    /// The largest increment one pass applies (`fixed::piece_limit` of this kernel).
    #[inline]
    pub(crate) fn limit(&self) -> i64 {
        self.limit
    }

    /// Number of blocks of the lazy trailing minimum.
    #[cfg(test)]
    pub(crate) fn lazy_blocks(&self) -> usize {
        self.blocks
    }

    /// Whether the lazy trailing minimum is worth its bookkeeping with `isa` (measured with
    /// `qmep bench engine --exact-trail`): with one block (N = 16) the bound loosens with
    /// every slip and the pass is cheap, so the bookkeeping costs more than it saves.
    pub(crate) fn lazy_pays(&self, isa: Isa) -> bool {
        self.blocks >= 2 && isa.kind() != IsaKind::Portable
    }

    /// The row of the reach table for source cell `j` (one entry per block).
    #[cfg(test)]
    pub(crate) fn reach(&self, j: usize) -> &[f32] {
        let jy = j / self.n;
        &self.reach[jy * self.blocks..(jy + 1) * self.blocks]
    }

    /// The row of the fixed-point reach table for source cell `j` (see [`reach_fixed`]).
    #[inline]
    pub(crate) fn reach_q(&self, j: usize) -> &[u64] {
        let jy = self.column_row(j).1;
        &self.reach_q[jy * self.blocks..(jy + 1) * self.blocks]
    }
}

/// A reach (a kernel magnitude) in units of 2⁻³², rounded up with a margin: at least
/// reach·(1 + 2⁻²⁰)·(1 − 2⁻⁵³)·2³² ≥ reach·(1 + 2⁻²⁴)·2³² (the `f64` products round once each,
/// then `ceil`; huge values saturate at `u64::MAX`, still an upper bound). The lazy pass's
/// bounds (`trail::drop_bound`) multiply it by an amplitude in integers.
pub(super) fn reach_fixed(reach: f32) -> u64 {
    const SLACK: f64 = 1.0 + 1.0 / (1u64 << 20) as f64;
    (reach.abs() as f64 * SLACK * (1u64 << 32) as f64).ceil() as u64
}

/// The reach table of [`KernelLayout`]: for every source row jy and block b, the largest
/// |G(r_i − r_j)| over the cells i ≠ j of block b. It does not depend on the source column:
/// a block holds whole rows, so every column offset occurs in it.
pub(super) fn reach_table(n: usize, g: &[f32]) -> Vec<f32> {
    let blocks = blocks_of(n);
    let rpb = rows_per_block(n);
    let row_max = |dy: usize, skip_self: bool| {
        (0..n)
            .filter(|&dx| !(skip_self && dx == 0))
            .map(|dx| g[dy * n + dx].abs())
            .fold(0.0f32, f32::max)
    };
    let mut t = vec![0f32; n * blocks];
    for jy in 0..n {
        for b in 0..blocks {
            let rows = b * rpb..((b + 1) * rpb).min(n);
            t[jy * blocks + b] = rows
                .map(|iy| row_max((iy + n - jy) % n, iy == jy))
                .fold(0.0f32, f32::max);
        }
    }
    t
}

/// Σ v in 64 bits, exactly (integer additions, so every variant gives the same value): the
/// sums behind the macroscopic stress, which the explorer's session reads at every avalanche's
/// start and end (headless drives take the light tick and never read it). The
/// explicit variants are the portable loop compiled with wider vectors (4 or 8 sign extensions
/// and additions per instruction instead of 2 with the baseline's SSE2).
pub(super) fn sum(isa: Isa, v: &[i32]) -> i64 {
    match isa.kind() {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: an `Isa` of kind Avx512 exists only if the processor supports AVX-512 F
        // (see `isa`).
        IsaKind::Avx512 => unsafe { x86_64::avx512::sum(v) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: likewise for AVX2.
        IsaKind::Avx2 => unsafe { x86_64::avx2::sum(v) },
        _ => portable::sum(v),
    }
}

/// The lowest index i where w\[i\] − lead\[i\] (wrapping, lane frame) equals `v`, which must occur:
/// where a pass left the trailing minimum unlocated (see [`Lazy`]) and someone needs its cell.
/// Per ISA like the pass; every variant gives the lowest index.
pub(super) fn first_trail(isa: Isa, lead: &[i32], w: &[i32], v: i32) -> usize {
    match isa.kind() {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: an `Isa` of kind Avx512 exists only if the processor supports AVX-512 F
        // (see `isa`).
        IsaKind::Avx512 => unsafe { x86_64::avx512::first_trail(lead, w, v) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: likewise for AVX2.
        IsaKind::Avx2 => unsafe { x86_64::avx2::first_trail(lead, w, v) },
        _ => portable::first_trail(lead, w, v),
    }
}

/// The minima of the lead and of w − lead without changing them.
pub(super) fn scan(lead: &[i32], w: &[i32]) -> Minima {
    let mut m = Minima::NONE;
    for (i, (&x, &wi)) in lead.iter().zip(w).enumerate() {
        let (x, y) = (x as i64, wi.wrapping_sub(x) as i64);
        if x < m.a {
            m.a = x;
            m.a_idx = i;
        }
        if y < m.b {
            m.b = y;
            m.b_idx = i;
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sums_are_exact_on_every_isa() {
        let mut v: Vec<i32> = (0..70_000i64)
            .map(|k| (k.wrapping_mul(0x9E37_79B9) % (1 << 31)) as i32)
            .collect();
        v.extend([i32::MAX, i32::MIN, i32::MIN, -1, 0]);
        for len in [0, 1, 7, 16, 255, 256, 1000, v.len()] {
            let want: i128 = v[..len].iter().map(|&x| x as i128).sum();
            for isa in Isa::all_supported() {
                assert_eq!(sum(isa, &v[..len]) as i128, want, "{isa:?} len {len}");
            }
        }
    }

    /// An independent reference: 2D indices with modulo, the standard library's rounding, and
    /// both distances kept explicitly (not as w − lead).
    fn reference(n: usize, g: &[f32], a: &mut [i32], b: &mut [i32], j: usize, d: f32) -> Minima {
        let (jx, jy) = (j % n, j / n);
        for iy in 0..n {
            for ix in 0..n {
                let dx = (ix + n - jx) % n;
                let dy = (iy + n - jy) % n;
                let p = (g[dy * n + dx] * d).round_ties_even() as i32;
                a[iy * n + ix] -= p;
                b[iy * n + ix] += p;
            }
        }
        let mut m = Minima::NONE;
        for i in 0..n * n {
            if (a[i] as i64) < m.a {
                m.a = a[i] as i64;
                m.a_idx = i;
            }
            if (b[i] as i64) < m.b {
                m.b = b[i] as i64;
                m.b_idx = i;
            }
        }
        m
    }

    fn lcg(s: &mut u64) -> u64 {
        *s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        *s >> 17
    }

    /// A kernel-like table: half the entries multiples of 1/8 (so that products with small
    /// amplitudes hit exact halves and the ties-to-even rule is exercised), half full-mantissa
    /// values in (−1.5, 1.5).
    fn table(n: usize, s: &mut u64) -> Vec<f32> {
        (0..n * n)
            .map(|k| {
                if k % 2 == 0 {
                    ((lcg(s) % 2001) as f32 - 1000.0) / 8.0
                } else {
                    ((lcg(s) % (1 << 24)) as f32 / (1 << 24) as f32 - 0.5) * 3.0
                }
            })
            .collect()
    }

    /// Amplitudes: 0, small ones (ties), and large ones.
    fn amplitude(step: usize, s: &mut u64) -> i64 {
        match step % 4 {
            0 => 0,
            1 | 2 => (lcg(s) % 15) as i64 - 7,
            _ => (lcg(s) % (1 << 16)) as i64 - (1 << 15),
        }
    }

    /// Leads and trailing distances with few distinct values, so that ties happen.
    fn state(n: usize, s: &mut u64) -> (Vec<i32>, Vec<i32>) {
        let a: Vec<i32> = (0..n * n).map(|_| (lcg(s) % 50) as i32).collect();
        let b: Vec<i32> = (0..n * n).map(|_| (lcg(s) % 50) as i32).collect();
        (a, b)
    }

    const SIZES: [usize; 11] = [4, 5, 16, 17, 24, 32, 48, 64, 65, 80, 128];

    #[test]
    fn every_variant_and_layout_matches_the_reference() {
        for n in SIZES {
            let mut s = 1u64;
            let g = table(n, &mut s);
            for shifted in [true, false] {
                let layout = KernelLayout::new(n, &g, shifted);
                for isa in Isa::all_supported() {
                    let (mut a, b) = state(n, &mut s);
                    // The pass keeps the lead and w = a + b; the reference keeps a and b.
                    let w: Vec<i32> = a.iter().zip(&b).map(|(x, y)| x + y).collect();
                    let (mut ra, mut rb) = (a.clone(), b.clone());
                    for step in 0..40 {
                        let j = (lcg(&mut s) as usize) % (n * n);
                        let d = amplitude(step, &mut s) as f32;
                        let m = layout.apply(isa, &mut a, &w, j, d);
                        let r = reference(n, &g, &mut ra, &mut rb, j, d);
                        let what = format!("N={n} shifted={shifted} {isa:?} step {step}");
                        assert_eq!(a, ra, "{what}");
                        assert_eq!(m, r, "{what}");
                    }
                }
            }
        }
    }

    #[test]
    fn passes_at_the_bounds_of_the_lanes_match_the_reference() {
        // The engine keeps every lane within ±2³⁰ and every width within 2²⁸, and one piece of
        // a slip adds at most `MAX_TERM` (2²⁸) to a cell: the N = 16 sweep negates the terms
        // and keeps lead − w, which must stay exact over that whole range, at both ends.
        for n in [16, 32] {
            let mut s = 3u64;
            let g = table(n, &mut s);
            let layout = KernelLayout::new(n, &g, true);
            let limit = layout.limit() as f32;
            for isa in Isa::all_supported() {
                for sign in [1i64, -1] {
                    let a: Vec<i32> = (0..n * n)
                        .map(|_| (sign * ((1 << 30) - (lcg(&mut s) % (1 << 27)) as i64)) as i32)
                        .collect();
                    let w: Vec<i32> = (0..n * n)
                        .map(|_| (lcg(&mut s) % (1 << 28)) as i32)
                        .collect();
                    let b: Vec<i32> = a.iter().zip(&w).map(|(x, y)| y - x).collect();
                    let (mut a, mut ra, mut rb) = (a.clone(), a, b);
                    for step in 0..20 {
                        let j = (lcg(&mut s) as usize) % (n * n);
                        // One largest piece (terms up to 2²⁸), then large ones of both signs
                        // (up to 2²⁴, so the reference's own i32 lanes cannot overflow).
                        let scale = if step == 0 { 1.0 } else { 1.0 / 16.0 };
                        let d = if step % 2 == 0 { -limit } else { limit } * sign as f32 * scale;
                        let m = layout.apply(isa, &mut a, &w, j, d);
                        let r = reference(n, &g, &mut ra, &mut rb, j, d);
                        let what = format!("N={n} {isa:?} sign {sign} step {step}");
                        assert_eq!(a, ra, "{what}");
                        assert_eq!(m, r, "{what}");
                    }
                }
            }
        }
    }

    #[test]
    fn a_lattice_of_equal_extremes_is_located_at_its_first_cell() {
        // Every lead, or every trailing distance, at i32::MAX: no lane ever drops below its
        // starting value, and the lowest index is still the answer.
        for n in SIZES {
            let mut s = 11u64;
            let g = table(n, &mut s);
            for shifted in [true, false] {
                let layout = KernelLayout::new(n, &g, shifted);
                for isa in Isa::all_supported() {
                    for (a0, b0) in [(i32::MAX, 0), (0, i32::MAX)] {
                        let (mut a, mut ra) = (vec![a0; n * n], vec![a0; n * n]);
                        let mut rb = vec![b0; n * n];
                        let w = vec![a0 + b0; n * n];
                        let j = (lcg(&mut s) as usize) % (n * n);
                        let m = layout.apply(isa, &mut a, &w, j, 0.0);
                        let r = reference(n, &g, &mut ra, &mut rb, j, 0.0);
                        assert_eq!(m, r, "N={n} shifted={shifted} {isa:?} a={a0} b={b0}");
                        assert_eq!((m.a_idx, m.b_idx), (0, 0));
                    }
                }
            }
        }
    }

    #[test]
    fn the_lazy_pass_matches_the_reference_on_every_mask() {
        for n in SIZES {
            let mut s = 5u64;
            let g = table(n, &mut s);
            let blocks = blocks_of(n);
            let all = u64::MAX >> (64 - blocks);
            for shifted in [true, false] {
                let layout = KernelLayout::new(n, &g, shifted);
                assert_eq!(layout.lazy_blocks(), blocks);
                for isa in Isa::all_supported() {
                    let (mut a, b) = state(n, &mut s);
                    let w: Vec<i32> = a.iter().zip(&b).map(|(x, y)| x + y).collect();
                    let (mut ra, mut rb) = (a.clone(), b.clone());
                    let mut block_min = vec![i64::MIN; blocks];
                    for step in 0..30 {
                        let j = (lcg(&mut s) as usize) % (n * n);
                        let d = amplitude(step, &mut s);
                        // Masks: none, all, and random subsets.
                        let need = match step % 3 {
                            0 => 0,
                            1 => all,
                            _ => lcg(&mut s) & all,
                        };
                        let got = layout.apply_lazy(isa, &mut a, &w, j, d, need, &mut block_min);
                        let r = reference(n, &g, &mut ra, &mut rb, j, d as f32);
                        let what = format!("N={n} shifted={shifted} {isa:?} step {step}");
                        assert_eq!(a, ra, "{what}");
                        assert_eq!((got.lead, got.lead_idx), (r.a, r.a_idx), "{what}");
                        let mut want = (i64::MAX, usize::MAX);
                        for blk in (0..blocks).filter(|b| need >> b & 1 == 1) {
                            let (v, i) = block_cells(n, blk)
                                .map(|i| (rb[i] as i64, i))
                                .min()
                                .unwrap();
                            assert_eq!(block_min[blk], v, "{what} block {blk}");
                            if v < want.0 {
                                want = (v, i);
                            }
                        }
                        assert_eq!((got.trail, got.trail_idx), want, "{what}");
                    }
                }
            }
        }
    }

    #[test]
    fn the_trailing_index_is_located_below_the_cut_and_found_alike_on_every_isa() {
        for n in SIZES {
            let mut s = 9u64;
            let g = table(n, &mut s);
            let all = u64::MAX >> (64 - blocks_of(n));
            let layout = KernelLayout::for_size(n, &g);
            for isa in Isa::all_supported() {
                let (mut a, b) = state(n, &mut s);
                let w: Vec<i32> = a.iter().zip(&b).map(|(x, y)| x + y).collect();
                let mut block_min = vec![i64::MIN; blocks_of(n)];
                let mut located = [0; 2];
                for step in 0..40 {
                    let j = (lcg(&mut s) as usize) % (n * n);
                    let d = (lcg(&mut s) % 15) as f32 - 7.0;
                    // The minimum this pass will leave (from a copy), then a cut just above,
                    // at or just below it.
                    let mut copy = a.clone();
                    let v0 = layout
                        .pass(isa, &mut copy, &w, j, d, all, i64::MAX, &mut block_min)
                        .trail;
                    let below = v0 + (lcg(&mut s) % 3) as i64 - 1;
                    let got = layout.pass(isa, &mut a, &w, j, d, all, below, &mut block_min);
                    assert_eq!(a, copy);
                    let (v, i) = (0..n * n)
                        .map(|i| (w[i].wrapping_sub(a[i]) as i64, i))
                        .min()
                        .unwrap();
                    let what = format!("N={n} {isa:?} step {step}");
                    assert_eq!(got.trail, v, "{what}");
                    // Above the cut the index may be left unlocated, never wrong.
                    if v < below {
                        assert_eq!(got.trail_idx, i, "{what}");
                    } else {
                        assert!([i, usize::MAX].contains(&got.trail_idx), "{what}");
                    }
                    located[usize::from(v < below)] += 1;
                    assert_eq!(first_trail(isa, &a, &w, v as i32), i, "{what}");
                    assert_eq!(first_trail(Isa::PORTABLE, &a, &w, v as i32), i, "{what}");
                }
                assert!(located[0] > 0 && located[1] > 0, "N={n}: both cases met");
            }
        }
    }

    #[test]
    fn blocks_cover_the_lattice_in_at_most_64_blocks_of_whole_rows() {
        for n in [4, 16, 17, 20, 48, 64, 128, 256, 1000, 1024] {
            let b = blocks_of(n);
            assert!((1..=MAX_BLOCKS).contains(&b), "N={n}");
            assert_eq!(block_cells(n, 0).start, 0);
            assert_eq!(block_cells(n, b - 1).end, n * n);
            for i in [0, n * n / 2, n * n - 1] {
                assert!(block_cells(n, block_of(n, i)).contains(&i));
            }
        }
        assert_eq!(blocks_of(16), 1);
        assert_eq!(blocks_of(64), 16);
        assert_eq!(blocks_of(128), 64);
    }

    #[test]
    fn the_reach_table_bounds_every_kernel_entry_but_the_source() {
        for n in [16, 20, 64] {
            let mut s = 3u64;
            let g = table(n, &mut s);
            let layout = KernelLayout::for_size(n, &g);
            for j in [0, 7, n * n / 2 + 3, n * n - 1] {
                for (b, &r) in layout.reach(j).iter().enumerate() {
                    let want = block_cells(n, b)
                        .filter(|&i| i != j)
                        .map(|i| {
                            let dx = (i % n + n - j % n) % n;
                            let dy = (i / n + n - j / n) % n;
                            g[dy * n + dx].abs()
                        })
                        .fold(0f32, f32::max);
                    assert_eq!(r, want, "N={n} j={j} b={b}");
                }
            }
        }
    }
}
