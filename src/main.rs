//! The `qmep` binary: parse the command line and hand over to `qmep::cli`.

use clap::Parser;

fn main() {
    let cli = qmep::cli::Cli::parse();
    if let Err(e) = qmep::cli::run(cli) {
        eprintln!("qmep: {}", e.message);
        std::process::exit(e.code);
    }
}
