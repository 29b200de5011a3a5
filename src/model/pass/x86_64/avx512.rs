//! The slip pass with AVX-512 F: 16 cells per 512-bit vector.
//!
//! Per 16 cells: one `f32` multiply and one rounding conversion give the 16 terms
//! (`fixed::term`), one subtract updates the lanes, one minimum tracks the leading minimum; a
//! flagged block adds a load of w, a subtract and a minimum for the trailing one. Only lane-wise
//! minima are kept, per block; the lowest index is recovered afterwards from the first block
//! whose minima hold the value (ties go to the lowest index, as in the portable pass).

use std::arch::x86_64::*;
use std::mem::MaybeUninit;

use super::super::{Lazy, MAX_BLOCKS, Pass};

/// Cells per vector.
const W: usize = 16;

/// The 16 terms of cells at `g` (rounded half to even whatever the MXCSR mode says).
///
/// # Safety
/// 16 `f32` must be readable at `g`, and the processor must support AVX-512 F.
#[inline]
#[target_feature(enable = "avx512f")]
unsafe fn terms(g: *const f32, d: __m512) -> __m512i {
    // SAFETY: the caller guarantees 16 readable values at `g`.
    let gv = unsafe { _mm512_loadu_ps(g) };
    _mm512_cvt_roundps_epi32::<{ _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC }>(_mm512_mul_ps(
        gv, d,
    ))
}

