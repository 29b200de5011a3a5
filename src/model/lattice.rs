//! The state of one realization: branch indices ℓ, applied strain, and the maintained stresses.
//!
//! The state proper is (ℓ, ε): everything else is derived. The engine keeps a_i = σ⁺_{i,ℓ_i} − s_i
//! and b_i = σ⁻_{i,ℓ_i} + s_i in fixed point (see `fixed` and `pass`), where
//! s_i = s⁰_i + Σ_j G(r_i − r_j) ε^p_{j,ℓ_j} is the stress at zero applied strain. Because the
//! arithmetic is exact, the maintained values always equal a from-scratch evaluation of (ℓ, ε)
//! ([`Lattice::recompute`] checks this).
//!
//! Storage: the distance in the current driving direction (a when the strain last rose, b when
//! it fell) is stored as the "lead" with the branch width w = a + b; the other follows as
//! w − lead. Its minimum is kept lazily, as per-block lower bounds (see `trail`), so a slip
//! writes one array and reads w only where a cell could be near its trailing threshold.
//!
//! Lanes: the leads are 32-bit offsets from one 64-bit base (lead_i = base + lane_i) and w is
//! 32 bits, so the slip pass works on 16 cells per 512-bit vector. The range rules of `fixed`
//! keep every lane within ±2³⁰: the base follows the leading minimum (moved, rarely, when that
//! leaves ±2²⁸), and a slip carrying more than one piece (an increment beyond 16 λ) is applied
//! in 64 bits and the lanes rebuilt around it.

use std::sync::Arc;

use super::aligned::Aligned;
use super::error::ModelError;
use super::fixed::{MAX_EXCURSION, Scale, pieces, term};
use super::kernel::Kernel;
use super::landscape::{Branch, Landscape};
use super::local::LocalLayout;
use super::params::{AvalancheRule, ModelParams};
use super::pass::{Isa, KernelLayout, Minima, scan};
use super::rng::mix64;
use super::trail::{Trail, TrailBounds, to_minima};

/// Everything shared by all realizations of one parameter set: the kernel and its fast layout.
#[derive(Debug)]
pub struct Physics {
    params: ModelParams,
    kernel: Kernel,
    layout: KernelLayout,
    local: Option<LocalLayout>,
    isa: Isa,
    /// Whether slips keep the trailing minimum lazily (see `trail`): asked for (off only to
    /// measure or test the exact bookkeeping against it), the exact kernel, and a layout and
    /// ISA where it pays. Decided once here rather than on every slip.
    lazy_trail: bool,
    /// Every slip takes the 64-bit path (`Lattice::slip_wide`), for tests of the 32-bit lanes
    /// against it.
    pub(crate) wide_slips: bool,
    /// Whether unobserved slips and relaxations take the fused loop of `fused`: the sequential
    /// rule, the exact kernel without the lazy trailing minimum, and the direct N = 16 pass
    /// (AVX2), never with `wide_slips`.
    pub(crate) fused16: bool,
}

impl Physics {
    /// Validates the parameters and computes the propagator.
    pub fn new(params: ModelParams) -> Result<Arc<Physics>, ModelError> {
        Self::with_isa(params, Isa::detect())
    }

    /// As [`Physics::new`], forcing one compiled variant of the slip pass (for tests and benches).
    pub fn with_isa(params: ModelParams, isa: Isa) -> Result<Arc<Physics>, ModelError> {
        Self::with_pass(params, isa, true)
    }

    /// As [`Physics::with_isa`], choosing whether the trailing minimum is kept lazily (the
    /// default, see `trail`) or exactly after every slip. Both give bit-identical results; the
    /// exact one exists to measure and test the lazy one against.
    pub fn with_pass(
        params: ModelParams,
        isa: Isa,
        lazy_trail: bool,
    ) -> Result<Arc<Physics>, ModelError> {
        params.validate()?;
        let kernel = Kernel::new(params.size, &params.kernel);
        let layout = KernelLayout::for_size(params.size, kernel.table32());
        // A cutoff that covers the whole lattice is no approximation.
        let local = params
            .kernel
            .cutoff
            .filter(|&rc| rc < params.size as f64 / 2.0)
            .map(|rc| LocalLayout::new(&kernel, rc));
        let lazy_trail = lazy_trail && local.is_none() && layout.lazy_pays(isa);
        let fused16 = params.rule == AvalancheRule::Sequential
            && local.is_none()
            && !lazy_trail
            && layout.direct(isa);
        Ok(Arc::new(Physics {
            params,
            kernel,
            layout,
            local,
            isa,
            lazy_trail,
            wide_slips: false,
            fused16,
        }))
    }

