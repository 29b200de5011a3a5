//! Athermal quasi-static driving: jump to the next instability, then relax the avalanche at fixed
//! strain, in either direction, with both slip directions active (docs/model.md §6).
//!
//! Granularity, finest first: [`Lattice::relax_step`] (one slip, or one synchronous sweep),
//! [`Lattice::advance`] (move the strain up to the next instability and trigger it),
//! [`Lattice::avalanche`] (advance and relax), [`Lattice::drive_to`] (all avalanches up to a
//! target strain). Each reports its slips to an [`Observer`]; with [`NoObserver`] the reporting
//! compiles away.

use super::brent::Brent;
use super::error::ModelError;
use super::lattice::{Lattice, scan64, zobrist};
use super::params::AvalancheRule;
use super::pass::Minima;
use super::trail::Trail;

/// One plastic slip of one cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlipEvent {
    /// Linear index of the cell (y·N + x).
    pub cell: usize,
    /// +1 forward (ℓ → ℓ+1), −1 backward.
    pub dir: i8,
    /// Branch before the slip.
    pub ell_before: i32,
    /// Branch after.
    pub ell_after: i32,
    /// Applied strain at the slip.
    pub strain: f64,
    /// Signed plastic-strain increment of the cell.
    pub plastic_strain: f64,
    /// Drop of the cell's own stress, |G(0)|·Δε (positive).
    pub stress_drop: f64,
    /// Drop of the macroscopic stress, 2μΔε/N² (signed along the slip).
    pub macro_stress_drop: f64,
}

/// A finished avalanche.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Avalanche {
    /// Applied strain at which it happened.
    pub strain: f64,
    /// The cell that became unstable first.
    pub trigger: usize,
    /// Direction of the driving (+1 forward, −1 backward).
    pub drive_dir: i8,
    /// Number of slips, trigger included.
    pub slips: u64,
    /// Slips forward.
    pub forward: u64,
    /// Slips backward.
    pub backward: u64,
    /// Macroscopic stress at the trigger strain, before the first slip.
    pub stress_before: f64,
    /// Macroscopic stress after relaxation.
    pub stress_after: f64,
}

/// Receives the events of the dynamics. Every method has an empty default.
pub trait Observer {
    /// Whether events should be built at all; `false` lets the compiler drop the reporting.
    const ACTIVE: bool = true;
    /// One slip.
    fn slip(&mut self, _e: &SlipEvent) {}
    /// An avalanche has settled.
    fn avalanche(&mut self, _a: &Avalanche) {}
}

/// The observer that observes nothing.
pub struct NoObserver;

impl Observer for NoObserver {
    const ACTIVE: bool = false;
}

/// Collects every slip (for tests and the explorer's history).
#[derive(Debug, Default, Clone)]
pub struct Recorder {
    /// Slips in order.
    pub slips: Vec<SlipEvent>,
    /// Avalanches in order.
    pub avalanches: Vec<Avalanche>,
}

impl Observer for Recorder {
    fn slip(&mut self, e: &SlipEvent) {
        self.slips.push(*e);
    }
    fn avalanche(&mut self, a: &Avalanche) {
        self.avalanches.push(*a);
    }
}

/// Forwards every event to the observer it wraps and keeps the cells that slipped (for the
/// error of a confirmed loop).
struct Tee<'a, O> {
    inner: &'a mut O,
    cells: Vec<usize>,
}

impl<O: Observer> Observer for Tee<'_, O> {
    fn slip(&mut self, e: &SlipEvent) {
        self.cells.push(e.cell);
        if O::ACTIVE {
            self.inner.slip(e);
        }
    }
    fn avalanche(&mut self, a: &Avalanche) {
        if O::ACTIVE {
            self.inner.avalanche(a);
        }
    }
}

/// What [`Lattice::advance`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Advance {
    /// The target strain was reached without an instability.
    Reached,
    /// A cell reached its threshold before the target and slipped; the state is now possibly
    /// mid-avalanche.
    Triggered(usize),
}

/// Totals of a drive.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DriveStats {
    /// Avalanches triggered.
    pub avalanches: u64,
    /// Slips in all.
    pub slips: u64,
    /// The largest avalanche.
    pub largest: u64,
}

