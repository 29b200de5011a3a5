//! Play: continuous stepping (or a tour played to its next pause) at a pace, and the pace of
//! read-out points. A component: it owns the play state and the pace keys.

use std::time::{Duration, Instant};

use super::Effect;

/// Play speeds: avalanches (and read-out points) per second (0 = as fast as possible).
pub const SPEEDS: [u32; 8] = [1, 2, 5, 10, 20, 50, 100, 0];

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
}

impl Default for Play {
    fn default() -> Play {
        Play {
            playing: false,
            speed: 3,
            next_play: None,
            next_point: None,
            pace_readouts: true,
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

    /// The play speed as text.
    pub fn label(&self) -> String {
        match self.rate() {
            0 => "max".into(),
            s => format!("{s}/s"),
        }
    }

    /// Starts or stops play; whether it plays now.
    pub(super) fn toggle(&mut self) -> bool {
        self.playing = !self.playing;
        self.next_play = None;
        self.playing
    }

    /// Stops play (and the wait for a paced read-out point).
    pub(super) fn stop(&mut self) {
        self.playing = false;
    }

    /// Forgets when the next read-out point is due.
    pub(super) fn clear_point(&mut self) {
        self.next_point = None;
    }

    /// `>` and `<`.
    pub(super) fn faster(&mut self, d: i32) -> Option<Effect> {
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
