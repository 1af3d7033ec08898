//! `irlsim`: runs IRL programs against a modelled world (filled by later issues).
use clap::Parser;

/// Simulate IRL programs against a modelled robot and world.
#[derive(Parser, Debug)]
#[command(name = "irlsim", version, about)]
struct Cli {}

fn main() {
    let _ = Cli::parse();
}
