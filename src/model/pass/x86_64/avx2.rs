//! The slip pass with AVX2: 8 cells per 256-bit vector, the same steps as the AVX-512 pass.
//!
//! The terms are rounded by `vcvtps2dq` in the MXCSR rounding mode, which Rust code may assume
//! is the default (round half to even), the rule of `fixed::term`.

use std::arch::asm;
use std::arch::x86_64::*;
use std::mem::MaybeUninit;

use super::super::{Lazy, MAX_BLOCKS, Pass};

/// Cells per vector.
const W: usize = 8;

/// `$m!(0)` to `$m!(7)`: the 8 groups of 4 vectors of an N = 16 sweep, as straight-line code.
macro_rules! each_group {
    ($m:ident) => {
        $m!(0);
        $m!(1);
        $m!(2);
        $m!(3);
        $m!(4);
        $m!(5);
        $m!(6);
        $m!(7);
    };
}

/// The 8 terms of cells at `g`.
///
/// # Safety
/// 8 `f32` must be readable at `g`, and the processor must support AVX2.
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn terms(g: *const f32, d: __m256) -> __m256i {
    // SAFETY: the caller guarantees 8 readable values at `g`.
    let gv = unsafe { _mm256_loadu_ps(g) };
    _mm256_cvtps_epi32(_mm256_mul_ps(gv, d))
}

/// The smallest of the 8 lanes.
#[inline]
#[target_feature(enable = "avx2")]
fn reduce_min(v: __m256i) -> i32 {
    let m = _mm_min_epi32(_mm256_castsi256_si128(v), _mm256_extracti128_si256::<1>(v));
    let m = _mm_min_epi32(m, _mm_shuffle_epi32::<0b01_00_11_10>(m));
    let m = _mm_min_epi32(m, _mm_shuffle_epi32::<0b10_11_00_01>(m));
    _mm_cvtsi128_si32(m)
}

