//! Error recovery: the parser goes on after each error, reports each once, and keeps
//! what it could read.

use irl_diagnostics::{Diagnostic, FileId, SourceMap, has_errors, render};
use irl_syntax::ast::*;
use irl_syntax::codes;

fn parse(src: &str) -> (Program, Vec<Diagnostic>, SourceMap) {
    let mut map = SourceMap::new();
    let file = map.add("t.irl", src);
    let (p, d) = irl_syntax::parse_program(file, src);
    (p, d, map)
}

fn codes_of(d: &[Diagnostic]) -> Vec<&'static str> {
    d.iter().map(|d| d.code.as_str()).collect()
}

#[test]
fn a_bad_statement_becomes_an_error_node_and_parsing_goes_on() {
    let (p, d, _) = parse("PROGRAM t; BEGIN a := ; b := 2; ENDPROGRAM");
    assert_eq!(codes_of(&d), vec!["E0010"]);
    assert!(matches!(p.body[0].kind, StmtKind::Error));
    assert!(matches!(
        p.body[1].kind,
        StmtKind::Empty | StmtKind::Assign { .. }
    ));
    assert!(p.body.iter().any(
        |s| matches!(&s.kind, StmtKind::Assign { value, .. } if value.kind == ExprKind::Int(2))
    ));
}

#[test]
fn missing_semicolon_points_after_the_previous_token_with_a_fix() {
    let src = "PROGRAM t; BEGIN IF TRUE THEN HALT ENDIF; ENDPROGRAM";
    let (_, d, map) = parse(src);
    assert_eq!(d.len(), 1, "{}", render::human(&map, &d, false));
    assert_eq!(d[0].message, "expected `;`, found `ENDIF`");
    let halt_end = src.find("HALT").map(|i| i + 4).unwrap_or_default();
    let fix = d[0]
        .fix
        .as_ref()
        .map(|f| (f.span.start as usize, f.replacement.as_str()));
    assert_eq!(fix, Some((halt_end, ";")));
}

#[test]
fn missing_endif_is_reported_once_and_names_the_closer() {
    let (p, d, map) = parse("PROGRAM t; BEGIN IF a THEN b := 1; ENDPROGRAM");
    assert_eq!(d.len(), 1, "{}", render::human(&map, &d, false));
    assert_eq!(d[0].help.as_deref(), Some("add `ENDIF` to close the `IF`"));
    assert_eq!(p.name.name, "t");
}

#[test]
fn truncated_file_reports_one_end_of_file_error_and_keeps_the_tree() {
    let (p, d, map) = parse("PROGRAM t;\nVAR INT : n;\nBEGIN\n  WHILE n < 3 DO\n    n := n + 1;\n");
    assert_eq!(
        codes_of(&d),
        vec!["E0011"],
        "{}",
        render::human(&map, &d, false)
    );
    assert_eq!(p.decls.len(), 1);
    match p.body.first().map(|s| &s.kind) {
        Some(StmtKind::While { body, .. }) => assert_eq!(body.len(), 1),
        other => panic!("expected the WHILE to survive: {other:?}"),
    }
}

#[test]
fn truncated_in_the_middle_of_an_expression() {
    for src in [
        "PROGRAM t; BEGIN x := (1 + ",
        "PROGRAM t; BEGIN REPEAT x := 1; UNTIL",
        "PROGRAM t; VAR ARRAY [1..",
        "PROGRAM t; PROCEDURE q(INT : a",
        "PROGRAM",
        "",
        "DATALIST",
    ] {
        let (_, d, map) = parse(src);
        assert!(has_errors(&d), "{src:?}");
        // one report for the end of the file
        let eof = d.iter().filter(|d| d.code == codes::E0011).count();
        assert!(eof <= 1, "{src:?}: {}", render::human(&map, &d, false));
    }
}

#[test]
fn bad_declaration_is_skipped_and_later_ones_kept() {
    let (p, d, map) = parse("PROGRAM t; VAR INT : ; REAL : r; BEGIN ENDPROGRAM");
    assert_eq!(d.len(), 1, "{}", render::human(&map, &d, false));
    let names: Vec<&str> = p
        .decls
        .iter()
        .filter_map(|d| match d {
            Decl::Var(s) => Some(s),
            _ => None,
        })
        .flat_map(|s| {
            s.groups
                .iter()
                .flat_map(|g| g.items.iter().map(|i| i.name.name.as_str()))
        })
        .collect();
    assert_eq!(names, vec!["r"]);
}

#[test]
fn invalid_characters_are_reported_by_the_lexer_only() {
    let (p, d, map) = parse("PROGRAM t; BEGIN x := 1 ? 2; y := §; ENDPROGRAM");
    assert_eq!(
        codes_of(&d),
        vec!["E0001", "E0001"],
        "{}",
        render::human(&map, &d, false)
    );
    assert!(p.body.iter().any(
        |s| matches!(&s.kind, StmtKind::Assign { value, .. } if value.kind == ExprKind::Error)
    ));
}

#[test]
fn text_after_the_program_is_one_error_with_a_removal_fix() {
    let (p, d, _) = parse("PROGRAM t; BEGIN HALT; ENDPROGRAM; HALT; PAUSE;");
    assert_eq!(codes_of(&d), vec!["E0012"]);
    assert_eq!(d[0].fix.as_ref().map(|f| f.replacement.as_str()), Some(""));
    assert_eq!(p.body.len(), 1);
}

