//! Integration tests of semantic analysis: snippets parsed with irl_syntax, checked, and
//! the diagnostics compared as (code, line of the primary label).

mod sema_util;

use irl_compiler::sema::{
    AggregateForm, Coercion, NameRef, Resolution, SemaConfig, SymbolKind, TypeId, Value,
};
use sema_util::*;

#[test]
fn seed_program_checks_clean_with_its_data_list() {
    let src = include_str!("../../../examples/p_a_p.irl");
    let r = run_with(src, Some(PAP_DATALIST), &SemaConfig::default());
    let errors: Vec<_> = r.diags.iter().filter(|d| d.is_error()).collect();
    assert!(
        errors.is_empty(),
        "{}",
        irl_diagnostics::render::human(&r.map, &r.diags, false)
    );
    // The points resolve to data-list items with folded values.
    let items = &r.checked.datalist_items;
    assert_eq!(items.len(), 5);
    for id in items {
        let s = r.checked.symbol(*id).expect("item symbol");
        assert!(
            matches!(&s.kind, SymbolKind::DataItem { value: Some(_), .. }),
            "{s:?}"
        );
    }
    // `again` continues the INPUT BOOL group: port 2 input, and `magnet` output 2.
    let again = r
        .checked
        .symbols
        .iter()
        .find(|s| s.name == "again")
        .expect("again");
    assert!(matches!(
        again.kind,
        SymbolKind::Signal {
            direction: irl_syntax::ast::SignalDirection::Input,
            ty: TypeId::BOOL,
            port: Some(2)
        }
    ));
}

#[test]
fn seed_program_without_data_list_reports_each_point_once_per_use() {
    let src = include_str!("../../../examples/p_a_p.irl");
    let r = run(src);
    let c = codes(&r);
    let undeclared: Vec<usize> = c
        .iter()
        .filter(|(k, _)| k == "E0100")
        .map(|x| x.1)
        .collect();
    assert_eq!(undeclared, vec![10, 11, 13, 14, 15, 17, 19]);
    // Besides the syntax warnings for the seed's `: =`, nothing else.
    assert!(c.iter().all(|(k, _)| k == "E0100" || k == "W0001"), "{c:?}");
}

#[test]
fn names_are_case_insensitive_and_reported_as_written() {
    let r = run(
        "PROGRAM t;\nVAR INT : Count := 0;\nBEGIN\n  COUNT := count + 1;\n  WRITELN(cOuNt);\n  x := 1;\nENDPROGRAM\n",
    );
    assert_eq!(codes(&r), vec![("E0100".into(), 6)]);
    assert!(r.diags[0].message.contains("`x`"));
}

#[test]
fn undeclared_name_suggests_the_closest() {
    let r =
        run("PROGRAM t;\nVAR INT : counter := 0;\nBEGIN\n  counter := countr + 1;\nENDPROGRAM\n");
    assert_eq!(codes(&r), vec![("E0100".into(), 4), ("W0101".into(), 2)]);
    let d = &r.diags[1];
    assert!(d.help.as_deref().unwrap_or("").contains("counter"), "{d:?}");
    assert_eq!(
        d.fix.as_ref().map(|f| f.replacement.as_str()),
        Some("counter")
    );
}

#[test]
fn duplicate_declaration_has_secondary_at_first() {
    let r = run(
        "PROGRAM t;\nVAR INT : a;\n    REAL : A;\nBEGIN\n  a := 1;\n  WRITELN(a);\nENDPROGRAM\n",
    );
    assert_eq!(codes(&r), vec![("E0101".into(), 3)]);
    let d = &r.diags[0];
    assert_eq!(d.labels.len(), 2);
    assert!(!d.labels[1].primary);
    let line = r
        .map
        .file(d.labels[1].span.file)
        .line_col(d.labels[1].span.start as usize)
        .line;
    assert_eq!(line, 2);
}

