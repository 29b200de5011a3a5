//! The one pass every slip needs: add the slip's stress to all N² cells and find, in the same
//! sweep, the weakest cell in each direction.
//!
//! The engine keeps, per cell, the distance to the forward threshold at zero applied strain,
//! a_i = σ⁺_i − s_i (s_i the stress at ε = 0), and the width of the elastic branch,
//! w_i = σ⁺_i + σ⁻_i, so the backward distance is b_i = σ⁻_i + s_i = w_i − a_i, x⁺_i = a_i − e
//! and x⁻_i = b_i + e. A slip of amplitude d at cell j adds d·G(r_i − r_j) to s_i: a_i −= d·G,
//! and w changes only at the slipping cell (a new branch). The minima of a and b give the next
//! instability in both directions.
//!
//! Why w and not b: w is read-only in the pass, so a pass writes one array instead of two. At
//! N = 64 the state no longer fits in L1 and the write-back of the second array cost about a
//! third of the pass.
//!
//! Each cell receives the term `fixed::term(G(r_i − r_j), d)`: the kernel value times the
//! amplitude in `f32`, rounded half to even to an integer. IEEE 754 makes the product the same
//! on every machine and every variant rounds it the same way (the explicit ones with
//! `vcvtps2dq` in the default rounding mode, the portable one with `fixed::round_half_even`),
//! so all agree bit for bit (tested against the portable reference).
//!
//! Speed (measured in README, "Speed"): the kernel row for cell j is one contiguous slice
//! (tables pre-shifted by column), the minimum is taken lane-wise over blocks of 64 cells so
//! LLVM can vectorize it, and the argmin is recovered by rescanning only the winning block.
//! AVX2 and AVX-512 have explicit versions that keep lane-wise (value, index) minima instead;
//! the variant is picked at run time.
//!
//! The lazy pass ([`KernelLayout::apply_lazy`]) is the same update with the minimum of b taken
//! only over flagged blocks of cells; `trail` decides which blocks need it and why the result
//! stays exact.

use super::fixed::{piece_limit, pieces, term};
use super::trail::{LAZY_BLOCK, blocks_of, reach_table};

/// The weakest cell in each direction after a pass: min over i of a_i and of b_i, with the
/// lowest index among ties.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Minima {
    /// min_i a_i.
    pub a: i64,
    /// Its lowest index.
    pub a_idx: usize,
    /// min_i b_i.
    pub b: i64,
    /// Its lowest index.
    pub b_idx: usize,
}

impl Minima {
    const NONE: Minima = Minima {
        a: i64::MAX,
        a_idx: usize::MAX,
        b: i64::MAX,
        b_idx: usize::MAX,
    };

    /// Merges the minima of a later segment that starts at `offset` (earlier wins ties).
    #[inline]
    pub fn merge(&mut self, other: Minima, offset: usize) {
        if other.a < self.a {
            self.a = other.a;
            self.a_idx = other.a_idx + offset;
        }
        if other.b < self.b {
            self.b = other.b;
            self.b_idx = other.b_idx + offset;
        }
    }
}

const BLOCK: usize = 64;
const LANES: usize = 8;

#[inline(always)]
fn update_block(a: &mut [i64; BLOCK], w: &[i64; BLOCK], g: &[f32; BLOCK], d: f32) -> (i64, i64) {
    for k in 0..BLOCK {
        a[k] = a[k].wrapping_sub(term(g[k], d) as i64);
    }
    // Lane-wise running minima over the fixed-size block, re-read from L1: this form
    // vectorizes (a fused update-and-reduce loop did not).
    let mut ma = [i64::MAX; LANES];
    let mut mb = [i64::MAX; LANES];
    for c in 0..BLOCK / LANES {
        for k in 0..LANES {
            let i = c * LANES + k;
            ma[k] = ma[k].min(a[i]);
            mb[k] = mb[k].min(w[i].wrapping_sub(a[i]));
        }
    }
    let mut ra = ma[0];
    let mut rb = mb[0];
    for k in 1..LANES {
        ra = ra.min(ma[k]);
        rb = rb.min(mb[k]);
    }
    (ra, rb)
}

#[inline(always)]
fn first_index_of(x: &[i64], v: i64) -> usize {
    x.iter().position(|&y| y == v).unwrap_or(0)
}

/// The first index where b = w − a equals `v`.
#[inline(always)]
fn first_index_of_b(a: &[i64], w: &[i64], v: i64) -> usize {
    a.iter()
        .zip(w)
        .position(|(&x, &y)| y.wrapping_sub(x) == v)
        .unwrap_or(0)
}

#[inline(always)]
fn segment_body(a: &mut [i64], w: &[i64], g: &[f32], d: f32) -> Minima {
    let len = a.len();
    let w = &w[..len];
    let g = &g[..len];
    let mut best_a = (i64::MAX, 0usize);
    let mut best_b = (i64::MAX, 0usize);
    let full = len / BLOCK * BLOCK;
    let mut start = 0;
    while start < full {
        let ab: &mut [i64; BLOCK] = (&mut a[start..start + BLOCK]).try_into().unwrap();
        let wb: &[i64; BLOCK] = (&w[start..start + BLOCK]).try_into().unwrap();
        let gb: &[f32; BLOCK] = (&g[start..start + BLOCK]).try_into().unwrap();
        let (ma, mb) = update_block(ab, wb, gb, d);
        if ma < best_a.0 {
            best_a = (ma, start);
        }
        if mb < best_b.0 {
            best_b = (mb, start);
        }
        start += BLOCK;
    }
    // The tail (N² not a multiple of 64): plain code, and its own "block".
    if full < len {
        let mut ma = i64::MAX;
        let mut mb = i64::MAX;
        for k in full..len {
            a[k] = a[k].wrapping_sub(term(g[k], d) as i64);
            ma = ma.min(a[k]);
            mb = mb.min(w[k].wrapping_sub(a[k]));
        }
        if ma < best_a.0 {
            best_a = (ma, full);
        }
        if mb < best_b.0 {
            best_b = (mb, full);
        }
    }
    let ea = (best_a.1 + BLOCK).min(len);
    let eb = (best_b.1 + BLOCK).min(len);
    Minima {
        a: best_a.0,
        a_idx: best_a.1 + first_index_of(&a[best_a.1..ea], best_a.0),
        b: best_b.0,
        b_idx: best_b.1 + first_index_of_b(&a[best_b.1..eb], &w[best_b.1..eb], best_b.0),
    }
}

