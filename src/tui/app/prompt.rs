//! One-line prompts that work like a calculator: every typed character is kept, and Enter either
//! takes a number Rust's parser accepts (`4e-2`, `-0.03`, `.05`) or says, in the prompt, why not.

use super::super::action::SampleChange;
use crate::model::{ModelSpec, Overrides, PrepChoice, Preset, Words};
use crate::session::Step;

/// The largest lattice side the explorer prepares (the engine takes up to 1024; beyond 256 a
/// single avalanche can outlast a frame many times over).
pub(super) const MAX_SIZE: u64 = 256;

/// What a prompt asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PromptKind {
    /// A cycle number.
    Jump,
    /// ε_T.
    Amplitude,
    /// "max points".
    Readout,
    /// The training budget, in cycles.
    Budget,
    /// A landscape seed.
    Seed,
    /// A lattice side N.
    Size,
    /// A preparation of the glass.
    Preparation,
    /// The strain rate of play by cycles.
    PlayRate,
    /// What to find in the history (see [`super::Query`]).
    Search,
}

impl PromptKind {
    /// The prompt's title.
    pub fn title(self) -> &'static str {
        match self {
            PromptKind::Jump => "jump to the end of cycle",
            PromptKind::Amplitude => "training amplitude ε_T",
            PromptKind::Readout => "read-out: largest ε_R and number of points",
            PromptKind::Budget => "training budget of t (cycles)",
            PromptKind::Seed => "new sample: landscape seed",
            PromptKind::Size => "new sample: lattice side N (N×N cells)",
            PromptKind::Preparation => "new sample: preparation of the glass",
            PromptKind::PlayRate => "play cycles at strain rate ε̇ (strain/s)",
            PromptKind::Search => "search the log",
        }
    }

    /// What to type, shown under an empty prompt.
    pub fn example(self) -> &'static str {
        match self {
            PromptKind::Jump => "a cycle number, e.g. 120",
            PromptKind::Amplitude => "a strain ≥ 0, e.g. 0.04 or 4e-2",
            PromptKind::Readout => "ε_R and points, e.g. 0.08 16 (points may be left out)",
            PromptKind::Budget => "a whole number of cycles, 1 to 1000000",
            PromptKind::Seed => "a whole number ≥ 0, e.g. 8",
            PromptKind::Size => "a whole number from 4 to 256, e.g. 32",
            PromptKind::Preparation => "fresh, pa (poorly aged), aged:SWEEPS or aged:SWEEPS:RELAX",
            PromptKind::PlayRate => {
                "0.0001 to 100, e.g. 0.12 (a cycle of ε_T 0.03 a second); 0: avalanches"
            }
            PromptKind::Search => {
                "largest avalanche, most slips, limit, or words of a log row: cycle 3, size 12, #5"
            }
        }
    }
}

