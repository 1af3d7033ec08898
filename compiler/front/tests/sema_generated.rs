//! A generated large program checks clean. Its speed is measured by the criterion
//! benchmark `check/100k_lines` (compiler/front/benches), never by a timed test.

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
