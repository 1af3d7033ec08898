//! Write a generated program with its data list and specification:
//! `cargo run -p irl-tests --example gen_program -- LINES SEED OUT_STEM`
//! writes `OUT_STEM.irl`, `OUT_STEM.irld` and `OUT_STEM.spec.toml` (the companion names
//! `irlc check OUT_STEM.irl` finds by itself).

use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(lines), Some(seed), Some(stem)) = (
        args.first().and_then(|a| a.parse::<usize>().ok()),
        args.get(1).and_then(|a| a.parse::<u64>().ok()),
        args.get(2),
    ) else {
        eprintln!("usage: gen_program LINES SEED OUT_STEM");
        return ExitCode::from(2);
    };
    let (program, datalist, spec) = irl_tests::generator::program(lines, seed);
    for (ext, text) in [("irl", &program), ("irld", &datalist), ("spec.toml", &spec)] {
        let path = PathBuf::from(format!("{stem}.{ext}"));
        if let Err(e) = irl_diagnostics::output::write_atomic(&path, text.as_bytes()) {
            eprintln!("error: cannot write {}: {e}", path.display());
            return ExitCode::from(2);
        }
    }
    println!("{} lines", program.lines().count());
    ExitCode::SUCCESS
}
