//! The `qmep` binary: parse the command line and hand over to `qmep::cli`.

use clap::Parser;

fn main() {
    // `qmep FILE.ron` is a common first try: say which command opens it.
    if let Some(a) = std::env::args().nth(1)
        && a.ends_with(".ron")
        && std::env::args().len() == 2
    {
        eprintln!(
            "qmep: {a} is a scenario file, not a command: `qmep tui {a}` opens it in the \
             explorer, `qmep replay {a}` checks it headless"
        );
        std::process::exit(2);
    }
    let cli = qmep::cli::Cli::parse();
    if let Err(e) = qmep::cli::run(cli) {
        eprintln!("qmep: {}", e.message);
        std::process::exit(e.code);
    }
}