    /// As [`Physics::with_pass`], with every slip applied in 64 bits and the lanes rebuilt
    /// after it (the path of increments of several pieces): the same results as the 32-bit
    /// pass, much slower. Exists to test the lanes against it.
    #[doc(hidden)]
    pub fn with_wide_slips(
        params: ModelParams,
        isa: Isa,
        lazy_trail: bool,
    ) -> Result<Arc<Physics>, ModelError> {
        let mut p = Arc::into_inner(Self::with_pass(params, isa, lazy_trail)?)
            .expect("a fresh Arc has one owner");
        p.wide_slips = true;
        p.fused16 = false;
        Ok(Arc::new(p))
    }

    /// The parameters.
    pub fn params(&self) -> &ModelParams {
        &self.params
    }

    /// The propagator.
    pub fn kernel(&self) -> &Kernel {
        &self.kernel
    }

    /// The compiled variant of the pass in use.
    pub fn isa(&self) -> Isa {
        self.isa
    }

    pub(crate) fn layout(&self) -> &KernelLayout {
        &self.layout
    }

    /// The truncated kernel, when the cutoff approximation is on.
    pub fn local(&self) -> Option<&LocalLayout> {
        self.local.as_ref()
    }

    /// The table the dynamics convolves with (the windowed one under the cutoff).
    fn dynamics_table(&self) -> &[f32] {
        match &self.local {
            Some(l) => l.table(),
            None => self.kernel.table32(),
        }
    }

    /// The largest increment one piece of a slip carries (see `fixed::pieces`).
    pub(crate) fn piece_limit(&self) -> i64 {
        match &self.local {
            Some(l) => l.limit(),
            None => self.layout.limit(),
        }
    }
}

/// Zobrist-style contribution of cell i on branch ℓ to the configuration hash.
#[inline]
pub(crate) fn zobrist(cell: usize, ell: i32) -> u64 {
    mix64(((cell as u64) << 32) ^ (ell as u32 as u64))
}

/// The hash of a whole configuration: XOR over cells of `zobrist`. Equal configurations have
/// equal hashes; the engine keeps it up to date in O(1) per slip.
pub fn config_hash(ell: &[i32]) -> u64 {
    ell.iter()
        .enumerate()
        .fold(0, |h, (i, &l)| h ^ zobrist(i, l))
}

/// One realization of the QMEP lattice.
#[derive(Debug, Clone)]
pub struct Lattice {
    pub(crate) phys: Arc<Physics>,
    pub(crate) land: Landscape,
    pub(crate) s0: Arc<Vec<i64>>,
    pub(crate) ell: Vec<i32>,
    /// The leading distance at zero strain, a = σ⁺ − s or b = σ⁻ + s when `flipped`, as
    /// lanes: lead_i = base + lead[i].
    pub(crate) lead: Aligned<i32>,
    /// The base of the lanes.
    pub(crate) base: i64,
    /// Width of the current branch, σ⁺ + σ⁻ = a + b: the trailing distance is w − lead.
    pub(crate) w: Aligned<i32>,
    /// Whether the lead is b (the strain last moved down).
    pub(crate) flipped: bool,
    pub(crate) e: i64,
    /// min a and min b. The trailing one (b, or a when flipped) may be a lower bound: see
    /// `trail_exact`; when exact, its index may be `usize::MAX`, not located yet (see
    /// [`Lattice::locate_trail`]).
    pub(crate) min: Minima,
    /// Whether the trailing minimum in `min` is exact (else a lower bound, index unknown).
    pub(crate) trail_exact: bool,
    /// Per-block lower bounds on the trailing distance (used only when the pass is lazy; its
    /// scratch always holds the block minima of the last pass).
    pub(crate) trail: TrailBounds,
    /// Σ_i σ⁺_i over the current branches, kept up to date in O(1) per slip, so that the
    /// macroscopic stress (the exact mean of the local stresses) costs one sum over a.
    pub(crate) sum_sp: i128,
    pub(crate) hash: u64,
    pub(crate) slips: u64,
    pub(crate) forward_slips: u64,
    /// Uniform stress shared by all cells (the far field under the cutoff approximation; 0 with
    /// the exact kernel, whose uniform part is in the table). a and b exclude it.
    pub(crate) shift: i64,
    /// Per-row minima (cutoff approximation only).
    pub(crate) row_min: Vec<Minima>,
}

