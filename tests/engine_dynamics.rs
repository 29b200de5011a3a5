//! The engine against a from-scratch reference, and its exactness over long runs.
//!
//! These check the engine, not the paper's numbers, so they run on the `physical` preset
//! (kernel strength 1), whose propagator the reference values and hard cases were chosen for; the
//! truncated propagator loops at the paper preset's strength (docs/model.md §3.6).

use qmep::model::*;

/// A reference dynamics that recomputes every stress from (ℓ, ε) before each decision.
struct Reference {
    lat: Lattice,
    e: i64,
}

impl Reference {
    fn x(&mut self) -> (Vec<i64>, Vec<i64>) {
        let s = self.lat.stress_at_zero_from_scratch().unwrap();
        let n2 = s.len();
        let mut xp = vec![0; n2];
        let mut xm = vec![0; n2];
        for i in 0..n2 {
            let ell = self.lat.configuration()[i];
            let br = self.lat.landscape_mut().get(i, ell).unwrap();
            xp[i] = br.sp - s[i] - self.e;
            xm[i] = br.sm + s[i] + self.e;
        }
        (xp, xm)
    }

    fn set(&mut self, j: usize, dir: i32) {
        let mut ell = self.lat.configuration().to_vec();
        ell[j] += dir;
        self.lat.set_configuration(&ell).unwrap();
    }

    /// Drives to `target` and returns the slips (cell, dir) in order.
    fn drive(&mut self, target: i64) -> Vec<(usize, i8)> {
        let mut out = Vec::new();
        loop {
            let (xp, xm) = self.x();
            // Relax: the most negative strength first, lowest index on ties, forward first.
            let mut best: Option<(i64, usize, i8)> = None;
            for i in 0..xp.len() {
                for (v, d) in [(xp[i], 1i8), (xm[i], -1i8)] {
                    if v < 0 && best.is_none_or(|b| v < b.0 || (v == b.0 && i < b.1)) {
                        best = Some((v, i, d));
                    }
                }
            }
            if let Some((_, j, d)) = best {
                self.set(j, d as i32);
                out.push((j, d));
                continue;
            }
            // Stable: the next instability toward the target.
            let fwd = target >= self.e;
            let (gap, j) = if fwd {
                let (k, v) = xp
                    .iter()
                    .enumerate()
                    .min_by_key(|(i, v)| (**v, *i))
                    .unwrap();
                (*v, k)
            } else {
                let (k, v) = xm
                    .iter()
                    .enumerate()
                    .min_by_key(|(i, v)| (**v, *i))
                    .unwrap();
                (*v, k)
            };
            let reach = if fwd { self.e + gap } else { self.e - gap };
            if (fwd && reach >= target) || (!fwd && reach <= target) {
                self.e = target;
                return out;
            }
            self.e = reach;
            let d = if fwd { 1 } else { -1 };
            self.set(j, d);
            out.push((j, d as i8));
        }
    }
}

fn slips_of(r: &Recorder) -> Vec<(usize, i8)> {
    r.slips.iter().map(|s| (s.cell, s.dir)).collect()
}

#[test]
fn matches_reference_dynamics_on_small_lattices() {
    for (n, seed, prep, cutoff) in [
        (4, 1, Preparation::Fresh, None),
        (5, 2, Preparation::POORLY_AGED, None),
        (6, 3, Preparation::POORLY_AGED, None),
        (8, 4, Preparation::Fresh, None),
        (8, 5, Preparation::POORLY_AGED, Some(2.0)),
        (11, 6, Preparation::POORLY_AGED, Some(3.5)),
    ] {
        let mut p = Preset::Physical.params(n);
        p.kernel.cutoff = cutoff;
        let (mut lat, _) = build(p, seed, prep).unwrap();
        let mut reference = Reference {
            lat: lat.clone(),
            e: 0,
        };
        let amp = lat.strain_target(0.08).unwrap();
        for target in [amp, -amp, amp / 2, -amp, 0, 3 * amp] {
            let mut rec = Recorder::default();
            lat.drive_to_fixed(target, &mut rec).unwrap();
            let want = reference.drive(target);
            assert_eq!(slips_of(&rec), want, "N={n} seed={seed} target={target}");
            assert_eq!(lat.configuration(), reference.lat.configuration());
            assert!(lat.is_stable());
        }
        assert!(lat.slips() > 0, "N={n}: nothing happened");
    }
}

#[test]
fn a_million_slips_stay_exact() {
    // 10⁴ cycles at an amplitude with plastic activity, plus monotonic excursions in between:
    // the maintained field must equal the from-scratch evaluation bit for bit.
    let (mut lat, _) = build(Preset::Physical.params(16), 7, Preparation::POORLY_AGED).unwrap();
    let amp = lat.strain_target(0.07).unwrap();
    let mut cycles = 0;
    while lat.slips() < 1_000_000 || cycles < 10_000 {
        lat.drive_to_fixed(amp, &mut NoObserver).unwrap();
        lat.drive_to_fixed(-amp, &mut NoObserver).unwrap();
        lat.drive_to_fixed(0, &mut NoObserver).unwrap();
        cycles += 1;
        if cycles % 2500 == 0 {
            lat.drive_to(1.5, &mut NoObserver).unwrap();
            lat.drive_to(-1.5, &mut NoObserver).unwrap();
            lat.drive_to(0.0, &mut NoObserver).unwrap();
        }
    }
    assert!(lat.slips() >= 1_000_000);
    assert!(
        lat.recompute().unwrap(),
        "maintained stresses drifted from (ℓ, ε)"
    );
}

