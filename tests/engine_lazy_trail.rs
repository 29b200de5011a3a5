//! The lazy trailing minimum (`model::trail`) against the exact bookkeeping: the same slips in
//! the same order, the same stresses, on protocols chosen to put cells near their trailing
//! thresholds (reversals, large amplitudes, strong kernels, large η, strains set by hand).

use qmep::model::*;
use qmep::model::{Isa, IsaKind};

/// Runs `script` on a lazy and an exact engine prepared alike and compares every slip, the
/// final stresses and the configuration; the lazy one must also pass its self-check.
/// A script may stop with a model error (a loop at large η): both engines must then stop with
/// the same one.
type Script = dyn Fn(&mut Lattice, &mut Recorder) -> Result<(), ModelError>;

fn same_on_both(params: ModelParams, isa: Isa, seed: u64, script: &Script) {
    let run = |lazy: bool| {
        let phys = Physics::with_pass(params, isa, lazy).unwrap();
        let (mut lat, _) = prepare(&phys, seed, Preparation::POORLY_AGED).unwrap();
        let mut rec = Recorder::default();
        let out = script(&mut lat, &mut rec);
        (lat, rec, out)
    };
    let (mut lazy, rl, ol) = run(true);
    let (exact, re, oe) = run(false);
    let what = format!("N={} {isa:?} seed {seed}", params.size);
    assert_eq!(ol, oe, "{what}: outcome");
    assert!(!rl.slips.is_empty(), "{what}: the script made no slip");
    assert_eq!(rl.slips.len(), re.slips.len(), "{what}: slip count");
    for (k, (x, y)) in rl.slips.iter().zip(&re.slips).enumerate() {
        assert_eq!(x, y, "{what}: slip {k}");
    }
    assert_eq!(lazy.configuration(), exact.configuration(), "{what}");
    assert_eq!(lazy.strain_fixed(), exact.strain_fixed(), "{what}");
    for i in 0..lazy.cells() {
        assert_eq!(
            lazy.stress_fixed(i),
            exact.stress_fixed(i),
            "{what}: cell {i}"
        );
    }
    assert_eq!(
        lazy.stability_interval_fixed(),
        exact.stability_interval_fixed(),
        "{what}"
    );
    assert_eq!(lazy.is_stable(), exact.is_stable(), "{what}");
    assert!(
        lazy.recompute().unwrap(),
        "{what}: lazy bookkeeping unsound"
    );
}

fn isas() -> Vec<Isa> {
    Isa::all_supported()
}

/// Cycles between ±amp, reversing half way through some legs, then a few one-avalanche steps.
fn cycles(amp: f64, n: usize) -> impl Fn(&mut Lattice, &mut Recorder) -> Result<(), ModelError> {
    move |lat, rec| {
        for c in 0..n {
            lat.drive_to(amp, rec)?;
            if c % 3 == 1 {
                lat.drive_to(amp * 0.3, rec)?;
                lat.drive_to(amp, rec)?;
            }
            lat.drive_to(-amp, rec)?;
        }
        let t = lat.strain_target(amp)?;
        for _ in 0..20 {
            if lat.avalanche(t, rec)?.is_none() {
                break;
            }
        }
        Ok(())
    }
}

#[test]
fn cycling_gives_the_same_slips_at_every_size_and_isa() {
    // The lazy pass runs with AVX2 and AVX-512 from two blocks on (32, 48, 64, 128: 4, 10, 16
    // and 64 blocks); 16, 20 and the portable pass check that the switch itself changes
    // nothing.
    for n in [16, 20, 32, 48, 64, 128] {
        // The portable pass is slow at 128 (and never lazy): the explicit ones there.
        for isa in isas()
            .into_iter()
            .filter(|i| n < 128 || i.kind() != IsaKind::Portable)
        {
            let p = ModelParams::with_size(n);
            let cyc = match n {
                128 => 1,
                64 => 3,
                _ => 8,
            };
            same_on_both(p, isa, 7, &cycles(0.06, cyc));
            if n < 128 {
                same_on_both(p, isa, 8, &cycles(0.2, 2));
            }
        }
    }
}

#[test]
fn strong_kernels_and_large_eta_give_the_same_slips() {
    // Back-slips inside avalanches are common here: the trailing minimum matters.
    for isa in isas() {
        let mut p = ModelParams::with_size(32);
        p.eta = 3.0;
        same_on_both(p, isa, 3, &cycles(0.1, 10));
        for seed in 20..24 {
            let mut p = ModelParams::with_size(64);
            p.eta = 2.5;
            same_on_both(p, isa, seed, &cycles(0.1, 2));
        }
        let mut p = ModelParams::with_size(32);
        p.kernel.strength = Strength::Factor(1.7);
        same_on_both(p, isa, 4, &cycles(0.08, 6));
        let mut p = ModelParams::with_size(32);
        p.rule = AvalancheRule::Synchronous;
        same_on_both(p, isa, 5, &cycles(0.05, 10));
    }
}

#[test]
fn strains_set_by_hand_and_single_slips_give_the_same_result() {
    for isa in isas() {
        let p = ModelParams::with_size(32);
        same_on_both(p, isa, 11, &|lat, rec| {
            lat.drive_to(0.05, rec)?;
            // Jump far back without relaxing: many cells are unstable backward, which the
            // lazy bound only learns about when asked.
            let back = lat.strain_target(-0.08)?;
            lat.set_strain_fixed(back)?;
            assert!(!lat.is_stable());
            lat.relax(rec)?;
            lat.drive_to(0.02, rec)?;
            for step in 0..200 {
                match lat.most_unstable() {
                    Some((j, d)) => lat.slip(j, d, rec)?,
                    None => {
                        let t = lat.strain_target(if step % 2 == 0 { 0.1 } else { -0.1 })?;
                        lat.avalanche(t, rec)?;
                    }
                }
            }
            Ok(())
        });
    }
}
