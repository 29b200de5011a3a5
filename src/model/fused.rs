//! The slip loop of the commonest case, fused: every glass of the paper's figures is an N = 16
//! lattice under the sequential rule with the exact kernel, driven with no observer. There
//! [`Lattice::slip`] and [`Lattice::relax`] decide on every slip what the physics decided
//! once (the lazy trailing minimum, the cutoff, the wide path, the pass variant, the rule), so
//! this loop takes those decisions as made (`Physics::fused16`) and keeps only the slip's own
//! work: the two branches, the lanes of the slipping cell, the hash, the direct pass, the
//! minima, the excursion check and Brent's detector. The same operations on the same values
//! in the same order: results are bit-identical to the general path, which still takes every
//! rare case (a branch to draw, an increment of several pieces, a loop to confirm, the cap).

use super::brent::Brent;
use super::dynamics::Observer;
use super::error::ModelError;
use super::fixed::MAX_EXCURSION;
use super::lattice::{Lattice, zobrist};
use super::pass::Minima;

impl Lattice {
    /// [`Lattice::slip`] under `Physics::fused16` with an observer that is not active: the
    /// same state afterwards and the same error, if any.
    #[inline(always)]
    pub(super) fn slip16<O: Observer>(
        &mut self,
        j: usize,
        dir: i8,
        obs: &mut O,
    ) -> Result<(), ModelError> {
        debug_assert!(self.phys.fused16 && !O::ACTIVE && !self.flipped && self.trail_exact);
        let l = self.ell[j];
        let layout = self.phys.layout();
        let Some((old, new)) = self.land.held_pair(j, l, dir) else {
            // A branch to draw (or refuse): the general slip does it.
            return self.slip(j, dir, obs);
        };
        let d = if dir > 0 { old.de } else { -new.de };
        if d.unsigned_abs() > layout.limit() as u64 {
            return self.slip(j, dir, obs);
        }
        let nl = l + dir as i32;
        // Unflipped (no lazy pass): the lead is a; the lane moves by σ⁺'s change, and the
        // slice index is checked once for both arrays.
        let dsp = new.sp - old.sp;
        let w_new = new.sp + new.sm;
        self.w[j] = w_new as i32;
        let lane = &mut self.lead[j];
        *lane = (*lane as i64 + dsp) as i32;
        self.ell[j] = nl;
        self.hash ^= zobrist(j, l) ^ zobrist(j, nl);
        let r = layout.pass(
            self.phys.isa(),
            &mut self.lead,
            &self.w,
            j,
            d as f32,
            u64::MAX,
            i64::MAX,
            &mut self.trail.scratch,
        );
        // The direct pass locates both minima; its trailing one is an i32, never i64::MAX.
        self.min = Minima {
            a: r.lead + self.base,
            a_idx: r.lead_idx,
            b: r.trail - self.base,
            b_idx: r.trail_idx,
        };
        self.keep_lanes_centred(r.lead);
        self.sum_sp += dsp as i128;
        self.slips += 1;
        self.forward_slips += (dir > 0) as u64;
        let u = self.uniform_stress();
        if self.min.a.saturating_sub(u) < -MAX_EXCURSION
            || self.min.b.saturating_add(u) < -MAX_EXCURSION
        {
            return self.check_excursion(self.min);
        }
        Ok(())
    }

    /// [`Lattice::relax`] under `Physics::fused16` with an observer that is not active.
    #[inline]
    pub(super) fn relax16<O: Observer>(&mut self, obs: &mut O) -> Result<u64, ModelError> {
        let cap = self.phys.params().effective_avalanche_cap();
        let mut slips = 0u64;
        let mut loops = Brent::new(self.hash);
        loop {
            // `most_unstable` with every minimum exact and located (the direct pass locates
            // both), so its searches are not needed.
            let u = self.uniform_stress();
            let m = self.min;
            let xp = m.a.wrapping_sub(u);
            let xm = m.b.wrapping_add(u);
            if xp >= 0 && xm >= 0 {
                return Ok(slips);
            }
            let (j, dir) = if m.a_idx == usize::MAX || m.b_idx == usize::MAX {
                // Not after a pass; kept for any state that could have one unlocated.
                match self.most_unstable() {
                    Some(c) => c,
                    None => return Ok(slips),
                }
            } else if xp < xm || (xp == xm && m.a_idx <= m.b_idx) {
                (m.a_idx, 1)
            } else {
                (m.b_idx, -1)
            };
            self.slip16(j, dir, obs)?;
            slips += 1;
            if let Some(period) = loops.hit(self.hash) {
                slips += self.confirm_loop(period, obs)?;
            }
            loops.advance(self.hash);
            if slips > cap {
                return Err(self.cap_error(slips, obs));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::model::{IsaKind, ModelParams, NoObserver, Preparation, Recorder, build};

    #[test]
    fn the_fused_loop_drives_as_the_observed_general_one() {
        // An observer that listens takes the general slip and relaxation; none takes the
        // fused ones where the physics allows them (N = 16, sequential, exact kernel, AVX2).
        // Both must leave the same state after every leg, slip for slip.
        let (lat, _) = build(ModelParams::with_size(16), 5, Preparation::POORLY_AGED).unwrap();
        assert_eq!(
            lat.phys.fused16,
            lat.physics().isa().kind() == IsaKind::Avx2
        );
        let (mut fused, mut general) = (lat.clone(), lat);
        let mut rec = Recorder::default();
        for (k, eps) in [0.06, -0.06, 0.09, -0.09, 0.0].into_iter().enumerate() {
            let t = fused.strain_target(eps).unwrap();
            let a = fused.drive_to_fixed(t, &mut NoObserver).unwrap();
            let b = general.drive_to_fixed(t, &mut rec).unwrap();
            assert_eq!((a.avalanches, a.slips), (b.avalanches, b.slips), "leg {k}");
            assert!(a.slips > 0, "leg {k} has slips");
            assert_eq!(fused.configuration(), general.configuration(), "leg {k}");
            assert_eq!(fused.hash(), general.hash(), "leg {k}");
            assert_eq!(fused.min, general.min, "leg {k}");
            assert_eq!(fused.stresses(), general.stresses(), "leg {k}");
            assert!(fused.recompute().unwrap(), "leg {k}");
        }
        assert_eq!(rec.slips.len() as u64, fused.slips());
    }
}
