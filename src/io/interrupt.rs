//! Ctrl-C for long runs: the first SIGINT (or SIGTERM) sets a flag that the run polls between
//! units of work, so it can finish the current shard, save and stop cleanly; a second one ends
//! the process at once (exit code 130).

use std::sync::Arc;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, Ordering};

/// The process-wide flag, registered once.
static FLAG: OnceLock<Arc<AtomicBool>> = OnceLock::new();

/// A handle on the interrupt flag. Cheap to clone; all clones see the same flag.
#[derive(Debug, Clone)]
pub struct Interrupt {
    flag: Arc<AtomicBool>,
}

/// The error a polled run returns once interrupted.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Interrupted;

impl std::fmt::Display for Interrupted {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "interrupted (Ctrl-C)")
    }
}

impl std::error::Error for Interrupted {}

/// Exit code of a run stopped by Ctrl-C (128 + SIGINT).
pub const EXIT_INTERRUPTED: i32 = 130;

impl Interrupt {
    /// Installs the SIGINT/SIGTERM handlers (once per process; later calls return the same
    /// flag). Fails only if the operating system refuses the handlers.
    pub fn install() -> std::io::Result<Interrupt> {
        if let Some(f) = FLAG.get() {
            return Ok(Interrupt { flag: f.clone() });
        }
        let flag = Arc::new(AtomicBool::new(false));
        for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
            // Order matters: the conditional shutdown sees the flag as it was before this signal,
            // so only a second signal ends the process.
            signal_hook::flag::register_conditional_shutdown(sig, EXIT_INTERRUPTED, flag.clone())?;
            signal_hook::flag::register(sig, flag.clone())?;
        }
        let flag = FLAG.get_or_init(|| flag).clone();
        Ok(Interrupt { flag })
    }

    /// A flag not connected to any signal (for tests, or to stop a run from another thread).
    pub fn detached() -> Interrupt {
        Interrupt {
            flag: Arc::new(AtomicBool::new(false)),
        }
    }

    /// Whether an interrupt was requested.
    pub fn is_set(&self) -> bool {
        self.flag.load(Ordering::Relaxed)
    }

    /// `Err(Interrupted)` once an interrupt was requested: `interrupt.check()?` between units of
    /// work.
    pub fn check(&self) -> Result<(), Interrupted> {
        if self.is_set() {
            Err(Interrupted)
        } else {
            Ok(())
        }
    }

    /// The flag itself, for a [`crate::protocol::Meter`] that stops a run at its next tick.
    pub fn flag(&self) -> &AtomicBool {
        &self.flag
    }

    /// Requests an interrupt, as Ctrl-C would.
    pub fn trigger(&self) {
        self.flag.store(true, Ordering::Relaxed);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn detached_flag_trips_once_triggered() {
        let i = Interrupt::detached();
        let j = i.clone();
        assert_eq!(i.check(), Ok(()));
        j.trigger();
        assert!(i.is_set());
        assert_eq!(i.check(), Err(Interrupted));
    }

    #[test]
    fn a_signal_sets_the_installed_flag() {
        let i = Interrupt::install().unwrap();
        assert!(Interrupt::install().is_ok());
        // SIGTERM rather than SIGINT so a test harness watching Ctrl-C is not confused; the
        // first signal only sets the flag.
        signal_hook::low_level::raise(signal_hook::consts::SIGTERM).unwrap();
        for _ in 0..1000 {
            if i.is_set() {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
        assert!(i.is_set());
    }
}