fn segment_portable(a: &mut [i64], w: &[i64], g: &[f32], d: f32) -> Minima {
    segment_body(a, w, g, d)
}

#[inline(always)]
fn reduce_lanes(vals: &[i64], idxs: &[i64], best: &mut (i64, usize)) {
    for (&v, &i) in vals.iter().zip(idxs) {
        let i = i as usize;
        if v < best.0 || (v == best.0 && i < best.1) {
            *best = (v, i);
        }
    }
}

#[inline(always)]
fn scalar_tail(
    a: &mut [i64],
    w: &[i64],
    g: &[f32],
    d: f32,
    from: usize,
    ba: &mut (i64, usize),
    bb: &mut (i64, usize),
) {
    for k in from..a.len() {
        a[k] = a[k].wrapping_sub(term(g[k], d) as i64);
        let b = w[k].wrapping_sub(a[k]);
        if a[k] < ba.0 {
            *ba = (a[k], k);
        }
        if b < bb.0 {
            *bb = (b, k);
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn segment_avx2(a: &mut [i64], w: &[i64], g: &[f32], d: f32) -> Minima {
    use std::arch::x86_64::*;
    let len = a.len();
    assert!(w.len() >= len && g.len() >= len);
    let full = len / 8 * 8;
    let dv = _mm256_set1_ps(d);
    let max = _mm256_set1_epi64x(i64::MAX);
    let (mut ma0, mut ma1, mut mb0, mut mb1) = (max, max, max, max);
    let zero = _mm256_setzero_si256();
    let (mut ia0, mut ia1, mut ib0, mut ib1) = (zero, zero, zero, zero);
    let mut idx0 = _mm256_setr_epi64x(0, 1, 2, 3);
    let mut idx1 = _mm256_setr_epi64x(4, 5, 6, 7);
    let eight = _mm256_set1_epi64x(8);
    let (pa, pw, pg) = (a.as_mut_ptr(), w.as_ptr(), g.as_ptr());
    let mut i = 0;
    while i < full {
        unsafe {
            // The terms: g·d in f32, rounded half to even (the default MXCSR mode).
            let t = _mm256_cvtps_epi32(_mm256_mul_ps(_mm256_loadu_ps(pg.add(i)), dv));
            let p0 = _mm256_cvtepi32_epi64(_mm256_castsi256_si128(t));
            let p1 = _mm256_cvtepi32_epi64(_mm256_extracti128_si256::<1>(t));
            let a0 = _mm256_sub_epi64(_mm256_loadu_si256(pa.add(i) as *const __m256i), p0);
            let a1 = _mm256_sub_epi64(_mm256_loadu_si256(pa.add(i + 4) as *const __m256i), p1);
            _mm256_storeu_si256(pa.add(i) as *mut __m256i, a0);
            _mm256_storeu_si256(pa.add(i + 4) as *mut __m256i, a1);
            let b0 = _mm256_sub_epi64(_mm256_loadu_si256(pw.add(i) as *const __m256i), a0);
            let b1 = _mm256_sub_epi64(_mm256_loadu_si256(pw.add(i + 4) as *const __m256i), a1);
            let ka0 = _mm256_cmpgt_epi64(ma0, a0);
            let ka1 = _mm256_cmpgt_epi64(ma1, a1);
            let kb0 = _mm256_cmpgt_epi64(mb0, b0);
            let kb1 = _mm256_cmpgt_epi64(mb1, b1);
            ma0 = _mm256_blendv_epi8(ma0, a0, ka0);
            ma1 = _mm256_blendv_epi8(ma1, a1, ka1);
            mb0 = _mm256_blendv_epi8(mb0, b0, kb0);
            mb1 = _mm256_blendv_epi8(mb1, b1, kb1);
            ia0 = _mm256_blendv_epi8(ia0, idx0, ka0);
            ia1 = _mm256_blendv_epi8(ia1, idx1, ka1);
            ib0 = _mm256_blendv_epi8(ib0, idx0, kb0);
            ib1 = _mm256_blendv_epi8(ib1, idx1, kb1);
            idx0 = _mm256_add_epi64(idx0, eight);
            idx1 = _mm256_add_epi64(idx1, eight);
        }
        i += 8;
    }
    let mut ba = (i64::MAX, usize::MAX);
    let mut bb = (i64::MAX, usize::MAX);
    if full > 0 {
        let mut v = [0i64; 16];
        let mut x = [0i64; 16];
        unsafe {
            _mm256_storeu_si256(v.as_mut_ptr() as *mut __m256i, ma0);
            _mm256_storeu_si256(v.as_mut_ptr().add(4) as *mut __m256i, ma1);
            _mm256_storeu_si256(v.as_mut_ptr().add(8) as *mut __m256i, mb0);
            _mm256_storeu_si256(v.as_mut_ptr().add(12) as *mut __m256i, mb1);
            _mm256_storeu_si256(x.as_mut_ptr() as *mut __m256i, ia0);
            _mm256_storeu_si256(x.as_mut_ptr().add(4) as *mut __m256i, ia1);
            _mm256_storeu_si256(x.as_mut_ptr().add(8) as *mut __m256i, ib0);
            _mm256_storeu_si256(x.as_mut_ptr().add(12) as *mut __m256i, ib1);
        }
        reduce_lanes(&v[..8], &x[..8], &mut ba);
        reduce_lanes(&v[8..], &x[8..], &mut bb);
    }
    scalar_tail(a, w, g, d, full, &mut ba, &mut bb);
    Minima {
        a: ba.0,
        a_idx: ba.1,
        b: bb.0,
        b_idx: bb.1,
    }
}

/// The 16 terms `fixed::term(g, d)` of cells i..i+16 as i32 lanes: g·d in f32, rounded half to
/// even (explicitly, whatever the MXCSR mode). A macro so that it compiles inside the caller's
/// `target_feature`.
#[cfg(target_arch = "x86_64")]
macro_rules! term16 {
    ($pg:expr, $dv:expr, $i:expr) => {
        _mm512_cvt_roundps_epi32::<{ _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC }>(
            _mm512_mul_ps(_mm512_loadu_ps($pg.add($i)), $dv),
        )
    };
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn segment_avx512(a: &mut [i64], w: &[i64], g: &[f32], d: f32) -> Minima {
    use std::arch::x86_64::*;
    let len = a.len();
    assert!(w.len() >= len && g.len() >= len);
    let full = len / 16 * 16;
    let dv = _mm512_set1_ps(d);
    let max = _mm512_set1_epi64(i64::MAX);
    let (mut ma0, mut ma1, mut mb0, mut mb1) = (max, max, max, max);
    let zero = _mm512_setzero_si512();
    let (mut ia0, mut ia1, mut ib0, mut ib1) = (zero, zero, zero, zero);
    let mut idx0 = _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 6, 7);
    let mut idx1 = _mm512_setr_epi64(8, 9, 10, 11, 12, 13, 14, 15);
    let sixteen = _mm512_set1_epi64(16);
    let (pa, pw, pg) = (a.as_mut_ptr(), w.as_ptr(), g.as_ptr());
    let mut i = 0;
    while i < full {
        unsafe {
            let t = term16!(pg, dv, i);
            let p0 = _mm512_cvtepi32_epi64(_mm512_castsi512_si256(t));
            let p1 = _mm512_cvtepi32_epi64(_mm512_extracti64x4_epi64::<1>(t));
            let a0 = _mm512_sub_epi64(_mm512_loadu_si512(pa.add(i) as *const _), p0);
            let a1 = _mm512_sub_epi64(_mm512_loadu_si512(pa.add(i + 8) as *const _), p1);
            _mm512_storeu_si512(pa.add(i) as *mut _, a0);
            _mm512_storeu_si512(pa.add(i + 8) as *mut _, a1);
            let b0 = _mm512_sub_epi64(_mm512_loadu_si512(pw.add(i) as *const _), a0);
            let b1 = _mm512_sub_epi64(_mm512_loadu_si512(pw.add(i + 8) as *const _), a1);
            let ka0 = _mm512_cmplt_epi64_mask(a0, ma0);
            let ka1 = _mm512_cmplt_epi64_mask(a1, ma1);
            let kb0 = _mm512_cmplt_epi64_mask(b0, mb0);
            let kb1 = _mm512_cmplt_epi64_mask(b1, mb1);
            ma0 = _mm512_min_epi64(ma0, a0);
            ma1 = _mm512_min_epi64(ma1, a1);
            mb0 = _mm512_min_epi64(mb0, b0);
            mb1 = _mm512_min_epi64(mb1, b1);
            ia0 = _mm512_mask_mov_epi64(ia0, ka0, idx0);
            ia1 = _mm512_mask_mov_epi64(ia1, ka1, idx1);
            ib0 = _mm512_mask_mov_epi64(ib0, kb0, idx0);
            ib1 = _mm512_mask_mov_epi64(ib1, kb1, idx1);
            idx0 = _mm512_add_epi64(idx0, sixteen);
            idx1 = _mm512_add_epi64(idx1, sixteen);
        }
        i += 16;
    }
    let mut ba = (i64::MAX, usize::MAX);
    let mut bb = (i64::MAX, usize::MAX);
    if full > 0 {
        let mut v = [0i64; 32];
        let mut x = [0i64; 32];
        unsafe {
            _mm512_storeu_si512(v.as_mut_ptr() as *mut _, ma0);
            _mm512_storeu_si512(v.as_mut_ptr().add(8) as *mut _, ma1);
            _mm512_storeu_si512(v.as_mut_ptr().add(16) as *mut _, mb0);
            _mm512_storeu_si512(v.as_mut_ptr().add(24) as *mut _, mb1);
            _mm512_storeu_si512(x.as_mut_ptr() as *mut _, ia0);
            _mm512_storeu_si512(x.as_mut_ptr().add(8) as *mut _, ia1);
            _mm512_storeu_si512(x.as_mut_ptr().add(16) as *mut _, ib0);
            _mm512_storeu_si512(x.as_mut_ptr().add(24) as *mut _, ib1);
        }
        reduce_lanes(&v[..16], &x[..16], &mut ba);
        reduce_lanes(&v[16..], &x[16..], &mut bb);
    }
    scalar_tail(a, w, g, d, full, &mut ba, &mut bb);
    Minima {
        a: ba.0,
        a_idx: ba.1,
        b: bb.0,
        b_idx: bb.1,
    }
}

/// Cells per group of the paired kernel order (one 512-bit load of f32).
const PAIR_GROUP: usize = 16;
/// Cells per block of the paired AVX-512 pass: the unit whose lane minima are kept.
const PAIR_BLOCK: usize = 256;
/// Blocks in the largest lattice that uses the paired order (64×64).
const PAIR_MAX_BLOCKS: usize = SHIFTED_MAX * SHIFTED_MAX / PAIR_BLOCK;

/// Where natural position `k` (0..16) of a group sits in the paired order: cells 0..8 in the
/// low halves of the eight 64-bit lanes, cells 8..16 in the high halves, so the 16 i32 terms
/// of one 512-bit load become two 8-lane i64 vectors with shifts instead of lane-crossing
/// conversions.
#[inline(always)]
fn paired_pos(k: usize) -> usize {
    if k < 8 { 2 * k } else { 2 * (k - 8) + 1 }
}

/// The pass over a kernel slice in the paired order, for any ISA (the reference for the AVX-512
/// version and the fallback when a paired layout meets another ISA).
fn segment_paired_portable(a: &mut [i64], w: &[i64], g: &[f32], d: f32) -> Minima {
    let len = a.len();
    assert!(len.is_multiple_of(PAIR_GROUP) && w.len() >= len && g.len() >= len);
    let mut m = Minima::NONE;
    for i in 0..len {
        let grp = i / PAIR_GROUP * PAIR_GROUP;
        a[i] = a[i].wrapping_sub(term(g[grp + paired_pos(i - grp)], d) as i64);
        let b = w[i].wrapping_sub(a[i]);
        if a[i] < m.a {
            m.a = a[i];
            m.a_idx = i;
        }
        if b < m.b {
            m.b = b;
            m.b_idx = i;
        }
    }
    m
}

/// The AVX-512 pass over a paired kernel slice. Why it is faster than [`segment_avx512`]: 512-bit
/// integer ops issue on two ports only, so the count of vector ops per cell is the limit. The
/// paired order removes the widening conversions, and keeping only lane minima per block of 256
/// cells (the argmin is recovered afterwards from the winning block) removes the compare, blend
/// and index updates of a lane-wise argmin: 11 vector ops per 16 cells instead of 22.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn segment_avx512_paired(a: &mut [i64], w: &[i64], g: &[f32], d: f32) -> Minima {
    let all = u64::MAX >> (64 - a.len() / PAIR_BLOCK);
    let (lead, lead_idx, trail, trail_idx) = segment_avx512_paired_lazy(a, w, g, d, all, None);
    Minima {
        a: lead,
        a_idx: lead_idx,
        b: trail,
        b_idx: trail_idx,
    }
}

/// One group of 16 cells of the paired AVX-512 pass: a −= term(g, d) for cells i..i+16 (one
/// 512-bit vector of i32 terms, cells 0..8 in the low halves of the 64-bit lanes and 8..16 in
/// the high halves, sign-extended by shifts), stored back and returned as two vectors.
/// A macro rather than a function so that it compiles inside the caller's `target_feature`.
#[cfg(target_arch = "x86_64")]
macro_rules! paired_group {
    ($pa:expr, $pg:expr, $dv:expr, $i:expr) => {{
        let t = term16!($pg, $dv, $i);
        let p0 = _mm512_srai_epi64::<32>(_mm512_slli_epi64::<32>(t));
        let p1 = _mm512_srai_epi64::<32>(t);
        let a0 = _mm512_sub_epi64(_mm512_loadu_si512($pa.add($i) as *const _), p0);
        let a1 = _mm512_sub_epi64(_mm512_loadu_si512($pa.add($i + 8) as *const _), p1);
        _mm512_storeu_si512($pa.add($i) as *mut _, a0);
        _mm512_storeu_si512($pa.add($i + 8) as *mut _, a1);
        (a0, a1)
    }};
}

/// The paired AVX-512 pass that reads w and takes the minimum of b = w − a only in the blocks
/// flagged in `need` (see `trail`): elsewhere it updates a and its minimum alone, 7 vector ops
/// and 3 cache lines per 16 cells instead of 11 and 5. Returns (min a, its index, min b over
/// the flagged blocks, its index), with `usize::MAX` as the index when no block is flagged, and
/// writes each flagged block's exact min b to `block_min`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn segment_avx512_paired_lazy(
    a: &mut [i64],
    w: &[i64],
    g: &[f32],
    d: f32,
    need: u64,
    mut block_min: Option<&mut [i64]>,
) -> (i64, usize, i64, usize) {
    use std::arch::x86_64::*;
    let len = a.len();
    assert!(len.is_multiple_of(PAIR_BLOCK) && w.len() >= len && g.len() >= len);
    let blocks = len / PAIR_BLOCK;
    assert!(blocks <= PAIR_MAX_BLOCKS);
    let dv = _mm512_set1_ps(d);
    let max = _mm512_set1_epi64(i64::MAX);
    // Lane minima of each block; only the first `blocks` are written and read, so they are
    // not initialized (at N = 16 clearing both arrays cost more than the skipped work).
    let mut lanes_a = [std::mem::MaybeUninit::<i64>::uninit(); PAIR_MAX_BLOCKS * 8];
    let mut lanes_b = [std::mem::MaybeUninit::<i64>::uninit(); PAIR_MAX_BLOCKS * 8];
    let (mut ga, mut gb) = (max, max);
    let (pa, pw, pg) = (a.as_mut_ptr(), w.as_ptr(), g.as_ptr());
    for blk in 0..blocks {
        if need >> blk & 1 == 1 {
            let (mut ma0, mut ma1, mut mb0, mut mb1) = (max, max, max, max);
            for it in 0..PAIR_BLOCK / PAIR_GROUP {
                let i = blk * PAIR_BLOCK + it * PAIR_GROUP;
                unsafe {
                    let (a0, a1) = paired_group!(pa, pg, dv, i);
                    let b0 = _mm512_sub_epi64(_mm512_loadu_si512(pw.add(i) as *const _), a0);
                    let b1 = _mm512_sub_epi64(_mm512_loadu_si512(pw.add(i + 8) as *const _), a1);
                    ma0 = _mm512_min_epi64(ma0, a0);
                    ma1 = _mm512_min_epi64(ma1, a1);
                    mb0 = _mm512_min_epi64(mb0, b0);
                    mb1 = _mm512_min_epi64(mb1, b1);
                }
            }
            let va = _mm512_min_epi64(ma0, ma1);
            let vb = _mm512_min_epi64(mb0, mb1);
            unsafe {
                _mm512_storeu_si512(lanes_a.as_mut_ptr().add(blk * 8) as *mut _, va);
                _mm512_storeu_si512(lanes_b.as_mut_ptr().add(blk * 8) as *mut _, vb);
            }
            ga = _mm512_min_epi64(ga, va);
            gb = _mm512_min_epi64(gb, vb);
            if let Some(bm) = block_min.as_deref_mut() {
                bm[blk] = _mm512_reduce_min_epi64(vb);
            }
        } else {
            let (mut ma0, mut ma1) = (max, max);
            for it in 0..PAIR_BLOCK / PAIR_GROUP {
                let i = blk * PAIR_BLOCK + it * PAIR_GROUP;
                unsafe {
                    let (a0, a1) = paired_group!(pa, pg, dv, i);
                    ma0 = _mm512_min_epi64(ma0, a0);
                    ma1 = _mm512_min_epi64(ma1, a1);
                }
            }
            let va = _mm512_min_epi64(ma0, ma1);
            unsafe {
                _mm512_storeu_si512(lanes_a.as_mut_ptr().add(blk * 8) as *mut _, va);
                _mm512_storeu_si512(lanes_b.as_mut_ptr().add(blk * 8) as *mut _, max);
            }
            ga = _mm512_min_epi64(ga, va);
        }
    }
    // SAFETY: the loop above wrote lanes 0..blocks·8 of both arrays.
    let (lanes_a, lanes_b) = unsafe {
        (
            std::slice::from_raw_parts(lanes_a.as_ptr() as *const i64, blocks * 8),
            std::slice::from_raw_parts(lanes_b.as_ptr() as *const i64, blocks * 8),
        )
    };
    let min_a = _mm512_reduce_min_epi64(ga);
    let (min_b, b_idx) = if need & (u64::MAX >> (64 - blocks)) == 0 {
        (i64::MAX, usize::MAX)
    } else {
        let min_b = _mm512_reduce_min_epi64(gb);
        (min_b, first_at(a, Some(w), lanes_b, min_b))
    };
    (min_a, first_at(a, None, lanes_a, min_a), min_b, b_idx)
}

/// a −= d·g over one block and the minimum of a with its lowest index, without reading w (the
/// portable counterpart of the skipped blocks of [`segment_avx512_paired_lazy`]).
fn lead_only(a: &mut [i64], g: &[f32], d: f32, paired: bool) -> (i64, usize) {
    let mut best = (i64::MAX, usize::MAX);
    for (i, x) in a.iter_mut().enumerate() {
        let k = if paired {
            let grp = i / PAIR_GROUP * PAIR_GROUP;
            grp + paired_pos(i - grp)
        } else {
            i
        };
        *x = x.wrapping_sub(term(g[k], d) as i64);
        if *x < best.0 {
            best = (*x, i);
        }
    }
    best
}

/// The lowest index where a (or, given w, b = w − a) equals `v`, given the lane minima of each
/// block of [`PAIR_BLOCK`] cells: the first block whose minima hold `v`, then the first cell of
/// it, with vector compares.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn first_at(a: &[i64], w: Option<&[i64]>, lanes: &[i64], v: i64) -> usize {
    use std::arch::x86_64::*;
    let vv = _mm512_set1_epi64(v);
    let blocks = lanes.len() / 8;
    let mut blk = 0;
    while blk + 1 < blocks {
        let l = unsafe { _mm512_loadu_si512(lanes.as_ptr().add(blk * 8) as *const _) };
        if _mm512_cmpeq_epi64_mask(l, vv) != 0 {
            break;
        }
        blk += 1;
    }
    let lo = blk * PAIR_BLOCK;
    // Four independent compares of 8 cells per step, one branch.
    for c in 0..PAIR_BLOCK / 32 {
        let at = lo + c * 32;
        let mut hits = 0u32;
        for k in 0..4 {
            let p = at + 8 * k;
            let mut y = unsafe { _mm512_loadu_si512(a[p..p + 8].as_ptr() as *const _) };
            if let Some(w) = w {
                let wv = unsafe { _mm512_loadu_si512(w[p..p + 8].as_ptr() as *const _) };
                y = _mm512_sub_epi64(wv, y);
            }
            hits |= (_mm512_cmpeq_epi64_mask(y, vv) as u32) << (8 * k);
        }
        if hits != 0 {
            return at + hits.trailing_zeros() as usize;
        }
    }
    lo
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Isa {
    /// Baseline x86-64 (SSE2) or any other architecture.
    Portable,
    /// AVX2.
    Avx2,
    /// AVX-512 F.
    Avx512,
}

impl Isa {
    /// The best variant this processor supports.
    pub fn detect() -> Isa {
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx512f") {
                return Isa::Avx512;
            }
            if std::is_x86_feature_detected!("avx2") {
                return Isa::Avx2;
            }
        }
        Isa::Portable
    }

    /// Whether this processor can run the variant.
    pub fn supported(self) -> bool {
        match self {
            Isa::Portable => true,
            Isa::Avx2 => matches!(Isa::detect(), Isa::Avx2 | Isa::Avx512),
            Isa::Avx512 => Isa::detect() == Isa::Avx512,
        }
    }

    /// Name for reports.
    pub fn name(self) -> &'static str {
        match self {
            Isa::Portable => "portable",
            Isa::Avx2 => "avx2",
            Isa::Avx512 => "avx512",
        }
    }

    /// One segment: a −= term(g, d) over equal-length slices, returning the minima of a and of
    /// b = w − a.
    #[inline]
    pub fn segment(self, a: &mut [i64], w: &[i64], g: &[f32], d: f32) -> Minima {
        match self {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `Isa::Avx512` is only constructed after run-time detection.
            Isa::Avx512 => unsafe { segment_avx512(a, w, g, d) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as above, for AVX2.
            Isa::Avx2 => unsafe { segment_avx2(a, w, g, d) },
            _ => segment_portable(a, w, g, d),
        }
    }
}

