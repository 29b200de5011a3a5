//! Headless replay: re-run a scenario's steps and compare every checkpoint, starting with
//! checkpoint 0, the prepared glass (so a changed seed, κ or preparation is found before the
//! first step). A differing checkpoint is reported with what differs, as far as the file records
//! it: strain, slips, cycles, the training state and the first differing cells.

use serde::Serialize;

use super::file::{Checkpoint, Scenario};
use crate::session::{Event, Session, SessionError, StateSummary};
use crate::text::plural;

/// Why a scenario could not be replayed at all.
#[derive(Debug, thiserror::Error)]
pub enum ReplayError {
    /// The glass could not be prepared.
    #[error("cannot prepare the glass: {0}")]
    Setup(SessionError),
    /// A step could not run (for example a read-out mid-cycle).
    #[error("step {step} ({label}): {source}")]
    Step {
        /// Its number (1: the first).
        step: usize,
        /// What it is.
        label: String,
        /// Why.
        source: SessionError,
    },
    /// The compare glass (B) could not be replayed.
    #[error("compare glass B: {0}")]
    Compare(Box<ReplayError>),
}

/// How checkpoint 0 (the prepared glass) went.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Initial {
    /// It matched.
    Matched,
    /// The file has none (written before qmep recorded it).
    Unchecked,
    /// It differed: see [`ReplayReport::divergence`].
    Diverged,
}

/// The first checkpoint that differed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Divergence {
    /// Steps done at the checkpoint (0: the prepared glass).
    pub after: usize,
    /// What the step was (`None` for the prepared glass).
    pub step: Option<String>,
    /// The hash the file expects.
    pub expected: String,
    /// The hash the replay reached.
    pub got: String,
    /// What differs, one plain sentence each.
    pub differences: Vec<String>,
    /// Whether the checkpoint records more than the hash.
    pub detailed: bool,
}

/// Whether a replay proves what the file claims.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Every checkpoint matched, and there was at least one.
    Verified,
    /// The file has no checkpoints: the replay ran but proves nothing.
    Unverified,
    /// A checkpoint differed.
    Diverged,
}

/// What a replay found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReplayReport {
    /// Steps in the file.
    pub steps: usize,
    /// Steps run (all of them unless a checkpoint differed).
    pub steps_run: usize,
    /// Checkpoints in the file.
    pub checkpoints: usize,
    /// Checkpoints compared and equal.
    pub matched: usize,
    /// How checkpoint 0 went.
    pub initial: Initial,
    /// The first divergence.
    pub divergence: Option<Divergence>,
    /// Final cycle count.
    pub cycles: u64,
    /// Final state hash.
    pub final_hash: String,
    /// Final training state, in words.
    pub cycle_state: String,
    /// Messages the steps produced, in order.
    pub notes: Vec<String>,
    /// The replay of the compare glass (B), when the file has one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub compare: Option<Box<ReplayReport>>,
}

impl ReplayReport {
    /// Verified, unverified or diverged.
    pub fn verdict(&self) -> Verdict {
        let own = if self.divergence.is_some() {
            Verdict::Diverged
        } else if self.checkpoints == 0 {
            Verdict::Unverified
        } else {
            Verdict::Verified
        };
        match self.compare.as_ref().map(|b| b.verdict()) {
            Some(Verdict::Diverged) => Verdict::Diverged,
            Some(Verdict::Unverified) if own == Verdict::Verified => Verdict::Unverified,
            _ => own,
        }
    }

    /// A plain-English summary (one line, more lines for a divergence's differences); a
    /// compare glass's on lines of its own.
    pub fn summary(&self) -> String {
        let own = self.own_summary();
        match &self.compare {
            None => own,
            Some(b) => format!(
                "glass A {own}\n  glass B {}",
                b.own_summary().replace('\n', "\n  ")
            ),
        }
    }

