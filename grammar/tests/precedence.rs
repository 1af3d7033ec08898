//! Expression precedence and associativity, checked by printing parsed expressions
//! fully parenthesised.

use irl_diagnostics::{FileId, has_errors};
use irl_syntax::ast::*;

fn show(e: &Expr) -> String {
    match &e.kind {
        ExprKind::Int(v) => v.to_string(),
        ExprKind::Real(v) => format!("{v:?}"),
        ExprKind::Bool(b) => b.to_string().to_uppercase(),
        ExprKind::Str(s) => format!("{s:?}"),
        ExprKind::Char(c) => format!("'{c}'"),
        ExprKind::Name(i) => i.name.clone(),
        ExprKind::Field { base, field } => format!("{}.{}", show(base), field.name),
        ExprKind::Index { base, indices } => {
            let ix: Vec<String> = indices.iter().map(show).collect();
            format!("{}[{}]", show(base), ix.join(", "))
        }
        ExprKind::Call { callee, args } => {
            let a: Vec<String> = args.iter().map(show).collect();
            format!("{}({})", callee.name, a.join(", "))
        }
        ExprKind::Unary { op, operand } => match op {
            UnaryOp::Not => format!("(NOT {})", show(operand)),
            _ => format!("({}{})", op.as_str(), show(operand)),
        },
        ExprKind::Binary { op, lhs, rhs } => {
            format!("({} {} {})", show(lhs), op.as_str(), show(rhs))
        }
        ExprKind::Paren(inner) => show(inner),
        ExprKind::Aggregate(items) => {
            let a: Vec<String> = items.iter().map(show).collect();
            format!("<{}>", a.join(", "))
        }
        ExprKind::Error => "?".into(),
    }
}

/// Parse `x := src;` and show the assigned value.
fn parse(src: &str) -> String {
    let text = format!("PROGRAM t; BEGIN x := {src}; ENDPROGRAM");
    let (p, diags) = irl_syntax::parse_program(FileId(0), &text);
    assert!(!has_errors(&diags), "{src}: {diags:#?}");
    match p.body.first().map(|s| &s.kind) {
        Some(StmtKind::Assign { value, .. }) => show(value),
        other => panic!("{src}: not an assignment: {other:?}"),
    }
}

#[test]
fn multiplicative_binds_tighter_than_additive() {
    assert_eq!(parse("1 + 2 * 3"), "(1 + (2 * 3))");
    assert_eq!(
        parse("a - b / c DIV d MOD e"),
        "(a - (((b / c) DIV d) MOD e))"
    );
    assert_eq!(parse("(1 + 2) * 3"), "((1 + 2) * 3)");
}

#[test]
fn binary_operators_associate_left() {
    assert_eq!(parse("a - b - c"), "((a - b) - c)");
    assert_eq!(parse("a / b / c"), "((a / b) / c)");
    assert_eq!(parse("a OR b OR c"), "((a OR b) OR c)");
    assert_eq!(parse("a AND b AND c"), "((a AND b) AND c)");
    assert_eq!(parse("a XOR b XOR c"), "((a XOR b) XOR c)");
}

#[test]
fn unary_binds_tightest() {
    assert_eq!(parse("-a * b"), "((-a) * b)");
    assert_eq!(parse("- - a"), "(-(-a))");
    assert_eq!(parse("+a - -b"), "((+a) - (-b))");
    assert_eq!(parse("NOT a AND b"), "((NOT a) AND b)");
    assert_eq!(parse("NOT a = b"), "((NOT a) = b)");
    assert_eq!(parse("-a.b[1]"), "(-a.b[1])");
}

#[test]
fn comparisons_bind_tighter_than_boolean_operators() {
    assert_eq!(parse("a <> b AND c <> d"), "((a <> b) AND (c <> d))");
    assert_eq!(
        parse("a + 1 < b * 2 OR c = d"),
        "(((a + 1) < (b * 2)) OR (c = d))"
    );
    assert_eq!(parse("a <= b XOR c >= d"), "((a <= b) XOR (c >= d))");
}

#[test]
fn and_binds_tighter_than_xor_tighter_than_or() {
    assert_eq!(parse("a OR b XOR c AND d"), "(a OR (b XOR (c AND d)))");
    assert_eq!(parse("a AND b OR c AND d"), "((a AND b) OR (c AND d))");
    assert_eq!(parse("a XOR b OR c"), "((a XOR b) OR c)");
}

#[test]
fn comparisons_do_not_chain() {
    let (_, diags) =
        irl_syntax::parse_program(FileId(0), "PROGRAM t; BEGIN x := 1 < a < 3; ENDPROGRAM");
    assert_eq!(diags.len(), 1, "{diags:#?}");
    assert_eq!(diags[0].code, irl_syntax::codes::E0010);
}

#[test]
fn postfix_and_aggregates() {
    assert_eq!(parse("VECTORA(o).Z"), "VECTORA(o).Z");
    assert_eq!(parse("m[i, j + 1][k].f"), "m[i, (j + 1)][k].f");
    assert_eq!(
        parse("((1.0, 2.0, 3.0), ORIZYX(a, b, c))"),
        "<<1.0, 2.0, 3.0>, ORIZYX(a, b, c)>"
    );
    assert_eq!(parse("(a)"), "a");
    assert_eq!(parse("f() + g(1)"), "(f() + g(1))");
}