/// The kernel laid out so the update for any source cell is contiguous.
///
/// Up to N = [`SHIFTED_MAX`], N pre-shifted copies of the kernel (one per source column), each
/// with its rows doubled, so the whole update is one run of N² entries (2N³ entries in all,
/// 2 MB at N = 64). Larger lattices store each kernel row twice (2N² entries) and make N runs.
#[derive(Debug, Clone)]
pub struct KernelLayout {
    n: usize,
    shifted: bool,
    /// Kernel slices stored in the paired order of [`segment_avx512_paired`].
    paired: bool,
    data: Vec<f32>,
    /// The largest increment one piece of a slip carries (`fixed::piece_limit`).
    limit: i64,
    /// Start of the contiguous run for each source cell (shifted layout): saves two divisions
    /// per slip.
    base: Vec<u32>,
    /// The reach table of `trail` (shifted layout only): how far a slip can lower each
    /// block's trailing minimum.
    reach: Vec<f32>,
}

// The fused lazy pass flags the same blocks as `trail` does.
const _: () = assert!(PAIR_BLOCK == LAZY_BLOCK);

/// Largest N that uses the fully shifted layout.
pub const SHIFTED_MAX: usize = 64;

impl KernelLayout {
    /// The layout that suits `isa` best: with AVX-512 and N a multiple of 16 (up to 64) the
    /// kernel slices are stored in the paired order of the fastest pass; otherwise as
    /// [`KernelLayout::new`]. Any layout works with any ISA (bit for bit the same results).
    pub fn for_isa(n: usize, g: &[f32], isa: Isa) -> KernelLayout {
        let mut l = KernelLayout::new(n, g);
        if isa == Isa::Avx512 && l.shifted && (n * n).is_multiple_of(PAIR_BLOCK) {
            // Slices start at multiples of N, so the groups of 16 are aligned in every slice.
            for grp in l.data.chunks_exact_mut(PAIR_GROUP) {
                let natural: [f32; PAIR_GROUP] = (&*grp).try_into().expect("a full group");
                for (k, v) in natural.into_iter().enumerate() {
                    grp[paired_pos(k)] = v;
                }
            }
            l.paired = true;
        }
        l
    }

