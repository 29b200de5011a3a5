//! Play: continuous stepping (or a tour played to its next pause) at a pace, and the pace of
//! read-out points. A component: it owns the play state and the pace keys.
//!
//! Play goes by avalanches (so many a second) or by whole cycles at a strain rate ε̇ (strain
//! units a second of wall time, along the cycle's path: 4 ε_T a cycle). By cycles, play runs
//! `Cycles(k)` commands of about a second each and works them a tick at a time while the
//! strain is behind a clock, so a cycle is drawn as it goes (every slip and quarter turn,
//! the engine's events) and the log grows by one command a second, not one a cycle.

use std::time::{Duration, Instant};

use super::Effect;
use super::prompt::InputError;
use crate::session::{Budget, Session, Step};

/// Play speeds: avalanches (and read-out points) per second (0 = as fast as possible).
pub const SPEEDS: [u32; 8] = [1, 2, 5, 10, 20, 50, 100, 0];

/// The strain rates play by cycles takes, strain a second: from 10⁻⁴ (a cycle of ε_T = 0.03
/// in 20 minutes) to 100 (833 cycles a second at ε_T = 0.03, beyond what the engine does on
/// any lattice the explorer prepares: play then goes as fast as it can and says so).
pub const STRAIN_RATES: (f64, f64) = (1e-4, 100.0);

/// Most cycles one played command runs.
const MAX_CHUNK: f64 = 10_000.0;

/// How far the strain may fall behind the clock, in seconds of play, before the clock waits
/// for it (an engine slower than the rate plays as fast as it can, without bursts after).
const LAG: f64 = 0.5;

/// Where a session stands along its cycles, in strain: 4 ε_T a cycle, the quarters in turn
/// (0 → ±ε_T → 0 → ∓ε_T → 0), so that it grows at the strain rate while play keeps pace.
pub fn path(s: &Session) -> f64 {
    let a = s.protocol().amplitude;
    let e = s.lattice().strain() * s.protocol().phase as f64;
    let q = s.quarter() as f64;
    let within = match s.quarter() {
        0 => e,
        1 | 2 => 2.0 * a - e,
        _ => 4.0 * a + e,
    };
    s.cycle() as f64 * 4.0 * a + within.clamp(q * a, (q + 1.0) * a)
}

/// Three significant digits, no exponent for the rates play takes ("0.0833", "12.5", "833").
fn short(v: f64) -> String {
    let d = (2 - v.abs().log10().floor() as i32).clamp(0, 6) as usize;
    format!("{v:.d$}")
}

/// The clock of play by cycles: where the strain should be, as time goes.
#[derive(Debug, Clone, Copy)]
struct Clock {
    /// Since when, from which path.
    t0: Instant,
    p0: f64,
    /// The amplitude it counts in (another one restarts it).
    amp: f64,
    /// Where play started, for the rate it achieves.
    start: (Instant, f64),
}

/// The play state.
#[derive(Debug)]
pub struct Play {
    playing: bool,
    speed: usize,
    next_play: Option<Instant>,
    /// When a paced read-out may start its next point.
    next_point: Option<Instant>,
    /// Read-outs advance at the play speed (off: as fast as the slices allow).
    pace_readouts: bool,
    /// Play by whole cycles at this strain rate (None: by avalanches).
    strain_rate: Option<f64>,
    /// The clock of play by cycles while it plays.
    clock: Option<Clock>,
    /// The strain rate play by cycles achieved since it started, once it is measurable.
    achieved: Option<f64>,
}

impl Default for Play {
    fn default() -> Play {
        Play {
            playing: false,
            speed: 3,
            next_play: None,
            next_point: None,
            pace_readouts: true,
            strain_rate: None,
            clock: None,
            achieved: None,
        }
    }
}

impl Play {
    /// Whether play is on.
    pub fn playing(&self) -> bool {
        self.playing
    }

    /// Index into [`SPEEDS`].
    pub fn speed(&self) -> usize {
        self.speed
    }

    /// Steps (or read-out points) per second, 0 for as fast as possible.
    pub fn rate(&self) -> u32 {
        SPEEDS[self.speed]
    }

    /// Whether read-outs go at the play pace.
    pub fn paces_readouts(&self) -> bool {
        self.pace_readouts
    }

    /// The play speed as text (of avalanches; [`Play::label_at`] says the rate of cycles).
    pub fn label(&self) -> String {
        match self.rate() {
            0 => "max".into(),
            s => format!("{s}/s"),
        }
    }

    /// The strain rate of play by cycles, if play goes by cycles.
    pub fn strain_rate(&self) -> Option<f64> {
        self.strain_rate
    }