impl Lattice {
    /// A lattice at ℓ = 0 and ε = 0 on a landscape and residual stress that are already built
    /// (see `prepare`).
    pub fn from_parts(
        phys: Arc<Physics>,
        land: Landscape,
        s0: Arc<Vec<i64>>,
    ) -> Result<Lattice, ModelError> {
        let n2 = phys.params.cells();
        assert_eq!(s0.len(), n2);
        let mut lat = Lattice {
            phys,
            land,
            s0,
            ell: vec![0; n2],
            lead: Aligned::filled(0, n2),
            base: 0,
            w: Aligned::filled(0, n2),
            flipped: false,
            e: 0,
            min: Minima::NONE,
            trail_exact: true,
            trail: TrailBounds::default(),
            sum_sp: 0,
            hash: 0,
            slips: 0,
            forward_slips: 0,
            shift: 0,
            row_min: Vec::new(),
        };
        lat.set_configuration(&vec![0; n2])?;
        Ok(lat)
    }

    /// Moves to configuration ℓ (same applied strain) and recomputes every derived field from
    /// scratch. The result may be unstable.
    pub fn set_configuration(&mut self, ell: &[i32]) -> Result<(), ModelError> {
        let n2 = self.cells();
        assert_eq!(ell.len(), n2, "configuration has the wrong number of cells");
        self.ell.copy_from_slice(ell);
        let (s, shift) = self.stored_stress_from_scratch()?;
        let mut sum_sp = 0i128;
        let mut lead = Vec::with_capacity(n2);
        for (i, &si) in s.iter().enumerate() {
            let br = *self.land.branch(i, self.ell[i]);
            lead.push(br.sp.wrapping_sub(si));
            // Thresholds are clamped at 2²⁷, so a width fits 32 bits.
            self.w[i] = (br.sp + br.sm) as i32;
            sum_sp += br.sp as i128;
        }
        self.flipped = false;
        self.shift = shift;
        self.sum_sp = sum_sp;
        self.hash = config_hash(&self.ell);
        self.trail_exact = true;
        self.trail = TrailBounds::new(self.size());
        self.min = scan64(&lead, &self.w);
        self.check_excursion(self.min)?;
        self.set_lanes(&lead, self.min.a);
        if let Some(l) = self.phys.local() {
            l.rebuild(&self.lead, &self.w, &mut self.row_min);
        }
        if self.lazy() {
            self.trail.reset_exact(&self.lead, &self.w, self.base);
        }
        Ok(())
    }

    /// Stores 64-bit leads as lanes around `base`, which must be within the range rules of
    /// `fixed` of every lead (a lead beyond them is clamped: only a state about to be refused
    /// can have one).
    pub(crate) fn set_lanes(&mut self, lead: &[i64], base: i64) {
        self.base = base;
        for (l, &v) in self.lead.iter_mut().zip(lead) {
            *l = v
                .saturating_sub(base)
                .clamp(i32::MIN as i64, i32::MAX as i64) as i32;
        }
    }

    /// The lead of cell `i` (engine units).
    #[inline]
    pub(crate) fn lead_at(&self, i: usize) -> i64 {
        self.base + self.lead[i] as i64
    }

    /// Every lead in 64 bits.
    pub(crate) fn leads(&self) -> Vec<i64> {
        (0..self.cells()).map(|i| self.lead_at(i)).collect()
    }