/// Why the explorer refuses an input: a prompt's text, or a command it cannot start now.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InputError {
    /// Enter on an empty prompt.
    #[error("type a number first")]
    Empty,
    /// inf, NaN.
    #[error("\"{0}\" is not a finite number")]
    NotFinite(String),
    /// Not a number at all.
    #[error("\"{0}\" is not a number (numbers look like 0.04, 4e-2, .05, -1)")]
    NotANumber(String),
    /// A fraction where a count is asked for.
    #[error("{what} is a whole number, not {value}")]
    NotWhole {
        /// What is asked for.
        what: &'static str,
        /// The number typed.
        value: f64,
    },
    /// A number outside the range.
    #[error("{what} goes from {lo} to {hi}, not {value}")]
    Range {
        /// What is asked for.
        what: &'static str,
        /// Smallest allowed.
        lo: u64,
        /// Largest allowed.
        hi: u64,
        /// The number typed.
        value: f64,
    },
    /// A negative training amplitude.
    #[error("ε_T is an amplitude, so ≥ 0, not {0} (p flips the cycle's direction)")]
    NegativeAmplitude(f64),
    /// A read-out range that is not > 0.
    #[error("the largest ε_R must be > 0, not {0}")]
    ReadoutMax(f64),
    /// More than two numbers in the read-out prompt.
    #[error("\"{0}\": type two numbers at most, ε_R and points")]
    Extra(String),
    /// Enter on an empty preparation prompt.
    #[error("type a preparation first (e.g. pa or aged:1.5:0.5)")]
    NoPreparation,
    /// Not a preparation in the model's words.
    #[error("\"{text}\" is not a preparation: {problem}")]
    NotAPreparation {
        /// As typed.
        text: String,
        /// What is wrong: the field that is not a number, or the forms there are.
        problem: String,
    },
    /// A setting of the sample the model refuses.
    #[error(transparent)]
    Model(#[from] crate::model::ModelError),
    /// The session refuses the command.
    #[error(transparent)]
    Session(#[from] crate::session::SessionError),
    /// A strain rate of play outside the bounds.
    #[error("{0}")]
    StrainRate(String),
    /// A step runs.
    #[error("a step is running: esc stops it first")]
    Busy,
    /// A rewind or rebuild runs.
    #[error("rewinding (esc stops it)")]
    Rewinding,
    /// No prompt is open.
    #[error("no prompt")]
    NoPrompt,
    /// Enter on an empty search.
    #[error("type what to find: largest avalanche, most slips, limit, or words of a log row")]
    NoQuery,
    /// A search that finds nothing, and why.
    #[error("{0}")]
    NoMatch(String),
}

/// Longest prompt text; a longer entry is refused with a message, never cut silently.
pub const MAX_PROMPT: usize = 40;

/// A one-line text prompt.
#[derive(Debug, Clone, PartialEq)]
pub struct Prompt {
    /// What it is for.
    pub kind: PromptKind,
    /// Typed so far.
    pub text: String,
    /// Why the last Enter was refused (shown until the text changes).
    pub error: Option<String>,
}

/// What a prompt's text asks the explorer to do.
#[derive(Debug, Clone, PartialEq)]
pub enum Request {
    /// Go to the end of this cycle.
    Jump(u64),
    /// A simulation command.
    Sim(Step),
    /// A new sample.
    Sample(SampleChange),
    /// Play by whole cycles at this strain rate (None: by avalanches).
    PlayRate(Option<f64>),
    /// Go to the first match of a search of the history.
    Search(super::Query),
}

/// Parses a number as Rust does, with a message for anything else.
pub(super) fn number(t: &str) -> Result<f64, InputError> {
    let t = t.trim();
    if t.is_empty() {
        return Err(InputError::Empty);
    }
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(InputError::NotFinite(t.to_string())),
        Err(_) => Err(InputError::NotANumber(t.to_string())),
    }
}

/// A whole number in `lo..=hi`, written any way Rust parses a number (`1e3` is 1000).
pub(super) fn whole(t: &str, what: &'static str, lo: u64, hi: u64) -> Result<u64, InputError> {
    let v = number(t)?;
    if v.fract() != 0.0 {
        return Err(InputError::NotWhole { what, value: v });
    }
    if v < lo as f64 || v > hi as f64 {
        return Err(InputError::Range {
            what,
            lo,
            hi,
            value: v,
        });
    }
    Ok(v as u64)
}

