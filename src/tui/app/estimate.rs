//! How long a request would take, to ask before a run of days: the engine's speed as the explorer
//! measured it on this lattice (ticks per second of work), and the ticks a cycle takes, from the
//! session's own cycles or, beyond what it has seen, from the plastic flow the amplitude forces.
//! An order of magnitude, said as one ("about 3 hours").

use std::time::Duration;

use super::App;
use crate::session::{Session, Step};
use crate::text::plural;

/// Seconds per tick before anything was measured: a fixed cost and a pass over the lattice. On a
/// 2-core x86-64 guest (quick build, 200 cycles at ε_T = 0.03 and 0.06, 2 at 0.5, seeds 1) a tick
/// took 0.9–1.4 µs at 16×16, 1.3–2.4 at 32×32, 4.2–5.8 at 64×64 and 11–17 at 128×128.
const DEFAULT_SECS_PER_TICK: (f64, f64) = (1e-6, 1e-9);

/// Above this the explorer asks before it starts.
pub(super) const ASK_ABOVE: Duration = Duration::from_secs(120);

/// The largest training amplitude of the paper's figures is 0.1; beyond this the explorer asks.
pub(super) const PHYSICAL_AMPLITUDE: f64 = 0.25;

/// The engine's measured speed on the current lattice.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Speed {
    ticks: u64,
    secs: f64,
    cells: usize,
}

impl App {
    /// Why `step` deserves a question before it starts (a run of many minutes or more, an
    /// amplitude far beyond the physical range), with the estimated time; None if it does not.
    pub(super) fn absurd(&self, step: Step) -> Option<String> {
        let s = &self.session;
        let cells = s.lattice().cells();
        let per_tick = self.speed.secs_per_tick(cells);
        let amp = s.protocol().amplitude;
        let cycle = |eps: f64| ticks_per_cycle(s, eps) * per_tick;
        let n = s.lattice().size();
        match step {
            Step::Cycles(k) => {
                let t = k as f64 * cycle(amp);
                (t > ASK_ABOVE.as_secs_f64()).then(|| {
                    format!(
                        "{} at {n}×{n} take about {} (estimated from this session's speed).",
                        plural(k as u64, "cycle"),
                        words(t)
                    )
                })
            }
            Step::SetMaxCycles(k) => {
                let t = k as f64 * cycle(amp);
                (t > ASK_ABOVE.as_secs_f64()).then(|| {
                    format!(
                        "A training budget of {} lets t run for up to {} at {n}×{n} when no \
                         limit cycle comes (estimated).",
                        plural(k as u64, "cycle"),
                        words(t)
                    )
                })
            }
            // One the engine cannot drive is refused by the session, without a question.
            Step::SetAmplitude(a)
                if a > PHYSICAL_AMPLITUDE
                    && crate::protocol::check_amplitude("ε_T", a, s.lattice().scale()).is_ok() =>
            {
                Some(format!(
                    "ε_T = {a} is far beyond anything physical (the paper trains at ε_T below 0.1; \
                     above about 0.1 every cell flows). One cycle at it takes about {} at {n}×{n}, \
                     t up to {} (estimated).",
                    words(cycle(a)),
                    words(cycle(a) * s.protocol().max_cycles as f64)
                ))
            }
            _ => None,
        }
    }
}

impl Speed {
    /// Books `ticks` of work done in `secs` on a lattice of `cells` cells (a new size starts over).
    pub(super) fn book(&mut self, ticks: u64, secs: f64, cells: usize) {
        if cells != self.cells {
            *self = Speed {
                cells,
                ..Speed::default()
            };
        }
        self.ticks += ticks;
        self.secs += secs;
    }

    /// Seconds per tick on a lattice of `cells` cells: measured once enough work was seen.
    pub(super) fn secs_per_tick(&self, cells: usize) -> f64 {
        if cells == self.cells && self.ticks >= 1000 && self.secs > 0.01 {
            self.secs / self.ticks as f64
        } else {
            DEFAULT_SECS_PER_TICK.0 + DEFAULT_SECS_PER_TICK.1 * cells as f64
        }
    }
}

/// Ticks one cycle of amplitude `eps` takes on the session's glass: four leg ends plus the slips
/// and avalanche triggers. At the session's own amplitude, what its last cycles took (up to ten);
/// otherwise (or before any cycle) what plastic flow at `eps` forces: the plastic strain follows
/// the applied strain, 4 ε a cycle, in increments of η λ Γ(1 + 1/κ) / 2 per slip of one cell (the
/// mean of the model's U[0, η (σ⁺ + σ⁻)/2]) over N² cells, a fraction min(1, (ε/λ)^1.2) of it
/// below yielding. That fraction is fitted to the same runs as `DEFAULT_SECS_PER_TICK`: the
/// ticks of a cycle averaged over the first 200 (transient included) came within 10 % of it at
/// ε_T = 0.03 and 0.06 and within 25 % at 0.5, from 16×16 to 128×128.
pub(super) fn ticks_per_cycle(s: &Session, eps: f64) -> f64 {
    let c = s.cycle();
    if c > 0 && eps == s.protocol().amplitude {
        let k = c.min(10);
        if let (Some(a), Some(b)) = (s.cycle_tick(c - k), s.cycle_tick(c)) {
            return (b - a) as f64 / k as f64;
        }
    }
    let p = s.lattice().params();
    let step = p.eta * p.lambda * gamma_1_plus(1.0 / p.kappa) / 2.0;
    if step <= 0.0 {
        return 4.0;
    }
    let flowing = (eps / p.lambda).powf(1.2).min(1.0);
    4.0 + 4.0 * eps * p.cells() as f64 / step * flowing
}