    /// Minima of a pass or scan over the lanes (lane frame) as lead/trail values.
    #[inline]
    pub(crate) fn lanes_to_leads(&self, lead: i64, trail: i64) -> (i64, i64) {
        let t = if trail == i64::MAX {
            i64::MAX
        } else {
            trail - self.base
        };
        (lead + self.base, t)
    }

    /// Moves the base when the leading minimum (lane frame) leaves ±2²⁸, so that every lane
    /// stays within the range of `fixed` (rare: only after the strain travelled 128 λ).
    #[inline]
    pub(crate) fn keep_lanes_centred(&mut self, lead_min_lane: i64) {
        if lead_min_lane.unsigned_abs() > 1 << 28 {
            self.rebase(lead_min_lane as i32);
        }
    }

    #[cold]
    fn rebase(&mut self, delta: i32) {
        for l in &mut self.lead {
            *l = l.wrapping_sub(delta);
        }
        self.base += delta as i64;
        for m in &mut self.row_min {
            m.a -= delta as i64;
            m.b += delta as i64;
        }
    }

    /// Whether slips use the lazy pass (exact kernel, and a layout and ISA where it pays): only
    /// then does the lead flip with the driving direction.
    #[inline]
    pub(crate) fn lazy(&self) -> bool {
        self.phys.lazy_trail
    }

    /// a_i = σ⁺_i − s_i, the forward distance to threshold at zero strain (engine units).
    #[inline]
    pub(crate) fn a(&self, i: usize) -> i64 {
        if self.flipped {
            self.w[i] as i64 - self.lead_at(i)
        } else {
            self.lead_at(i)
        }
    }

    /// The cut below which the trailing minimum must be exact at the current strain: a cell
    /// with a trailing distance below it is unstable in the trailing direction.
    #[inline]
    pub(crate) fn trail_cut(&self) -> i64 {
        let u = self.uniform_stress();
        if self.flipped { u } else { u.wrapping_neg() }
    }

    /// The trailing minimum held in `min` (exact or a bound).
    #[inline]
    fn trail_value(&self) -> i64 {
        if self.flipped { self.min.a } else { self.min.b }
    }

    /// The index held with the trailing minimum (meaningful only when it is exact).
    fn min_trail_idx(&self) -> usize {
        if self.flipped {
            self.min.a_idx
        } else {
            self.min.b_idx
        }
    }

    /// Stores the minima of a pass or a refinement.
    #[inline]
    pub(crate) fn set_minima(&mut self, lead: i64, lead_idx: usize, trail: Trail) {
        self.min = to_minima(lead, lead_idx, trail, self.flipped);
        self.trail_exact = trail.exact;
    }

    /// Whether `min` decides stability at the current strain: the trailing minimum is exact
    /// or its bound is at or above the cut.
    #[inline]
    fn decided(&self) -> bool {
        self.trail_exact || self.trail_value() >= self.trail_cut()
    }

    /// `min` with the trailing minimum decided at the current strain, computed by a read-only
    /// scan when it is not (only after the strain was set by hand).
    pub(crate) fn decided_minima(&self) -> Minima {
        if self.decided() {
            self.min
        } else {
            self.exact_minima()
        }
    }

    /// The lowest index of the exact trailing minimum in `min`, read from the lanes: for a
    /// trailing minimum the pass did not locate (it was stable, see `pass::Lazy`).
    #[cold]
    pub(crate) fn locate_trail(&self) -> usize {
        debug_assert!(self.trail_exact, "only an exact minimum is located");
        let v = (self.trail_value() + self.base) as i32;
        super::pass::first_trail(self.phys.isa(), &self.lead, &self.w, v)
    }

    /// Both minima exactly, with their lowest indices.
    pub(crate) fn exact_minima(&self) -> Minima {
        if self.trail_exact {
            let mut m = self.min;
            if self.min_trail_idx() == usize::MAX {
                let i = self.locate_trail();
                if self.flipped {
                    m.a_idx = i;
                } else {
                    m.b_idx = i;
                }
            }
            return m;
        }
        // `scan` reads the trailing distance as its "b" = w − lead.
        let m = scan(&self.lead, &self.w);
        let t = Trail {
            value: self.lanes_to_leads(m.a, m.b).1,
            idx: m.b_idx,
            exact: true,
        };
        let (lead, lead_idx) = self.lead_min();
        to_minima(lead, lead_idx, t, self.flipped)
    }