/// Runs `p` (see [`Pass`]); the lattice side must be a multiple of 16.
///
/// # Safety
/// The processor must support AVX-512 F.
#[target_feature(enable = "avx512f")]
pub(in crate::model::pass) unsafe fn run(p: Pass<'_>, block_min: &mut [i64]) -> Lazy {
    if p.n == W && p.runs.contiguous() {
        // SAFETY: AVX-512 F is available (this function's contract).
        return unsafe { run16(p, block_min) };
    }
    let n = p.n;
    assert!(n.is_multiple_of(W));
    let blocks = n.div_ceil(p.rows_per_block);
    assert!(blocks <= MAX_BLOCKS && block_min.len() >= blocks);
    assert!(p.lead.len() >= n * n && p.w.len() >= n * n);
    // Every kernel run stays inside the table (checked once here, so the loads below need no
    // bounds checks).
    let runs = p.runs;
    assert!(runs.end() <= p.g.len());
    let dv = _mm512_set1_ps(p.d);
    let max = _mm512_set1_epi32(i32::MAX);
    // Lane minima of each block; only the first `blocks` are written and read, so they are not
    // initialized (at N = 16 clearing them would cost more than the pass).
    let mut lanes_a = [const { MaybeUninit::<__m512i>::uninit() }; MAX_BLOCKS];
    let mut lanes_b = [const { MaybeUninit::<__m512i>::uninit() }; MAX_BLOCKS];
    let (mut ga, mut gb) = (max, max);
    let (pl, pw, pg) = (p.lead.as_mut_ptr(), p.w.as_ptr(), p.g.as_ptr());
    let contiguous = runs.contiguous();
    // Doubled rows: every run starts at the same offset s modulo 16 (first = N − jx, strides
    // of 2N), so each 16 kernel values are taken from two aligned loads by one permutation
    // instead of an unaligned load across two cache lines (`Runs::end` + 16 values are in the
    // table: `KernelLayout::new` pads it).
    let s = runs.first % W;
    let idx = _mm512_add_epi32(
        _mm512_set_epi32(15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0),
        _mm512_set1_epi32(s as i32),
    );
    if !contiguous {
        assert!(runs.end() + W <= p.g.len());
    }
    let mut r = runs.shift % n;
    for b in 0..blocks {
        let flagged = p.need >> b & 1 == 1;
        let y0 = b * p.rows_per_block;
        let y1 = (y0 + p.rows_per_block).min(n);
        let (mut ma, mut mb) = (max, max);
        // One row of doubled rows: cells at..at + n against kernel values off..off + n, read
        // from the aligned address off − s on.
        let mut row = |at: usize, off: usize| {
            let pa = pg.wrapping_add(off - s);
            // SAFETY: off − s + n + 16 ≤ `Runs::end` + 16 ≤ the length of g (asserted above).
            let mut lo = unsafe { _mm512_loadu_ps(pa) };
            for k in (0..n).step_by(W) {
                // SAFETY: at + n ≤ n², the lengths of lead and w; the kernel loads as above.
                unsafe {
                    let hi = _mm512_loadu_ps(pa.add(k + W));
                    let t = _mm512_cvt_roundps_epi32::<
                        { _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC },
                    >(_mm512_mul_ps(
                        _mm512_permutex2var_ps(lo, idx, hi),
                        dv,
                    ));
                    lo = hi;
                    let l = _mm512_sub_epi32(_mm512_loadu_si512(pl.add(at + k) as *const _), t);
                    _mm512_storeu_si512(pl.add(at + k) as *mut _, l);
                    ma = _mm512_min_epi32(ma, l);
                    if flagged {
                        let bw =
                            _mm512_sub_epi32(_mm512_loadu_si512(pw.add(at + k) as *const _), l);
                        mb = _mm512_min_epi32(mb, bw);
                    }
                }
            }
        };
        if contiguous {
            // One run: cells at..at + len against kernel values off..off + len.
            let mut run = |at: usize, off: usize, len: usize| {
                if flagged {
                    for k in (0..len).step_by(W) {
                        // SAFETY: at + len ≤ n², the lengths of lead and w, and off + len ≤
                        // `Runs::end` ≤ the length of g (asserted above); len is a multiple of 16.
                        unsafe {
                            let t = terms(pg.add(off + k), dv);
                            let l =
                                _mm512_sub_epi32(_mm512_loadu_si512(pl.add(at + k) as *const _), t);
                            _mm512_storeu_si512(pl.add(at + k) as *mut _, l);
                            let bw =
                                _mm512_sub_epi32(_mm512_loadu_si512(pw.add(at + k) as *const _), l);
                            ma = _mm512_min_epi32(ma, l);
                            mb = _mm512_min_epi32(mb, bw);
                        }
                    }
                } else {
                    for k in (0..len).step_by(W) {
                        // SAFETY: as above, without w.
                        unsafe {
                            let t = terms(pg.add(off + k), dv);
                            let l =
                                _mm512_sub_epi32(_mm512_loadu_si512(pl.add(at + k) as *const _), t);
                            _mm512_storeu_si512(pl.add(at + k) as *mut _, l);
                            ma = _mm512_min_epi32(ma, l);
                        }
                    }
                }
            };
            run(y0 * n, runs.first + y0 * n, (y1 - y0) * n);
        } else {
            for iy in y0..y1 {
                row(iy * n, runs.offset(r));
                r += 1;
                if r == n {
                    r = 0;
                }
            }
        }
        lanes_a[b].write(ma);
        lanes_b[b].write(mb);
        ga = _mm512_min_epi32(ga, ma);
        if flagged {
            gb = _mm512_min_epi32(gb, mb);
            block_min[b] = _mm512_reduce_min_epi32(mb) as i64;
        }
    }
    // SAFETY: the loop above wrote entries 0..blocks of both arrays.
    let (lanes_a, lanes_b) = unsafe {
        (
            std::slice::from_raw_parts(lanes_a.as_ptr() as *const __m512i, blocks),
            std::slice::from_raw_parts(lanes_b.as_ptr() as *const __m512i, blocks),
        )
    };
    let mut out = Lazy::NONE;
    let lead = _mm512_reduce_min_epi32(ga);
    out.lead = lead as i64;
    // SAFETY: AVX-512 F is available (this function's contract); the slices are the lattice's.
    out.lead_idx = unsafe { first_at(p.lead, None, lanes_a, n, p.rows_per_block, lead) };
    if p.need & (u64::MAX >> (64 - blocks)) != 0 {
        let trail = _mm512_reduce_min_epi32(gb);
        out.trail = trail as i64;
        if (trail as i64) < p.locate_below {
            // SAFETY: as above.
            out.trail_idx =
                unsafe { first_at(p.lead, Some(p.w), lanes_b, n, p.rows_per_block, trail) };
        }
    }
    out
}

