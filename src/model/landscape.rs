//! The quenched landscape: for every cell a bi-infinite stack of elastic branches ℓ ∈ ℤ.
//!
//! Branches are drawn lazily, and each is a pure function of (seed, cell, ℓ): branch ℓ ≥ 0 of cell
//! i comes from ChaCha8 stream 2i at 32-bit word 3ℓ, branch ℓ < 0 from stream 2i+1 at word
//! 3(−ℓ−1); the three words give σ⁺, σ⁻ and the uniform behind Δε (see `rng::open01_u32`).
//! So replicas, rewinds and transition graphs see the same disorder whatever order they visit
//! branches in, and memory grows only with the branches actually visited (in chunks of
//! [`CHUNK`]).
//!
//! Each branch holds its thresholds σ⁺_ℓ, σ⁻_ℓ (Weibull(κ, λ), independent) and the increment
//! Δε_ℓ ~ U[0, η(σ⁺_ℓ + σ⁻_{ℓ+1})/2] to the branch above, all in engine units (`fixed`).
//! A prepared (aged) glass overrides the ℓ = 0 thresholds; the increments that touch ℓ = 0 are
//! then computed from the aged values with the same uniform draws (docs/model.md §5.4).

use std::sync::Arc;

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::Rng;

use super::error::ModelError;
use super::pass::Isa;
use super::rng::{Domain, keyed_rng, open01_u32, thresholds_u32};

/// How many branches are drawn at once when a stack grows.
pub const CHUNK: i32 = 16;

/// The longest run drawn at once: the first visit of a cell draws ℓ − CHUNK ..= ℓ + CHUNK.
const MAX_RUN: i32 = 2 * CHUNK + 1;

/// One elastic branch of one cell, in engine units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Branch {
    /// Forward threshold σ⁺ (stress units).
    pub sp: i64,
    /// Backward threshold σ⁻, a positive magnitude (stress units).
    pub sm: i64,
    /// Increment Δε_ℓ to the branch above (increment units); valid once ℓ+1 is drawn.
    pub de: i64,
    /// The uniform draw behind Δε_ℓ.
    u: f64,
}

/// The cached part of one cell's stack: branches lo..lo+len.
#[derive(Debug, Clone, Default)]
struct Stack {
    lo: i32,
    br: Vec<Branch>,
}

impl Stack {
    #[inline]
    fn hi(&self) -> i32 {
        self.lo + self.br.len() as i32 - 1
    }
}

/// The landscape of one realization.
#[derive(Debug, Clone)]
pub struct Landscape {
    seed: u64,
    kappa: f64,
    eta: f64,
    isa: Isa,
    rng: ChaCha8Rng,
    aged0: Option<Arc<Vec<(i64, i64)>>>,
    stacks: Vec<Stack>,
    held: u64,
    cap: u64,
}

impl Landscape {
    /// A fresh landscape for `cells` cells; nothing is drawn until asked for. Its thresholds are
    /// drawn in the instruction set `isa` (the Physics' one; the values are the same in all).
    pub fn new(seed: u64, cells: usize, kappa: f64, eta: f64, cap: u64, isa: Isa) -> Landscape {
        Landscape {
            seed,
            kappa,
            eta,
            isa,
            rng: keyed_rng(seed, Domain::Landscape),
            aged0: None,
            stacks: vec![Stack::default(); cells],
            held: 0,
            cap,
        }
    }

    /// The instruction set its thresholds are drawn in.
    pub fn isa(&self) -> Isa {
        self.isa
    }

    /// The seed the landscape is keyed by.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// Replaces the ℓ = 0 thresholds by those of a prepared glass (one (σ⁺, σ⁻) per cell).
    pub fn set_aged_ground(&mut self, thresholds: Vec<(i64, i64)>) {
        assert_eq!(thresholds.len(), self.stacks.len());
        self.aged0 = Some(Arc::new(thresholds));
        for s in &mut self.stacks {
            *s = Stack::default();
        }
        self.held = 0;
    }