impl DriveStats {
    /// Adds an avalanche.
    pub fn add(&mut self, a: &Avalanche) {
        self.avalanches += 1;
        self.slips += a.slips;
        self.largest = self.largest.max(a.slips);
    }

    /// Adds the totals of another drive.
    pub fn merge(&mut self, o: &DriveStats) {
        self.avalanches += o.avalanches;
        self.slips += o.slips;
        self.largest = self.largest.max(o.largest);
    }
}

impl Lattice {
    /// Slips cell `j` by one branch in direction `dir` (±1) at the current strain, whatever its
    /// stability, and updates every stress.
    #[inline(always)]
    pub fn slip<O: Observer>(&mut self, j: usize, dir: i8, obs: &mut O) -> Result<(), ModelError> {
        let l = self.ell[j];
        let (old, new, d) = if dir > 0 {
            self.land.ensure(j, l + 1)?;
            let old = *self.land.branch(j, l);
            (old, *self.land.branch(j, l + 1), old.de)
        } else {
            self.land.ensure(j, l - 1)?;
            let below = *self.land.branch(j, l - 1);
            (*self.land.branch(j, l), below, -below.de)
        };
        let nl = l + dir as i32;
        let a_new = self.a(j) + (new.sp - old.sp);
        // Thresholds are clamped at 2²⁷, so a width fits 32 bits.
        let w_new = new.sp + new.sm;
        self.w[j] = w_new as i32;
        let lead_new = if self.flipped { w_new - a_new } else { a_new };
        // Within the range rules of `fixed`, the new lead is near the old one.
        self.lead[j] = (lead_new - self.base) as i32;
        self.ell[j] = nl;
        self.hash ^= zobrist(j, l) ^ zobrist(j, nl);
        let lazy = self.lazy();
        let cut = self.trail_cut();
        let layout = self.phys.layout();
        let isa = self.phys.isa();
        // a −= term(G, d), so a lead b = w − a gets +term(G, d) = −term(G, −d): the pass
        // subtracts the terms of −d.
        let dl = if self.flipped { d.wrapping_neg() } else { d };
        if d.unsigned_abs() > self.phys.piece_limit() as u64 || self.phys.wide_slips {
            self.slip_wide(j, d);
        } else if let Some(local) = self.phys.local() {
            let m = local.apply(&mut self.lead, &self.w, &mut self.row_min, j, d);
            self.shift = self.shift.wrapping_add(local.uniform_term(d));
            let (lead, trail) = self.lanes_to_leads(m.a, m.b);
            self.min = Minima {
                a: lead,
                a_idx: m.a_idx,
                b: trail,
                b_idx: m.b_idx,
            };
            self.keep_lanes_centred(m.a);
        } else {
            let need = if lazy {
                let limit = layout.limit() as u64;
                self.trail
                    .loosen(layout.reach_q(j), dl.unsigned_abs(), limit, cut)
            } else {
                u64::MAX
            };
            // A trailing minimum at or above the cut is stable at this strain: its cell is not
            // needed now (and is located on demand, `locate_trail`).
            let locate_below = cut.saturating_add(self.base);
            let r = layout.pass(
                isa,
                &mut self.lead,
                &self.w,
                j,
                dl as f32,
                need,
                locate_below,
                &mut self.trail.scratch,
            );
            let (lead, tmin) = self.lanes_to_leads(r.lead, r.trail);
            let t = if lazy {
                let t_j = self.w[j] as i64 - self.lead_at(j);
                self.trail.finish(
                    need,
                    tmin,
                    r.trail_idx,
                    j,
                    t_j,
                    cut,
                    &self.lead,
                    &self.w,
                    self.base,
                )
            } else {
                Trail {
                    value: tmin,
                    idx: r.trail_idx,
                    exact: true,
                }
            };
            self.set_minima(lead, r.lead_idx, t);
            self.keep_lanes_centred(r.lead);
        }
        self.sum_sp += (new.sp - old.sp) as i128;
        self.slips += 1;
        self.forward_slips += (dir > 0) as u64;
        if O::ACTIVE {
            let sc = self.scale();
            let de = sc.inc_of(d);
            obs.slip(&SlipEvent {
                cell: j,
                dir,
                ell_before: l,
                ell_after: nl,
                strain: sc.strain_of(self.e),
                plastic_strain: de,
                stress_drop: -self.phys.kernel().self_term() * de.abs(),
                macro_stress_drop: 2.0 * de / self.cells() as f64,
            });
        }
        self.check_excursion(self.min)
    }

