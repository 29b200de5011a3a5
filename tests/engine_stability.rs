//! Numerical stability on hard cases: exact ties, near-ties, and very long runs that must find
//! the same limit cycle as a fresh run from the same state.
//!
//! These check the engine, not the paper's numbers, so they run on the `physical` preset
//! (kernel strength 1), whose propagator the reference values and hard cases were chosen for; the
//! truncated propagator loops at the paper preset's strength (docs/model.md §3.6).

use qmep::model::fixed::Scale;
use qmep::model::*;
use qmep::protocol::{CycleClass, train};

/// A fresh 8×8 glass whose ℓ = 0 thresholds are set by hand (others stay random).
fn crafted(thresholds: &[(f64, f64)]) -> Lattice {
    let (mut lat, _) = build(Preset::Physical.params(8), 1, Preparation::Fresh).unwrap();
    let sc = lat.scale();
    let fixed: Vec<(i64, i64)> = thresholds
        .iter()
        .map(|&(p, m)| (sc.stress_to_fixed(p), sc.stress_to_fixed(m)))
        .collect();
    lat.landscape_mut().set_aged_ground(fixed);
    lat.set_configuration(&[0; 64]).unwrap();
    lat
}

fn first_slip(lat: &mut Lattice, eps: f64) -> usize {
    let mut rec = Recorder::default();
    lat.drive_to(eps, &mut rec).unwrap();
    rec.slips[0].cell
}

#[test]
fn exact_ties_go_to_the_lowest_index() {
    let mut t = vec![(0.2, 0.2); 64];
    t[41] = (0.05, 0.2);
    t[13] = (0.05, 0.2);
    let mut lat = crafted(&t);
    assert_eq!(first_slip(&mut lat, 0.05), 13);
    // Backward: the same rule.
    let mut t = vec![(0.2, 0.2); 64];
    t[50] = (0.2, 0.04);
    t[9] = (0.2, 0.04);
    let mut lat = crafted(&t);
    assert_eq!(first_slip(&mut lat, -0.05), 9);
}

#[test]
fn near_ties_are_resolved_by_one_unit_of_stress() {
    // Two thresholds one fixed-point unit apart (λ·2⁻⁵⁰ ≈ 10⁻¹⁶): the weaker one goes first
    // whatever its index, every time.
    let sc = Scale::new(0.1);
    let one = sc.stress_of(1);
    let mut t = vec![(0.2, 0.2); 64];
    t[5] = (0.05, 0.2);
    t[60] = (0.05 - one, 0.2);
    let mut lat = crafted(&t);
    assert_eq!(first_slip(&mut lat, 0.05), 60);
    assert_eq!(lat.configuration()[60], 1);
}

#[test]
fn a_long_run_finds_the_same_cycle_as_a_fresh_run_from_its_state() {
    // 10⁴ cycles at an amplitude near ε_irr; restart from the final T-state in a new lattice
    // (same seed and preparation, configuration set from scratch): the limit cycle must be
    // found at once with the same period and the same slips.
    let phys = Physics::new(Preset::Physical.params(16)).unwrap();
    let mut found = 0;
    for seed in 0..6 {
        let (mut lat, _) = prepare(&phys, seed, Preparation::POORLY_AGED).unwrap();
        let out = train(&mut lat, 0.065, 10_000, &mut NoObserver).unwrap();
        if !out.limit.class.is_cycle() {
            continue;
        }
        found += 1;
        let (mut fresh, _) = prepare(&phys, seed, Preparation::POORLY_AGED).unwrap();
        fresh.set_configuration(lat.configuration()).unwrap();
        assert_eq!(
            fresh.stresses(),
            lat.stresses(),
            "seed {seed}: state not reproduced"
        );
        let again = train(&mut fresh, 0.065, 10_000, &mut NoObserver).unwrap();
        assert_eq!(again.limit.transient, 0, "seed {seed}");
        assert_eq!(again.limit.period, out.limit.period, "seed {seed}");
        assert_eq!(again.limit.slips_per_period, out.limit.slips_per_period);
        assert_ne!(again.limit.class, CycleClass::None);
    }
    assert!(
        found >= 2,
        "too few realizations reached a limit cycle to test ({found})"
    );
}

#[test]
fn approximations_stay_stable_on_the_hard_cases() {
    // The truncated propagator at the hard settings: it either works or stops with a typed
    // error; it never hangs or panics. Which of the two is recorded by the assertion.
    for (kappa, eta) in [(0.5, 1.0), (10.0, 1.0), (2.0, 1.0)] {
        let mut p = Preset::Physical.params(32);
        p.kappa = kappa;
        p.eta = eta;
        p.kernel.cutoff = Some(4.0);
        let (mut lat, _) = build(p, 2, Preparation::POORLY_AGED).unwrap();
        for _ in 0..50 {
            lat.drive_to(0.07, &mut NoObserver).unwrap();
            lat.drive_to(-0.07, &mut NoObserver).unwrap();
            lat.drive_to(0.0, &mut NoObserver).unwrap();
        }
        assert!(lat.recompute().unwrap(), "κ={kappa}");
    }
    let mut p = Preset::Physical.params(32);
    p.eta = 5.0;
    p.kernel.cutoff = Some(4.0);
    let (mut lat, _) = build(p, 2, Preparation::POORLY_AGED).unwrap();
    let r = (0..50).try_for_each(|_| {
        lat.drive_to(0.07, &mut NoObserver)?;
        lat.drive_to(-0.07, &mut NoObserver).map(|_| ())
    });
    assert!(matches!(
        r,
        Err(ModelError::AvalancheLoop { .. } | ModelError::AvalancheCap { .. })
    ));
}
