//! The `qmep` binary: parse the command line and hand over to `qmep::cli`.

use clap::Parser;
use std::io::Write as _;

fn main() {
    // `qmep FILE.ron` is a common first try: say which command opens it.
    if let Some(a) = std::env::args().nth(1)
        && a.ends_with(".ron")
        && std::env::args().len() == 2
    {
        // A diagnostic lost to a closed stderr must not turn the exit code into a panic's 101.
        let _ = writeln!(
            std::io::stderr(),
            "qmep: {a} is a scenario file, not a command: `qmep tui {a}` opens it in the \
             explorer, `qmep replay {a}` checks it headless"
        );
        std::process::exit(2);
    }
    let cli = qmep::cli::Cli::parse();
    if let Err(e) = qmep::cli::run(cli) {
        let _ = writeln!(std::io::stderr(), "qmep: {}", e.message);
        std::process::exit(e.code);
    }
}
