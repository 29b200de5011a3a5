use qmep::model::*;
fn main() {
    let t = std::time::Instant::now();
    let (mut lat, rep) = build(ModelParams::default(), 1, Preparation::POORLY_AGED).unwrap();
    println!("prep {:?} in {:?}", rep, t.elapsed());
    let sc = lat.scale();
    let amp = sc.strain_to_fixed(0.05);
    let t = std::time::Instant::now();
    let mut cyc = 0;
    for c in 0..2000 {
        let h0 = lat.hash();
        lat.drive_to_fixed(amp, &mut NoObserver).unwrap();
        lat.drive_to_fixed(-amp, &mut NoObserver).unwrap();
        lat.drive_to_fixed(0, &mut NoObserver).unwrap();
        cyc = c;
        if lat.hash() == h0 {
            break;
        }
    }
    println!(
        "cycles {cyc} slips {} in {:?} -> {:.1} M/s; stress {}",
        lat.slips(),
        t.elapsed(),
        lat.slips() as f64 / t.elapsed().as_secs_f64() / 1e6,
        lat.macro_stress()
    );
    println!("recompute equal: {}", lat.recompute().unwrap());
    let mut l2 = build(ModelParams::default(), 1, Preparation::Fresh)
        .unwrap()
        .0;
    let t = std::time::Instant::now();
    l2.drive_to(1.0, &mut NoObserver).unwrap();
    println!(
        "monotonic slips {} in {:?} -> {:.1} M/s; stress {}",
        l2.slips(),
        t.elapsed(),
        l2.slips() as f64 / t.elapsed().as_secs_f64() / 1e6,
        l2.macro_stress()
    );
}