/// Turns a prompt's text into a request, or says what is wrong with it. `points` is the current
/// number of read-out points (kept when only ε_R is typed).
pub(super) fn parse(
    kind: PromptKind,
    text: &str,
    points: u32,
    preset: Preset,
) -> Result<Request, InputError> {
    match kind {
        PromptKind::Jump => whole(text, "a cycle number", 0, u64::MAX >> 11).map(Request::Jump),
        PromptKind::Amplitude => {
            let v = number(text)?;
            if v < 0.0 {
                return Err(InputError::NegativeAmplitude(v));
            }
            Ok(Request::Sim(Step::SetAmplitude(v)))
        }
        PromptKind::Readout => {
            let mut it = text.split_whitespace();
            let max = number(it.next().unwrap_or(""))?;
            if max <= 0.0 {
                return Err(InputError::ReadoutMax(max));
            }
            let points = match it.next() {
                Some(p) => whole(p, "the number of points", 1, 1000)? as u32,
                None => points,
            };
            if let Some(extra) = it.next() {
                return Err(InputError::Extra(extra.to_string()));
            }
            Ok(Request::Sim(Step::SetReadout { max, points }))
        }
        PromptKind::Budget => whole(text, "the budget", 1, 1_000_000)
            .map(|n| Request::Sim(Step::SetMaxCycles(n as u32))),
        PromptKind::Seed => {
            // Every u64 is a seed; written as a decimal integer, or any way Rust parses a whole
            // number up to 2^53 (1e3).
            let seed = match text.trim().parse::<u64>() {
                Ok(s) => s,
                Err(_) => whole(text, "a seed", 0, 1 << 53)?,
            };
            Ok(Request::Sample(SampleChange::Seed(seed)))
        }
        PromptKind::Size => whole(text, "the lattice side N", 4, MAX_SIZE)
            .map(|n| Request::Sample(SampleChange::Size(n as usize))),
        PromptKind::Preparation => {
            let t = text.trim();
            if t.is_empty() {
                return Err(InputError::NoPreparation);
            }
            let choice: PrepChoice =
                t.parse()
                    .map_err(|e: crate::model::WordError| InputError::NotAPreparation {
                        text: t.to_string(),
                        problem: if e.words.is_empty() {
                            e.problem
                        } else {
                            let forms: Vec<&str> =
                                PrepChoice::CHOICES.iter().map(|c| c.word).collect();
                            forms.join(", ")
                        },
                    })?;
            // `pa` is the glass of the preset in force: [defaults] preset of the settings.
            let overrides = Overrides {
                preparation: Some(choice),
                ..Overrides::default()
            };
            let p = ModelSpec::resolve(preset, &overrides)?.preparation;
            Ok(Request::Sample(SampleChange::Preparation(p)))
        }
        PromptKind::PlayRate => match number(text)? {
            0.0 => Ok(Request::PlayRate(None)),
            r => super::play::check_strain_rate(r)
                .map(|()| Request::PlayRate(Some(r)))
                .map_err(|e| InputError::StrainRate(e + "; 0 plays avalanches")),
        },
        PromptKind::Search => super::Query::parse(text).map(Request::Search),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Preparation;

    #[test]
    fn numbers_as_rust_parses_them() {
        let amp = |t| parse(PromptKind::Amplitude, t, 16, Preset::default());
        assert_eq!(amp("4e-2"), Ok(Request::Sim(Step::SetAmplitude(0.04))));
        assert_eq!(amp(".05"), Ok(Request::Sim(Step::SetAmplitude(0.05))));
        assert_eq!(amp(" 0.03 "), Ok(Request::Sim(Step::SetAmplitude(0.03))));
        assert!(amp("-0.03").unwrap_err().to_string().contains("≥ 0"));
        assert!(
            amp("4e-2x")
                .unwrap_err()
                .to_string()
                .contains("not a number")
        );
        assert!(amp("inf").unwrap_err().to_string().contains("finite"));
        assert!(amp("").unwrap_err().to_string().contains("type a number"));
        assert_eq!(
            parse(PromptKind::Jump, "1e3", 16, Preset::default()),
            Ok(Request::Jump(1000))
        );
        assert!(
            parse(PromptKind::Jump, "-1", 16, Preset::default())
                .unwrap_err()
                .to_string()
                .contains("from 0")
        );
        assert!(
            parse(PromptKind::Jump, "2.5", 16, Preset::default())
                .unwrap_err()
                .to_string()
                .contains("whole")
        );
        assert_eq!(
            parse(PromptKind::Readout, "0.06", 16, Preset::default()),
            Ok(Request::Sim(Step::SetReadout {
                max: 0.06,
                points: 16
            }))
        );
        assert_eq!(
            parse(PromptKind::Readout, "6e-2 5", 16, Preset::default()),
            Ok(Request::Sim(Step::SetReadout {
                max: 0.06,
                points: 5
            }))
        );
        assert!(
            parse(PromptKind::Readout, "0.06 5 7", 16, Preset::default())
                .unwrap_err()
                .to_string()
                .contains("two numbers")
        );
        assert_eq!(
            parse(PromptKind::Budget, "2000", 16, Preset::default()),
            Ok(Request::Sim(Step::SetMaxCycles(2000)))
        );
        assert!(parse(PromptKind::Budget, "0", 16, Preset::default()).is_err());
    }

    #[test]
    fn the_play_rate_takes_a_strain_rate_or_0() {
        let p = |t| parse(PromptKind::PlayRate, t, 16, Preset::default());
        assert_eq!(p("0.12"), Ok(Request::PlayRate(Some(0.12))));
        assert_eq!(p("1e-4"), Ok(Request::PlayRate(Some(1e-4))));
        assert_eq!(p("0"), Ok(Request::PlayRate(None)));
        for t in ["1e9", "-0.1", "1e-7"] {
            let e = p(t).unwrap_err().to_string();
            assert!(e.contains("from 0.0001 to 100 a second"), "{t}: {e}");
        }
        assert!(p("fast").unwrap_err().to_string().contains("not a number"));
    }

    #[test]
    fn sample_prompts_refuse_what_is_not_a_sample() {
        let p = |k, t| parse(k, t, 16, Preset::default());
        assert_eq!(
            p(PromptKind::Seed, "18446744073709551615"),
            Ok(Request::Sample(SampleChange::Seed(u64::MAX)))
        );
        assert_eq!(
            p(PromptKind::Seed, "1e3"),
            Ok(Request::Sample(SampleChange::Seed(1000)))
        );
        assert!(
            p(PromptKind::Seed, "-1")
                .unwrap_err()
                .to_string()
                .contains("from 0")
        );
        assert!(
            p(PromptKind::Seed, "x")
                .unwrap_err()
                .to_string()
                .contains("not a number")
        );
        assert_eq!(
            p(PromptKind::Size, "32"),
            Ok(Request::Sample(SampleChange::Size(32)))
        );
        assert!(
            p(PromptKind::Size, "3")
                .unwrap_err()
                .to_string()
                .contains("from 4 to 256")
        );
        assert!(
            p(PromptKind::Size, "1024")
                .unwrap_err()
                .to_string()
                .contains("from 4 to 256")
        );
        assert!(
            p(PromptKind::Size, "31.5")
                .unwrap_err()
                .to_string()
                .contains("whole")
        );
        assert_eq!(
            p(PromptKind::Preparation, " fresh "),
            Ok(Request::Sample(SampleChange::Preparation(
                Preparation::Fresh
            )))
        );
        // pa is the default preset's preparation.
        assert_eq!(
            p(PromptKind::Preparation, "pa"),
            Ok(Request::Sample(SampleChange::Preparation(
                crate::model::Preset::default().preparation()
            )))
        );
        // With the physical preset in the settings, pa is its glass (1.2 sweeps), not the
        // paper preset's: the prompt reads pa as the command line and the settings do.
        assert_eq!(
            parse(PromptKind::Preparation, "pa", 16, Preset::Physical),
            Ok(Request::Sample(SampleChange::Preparation(
                Preparation::POORLY_AGED
            )))
        );
        assert!(
            p(PromptKind::Preparation, "aged:x")
                .unwrap_err()
                .to_string()
                .contains("the number of sweeps `x` must be a number"),
        );
        assert!(matches!(
            p(PromptKind::Preparation, "aged:1.5:0.5"),
            Ok(Request::Sample(SampleChange::Preparation(
                Preparation::Aged { .. }
            )))
        ));
        assert!(
            p(PromptKind::Preparation, "aged:1.5:2")
                .unwrap_err()
                .to_string()
                .contains('2')
        );
        assert!(
            p(PromptKind::Preparation, "old")
                .unwrap_err()
                .to_string()
                .contains("not a preparation")
        );
        assert!(
            p(PromptKind::Preparation, "")
                .unwrap_err()
                .to_string()
                .contains("type")
        );
    }
}
