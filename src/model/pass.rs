//! The one pass every slip needs: add the slip's stress to all N² cells and find, in the same
//! sweep, the weakest cell in each direction.
//!
//! The engine keeps, per cell, the two distances to threshold at zero applied strain,
//! a_i = σ⁺_i − s_i and b_i = σ⁻_i + s_i (s_i the stress at ε = 0), so x⁺_i = a_i − e and
//! x⁻_i = b_i + e. A slip of amplitude d at cell j adds d·G(r_i − r_j) to s_i: a_i −= d·G,
//! b_i += d·G. The minima of a and b give the next instability in both directions.
//!
//! Speed (see guide/performance.md): the kernel row for cell j is one contiguous slice (tables
//! pre-shifted by column), the minimum is taken lane-wise over blocks of 64 cells so LLVM can
//! vectorize it, and the argmin is recovered by rescanning only the winning block. The body is
//! compiled three times, for AVX-512, AVX2 and the portable baseline, and picked at run time;
//! all three are integer code, so they agree bit for bit (tested).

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
fn lane_min(x: &[i64]) -> i64 {
    let mut m = [i64::MAX; LANES];
    let mut chunks = x.chunks_exact(LANES);
    for c in &mut chunks {
        for k in 0..LANES {
            m[k] = m[k].min(c[k]);
        }
    }
    let mut r = i64::MAX;
    for &v in chunks.remainder() {
        r = r.min(v);
    }
    for v in m {
        r = r.min(v);
    }
    r
}

#[inline(always)]
fn first_index_of(x: &[i64], v: i64) -> usize {
    x.iter().position(|&y| y == v).unwrap_or(0)
}

#[inline(always)]
fn segment_body(a: &mut [i64], b: &mut [i64], g: &[i32], d: i32) -> Minima {
    let len = a.len();
    let b = &mut b[..len];
    let g = &g[..len];
    let mut best_a = (i64::MAX, 0usize);
    let mut best_b = (i64::MAX, 0usize);
    let mut start = 0;
    while start < len {
        let end = (start + BLOCK).min(len);
        let (ab, bb, gb) = (&mut a[start..end], &mut b[start..end], &g[start..end]);
        for ((ai, bi), &gi) in ab.iter_mut().zip(bb.iter_mut()).zip(gb) {
            let p = (gi as i64).wrapping_mul(d as i64);
            *ai = ai.wrapping_sub(p);
            *bi = bi.wrapping_add(p);
        }
        let ma = lane_min(ab);
        let mb = lane_min(bb);
        if ma < best_a.0 {
            best_a = (ma, start);
        }
        if mb < best_b.0 {
            best_b = (mb, start);
        }
        start = end;
    }
    let ea = (best_a.1 + BLOCK).min(len);
    let eb = (best_b.1 + BLOCK).min(len);
    Minima {
        a: best_a.0,
        a_idx: best_a.1 + first_index_of(&a[best_a.1..ea], best_a.0),
        b: best_b.0,
        b_idx: best_b.1 + first_index_of(&b[best_b.1..eb], best_b.0),
    }
}

