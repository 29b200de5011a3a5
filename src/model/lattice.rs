//! The state of one realization: branch indices ℓ, applied strain, and the maintained stresses.
//!
//! The state proper is (ℓ, ε): everything else is derived. The engine keeps a_i = σ⁺_{i,ℓ_i} − s_i
//! and b_i = σ⁻_{i,ℓ_i} + s_i in fixed point (see `fixed` and `pass`), where
//! s_i = s⁰_i + Σ_j G(r_i − r_j) ε^p_{j,ℓ_j} is the stress at zero applied strain. Because the
//! arithmetic is exact, the maintained values always equal a from-scratch evaluation of (ℓ, ε)
//! ([`Lattice::recompute`] checks this).

use std::sync::Arc;

use super::error::ModelError;
use super::fixed::Scale;
use super::kernel::Kernel;
use super::landscape::{Branch, Landscape};
use super::local::LocalLayout;
use super::params::ModelParams;
use super::pass::{Isa, KernelLayout, Minima, scan};
use super::rng::mix64;

/// Everything shared by all realizations of one parameter set: the kernel and its fast layout.
#[derive(Debug)]
pub struct Physics {
    params: ModelParams,
    kernel: Kernel,
    layout: KernelLayout,
    local: Option<LocalLayout>,
    isa: Isa,
}

impl Physics {
    /// Validates the parameters and computes the propagator.
    pub fn new(params: ModelParams) -> Result<Arc<Physics>, ModelError> {
        Self::with_isa(params, Isa::detect())
    }

    /// As [`Physics::new`], forcing one compiled variant of the slip pass (for tests and benches).
    pub fn with_isa(params: ModelParams, isa: Isa) -> Result<Arc<Physics>, ModelError> {
        params.validate()?;
        let isa = if isa.supported() { isa } else { Isa::Portable };
        let kernel = Kernel::new(params.size, &params.kernel);
        let layout = KernelLayout::for_isa(params.size, kernel.fixed(), isa);
        // A cutoff that covers the whole lattice is no approximation.
        let local = params
            .kernel
            .cutoff
            .filter(|&rc| rc < params.size as f64 / 2.0)
            .map(|rc| LocalLayout::new(&kernel, rc));
        Ok(Arc::new(Physics {
            params,
            kernel,
            layout,
            local,
            isa,
        }))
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

    /// Σ_r of the kernel the dynamics uses, in engine units.
    pub fn kernel_sum(&self) -> i64 {
        match &self.local {
            Some(l) => l.sum(),
            None => self.kernel.fixed_sum(),
        }
    }

    /// The table the dynamics convolves with (the windowed one under the cutoff).
    fn dynamics_table(&self) -> &[i32] {
        match &self.local {
            Some(l) => l.table(),
            None => self.kernel.fixed(),
        }
    }
}

/// Zobrist-style contribution of cell i on branch ℓ to the configuration hash.
#[inline]
pub(crate) fn zobrist(cell: usize, ell: i32) -> u64 {
    mix64(((cell as u64) << 32) ^ (ell as u32 as u64))
}

/// The hash of a whole configuration: XOR over cells of [`zobrist`]. Equal configurations have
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
    /// Distance to the forward threshold at zero strain, σ⁺ − s (see `pass`).
    pub(crate) a: Vec<i64>,
    /// Width of the current branch, σ⁺ + σ⁻: the backward distance is w − a.
    pub(crate) w: Vec<i64>,
    pub(crate) e: i64,
    pub(crate) min: Minima,
    pub(crate) sum_s: i128,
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
            a: vec![0; n2],
            w: vec![0; n2],
            e: 0,
            min: scan(&[], &[]),
            sum_s: 0,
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
        for (i, &si) in s.iter().enumerate() {
            let br = *self.land.branch(i, self.ell[i]);
            self.a[i] = br.sp.wrapping_sub(si);
            self.w[i] = br.sp.wrapping_add(br.sm);
        }
        self.shift = shift;
        self.sum_s = s.iter().map(|&v| v as i128).sum::<i128>() + n2 as i128 * shift as i128;
        self.hash = config_hash(&self.ell);
        self.min = match self.phys.local() {
            Some(l) => l.rebuild(&self.a, &self.w, &mut self.row_min),
            None => scan(&self.a, &self.w),
        };
        Ok(())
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