    /// The leading minimum held in `min` (always exact), with its index.
    #[inline]
    fn lead_min(&self) -> (i64, usize) {
        if self.flipped {
            (self.min.b, self.min.b_idx)
        } else {
            (self.min.a, self.min.a_idx)
        }
    }

    /// Makes the trailing minimum decided at the current strain, refining the block bounds
    /// that are below the cut.
    #[inline]
    pub(crate) fn settle(&mut self) {
        if self.decided() {
            return;
        }
        let cut = self.trail_cut();
        let t = self.trail.refine(&self.lead, &self.w, self.base, cut);
        let (lead, lead_idx) = self.lead_min();
        self.set_minima(lead, lead_idx, t);
    }

    /// Makes the distance in the driving direction the lead: a when `forward`, b otherwise.
    /// One read-write sweep, and every minimum exact afterwards. No-op without the lazy pass.
    #[inline]
    pub(crate) fn orient(&mut self, forward: bool) {
        if !self.lazy() || self.flipped != forward {
            return;
        }
        self.flip(forward);
    }

    /// The sweep of [`Lattice::orient`].
    fn flip(&mut self, forward: bool) {
        // New lead w − (base + lane) = (w − lane) − base: new lanes w − lane, base −base.
        for (l, &w) in self.lead.iter_mut().zip(&self.w) {
            *l = w.wrapping_sub(*l);
        }
        self.base = -self.base;
        self.flipped = !forward;
        // A pass of amplitude 0 with every block flagged: the exact minima, fast.
        let (layout, isa) = (self.phys.layout(), self.phys.isa());
        let all = self.trail.all_blocks();
        let r = layout.pass(
            isa,
            &mut self.lead,
            &self.w,
            0,
            0.0,
            all,
            i64::MAX,
            &mut self.trail.scratch,
        );
        self.trail.adopt_scratch(self.base);
        let (lead, t) = self.lanes_to_leads(r.lead, r.trail);
        self.set_minima(
            lead,
            r.lead_idx,
            Trail {
                value: t,
                idx: r.trail_idx,
                exact: true,
            },
        );
        self.keep_lanes_centred(r.lead);
    }

    /// s_i = s⁰_i + Σ_j G(r_i − r_j) ε^p_j, evaluated directly from ℓ (O(N²) per non-zero ε^p),
    /// with the kernel the dynamics uses.
    pub fn stress_at_zero_from_scratch(&mut self) -> Result<Vec<i64>, ModelError> {
        let (mut s, shift) = self.stored_stress_from_scratch()?;
        for v in &mut s {
            *v = v.wrapping_add(shift);
        }
        Ok(s)
    }

    /// The stored part of the stress at zero strain and the uniform shift, from scratch: for
    /// every cell off ℓ = 0, the terms of every branch it crossed from ℓ = 0, piece by piece,
    /// exactly as its slips added them (O(N²) per crossed branch, scalar code independent of
    /// the slip pass).
    fn stored_stress_from_scratch(&mut self) -> Result<(Vec<i64>, i64), ModelError> {
        let n = self.size();
        let n2 = n * n;
        let limit = self.phys.piece_limit();
        let mut s: Vec<i64> = self.s0.as_ref().clone();
        let mut shift = 0i64;
        let mut incs: Vec<i64> = Vec::new();
        for j in 0..n2 {
            let l = self.ell[j];
            self.land.ensure(j, l)?;
            self.land.ensure(j, 0)?;
            // The signed increments of the slips that lead from ℓ = 0 to ℓ.
            incs.clear();
            if l > 0 {
                incs.extend((0..l).map(|k| self.land.branch(j, k).de));
            } else {
                incs.extend((l..0).map(|k| -self.land.branch(j, k).de));
            }
            if incs.is_empty() {
                continue;
            }
            let g = self.phys.dynamics_table();
            let (jx, jy) = (j % n, j / n);
            for &d in &incs {
                if let Some(l) = self.phys.local() {
                    shift = shift.wrapping_add(l.uniform_term(d));
                }
                for p in pieces(d, limit) {
                    for iy in 0..n {
                        let row = &g[((iy + n - jy) % n) * n..][..n];
                        let out = &mut s[iy * n..iy * n + n];
                        for (ix, o) in out.iter_mut().enumerate() {
                            *o = o.wrapping_add(term(row[(ix + n - jx) % n], p) as i64);
                        }
                    }
                }
            }
        }
        Ok((s, shift))
    }