fn segment_portable(a: &mut [i64], b: &mut [i64], g: &[i32], d: i32) -> Minima {
    segment_body(a, b, g, d)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn segment_avx2(a: &mut [i64], b: &mut [i64], g: &[i32], d: i32) -> Minima {
    segment_body(a, b, g, d)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512vl,avx512dq,avx512bw")]
fn segment_avx512(a: &mut [i64], b: &mut [i64], g: &[i32], d: i32) -> Minima {
    segment_body(a, b, g, d)
}

/// Which compiled variant of the pass runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Isa {
    /// Baseline x86-64 (SSE2) or any other architecture.
    Portable,
    /// AVX2.
    Avx2,
    /// AVX-512 (F, VL, DQ, BW).
    Avx512,
}

impl Isa {
    /// The best variant this processor supports.
    pub fn detect() -> Isa {
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx512f")
                && std::is_x86_feature_detected!("avx512vl")
                && std::is_x86_feature_detected!("avx512dq")
                && std::is_x86_feature_detected!("avx512bw")
            {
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

    /// One segment: a −= d·g, b += d·g over equal-length slices, returning the minima.
    #[inline]
    pub fn segment(self, a: &mut [i64], b: &mut [i64], g: &[i32], d: i32) -> Minima {
        match self {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `Isa::Avx512` is only constructed after run-time detection.
            Isa::Avx512 => unsafe { segment_avx512(a, b, g, d) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as above, for AVX2.
            Isa::Avx2 => unsafe { segment_avx2(a, b, g, d) },
            _ => segment_portable(a, b, g, d),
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
    data: Vec<i32>,
}

/// Largest N that uses the fully shifted layout.
pub const SHIFTED_MAX: usize = 64;

impl KernelLayout {
    /// Lays out an N×N integer kernel table (index dy·N + dx).
    pub fn new(n: usize, g: &[i32]) -> KernelLayout {
        assert_eq!(g.len(), n * n);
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
            KernelLayout {
                n,
                shifted: true,
                data,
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
                data,
            }
        }
    }

    /// Applies a slip of amplitude `d` (increment units) at cell `j` to (a, b) and returns the
    /// minima over all cells.
    #[inline]
    pub fn apply(&self, isa: Isa, a: &mut [i64], b: &mut [i64], j: usize, d: i32) -> Minima {
        let n = self.n;
        let (jx, jy) = (j % n, j / n);
        if self.shifted {
            // Row iy of the target needs kernel row (iy − jy) mod N = row iy + N − jy of copy jx.
            let base = jx * 2 * n * n + (n - jy) * n;
            isa.segment(a, b, &self.data[base..base + n * n], d)
        } else {
            let mut m = Minima::NONE;
            for iy in 0..n {
                let r = (iy + n - jy) % n;
                let start = r * 2 * n + (n - jx);
                let lo = iy * n;
                let seg = isa.segment(
                    &mut a[lo..lo + n],
                    &mut b[lo..lo + n],
                    &self.data[start..start + n],
                    d,
                );
                m.merge(seg, lo);
            }
            m
        }
    }

    /// Bytes held by the layout.
    pub fn bytes(&self) -> usize {
        self.data.len() * 4
    }
}

/// The minima of (a, b) without changing them.
pub fn scan(a: &[i64], b: &[i64]) -> Minima {
    let mut m = Minima::NONE;
    for (i, (&x, &y)) in a.iter().zip(b).enumerate() {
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

    fn reference(n: usize, g: &[i32], a: &mut [i64], b: &mut [i64], j: usize, d: i32) -> Minima {
        let (jx, jy) = (j % n, j / n);
        for iy in 0..n {
            for ix in 0..n {
                let dx = (ix + n - jx) % n;
                let dy = (iy + n - jy) % n;
                let p = g[dy * n + dx] as i64 * d as i64;
                a[iy * n + ix] -= p;
                b[iy * n + ix] += p;
            }
        }
        scan(a, b)
    }

    fn lcg(s: &mut u64) -> u64 {
        *s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        *s >> 17
    }

    #[test]
    fn every_variant_and_layout_matches_the_reference() {
        for n in [4, 5, 16, 17, 64, 65, 80] {
            let mut s = 1u64;
            let g: Vec<i32> = (0..n * n)
                .map(|_| (lcg(&mut s) % 2001) as i32 - 1000)
                .collect();
            let layout = KernelLayout::new(n, &g);
            for isa in [Isa::Portable, Isa::Avx2, Isa::Avx512] {
                if !isa.supported() {
                    continue;
                }
                // Few distinct values so that ties happen.
                let mut a: Vec<i64> = (0..n * n).map(|_| (lcg(&mut s) % 50) as i64).collect();
                let mut b: Vec<i64> = (0..n * n).map(|_| (lcg(&mut s) % 50) as i64).collect();
                let (mut ra, mut rb) = (a.clone(), b.clone());
                for step in 0..40 {
                    let j = (lcg(&mut s) as usize) % (n * n);
                    let d = if step % 3 == 0 {
                        0
                    } else {
                        (lcg(&mut s) % 7) as i32 - 3
                    };
                    let m = layout.apply(isa, &mut a, &mut b, j, d);
                    let r = reference(n, &g, &mut ra, &mut rb, j, d);
                    assert_eq!(a, ra, "N={n} {isa:?}");
                    assert_eq!(m, r, "N={n} {isa:?} step {step}");
                }
            }
        }
    }
}