#[test]
fn locals_and_parameters_shadow_globals_and_predefined_names() {
    let src = "PROGRAM t;
VAR INT : x := 1;
TYPE rec = RECORD INT : discs; POSITION : base; ENDRECORD;
PROCEDURE inc(VAR INT : x);
VAR REAL : sin;
BEGIN
  sin := 2.0;
  x := x + ROUND(sin);
ENDPROCEDURE
FUNCTION f(REAL : x) : REAL;
BEGIN
  RETURN x * 2;
ENDFUNCTION
VAR rec : r;
BEGIN
  inc(x);
  r.base := (1, 2, 3);
  r.discs := x;
  WRITELN(f(x), r.base.X, r.discs);
ENDPROGRAM
";
    assert_codes(src, &[]);
}

#[test]
fn routines_are_callable_before_declaration_and_recursive() {
    let src = "PROGRAM t;
FUNCTION even(INT : n) : BOOL;
BEGIN
  IF n = 0 THEN RETURN TRUE; ENDIF;
  RETURN odd(n - 1);
ENDFUNCTION
FUNCTION odd(INT : n) : BOOL;
BEGIN
  IF n = 0 THEN RETURN FALSE; ELSE RETURN even(n - 1); ENDIF;
ENDFUNCTION
FUNCTION fact(INT : n) : INT;
BEGIN
  IF n <= 1 THEN RETURN 1; ENDIF;
  RETURN n * fact(n - 1);
ENDFUNCTION
BEGIN
  WRITELN(even(4), fact(5));
ENDPROGRAM
";
    assert_codes(src, &[]);
}

#[test]
fn int_widens_to_real_but_never_back() {
    let src = "PROGRAM t;
VAR REAL : r;
    INT : i := 3;
    BOOL : b;
BEGIN
  r := i;
  r := i + 1.5;
  i := r;
  b := i;
  i := 7 / 2;
  i := 7 DIV 2 + 7 MOD 2;
  WRITELN(r, b);
ENDPROGRAM
";
    let r = run(src);
    assert_eq!(
        codes(&r),
        vec![
            ("E0104".into(), 8),
            ("E0104".into(), 9),
            ("E0104".into(), 10)
        ]
    );
    // The widening of `r := i` is explicit in the side table.
    let body = &r.program.body;
    let irl_syntax::ast::StmtKind::Assign { value, .. } = &body[0].kind else {
        panic!("assignment expected");
    };
    assert_eq!(r.checked.expr(value.id).ty, TypeId::INT);
    assert_eq!(r.checked.expr(value.id).coercion, Coercion::IntToReal);
    assert_eq!(r.checked.converted_type(value.id), TypeId::REAL);
    assert!(r.diags[0].help.as_deref().unwrap_or("").contains("ROUND"));
}