#[test]
fn misplaced_declarations_are_kept_in_implicit_sections() {
    let (p, d, _) = parse("PROGRAM t; INT : a; REAL : b; TYPE c = INT; INT : d; BEGIN ENDPROGRAM");
    // one report for the first group (the implicit VAR section then holds `b` too), one
    // for `d` in the TYPE section
    assert_eq!(codes_of(&d), vec!["E0013", "E0013"]);
    assert!(matches!(&p.decls[0], Decl::Var(s) if s.groups.len() == 2));
    assert!(matches!(&p.decls[1], Decl::Type(_)));
    assert!(matches!(&p.decls[2], Decl::Var(_)));
}

#[test]
fn move_with_unknown_word() {
    let (p, d, _) = parse("PROGRAM t; BEGIN MOVE FAST LIN p; MOVE inc LIN p; ENDPROGRAM");
    assert_eq!(codes_of(&d), vec!["E0014"]);
    let incs: Vec<bool> = p
        .body
        .iter()
        .filter_map(|s| match &s.kind {
            StmtKind::Move(m) => Some(m.incremental),
            _ => None,
        })
        .collect();
    assert_eq!(incs, vec![false, true]);
}

#[test]
fn seed_program_parses_with_only_the_spaced_assignment_warnings() {
    let src = include_str!("../../tests/cases/parse/seed_p_a_p.irl");
    let (p, d, _) = parse(src);
    assert_eq!(codes_of(&d), vec!["W0001"; 4]);
    assert_eq!(p.name.name, "p_a_p");
    assert!(
        d.iter()
            .all(|d| d.fix.as_ref().is_some_and(|f| f.replacement == ":="))
    );
}

#[test]
fn datalist_recovers_per_group() {
    let src = "DATALIST d;\n POSE : a := ;\n INT : b := 2;\nENDDATALIST";
    let (list, d) = irl_syntax::parse_datalist(FileId(0), src);
    assert_eq!(codes_of(&d), vec!["E0010"]);
    assert_eq!(list.name.name, "d");
    assert!(list.groups.iter().any(|g| g.ty == GroupType::Error));
    assert!(
        list.groups
            .iter()
            .any(|g| g.items.iter().any(|i| i.name.name == "b"))
    );
    // a program is not a data list
    let (_, d) = irl_syntax::parse_datalist(FileId(0), "PROGRAM p; BEGIN ENDPROGRAM");
    assert!(has_errors(&d));
}

#[test]
fn deep_nesting_is_cut_off_with_one_error() {
    // 100,000 levels: without the depth limit, dropping or printing the tree would
    // exhaust the stack.
    let depth = 100_000;
    let src = format!(
        "PROGRAM t; BEGIN x := {}1{}; y := {}1; ENDPROGRAM",
        "(".repeat(depth),
        ")".repeat(depth),
        "- ".repeat(depth)
    );
    let (p, d, _) = parse(&src);
    assert_eq!(codes_of(&d), vec!["E0016"]);
    assert_eq!(p.body.len(), 2);
    assert!(!irl_syntax::dump(&p).is_empty());
}

#[test]
fn deeply_nested_truncated_blocks_give_up_quietly() {
    let src = format!("PROGRAM t; BEGIN {}", "IF a THEN ".repeat(200));
    let (_, d, _) = parse(&src);
    assert_eq!(codes_of(&d), vec!["E0011"]);
}

/// Blocks nested far beyond the limit are dropped whole, reported once, and the program
/// around them still parses; the tree stays shallow, so dropping or walking it is safe.
#[test]
fn blocks_nested_too_deeply_are_dropped_and_reported_once() {
    let deep = 20_000;
    let src = format!(
        "PROGRAM p;\nBEGIN\n{}HALT;\n{}\nPAUSE;\nENDPROGRAM\n",
        "IF TRUE THEN ".repeat(deep),
        "ENDIF; ".repeat(deep)
    );
    let (program, diags, _) = parse(&src);
    assert_eq!(codes_of(&diags), vec!["E0017"]);
    let dump = irl_syntax::dump(&program);
    assert!(dump.contains("pause"), "{}", &dump[..dump.len().min(400)]);
    // An unclosed deep nest ends the same way, without a crash.
    let open = format!(
        "PROGRAM p;\nBEGIN\n{}HALT;\nENDPROGRAM\n",
        "WHILE TRUE DO ".repeat(deep)
    );
    let (_, diags, _) = parse(&open);
    assert!(codes_of(&diags).contains(&"E0017"));
    // Type constructors chain without closers; the ones past the limit are dropped and
    // the declaration keeps its element type.
    let types = format!(
        "PROGRAM p;\nVAR {}INT : x;\nBEGIN\nHALT;\nENDPROGRAM\n",
        "ARRAY [1..2] OF LIST OF ".repeat(deep)
    );
    let (program, diags, _) = parse(&types);
    assert_eq!(codes_of(&diags), vec!["E0017"]);
    assert_eq!(program.body.len(), 1);
    // `WAIT FOR` opens no block: many of them in a row are not nesting.
    let waits = format!(
        "PROGRAM p;\nVAR INPUT BOOL : go AT 1;\nBEGIN\n{}ENDPROGRAM\n",
        "WAIT FOR go;\n".repeat(1000)
    );
    let (program, diags, _) = parse(&waits);
    assert!(diags.is_empty(), "{:?}", codes_of(&diags));
    assert_eq!(program.body.len(), 1000);
}