/// Runs `p` (see [`Pass`]); the lattice side must be a multiple of 8.
///
/// # Safety
/// The processor must support AVX2.
#[target_feature(enable = "avx2")]
pub(in crate::model::pass) unsafe fn run(p: Pass<'_>, block_min: &mut [i64]) -> Lazy {
    let n = p.n;
    if n == 2 * W && p.runs.contiguous() && p.rows_per_block == n {
        let g = &p.g[p.runs.first..];
        return if p.need & 1 == 1 {
            // SAFETY: AVX2 is available (this function's contract).
            unsafe { run16::<true>(p.lead, p.w, g, p.d, block_min) }
        } else {
            // SAFETY: as above.
            unsafe { run16::<false>(p.lead, p.w, g, p.d, block_min) }
        };
    }
    assert!(n.is_multiple_of(W));
    let blocks = n.div_ceil(p.rows_per_block);
    assert!(blocks <= MAX_BLOCKS && block_min.len() >= blocks);
    assert!(p.lead.len() >= n * n && p.w.len() >= n * n);
    // Every kernel run stays inside the table (checked once here, so the loads below need no
    // bounds checks).
    let runs = p.runs;
    assert!(runs.end() <= p.g.len());
    let dv = _mm256_set1_ps(p.d);
    let max = _mm256_set1_epi32(i32::MAX);
    // Lane minima of each block; only the first `blocks` are written and read, so they are not
    // initialized (at N = 16 clearing them would cost more than the pass).
    let mut lanes_a = [const { MaybeUninit::<__m256i>::uninit() }; MAX_BLOCKS];
    let mut lanes_b = [const { MaybeUninit::<__m256i>::uninit() }; MAX_BLOCKS];
    let (mut ga, mut gb) = (max, max);
    let (pl, pw, pg) = (p.lead.as_mut_ptr(), p.w.as_ptr(), p.g.as_ptr());
    let contiguous = runs.contiguous();
    let mut r = runs.shift % n;
    for b in 0..blocks {
        let flagged = p.need >> b & 1 == 1;
        let y0 = b * p.rows_per_block;
        let y1 = (y0 + p.rows_per_block).min(n);
        let (mut ma, mut mb) = (max, max);
        // One run: cells at..at + len against kernel values off..off + len.
        let mut run = |at: usize, off: usize, len: usize| {
            if flagged {
                for k in (0..len).step_by(W) {
                    // SAFETY: at + len ≤ n², the lengths of lead and w, and off + len ≤
                    // `Runs::end` ≤ the length of g (asserted above); len is a multiple of 8.
                    unsafe {
                        let t = terms(pg.add(off + k), dv);
                        let l = _mm256_sub_epi32(
                            _mm256_loadu_si256(pl.add(at + k) as *const __m256i),
                            t,
                        );
                        _mm256_storeu_si256(pl.add(at + k) as *mut __m256i, l);
                        let bw = _mm256_sub_epi32(
                            _mm256_loadu_si256(pw.add(at + k) as *const __m256i),
                            l,
                        );
                        ma = _mm256_min_epi32(ma, l);
                        mb = _mm256_min_epi32(mb, bw);
                    }
                }
            } else {
                for k in (0..len).step_by(W) {
                    // SAFETY: as above, without w.
                    unsafe {
                        let t = terms(pg.add(off + k), dv);
                        let l = _mm256_sub_epi32(
                            _mm256_loadu_si256(pl.add(at + k) as *const __m256i),
                            t,
                        );
                        _mm256_storeu_si256(pl.add(at + k) as *mut __m256i, l);
                        ma = _mm256_min_epi32(ma, l);
                    }
                }
            }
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
        lanes_a[b].write(ma);
        lanes_b[b].write(mb);
        ga = _mm256_min_epi32(ga, ma);
        if flagged {
            gb = _mm256_min_epi32(gb, mb);
            block_min[b] = reduce_min(mb) as i64;
        }
    }
    // SAFETY: the loop above wrote entries 0..blocks of both arrays.
    let (lanes_a, lanes_b) = unsafe {
        (
            std::slice::from_raw_parts(lanes_a.as_ptr() as *const __m256i, blocks),
            std::slice::from_raw_parts(lanes_b.as_ptr() as *const __m256i, blocks),
        )
    };
    let mut out = Lazy::NONE;
    let lead = reduce_min(ga);
    out.lead = lead as i64;
    // SAFETY: AVX2 is available (this function's contract); the slices are the lattice's.
    out.lead_idx = unsafe { first_at(p.lead, None, lanes_a, n, p.rows_per_block, lead) };
    if p.need & (u64::MAX >> (64 - blocks)) != 0 {
        let trail = reduce_min(gb);
        out.trail = trail as i64;
        if (trail as i64) < p.locate_below {
            // SAFETY: as above.
            out.trail_idx =
                unsafe { first_at(p.lead, Some(p.w), lanes_b, n, p.rows_per_block, trail) };
        }
    }
    out
}

/// [`run`] for N = 16 on pre-shifted copies (one run of 256 values `g`, one block), with the
/// block flagged or not (`FLAGGED`).
///
/// Branch-free, in groups of 4 vectors (32 cells): each lane keeps its running minimum and the
/// first group where it was met (a strict compare and a blend per group, not per vector); after
/// the sweep the first group that holds the overall minimum, in any lane, is read back from the
/// lanes just written and its lowest cell with that value is the located minimum ([`locate`]).
/// Both minima come out located without a second sweep with an unpredictable exit: at N = 16 that
/// sweep cost more than the update itself, and a trailing minimum the pass left unlocated was
/// searched for again by the driving loop at nearly every backward trigger. The trailing index
/// is therefore returned whatever `locate_below` says (see [`Lazy`]).
///
/// `KernelLayout::pass` calls it directly for the engine's glasses at N = 16, whose blocks are
/// always flagged: that sweep is [`sweep16`], written in assembly; the unflagged one (the
/// lazy pass's, which the engine does not choose at N = 16) stays in intrinsics.
///
/// # Safety
/// The processor must support AVX2.
#[target_feature(enable = "avx2")]
#[inline]
pub(in crate::model::pass) unsafe fn run16<const FLAGGED: bool>(
    lead: &mut [i32],
    w: &[i32],
    g: &[f32],
    d: f32,
    block_min: &mut [i64],
) -> Lazy {
    const CELLS: usize = CELLS16;
    assert!(lead.len() >= CELLS && w.len() >= CELLS && g.len() >= CELLS && !block_min.is_empty());
    let dv = _mm256_set1_ps(d);
    let (pl, pw, pg) = (lead.as_mut_ptr(), w.as_ptr(), g.as_ptr());
    let max = _mm256_set1_epi32(i32::MAX);
    // A lane whose values are all i32::MAX meets its minimum in the first group, hence 0.
    let zero = _mm256_setzero_si256();
    let (mut ma, mut ia) = (max, zero);
    if FLAGGED {
        // The engine's pass (a flagged block is the exact trailing minimum): written by hand.
        // SAFETY: 256 values of lead, w and g (asserted above); AVX2 is available.
        let (ma, ia, mb, ib) = unsafe { sweep16(pl, pw, pg, _mm256_set1_ps(-d)) };
        // SAFETY: as above.
        return unsafe { finish16::<true>(ma, ia, mb, ib, pl, pw, block_min) };
    }
    // Straight-line code, the 8 groups written out: with a loop around the vectors N = 16
    // cycling was about 5 % slower (alternating runs, medians of 11 and 15). Each group's
    // minimum is taken vector by vector as the lanes are written, so that few vectors are live
    // at a time.
    macro_rules! group {
        ($g:expr) => {{
            let at = $g * GROUP;
            // SAFETY: at + 32 ≤ 256 values of lead and the run of g (asserted above).
            let gx = unsafe {
                let mut gx = max;
                for k in 0..4 {
                    let c = at + k * W;
                    let t = terms(pg.add(c), dv);
                    let x = _mm256_sub_epi32(_mm256_loadu_si256(pl.add(c) as *const __m256i), t);
                    _mm256_storeu_si256(pl.add(c) as *mut __m256i, x);
                    gx = _mm256_min_epi32(gx, x);
                }
                gx
            };
            let id = _mm256_set1_epi32(at as i32);
            // Strictly below: an equal value in a later group keeps the earlier group.
            let lt = _mm256_cmpgt_epi32(ma, gx);
            ma = _mm256_min_epi32(ma, gx);
            ia = _mm256_blendv_epi8(ia, id, lt);
        }};
    }
    each_group!(group);
    // SAFETY: as above.
    unsafe { finish16::<false>(ma, ia, max, zero, pl, pw, block_min) }
}

/// The located minima of [`run16`]'s lanes: `ma`, `ia` for the leads, and for a flagged block
/// the trailing distances' lanes `mb`, `ib` (minima of w − lead, first groups).
///
/// # Safety
/// The processor must support AVX2; 256 values must be readable at `pl` and `pw`.
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn finish16<const FLAGGED: bool>(
    ma: __m256i,
    ia: __m256i,
    mb: __m256i,
    ib: __m256i,
    pl: *const i32,
    pw: *const i32,
    block_min: &mut [i64],
) -> Lazy {
    let mut out = Lazy::NONE;
    // SAFETY: lead and w hold 256 values (the caller's guarantee); AVX2 is available.
    unsafe {
        let (lead, lead_idx) = locate(ma, ia, pl, None);
        out.lead = lead as i64;
        out.lead_idx = lead_idx;
        if FLAGGED {
            let (trail, trail_idx) = locate(mb, ib, pl, Some(pw));
            out.trail = trail as i64;
            out.trail_idx = trail_idx;
            block_min[0] = trail as i64;
        }
    }
    out
}

/// The flagged sweep of [`run16`] as written by hand: lanes at `pl` gain the terms of `g`
/// times −d (`nd`, broadcast), and each lane keeps its minimum lead and first group (`ma`,
/// `ia`) and its maximum of lead − w and first group (`mb`, `ib`, see below).
///
/// The values of the intrinsics it replaced (the unflagged sweep's, plus the trailing side),
/// in fewer instructions: compiled, that sweep spilled about 13 vectors per pass to the stack
/// and reloaded them (the scheduler hoisted the lane updates above the minima), and the loads
/// of lead and w, which the intrinsics subtract from, could not fold into the arithmetic.
/// Here the terms are negated in the product, lead + round(g·(−d)) = lead − round(g·d) exactly
/// (IEEE products and `vcvtps2dq`'s ties-to-even rounding are odd in d; an out-of-range
/// product converts to i32::MIN for either sign, and lead ± i32::MIN agree in wrapping
/// arithmetic), so the lead's load folds into the addition; and the trailing side keeps the
/// maximum of lead − w (its load folds too), whose negation is the minimum of w − lead: every
/// lane and width is within ±2³⁰ (`fixed`'s bounds), so neither overflows. Seven instructions
/// per vector instead of nine, and no spills.
///
/// # Safety
/// The processor must support AVX2; 256 values must be readable at `pg` and `pw` and
/// writable at `pl`.
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn sweep16(
    pl: *mut i32,
    pw: *const i32,
    pg: *const f32,
    nd: __m256,
) -> (__m256i, __m256i, __m256i, __m256i) {
    let zero = _mm256_setzero_si256();
    let (mut ma, mut ia) = (_mm256_set1_epi32(i32::MAX), zero);
    // The maximum of lead − w starts below every reachable value (−(w − lead) > i32::MIN).
    let (mut mb, mut ib) = (_mm256_set1_epi32(i32::MIN), zero);
    macro_rules! group {
        ($g:literal) => {
            let id = _mm256_set1_epi32($g * GROUP as i32);
            // SAFETY: the group's 32 values lie inside the 256 the caller guarantees; the
            // block reads g and w, and reads and writes lead, only there.
            unsafe {
                asm!(
                    "vmulps {gx}, {nd}, ymmword ptr [{g} + {o0}]",
                    "vcvtps2dq {gx}, {gx}",
                    "vpaddd {gx}, {gx}, ymmword ptr [{l} + {o0}]",
                    "vmovdqu ymmword ptr [{l} + {o0}], {gx}",
                    "vpsubd {gy}, {gx}, ymmword ptr [{w} + {o0}]",
                    "vmulps {x1}, {nd}, ymmword ptr [{g} + {o1}]",
                    "vcvtps2dq {x1}, {x1}",
                    "vpaddd {x1}, {x1}, ymmword ptr [{l} + {o1}]",
                    "vmovdqu ymmword ptr [{l} + {o1}], {x1}",
                    "vpsubd {y1}, {x1}, ymmword ptr [{w} + {o1}]",
                    "vpminsd {gx}, {gx}, {x1}",
                    "vpmaxsd {gy}, {gy}, {y1}",
                    "vmulps {x2}, {nd}, ymmword ptr [{g} + {o2}]",
                    "vcvtps2dq {x2}, {x2}",
                    "vpaddd {x2}, {x2}, ymmword ptr [{l} + {o2}]",
                    "vmovdqu ymmword ptr [{l} + {o2}], {x2}",
                    "vpsubd {y2}, {x2}, ymmword ptr [{w} + {o2}]",
                    "vpminsd {gx}, {gx}, {x2}",
                    "vpmaxsd {gy}, {gy}, {y2}",
                    "vmulps {x1}, {nd}, ymmword ptr [{g} + {o3}]",
                    "vcvtps2dq {x1}, {x1}",
                    "vpaddd {x1}, {x1}, ymmword ptr [{l} + {o3}]",
                    "vmovdqu ymmword ptr [{l} + {o3}], {x1}",
                    "vpsubd {y1}, {x1}, ymmword ptr [{w} + {o3}]",
                    "vpminsd {gx}, {gx}, {x1}",
                    "vpmaxsd {gy}, {gy}, {y1}",
                    "vpcmpgtd {lt}, {ma}, {gx}",
                    "vpminsd {ma}, {ma}, {gx}",
                    "vpblendvb {ia}, {ia}, {id}, {lt}",
                    "vpcmpgtd {lt}, {gy}, {mb}",
                    "vpmaxsd {mb}, {mb}, {gy}",
                    "vpblendvb {ib}, {ib}, {id}, {lt}",
                    g = in(reg) pg,
                    l = in(reg) pl,
                    w = in(reg) pw,
                    nd = in(ymm_reg) nd,
                    id = in(ymm_reg) id,
                    ma = inout(ymm_reg) ma,
                    ia = inout(ymm_reg) ia,
                    mb = inout(ymm_reg) mb,
                    ib = inout(ymm_reg) ib,
                    gx = out(ymm_reg) _,
                    gy = out(ymm_reg) _,
                    x1 = out(ymm_reg) _,
                    y1 = out(ymm_reg) _,
                    x2 = out(ymm_reg) _,
                    y2 = out(ymm_reg) _,
                    lt = out(ymm_reg) _,
                    o0 = const $g * GROUP * 4,
                    o1 = const ($g * GROUP + W) * 4,
                    o2 = const ($g * GROUP + 2 * W) * 4,
                    o3 = const ($g * GROUP + 3 * W) * 4,
                    options(nostack, preserves_flags),
                );
            }
        };
    }
    each_group!(group);
    // The trailing lanes as minima of w − lead.
    (ma, ia, _mm256_sub_epi32(zero, mb), ib)
}

/// Cells per group of [`run16`].
const GROUP: usize = 4 * W;

/// The smallest value over the lanes of `m` and the lowest cell that holds it, given in `g` the
/// first cell of the first group where each lane met its minimum: the first group that holds
/// the overall minimum is the lowest of those among the lanes whose minimum it is, and the cell
/// is the lowest one in that group with the value (read from the lanes, or w − lanes).
///
/// # Safety
/// The processor must support AVX2; 256 values must be readable at `lead` (and `w`).
#[inline]
#[target_feature(enable = "avx2")]
unsafe fn locate(m: __m256i, g: __m256i, lead: *const i32, w: Option<*const i32>) -> (i32, usize) {
    // One reduction of 64-bit keys (value, group start), compared as signed integers, so
    // lexicographically (the starts are below 2³¹): the smallest value and, among the lanes
    // that hold it, the first group. Shorter than a reduction of the values followed by one of
    // the groups, and it sits on the chain from pass to pass.
    let min64 = |a: __m256i, b: __m256i| _mm256_blendv_epi8(a, b, _mm256_cmpgt_epi64(a, b));
    let keys = min64(_mm256_unpacklo_epi32(g, m), _mm256_unpackhi_epi32(g, m));
    let keys = min64(keys, _mm256_permute2x128_si256::<1>(keys, keys));
    let keys = min64(keys, _mm256_shuffle_epi32::<0b01_00_11_10>(keys));
    let key = _mm_cvtsi128_si64(_mm256_castsi256_si128(keys));
    let v = (key >> 32) as i32;
    // The value in every lane, without a round trip through a general register.
    let vv = _mm256_shuffle_epi32::<0b01_01_01_01>(keys);
    // Every lane holds a group start, a multiple of 32 below 256, so the mask changes nothing
    // but keeps the loads below in bounds for any input.
    let at = key as u32 as usize & (CELLS16 - GROUP);
    let mut hits = 0u32;
    for k in 0..4 {
        // SAFETY: at + 32 ≤ 256 values at lead and w (the caller's guarantee).
        let x = unsafe {
            let x = _mm256_loadu_si256(lead.add(at + k * W) as *const __m256i);
            match w {
                Some(w) => {
                    _mm256_sub_epi32(_mm256_loadu_si256(w.add(at + k * W) as *const __m256i), x)
                }
                None => x,
            }
        };
        let e = _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpeq_epi32(x, vv))) as u32;
        hits |= e << (k * W);
    }
    (v, at + hits.trailing_zeros().min(GROUP as u32 - 1) as usize)
}

