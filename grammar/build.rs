//! Generates the parser from `src/irl.lalrpop` (lalrpop 0.23: `set_in_dir` +
//! `set_out_dir` + `process`, never `use_cargo_dir_conventions` with `process_file`).

fn main() {
    let out_dir = match std::env::var("OUT_DIR") {
        Ok(d) => d,
        Err(e) => panic!("cargo sets OUT_DIR for build scripts: {e}"),
    };
    let result = lalrpop::Configuration::new()
        .set_in_dir("src")
        .set_out_dir(out_dir)
        .emit_rerun_directives(true)
        .process();
    if let Err(e) = result {
        panic!("lalrpop failed on src/irl.lalrpop: {e}");
    }
}