    /// The rare slip whose increment needs more than one piece (beyond 16 λ with the physical
    /// kernel): applied to the leads in 64 bits, then the lanes are rebuilt around the new
    /// leading minimum, so no lane can overflow however large the increment. Same results as
    /// the 32-bit pass, which cannot take such an increment without the risk of overflow.
    #[cold]
    fn slip_wide(&mut self, j: usize, d: i64) {
        let mut lead = self.leads();
        if let Some(local) = self.phys.local() {
            local.apply_i64(&mut lead, j, d);
            self.shift = self.shift.wrapping_add(local.uniform_term(d));
        } else {
            let dl = if self.flipped { d.wrapping_neg() } else { d };
            self.phys.layout().apply_i64(&mut lead, j, dl);
        }
        let m = scan64(&lead, &self.w);
        self.set_lanes(&lead, m.a);
        self.set_minima(
            m.a,
            m.a_idx,
            Trail {
                value: m.b,
                idx: m.b_idx,
                exact: true,
            },
        );
        if let Some(local) = self.phys.local() {
            local.rebuild(&self.lead, &self.w, &mut self.row_min);
        }
        if self.lazy() {
            self.trail.reset_exact(&self.lead, &self.w, self.base);
        }
    }

    /// The most unstable cell and its slip direction, or None when stable. The most negative
    /// plastic strength wins; ties go to the lowest index.
    #[inline(always)]
    pub fn most_unstable(&self) -> Option<(usize, i8)> {
        let u = self.uniform_stress();
        // A trailing minimum that is only a bound is at or above its cut here, so its
        // direction is stable and the comparison below still picks the right cell.
        let mut m = self.decided_minima();
        let xp = m.a.wrapping_sub(u);
        let xm = m.b.wrapping_add(u);
        if xp >= 0 && xm >= 0 {
            return None;
        }
        // An unstable trailing minimum is exact; its cell is located if the pass left it
        // (only after the strain was set by hand since).
        if xp < 0 && m.a_idx == usize::MAX {
            m.a_idx = self.locate_trail();
        }
        if xm < 0 && m.b_idx == usize::MAX {
            m.b_idx = self.locate_trail();
        }
        if xp < xm || (xp == xm && m.a_idx <= m.b_idx) {
            Some((m.a_idx, 1))
        } else {
            Some((m.b_idx, -1))
        }
    }

    /// [`Lattice::most_unstable`] after making the trailing minimum exact where it matters, so
    /// that the read-only fallback scan is never needed on the hot path.
    #[inline(always)]
    fn settled_most_unstable(&mut self) -> Option<(usize, i8)> {
        self.settle();
        self.most_unstable()
    }

    /// Every unstable cell with its direction, in index order.
    pub fn unstable_cells(&self) -> Vec<(usize, i8)> {
        let mut v = Vec::new();
        let u = self.uniform_stress();
        for i in 0..self.cells() {
            if self.a(i).wrapping_sub(u) < 0 {
                v.push((i, 1));
            } else if self.b(i).wrapping_add(u) < 0 {
                v.push((i, -1));
            }
        }
        v
    }

    /// One step of relaxation under the model's rule: one slip of the most unstable cell
    /// (sequential) or one sweep in which every unstable cell slips (synchronous). Returns the
    /// number of slips (0 when the state was already stable).
    #[inline(always)]
    pub fn relax_step<O: Observer>(&mut self, obs: &mut O) -> Result<u64, ModelError> {
        match self.phys.params().rule {
            AvalancheRule::Sequential => match self.settled_most_unstable() {
                None => Ok(0),
                Some((j, d)) => {
                    self.slip(j, d, obs)?;
                    Ok(1)
                }
            },
            AvalancheRule::Synchronous | AvalancheRule::Hybrid => {
                let cells = self.unstable_cells();
                for &(j, d) in &cells {
                    self.slip(j, d, obs)?;
                }
                Ok(cells.len() as u64)
            }
        }
    }