    /// Lays out an N×N kernel table (index dy·N + dx).
    pub fn new(n: usize, g: &[f32]) -> KernelLayout {
        assert_eq!(g.len(), n * n);
        let limit = piece_limit(g.iter().fold(0.0f32, |m, v| m.max(v.abs())));
        if n <= SHIFTED_MAX {
            // Copy jx: rows r = 0..2N, entry (r, x) = G((x − jx) mod N, r mod N).
            let mut data = Vec::with_capacity(2 * n * n * n);
            for jx in 0..n {
                for r in 0..2 * n {
                    let row = &g[(r % n) * n..(r % n) * n + n];
                    for x in 0..n {
                        data.push(row[(x + n - jx) % n]);
                    }
                }
            }
            let base = (0..n * n)
                .map(|j| (j % n * 2 * n * n + (n - j / n) * n) as u32)
                .collect();
            KernelLayout {
                n,
                shifted: true,
                paired: false,
                data,
                limit,
                base,
                reach: reach_table(n, g),
            }
        } else {
            let mut data = Vec::with_capacity(2 * n * n);
            for r in 0..n {
                let row = &g[r * n..r * n + n];
                data.extend_from_slice(row);
                data.extend_from_slice(row);
            }
            KernelLayout {
                n,
                shifted: false,
                paired: false,
                data,
                limit,
                base: Vec::new(),
                reach: Vec::new(),
            }
        }
    }

