//! What-if previews: the avalanche that would follow a strain step or a forced slip, computed on a
//! replica so the state being explored is never touched (NetLogo's sandpile "explore" mode).
//!
//! A replica shares the physics and reproduces the landscape exactly (it is keyed by
//! (seed, cell, ℓ)), so what a preview shows is exactly what the real step would do.

use super::Dir;
use crate::model::{Avalanche, Lattice, ModelError, Recorder, SlipEvent};

/// What to preview.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum What {
    /// Move the strain to the next instability in this direction and relax that avalanche.
    Next(Dir),
    /// Drive the strain monotonically to this value, relaxing every avalanche on the way.
    ToStrain(f64),
    /// Make this cell slip at the current strain and relax what follows. The direction is +1 or −1,
    /// or 0 for the direction the cell is closer to (forward if x⁺ ≤ x⁻).
    Trigger {
        /// Linear cell index (y·N + x).
        cell: usize,
        /// +1, −1 or 0.
        dir: i8,
    },
}

/// What would happen.
#[derive(Debug, Clone, PartialEq)]
pub struct Preview {
    /// What was previewed.
    pub what: What,
    /// Every slip in order.
    pub slips: Vec<SlipEvent>,
    /// The avalanches (one per instability reached; a forced slip counts as one).
    pub avalanches: Vec<Avalanche>,
    /// The distinct cells that would slip, ascending.
    pub cells: Vec<usize>,
    /// Net branch changes (cell, ℓ before, ℓ after), for cells that end on another branch.
    pub changed: Vec<(usize, i32, i32)>,
    /// The strain after the step.
    pub strain_after: f64,
    /// The macroscopic stress before and after.
    pub stress: (f64, f64),
    /// The configuration hash after.
    pub hash_after: u64,
    /// Set when the step would not settle (an avalanche that loops or passes the cap): the preview
    /// then shows the slips up to where the engine stopped.
    pub error: Option<ModelError>,
}

/// Previews `what` from the state of `lat`, which is left untouched.
///
/// Errors (returned, not previewed) are bad requests: a cell out of range, a strain out of range,
/// a direction other than −1, 0, +1, or [`What::Next`] from a state that is mid-avalanche.
pub fn preview(lat: &Lattice, what: What) -> Result<Preview, ModelError> {
    let mut r = lat.clone();
    let before = lat.configuration();
    let stress_before = lat.macro_stress();
    let mut rec = Recorder::default();
    let outcome = match what {
        What::Next(dir) => {
            if !lat.is_stable() {
                return Err(ModelError::Unstable);
            }
            let ((em, _), (ep, _)) = lat.stability_interval_fixed();
            let target = match dir {
                Dir::Up => ep.saturating_add(1),
                Dir::Down => em.saturating_sub(1),
            };
            let eps = lat.scale().strain_of(target);
            lat.params().check_strain("next instability", eps)?;
            r.avalanche(target, &mut rec).map(|_| ())
        }
        What::ToStrain(eps) => {
            let t = lat.strain_target(eps)?;
            r.drive_to_fixed(t, &mut rec).map(|_| ())
        }
        What::Trigger { cell, dir } => {
            if cell >= lat.cells() {
                return Err(ModelError::InvalidParameter {
                    field: "cell",
                    value: cell.to_string(),
                    expected: "a cell index below N²",
                });
            }
            let d = match dir {
                0 if lat.x_plus(cell) <= lat.x_minus(cell) => 1,
                0 => -1,
                1 | -1 => dir,
                _ => {
                    return Err(ModelError::InvalidParameter {
                        field: "direction",
                        value: dir.to_string(),
                        expected: "+1, −1 or 0",
                    });
                }
            };
            trigger(&mut r, cell, d, &mut rec)
        }
    };
    let error = match outcome {
        Ok(()) => None,
        Err(e @ (ModelError::AvalancheLoop { .. } | ModelError::AvalancheCap { .. })) => Some(e),
        Err(e) => return Err(e),
    };
    let mut cells: Vec<usize> = rec.slips.iter().map(|s| s.cell).collect();
    cells.sort_unstable();
    cells.dedup();
    let changed = cells
        .iter()
        .filter_map(|&c| {
            let (b, a) = (before[c], r.configuration()[c]);
            (a != b).then_some((c, b, a))
        })
        .collect();
    Ok(Preview {
        what,
        slips: rec.slips,
        avalanches: rec.avalanches,
        cells,
        changed,
        strain_after: r.strain(),
        stress: (stress_before, r.macro_stress()),
        hash_after: r.hash(),
        error,
    })
}

/// A forced slip of `cell` in direction `d`, then relaxation, reported as one avalanche.
fn trigger(r: &mut Lattice, cell: usize, d: i8, rec: &mut Recorder) -> Result<(), ModelError> {
    let stress_before = r.macro_stress();
    let f0 = r.forward_slips();
    let s0 = r.slips();
    r.slip(cell, d, rec)?;
    let res = r.relax(rec);
    let slips = r.slips() - s0;
    let forward = r.forward_slips() - f0;
    rec.avalanches.push(Avalanche {
        strain: r.strain(),
        trigger: cell,
        drive_dir: 0,
        slips,
        forward,
        backward: slips - forward,
        stress_before,
        stress_after: r.macro_stress(),
    });
    res.map(|_| ())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{ModelParams, NoObserver, Preparation, build};

    fn sample() -> Lattice {
        let (mut lat, _) = build(ModelParams::with_size(8), 5, Preparation::POORLY_AGED).unwrap();
        lat.drive_to(0.01, &mut NoObserver).unwrap();
        lat
    }

    #[test]
    fn next_preview_is_what_the_step_does() {
        let lat = sample();
        let p = preview(&lat, What::Next(Dir::Up)).unwrap();
        let mut real = lat.clone();
        let mut rec = Recorder::default();
        let ((_, _), (ep, cp)) = real.stability_interval_fixed();
        let av = real.avalanche(ep + 1, &mut rec).unwrap().unwrap();
        assert_eq!(av.trigger, cp);
        assert_eq!(p.slips, rec.slips);
        assert_eq!(p.hash_after, real.hash());
        assert_eq!(p.avalanches.len(), 1);
        assert!(!p.cells.is_empty() && p.cells.contains(&cp));
        assert!(p.error.is_none());
    }

    #[test]
    fn bad_requests_are_errors() {
        let lat = sample();
        assert!(preview(&lat, What::Trigger { cell: 64, dir: 1 }).is_err());
        assert!(preview(&lat, What::Trigger { cell: 3, dir: 2 }).is_err());
        assert!(preview(&lat, What::ToStrain(f64::NAN)).is_err());
        assert!(preview(&lat, What::ToStrain(1e9)).is_err());
    }

    #[test]
    fn trigger_picks_the_weak_direction() {
        let lat = sample();
        let c = 10;
        let p = preview(&lat, What::Trigger { cell: c, dir: 0 }).unwrap();
        let d = if lat.x_plus(c) <= lat.x_minus(c) {
            1
        } else {
            -1
        };
        assert_eq!(p.slips[0].cell, c);
        assert_eq!(p.slips[0].dir, d);
        assert_eq!(p.avalanches[0].slips as usize, p.slips.len());
    }
}