/// Cells at N = 16.
const CELLS16: usize = 256;

/// The lowest index where the lane (or, given w, w − lane) equals `v`, given the lane minima of
/// each block: the first block whose minima hold `v`, then its first cell, 8 at a time.
///
/// # Safety
/// The processor must support AVX2.
#[target_feature(enable = "avx2")]
unsafe fn first_at(
    lead: &[i32],
    w: Option<&[i32]>,
    lanes: &[__m256i],
    n: usize,
    rows_per_block: usize,
    v: i32,
) -> usize {
    let vv = _mm256_set1_epi32(v);
    let b = lanes
        .iter()
        .position(|&l| _mm256_movemask_epi8(_mm256_cmpeq_epi32(l, vv)) != 0)
        .unwrap_or(0);
    let lo = b * rows_per_block * n;
    let hi = ((b + 1) * rows_per_block * n).min(lead.len());
    for at in (lo..hi).step_by(W) {
        let x = &lead[at..at + W];
        // SAFETY: `x` holds 8 values.
        let mut y = unsafe { _mm256_loadu_si256(x.as_ptr() as *const __m256i) };
        if let Some(w) = w {
            let wx = &w[at..at + W];
            // SAFETY: `wx` holds 8 values.
            let wv = unsafe { _mm256_loadu_si256(wx.as_ptr() as *const __m256i) };
            y = _mm256_sub_epi32(wv, y);
        }
        let hits = _mm256_movemask_epi8(_mm256_cmpeq_epi32(y, vv)) as u32;
        if hits != 0 {
            return at + hits.trailing_zeros() as usize / 4;
        }
    }
    lo
}

