//! The search behind tour 02 (scenarios/02-elastic-limit-cycle.ron): a glass of the tour's model
//! that slips a few times and then settles into an elastic limit cycle.
//! `cargo run --release --example tour_search [SEEDS]` prints every seed below SEEDS (default
//! 400) at ε_T ∈ {0.020, 0.022, 0.024} (below ε_hys ≈ 0.025) whose training slips 3 to 40 times
//! and then reaches an elastic limit cycle. At 16×16 no seed below 400 slips in more than its
//! first cycle before an elastic cycle; the tour takes seed 157 at ε_T = 0.024, the most slips
//! (8, in the first cycle).

use qmep::protocol::CycleClass;
use qmep::scenario::Scenario;
use qmep::session::{CycleState, Session, Step};

fn main() {
    let seeds: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(400);
    let base = Scenario::load("scenarios/02-elastic-limit-cycle.ron".as_ref()).expect("tour 02");
    for amp in [0.020, 0.022, 0.024] {
        for seed in 0..seeds {
            let mut setup = base.setup();
            setup.seed = seed;
            setup.protocol.amplitude = amp;
            let mut s = Session::new(setup).expect("the tour's model");
            let mut per_cycle = Vec::new();
            let mut state = CycleState::Training(0);
            while per_cycle.len() < 50 {
                let before = s.lattice().slips();
                s.run(Step::Cycle).expect("a cycle");
                per_cycle.push(s.lattice().slips() - before);
                state = s.cycle_state();
                if !matches!(state, CycleState::Training(_)) {
                    break;
                }
            }
            let total: u64 = per_cycle.iter().sum();
            if let CycleState::Limit {
                transient,
                class: CycleClass::Elastic,
                ..
            } = state
                && transient >= 1
                && (3..=40).contains(&total)
            {
                println!(
                    "seed {seed} ε_T {amp}: slips per cycle {per_cycle:?}, elastic after {transient}"
                );
            }
        }
    }
}
