//! The terminal is given back on every exit path: normal quit, error, panic, SIGTERM, SIGHUP
//! (and SIGINT/SIGQUIT sent from outside; in raw mode Ctrl-C is a key, not a signal). This is the
//! one terminal guard: the explorer's event loop runs under it.
//!
//! Use: `let _guard = terminal::enter()?;` before drawing. It switches to raw mode, the
//! alternate screen, mouse capture and a hidden cursor, and installs (once per process) a panic
//! hook and a signal thread that undo all of it. Dropping the guard restores the terminal too.
//! [`restore`] is idempotent and does nothing when the terminal was not entered, so every path
//! may call it.
//!
//! On a signal the event loop is asked to stop first ([`stop_requested`]), so it can finish its
//! frame and drop the guard itself; the signal thread restores the terminal and ends the process
//! (exit status 128 + the signal) once the guard is gone, or after [`SIGNAL_GRACE`] if the loop
//! does not come round (a hung-up terminal can keep crossterm's reader spinning on end-of-file
//! inside `poll`).

use std::io::Write;
use std::sync::Once;
use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};
use std::time::{Duration, Instant};

use ratatui::crossterm::{cursor, event, execute, queue, terminal};

/// Whether the terminal is currently in explorer mode.
static ACTIVE: AtomicBool = AtomicBool::new(false);
/// Set by the signal thread to the signal received: the event loop should stop.
static SIGNAL: AtomicI32 = AtomicI32::new(0);

/// How long a signal waits for the event loop to stop and drop the guard before the terminal is
/// restored from the signal thread.
pub const SIGNAL_GRACE: Duration = Duration::from_millis(300);
/// The hooks are installed once.
static HOOKS: Once = Once::new();

/// Restores the terminal when dropped.
#[derive(Debug)]
#[must_use = "the terminal is restored when the guard is dropped"]
pub struct TerminalGuard {
    _private: (),
}

impl Drop for TerminalGuard {
    fn drop(&mut self) {
        restore();
    }
}

/// Enters explorer mode (raw mode, alternate screen, mouse capture, hidden cursor) on stdout,
/// with the panic and signal hooks installed. Fails if stdout is not a terminal; then nothing
/// is left changed.
pub fn enter() -> std::io::Result<TerminalGuard> {
    install_hooks()?;
    terminal::enable_raw_mode()?;
    ACTIVE.store(true, Ordering::SeqCst);
    let mut out = std::io::stdout();
    if let Err(e) = execute!(
        out,
        terminal::EnterAlternateScreen,
        event::EnableMouseCapture,
        cursor::Hide
    ) {
        restore();
        return Err(e);
    }
    Ok(TerminalGuard { _private: () })
}

/// Whether [`enter`] is in force.
pub fn is_active() -> bool {
    ACTIVE.load(Ordering::SeqCst)
}

/// Whether a signal asked the program to end: an event loop checks it every frame and returns.
pub fn stop_requested() -> bool {
    signal_received().is_some()
}

/// The signal that asked the program to end, if one did.
pub fn signal_received() -> Option<i32> {
    Some(SIGNAL.load(Ordering::SeqCst)).filter(|&s| s != 0)
}

/// After an event loop stopped on a signal and its guard is dropped: ends the process with exit
/// status 128 + the signal (143 for SIGTERM), as the signal would have. Returns otherwise.
pub fn exit_if_signalled() {
    if let Some(sig) = signal_received() {
        restore();
        std::process::exit(128 + sig);
    }
}

/// Queues the escape sequences that leave explorer mode (alternate screen, mouse capture,
/// hidden cursor) on `w`; raw mode is separate (see [`restore`]).
pub fn write_restore_sequence<W: Write>(w: &mut W) -> std::io::Result<()> {
    queue!(
        w,
        event::DisableMouseCapture,
        terminal::LeaveAlternateScreen,
        cursor::Show
    )?;
    w.flush()
}

/// Gives the terminal back: mouse capture off, main screen, cursor shown, raw mode off. Does
/// nothing if the terminal is not in explorer mode; errors are ignored (there is nowhere left
/// to report them).
pub fn restore() {
    if ACTIVE.swap(false, Ordering::SeqCst) {
        let _ = write_restore_sequence(&mut std::io::stdout());
        let _ = terminal::disable_raw_mode();
    }
}

/// Installs, once, the panic hook (restore, then the previous hook prints the message on the
/// normal screen) and a thread that, on SIGTERM, SIGHUP, SIGINT and SIGQUIT, asks the event loop
/// to stop, restores the terminal and ends the process with exit status 128 + the signal.
pub fn install_hooks() -> std::io::Result<()> {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGQUIT, SIGTERM};
    let mut result = Ok(());
    HOOKS.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            restore();
            previous(info);
        }));
        match signal_hook::iterator::Signals::new([SIGTERM, SIGHUP, SIGINT, SIGQUIT]) {
            Ok(mut signals) => {
                let spawned = std::thread::Builder::new()
                    .name("qmep-terminal-signals".into())
                    .spawn(move || {
                        if let Some(sig) = signals.forever().next() {
                            SIGNAL.store(sig, Ordering::SeqCst);
                            let t0 = Instant::now();
                            while is_active() && t0.elapsed() < SIGNAL_GRACE {
                                std::thread::sleep(Duration::from_millis(5));
                            }
                            restore();
                            std::process::exit(128 + sig);
                        }
                    });
                if let Err(e) = spawned {
                    result = Err(e);
                }
            }
            Err(e) => result = Err(e),
        }
    });
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn restore_sequence_undoes_every_mode() {
        let mut buf = Vec::new();
        write_restore_sequence(&mut buf).unwrap();
        let s = String::from_utf8(buf).unwrap();
        assert!(s.contains("\x1b[?1049l"), "leave alternate screen: {s:?}");
        assert!(s.contains("\x1b[?25h"), "show cursor: {s:?}");
        assert!(s.contains("\x1b[?1000l"), "mouse capture off: {s:?}");
    }

    #[test]
    fn restore_without_enter_does_nothing() {
        assert!(!is_active());
        restore();
        restore();
        assert!(!is_active());
    }
}