    /// Refuses a state whose most unstable plastic strength is a runaway excursion (below
    /// −`fixed::MAX_EXCURSION`, 256 λ beyond threshold): the bound that keeps every value a
    /// slip pass touches within 32 bits of the applied stress. `m` holds the minima as `min`
    /// does (a trailing bound is at or above its cut, hence never an excursion).
    #[inline]
    pub(crate) fn check_excursion(&self, m: Minima) -> Result<(), ModelError> {
        let u = self.uniform_stress();
        let xp = m.a.saturating_sub(u);
        let xm = m.b.saturating_add(u);
        if xp < -MAX_EXCURSION || xm < -MAX_EXCURSION {
            let cell = match if xp < xm { m.a_idx } else { m.b_idx } {
                usize::MAX => self.locate_trail(),
                cell => cell,
            };
            return Err(ModelError::StressOutOfRange { cell });
        }
        Ok(())
    }

    /// Rebuilds (a, b, Σs, hash) from (ℓ, ε) and reports whether they equal the maintained ones
    /// bit for bit.
    pub fn recompute(&mut self) -> Result<bool, ModelError> {
        let a_values = |l: &Lattice| (0..l.cells()).map(|i| l.a(i)).collect::<Vec<_>>();
        // The lazy bookkeeping must be sound: the leading minimum exact, the trailing one
        // exact or a valid bound, every block bound below its block's minimum. `scan` of
        // (lead, w) gives both exactly, in lead/trail terms, independently of `min`.
        let m = scan(&self.lead, &self.w);
        let (lead, t) = self.lanes_to_leads(m.a, m.b);
        let trail = Trail {
            value: t,
            idx: m.b_idx,
            exact: true,
        };
        let sound = self.lead_min() == (lead, m.a_idx)
            && if self.trail_exact {
                // An exact minimum's index, once located, is the lowest.
                self.trail_value() == t && [usize::MAX, m.b_idx].contains(&self.min_trail_idx())
            } else {
                self.trail_value() <= t
            }
            && (!self.lazy() || self.trail.valid(&self.lead, &self.w, self.base));
        let exact = to_minima(lead, m.a_idx, trail, self.flipped);
        let before = (
            a_values(self),
            self.w.clone(),
            self.sum_sp,
            self.hash,
            exact,
        );
        let ell = self.ell.clone();
        self.set_configuration(&ell)?;
        Ok(sound
            && before
                == (
                    a_values(self),
                    self.w.clone(),
                    self.sum_sp,
                    self.hash,
                    self.min,
                ))
    }

    /// The shared physics.
    pub fn physics(&self) -> &Arc<Physics> {
        &self.phys
    }

    /// The parameters.
    pub fn params(&self) -> &ModelParams {
        &self.phys.params
    }

    /// Lattice side N.
    pub fn size(&self) -> usize {
        self.phys.params.size
    }

    /// N².
    pub fn cells(&self) -> usize {
        self.ell.len()
    }

    /// The fixed-point scale.
    pub fn scale(&self) -> Scale {
        self.phys.params.scale()
    }

    /// The landscape seed.
    pub fn seed(&self) -> u64 {
        self.land.seed()
    }

    /// The branch index of every cell.
    pub fn configuration(&self) -> &[i32] {
        &self.ell
    }

    /// The configuration hash (see [`config_hash`]).
    pub fn hash(&self) -> u64 {
        self.hash
    }

    /// Slips made since construction.
    pub fn slips(&self) -> u64 {
        self.slips
    }

