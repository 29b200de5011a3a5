//! The terminal is given back on every exit path: normal quit, error, panic, SIGTERM, SIGHUP
//! (and SIGINT/SIGQUIT sent from outside; in raw mode Ctrl-C is a key, not a signal).
//!
//! Use: `let _guard = terminal::enter()?;` before drawing. It switches to raw mode, the
//! alternate screen, mouse capture and a hidden cursor, and installs (once per process) a panic
//! hook and a signal thread that undo all of it. Dropping the guard restores the terminal too.
//! [`restore`] is idempotent and does nothing when the terminal was not entered, so every path
//! may call it.

use std::io::Write;
use std::sync::Once;
use std::sync::atomic::{AtomicBool, Ordering};

use ratatui::crossterm::{cursor, event, execute, queue, terminal};

/// Whether the terminal is currently in explorer mode.
static ACTIVE: AtomicBool = AtomicBool::new(false);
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
/// normal screen) and a thread that restores the terminal on SIGTERM, SIGHUP, SIGINT and
/// SIGQUIT and then lets the signal end the process as it would have.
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
                            restore();
                            let _ = signal_hook::low_level::emulate_default_handler(sig);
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
