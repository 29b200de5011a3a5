//! What-if previews leave the explored state untouched and show what the real step does.

use qmep::graph::{Dir, What, preview};
use qmep::model::{Lattice, ModelParams, NoObserver, Preparation, Recorder, build};
use qmep::protocol::train;

fn snapshot(l: &Lattice) -> (u64, Vec<i32>, i64, f64, u64) {
    (
        l.hash(),
        l.configuration().to_vec(),
        l.strain_fixed(),
        l.macro_stress(),
        l.slips(),
    )
}

fn trained() -> Lattice {
    let (mut lat, _) = build(ModelParams::with_size(8), 7, Preparation::POORLY_AGED).unwrap();
    train(&mut lat, 0.04, 200, &mut NoObserver).unwrap();
    lat.drive_to(0.015, &mut NoObserver).unwrap();
    lat
}

#[test]
fn previews_leave_the_state_untouched() {
    let mut lat = trained();
    let before = snapshot(&lat);
    let mut whats = vec![
        What::Next(Dir::Up),
        What::Next(Dir::Down),
        What::ToStrain(0.04),
        What::ToStrain(-0.04),
    ];
    whats.extend((0..lat.cells()).map(|cell| What::Trigger { cell, dir: 0 }));
    whats.extend((0..8).map(|cell| What::Trigger { cell, dir: -1 }));
    let mut moved = 0;
    for w in whats {
        let p = preview(&lat, w).unwrap();
        moved += !p.changed.is_empty() as usize;
        assert_eq!(snapshot(&lat), before, "{w:?}");
    }
    assert!(moved > 10, "previews should show some avalanches");
    assert!(lat.recompute().unwrap(), "maintained stresses still exact");
}

#[test]
fn previews_match_the_real_steps() {
    let lat = trained();
    // Drive to a strain.
    let p = preview(&lat, What::ToStrain(0.04)).unwrap();
    let mut real = lat.clone();
    let mut rec = Recorder::default();
    real.drive_to(0.04, &mut rec).unwrap();
    assert_eq!(p.slips, rec.slips);
    assert_eq!(p.avalanches, rec.avalanches);
    assert_eq!(p.hash_after, real.hash());
    assert_eq!(p.strain_after, real.strain());
    // A forced slip: the trigger then the relaxation at fixed strain.
    let cell = 5;
    let p = preview(&lat, What::Trigger { cell, dir: 1 }).unwrap();
    let mut real = lat.clone();
    let mut rec = Recorder::default();
    real.slip(cell, 1, &mut rec).unwrap();
    real.relax(&mut rec).unwrap();
    assert_eq!(p.slips, rec.slips);
    assert_eq!(p.hash_after, real.hash());
    let changed: Vec<usize> = p.changed.iter().map(|c| c.0).collect();
    for (c, (&a, &b)) in real
        .configuration()
        .iter()
        .zip(lat.configuration())
        .enumerate()
    {
        assert_eq!(a != b, changed.contains(&c));
    }
}

#[test]
fn next_needs_a_stable_state() {
    let mut lat = trained();
    // Ten forward slips of one cell drop its stress far below its backward threshold.
    let mut ell = lat.configuration().to_vec();
    ell[0] += 10;
    lat.set_configuration(&ell).unwrap();
    assert!(!lat.is_stable());
    let before = snapshot(&lat);
    assert!(preview(&lat, What::Next(Dir::Up)).is_err());
    // A strain preview relaxes first, like the real drive, and changes nothing either.
    let p = preview(&lat, What::ToStrain(0.0)).unwrap();
    assert!(p.changed.iter().any(|c| c.0 == 0));
    assert_eq!(snapshot(&lat), before);
}