    /// Relaxes at fixed strain until stable. Stops with [`ModelError::AvalancheLoop`] if the
    /// configuration repeats (it would repeat forever) and [`ModelError::AvalancheCap`] past the
    /// slip cap. Returns the number of slips.
    #[inline]
    pub fn relax<O: Observer>(&mut self, obs: &mut O) -> Result<u64, ModelError> {
        if !O::ACTIVE && self.phys.fused16 {
            return self.relax16(obs);
        }
        let cap = self.phys.params().effective_avalanche_cap();
        let mut slips = 0u64;
        // Brent's cycle detection on the configuration hash: O(1) per step, no memory.
        let mut loops = Brent::new(self.hash);
        loop {
            let k = self.relax_step(obs)?;
            if k == 0 {
                return Ok(slips);
            }
            slips += k;
            if let Some(period) = loops.hit(self.hash) {
                slips += self.confirm_loop(period, obs)?;
            }
            loops.advance(self.hash);
            if slips > cap {
                return Err(self.cap_error(slips, obs));
            }
        }
    }

    /// A hash match after `period` steps: run one more period and compare configurations.
    /// Public for drivers that relax a step at a time (`protocol::drive`) and keep their own
    /// Brent detector, so a loop is reported exactly as [`Lattice::relax`] reports it. Returns
    /// the slips it made (the period it ran, and under the hybrid rule the sequential end of the
    /// avalanche).
    #[cold]
    pub fn confirm_loop<O: Observer>(
        &mut self,
        period: u64,
        obs: &mut O,
    ) -> Result<u64, ModelError> {
        let start = self.ell.clone();
        let mut cells = Vec::new();
        let mut rec = Recorder::default();
        let mut slips = 0;
        for _ in 0..period {
            slips += self.relax_step(&mut rec)?;
        }
        for s in &rec.slips {
            if O::ACTIVE {
                obs.slip(s);
            }
            cells.push(s.cell);
        }
        if self.ell == start {
            if self.phys.params().rule == AvalancheRule::Hybrid {
                // The sweeps oscillate: the avalanche is finished one slip at a time.
                return Ok(slips + self.finish_sequentially(obs)?);
            }
            cells.sort_unstable();
            cells.dedup();
            return Err(ModelError::AvalancheLoop {
                strain: self.strain(),
                period: slips,
                cells,
            });
        }
        Ok(slips)
    }

    /// The hybrid rule's way out of an oscillation of synchronous sweeps (docs/model.md §6.2):
    /// relaxes to a stable configuration one slip at a time, most unstable first, exactly as the
    /// sequential rule does, with its own loop detector and the avalanche cap. Leaves the
    /// lattice stable.
    #[cold]
    fn finish_sequentially<O: Observer>(&mut self, obs: &mut O) -> Result<u64, ModelError> {
        let cap = self.phys.params().effective_avalanche_cap();
        let mut slips = 0u64;
        let mut loops = Brent::new(self.hash);
        while let Some((j, d)) = self.settled_most_unstable() {
            self.slip(j, d, obs)?;
            slips += 1;
            if let Some(lam) = loops.hit(self.hash) {
                // Confirm by one more period, one slip at a time.
                let start = self.ell.clone();
                let mut cells = Vec::new();
                for _ in 0..lam {
                    let Some((j, d)) = self.settled_most_unstable() else {
                        return Ok(slips);
                    };
                    self.slip(j, d, obs)?;
                    slips += 1;
                    cells.push(j);
                }
                if self.ell == start {
                    cells.sort_unstable();
                    cells.dedup();
                    return Err(ModelError::AvalancheLoop {
                        strain: self.strain(),
                        period: lam,
                        cells,
                    });
                }
            }
            loops.advance(self.hash);
            if slips > cap {
                return Err(self.cap_error(slips, obs));
            }
        }
        Ok(slips)
    }