    /// The strain rate play by cycles achieved since it started (once a second has gone by):
    /// below the set rate when the engine is slower.
    pub fn achieved(&self) -> Option<f64> {
        self.achieved
    }

    /// The pace as text at training amplitude `amp`: "10/s" by avalanches, "ε̇ 0.1/s, 0.833
    /// cycles/s" by cycles (and what it achieves when that is less).
    pub fn label_at(&self, amp: f64) -> String {
        let Some(r) = self.strain_rate else {
            return self.label();
        };
        let cycles = |r: f64| {
            if amp > 0.0 {
                format!("{} cycles/s", short(r / (4.0 * amp)))
            } else {
                "no cycles at ε_T 0".into()
            }
        };
        let mut t = format!("ε̇ {}/s, {}", short(r), cycles(r));
        if let Some(a) = self.achieved.filter(|&a| self.playing && a < 0.9 * r) {
            t.push_str(&format!(
                " (does {})",
                short(a / (4.0 * amp.max(f64::MIN_POSITIVE)))
            ));
        }
        t
    }

    /// Starts or stops play; whether it plays now.
    pub(super) fn toggle(&mut self) -> bool {
        self.playing = !self.playing;
        self.next_play = None;
        self.clock = None;
        self.achieved = None;
        self.playing
    }

    /// Stops play (and the wait for a paced read-out point).
    pub(super) fn stop(&mut self) {
        self.playing = false;
        self.clock = None;
        self.achieved = None;
    }

    /// Play by whole cycles at strain rate `r` (strain a second), or by avalanches again
    /// (`None`); a rate outside [`STRAIN_RATES`] is refused with the reason.
    pub(super) fn set_strain_rate(&mut self, r: Option<f64>) -> Result<(), String> {
        if let Some(r) = r {
            check_strain_rate(r)?;
        }
        self.strain_rate = r;
        self.clock = None;
        self.achieved = None;
        Ok(())
    }

    /// Cycles of one played command at amplitude `amp`: about a second of play, 1 to 10⁴.
    pub(super) fn chunk(&self, amp: f64) -> u32 {
        let r = self.strain_rate.unwrap_or(STRAIN_RATES.0);
        (r / (4.0 * amp)).ceil().clamp(1.0, MAX_CHUNK) as u32
    }

    /// Where play by cycles wants the strain path at `now`, the session standing at `path`
    /// with amplitude `amp`: the clock starts (again) when play starts, when ε_T changed and
    /// when the strain fell more than [`LAG`] behind. Books the rate achieved.
    pub(super) fn target(&mut self, now: Instant, path: f64, amp: f64) -> f64 {
        let r = self.strain_rate.unwrap_or(STRAIN_RATES.0);
        let at = |c: &Clock| c.p0 + r * now.saturating_duration_since(c.t0).as_secs_f64();
        match self.clock {
            Some(c) if c.amp == amp && at(&c) - path <= r * LAG => {
                let (t, p) = c.start;
                let secs = now.saturating_duration_since(t).as_secs_f64();
                if secs >= 1.0 {
                    self.achieved = Some((path - p) / secs);
                }
                at(&c)
            }
            old => {
                let start = old
                    .filter(|c| c.amp == amp)
                    .map_or((now, path), |c| c.start);
                self.clock = Some(Clock {
                    t0: now,
                    p0: path,
                    amp,
                    start,
                });
                path
            }
        }
    }

    /// How long until the clock of play by cycles reaches `path` (zero when it has).
    pub(super) fn until(&self, now: Instant, path: f64) -> Duration {
        match (self.clock, self.strain_rate) {
            (Some(c), Some(r)) => {
                let due = c.t0 + Duration::from_secs_f64(((path - c.p0) / r).clamp(0.0, 3600.0));
                due.saturating_duration_since(now)
            }
            _ => Duration::ZERO,
        }
    }

    /// Forgets when the next read-out point is due.
    pub(super) fn clear_point(&mut self) {
        self.next_point = None;
    }

    /// `>` and `<`: by cycles, the strain rate ×2 or ÷2 (within [`STRAIN_RATES`]).
    pub(super) fn faster(&mut self, d: i32, amp: f64) -> Option<Effect> {
        if let Some(r) = self.strain_rate {
            let r = (r * 2f64.powi(d)).clamp(STRAIN_RATES.0, STRAIN_RATES.1);
            self.strain_rate = Some(r);
            self.clock = None;
            return Some(Effect::Say(format!(
                "play by cycles at {}",
                self.label_at(amp)
            )));
        }
        self.speed = (self.speed as i32 + d).clamp(0, SPEEDS.len() as i32 - 1) as usize;
        Some(Effect::Say(format!(
            "pace {}: avalanches played, read-out points",
            self.label()
        )))
    }

