//! The check is linear: a generated 100,000-line program checks in well under 0.2 s
//! (release only: `cargo test --release -p irl-compiler --test sema_perf`).

mod sema_util;

/// A program of about `lines` lines: 1,000 globals, 100 routines, and a main body of
/// assignments, IFs, loops, calls and moves.
pub fn big_program(lines: usize) -> String {
    let mut s = String::with_capacity(lines * 40);
    s.push_str("PROGRAM big;\nVAR INPUT BOOL : go AT 1;\n    OUTPUT BOOL : grip AT 1;\n");
    for i in 0..1000 {
        s.push_str(&format!("    INT : v{i} := {i};\n    REAL : r{i};\n"));
    }
    s.push_str("    POSE : p := ((500, 0, 400), ORIZYX(0, 180, 0));\n");
    for k in 0..100 {
        s.push_str(&format!(
            "FUNCTION f{k}(INT : a; REAL : b) : REAL;\nVAR REAL : acc;\nBEGIN\n  acc := a * b + {k};\n  IF acc > 10 THEN RETURN acc; ENDIF;\n  RETURN f{k}(a - 1, b / 2);\nENDFUNCTION\n"
        ));
    }
    s.push_str("BEGIN\n");
    let mut n = s.lines().count();
    let mut i = 0usize;
    while n + 8 < lines {
        let a = i % 1000;
        let b = (i * 7) % 1000;
        s.push_str(&format!(
            "  v{a} := v{b} * 2 + {i} MOD 7;\n  r{a} := f{}(v{a}, r{b} + 1.5);\n  IF go AND (v{a} > v{b}) THEN\n    grip := TRUE;\n    MOVE LIN p WITH SPEED := 100, C_CP := 2;\n  ELSE\n    WHILE v{a} < 3 DO v{a} := v{a} + 1; ENDWHILE;\n  ENDIF;\n",
            i % 100
        ));
        n += 8;
        i += 1;
    }
    s.push_str("  WRITELN(r0);\nENDPROGRAM\n");
    s
}

#[cfg(not(debug_assertions))]
#[test]
fn hundred_thousand_lines_check_fast() {
    use irl_compiler::sema::{self, SemaConfig};
    let src = big_program(100_000);
    assert!(src.lines().count() >= 99_000);
    let mut map = irl_diagnostics::SourceMap::new();
    let f = map.add("big.irl", src.as_str());
    let (program, parse_diags) = irl_syntax::parse_program(f, &src);
    assert!(parse_diags.is_empty(), "{:?}", parse_diags.first());
    // Best of three, so a busy shared machine does not decide the result.
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let t = std::time::Instant::now();
        let (_checked, diags) = sema::check(&program, None, &SemaConfig::default());
        best = best.min(t.elapsed().as_secs_f64());
        let errors: Vec<_> = diags.iter().filter(|d| d.is_error()).collect();
        assert!(errors.is_empty(), "{:?}", errors.first());
    }
    println!("sema check of {} lines: {:.1} ms", src.lines().count(), best * 1e3);
    assert!(best < 0.2, "check took {best:.3} s");
}

#[test]
fn small_generated_program_is_clean() {
    let src = big_program(2_000);
    let r = sema_util::run(&src);
    let errors: Vec<_> = r.diags.iter().filter(|d| d.is_error()).collect();
    assert!(
        errors.is_empty(),
        "{}",
        irl_diagnostics::render::human(&r.map, &r.diags, false)
    );
}
