//! Files in and out: atomic saves, diagnostics for bad input, the state file format, and the
//! helpers that keep long runs and the terminal safe (Ctrl-C flag, terminal restore).

pub mod atomic;
pub mod diag;
pub mod interrupt;
pub mod state;
pub mod terminal;

pub use atomic::{WriteError, write_atomic, write_atomic_file, write_atomic_with};
pub use diag::{Diagnostic, Format, did_you_mean};
pub use interrupt::{Interrupt, Interrupted};