    /// Applies one piece of a slip, amplitude `d` (increment units, at most
    /// [`KernelLayout::limit`] in magnitude), at cell `j` to a (b = w − a follows) and returns
    /// the minima of a and b over all cells.
    #[inline]
    pub fn apply(&self, isa: Isa, a: &mut [i64], w: &[i64], j: usize, d: f32) -> Minima {
        let n = self.n;
        if self.shifted {
            // Row iy of the target needs kernel row (iy − jy) mod N = row iy + N − jy of copy jx.
            let base = self.base[j] as usize;
            let g = &self.data[base..base + n * n];
            if self.paired {
                return match isa {
                    #[cfg(target_arch = "x86_64")]
                    Isa::Avx512 => unsafe { segment_avx512_paired(a, w, g, d) },
                    _ => segment_paired_portable(a, w, g, d),
                };
            }
            isa.segment(a, w, g, d)
        } else {
            let (jx, jy) = (j % n, j / n);
            let mut m = Minima::NONE;
            for iy in 0..n {
                let r = (iy + n - jy) % n;
                let start = r * 2 * n + (n - jx);
                let lo = iy * n;
                let seg = isa.segment(
                    &mut a[lo..lo + n],
                    &w[lo..lo + n],
                    &self.data[start..start + n],
                    d,
                );
                m.merge(seg, lo);
            }
            m
        }
    }

