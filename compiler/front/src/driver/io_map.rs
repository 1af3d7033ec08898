//! Cross-check of the program's signal declarations against the specification's I/O map.
//!
//! A signal is declared in a program-level `VAR` group with `INPUT`/`OUTPUT` and `AT port`.
//! When the specification maps ports of that direction explicitly, every declared port
//! should be among them (W0501: it would silently get a default name such as `di3`, which
//! a RAPID controller does not know), and the signal's IRL type must fit the mapped kind
//! (E0504: `BOOL` = digital, `INT` = group, `REAL` = analog). Types and ports sema rejects
//! (non-literal ports, other types) are left to sema.

use super::codes;
use crate::spec::{Direction, SignalKind, SystemSpec};
use irl_diagnostics::Diagnostic;
use irl_syntax::ast;

/// Diagnostics for the signals of `program` against `spec`'s I/O map.
pub fn check_signals(program: &ast::Program, spec: &SystemSpec) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    for decl in &program.decls {
        let ast::Decl::Var(section) = decl else {
            continue;
        };
        // A continuation group (`again at 2;`) keeps the previous group's type and direction.
        let mut current: Option<(Option<ast::SignalDirection>, Option<SignalKind>)> = None;
        for group in &section.groups {
            match &group.ty {
                ast::GroupType::Given(ty) => {
                    current = Some((group.direction.map(|d| d.kind), kind_of(ty)));
                }
                ast::GroupType::Continued => {}
                ast::GroupType::Error => current = None,
            }
            let Some((Some(direction), Some(kind))) = current else {
                continue;
            };
            for item in &group.items {
                let Some(port_expr) = &item.port else {
                    continue;
                };
                let ast::ExprKind::Int(port) = port_expr.kind else {
                    continue;
                };
                let Ok(port) = u32::try_from(port) else {
                    continue;
                };
                check_one(spec, direction, kind, port, item, port_expr, &mut out);
            }
        }
    }
    out
}

fn check_one(
    spec: &SystemSpec,
    direction: ast::SignalDirection,
    kind: SignalKind,
    port: u32,
    item: &ast::DeclItem,
    port_expr: &ast::Expr,
    out: &mut Vec<Diagnostic>,
) {
    let (dir, list, word) = match direction {
        ast::SignalDirection::Input => (Direction::Input, &spec.inputs, "input"),
        ast::SignalDirection::Output => (Direction::Output, &spec.outputs, "output"),
    };
    match spec.mapping(dir, port) {
        Some(m) if m.kind != kind => out.push(
            Diagnostic::error(
                codes::SIGNAL_KIND_MISMATCH,
                format!(
                    "{word} `{}` is a {} signal but the specification maps {word} {port} as {}",
                    item.name.name,
                    kind.as_str(),
                    m.kind.as_str()
                ),
            )
            .with_primary(
                port_expr.span,
                format!("{word} {port} is `{}` ({})", m.signal, m.kind.as_str()),
            )
            .with_secondary(item.name.span, "declared here")
            .with_note("BOOL signals are digital, INT signals groups, REAL signals analog")
            .with_help("change the signal's type or the port's `kind` in the specification"),
        ),
        Some(_) => {}
        None if !list.is_empty() => out.push(
            Diagnostic::warning(
                codes::UNMAPPED_PORT,
                format!(
                    "{word} port {port} of `{}` is not in the specification's I/O map",
                    item.name.name
                ),
            )
            .with_primary(port_expr.span, "no controller signal for this port")
            .with_note(format!(
                "it gets the default name `{}`, which the controller may not have",
                spec.signal_name(dir, port, kind)
            ))
            .with_help(format!(
                "add an `[[{word}s]]` entry with `port = {port}` to the specification"
            )),
        ),
        None => {}
    }
}

/// The signal kind of a declared type, when it is one of the three signal types.
fn kind_of(ty: &ast::TypeExpr) -> Option<SignalKind> {
    match ty {
        ast::TypeExpr::Named(i) if i.is("BOOL") => Some(SignalKind::Digital),
        ast::TypeExpr::Named(i) if i.is("INT") => Some(SignalKind::Group),
        ast::TypeExpr::Named(i) if i.is("REAL") => Some(SignalKind::Analog),
        _ => None,
    }
}
