//! Headless replay: re-run a scenario's steps and compare every checkpoint hash.

use super::file::Scenario;
use super::session::Session;

/// What a replay found.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplayReport {
    /// Steps run.
    pub steps: usize,
    /// Checkpoints compared and equal.
    pub matched: usize,
    /// The first divergence: (step number, expected hash, got hash).
    pub divergence: Option<(usize, String, String)>,
    /// Final cycle count.
    pub cycles: u64,
    /// Final state hash.
    pub final_hash: String,
    /// Final limit-cycle state, as text.
    pub cycle_state: String,
    /// Messages the steps produced, in order.
    pub notes: Vec<String>,
}

/// Replays `sc` from scratch. Stops at the first diverging checkpoint. A step that cannot start
/// (for example a read-out mid-cycle) is an error naming the step.
pub fn replay(sc: &Scenario) -> Result<ReplayReport, String> {
    let mut s = Session::new(sc.setup()).map_err(|e| e.to_string())?;
    let mut rep = ReplayReport {
        steps: 0,
        matched: 0,
        divergence: None,
        cycles: 0,
        final_hash: String::new(),
        cycle_state: String::new(),
        notes: Vec::new(),
    };
    let mut cps = sc.checkpoints.clone();
    cps.sort_by_key(|c| c.after);
    let mut next = 0;
    for (i, d) in sc.actions.iter().enumerate() {
        s.apply(*d)
            .map_err(|e| format!("step {} ({}): {e}", i + 1, d.step.label()))?;
        if let Some(m) = s.take_message() {
            rep.notes.push(format!("step {}: {m}", i + 1));
        }
        rep.steps = i + 1;
        while next < cps.len() && cps[next].after == i + 1 {
            let got = format!("{:016x}", s.state_hash());
            if got != cps[next].hash.to_lowercase() {
                rep.divergence = Some((i + 1, cps[next].hash.clone(), got));
                break;
            }
            rep.matched += 1;
            next += 1;
        }
        if rep.divergence.is_some() {
            break;
        }
    }
    rep.cycles = s.cycle();
    rep.final_hash = format!("{:016x}", s.state_hash());
    rep.cycle_state = format!("{:?}", s.cycle_state());
    Ok(rep)
}
