//! `irlc`: the IRL compiler's command line (filled by the front-end issue).
use clap::Parser;

/// Compile and check IRL programs.
#[derive(Parser, Debug)]
#[command(name = "irlc", version, about)]
struct Cli {}

fn main() {
    let _ = Cli::parse();
}