    /// Forward slips made since construction (the rest were backward).
    pub fn forward_slips(&self) -> u64 {
        self.forward_slips
    }

    /// The applied strain ε.
    pub fn strain(&self) -> f64 {
        self.scale().strain_of(self.e)
    }

    /// The applied strain in engine units (2μ ε).
    pub fn strain_fixed(&self) -> i64 {
        self.e
    }

    /// The uniform stress every cell sees beyond a and b: 2μ ε plus the far-field shift of the
    /// cutoff approximation (just 2μ ε with the exact kernel).
    #[inline]
    pub(crate) fn uniform_stress(&self) -> i64 {
        self.e.wrapping_add(self.shift)
    }

    /// The macroscopic stress Σ = ⟨σ_i⟩, exactly the mean of the local stresses (one O(N²)
    /// sum).
    pub fn macro_stress(&self) -> f64 {
        let n2 = self.cells() as i128;
        self.scale()
            .stress_of_wide(self.e as i128 * n2 + self.field_sum())
            / n2 as f64
    }

    /// Σ_i (σ_i − 2μ ε): the sum of the local stresses at zero applied strain, shift included.
    pub(crate) fn field_sum(&self) -> i128 {
        let n2 = self.cells() as i128;
        let isa = self.phys.isa();
        let lead = n2 * self.base as i128 + super::pass::sum(isa, &self.lead) as i128;
        let sum_a = if self.flipped {
            super::pass::sum(isa, &self.w) as i128 - lead
        } else {
            lead
        };
        self.sum_sp - sum_a + self.cells() as i128 * self.shift as i128
    }

    /// The current branch of cell i (thresholds and increment to the branch above).
    pub fn branch(&self, i: usize) -> &Branch {
        self.land.branch(i, self.ell[i])
    }

    /// Local stress σ_i at the current strain.
    pub fn stress(&self, i: usize) -> f64 {
        let sp = self.branch(i).sp;
        self.scale().stress_of(
            sp.wrapping_sub(self.a(i))
                .wrapping_add(self.uniform_stress()),
        )
    }

    /// The local stress field.
    pub fn stresses(&self) -> Vec<f64> {
        (0..self.cells()).map(|i| self.stress(i)).collect()
    }

    /// Forward plastic strength x⁺_i = σ⁺_{i,ℓ_i} − σ_i.
    pub fn x_plus(&self, i: usize) -> f64 {
        self.scale()
            .stress_of(self.a(i).wrapping_sub(self.uniform_stress()))
    }

    /// b_i = σ⁻_i + s_i, the backward distance to threshold at zero strain (engine units).
    #[inline]
    pub(crate) fn b(&self, i: usize) -> i64 {
        if self.flipped {
            self.lead_at(i)
        } else {
            self.w[i] as i64 - self.lead_at(i)
        }
    }

    /// Backward plastic strength x⁻_i = σ⁻_{i,ℓ_i} + σ_i.
    pub fn x_minus(&self, i: usize) -> f64 {
        self.scale()
            .stress_of(self.b(i).wrapping_add(self.uniform_stress()))
    }

    /// Forward threshold of the current branch of cell i.
    pub fn sigma_plus(&self, i: usize) -> f64 {
        self.scale().stress_of(self.branch(i).sp)
    }

    /// Backward threshold (magnitude) of the current branch of cell i.
    pub fn sigma_minus(&self, i: usize) -> f64 {
        self.scale().stress_of(self.branch(i).sm)
    }

    /// The frozen residual stress s⁰ of the prepared glass, per cell.
    pub fn residual_stress(&self) -> Vec<f64> {
        let sc = self.scale();
        self.s0.iter().map(|&v| sc.stress_of(v)).collect()
    }

    /// The landscape (read only).
    pub fn landscape(&self) -> &Landscape {
        &self.land
    }

    /// Mutable landscape access, to draw branches for inspection.
    pub fn landscape_mut(&mut self) -> &mut Landscape {
        &mut self.land
    }