    /// The error of an avalanche that passed the cap after `slips` relaxation slips, naming the
    /// cells that keep slipping (a window of further steps is run). Public for step-at-a-time
    /// drivers, like [`Lattice::confirm_loop`].
    #[cold]
    pub fn cap_error<O: Observer>(&mut self, slips: u64, _obs: &mut O) -> ModelError {
        // Name the cells that keep slipping: look at a window of further steps.
        let mut rec = Recorder::default();
        for _ in 0..1000 {
            if matches!(self.relax_step(&mut rec), Ok(0) | Err(_)) {
                break;
            }
        }
        let mut counts: Vec<(usize, usize)> = Vec::new();
        let mut by_cell = std::collections::BTreeMap::new();
        for s in &rec.slips {
            *by_cell.entry(s.cell).or_insert(0usize) += 1;
        }
        counts.extend(by_cell);
        counts.sort_by(|x, y| y.1.cmp(&x.1).then(x.0.cmp(&y.0)));
        ModelError::AvalancheCap {
            strain: self.strain(),
            slips,
            cells: counts.into_iter().take(16).map(|c| c.0).collect(),
        }
    }

    /// Moves the strain toward `target` up to the next instability. If a cell reaches its
    /// threshold strictly before the target, the strain stops there and that cell slips
    /// (lowest index among ties). Needs a stable configuration.
    #[inline(always)]
    pub fn advance<O: Observer>(
        &mut self,
        target_fixed: i64,
        obs: &mut O,
    ) -> Result<Advance, ModelError> {
        if target_fixed != self.e {
            self.orient(target_fixed > self.e);
        }
        self.settle();
        if !self.is_stable() {
            return Err(ModelError::Unstable);
        }
        if target_fixed >= self.e {
            // Forward: the next instability is at e = min a (less the uniform shift).
            let reach = self.min.a - self.shift;
            if reach >= target_fixed {
                self.e = target_fixed;
                return Ok(Advance::Reached);
            }
            self.e = reach;
            let j = match self.min.a_idx {
                usize::MAX => self.locate_trail(),
                j => j,
            };
            self.trigger(j, 1, obs)?;
            Ok(Advance::Triggered(j))
        } else {
            let reach = -self.min.b - self.shift;
            if reach <= target_fixed {
                self.e = target_fixed;
                return Ok(Advance::Reached);
            }
            self.e = reach;
            // The trailing b of an unflipped lattice (without the lazy pass) may be unlocated.
            let j = match self.min.b_idx {
                usize::MAX => self.locate_trail(),
                j => j,
            };
            self.trigger(j, -1, obs)?;
            Ok(Advance::Triggered(j))
        }
    }

    /// The trigger's slip in [`Lattice::advance`]: the fused one when nobody listens.
    #[inline(always)]
    fn trigger<O: Observer>(&mut self, j: usize, dir: i8, obs: &mut O) -> Result<(), ModelError> {
        if !O::ACTIVE && self.phys.fused16 {
            self.slip16(j, dir, obs)
        } else {
            self.slip(j, dir, obs)
        }
    }

    /// Converts a strain to engine units, checking its range.
    pub fn strain_target(&self, eps: f64) -> Result<i64, ModelError> {
        self.params().check_strain("target strain", eps)?;
        Ok(self.scale().strain_to_fixed(eps))
    }

    /// The next avalanche on the way to `target` (engine units): None if the target is reached
    /// first.
    #[inline]
    pub fn avalanche<O: Observer>(
        &mut self,
        target_fixed: i64,
        obs: &mut O,
    ) -> Result<Option<Avalanche>, ModelError> {
        // The field before the trigger slips (only when someone listens: it is an O(N²) sum).
        let sum_before = if O::ACTIVE { self.field_sum() } else { 0 };
        let dir = if target_fixed >= self.e { 1 } else { -1 };
        let f0 = self.forward_slips;
        match self.advance(target_fixed, obs)? {
            Advance::Reached => Ok(None),
            Advance::Triggered(j) => {
                // Σ just before the trigger slipped: the old plastic strain at the new strain.
                let n2 = self.cells() as i128;
                let before = if O::ACTIVE {
                    self.scale()
                        .stress_of_wide(self.e as i128 * n2 + sum_before)
                        / n2 as f64
                } else {
                    0.0
                };
                let extra = self.relax(obs)?;
                let total = 1 + extra;
                let av = Avalanche {
                    strain: self.strain(),
                    trigger: j,
                    drive_dir: dir,
                    slips: total,
                    forward: self.forward_slips - f0,
                    backward: total - (self.forward_slips - f0),
                    stress_before: before,
                    stress_after: if O::ACTIVE { self.macro_stress() } else { 0.0 },
                };
                if O::ACTIVE {
                    obs.avalanche(&av);
                }
                Ok(Some(av))
            }
        }
    }

