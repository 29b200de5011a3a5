//! What the explorer says after a step, in plain English: counts with their plurals, no internal
//! names (engine ticks, class identifiers, Rust debug text).

use crate::protocol::CycleClass;
use crate::session::{CycleState, Event, Session, Step};

use crate::text::plural;

/// A limit-cycle class in words.
pub fn class_text(class: CycleClass) -> String {
    match class {
        CycleClass::Elastic => "elastic (no slip in the cycle)".into(),
        CycleClass::Plastic1 => "plastic, the same slips every cycle".into(),
        CycleClass::Multi(p) => format!("multiperiodic (period {p})"),
        CycleClass::None => "none".into(),
    }
}

/// The training state in words, short enough for the status bar.
pub fn cycle_state_short(s: CycleState) -> String {
    match s {
        CycleState::Training(0) => "not trained".into(),
        CycleState::Training(c) => format!("training, {}", plural(c, "cycle")),
        CycleState::Limit {
            transient,
            period,
            class,
        } => {
            let kind = match class {
                CycleClass::Elastic => "elastic",
                CycleClass::Plastic1 => "plastic",
                CycleClass::Multi(_) => "multiperiodic",
                CycleClass::None => "none",
            };
            format!("limit cycle: {kind}, period {period}, after {transient}")
        }
        CycleState::NoLimit(c) => format!("no limit cycle in {}", plural(c, "cycle")),
    }
}

/// The training state as a sentence (replay summaries, messages).
pub fn cycle_state_text(s: CycleState) -> String {
    match s {
        CycleState::Training(0) => "not trained yet".into(),
        CycleState::Training(c) => format!("trained for {} without a repeat", plural(c, "cycle")),
        CycleState::Limit {
            transient,
            period,
            class,
        } => format!(
            "limit cycle of period {period} reached after {} of training: {}",
            plural(transient, "cycle"),
            class_text(class)
        ),
        CycleState::NoLimit(c) => format!("no limit cycle within {}", plural(c, "cycle")),
    }
}

/// The session at the start of a step, to say afterwards what the step did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Before {
    /// The step.
    pub step: Step,
    /// Finished avalanches.
    pub avalanches: u64,
    /// Slips since preparation.
    pub slips: u64,
    /// Completed cycles.
    pub cycle: u64,
}

impl Before {
    /// Notes the session's counters.
    pub fn of(step: Step, s: &Session) -> Before {
        Before {
            step,
            avalanches: s.avalanche_count(),
            slips: s.lattice().slips(),
            cycle: s.cycle(),
        }
    }
}

/// A session's event in the explorer's words.
pub fn event_text(e: &Event) -> String {
    match e {
        Event::Elastic => "no plastic event in a whole cycle: the response is elastic".into(),
        Event::Avalanche { size, strain } => {
            format!("avalanche of {} at ε = {strain:+.5}", plural(*size, "slip"))
        }
        Event::LimitFound {
            transient,
            period,
            class,
        } => cycle_state_text(CycleState::Limit {
            transient: *transient,
            period: *period,
            class: *class,
        }),
        Event::NoLimit { cycles } => cycle_state_text(CycleState::NoLimit(*cycles)),
        Event::ReadoutDone { best: Some((e, d)) } => {
            format!("read-out done: smallest d_st = {d:.4} at ε_R = {e:.4}")
        }
        Event::ReadoutDone { best: None } => "read-out done".into(),
        Event::ReadoutCancelled { done, of } => {
            format!("read-out cancelled after {done} of {of} points")
        }
        Event::Cancelled {
            step,
            cycle,
            strain,
        } => format!(
            "{} cancelled at cycle {cycle}, ε = {strain:+.4}",
            step.label()
        ),
        Event::Stopped { step, error } => format!("{} stopped: {error}", step.label()),
        Event::RewindStopped { step, error } => {
            format!("rewind stopped at {}: {error}", step.label())
        }
    }
}