    fn own_summary(&self) -> String {
        let steps = plural(self.steps as u64, "step");
        let end = format!(
            "{}, {}, state {}",
            plural(self.cycles, "cycle"),
            self.cycle_state,
            self.final_hash
        );
        match (&self.divergence, self.verdict()) {
            (Some(d), _) => {
                let at = match &d.step {
                    None => "step 0 (the prepared glass)".to_string(),
                    Some(l) => format!("step {} ({l})", d.after),
                };
                let mut s = format!(
                    "DIVERGED at {at}: expected state hash {}, got {}",
                    d.expected, d.got
                );
                if d.differences.is_empty() {
                    s.push_str(if d.detailed {
                        "\n  strain, slips, cycles, training state and cells agree: the \
                         difference is in the protocol settings, read-outs or pinned reference"
                    } else {
                        "\n  the file records only the hash here \
                         (qmep replay --update records what to compare)"
                    });
                }
                for line in &d.differences {
                    s.push_str("\n  ");
                    s.push_str(line);
                }
                s
            }
            (None, Verdict::Unverified) => format!(
                "UNVERIFIED: ran {steps}, but the file has no checkpoints to compare \
                 (qmep replay --update writes them); {end}"
            ),
            (None, _) => {
                let glass = match self.initial {
                    Initial::Matched => "the prepared glass and ",
                    _ => "",
                };
                let step_cps = self.checkpoints - usize::from(self.initial == Initial::Matched);
                let mut s = format!(
                    "verified: {glass}{} of {steps} match their checkpoints; {end}",
                    step_cps
                );
                if self.initial == Initial::Unchecked {
                    s.push_str(
                        "\n  step 0 (the prepared glass) unchecked: the file has no checkpoint 0 \
                         (qmep replay --update adds it)",
                    );
                }
                s
            }
        }
    }
}

/// What differs between what a checkpoint records and the replayed state, one sentence each.
pub fn differences(cp: &Checkpoint, got: &StateSummary, size: usize) -> Vec<String> {
    let mut out = Vec::new();
    if let Some(e) = cp.strain
        && e != got.strain
    {
        out.push(format!("strain: expected {e:+.6}, got {:+.6}", got.strain));
    }
    if let Some(e) = cp.slips
        && e != got.slips
    {
        out.push(format!("slips: expected {e}, got {}", got.slips));
    }
    if let Some(e) = cp.cycle
        && e != got.cycle
    {
        out.push(format!("cycles: expected {e}, got {}", got.cycle));
    }
    if let Some(e) = &cp.state
        && *e != got.state
    {
        out.push(format!("training state: expected {e}, got {}", got.state));
    }
    if let Some(e) = &cp.cells {
        let diff: Vec<usize> = e
            .chars()
            .zip(got.cells.chars())
            .enumerate()
            .filter(|(_, (a, b))| !a.eq_ignore_ascii_case(b))
            .map(|(i, _)| i)
            .collect();
        if !diff.is_empty() {
            let first: Vec<String> = diff
                .iter()
                .take(5)
                .map(|&i| format!("({}, {})", i % size, i / size))
                .collect();
            out.push(format!(
                "cells: {} of {} differ (branch or thresholds), first at (x, y) {}",
                diff.len(),
                e.len(),
                first.join(", ")
            ));
        }
    }
    out
}

/// Compares checkpoint `cp` with the session's state; the divergence if it differs.
fn check(
    cp: &Checkpoint,
    hash: u64,
    summary: impl FnOnce() -> StateSummary,
    step: Option<String>,
    size: usize,
) -> Option<Divergence> {
    let got = format!("{hash:016x}");
    if got == cp.hash.to_lowercase() {
        return None;
    }
    Some(Divergence {
        after: cp.after,
        step,
        expected: cp.hash.clone(),
        got,
        differences: differences(cp, &summary(), size),
        detailed: cp.strain.is_some() || cp.cells.is_some(),
    })
}

/// Replays `sc` from scratch. Stops at the first diverging checkpoint. A step that cannot start
/// (for example a read-out mid-cycle) is an error naming the step.
pub fn replay(sc: &Scenario) -> Result<ReplayReport, ReplayError> {
    let mut s = Session::new(sc.setup()).map_err(ReplayError::Setup)?;
    let size = sc.params.size;
    let mut cps = sc.checkpoints.clone();
    cps.sort_by_key(|c| c.after);
    let mut rep = ReplayReport {
        steps: sc.actions.len(),
        steps_run: 0,
        checkpoints: cps.len(),
        matched: 0,
        initial: Initial::Unchecked,
        divergence: None,
        cycles: 0,
        final_hash: String::new(),
        cycle_state: String::new(),
        notes: Vec::new(),
        compare: None,
    };
    let mut next = 0;
    while next < cps.len() && cps[next].after == 0 {
        let d = check(
            &cps[next],
            s.initial_hash(),
            || s.initial_summary().clone(),
            None,
            size,
        );
        rep.initial = if d.is_some() {
            Initial::Diverged
        } else {
            Initial::Matched
        };
        if d.is_some() {
            rep.divergence = d;
            break;
        }
        rep.matched += 1;
        next += 1;
    }
    if rep.divergence.is_none() {
        for (i, d) in sc.actions.iter().enumerate() {
            s.apply(*d).map_err(|source| ReplayError::Step {
                step: i + 1,
                label: d.step.label(),
                source,
            })?;
            if let Some(e) = s.take_event() {
                rep.notes.push(format!("step {}: {}", i + 1, note(&e)));
            }
            rep.steps_run = i + 1;
            while next < cps.len() && cps[next].after == i + 1 {
                let div = check(
                    &cps[next],
                    s.state_hash(),
                    || s.summary(),
                    Some(d.step.label()),
                    size,
                );
                if div.is_some() {
                    rep.divergence = div;
                    break;
                }
                rep.matched += 1;
                next += 1;
            }
            if rep.divergence.is_some() {
                break;
            }
        }
    }
    rep.cycles = s.cycle();
    rep.final_hash = format!("{:016x}", s.state_hash());
    rep.cycle_state = s.cycle_state().to_string();
    if let Some(b) = &sc.compare {
        let r = replay(b).map_err(|e| ReplayError::Compare(Box::new(e)))?;
        rep.compare = Some(Box::new(r));
    }
    Ok(rep)
}