    /// Whether the next played step is due at `now`; if so, the one after is scheduled.
    pub(super) fn due(&mut self, now: Instant) -> bool {
        if let Some(t) = self.next_play
            && now < t
        {
            return false;
        }
        self.next_play = Some(now + self.gap());
        true
    }

    fn gap(&self) -> Duration {
        match self.rate() {
            0 => Duration::ZERO,
            s => Duration::from_secs_f64(1.0 / s as f64),
        }
    }

    /// The next played step waits at least until `t` (a caption is being read).
    pub(super) fn hold(&mut self, t: Instant) {
        self.next_play = Some(self.next_play.map_or(t, |n| n.max(t)));
    }

    /// Whether a paced read-out may work on its next point at `now`.
    pub(super) fn point_due(&self, now: Instant) -> bool {
        self.next_point.is_none_or(|t| now >= t)
    }

    /// A paced read-out finished a point at `now`: the next waits one gap.
    pub(super) fn point_done(&mut self, now: Instant) {
        self.next_point = Some(now + self.gap());
    }

    /// When the next paced read-out point is due, if one waits.
    pub(super) fn next_point(&self) -> Option<Instant> {
        self.next_point
    }

    /// When the next played step is due.
    pub(super) fn next_play(&self) -> Option<Instant> {
        self.next_play
    }

    /// Read-outs at full speed (for [`super::App::settle`]); returns the old setting.
    pub(super) fn set_pace_readouts(&mut self, on: bool) -> bool {
        std::mem::replace(&mut self.pace_readouts, on)
    }
}

impl super::App {
    /// Whether play goes by cycles now: set so, and not playing a tour (a tour plays its own
    /// steps).
    pub(super) fn by_cycles(&self) -> bool {
        self.play.strain_rate.is_some() && !self.on_tour()
    }

    /// Whether the running step is play by cycles' (paced by its clock).
    pub fn plays_cycles(&self) -> bool {
        self.play.playing
            && self.by_cycles()
            && self.jobs.rewinding.is_none()
            && matches!(self.session.current(), Some(Step::Cycles(_)))
    }

    /// `y`'s request: play by cycles at `r` (or by avalanches again), and play.
    pub(super) fn set_play_rate(&mut self, r: Option<f64>) -> Result<(), InputError> {
        self.play
            .set_strain_rate(r)
            .map_err(InputError::StrainRate)?;
        let amp = self.session.protocol().amplitude;
        let space = self.keymap.key_of("play");
        self.status = match r {
            None => format!("{space} plays avalanches again, at {}", self.play.label()),
            Some(_) if self.on_tour() => format!(
                "{space} plays cycles at {} off the tour (on it, the tour's steps)",
                self.play.label_at(amp)
            ),
            Some(_) => {
                if !self.play.playing {
                    self.play.toggle();
                }
                format!(
                    "playing cycles at {} ({space} pauses, {} sets the rate)",
                    self.play.label_at(amp),
                    self.keymap.key_of("play-rate")
                )
            }
        };
        Ok(())
    }

    /// Starts the next command of play by cycles when its clock has caught up: about a
    /// second's worth of whole cycles. Stops play, saying why, when it cannot.
    pub(super) fn play_cycles(&mut self, now: Instant) {
        let amp = self.session.protocol().amplitude;
        if amp <= 0.0 {
            self.play.stop();
            self.status = format!(
                "ε_T is 0: a cycle has no strain to pace; {} sets ε_T",
                self.keymap.key_of("amplitude")
            );
            return;
        }
        // One message while it plays (not each command's "100 cycles done").
        self.status = format!(
            "playing cycles: {} sets the rate, {} {} halve and double it",
            self.keymap.key_of("play-rate"),
            self.keymap.key_of("slower"),
            self.keymap.key_of("faster")
        );
        let at = path(&self.session);
        if self.play.target(now, at, amp) < at {
            return;
        }
        let step = Step::Cycles(self.play.chunk(amp));
        if let Some(why) = self.absurd(Step::Cycles(1)) {
            self.play.stop();
            self.status = format!("play by cycles stops: {why}");
            return;
        }
        let said = std::mem::take(&mut self.status);
        match self.start_own(step) {
            Ok(()) => self.status = said,
            Err(e) => {
                self.play.stop();
                self.status = e.to_string();
            }
        }
    }

    /// Works on play by cycles' command within `budget`, a tick at a time while the strain is
    /// behind the clock (a slice never draws the strain ahead of it by more than one event);
    /// true when the command is done.
    pub(super) fn paced_cycles(&mut self, budget: Duration, now: Instant) -> bool {
        let start = Instant::now();
        let amp = self.session.protocol().amplitude;
        let target = self.play.target(now, path(&self.session), amp);
        loop {
            if path(&self.session) >= target {
                return false;
            }
            if self.session.work(Budget::Ticks(1)) {
                return true;
            }
            if start.elapsed() >= budget {
                return false;
            }
        }
    }