#[test]
fn a_slip_and_its_reverse_cancel_exactly() {
    let (mut lat, _) = build(Preset::Physical.params(16), 3, Preparation::POORLY_AGED).unwrap();
    let before: Vec<f64> = lat.stresses();
    let h = lat.hash();
    let s = lat.macro_stress();
    for j in [0, 17, 255] {
        lat.slip(j, 1, &mut NoObserver).unwrap();
        lat.slip(j, -1, &mut NoObserver).unwrap();
        lat.slip(j, -1, &mut NoObserver).unwrap();
        lat.slip(j, 1, &mut NoObserver).unwrap();
    }
    assert_eq!(lat.stresses(), before);
    assert_eq!(lat.hash(), h);
    assert_eq!(lat.macro_stress(), s);
}

#[test]
fn same_seed_same_history_and_replicas_agree() {
    let run = |seed| {
        let (mut lat, _) =
            build(Preset::Physical.params(16), seed, Preparation::POORLY_AGED).unwrap();
        let mut rec = Recorder::default();
        for _ in 0..20 {
            lat.drive_to(0.05, &mut rec).unwrap();
            lat.drive_to(-0.05, &mut rec).unwrap();
            lat.drive_to(0.0, &mut rec).unwrap();
        }
        (slips_of(&rec), lat.configuration().to_vec(), lat.stresses())
    };
    let a = run(11);
    assert_eq!(a, run(11));
    assert_ne!(a.1, run(12).1);
    // A clone taken mid-way evolves exactly like the original.
    let (mut lat, _) = build(Preset::Physical.params(16), 11, Preparation::POORLY_AGED).unwrap();
    lat.drive_to(0.05, &mut NoObserver).unwrap();
    let mut replica = lat.clone();
    for l in [&mut lat, &mut replica] {
        l.drive_to(-0.05, &mut NoObserver).unwrap();
        l.drive_to(0.08, &mut NoObserver).unwrap();
    }
    assert_eq!(lat.configuration(), replica.configuration());
    assert_eq!(lat.stresses(), replica.stresses());
}

#[test]
fn works_at_every_size_including_odd_ones() {
    for n in [4, 5, 7, 16, 17, 32, 33, 64, 65, 128] {
        let (mut lat, _) = build(Preset::Physical.params(n), 5, Preparation::POORLY_AGED).unwrap();
        let mut rec = Recorder::default();
        lat.drive_to(0.06, &mut rec).unwrap();
        lat.drive_to(-0.06, &mut rec).unwrap();
        assert!(lat.is_stable());
        assert!(!rec.slips.is_empty(), "N={n}: no plasticity at 0.06");
        assert_eq!(rec.slips.len() as u64, lat.slips());
        let total: u64 = rec.avalanches.iter().map(|a| a.slips).sum();
        assert_eq!(total, lat.slips());
        assert!(lat.recompute().unwrap(), "N={n}");
    }
}

#[test]
fn events_describe_the_slips() {
    let (mut lat, _) = build(Preset::Physical.params(16), 9, Preparation::POORLY_AGED).unwrap();
    let mut rec = Recorder::default();
    lat.drive_to(0.1, &mut rec).unwrap();
    let g0 = lat.physics().kernel().self_term();
    for e in &rec.slips {
        assert_eq!(e.ell_after, e.ell_before + e.dir as i32);
        assert!((e.stress_drop - (-g0 * e.plastic_strain.abs())).abs() < 1e-15);
        assert!(e.strain <= 0.1 + 1e-15);
    }
    // The first avalanche is triggered by the weakest cell, at a strain where its x⁺ reaches 0.
    let first = rec.avalanches[0];
    assert_eq!(rec.slips[0].cell, first.trigger);
    assert!(first.stress_after < first.stress_before);
}

#[test]
fn preparation_reproduces_sigma_ini() {
    let phys = Physics::new(Preset::Physical.params(16)).unwrap();
    let mean = |prep| {
        (0..20)
            .map(|s| prepare(&phys, s, prep).unwrap().1.sigma_ini)
            .sum::<f64>()
            / 20.0
    };
    let fresh = mean(Preparation::Fresh);
    let aged = mean(Preparation::POORLY_AGED);
    // Raw Weibull(2, 0.1) mean is 0.0886; the paper's poorly aged glass has 0.112.
    assert!((fresh - 0.0886).abs() < 0.004, "fresh σ_ini {fresh}");
    assert!((aged - 0.112).abs() < 0.003, "aged σ_ini {aged}");
    // A stable glass with Σ = 0 at ε = 0.
    let (lat, rep) = prepare(&phys, 1, Preparation::POORLY_AGED).unwrap();
    assert!(lat.is_stable());
    // Zero up to the remainder of the integer mean: below one stress unit (λ·2⁻²⁰).
    assert!(lat.macro_stress().abs() < lat.scale().stress_of(1));
    assert!(rep.residual_std > 0.01);
}

#[test]
fn the_cutoff_approximation_is_exact_in_its_own_terms() {
    let mut p = Preset::Physical.params(32);
    p.kernel.cutoff = Some(4.0);
    let (mut lat, _) = build(p, 2, Preparation::POORLY_AGED).unwrap();
    for _ in 0..200 {
        lat.drive_to(0.06, &mut NoObserver).unwrap();
        lat.drive_to(-0.06, &mut NoObserver).unwrap();
        lat.drive_to(0.0, &mut NoObserver).unwrap();
    }
    assert!(lat.slips() > 10_000);
    assert!(lat.recompute().unwrap());
    // A cutoff beyond half the lattice is the exact kernel.
    let mut q = Preset::Physical.params(16);
    q.kernel.cutoff = Some(8.0);
    assert!(Physics::new(q).unwrap().local().is_none());
}
