//! The 32-bit lanes of the slip pass (`model::pass`, `model::lattice`) against the 64-bit path
//! every slip of several pieces takes: the same slips, stresses and minima, including when the
//! lanes' base has to move (long drives at small λ) and when increments are huge (large η).
//! And every instruction set against the portable pass.

use qmep::model::internals::weibull2_variant;
use qmep::model::*;
use qmep::model::{Isa, IsaKind};

type Script = dyn Fn(&mut Lattice, &mut Recorder) -> Result<(), ModelError>;

/// Runs `script` on two engines prepared alike and compares every slip, the final stresses,
/// the stability interval and the outcome; both must pass their self-check.
fn same(a: &std::sync::Arc<Physics>, b: &std::sync::Arc<Physics>, seed: u64, script: &Script) {
    let run = |phys: &std::sync::Arc<Physics>| {
        let (mut lat, _) = prepare(phys, seed, Preparation::POORLY_AGED).unwrap();
        let mut rec = Recorder::default();
        let out = script(&mut lat, &mut rec);
        (lat, rec, out)
    };
    let (mut x, rx, ox) = run(a);
    let (mut y, ry, oy) = run(b);
    let what = format!("N={} seed {seed} {:?} vs {:?}", x.size(), a.isa(), b.isa());
    assert_eq!(ox, oy, "{what}: outcome");
    assert!(!rx.slips.is_empty(), "{what}: no slip");
    assert_eq!(rx.slips.len(), ry.slips.len(), "{what}: slip count");
    for (k, (p, q)) in rx.slips.iter().zip(&ry.slips).enumerate() {
        assert_eq!(p, q, "{what}: slip {k}");
    }
    assert_eq!(rx.avalanches, ry.avalanches, "{what}: avalanches");
    assert_eq!(x.configuration(), y.configuration(), "{what}");
    for i in 0..x.cells() {
        assert_eq!(x.stress_fixed(i), y.stress_fixed(i), "{what}: cell {i}");
    }
    assert_eq!(
        x.stability_interval_fixed(),
        y.stability_interval_fixed(),
        "{what}"
    );
    assert_eq!(x.macro_stress(), y.macro_stress(), "{what}");
    if ox.is_ok() {
        assert!(x.recompute().unwrap(), "{what}: first engine unsound");
        assert!(y.recompute().unwrap(), "{what}: second engine unsound");
    }
}

fn cycles(amp: f64, n: usize) -> impl Fn(&mut Lattice, &mut Recorder) -> Result<(), ModelError> {
    move |lat, rec| {
        for _ in 0..n {
            lat.drive_to(amp, rec)?;
            lat.drive_to(-amp, rec)?;
        }
        lat.drive_to(0.0, rec)?;
        Ok(())
    }
}

#[test]
fn the_lanes_equal_the_64_bit_path_and_every_isa_the_portable_pass() {
    for n in [16, 24, 32, 64] {
        let p = ModelParams::with_size(n);
        let portable = Physics::with_isa(p, Isa::PORTABLE).unwrap();
        // Every variant at the small sizes, the best one at 64.
        let isas = if n < 64 {
            Isa::all_supported()
        } else {
            vec![Isa::detect()]
        };
        for isa in isas {
            for lazy in [true, false] {
                let fast = Physics::with_pass(p, isa, lazy).unwrap();
                let wide = Physics::with_wide_slips(p, isa, lazy).unwrap();
                same(&fast, &wide, 3, &cycles(0.06, 2));
                same(&fast, &portable, 4, &cycles(0.1, 1));
            }
        }
    }
}

#[test]
fn the_landscape_draws_in_the_physics_instruction_set() {
    // `--isa portable` reaches the threshold sampler: a portable Physics prepares a landscape
    // that draws in the portable variant, and its glass is the native one, bit for bit (the
    // aged ℓ = 0 thresholds and the branches drawn later by a drive).
    let p = ModelParams::with_size(16);
    let glass = |isa| {
        let phys = Physics::with_isa(p, isa).unwrap();
        let (mut lat, _) = prepare(&phys, 9, Preparation::POORLY_AGED).unwrap();
        lat.drive_to(0.08, &mut NoObserver).unwrap();
        lat
    };
    let (portable, native) = (glass(Isa::PORTABLE), glass(Isa::detect()));
    assert_eq!(portable.landscape().isa(), Isa::PORTABLE);
    assert_eq!(native.landscape().isa(), Isa::detect());
    assert_eq!(
        weibull2_variant(portable.landscape().isa()),
        IsaKind::Portable
    );
    for i in 0..portable.cells() {
        assert_eq!(
            portable.sigma_plus(i).to_bits(),
            native.sigma_plus(i).to_bits()
        );
        assert_eq!(
            portable.sigma_minus(i).to_bits(),
            native.sigma_minus(i).to_bits()
        );
    }
    assert_eq!(portable.configuration(), native.configuration());
    assert_eq!(portable.hash(), native.hash());
}

#[test]
fn the_base_follows_long_drives() {
    // λ = 10⁻³: a strain of 0.3 is 600 λ of applied stress, so the lanes' base moves (every
    // 2²⁸ units = 256 λ) twice on the way out and four times on the way back.
    for isa in Isa::all_supported() {
        let p = ModelParams {
            lambda: 1e-3,
            ..ModelParams::with_size(16)
        };
        let fast = Physics::with_isa(p, isa).unwrap();
        let wide = Physics::with_wide_slips(p, isa, true).unwrap();
        same(&fast, &wide, 5, &|lat, rec| {
            lat.drive_to(0.3, rec)?;
            lat.drive_to(-0.3, rec)?;
            lat.drive_to(0.1, rec)?;
            Ok(())
        });
        let portable = Physics::with_isa(p, Isa::PORTABLE).unwrap();
        same(&fast, &portable, 6, &|lat, rec| {
            lat.drive_to(0.3, rec)?;
            lat.drive_to(0.2, rec)?;
            Ok(())
        });
    }
}

#[test]
fn huge_increments_take_the_64_bit_path_and_runaways_are_refused() {
    for isa in Isa::all_supported() {
        // η = 40: increments up to ~100 λ, often beyond one piece (16 λ).
        let p = ModelParams {
            eta: 40.0,
            ..ModelParams::with_size(16)
        };
        let fast = Physics::with_isa(p, isa).unwrap();
        let wide = Physics::with_wide_slips(p, isa, true).unwrap();
        same(&fast, &wide, 7, &cycles(0.3, 2));
        let portable = Physics::with_isa(p, Isa::PORTABLE).unwrap();
        same(&fast, &portable, 8, &cycles(0.3, 2));
    }
    // A slip by hand far beyond threshold is a runaway excursion: refused, not wrapped.
    let (mut lat, _) = build(
        ModelParams {
            eta: 100.0,
            kappa: 0.5,
            ..ModelParams::with_size(16)
        },
        1,
        Preparation::Fresh,
    )
    .unwrap();
    let mut refused = false;
    for _ in 0..2000 {
        if let Err(e) = lat.slip(0, 1, &mut NoObserver) {
            assert!(matches!(e, ModelError::StressOutOfRange { .. }), "{e}");
            assert!(e.to_string().contains("256 λ"), "{e}");
            refused = true;
            break;
        }
    }
    assert!(
        refused,
        "2000 forced slips of one cell never left the range"
    );
}