    /// As [`KernelLayout::apply`] for any 64-bit amplitude: increments beyond the piece limit
    /// (16 λ with the physical kernel) go in the pieces of `fixed::pieces`, the common case in
    /// one pass. An amplitude of 0 still returns the minima.
    #[inline]
    pub fn apply_wide(&self, isa: Isa, a: &mut [i64], w: &[i64], j: usize, d: i64) -> Minima {
        if d.abs() <= self.limit {
            return self.apply(isa, a, w, j, d as f32);
        }
        let mut m = Minima::NONE;
        for p in pieces(d, self.limit) {
            m = self.apply(isa, a, w, j, p);
        }
        m
    }

    /// The largest increment one pass applies (`fixed::piece_limit` of this kernel).
    #[inline]
    pub fn limit(&self) -> i64 {
        self.limit
    }

    /// Number of blocks of the lazy trailing minimum (see `trail`), or 0 when this layout has
    /// no lazy pass (N > [`SHIFTED_MAX`]).
    pub fn lazy_blocks(&self) -> usize {
        if self.shifted {
            blocks_of(self.n * self.n)
        } else {
            0
        }
    }

    /// Whether the lazy pass is worth its bookkeeping with `isa` (measured with `qmep bench
    /// engine --exact-trail`): only the fused AVX-512 pass over the paired order skips w fast
    /// enough, and only with two blocks or more. With one block (N = 16) the bound loosens
    /// with every nearby slip, the state sits in L1 and the pass is bound by vector ops, so
    /// the bookkeeping costs more than it saves; the per-block portable path is slower than
    /// the exact pass (2× at N = 24) and serves as the tested reference only.
    pub fn lazy_pays(&self, isa: Isa) -> bool {
        self.paired && isa == Isa::Avx512 && self.lazy_blocks() >= 2
    }

