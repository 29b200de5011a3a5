//! Hard cases: each works, or stops with a typed error naming what went wrong; none hangs.

use qmep::model::*;

fn cycle(lat: &mut Lattice, amp: f64, n: usize) -> Result<(), ModelError> {
    for _ in 0..n {
        lat.drive_to(amp, &mut NoObserver)?;
        lat.drive_to(-amp, &mut NoObserver)?;
        lat.drive_to(0.0, &mut NoObserver)?;
    }
    Ok(())
}

fn params(f: impl FnOnce(&mut ModelParams)) -> ModelParams {
    let mut p = ModelParams::default();
    f(&mut p);
    p
}

#[test]
fn synchronous_sweeps_with_a_strong_kernel_report_a_loop() {
    let p = params(|p| {
        p.rule = AvalancheRule::Synchronous;
        p.kernel.strength = Strength::FullRelease;
    });
    let (mut lat, _) = build(p, 1, Preparation::POORLY_AGED).unwrap();
    match cycle(&mut lat, 0.05, 20) {
        Err(ModelError::AvalancheLoop { period, cells, .. }) => {
            assert!(period >= 2 && !cells.is_empty());
            assert!(cells.iter().all(|&c| c < 256));
        }
        other => panic!("expected a loop, got {other:?}"),
    }
}

#[test]
fn the_hybrid_rule_finishes_what_synchronous_sweeps_cannot() {
    // The loop above, under the hybrid rule: the oscillating avalanche is finished
    // sequentially, and every state reached is stable and exact.
    let p = params(|p| {
        p.rule = AvalancheRule::Hybrid;
        p.kernel.strength = Strength::FullRelease;
    });
    let (mut lat, _) = build(p, 1, Preparation::POORLY_AGED).unwrap();
    cycle(&mut lat, 0.05, 20).unwrap();
    assert!(lat.is_stable());
    assert!(lat.recompute().unwrap());
    // Where synchronous sweeps end, hybrid is synchronous, slip for slip.
    let run = |rule| {
        let p = params(|p| p.rule = rule);
        let (mut lat, _) = build(p, 3, Preparation::POORLY_AGED).unwrap();
        let mut rec = Recorder::default();
        for _ in 0..5 {
            for t in [0.04, -0.04, 0.0] {
                lat.drive_to(t, &mut rec).unwrap();
            }
        }
        (lat.configuration().to_vec(), rec.slips.len())
    };
    let (sync, hybrid) = (run(AvalancheRule::Synchronous), run(AvalancheRule::Hybrid));
    assert!(sync.1 > 0);
    assert_eq!(sync, hybrid);
}

#[test]
fn large_eta_loops_are_caught_for_the_sequential_rule_too() {
    for eta in [3.0, 5.0] {
        let (mut lat, _) = build(params(|p| p.eta = eta), 1, Preparation::POORLY_AGED).unwrap();
        let e = cycle(&mut lat, 0.05, 20).unwrap_err();
        assert!(
            matches!(
                e,
                ModelError::AvalancheLoop { .. } | ModelError::AvalancheCap { .. }
            ),
            "{e}"
        );
        assert!(e.to_string().contains("loops forever") || e.to_string().contains("cap"));
    }
}

#[test]
fn avalanche_cap_names_the_active_cells() {
    let (mut lat, _) = build(params(|p| p.avalanche_cap = 2), 2, Preparation::POORLY_AGED).unwrap();
    match lat.drive_to(0.5, &mut NoObserver) {
        Err(ModelError::AvalancheCap { slips, cells, .. }) => {
            assert_eq!(slips, 3);
            assert!(!cells.is_empty() && cells.len() <= 16);
        }
        other => panic!("expected the cap, got {other:?}"),
    }
}

#[test]
fn amplitude_one_and_excursions_of_thousands_of_branches() {
    let (mut lat, _) = build(ModelParams::default(), 4, Preparation::POORLY_AGED).unwrap();
    cycle(&mut lat, 1.0, 3).unwrap();
    assert!(lat.recompute().unwrap());
    lat.drive_to(100.0, &mut NoObserver).unwrap();
    let max = *lat.configuration().iter().max().unwrap();
    assert!(max > 1000, "largest ℓ {max}");
    assert!(lat.recompute().unwrap());
    lat.drive_to(-100.0, &mut NoObserver).unwrap();
    assert!(*lat.configuration().iter().min().unwrap() < -1000);
    assert!(lat.recompute().unwrap());
}