    /// The aged ℓ = 0 thresholds, if the glass was prepared.
    pub fn aged_ground(&self) -> Option<&[(i64, i64)]> {
        self.aged0.as_deref().map(|v| v.as_slice())
    }

    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.stacks.len()
    }

    /// Branches held in memory over all cells.
    pub fn branches_held(&self) -> u64 {
        self.held
    }

    /// The raw draws of branch ℓ of `cell`, computed afresh (no cache).
    fn draw_run(&mut self, cell: usize, first: i32, count: i32) -> Vec<Branch> {
        // Draws `count` branches going away from 0 starting at `first` (upward for ℓ ≥ 0,
        // downward for ℓ < 0), then returns them in ascending ℓ.
        let (stream, m0) = if first >= 0 {
            (2 * cell as u64, first as u64)
        } else {
            (2 * cell as u64 + 1, (-(first as i64) - 1) as u64)
        };
        self.rng.set_stream(stream);
        self.rng.set_word_pos(m0 as u128 * 3);
        // All words of the run in one read, then the samplers over a plain array.
        assert!(count <= MAX_RUN);
        let mut words = [0u32; 3 * MAX_RUN as usize];
        let words = &mut words[..3 * count as usize];
        let mut bytes = [0u8; 12 * MAX_RUN as usize];
        let bytes = &mut bytes[..12 * count as usize];
        self.rng.fill_bytes(bytes);
        for (w, b) in words.iter_mut().zip(bytes.chunks_exact(4)) {
            *w = u32::from_le_bytes([b[0], b[1], b[2], b[3]]);
        }
        // The threshold words (σ⁺, σ⁻ of each branch) side by side, for the batch sampler.
        let mut tw = [0u32; 2 * MAX_RUN as usize];
        let tw = &mut tw[..2 * count as usize];
        for (pair, t) in tw.chunks_exact_mut(2).zip(words.chunks_exact(3)) {
            pair.copy_from_slice(&t[..2]);
        }
        let mut thr = [0i64; 2 * MAX_RUN as usize];
        let thr = &mut thr[..2 * count as usize];
        thresholds_u32(self.isa, tw, self.kappa, thr);
        let mut out = Vec::with_capacity(count as usize);
        for (pair, t) in thr.chunks_exact(2).zip(words.chunks_exact(3)) {
            let u = open01_u32(t[2]);
            out.push(Branch {
                sp: pair[0],
                sm: pair[1],
                de: 0,
                u,
            });
        }
        if first < 0 {
            out.reverse();
        }
        out
    }

    fn apply_ground(&self, cell: usize, lo: i32, br: &mut [Branch]) {
        if let Some(g) = &self.aged0
            && lo <= 0
            && (0 - lo) < br.len() as i32
        {
            let b = &mut br[(0 - lo) as usize];
            b.sp = g[cell].0;
            b.sm = g[cell].1;
        }
    }

    #[inline]
    fn increment(&self, u: f64, sp_here: i64, sm_above: i64) -> i64 {
        // Thresholds and increments share the stress unit (see `fixed`).
        let half = 0.5 * self.eta * (sp_here as f64 + sm_above as f64);
        (u * half + 0.5) as i64
    }

    /// Makes sure branches ℓ−1..=ℓ+1 of `cell` are drawn (so both increments touching ℓ are known).
    #[inline]
    pub fn ensure(&mut self, cell: usize, ell: i32) -> Result<(), ModelError> {
        let s = &self.stacks[cell];
        if !s.br.is_empty() && s.lo < ell && ell < s.hi() {
            return Ok(());
        }
        self.grow(cell, ell)
    }

    #[cold]
    fn grow(&mut self, cell: usize, ell: i32) -> Result<(), ModelError> {
        if self.stacks[cell].br.is_empty() {
            let lo = ell - CHUNK;
            let mut br = Vec::new();
            // Split the initial run at 0 so each half comes from its own stream.
            let top = ell + CHUNK;
            if lo < 0 {
                br.extend(self.draw_run(cell, top.min(-1), top.min(-1) - lo + 1));
            }
            if top >= 0 {
                let start = lo.max(0);
                br.extend(self.draw_run(cell, start, top - start + 1));
            }
            self.apply_ground(cell, lo, &mut br);
            for k in 0..br.len() - 1 {
                br[k].de = self.increment(br[k].u, br[k].sp, br[k + 1].sm);
            }
            self.held += br.len() as u64;
            self.stacks[cell] = Stack { lo, br };
        }
        while self.stacks[cell].hi() <= ell {
            // Checked per chunk, so a far jump stops at the cap instead of exhausting memory.
            if self.held > self.cap {
                return Err(ModelError::LandscapeFull {
                    branches: self.held,
                    cap: self.cap,
                    cell,
                });
            }
            let start = self.stacks[cell].hi() + 1;
            let mut run = if start < 0 {
                let end = (start + CHUNK - 1).min(-1);
                self.draw_run(cell, end, end - start + 1)
            } else {
                self.draw_run(cell, start, CHUNK)
            };
            self.apply_ground(cell, start, &mut run);
            let s = &self.stacks[cell];
            let last = s.br.len() - 1;
            let de_last = self.increment(s.br[last].u, s.br[last].sp, run[0].sm);
            for k in 0..run.len() - 1 {
                run[k].de = self.increment(run[k].u, run[k].sp, run[k + 1].sm);
            }
            self.held += run.len() as u64;
            let s = &mut self.stacks[cell];
            s.br[last].de = de_last;
            s.br.extend(run);
        }
        while self.stacks[cell].lo >= ell {
            if self.held > self.cap {
                return Err(ModelError::LandscapeFull {
                    branches: self.held,
                    cap: self.cap,
                    cell,
                });
            }
            let top = self.stacks[cell].lo - 1;
            let mut run = if top >= 0 {
                let start = (top - CHUNK + 1).max(0);
                self.draw_run(cell, start, top - start + 1)
            } else {
                self.draw_run(cell, top, CHUNK)
            };
            let new_lo = top - run.len() as i32 + 1;
            self.apply_ground(cell, new_lo, &mut run);
            let first_sm = self.stacks[cell].br[0].sm;
            let n = run.len();
            for k in 0..n {
                let sm_above = if k + 1 < n { run[k + 1].sm } else { first_sm };
                run[k].de = self.increment(run[k].u, run[k].sp, sm_above);
            }
            self.held += n as u64;
            let s = &mut self.stacks[cell];
            run.extend_from_slice(&s.br);
            s.br = run;
            s.lo = new_lo;
        }
        if self.held > self.cap {
            return Err(ModelError::LandscapeFull {
                branches: self.held,
                cap: self.cap,
                cell,
            });
        }
        Ok(())
    }

    /// Branch ℓ of `cell`; it must have been [`Landscape::ensure`]d.
    #[inline]
    pub fn branch(&self, cell: usize, ell: i32) -> &Branch {
        let s = &self.stacks[cell];
        &s.br[(ell - s.lo) as usize]
    }

    /// Branches ℓ and ℓ + `dir` (±1) of `cell`, current then new, when [`Landscape::ensure`]
    /// of ℓ + `dir` would find them held already; None when it would have to draw.
    #[inline(always)]
    pub(crate) fn held_pair(&self, cell: usize, ell: i32, dir: i8) -> Option<(Branch, Branch)> {
        let s = &self.stacks[cell];
        let k = (ell + dir as i32 - s.lo) as i64;
        // `ensure`'s test lo < ℓ + dir < hi, with hi = lo + len − 1 (never true when empty).
        if k <= 0 || k >= s.br.len() as i64 - 1 {
            return None;
        }
        let k = k as usize;
        // Exclusive ranges: an inclusive one was indexed by an out-of-line call (its end's
        // overflow check) on every backward slip, 0.9–1.1 % of a figure glass's perf samples.
        Some(if dir > 0 {
            let p = &s.br[k - 1..k + 1];
            (p[0], p[1])
        } else {
            let p = &s.br[k..k + 2];
            (p[1], p[0])
        })
    }

    /// Branch ℓ of `cell`, drawing it if needed.
    pub fn get(&mut self, cell: usize, ell: i32) -> Result<Branch, ModelError> {
        self.ensure(cell, ell)?;
        Ok(*self.branch(cell, ell))
    }

    /// The range of branches held for `cell` (drawn so far), or None.
    pub fn held_range(&self, cell: usize) -> Option<(i32, i32)> {
        let s = &self.stacks[cell];
        if s.br.is_empty() {
            None
        } else {
            Some((s.lo, s.hi()))
        }
    }

    /// The plastic strain of branch ℓ of `cell` relative to ℓ = 0, in increment units.
    pub fn plastic_strain(&mut self, cell: usize, ell: i32) -> Result<i64, ModelError> {
        self.ensure(cell, ell)?;
        self.ensure(cell, 0)?;
        let s = &self.stacks[cell];
        let (a, b) = if ell >= 0 { (0, ell) } else { (ell, 0) };
        let sum: i64 = (a..b).map(|k| s.br[(k - s.lo) as usize].de).sum();
        Ok(if ell >= 0 { sum } else { -sum })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn land() -> Landscape {
        Landscape::new(11, 4, 2.0, 1.0, 1 << 30, Isa::detect())
    }

    #[test]
    fn independent_of_visit_order() {
        let mut a = land();
        let mut b = land();
        // a walks up then down, b jumps far away first.
        let mut va = Vec::new();
        for l in -30..30 {
            va.push(a.get(2, l).unwrap());
        }
        b.get(2, 100).unwrap();
        b.get(2, -100).unwrap();
        let vb: Vec<Branch> = (-30..30).map(|l| b.get(2, l).unwrap()).collect();
        assert_eq!(va, vb);
        // A third landscape that only draws ℓ = 5 agrees too.
        let mut c = land();
        assert_eq!(c.get(2, 5).unwrap(), va[35]);
    }

    #[test]
    fn cells_and_seeds_differ() {
        let mut a = land();
        let x = a.get(0, 0).unwrap();
        let y = a.get(1, 0).unwrap();
        assert_ne!(x.sp, y.sp);
        let mut other = Landscape::new(12, 4, 2.0, 1.0, 1 << 30, Isa::detect());
        assert_ne!(other.get(0, 0).unwrap().sp, x.sp);
    }

    #[test]
    fn increments_follow_the_correlation_rule() {
        let mut a = land();
        for l in -20..20 {
            let here = a.get(3, l).unwrap();
            let above = a.get(3, l + 1).unwrap();
            let max = 0.5 * (here.sp + above.sm) as f64;
            assert!(here.de >= 0 && (here.de as f64) <= max + 1.0, "ℓ={l}");
        }
    }

    #[test]
    fn aged_ground_overrides_only_ell_zero() {
        let mut a = land();
        let before: Vec<Branch> = (-3..=3).map(|l| a.get(1, l).unwrap()).collect();
        a.set_aged_ground(vec![(7 << 40, 9 << 40); 4]);
        let after: Vec<Branch> = (-3..=3).map(|l| a.get(1, l).unwrap()).collect();
        for (k, l) in (-3..=3).enumerate() {
            if l == 0 {
                assert_eq!((after[k].sp, after[k].sm), (7 << 40, 9 << 40));
            } else {
                assert_eq!((after[k].sp, after[k].sm), (before[k].sp, before[k].sm));
            }
        }
        // Δε_{-1} and Δε_0 touch ℓ = 0 and change; the others do not.
        assert_ne!(after[2].de, before[2].de);
        assert_ne!(after[3].de, before[3].de);
        assert_eq!(after[4].de, before[4].de);
        assert_eq!(after[1].de, before[1].de);
    }

    #[test]
    fn plastic_strain_is_a_telescoping_sum() {
        let mut a = land();
        let e3 = a.plastic_strain(0, 3).unwrap();
        let d: i64 = (0..3).map(|l| a.get(0, l).unwrap().de).sum();
        assert_eq!(e3, d);
        let em2 = a.plastic_strain(0, -2).unwrap();
        let d2: i64 = (-2..0).map(|l| a.get(0, l).unwrap().de).sum();
        assert_eq!(em2, -d2);
        assert_eq!(a.plastic_strain(0, 0).unwrap(), 0);
    }

    #[test]
    fn memory_grows_with_visits_and_stops_at_cap() {
        let mut a = Landscape::new(1, 2, 2.0, 1.0, 200, Isa::PORTABLE);
        a.get(0, 0).unwrap();
        let h = a.branches_held();
        assert!(h <= 2 * CHUNK as u64 + 1);
        let e = (0..1000).find_map(|l| a.get(1, l).err());
        assert!(matches!(e, Some(ModelError::LandscapeFull { .. })));
    }
}
