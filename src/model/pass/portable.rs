//! The slip pass in plain Rust: the reference every explicit variant is tested against, and the
//! fallback on processors (or lattice sizes) without one.

use super::{Lazy, Pass};
use crate::model::fixed::term;

/// The lowest index in `cells` (a run of rows of the lattice, `lo` its first cell) where the
/// value `f(i)` equals `v`.
#[inline]
fn first_where(lo: usize, hi: usize, v: i64, f: impl Fn(usize) -> i64) -> usize {
    (lo..hi).find(|&i| f(i) == v).unwrap_or(lo)
}

/// Runs `p` (see [`Pass`]): every cell's lane loses its term, the lead minimum is exact, the
/// trailing minimum is taken over the flagged blocks only, whose exact minima go to
/// `block_min`.
pub(super) fn run(p: Pass<'_>, block_min: &mut [i64]) -> Lazy {
    let n = p.n;
    let blocks = n.div_ceil(p.rows_per_block);
    let mut out = Lazy::NONE;
    let runs = p.runs;
    let contiguous = runs.contiguous();
    let mut r = runs.shift % n;
    for (b, bmin) in block_min.iter_mut().enumerate().take(blocks) {
        let flagged = p.need >> b & 1 == 1;
        let y0 = b * p.rows_per_block;
        let y1 = (y0 + p.rows_per_block).min(n);
        let (mut bl, mut bt) = (i32::MAX, i32::MAX);
        // One run: cells at..at + len against kernel values off..off + len.
        let mut run = |at: usize, off: usize, len: usize| {
            let g = &p.g[off..off + len];
            let lead = &mut p.lead[at..at + len];
            for (x, &gv) in lead.iter_mut().zip(g) {
                *x = x.wrapping_sub(term(gv, p.d));
            }
            // Lane-wise minima over fixed groups of 8, so that the reductions vectorize.
            let mut ml = [i32::MAX; 8];
            let mut mt = [i32::MAX; 8];
            let (chunks, tail) = lead.split_at(len / 8 * 8);
            let wrow = &p.w[at..at + len];
            for (c, xs) in chunks.chunks_exact(8).enumerate() {
                for k in 0..8 {
                    ml[k] = ml[k].min(xs[k]);
                }
                if flagged {
                    let ws = &wrow[c * 8..c * 8 + 8];
                    for k in 0..8 {
                        mt[k] = mt[k].min(ws[k].wrapping_sub(xs[k]));
                    }
                }
            }
            for (k, &x) in tail.iter().enumerate() {
                ml[0] = ml[0].min(x);
                if flagged {
                    mt[0] = mt[0].min(wrow[chunks.len() + k].wrapping_sub(x));
                }
            }
            bl = bl.min(ml.into_iter().fold(i32::MAX, i32::min));
            bt = bt.min(mt.into_iter().fold(i32::MAX, i32::min));
        };
        if contiguous {
            run(y0 * n, runs.first + y0 * n, (y1 - y0) * n);
        } else {
            for iy in y0..y1 {
                run(iy * n, runs.offset(r), n);
                r += 1;
                if r == n {
                    r = 0;
                }
            }
        }
        let (lo, hi) = (y0 * n, y1 * n);
        if (bl as i64) < out.lead {
            let v = bl as i64;
            out.lead = v;
            out.lead_idx = first_where(lo, hi, v, |i| p.lead[i] as i64);
        }
        if flagged {
            let v = bt as i64;
            *bmin = v;
            if v < out.trail {
                out.trail = v;
                out.trail_idx = first_where(lo, hi, v, |i| p.w[i].wrapping_sub(p.lead[i]) as i64);
            }
        }
    }
    // Like the explicit variants, which do not locate it there (but for the AVX2 pass at
    // N = 16, which locates it at no cost).
    if out.trail >= p.locate_below {
        out.trail_idx = usize::MAX;
    }
    out
}

/// The lowest index where w − lead equals `v` (see `pass::first_trail`).
pub(super) fn first_trail(lead: &[i32], w: &[i32], v: i32) -> usize {
    let hit = lead
        .iter()
        .zip(w)
        .position(|(&l, &w)| w.wrapping_sub(l) == v);
    hit.expect("the value is the trailing minimum of these cells")
}

/// Σ v in 64 bits (see `pass::sum`); inlined into the explicit variants, which compile it with
/// wider vectors.
#[inline(always)]
pub(super) fn sum(v: &[i32]) -> i64 {
    v.iter().map(|&x| x as i64).sum()
}
