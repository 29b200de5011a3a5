//! Would two glasses stepped in turn in one thread hide each other's latency? A probe for
//! issue 25: `cargo run --release --example pair_probe [cycles] [rounds]`.
//!
//! Two N = 16 glasses of the `physical` preset cycle at ε = ±0.05 for `cycles` cycles, each
//! one slip at a time (`Lattice::relax_step` while unstable, `Lattice::advance` otherwise),
//! either one glass after the other or the two in turn, slip for slip. Both ways run the
//! same slips and end in the same states (checked); the ratio of their times says how much
//! of a slip is the latency of its own chain (sweep, locating, the next increment) that the
//! other glass's work could fill. On the 2-vCPU AMD EPYC guest of 2026-12-24: none, in turn is
//! 5–7 % slower (`bench/runs/2026-12-24-amd-epyc/asm.md`). With the fused slip instead of
//! `relax_step`, and with both glasses' passes issued together, see
//! `bench/runs/2026-12-24-amd-epyc/chain.md` and the patches beside it (in turn 1.03–1.07×,
//! paired passes 0.88–0.97×).

use std::sync::Arc;
use std::time::Instant;

use qmep::model::{Advance, Lattice, NoObserver, Physics, Preparation, Preset, prepare};

/// One glass between slips: where its current leg goes, and how many legs are left.
struct Walk {
    lat: Lattice,
    amp: i64,
    sign: i64,
    legs: u64,
    slips: u64,
}

impl Walk {
    fn new(phys: &Arc<Physics>, seed: u64, cycles: u64) -> Walk {
        let (lat, _) = prepare(phys, seed, Preparation::POORLY_AGED).expect("prepared");
        let amp = lat.strain_target(0.05).expect("in range");
        Walk {
            lat,
            amp,
            sign: 1,
            legs: 2 * cycles,
            slips: 0,
        }
    }

    /// One slip (or the end of a leg); false when every leg is done.
    #[inline(always)]
    fn step(&mut self) -> bool {
        if self.legs == 0 {
            return false;
        }
        if !self.lat.is_stable() {
            self.slips += self.lat.relax_step(&mut NoObserver).expect("relaxes");
            return true;
        }
        match self
            .lat
            .advance(self.sign * self.amp, &mut NoObserver)
            .expect("drives")
        {
            Advance::Reached => {
                self.sign = -self.sign;
                self.legs -= 1;
            }
            Advance::Triggered(_) => self.slips += 1,
        }
        true
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let cycles: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(2000);
    let rounds: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(5);
    // One physics (kernel table, layout) for both glasses, as an ensemble's threads share it.
    let phys = Physics::with_pass(
        Preset::Physical.params(16),
        qmep::model::Isa::detect(),
        true,
    )
    .expect("valid parameters");
    let (mut one, mut two) = (Vec::new(), Vec::new());
    for _ in 0..rounds {
        let (mut a, mut b) = (Walk::new(&phys, 1, cycles), Walk::new(&phys, 2, cycles));
        let t = Instant::now();
        while a.step() {}
        while b.step() {}
        let seq = t.elapsed().as_secs_f64();
        let (mut c, mut d) = (Walk::new(&phys, 1, cycles), Walk::new(&phys, 2, cycles));
        let t = Instant::now();
        loop {
            let x = c.step();
            let y = d.step();
            if !x && !y {
                break;
            }
        }
        let pair = t.elapsed().as_secs_f64();
        assert_eq!((a.slips, b.slips), (c.slips, d.slips));
        assert_eq!(a.lat.hash(), c.lat.hash());
        assert_eq!(b.lat.hash(), d.lat.hash());
        let slips = (a.slips + b.slips) as f64;
        one.push(slips / seq);
        two.push(slips / pair);
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (m1, m2) = (median(&mut one), median(&mut two));
    println!(
        "one after the other {:.3} M slips/s, in turn {:.3} M slips/s, ratio {:.3} ({rounds} rounds of {cycles} cycles)",
        m1 / 1e6,
        m2 / 1e6,
        m2 / m1
    );
}
