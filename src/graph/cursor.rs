//! Moving one working lattice between stored configurations, exactly and cheaply.
//!
//! The engine's stresses are fixed-point integers, so slipping a cell up and back down restores
//! them bit for bit. Moving between two nearby configurations by slipping the cells that differ
//! therefore lands on exactly the state [`Lattice::set_configuration`] would build, at the cost of
//! one O(N²) pass per slip instead of one O(N²) pass per plastically strained cell.

use crate::model::{Lattice, ModelError, NoObserver};

/// Puts the applied strain at `e` (engine units) without relaxing. Only the graph and the previews
/// call it, and only with a strain inside the current configuration's stability interval or to
/// restore a saved strain. The model has no public strain setter; this is the one place that
/// reaches into it.
#[inline]
pub(crate) fn set_strain_fixed(lat: &mut Lattice, e: i64) {
    lat.e = e;
}

/// Moves `lat` to configuration `target` (same strain). `diff` is scratch space: the cells that
/// differ and by how many branches. Slips cell by cell when that is cheaper than a rebuild from
/// scratch, else rebuilds.
pub(crate) fn move_to(
    lat: &mut Lattice,
    target: &[i32],
    diff: &mut Vec<(usize, i32)>,
) -> Result<(), ModelError> {
    diff.clear();
    let mut steps = 0u64;
    for (i, (&t, &c)) in target.iter().zip(lat.configuration()).enumerate() {
        if t != c {
            let d = t.wrapping_sub(c);
            steps += d.unsigned_abs() as u64;
            diff.push((i, d));
        }
    }
    move_by(lat, target, diff, steps)
}

/// As [`move_to`] when the differences are already known (`diff` holds target − current).
pub(crate) fn move_by(
    lat: &mut Lattice,
    target: &[i32],
    diff: &[(usize, i32)],
    steps: u64,
) -> Result<(), ModelError> {
    // A rebuild costs one scalar O(N²) pass per cell off ℓ = 0 (plus landscape reads); a slip is
    // one vectorized O(N²) pass. Slip unless that means more slips than there are cells.
    if steps > lat.cells() as u64 {
        return lat.set_configuration(target);
    }
    for &(i, d) in diff {
        let dir = if d > 0 { 1 } else { -1 };
        for _ in 0..d.unsigned_abs() {
            lat.slip(i, dir, &mut NoObserver)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{ModelParams, Preparation, build};

    #[test]
    fn moving_by_slips_equals_a_rebuild() {
        let (mut lat, _) = build(ModelParams::with_size(8), 3, Preparation::Fresh).unwrap();
        let start = lat.configuration().to_vec();
        let mut target = start.clone();
        target[3] += 2;
        target[10] -= 1;
        target[63] += 1;
        let mut diff = Vec::new();
        move_to(&mut lat, &target, &mut diff).unwrap();
        assert_eq!(lat.configuration(), &target[..]);
        assert!(
            lat.recompute().unwrap(),
            "slipped state differs from the rebuilt one"
        );
        // Far away: takes the rebuild path, and comes back exactly.
        let far: Vec<i32> = start.iter().map(|&l| l + 3).collect();
        move_to(&mut lat, &far, &mut diff).unwrap();
        assert_eq!(lat.configuration(), &far[..]);
        move_to(&mut lat, &start, &mut diff).unwrap();
        assert!(lat.recompute().unwrap());
        assert_eq!(lat.hash(), crate::model::config_hash(&start));
    }
}