#[test]
fn narrow_and_broad_threshold_laws() {
    for kappa in [0.5, 1.0, 10.0] {
        let (mut lat, _) = build(params(|p| p.kappa = kappa), 3, Preparation::POORLY_AGED).unwrap();
        cycle(&mut lat, 0.06, 30).unwrap();
        assert!(lat.slips() > 0, "κ={kappa}");
        assert!(lat.recompute().unwrap(), "κ={kappa}");
    }
}

#[test]
fn tiny_lambda_works_in_its_range_and_refuses_beyond() {
    let p = params(|p| p.lambda = 1e-6);
    let (mut lat, _) = build(p, 1, Preparation::POORLY_AGED).unwrap();
    cycle(&mut lat, 6e-7, 10).unwrap();
    assert!(lat.slips() > 0);
    assert!(lat.recompute().unwrap());
    let e = lat.drive_to(1.0, &mut NoObserver).unwrap_err();
    assert!(matches!(e, ModelError::StrainOutOfRange { .. }), "{e}");
    assert!(e.to_string().contains("representable"));
}

#[test]
fn the_landscape_cap_stops_a_runaway() {
    let p = params(|p| p.branch_cap = 20_000);
    let (mut lat, _) = build(p, 1, Preparation::Fresh).unwrap();
    let e = lat.drive_to(50.0, &mut NoObserver).unwrap_err();
    assert!(matches!(e, ModelError::LandscapeFull { .. }), "{e}");
}

#[test]
fn a_256_lattice_cycles() {
    let (mut lat, _) = build(ModelParams::with_size(256), 1, Preparation::POORLY_AGED).unwrap();
    cycle(&mut lat, 0.03, 1).unwrap();
    assert!(lat.slips() > 1000);
    assert!(lat.is_stable());
}

#[test]
fn driving_mid_avalanche_is_refused() {
    let (mut lat, _) = build(ModelParams::default(), 1, Preparation::Fresh).unwrap();
    let t = lat.strain_target(0.2).unwrap();
    // Trigger one slip, then try to advance before relaxing.
    while lat.is_stable() {
        lat.advance(t, &mut NoObserver).unwrap();
    }
    assert_eq!(lat.advance(t, &mut NoObserver), Err(ModelError::Unstable));
    lat.relax(&mut NoObserver).unwrap();
    lat.advance(t, &mut NoObserver).unwrap();
}

#[test]
fn invalid_parameters_are_refused_before_any_work() {
    for p in [
        ModelParams::with_size(2),
        params(|p| p.kappa = 0.0),
        params(|p| p.eta = f64::NAN),
        params(|p| p.kernel.bulk = Bulk::Ratio(-1.0)),
        params(|p| p.kernel.strength = Strength::Factor(0.0)),
    ] {
        assert!(matches!(
            Physics::new(p),
            Err(ModelError::InvalidParameter { .. })
        ));
    }
}

#[test]
fn a_self_term_above_two_loops_and_is_refused_before_a_run() {
    // `sin` with the paper preset's strength: η|G(0,0)| ≈ 2.09 at 16 × 16, so a slipping cell
    // whose increment is drawn near its largest value is unstable the other way at once, and
    // its back-slip closes a loop. The engine runs such a kernel into the loop it reports;
    // every entry point refuses it first (ModelParams::runnable).
    let p = params(|p| p.kernel.discretization = Discretization::Sin);
    assert!(matches!(p.runnable(), Err(ModelError::SelfTerm { .. })));
    let mut looped = 0;
    for seed in 0..30 {
        let (mut lat, _) = build(p, seed, Preparation::default()).unwrap();
        match cycle(&mut lat, 0.05, 100) {
            Err(ModelError::AvalancheLoop { .. } | ModelError::AvalancheCap { .. }) => looped += 1,
            other => panic!("seed {seed}: {other:?}"),
        }
    }
    assert_eq!(looped, 30);
    // Just below the strength the refusal names, the same glasses train.
    let ok = params(|p| {
        p.kernel.discretization = Discretization::Sin;
        p.kernel.strength = Strength::Factor(1.55);
    });
    ok.runnable().unwrap();
    for seed in 0..5 {
        let (mut lat, _) = build(ok, seed, Preparation::default()).unwrap();
        cycle(&mut lat, 0.05, 100).unwrap();
    }
}
