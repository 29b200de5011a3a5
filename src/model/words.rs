//! The words of the model's choices: one vocabulary for every way of naming a model. The
//! command line (`--rule hybrid`), the settings file (`preset = "physical"`), the explorer's
//! prompts and the calibration variants (`strength=1.65`) read them with each type's `FromStr`
//! and write them back with its `Display`; scenario and state files use the same words as serde
//! names (`rule: hybrid`, `discretization: sin`). [`Words::CHOICES`] lists them, with what each
//! means, for help texts.

use std::fmt;

/// One value of a model choice as a help text lists it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Choice {
    /// The word; for values written as numbers or with fields, the form in capitals (`A`,
    /// `aged:SWEEPS[:RELAX]`).
    pub word: &'static str,
    /// What it means, in a few words.
    pub means: &'static str,
}

/// Text that names no value of a model choice.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct WordError {
    /// The text given, trimmed.
    pub given: String,
    /// What is wrong with it, worded for the reader: "expected cont or sin", or which field of
    /// a form is not a number.
    pub problem: String,
    /// The choice's words, to suggest the nearest one when `given` is a misspelt word (empty
    /// when it is a form with a bad field, where a suggestion would not help).
    pub words: &'static [&'static str],
}

impl fmt::Display for WordError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.problem)
    }
}

impl std::error::Error for WordError {}

impl WordError {
    /// `given` is none of `words`: "expected {expected}".
    pub fn unknown(given: &str, expected: &str, words: &'static [&'static str]) -> WordError {
        WordError {
            given: given.trim().to_string(),
            problem: format!("expected {expected}"),
            words,
        }
    }
}

/// A model choice whose values are named by words.
pub trait Words: std::str::FromStr<Err = WordError> + fmt::Display {
    /// Its values, as help texts list them.
    const CHOICES: &'static [Choice];
}

/// Reads a plain word from `words` (each paired with its value), or says what was expected.
pub(crate) fn word_of<T: Copy>(
    s: &str,
    table: &[(&str, T)],
    expected: &str,
    words: &'static [&'static str],
) -> Result<T, WordError> {
    let t = s.trim();
    table
        .iter()
        .find(|(w, _)| *w == t)
        .map(|(_, v)| *v)
        .ok_or_else(|| WordError::unknown(t, expected, words))
}

#[cfg(test)]
mod tests {
    use super::super::{AvalancheRule, Bulk, Discretization, Preparation, Preset, Strength};
    use super::*;

    /// The serde name of a value (JSON, as state files write it), without its quotes.
    fn serde_word<T: serde::Serialize>(v: &T) -> String {
        serde_json::to_string(v)
            .unwrap()
            .trim_matches('"')
            .to_string()
    }

    /// `Display` of every worded value is its serde name, and `FromStr` reads it back.
    #[test]
    fn the_words_are_the_serde_names_and_read_back() {
        fn same<T>(values: &[T])
        where
            T: Words + serde::Serialize + PartialEq + fmt::Debug,
        {
            for v in values {
                let w = v.to_string();
                assert_eq!(w, serde_word(v), "{v:?}");
                assert_eq!(w.parse::<T>().as_ref(), Ok(v), "{w}");
                assert!(T::CHOICES.iter().any(|c| c.word == w), "{w} not listed");
            }
        }
        same(&[Discretization::Cont, Discretization::Sin]);
        same(&[Bulk::Incompressible]);
        same(&[Strength::Physical, Strength::FullRelease]);
        same(&[
            AvalancheRule::Sequential,
            AvalancheRule::Synchronous,
            AvalancheRule::Hybrid,
        ]);
        same(&Preset::ALL);
    }

    /// Values written as numbers or forms read back to the same bits.
    #[test]
    fn numbers_and_forms_read_back() {
        for a in [1.65, 0.3, 10.0, 1.0 / 3.0] {
            let s = Strength::Factor(a);
            assert_eq!(s.to_string().parse::<Strength>(), Ok(s));
            let b = Bulk::Ratio(a);
            assert_eq!(b.to_string().parse::<Bulk>(), Ok(b));
        }
        for p in [
            Preparation::Fresh,
            Preparation::PAPER,
            Preparation::POORLY_AGED,
            Preparation::aged(0.3, 1.0 / 3.0),
            Preparation::aged(2.0, 0.25).with_thermal(3.0),
            Preparation::cut_law(0.65, 0.25),
            Preparation::aged_law(1.2, 1.5).with_thermal(0.5),
        ] {
            assert_eq!(p.to_string().parse::<Preparation>(), Ok(p), "{p}");
        }
        // A law both rescaled and cut has no short form: Display names every knob.
        let both = Preparation::Aged {
            sweeps: 1.0,
            zero_mean: true,
            relax: 0.0,
            law: 1.2,
            cut: 0.5,
            thermal: 0.0,
        };
        assert!(both.to_string().contains("law 1.2, cut 0.5"), "{both}");
        // A number that is not finite is no bulk modulus: incompressible has its word.
        let e = "inf".parse::<Bulk>().unwrap_err();
        assert_eq!(e.words, ["incompressible"]);
    }

    #[test]
    fn a_misspelt_word_keeps_the_words_to_suggest_from() {
        let e = " sinn ".parse::<Discretization>().unwrap_err();
        assert_eq!(e.given, "sinn");
        assert_eq!(e.to_string(), "expected cont or sin");
        assert_eq!(e.words, ["cont", "sin"]);
        // A form with a bad field says which, and suggests nothing.
        let e = "aged:1.5:half".parse::<Preparation>().unwrap_err();
        assert!(e.words.is_empty());
        assert!(e.to_string().contains("`half` must be a number"), "{e}");
    }
}
