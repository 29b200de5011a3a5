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
    let mut r = p.shift % n;
    for b in 0..blocks {
        let flagged = p.need >> b & 1 == 1;
        let y0 = b * p.rows_per_block;
        let y1 = (y0 + p.rows_per_block).min(n);
        let (mut bl, mut bt) = (i32::MAX, i32::MAX);
        for iy in y0..y1 {
            let off = p.first + r * p.stride;
            r += 1;
            if r == n {
                r = 0;
            }
            let g = &p.g[off..off + n];
            let lead = &mut p.lead[iy * n..iy * n + n];
            for (x, &gv) in lead.iter_mut().zip(g) {
                *x = x.wrapping_sub(term(gv, p.d));
            }
            bl = bl.min(lead.iter().fold(i32::MAX, |m, &x| m.min(x)));
            if flagged {
                let w = &p.w[iy * n..iy * n + n];
                let m = lead
                    .iter()
                    .zip(w)
                    .fold(i32::MAX, |m, (&x, &wv)| m.min(wv.wrapping_sub(x)));
                bt = bt.min(m);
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
            block_min[b] = v;
            if v < out.trail {
                out.trail = v;
                out.trail_idx = first_where(lo, hi, v, |i| p.w[i].wrapping_sub(p.lead[i]) as i64);
            }
        }
    }
    out
}
