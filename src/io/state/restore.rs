//! Rebuilding the lattice of a (validated) state file and checking it against the file, bit for
//! bit.

use super::StateFile;
use super::check::StateError;
use crate::model::{Lattice, Physics, prepare};

/// Rebuilds the lattice of a (validated) state: prepares the glass from (params, seed,
/// preparation), draws the listed branches, moves to ℓ and the strain, and checks that the
/// branches, stresses, residual stress, macroscopic stress and hash all equal the file's, bit
/// for bit.
pub fn restore(st: &StateFile) -> Result<Lattice, StateError> {
    let phys = Physics::new(st.params).map_err(StateError::Params)?;
    let (mut lat, report) = prepare(&phys, st.seed, st.preparation).map_err(StateError::Prepare)?;
    let n2 = lat.cells();
    if lat.residual_stress_fixed() != st.residual_stress_fixed.as_slice() {
        let i = (0..n2)
            .find(|&i| lat.residual_stress_fixed()[i] != st.residual_stress_fixed[i])
            .unwrap_or(0);
        return Err(StateError::ResidualStress {
            cell: i,
            seed: st.seed,
        });
    }
    if report != st.prep_report {
        return Err(StateError::PrepReport(st.seed));
    }
    for (i, cb) in st.landscape.iter().enumerate() {
        for j in 0..cb.sigma_plus.len() {
            let l = cb.first + j as i32;
            let b = lat
                .landscape_mut()
                .get(i, l)
                .map_err(|error| StateError::Draw {
                    cell: i,
                    branch: l,
                    error,
                })?;
            if (b.sp, b.sm, b.de)
                != (
                    cb.sigma_plus_fixed[j],
                    cb.sigma_minus_fixed[j],
                    cb.increment_fixed[j],
                )
            {
                return Err(StateError::Branch {
                    cell: i,
                    branch: l,
                    seed: st.seed,
                });
            }
        }
    }
    lat.set_configuration(&st.ell)
        .map_err(StateError::Configuration)?;
    lat.set_strain_fixed(st.strain_fixed)
        .map_err(StateError::Strain)?;
    if let Some(i) = (0..n2).find(|&i| lat.stress_fixed(i) != st.stress_fixed[i]) {
        return Err(StateError::Stress(i));
    }
    if lat.macro_stress().to_bits() != st.macro_stress.to_bits() {
        return Err(StateError::MacroStress {
            file: st.macro_stress,
            rebuilt: lat.macro_stress(),
        });
    }
    if lat.hash() != st.hash {
        return Err(StateError::RebuiltHash);
    }
    Ok(lat)
}