    /// The row of the reach table for source cell `j` (one entry per lazy block).
    #[inline]
    pub fn reach(&self, j: usize) -> &[f32] {
        let b = self.lazy_blocks();
        &self.reach[j * b..(j + 1) * b]
    }

    /// The lazy pass (shifted layouts only): a −= d·G(· − r_j) everywhere, the exact minimum of
    /// a, and the minimum of b = w − a only over the blocks flagged in `need`, whose exact
    /// minima go to `block_min`. Returns (min a, index, min b over flagged blocks, index), the
    /// index `usize::MAX` when nothing was flagged. Any 64-bit amplitude, as
    /// [`KernelLayout::apply_wide`].
    #[allow(clippy::too_many_arguments)]
    pub fn apply_lazy(
        &self,
        isa: Isa,
        a: &mut [i64],
        w: &[i64],
        j: usize,
        d: i64,
        need: u64,
        block_min: &mut [i64],
    ) -> (i64, usize, i64, usize) {
        assert!(self.shifted, "lazy passes need the shifted layout");
        assert!(block_min.len() >= self.lazy_blocks());
        if d.abs() <= self.limit {
            return self.lazy_piece(isa, a, w, j, d as f32, need, block_min);
        }
        let mut r = (i64::MAX, usize::MAX, i64::MAX, usize::MAX);
        for p in pieces(d, self.limit) {
            r = self.lazy_piece(isa, a, w, j, p, need, block_min);
        }
        r
    }

    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn lazy_piece(
        &self,
        isa: Isa,
        a: &mut [i64],
        w: &[i64],
        j: usize,
        d: f32,
        need: u64,
        block_min: &mut [i64],
    ) -> (i64, usize, i64, usize) {
        let n2 = self.n * self.n;
        let base = self.base[j] as usize;
        let g = &self.data[base..base + n2];
        #[cfg(target_arch = "x86_64")]
        if self.paired && isa == Isa::Avx512 {
            // SAFETY: `Isa::Avx512` is only constructed after run-time detection.
            return unsafe { segment_avx512_paired_lazy(a, w, g, d, need, Some(block_min)) };
        }
        let mut lead = (i64::MAX, usize::MAX);
        let mut trail = (i64::MAX, usize::MAX);
        for (blk, bmin) in block_min.iter_mut().enumerate().take(blocks_of(n2)) {
            let lo = blk * LAZY_BLOCK;
            let hi = (lo + LAZY_BLOCK).min(n2);
            let (ab, wb, gb) = (&mut a[lo..hi], &w[lo..hi], &g[lo..hi]);
            if need >> blk & 1 == 1 {
                let m = if self.paired {
                    segment_paired_portable(ab, wb, gb, d)
                } else {
                    isa.segment(ab, wb, gb, d)
                };
                *bmin = m.b;
                if m.a < lead.0 {
                    lead = (m.a, m.a_idx + lo);
                }
                if m.b < trail.0 {
                    trail = (m.b, m.b_idx + lo);
                }
            } else {
                let (v, i) = lead_only(ab, gb, d, self.paired);
                if v < lead.0 {
                    lead = (v, i + lo);
                }
            }
        }
        (lead.0, lead.1, trail.0, trail.1)
    }

    /// Bytes held by the layout.
    pub fn bytes(&self) -> usize {
        self.data.len() * 4 + self.reach.len() * 4
    }
}