/// What a finished step did. `event` is the session's own report: an error or an elastic
/// response is said as it is; otherwise the counters before and after tell.
pub(super) fn finished(b: &Before, s: &Session, event: Option<Event>) -> String {
    if let Some(e) = &event
        && (e.is_error() || *e == Event::Elastic)
    {
        return event_text(e);
    }
    let lat = s.lattice();
    let slips = lat.slips() - b.slips;
    let avalanches = s.avalanche_count().saturating_sub(b.avalanches);
    match b.step {
        Step::Slip => {
            let more = if s.mid_avalanche() {
                "the avalanche goes on (a finishes it)"
            } else {
                "and the glass is stable again"
            };
            format!("one slip at ε = {:+.5}, {more}", lat.strain())
        }
        Step::Avalanche => match s.avalanches().last() {
            Some(a) if avalanches > 0 => format!(
                "avalanche of {} at ε = {:+.5}, Σ {:+.4} → {:+.4}",
                plural(a.size, "slip"),
                a.strain,
                a.stress_before,
                a.stress_after
            ),
            _ => "no avalanche".into(),
        },
        Step::Quarter | Step::Half | Step::Cycle | Step::Cycles(_) => format!(
            "{} done: ε = {:+.4}, {}, {}",
            b.step.label(),
            lat.strain(),
            plural(avalanches, "avalanche"),
            plural(slips, "slip")
        ),
        // The training state counts the whole epoch; the parenthesis what this step ran.
        Step::UntilLimitCycle => format!(
            "{} (this step: {}, {})",
            cycle_state_text(s.cycle_state()),
            plural(s.cycle() - b.cycle, "cycle"),
            plural(slips, "slip")
        ),
        // The smallest d_st past the first point, as `qmep replay` says it: at the smallest ε_R
        // every state comes back nearly, memory or not.
        Step::Readout => match s.readouts().last() {
            Some(r) => match r.best() {
                Some((e, d)) => format!(
                    "read-out done, {}: smallest d_st = {d:.4} at ε_R = {e:.4}",
                    plural(r.points.len() as u64, "point")
                ),
                None => "read-out done".into(),
            },
            None => "read-out done".into(),
        },
        Step::PinReference => "pinned this state as the reference of the Δℓ map".into(),
        _ => format!("set {}", b.step.label()),
    }
}

/// What a cancelled step had done.
pub(super) fn cancelled(b: &Before, s: &Session) -> String {
    let lat = s.lattice();
    match b.step {
        Step::Readout => {
            let (done, of) = s
                .readouts()
                .last()
                .map(|r| (r.points.len(), r.preisach.len()))
                .unwrap_or((0, 0));
            format!("read-out cancelled after {done} of {of} points")
        }
        Step::UntilLimitCycle => format!(
            "training cancelled after {} (budget {})",
            plural(s.cycle() - b.cycle, "cycle"),
            s.protocol().max_cycles
        ),
        _ => format!(
            "{} cancelled at ε = {:+.4}, after {}",
            b.step.label(),
            lat.strain(),
            plural(lat.slips() - b.slips, "slip")
        ),
    }
}

/// The sample in words: "32×32, seed 7, poorly aged glass".
pub fn sample_words(s: &crate::session::Setup) -> String {
    let n = s.params.size;
    format!(
        "{n}×{n}, seed {}, {}",
        s.seed,
        preparation_words(s.preparation)
    )
}

/// A preparation in words: "poorly aged glass".
pub fn preparation_words(p: crate::model::Preparation) -> String {
    use crate::model::Preparation;
    match p {
        Preparation::Fresh => "fresh glass".to_string(),
        p if p == Preparation::POORLY_AGED => "poorly aged glass".to_string(),
        Preparation::Aged { law, thermal, .. } if law != 1.0 || thermal > 0.0 => {
            format!("glass prepared {}", p.label().unwrap_or_default())
        }
        Preparation::Aged { sweeps, relax, .. } if relax > 0.0 => {
            format!("glass aged {sweeps} sweeps ({relax} without slip)")
        }
        Preparation::Aged { sweeps, .. } => format!("glass aged {sweeps} sweeps"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classes_read_as_english() {
        let s = cycle_state_text(CycleState::Limit {
            transient: 4,
            period: 1,
            class: CycleClass::Plastic1,
        });
        assert_eq!(
            s,
            "limit cycle of period 1 reached after 4 cycles of training: plastic, the same slips every cycle"
        );
        assert!(!s.contains('{') && !s.contains("Plastic1"));
        assert_eq!(
            cycle_state_short(CycleState::NoLimit(1)),
            "no limit cycle in 1 cycle"
        );
    }
}