    /// The stored part of the stress at zero strain and the uniform shift, from scratch.
    fn stored_stress_from_scratch(&mut self) -> Result<(Vec<i64>, i64), ModelError> {
        let n = self.size();
        let n2 = n * n;
        let mut eps = vec![0i64; n2];
        for (j, e) in eps.iter_mut().enumerate() {
            *e = self.land.plastic_strain(j, self.ell[j])?;
            self.land.ensure(j, self.ell[j])?;
        }
        let g = self.phys.dynamics_table();
        let shift = match self.phys.local() {
            Some(l) => eps.iter().fold(0i64, |acc, &e| {
                acc.wrapping_add(e.wrapping_mul(l.uniform() as i64))
            }),
            None => 0,
        };
        let mut s: Vec<i64> = self.s0.as_ref().clone();
        for (j, &ep) in eps.iter().enumerate() {
            if ep == 0 {
                continue;
            }
            let (jx, jy) = (j % n, j / n);
            for iy in 0..n {
                let row = &g[((iy + n - jy) % n) * n..][..n];
                let out = &mut s[iy * n..iy * n + n];
                for (ix, o) in out.iter_mut().enumerate() {
                    let gv = row[(ix + n - jx) % n] as i64;
                    *o = o.wrapping_add(gv.wrapping_mul(ep));
                }
            }
        }
        Ok((s, shift))
    }

    /// Rebuilds (a, b, Σs, hash) from (ℓ, ε) and reports whether they equal the maintained ones
    /// bit for bit.
    pub fn recompute(&mut self) -> Result<bool, ModelError> {
        let before = (
            self.a.clone(),
            self.w.clone(),
            self.sum_s,
            self.hash,
            self.min,
        );
        let ell = self.ell.clone();
        self.set_configuration(&ell)?;
        Ok(before
            == (
                self.a.clone(),
                self.w.clone(),
                self.sum_s,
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

    /// The macroscopic stress Σ = ⟨σ_i⟩.
    pub fn macro_stress(&self) -> f64 {
        let n2 = self.cells() as i128;
        self.scale()
            .stress_of_wide(self.e as i128 * n2 + self.sum_s)
            / n2 as f64
    }

    /// The current branch of cell i (thresholds and increment to the branch above).
    pub fn branch(&self, i: usize) -> &Branch {
        self.land.branch(i, self.ell[i])
    }

    /// Local stress σ_i at the current strain.
    pub fn stress(&self, i: usize) -> f64 {
        let sp = self.branch(i).sp;
        self.scale().stress_of(
            sp.wrapping_sub(self.a[i])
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
            .stress_of(self.a[i].wrapping_sub(self.uniform_stress()))
    }

    /// b_i = σ⁻_i + s_i, the backward distance to threshold at zero strain (engine units).
    #[inline]
    pub(crate) fn b(&self, i: usize) -> i64 {
        self.w[i].wrapping_sub(self.a[i])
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

    /// Stability interval [ε⁻(ℓ), ε⁺(ℓ)] of the current configuration (spec §4), as strains.
    pub fn stability_interval(&self) -> (f64, f64) {
        let ((lo, _), (hi, _)) = self.stability_interval_fixed();
        let sc = self.scale();
        (sc.strain_of(lo), sc.strain_of(hi))
    }

    /// The same interval in engine units, with the cells that bound it: ((ε⁻, cell), (ε⁺, cell)).
    pub fn stability_interval_fixed(&self) -> ((i64, usize), (i64, usize)) {
        (
            (-self.min.b - self.shift, self.min.b_idx),
            (self.min.a - self.shift, self.min.a_idx),
        )
    }

    /// Whether every cell is within its thresholds at the current strain.
    pub fn is_stable(&self) -> bool {
        let u = self.uniform_stress();
        self.min.a >= u && self.min.b >= -u
    }

    /// Hamming distance to another configuration, as a fraction of cells (the paper's d_st).
    pub fn distance_to(&self, other: &[i32]) -> f64 {
        crate::model::distance(&self.ell, other)
    }
}

/// Exact access for saving and restoring a state (the fixed-point integers behind the floats).
impl Lattice {
    /// Local stress σ_i at the current strain, in engine stress units.
    pub fn stress_fixed(&self, i: usize) -> i64 {
        self.branch(i)
            .sp
            .wrapping_sub(self.a[i])
            .wrapping_add(self.e)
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