/// The minima of a and b = w − a without changing them.
pub fn scan(a: &[i64], w: &[i64]) -> Minima {
    let mut m = Minima::NONE;
    for (i, (&x, &wi)) in a.iter().zip(w).enumerate() {
        let y = wi.wrapping_sub(x);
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

    fn reference(n: usize, g: &[f32], a: &mut [i64], b: &mut [i64], j: usize, d: f32) -> Minima {
        let (jx, jy) = (j % n, j / n);
        for iy in 0..n {
            for ix in 0..n {
                let dx = (ix + n - jx) % n;
                let dy = (iy + n - jy) % n;
                // Rounded with the standard library's rule, independently of `fixed::term`.
                let p = (g[dy * n + dx] * d).round_ties_even() as i64;
                a[iy * n + ix] -= p;
                b[iy * n + ix] += p;
            }
        }
        // Minima of a and of b kept explicitly, independent of the w = a + b form.
        let mut m = Minima::NONE;
        for i in 0..n * n {
            if a[i] < m.a {
                m.a = a[i];
                m.a_idx = i;
            }
            if b[i] < m.b {
                m.b = b[i];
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

    /// Amplitudes: 0, small ones (ties), and large ones up to the piece limit.
    fn amplitude(step: usize, s: &mut u64) -> i64 {
        match step % 4 {
            0 => 0,
            1 | 2 => (lcg(s) % 15) as i64 - 7,
            _ => (lcg(s) % (1 << 22)) as i64 - (1 << 21),
        }
    }

    #[test]
    fn every_variant_and_layout_matches_the_reference() {
        for n in [4, 5, 16, 17, 32, 48, 64, 65, 80] {
            let mut s = 1u64;
            let g = table(n, &mut s);
            let layouts = [
                KernelLayout::new(n, &g),
                KernelLayout::for_isa(n, &g, Isa::Avx512),
            ];
            for (layout, isa) in layouts.iter().flat_map(|l| {
                [Isa::Portable, Isa::Avx2, Isa::Avx512]
                    .into_iter()
                    .map(move |i| (l, i))
            }) {
                if !isa.supported() {
                    continue;
                }
                // Few distinct values so that ties happen.
                let mut a: Vec<i64> = (0..n * n).map(|_| (lcg(&mut s) % 50) as i64).collect();
                let b: Vec<i64> = (0..n * n).map(|_| (lcg(&mut s) % 50) as i64).collect();
                // The pass keeps a and w = a + b; the reference keeps a and b.
                let w: Vec<i64> = a.iter().zip(&b).map(|(x, y)| x + y).collect();
                let (mut ra, mut rb) = (a.clone(), b.clone());
                for step in 0..40 {
                    let j = (lcg(&mut s) as usize) % (n * n);
                    let d = amplitude(step, &mut s) as f32;
                    let m = layout.apply(isa, &mut a, &w, j, d);
                    let r = reference(n, &g, &mut ra, &mut rb, j, d);
                    assert_eq!(a, ra, "N={n} {isa:?}");
                    assert_eq!(m, r, "N={n} {isa:?} step {step}");
                }
            }
        }
    }

    #[test]
    fn the_lazy_pass_matches_the_reference_on_every_mask() {
        for n in [16, 17, 20, 32, 48, 64] {
            let mut s = 5u64;
            let g = table(n, &mut s);
            let blocks = blocks_of(n * n);
            for layout in [
                KernelLayout::new(n, &g),
                KernelLayout::for_isa(n, &g, Isa::Avx512),
            ] {
                assert_eq!(layout.lazy_blocks(), blocks);
                for isa in [Isa::Portable, Isa::Avx2, Isa::Avx512] {
                    if !isa.supported() {
                        continue;
                    }
                    let mut a: Vec<i64> = (0..n * n).map(|_| (lcg(&mut s) % 50) as i64).collect();
                    let b: Vec<i64> = (0..n * n).map(|_| (lcg(&mut s) % 50) as i64).collect();
                    let w: Vec<i64> = a.iter().zip(&b).map(|(x, y)| x + y).collect();
                    let (mut ra, mut rb) = (a.clone(), b.clone());
                    let mut block_min = vec![i64::MIN; blocks];
                    for step in 0..30 {
                        let j = (lcg(&mut s) as usize) % (n * n);
                        let d = amplitude(step, &mut s);
                        // Masks: none, all, and random subsets.
                        let need = match step % 3 {
                            0 => 0,
                            1 => u64::MAX >> (64 - blocks),
                            _ => lcg(&mut s) & (u64::MAX >> (64 - blocks)),
                        };
                        let (lead, lead_idx, tmin, tidx) =
                            layout.apply_lazy(isa, &mut a, &w, j, d, need, &mut block_min);
                        let r = reference(n, &g, &mut ra, &mut rb, j, d as f32);
                        let what = format!("N={n} {isa:?} step {step} need {need:b}");
                        assert_eq!(a, ra, "{what}");
                        assert_eq!((lead, lead_idx), (r.a, r.a_idx), "{what}");
                        let mut want = (i64::MAX, usize::MAX);
                        for blk in (0..blocks).filter(|b| need >> b & 1 == 1) {
                            let cells = blk * LAZY_BLOCK..((blk + 1) * LAZY_BLOCK).min(n * n);
                            let (v, i) = cells.map(|i| (rb[i], i)).min().unwrap();
                            assert_eq!(block_min[blk], v, "{what} block {blk}");
                            if v < want.0 {
                                want = (v, i);
                            }
                        }
                        assert_eq!((tmin, tidx), want, "{what}");
                    }
                }
            }
        }
    }
}