/// [`run`] for N = 16 on pre-shifted copies (one run of 256 values, one block): the 16 vectors
/// unrolled, no per-block arrays, and the leading minimum's cell found from the vectors still
/// in registers. At N = 16 the pass is short enough that this bookkeeping was a third of it.
///
/// # Safety
/// The processor must support AVX-512 F.
#[target_feature(enable = "avx512f")]
unsafe fn run16(p: Pass<'_>, block_min: &mut [i64]) -> Lazy {
    const CELLS: usize = W * W;
    assert!(p.n == W && p.runs.contiguous() && p.rows_per_block == W);
    assert!(p.lead.len() >= CELLS && p.w.len() >= CELLS && !block_min.is_empty());
    assert!(p.runs.first + CELLS <= p.g.len());
    let flagged = p.need & 1 == 1;
    let dv = _mm512_set1_ps(p.d);
    let (pl, pw) = (p.lead.as_mut_ptr(), p.w.as_ptr());
    // SAFETY: first + 256 ≤ the length of g (asserted above).
    let pg = unsafe { p.g.as_ptr().add(p.runs.first) };
    let mut l = [_mm512_setzero_si512(); W];
    let mut mb = _mm512_set1_epi32(i32::MAX);
    for (k, lk) in l.iter_mut().enumerate() {
        // SAFETY: 16·k + 16 ≤ 256 values of lead, w and the run of g (asserted above).
        unsafe {
            let t = terms(pg.add(k * W), dv);
            let x = _mm512_sub_epi32(_mm512_loadu_si512(pl.add(k * W) as *const _), t);
            _mm512_storeu_si512(pl.add(k * W) as *mut _, x);
            if flagged {
                let bw = _mm512_sub_epi32(_mm512_loadu_si512(pw.add(k * W) as *const _), x);
                mb = _mm512_min_epi32(mb, bw);
            }
            *lk = x;
        }
    }
    // A tree of minima (depth 4 instead of a chain of 16).
    let mut m = l;
    let mut width = W;
    while width > 1 {
        width /= 2;
        for k in 0..width {
            m[k] = _mm512_min_epi32(m[k], m[k + width]);
        }
    }
    let mut out = Lazy::NONE;
    let lead = _mm512_reduce_min_epi32(m[0]);
    out.lead = lead as i64;
    let vv = _mm512_set1_epi32(lead);
    // A plain loop: a closure would not inherit this function's target features and would be
    // called, not inlined.
    out.lead_idx = 0;
    for (k, &x) in l.iter().enumerate() {
        let hits = _mm512_cmpeq_epi32_mask(x, vv);
        if hits != 0 {
            out.lead_idx = k * W + hits.trailing_zeros() as usize;
            break;
        }
    }
    if flagged {
        let trail = _mm512_reduce_min_epi32(mb);
        out.trail = trail as i64;
        block_min[0] = trail as i64;
        if (trail as i64) < p.locate_below {
            // SAFETY: AVX-512 F is available (this function's contract).
            out.trail_idx = unsafe { first_trail(&p.lead[..CELLS], &p.w[..CELLS], trail) };
        }
    }
    out
}

/// The lowest index where the lane (or, given w, w − lane) equals `v`, given the lane minima of
/// each block: the first block whose minima hold `v`, then its first cell, 16 at a time.
///
/// # Safety
/// The processor must support AVX-512 F.
#[target_feature(enable = "avx512f")]
unsafe fn first_at(
    lead: &[i32],
    w: Option<&[i32]>,
    lanes: &[__m512i],
    n: usize,
    rows_per_block: usize,
    v: i32,
) -> usize {
    let vv = _mm512_set1_epi32(v);
    let b = lanes
        .iter()
        .position(|&l| _mm512_cmpeq_epi32_mask(l, vv) != 0)
        .unwrap_or(0);
    let lo = b * rows_per_block * n;
    let hi = ((b + 1) * rows_per_block * n).min(lead.len());
    for at in (lo..hi).step_by(W) {
        let x = &lead[at..at + W];
        // SAFETY: `x` holds 16 values.
        let mut y = unsafe { _mm512_loadu_si512(x.as_ptr() as *const _) };
        if let Some(w) = w {
            let wx = &w[at..at + W];
            // SAFETY: `wx` holds 16 values.
            let wv = unsafe { _mm512_loadu_si512(wx.as_ptr() as *const _) };
            y = _mm512_sub_epi32(wv, y);
        }
        let hits = _mm512_cmpeq_epi32_mask(y, vv);
        if hits != 0 {
            return at + hits.trailing_zeros() as usize;
        }
    }
    lo
}

/// The lowest index where w − lead equals `v` (see `pass::first_trail`), 16 cells at a time.
///
/// # Safety
/// The processor must support AVX-512 F.
#[target_feature(enable = "avx512f")]
pub(in crate::model::pass) unsafe fn first_trail(lead: &[i32], w: &[i32], v: i32) -> usize {
    assert_eq!(lead.len(), w.len());
    let vv = _mm512_set1_epi32(v);
    let whole = lead.len() / W * W;
    for at in (0..whole).step_by(W) {
        // SAFETY: at + 16 ≤ whole ≤ the length of both slices.
        let hits = unsafe {
            let l = _mm512_loadu_si512(lead.as_ptr().add(at) as *const _);
            let wv = _mm512_loadu_si512(w.as_ptr().add(at) as *const _);
            _mm512_cmpeq_epi32_mask(_mm512_sub_epi32(wv, l), vv)
        };
        if hits != 0 {
            return at + hits.trailing_zeros() as usize;
        }
    }
    whole + super::super::portable::first_trail(&lead[whole..], &w[whole..], v)
}

/// Σ v in 64 bits (see `pass::sum`): the portable loop compiled for AVX-512 F.
///
/// # Safety
/// The processor must support AVX-512 F.
#[target_feature(enable = "avx512f")]
pub(in crate::model::pass) unsafe fn sum(v: &[i32]) -> i64 {
    super::super::portable::sum(v)
}
