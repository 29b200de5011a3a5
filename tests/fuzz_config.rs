//! Fuzzing the config loader: random bytes, truncations and mutations of `qmep.sample.toml`, the
//! valid configs in `tests/valid/` and the invalid fixtures must end in `Ok` or a message, never
//! a panic or a hang.
//!
//! Bounded for CI; `QMEP_FUZZ_CASES=100000 cargo test --release --test integration fuzz_config` for a long
//! run.

use qmep::tui::settings;

use crate::common::fuzz::{corpus, text_loader_fuzz};

fn seeds() -> Vec<Vec<u8>> {
    let mut v: Vec<Vec<u8>> = corpus("tests/valid", "config-")
        .into_iter()
        .chain(corpus("tests/invalid", "config-"))
        .map(|(_, b)| b)
        .collect();
    v.push(std::fs::read("qmep.sample.toml").unwrap());
    v
}

/// Parses as `tui::settings::load` does after reading the file; never panics. An accepted config
/// yields its keymap, palette and default setup without error.
fn check(bytes: Vec<u8>) {
    let Ok(text) = qmep::io::diag::text_from_bytes(bytes, None) else {
        return;
    };
    if let Ok(c) = settings::parse(&text, "fuzz.toml") {
        settings::keymap(&c).unwrap();
        settings::palette(&c).unwrap();
        c.setup().unwrap();
    }
}

text_loader_fuzz!(
    check,
    seeds,
    random_toml_like_text,
    "[\\[\\]=,\"a-z_0-9 .\\-+\n]{0,300}"
);