#[test]
fn operators_reject_wrong_operand_types() {
    let src = "PROGRAM t;
VAR REAL : x := 1.0;
    BOOL : b := TRUE;
    STRING : s := \"a\";
    CHAR : c := 'a';
BEGIN
  WRITELN(x MOD 2);
  WRITELN(b AND 1);
  WRITELN(NOT x);
  WRITELN(s = c, s < \"b\", c <> 'b');
  WRITELN(b + b);
ENDPROGRAM
";
    assert_codes(
        src,
        &[("E0113", 7), ("E0113", 8), ("E0113", 9), ("E0113", 11)],
    );
}

#[test]
fn geometric_overloads() {
    let src = "PROGRAM t;
VAR POSE : a := ((1, 2, 3), ORIZYX(0, 0, 0)), b;
    POSITION : p := (1, 2, 3), q;
    ORIENTATION : o := ORIXYZ(1, 2, 3);
BEGIN
  b := a * a;
  q := a * p;
  o := o * o;
  q := p + q - p;
  q := 2 * p;
  q := p * 2.5;
  q := -p;
  q := o * p;
  q := VECTORA(o);
  WRITELN(VECTORA(o).Z, INV(b), b, q, CROSS(p, q), DOT(p, q), NORM(p));
  q := p * a;
ENDPROGRAM
";
    assert_codes(src, &[("E0113", 16)]);
}

#[test]
fn field_selection_on_function_results_and_errors() {
    let src = "PROGRAM t;
VAR POSE : p := ((1, 2, 3), ORIZYX(0, 0, 0));
    REAL : z;
    ROBTARGET : rt;
BEGIN
  z := VECTORA(p.ORI).Z + p.POS.X;
  z := p.POS.W;
  z := p.ORI.X;
  rt.PSE := p;
  rt.STATUS := 2;
  rt.TURNS[1] := 0;
  rt.TURNS[2, 1] := 0;
  rt.TURNS[1.5] := 0;
  WRITELN(z, rt);
ENDPROGRAM
";
    assert_codes(
        src,
        &[("E0114", 7), ("E0115", 8), ("E0116", 12), ("E0104", 13)],
    );
}

#[test]
fn main_and_additional_joints_follow_the_config() {
    let src = "PROGRAM t;
VAR JOINT : j;
    REAL : v;
BEGIN
  j := (1, 2, 3, 4, 5, 6, 7, ADD_JOINT(0));
  v := j.M_JOINT.A7 + j.A_JOINT.AA1;
  v := j.M_JOINT.A8;
  WRITELN(v);
ENDPROGRAM
";
    let cfg = SemaConfig {
        main_axes: 7,
        add_axes: 1,
    };
    let r = run_with(src, None, &cfg);
    assert_eq!(codes(&r), vec![("E0114".into(), 7)]);
    let r6 = run(src);
    // 6 axes: the 8-element aggregate has no JOINT shape, A7 and A8 are unknown; AA1 too.
    let c = codes(&r6);
    assert!(c.contains(&("E0141".into(), 5)), "{c:?}");
    assert!(c.contains(&("E0114".into(), 6)), "{c:?}");
}

#[test]
fn aggregates_take_their_type_from_context_and_defaults() {
    let src = "PROGRAM t;
TYPE pair = RECORD INT : a, b; ENDRECORD;
VAR pair : pr := (1, 2);
    ARRAY [1..2, 1..3] OF INT : m := ((1, 2, 3), (4, 5, 6));
    LIST OF POSE : l;
    ROBTARGET : rt := ROBTARGET(((1, 2, 3), ORIZYX(0, 0, 0)), 2, (0, 0), ADD_JOINT(0));
    ROBTARGET : rt2 := (((1, 2, 3), ORIRS(0, 0, 0)), 0, (0, 0), (0));
    JOINT : j := ((1, 2, 3, 4, 5, 6), (0));
    BOUNDS : bd := BOUNDS(-1, 1);
BEGIN
  l := (((1, 2, 3), ORIZYX(0, 0, 0)), ((4, 5, 6), ORIZYX(0, 0, 0)));
  IF (1, 2, 3) = rt.PSE.POS THEN HALT; ENDIF;
  pr := (1, 2, 3);
  m := ((1, 2), (3, 4));
  WRITELN(pr.a, m[1, 1], rt, rt2, j, bd, l);
ENDPROGRAM
";
    let r = run(src);
    // Both rows of `m` have 2 values instead of 3: one diagnostic each.
    assert_eq!(
        codes(&r),
        vec![
            ("E0141".into(), 13),
            ("E0141".into(), 14),
            ("E0141".into(), 14)
        ]
    );
    // The ROBTARGET constructor resolved and its ADD_JOINT broadcast is explicit.
    let infos: Vec<_> = r
        .checked
        .exprs
        .iter()
        .filter(|i| i.resolution == Resolution::Constructor(TypeId::ROBTARGET))
        .collect();
    assert_eq!(infos.len(), 1);
    assert_eq!(infos[0].form, Some(AggregateForm::Fields));
    assert!(
        r.checked
            .exprs
            .iter()
            .any(|i| i.coercion == Coercion::ScalarToAddJoint)
    );
}

#[test]
fn aggregate_without_context_or_default_is_an_error() {
    assert_codes(
        &prog("VAR BOOL : b;", "  b := (1, 2) = (3, 4);\n  WRITELN(b);"),
        &[("E0141", 4), ("E0141", 4)],
    );
}

#[test]
fn constants_fold_and_are_not_assignable() {
    let src = "PROGRAM t;
CONST REAL : PITCH_X := 120.0, PITCH_Y := 95.5 * 2;
CONST INT : N := 3 * 4 - 2, M := N DIV 3;
      POSE : HOME := ((0, 0, 800), ORIZYX(0, 90, 0));
VAR ARRAY [1..N] OF INT : a;
BEGIN
  PITCH_X := 1.0;
  a[M] := 1;
  WRITELN(a, PITCH_Y, HOME);
ENDPROGRAM
";
    let r = run(src);
    assert_eq!(codes(&r), vec![("E0105".into(), 7)]);
    assert_eq!(r.diags[0].labels.len(), 2, "secondary at the constant");
    let n = r.checked.symbols.iter().find(|s| s.name == "N").expect("N");
    assert!(matches!(
        n.kind,
        SymbolKind::Constant {
            value: Some(Value::Int(10)),
            ..
        }
    ));
    let y = r
        .checked
        .symbols
        .iter()
        .find(|s| s.name == "PITCH_Y")
        .expect("PITCH_Y");
    assert!(
        matches!(y.kind, SymbolKind::Constant { value: Some(Value::Real(v)), .. } if (v - 191.0).abs() < 1e-12)
    );
    let home = r
        .checked
        .symbols
        .iter()
        .find(|s| s.name == "HOME")
        .expect("HOME");
    let SymbolKind::Constant {
        value: Some(Value::Record(f)),
        ..
    } = &home.kind
    else {
        panic!("{home:?}");
    };
    assert_eq!(
        f[0],
        Value::Record(vec![Value::Real(0.0), Value::Real(0.0), Value::Real(800.0)])
    );
    let Value::Orientation(q) = f[1] else {
        panic!("{f:?}")
    };
    // Ry(90): w = cos 45°, y = sin 45°.
    assert!((q[0] - q[2]).abs() < 1e-12 && q[1].abs() < 1e-12 && q[3].abs() < 1e-12);
}

#[test]
fn constant_errors() {
    let src = "PROGRAM t;
VAR INT : n := 3;
CONST INT : A := n + 1;
      INT : B := 10 DIV 0;
      INT : C;
VAR ARRAY [3..1] OF INT : arr;
BEGIN
  WRITELN(A, B, C, arr);
ENDPROGRAM
";
    // `arr` is never assigned: its read warns too.
    assert_codes(
        src,
        &[
            ("E0111", 3),
            ("E0143", 4),
            ("E0111", 5),
            ("E0112", 6),
            ("W0103", 8),
        ],
    );
}

#[test]
fn signals_directions_types_and_ports() {
    let src = "PROGRAM t;
VAR INPUT BOOL : ready AT 1, again AT 2;
    OUTPUT BOOL : magnet AT 2;
    OUTPUT REAL : analog AT 3;
    INPUT POSE : bad AT 4;
    OUTPUT INT : dup AT 2;
    INPUT INT : zero AT 0;
    INT : plain AT 5;
BEGIN
  magnet := ready AND again;
  analog := 1;
  ready := FALSE;
  IF magnet THEN HALT; ENDIF;
ENDPROGRAM
";
    assert_codes(
        src,
        &[
            ("E0108", 5),
            ("E0110", 6),
            ("E0109", 7),
            ("E0109", 8),
            ("W0101", 8),
            ("E0107", 12),
        ],
    );
}

#[test]
fn system_variables() {
    let src = "PROGRAM t;
VAR ROBTARGET : now;
    JOINT : j;
BEGIN
  R_SPEED := 100;
  R_SPEED_ORI := 30.0;
  R_SPEED_PTP := 50;
  R_ACC_PTP := (10, 20, 30, 40, 50, 60);
  R_ACC := 300.0;
  R_C_PTP := 10;
  R_C_CP := 2.5;
  R_TOOL := ((0, 0, 100), ORIZYX(0, 0, 0));
  R_BASE := R_TOOL;
  now := R_ROBTARGET_ACT;
  j := R_JOINT_ACT;
  R_ROBTARGET_ACT := now;
  R_JOINT_ACT.M_JOINT.A1 := 0;
  R_SPEED := TRUE;
  WRITELN(now, j);
ENDPROGRAM
";
    let r = run(src);
    assert_eq!(
        codes(&r),
        vec![
            ("E0104".into(), 18),
            ("E0106".into(), 16),
            ("E0106".into(), 17)
        ]
    );
    assert!(
        r.checked
            .exprs
            .iter()
            .any(|i| i.coercion == Coercion::ScalarToAxes)
    );
}

#[test]
fn calls_check_arity_types_and_var_arguments() {
    let src = "PROGRAM t;
VAR INT : n := 1;
    REAL : x := 1.0;
CONST INT : K := 2;
PROCEDURE scale(VAR REAL : v; REAL : f);
BEGIN
  v := v * f;
ENDPROCEDURE
FUNCTION twice(INT : a) : INT;
BEGIN
  RETURN 2 * a;
ENDFUNCTION
BEGIN
  scale(x, n);
  scale(x);
  scale(n, 2.0);
  scale(x + 1.0, 2.0);
  n := twice(x);
  n := scale;
  twice(3);
  scale(K, 1.0);
  x := SQRT(n) + ATAN2(1, 2) + ABS(-2) + FLOAT(n);
  n := ROUND(x) + TRUNC(x) + ORD(CHR(65)) + ABS(n);
  x := SIN(TRUE);
ENDPROGRAM
";
    assert_codes(
        src,
        &[
            ("E0118", 15),
            ("E0120", 16),
            ("E0120", 17),
            ("E0104", 18),
            ("E0123", 19),
            ("W0104", 20),
            ("E0105", 21),
            ("E0104", 24),
        ],
    );
}

#[test]
fn functions_must_return_on_every_path() {
    let src = "PROGRAM t;
FUNCTION a(INT : x) : INT;
BEGIN
  IF x > 0 THEN RETURN 1; ELSE RETURN 2; ENDIF;
ENDFUNCTION
FUNCTION b(INT : x) : INT;
BEGIN
  IF x > 0 THEN RETURN 1; ENDIF;
ENDFUNCTION
FUNCTION c(INT : x) : INT;
BEGIN
  CASE x OF 1: RETURN 1; ELSE HALT; ENDCASE;
ENDFUNCTION
FUNCTION d(INT : x) : INT;
BEGIN
  WHILE TRUE DO RETURN 1; ENDWHILE;
ENDFUNCTION
PROCEDURE e;
BEGIN
  RETURN 3;
ENDPROCEDURE
FUNCTION g : INT;
BEGIN
  RETURN;
ENDFUNCTION
BEGIN
  e;
  WRITELN(a(1), b(1), c(1), d(1), g);
  RETURN 1;
ENDPROGRAM
";
    assert_codes(
        src,
        &[
            ("E0121", 6),
            ("E0121", 14),
            ("E0122", 20),
            ("E0122", 24),
            ("E0122", 29),
        ],
    );
}

#[test]
fn conditions_loops_and_waits() {
    let src = "PROGRAM t;
VAR INT : i;
    REAL : r := 0.5;
BEGIN
  IF 1 THEN HALT; ENDIF;
  WHILE r DO PAUSE; ENDWHILE;
  REPEAT PAUSE; UNTIL \"x\";
  WAIT FOR 3;
  WAIT 2 SEC;
  WAIT r SEC;
  WAIT TRUE SEC;
  FOR i := 1 TO 10 BY 2 DO WRITELN(i); ENDFOR;
  FOR r := 1 TO 2 DO PAUSE; ENDFOR;
  FOR i := 1.0 TO 2 DO PAUSE; ENDFOR;
  FOR i := 1 TO 2 BY 0 DO PAUSE; ENDFOR;
ENDPROGRAM
";
    assert_codes(
        src,
        &[
            ("E0104", 5),
            ("E0104", 6),
            ("E0104", 7),
            ("E0104", 8),
            ("E0104", 11),
            ("E0147", 13),
            ("E0104", 14),
            ("E0147", 15),
        ],
    );
}

#[test]
fn case_selectors_labels_and_overlaps() {
    let src = "PROGRAM t;
VAR INT : n := 1;
    CHAR : c := 'a';
    REAL : r := 1.0;
BEGIN
  CASE n OF
    1, 2: PAUSE;
    3..5: PAUSE;
    -3..-1: PAUSE;
    4: PAUSE;
    'x': PAUSE;
  ELSE PAUSE;
  ENDCASE;
  CASE c OF 'a'..'z': PAUSE; 'A': PAUSE; 'b': PAUSE; ENDCASE;
  CASE r OF 1: PAUSE; ENDCASE;
  CASE n OF 5..1: PAUSE; ENDCASE;
ENDPROGRAM
";
    assert_codes(
        src,
        &[
            ("E0126", 10),
            ("E0104", 11),
            ("E0126", 14),
            ("E0125", 15),
            ("E0112", 16),
        ],
    );
}

#[test]
fn gotos_and_labels() {
    let src = "PROGRAM t;
VAR BOOL : b := TRUE;
PROCEDURE p;
BEGIN
  GOTO top;
ENDPROCEDURE
BEGIN
top:
  IF b THEN
    GOTO top;
  inner:
    PAUSE;
  ENDIF;
  WHILE b DO
    IF b THEN GOTO out; ENDIF;
  ENDWHILE;
out:
  GOTO inner;
  GOTO nowhere;
out:
  p;
ENDPROGRAM
";
    assert_codes(
        src,
        &[
            ("E0127", 5),
            ("E0129", 18),
            ("W0102", 19),
            ("E0127", 19),
            ("E0128", 20),
        ],
    );
}

#[test]
fn motion_targets_kinds_and_paths() {
    let src = "PROGRAM t;
VAR POSE : p := ((500, 0, 400), ORIZYX(0, 180, 0));
    POSITION : q := (500, 0, 300);
    JOINT : j := (0, -90, 90, 0, 90, 0);
    ARRAY [1..2] OF POSE : path := (p, p);
    LIST OF JOINT : jl;
    REAL : x := 1.0;
BEGIN
  MOVE PTP p;
  MOVE LIN q;
  MOVE PTP j;
  MOVE PTP (0, -90, 90, 0, 90, 0);
  MOVE LIN path;
  MOVE LIN (p, q, p);
  MOVE CIRCLE q, p;
  MOVE INC LIN (0, 0, 10);
  MOVE_INC PTP j;
  MOVE LIN j;
  MOVE CIRCLE j, p;
  MOVE LIN (p, j);
  MOVE LIN jl;
  MOVE PTP x;
  MOVE INC LIN path;
  MOVE CIRCLE path, p;
ENDPROGRAM
";
    let r = run(src);
    assert_eq!(
        codes(&r),
        vec![
            ("E0130".into(), 18),
            ("E0130".into(), 19),
            ("E0130".into(), 20),
            ("E0130".into(), 21),
            ("E0131".into(), 22),
            ("E0131".into(), 23),
            ("E0131".into(), 24),
        ]
    );
    let joint = r
        .diags
        .iter()
        .find(|d| d.code.as_str() == "E0130")
        .expect("E0130");
    assert_eq!(
        joint.help.as_deref(),
        Some("use MOVE PTP for a JOINT target")
    );
}

#[test]
fn motion_parameters() {
    let src = "PROGRAM t;
VAR POSE : p := ((500, 0, 400), ORIZYX(0, 180, 0));
BEGIN
  MOVE LIN p WITH SPEED := 100, SPEED_ORI := 30, ACC := 500.0, C_CP := 2, TIME := 1.5, TOOL := p, BASE := p;
  MOVE PTP p WITH SPEED_PTP := 50, ACC_PTP := (10, 20, 30, 40, 50, 60), C_PTP := 0;
  MOVE LIN p WITH SPED := 100;
  MOVE LIN p WITH SPEED := 100, SPEED := 200;
  MOVE LIN p WITH SPEED := -5;
  MOVE PTP p WITH SPEED_PTP := 150;
  MOVE PTP p WITH ACC_PTP := (10, 20, 30, 40, 50, 600);
  MOVE LIN p WITH TOOL := 3;
  MOVE LIN p SPEED := TRUE;
ENDPROGRAM
";
    let r = run(src);
    assert_eq!(
        codes(&r),
        vec![
            ("E0104".into(), 11),
            ("E0104".into(), 12),
            ("E0132".into(), 6),
            ("E0133".into(), 7),
            ("E0134".into(), 8),
            ("E0134".into(), 9),
            ("E0134".into(), 10),
        ]
    );
    let unknown = r
        .diags
        .iter()
        .find(|d| d.code.as_str() == "E0132")
        .expect("E0132");
    assert_eq!(
        unknown.fix.as_ref().map(|f| f.replacement.as_str()),
        Some("SPEED")
    );
}

#[test]
fn file_procedures() {
    let src = "PROGRAM t;
VAR FILE : f;
    STRING : line;
    INT : n;
BEGIN
  OPEN(f, \"log.txt\", \"w\");
  WRITE(f, \"n = \", 3);
  WRITELN(f, 1.5, TRUE, 'c');
  CLOSE(f);
  OPEN(f, \"log.txt\", \"r\");
  WHILE NOT EOF(f) DO READ(f, line); ENDWHILE;
  READ(n);
  CLOSE(f);
  OPEN(f, \"log.txt\", \"rw\");
  WRITELN(f, f);
  n := WRITE(1);
  READ(f, 3);
  WRITELN(line);
ENDPROGRAM
";
    // `line` is only assigned inside the WHILE: its last read may see no value.
    assert_codes(
        src,
        &[
            ("E0137", 14),
            ("E0104", 15),
            ("E0123", 16),
            ("E0120", 17),
            ("W0103", 18),
        ],
    );
}

#[test]
fn warnings_unused_unreachable_and_uninitialised() {
    let src = "PROGRAM t;
VAR INT : unused, _quiet, assigned_only, n, m;
    BOOL : b := TRUE;
    INPUT BOOL : sig AT 1;
PROCEDURE p;
VAR INT : local;
BEGIN
  WRITELN(local, n);
ENDPROCEDURE
BEGIN
  assigned_only := 1;
  IF b THEN n := 1; ELSE n := 2; ENDIF;
  WRITELN(n);
  IF b THEN m := 1; ENDIF;
  WRITELN(m);
  p;
  HALT;
  WRITELN(1);
  WRITELN(2);
ENDPROGRAM
";
    assert_codes(
        src,
        &[
            ("W0101", 2),
            ("W0101", 2),
            ("W0103", 8),
            ("W0103", 15),
            ("W0102", 18),
        ],
    );
}

#[test]
fn definite_assignment_through_loops_and_case() {
    let src = "PROGRAM t;
VAR INT : a, b, c, d, i;
BEGIN
  REPEAT a := 1; UNTIL a > 0;
  WRITELN(a);
  WHILE a > 5 DO b := 1; ENDWHILE;
  WRITELN(b);
  CASE a OF 1: c := 1; ELSE c := 2; ENDCASE;
  WRITELN(c);
  FOR i := 1 TO 3 DO d := i; ENDFOR;
  WRITELN(i, d);
ENDPROGRAM
";
    assert_codes(src, &[("W0103", 7), ("W0103", 11)]);
}

#[test]
fn syntax_error_plus_independent_type_errors_are_all_reported() {
    let src = "PROGRAM t;
VAR INT : n;
    BOOL : b;
BEGIN
  n := TRUE;
  IF b THEN
    n := := 3;
  ENDIF;
  b := 2.5;
  WRITELN(n, b, undeclared);
ENDPROGRAM
";
    let r = run(src);
    let c = codes(&r);
    assert!(
        c.iter().any(|(k, l)| k.starts_with("E00") && *l == 7),
        "{c:?}"
    );
    assert!(c.contains(&("E0104".into(), 5)), "{c:?}");
    assert!(c.contains(&("E0104".into(), 9)), "{c:?}");
    assert!(c.contains(&("E0100".into(), 10)), "{c:?}");
}

#[test]
fn one_mistake_one_diagnostic() {
    // An undeclared name used in an arithmetic chain, an aggregate and a call reports once
    // per use, never a follow-on mismatch.
    let src = "PROGRAM t;
VAR REAL : x;
    POSE : p;
BEGIN
  x := (nope + 1) * 2 / SQRT(nope);
  p := ((nope, 2, 3), ORIZYX(0, 0, nope));
  MOVE LIN p WITH SPEED := nope;
ENDPROGRAM
";
    assert_codes(
        src,
        &[
            ("E0100", 5),
            ("E0100", 5),
            ("E0100", 6),
            ("E0100", 6),
            ("E0100", 7),
            ("W0101", 2),
        ],
    );
}

#[test]
fn data_list_items_must_be_constants_of_their_type() {
    let dl = "DATALIST t;
  POSE : p1 := ((1, 2, 3), ORIZYX(0, 0, 0));
  POSE : p2 := (1, 2, 3);
  INT : n := 2.5;
  ROBTARGET : r1;
  POSE : p3 := p1;
  POSE : p1 := p3;
  INPUT BOOL : s := TRUE;
ENDDATALIST
";
    let src = "PROGRAM t;\nBEGIN\n  MOVE LIN p1;\n  MOVE LIN p3;\nENDPROGRAM\n";
    let r = run_with(src, Some(dl), &SemaConfig::default());
    let mut got: Vec<(String, String, usize)> = located(&r);
    got.sort();
    let want = vec![
        ("E0101".to_string(), "test.irld".to_string(), 7),
        ("E0104".into(), "test.irld".into(), 4),
        ("E0108".into(), "test.irld".into(), 8),
        ("E0111".into(), "test.irld".into(), 5),
        ("E0141".into(), "test.irld".into(), 3),
    ];
    assert_eq!(
        got,
        want,
        "{}",
        irl_diagnostics::render::human(&r.map, &r.diags, false)
    );
    // p3 := p1 folds to p1's value.
    let p3 = r
        .checked
        .symbols
        .iter()
        .find(|s| s.name == "p3")
        .expect("p3");
    assert!(matches!(
        p3.kind,
        SymbolKind::DataItem {
            value: Some(Value::Record(_)),
            ..
        }
    ));
}

#[test]
fn program_declarations_shadow_data_list_items() {
    let dl = "DATALIST t;\n  POSE : home := ((1, 2, 3), ORIZYX(0, 0, 0));\nENDDATALIST\n";
    let src = "PROGRAM t;\nVAR JOINT : home := (0, 0, 0, 0, 0, 0);\nBEGIN\n  MOVE LIN home;\nENDPROGRAM\n";
    let r = run_with(src, Some(dl), &SemaConfig::default());
    assert_eq!(codes(&r), vec![("E0130".into(), 4)]);
}

#[test]
fn identifiers_that_are_not_expressions_are_resolved() {
    let src = "PROGRAM t;
VAR INT : i;
PROCEDURE p;
BEGIN
  PAUSE;
ENDPROCEDURE
BEGIN
again:
  FOR i := 1 TO 2 DO p; ENDFOR;
  WRITELN(i);
  GOTO again;
ENDPROGRAM
";
    let r = run(src);
    assert!(codes(&r).is_empty(), "{:?}", codes(&r));
    let spans: Vec<_> = r.checked.names.values().copied().collect();
    assert!(
        spans
            .iter()
            .any(|n| matches!(n, NameRef::Call(irl_compiler::sema::Callee::Routine(_))))
    );
    assert!(
        spans
            .iter()
            .any(|n| matches!(n, NameRef::Call(irl_compiler::sema::Callee::Builtin(_))))
    );
    assert_eq!(r.checked.labels.len(), 1);
    // label, FOR variable, GOTO, 2 calls
    assert_eq!(r.checked.names.len(), 5);
}

#[test]
fn every_expression_of_a_clean_program_is_typed() {
    let src = include_str!("../../../examples/p_a_p.irl");
    let r = run_with(src, Some(PAP_DATALIST), &SemaConfig::default());
    assert_eq!(r.checked.exprs.len(), r.program.expr_count as usize);
    for (i, e) in r.checked.exprs.iter().enumerate() {
        assert!(!e.ty.is_error(), "expr {i} untyped: {e:?}");
    }
    for (i, e) in r.checked.datalist_exprs.iter().enumerate() {
        assert!(!e.ty.is_error(), "data-list expr {i} untyped: {e:?}");
    }
}

#[test]
fn rendered_diagnostics_snapshot() {
    let src = "PROGRAM t;
VAR INPUT BOOL : ready AT 1;
    POSE : p := ((500, 0, 400), ORIZYX(0, 180, 0));
    JOINT : j := (0, -90, 90, 0, 90, 0);
BEGIN
  ready := TRUE;
  MOVE LIN j WITH SPED := 100;
  p := pp;
ENDPROGRAM
";
    let r = run(src);
    insta::assert_snapshot!(irl_diagnostics::render::human(&r.map, &r.diags, false));
}
