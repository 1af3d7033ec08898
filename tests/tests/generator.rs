//! The program generator's output is well-formed: a generated 5,000-line program checks
//! with no errors against its own data list and specification.

use irl_compiler::driver::check_source;

#[test]
fn generated_5000_line_program_checks_without_errors() {
    let (program, datalist, spec) = irl_tests::generator::program(5_000, 42);
    assert!(program.lines().count() >= 5_000);
    let o = check_source(
        "gen.irl",
        &program,
        Some(("gen.irld", &datalist)),
        Some(("gen.spec.toml", &spec)),
    );
    let errors: Vec<String> = o
        .diagnostics
        .iter()
        .filter(|d| d.is_error())
        .take(10)
        .map(|d| irl_diagnostics::render::human(&o.sources, std::slice::from_ref(d), false))
        .collect();
    assert!(errors.is_empty(), "{}", errors.join("\n"));
    // realistic means clean: no warnings either (unused variables, unreachable code …)
    let warnings: Vec<&str> = o
        .diagnostics
        .iter()
        .map(|d| d.message.as_str())
        .take(5)
        .collect();
    assert!(warnings.is_empty(), "{warnings:?}");
}

#[test]
fn other_seeds_and_sizes_check_too() {
    for (lines, seed) in [(50, 1), (300, 2), (1_000, 3)] {
        let (program, datalist, spec) = irl_tests::generator::program(lines, seed);
        let o = check_source(
            "gen.irl",
            &program,
            Some(("gen.irld", &datalist)),
            Some(("gen.spec.toml", &spec)),
        );
        assert!(!o.has_errors(), "seed {seed}: {:?}", o.diagnostics.first());
    }
}