/// The lowest index where w − lead equals `v` (see `pass::first_trail`), 8 cells at a time.
///
/// # Safety
/// The processor must support AVX2.
#[target_feature(enable = "avx2")]
pub(in crate::model::pass) unsafe fn first_trail(lead: &[i32], w: &[i32], v: i32) -> usize {
    assert_eq!(lead.len(), w.len());
    let vv = _mm256_set1_epi32(v);
    let whole = lead.len() / W * W;
    for at in (0..whole).step_by(W) {
        // SAFETY: at + 8 ≤ whole ≤ the length of both slices.
        let hits = unsafe {
            let l = _mm256_loadu_si256(lead.as_ptr().add(at) as *const __m256i);
            let wv = _mm256_loadu_si256(w.as_ptr().add(at) as *const __m256i);
            _mm256_movemask_epi8(_mm256_cmpeq_epi32(_mm256_sub_epi32(wv, l), vv)) as u32
        };
        if hits != 0 {
            return at + hits.trailing_zeros() as usize / 4;
        }
    }
    whole + super::super::portable::first_trail(&lead[whole..], &w[whole..], v)
}

/// Σ v in 64 bits (see `pass::sum`): the portable loop compiled for AVX2.
///
/// # Safety
/// The processor must support AVX2.
#[target_feature(enable = "avx2")]
pub(in crate::model::pass) unsafe fn sum(v: &[i32]) -> i64 {
    super::super::portable::sum(v)
}