/// A step's event in the words of a replay's notes: terse, with the engine's numbers (ε to five
/// places, d_st to four).
pub fn note(e: &Event) -> String {
    match e {
        Event::Elastic => "no plastic event in a whole cycle: the response is elastic".into(),
        Event::Avalanche { size, strain } => {
            let slips = if *size == 1 { "slip" } else { "slips" };
            format!("avalanche of {size} {slips} at ε = {strain:.5}")
        }
        Event::LimitFound {
            transient,
            period,
            class,
        } => format!(
            "limit cycle ({}) of period {period} after {transient} transient {}",
            class.name(),
            if *transient == 1 { "cycle" } else { "cycles" }
        ),
        Event::NoLimit { cycles } => format!("no limit cycle within {cycles} cycles"),
        Event::ReadoutDone { best: Some((e, d)) } => {
            format!("read-out done: smallest d_st = {d:.4} at ε_R = {e:.4}")
        }
        Event::ReadoutDone { best: None } => "read-out done".into(),
        Event::ReadoutCancelled { done, of } => {
            format!("read-out sweep cancelled after {done} of {of} points")
        }
        Event::Cancelled {
            step,
            cycle,
            strain,
        } => format!(
            "{} cancelled at cycle {cycle}, ε = {strain:.5}",
            step.label()
        ),
        Event::Stopped { step, error } => format!("{} stopped: {error}", step.label()),
        Event::RewindStopped { step, error } => {
            format!("rewind stopped at {}: {error}", step.label())
        }
    }
}

/// What [`record_checkpoints`] returns: the checkpoints, and the notes of the steps.
pub type Recorded = (Vec<Checkpoint>, Vec<String>);

/// Writes full checkpoints into `sc` (and its compare glass): [`record_checkpoints`] for each;
/// the notes of the steps, glass B's marked as such.
pub fn record_all(sc: &mut Scenario) -> Result<Vec<String>, ReplayError> {
    let (cps, mut notes) = record_checkpoints(sc)?;
    sc.checkpoints = cps;
    if let Some(b) = &mut sc.compare {
        let (cps, more) = record_checkpoints(b).map_err(|e| ReplayError::Compare(Box::new(e)))?;
        b.checkpoints = cps;
        notes.extend(more.into_iter().map(|n| format!("glass B {n}")));
    }
    Ok(notes)
}

/// Runs `sc`'s steps and returns a full checkpoint (hash and everything a replay compares) for
/// the prepared glass and after every step, with the steps' notes: what `qmep replay --update`
/// writes.
pub fn record_checkpoints(sc: &Scenario) -> Result<Recorded, ReplayError> {
    let mut s = Session::new(sc.setup()).map_err(ReplayError::Setup)?;
    let mut cps = vec![Checkpoint::full(0, s.initial_hash(), s.initial_summary())];
    let mut notes = Vec::new();
    for (i, d) in sc.actions.iter().enumerate() {
        s.apply(*d).map_err(|source| ReplayError::Step {
            step: i + 1,
            label: d.step.label(),
            source,
        })?;
        if let Some(e) = s.take_event() {
            notes.push(format!("step {}: {}", i + 1, note(&e)));
        }
        cps.push(Checkpoint::full(i + 1, s.state_hash(), &s.summary()));
    }
    Ok((cps, notes))
}