    /// How long the loop may sleep while play by cycles is ahead of its clock.
    pub(super) fn cycles_wait(&self, now: Instant) -> Option<Duration> {
        let waiting = self.plays_cycles() || (self.play.playing && !self.session.busy());
        (waiting && self.by_cycles() && !self.compare.parked_busy())
            .then(|| self.play.until(now, path(&self.session)))
    }
}

/// Refuses a strain rate outside [`STRAIN_RATES`], saying what it would mean.
pub fn check_strain_rate(r: f64) -> Result<(), String> {
    let (lo, hi) = STRAIN_RATES;
    if r.is_finite() && (lo..=hi).contains(&r) {
        return Ok(());
    }
    let what = if r.is_finite() && r > hi {
        "faster than any lattice runs"
    } else if r.is_finite() && r > 0.0 {
        "slower than a cycle an hour"
    } else {
        "not a rate"
    };
    Err(format!(
        "the strain rate of play goes from {lo} to {hi} a second (0.1: a cycle of ε_T 0.03 in \
         1.2 s), not {r} ({what})"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rates_in_words() {
        assert_eq!(short(0.08333), "0.0833");
        assert_eq!(short(12.5), "12.5");
        assert_eq!(short(833.3), "833");
        assert_eq!(short(0.1), "0.100");
        let mut p = Play::default();
        assert_eq!(p.label_at(0.03), "10/s");
        p.set_strain_rate(Some(0.12)).unwrap();
        assert_eq!(p.label_at(0.03), "ε̇ 0.120/s, 1.00 cycles/s");
        assert_eq!(p.label_at(0.0), "ε̇ 0.120/s, no cycles at ε_T 0");
    }

    #[test]
    fn absurd_rates_are_refused_with_the_reason() {
        let mut p = Play::default();
        for (r, why) in [
            (0.0, "not a rate"),
            (-1.0, "not a rate"),
            (f64::NAN, "not a rate"),
            (1e-5, "slower than a cycle an hour"),
            (1e3, "faster than any lattice runs"),
        ] {
            let e = p.set_strain_rate(Some(r)).unwrap_err();
            assert!(
                e.contains(why) && e.contains("from 0.0001 to 100"),
                "{r}: {e}"
            );
        }
        assert_eq!(p.strain_rate(), None);
        p.set_strain_rate(Some(1e-4)).unwrap();
        p.set_strain_rate(Some(100.0)).unwrap();
        assert_eq!(p.strain_rate(), Some(100.0));
    }

    #[test]
    fn chunks_are_about_a_second_of_cycles() {
        let mut p = Play::default();
        p.set_strain_rate(Some(0.12)).unwrap();
        assert_eq!(p.chunk(0.03), 1);
        p.set_strain_rate(Some(100.0)).unwrap();
        assert_eq!(p.chunk(0.03), 834);
        assert_eq!(p.chunk(1e-6), 10_000);
        p.set_strain_rate(Some(1e-4)).unwrap();
        assert_eq!(p.chunk(0.03), 1);
    }

    #[test]
    fn the_clock_keeps_the_rate_and_waits_for_a_slow_engine() {
        let mut p = Play::default();
        p.set_strain_rate(Some(0.1)).unwrap();
        assert!(p.toggle());
        let t = Instant::now();
        let s = |x: f64| t + Duration::from_secs_f64(x);
        // Starts where the session is; 0.1 strain a second after.
        assert_eq!(p.target(t, 1.0, 0.03), 1.0);
        assert!((p.target(s(0.3), 1.0, 0.03) - 1.03).abs() < 1e-9);
        // The session at 1.05: due at 0.5 s.
        assert!((p.until(s(0.3), 1.05).as_secs_f64() - 0.2).abs() < 1e-6);
        assert_eq!(p.until(s(0.6), 1.05), Duration::ZERO);
        // After a second the achieved rate is booked (here 0.06: a slow engine).
        assert!((p.target(s(1.0), 1.06, 0.03) - 1.1).abs() < 1e-9);
        assert!((p.achieved().unwrap() - 0.06).abs() < 1e-9);
        assert!(
            p.label_at(0.03).contains("(does 0.500)"),
            "{}",
            p.label_at(0.03)
        );
        // More than half a second behind: the clock starts again from the session.
        assert_eq!(p.target(s(2.0), 1.065, 0.03), 1.065);
        // Another amplitude starts it again too; pausing forgets it.
        assert_eq!(p.target(s(2.1), 1.07, 0.04), 1.07);
        assert!(!p.toggle());
        assert_eq!(p.achieved(), None);
    }
}