    /// Stability interval [ε⁻(ℓ), ε⁺(ℓ)] of the current configuration (docs/model.md §4.2), as
    /// strains.
    pub fn stability_interval(&self) -> (f64, f64) {
        let ((lo, _), (hi, _)) = self.stability_interval_fixed();
        let sc = self.scale();
        (sc.strain_of(lo), sc.strain_of(hi))
    }

    /// The same interval in engine units, with the cells that bound it: ((ε⁻, cell), (ε⁺, cell)).
    pub fn stability_interval_fixed(&self) -> ((i64, usize), (i64, usize)) {
        let m = self.exact_minima();
        ((-m.b - self.shift, m.b_idx), (m.a - self.shift, m.a_idx))
    }

    /// Whether every cell is within its thresholds at the current strain.
    pub fn is_stable(&self) -> bool {
        let u = self.uniform_stress();
        let m = self.decided_minima();
        m.a >= u && m.b >= -u
    }

    /// Hamming distance to another configuration, as a fraction of cells (the paper's d_st).
    pub fn distance_to(&self, other: &[i32]) -> f64 {
        crate::model::distance(&self.ell, other)
    }
}

/// Exact access for saving and restoring a state (the fixed-point integers behind the floats).
impl Lattice {
    /// Local stress σ_i at the current strain, in engine stress units: [`Lattice::stress`]
    /// before the conversion, the cutoff's far-field shift included.
    pub fn stress_fixed(&self, i: usize) -> i64 {
        self.branch(i)
            .sp
            .wrapping_sub(self.a(i))
            .wrapping_add(self.uniform_stress())
    }

    /// The frozen residual stress s⁰ of the prepared glass, in engine stress units.
    pub fn residual_stress_fixed(&self) -> &[i64] {
        &self.s0
    }

    /// Sets the applied strain (engine units) without relaxing: the configuration keeps its
    /// branches, so it may become unstable. The strain must be in range (see
    /// [`ModelParams::check_strain`]).
    pub fn set_strain_fixed(&mut self, e: i64) -> Result<(), ModelError> {
        let sc = self.scale();
        self.params().check_strain("strain", sc.strain_of(e))?;
        self.e = e;
        Ok(())
    }
}

/// The minima of 64-bit leads and of w − lead (as `pass::scan`, for the rare 64-bit paths).
pub(crate) fn scan64(lead: &[i64], w: &[i32]) -> Minima {
    let mut m = Minima::NONE;
    for (i, (&x, &wi)) in lead.iter().zip(w).enumerate() {
        let y = wi as i64 - x;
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
    use crate::model::{ModelParams, NoObserver, Preparation, build};

    #[test]
    fn the_base_moves_on_long_drives_and_the_lanes_stay_small() {
        let p = ModelParams {
            lambda: 1e-3,
            ..ModelParams::with_size(16)
        };
        let (mut lat, _) = build(p, 5, Preparation::POORLY_AGED).unwrap();
        let b0 = lat.base;
        lat.drive_to(0.3, &mut NoObserver).unwrap();
        assert!(lat.base.abs_diff(b0) > 1 << 28, "the base did not move");
        assert!(lat.lead.iter().all(|l| l.unsigned_abs() < 1 << 30));
        assert!(lat.recompute().unwrap());
        lat.drive_to(-0.3, &mut NoObserver).unwrap();
        assert!(lat.lead.iter().all(|l| l.unsigned_abs() < 1 << 30));
        assert!(lat.recompute().unwrap());
    }

    /// With a cutoff kernel the uniform far-field shift is part of every local stress, in engine
    /// units as in floats.
    #[test]
    fn the_exact_stress_includes_the_cutoff_shift() {
        let mut p = ModelParams::with_size(32);
        p.kernel.cutoff = Some(4.0);
        let (mut lat, _) = build(p, 3, Preparation::POORLY_AGED).unwrap();
        lat.drive_to(0.02, &mut NoObserver).unwrap();
        assert_ne!(lat.shift, 0, "a cutoff this short shifts the far field");
        let sc = lat.scale();
        for i in 0..lat.cells() {
            assert_eq!(sc.stress_of(lat.stress_fixed(i)), lat.stress(i), "cell {i}");
        }
    }
}
