//! Resource limits: a landscape excursion past the branch cap and an avalanche past its cap
//! stop with a typed error and a clear message, instead of exhausting memory or running on.

use qmep::model::Isa;
use qmep::model::landscape::Landscape;
use qmep::model::{ModelError, ModelParams, NoObserver, Preparation, build};

#[test]
fn a_far_jump_in_the_landscape_stops_at_the_cap() {
    // 10⁸ branches would be ~3 GB; the cap of 10⁴ must stop the growth early.
    // (An untouched cell draws lazily around any ℓ; a cell already drawn near 0 must grow.)
    let mut land = Landscape::new(1, 4, 2.0, 1.0, 10_000, Isa::PORTABLE);
    land.get(2, 0).unwrap();
    land.get(3, 0).unwrap();
    let e = land.get(2, 100_000_000).unwrap_err();
    assert!(
        matches!(e, ModelError::LandscapeFull { cell: 2, .. }),
        "{e}"
    );
    assert!(land.branches_held() < 20_000, "{}", land.branches_held());
    let e = land.get(3, -100_000_000).unwrap_err();
    assert!(
        matches!(e, ModelError::LandscapeFull { cell: 3, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("branch_cap"), "{e}");
}

#[test]
fn a_far_configuration_stops_at_the_cap() {
    let params = ModelParams {
        branch_cap: 50_000,
        ..ModelParams::with_size(8)
    };
    let (mut lat, _) = build(params, 4, Preparation::Fresh).unwrap();
    let mut ell = vec![0; 64];
    ell[5] = 50_000_000;
    let e = lat.set_configuration(&ell).unwrap_err();
    assert!(matches!(e, ModelError::LandscapeFull { .. }), "{e}");
}

#[test]
fn training_past_the_branch_cap_is_an_error() {
    let params = ModelParams {
        branch_cap: 3_000,
        ..ModelParams::with_size(8)
    };
    let (mut lat, _) = build(params, 1, Preparation::Fresh).unwrap();
    let e = lat.drive_to(2.0, &mut NoObserver).unwrap_err();
    assert!(matches!(e, ModelError::LandscapeFull { .. }), "{e}");
}

#[test]
fn an_avalanche_past_its_cap_is_an_error() {
    let params = ModelParams {
        avalanche_cap: 1,
        ..ModelParams::with_size(8)
    };
    let (mut lat, _) = build(params, 1, Preparation::Fresh).unwrap();
    let e = lat.drive_to(0.2, &mut NoObserver).unwrap_err();
    assert!(matches!(e, ModelError::AvalancheCap { .. }), "{e}");
    assert!(e.to_string().contains("avalanche_cap"), "{e}");
}

#[test]
fn strains_beyond_the_fixed_point_range_are_refused() {
    let params = ModelParams {
        lambda: 1e-6,
        ..ModelParams::with_size(4)
    };
    let (mut lat, _) = build(params, 1, Preparation::Fresh).unwrap();
    let e = lat.drive_to(1.0, &mut NoObserver).unwrap_err();
    assert!(matches!(e, ModelError::StrainOutOfRange { .. }), "{e}");
    let e = lat.drive_to(f64::NAN, &mut NoObserver).unwrap_err();
    assert!(matches!(e, ModelError::StrainOutOfRange { .. }), "{e}");
}