    /// Drives the strain monotonically to `target` (engine units), relaxing every avalanche.
    pub fn drive_to_fixed<O: Observer>(
        &mut self,
        target_fixed: i64,
        obs: &mut O,
    ) -> Result<DriveStats, ModelError> {
        if !self.is_stable() {
            self.relax(obs)?;
        }
        let mut st = DriveStats::default();
        // Avalanches that follow each other at one strain (a cell left exactly at threshold)
        // can return to a configuration already seen: the drive would then never advance.
        // Brent's detector over the configurations between such avalanches catches it.
        let mut at = self.e;
        let mut loops = Brent::new(self.hash);
        while let Some(av) = self.avalanche(target_fixed, obs)? {
            st.add(&av);
            if self.e != at {
                at = self.e;
                loops = Brent::new(self.hash);
                continue;
            }
            if let Some(period) = loops.hit(self.hash) {
                st.merge(&self.confirm_drive_loop(period, target_fixed, obs)?);
            }
            loops.advance(self.hash);
        }
        Ok(st)
    }

    /// `period` avalanches at one strain came back to a hashed configuration: run as many more
    /// and compare whole configurations. Every slip and avalanche of the repeat reaches `obs`
    /// (it happened, loop or not); its totals are returned. Public for step-at-a-time drivers,
    /// like [`Lattice::confirm_loop`].
    #[cold]
    pub fn confirm_drive_loop<O: Observer>(
        &mut self,
        period: u64,
        target_fixed: i64,
        obs: &mut O,
    ) -> Result<DriveStats, ModelError> {
        let start = self.ell.clone();
        let e0 = self.e;
        let mut tee = Tee {
            inner: obs,
            cells: Vec::new(),
        };
        let mut st = DriveStats::default();
        for _ in 0..period {
            match self.avalanche(target_fixed, &mut tee)? {
                Some(av) => st.add(&av),
                None => return Ok(st),
            }
            if self.e != e0 {
                return Ok(st);
            }
        }
        if self.ell == start {
            let mut cells = tee.cells;
            let period = cells.len() as u64;
            cells.sort_unstable();
            cells.dedup();
            return Err(ModelError::AvalancheLoop {
                strain: self.strain(),
                period,
                cells,
            });
        }
        Ok(st)
    }

    /// Drives the strain monotonically to `eps`, relaxing every avalanche.
    pub fn drive_to<O: Observer>(
        &mut self,
        eps: f64,
        obs: &mut O,
    ) -> Result<DriveStats, ModelError> {
        let t = self.strain_target(eps)?;
        self.drive_to_fixed(t, obs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{ModelParams, Preparation, build};

    #[test]
    fn a_drive_repeat_that_is_no_loop_reports_its_avalanche() {
        // Brent's detector asks for a confirmation; the first avalanche of the repeat moves the
        // strain, so it is no loop. That avalanche happened: its slips and its end reach the
        // caller's observer, exactly as a plain avalanche reports them, and count in the totals.
        let (mut lat, _) = build(ModelParams::with_size(8), 2, Preparation::POORLY_AGED).unwrap();
        let target = lat.strain_target(0.05).unwrap();
        let mut plain = lat.clone();
        let mut want = Recorder::default();
        let av = plain.avalanche(target, &mut want).unwrap().unwrap();
        assert_ne!(plain.strain_fixed(), lat.strain_fixed());
        let mut got = Recorder::default();
        let st = lat.confirm_drive_loop(3, target, &mut got).unwrap();
        assert!(!want.slips.is_empty());
        assert_eq!(got.slips, want.slips);
        assert_eq!(got.avalanches, vec![av]);
        assert_eq!((st.avalanches, st.slips), (1, av.slips));
        assert_eq!(lat.configuration(), plain.configuration());
    }
}
