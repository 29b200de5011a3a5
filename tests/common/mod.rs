//! What several test modules share, instead of a copy in each: the binary, the explorer's test
//! app and keys, the tmux harness, and the fuzz fixtures with their proptest block.

pub mod fuzz;
pub mod tmux;
pub mod tui;

use std::process::{Command, Output};

/// The `qmep` binary that cargo built for these tests.
pub const QMEP: &str = env!("CARGO_BIN_EXE_qmep");

/// A command that runs the binary.
pub fn command() -> Command {
    Command::new(QMEP)
}

/// Runs the binary with `args` to the end and returns what it wrote and its status.
pub fn qmep(args: &[&str]) -> Output {
    command().args(args).output().expect("qmep runs")
}