/// Γ(1 + x) for x in (0, 1], by Stirling's series on Γ(x + 6) (relative error below 1e-7: more
/// than an estimate needs).
fn gamma_1_plus(x: f64) -> f64 {
    let z = x + 6.0;
    let ln = (z - 0.5) * z.ln() - z + 0.5 * (2.0 * std::f64::consts::PI).ln() + 1.0 / (12.0 * z)
        - 1.0 / (360.0 * z * z * z);
    let mut g = ln.exp();
    for k in 1..=5 {
        g /= x + k as f64;
    }
    g
}

/// A duration in words: "40 s", "12 minutes", "3.5 hours", "2.3 days", "4 years".
pub(super) fn words(secs: f64) -> String {
    let (v, unit) = match secs {
        s if s < 90.0 => return format!("{} s", s.round().max(1.0)),
        s if s < 5400.0 => (s / 60.0, "minutes"),
        s if s < 2.0 * 86400.0 => (s / 3600.0, "hours"),
        s if s < 2.0 * 365.0 * 86400.0 => (s / 86400.0, "days"),
        s => (s / (365.0 * 86400.0), "years"),
    };
    if v < 10.0 {
        format!("{v:.1} {unit}")
    } else {
        format!("{v:.0} {unit}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{ModelParams, Preparation};
    use crate::session::{Protocol, Setup, Step};

    #[test]
    fn gamma_and_words() {
        assert!((gamma_1_plus(1.0) - 1.0).abs() < 1e-7);
        assert!((gamma_1_plus(0.5) - 0.886_226_925).abs() < 1e-7);
        assert_eq!(words(40.2), "40 s");
        assert_eq!(words(720.0), "12 minutes");
        assert_eq!(words(3.5 * 3600.0), "3.5 hours");
        assert_eq!(words(2.3 * 86400.0), "2.3 days");
    }

    #[test]
    fn cycles_cost_what_the_session_saw_and_flow_forces_more() {
        let mut s = Session::new(Setup {
            params: ModelParams::with_size(8),
            seed: 1,
            preparation: Preparation::POORLY_AGED,
            protocol: Protocol {
                amplitude: 0.04,
                ..Protocol::default()
            },
        })
        .unwrap();
        // Before any cycle: the flow estimate, within a factor of two of what 20 cycles take.
        let guess = ticks_per_cycle(&s, 0.04);
        s.run(Step::Cycles(20)).unwrap();
        let mean = s.ticks() as f64 / 20.0;
        assert!(guess > mean / 2.0 && guess < mean * 2.0, "{guess} {mean}");
        // After: what the last ten cycles took.
        let last = (s.ticks() - s.cycle_tick(10).unwrap()) as f64 / 10.0;
        assert_eq!(ticks_per_cycle(&s, 0.04), last);
        // Far beyond yielding every cell slips thousands of times a cycle.
        let far = ticks_per_cycle(&s, 150.0);
        assert!(far > 64.0 * 1000.0, "{far}");
        // Measured speed replaces the default once there is enough of it.
        let mut sp = Speed::default();
        assert_eq!(sp.secs_per_tick(64), 1e-6 + 64e-9);
        sp.book(5000, 0.05, 64);
        assert_eq!(sp.secs_per_tick(64), 1e-5);
        assert_eq!(sp.secs_per_tick(256), 1e-6 + 256e-9, "another size");
    }

    #[test]
    fn a_budget_of_hours_asks_in_one_sentence() {
        let app = crate::tui::testing::app_of(Setup {
            params: ModelParams::with_size(32),
            seed: 1,
            preparation: Preparation::POORLY_AGED,
            protocol: Protocol {
                amplitude: 0.09,
                ..Protocol::default()
            },
        });
        assert_eq!(app.absurd(Step::SetMaxCycles(100)), None);
        let q = app
            .absurd(Step::SetMaxCycles(1_000_000))
            .expect("a million cycles at 32×32 ask");
        assert!(
            q.starts_with("A training budget of 1000000 cycles lets t run for up to"),
            "{q}"
        );
        assert!(q.ends_with("when no limit cycle comes (estimated)."), "{q}");
        assert!(!q.contains("  "), "one space between words: {q}");
    }
}
