//! Helpers shared by the integration tests: paths into the repository and a walk over
//! every expression of a tree.

#![allow(dead_code)] // each test binary uses a different subset

use irl_syntax::ast::*;
use std::path::PathBuf;

/// The repository root (the workspace folder holding `grammar/`).
pub fn repo_root() -> PathBuf {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    here.parent().map(PathBuf::from).unwrap_or(here)
}

/// The files of `tests/cases/<sub>` with one of `exts`, sorted by name.
pub fn case_files(sub: &str, exts: &[&str]) -> Vec<PathBuf> {
    let dir = repo_root().join("tests/cases").join(sub);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.extension()
                .and_then(|x| x.to_str())
                .is_some_and(|x| exts.contains(&x))
        })
        .collect();
    files.sort();
    files
}

/// Call `f` on every expression of a program (designators and nested ones included).
pub fn each_expr_in_program(p: &Program, f: &mut dyn FnMut(&Expr)) {
    for d in &p.decls {
        decl(d, f);
    }
    stmts(&p.body, f);
}

/// Call `f` on every expression of a data list.
pub fn each_expr_in_datalist(d: &DataList, f: &mut dyn FnMut(&Expr)) {
    for g in &d.groups {
        group(g, f);
    }
}

fn decl(d: &Decl, f: &mut dyn FnMut(&Expr)) {
    match d {
        Decl::Const(s) | Decl::Var(s) => s.groups.iter().for_each(|g| group(g, f)),
        Decl::Type(t) => t.decls.iter().for_each(|t| ty(&t.ty, f)),
        Decl::Routine(r) => {
            for p in &r.params {
                ty(&p.ty, f);
            }
            if let Some(t) = &r.return_type {
                ty(t, f);
            }
            r.decls.iter().for_each(|d| decl(d, f));
            stmts(&r.body, f);
        }
        _ => {}
    }
}

fn group(g: &DeclGroup, f: &mut dyn FnMut(&Expr)) {
    if let GroupType::Given(t) = &g.ty {
        ty(t, f);
    }
    for i in &g.items {
        i.init.iter().chain(&i.port).for_each(|e| expr(e, f));
    }
}

fn ty(t: &TypeExpr, f: &mut dyn FnMut(&Expr)) {
    match t {
        TypeExpr::Array { bounds, elem, .. } => {
            for b in bounds {
                expr(&b.lo, f);
                expr(&b.hi, f);
            }
            ty(elem, f);
        }
        TypeExpr::Record { fields, .. } => fields.iter().for_each(|g| ty(&g.ty, f)),
        TypeExpr::List { elem, .. } => ty(elem, f),
        TypeExpr::Named(_) | TypeExpr::Error(_) => {}
    }
}

fn stmts(ss: &[Stmt], f: &mut dyn FnMut(&Expr)) {
    for s in ss {
        stmt(s, f);
    }
}

fn stmt(s: &Stmt, f: &mut dyn FnMut(&Expr)) {
    match &s.kind {
        StmtKind::Assign { target, value } => {
            expr(target, f);
            expr(value, f);
        }
        StmtKind::Call { args, .. } => args.iter().for_each(|e| expr(e, f)),
        StmtKind::If {
            cond,
            then_body,
            else_body,
        } => {
            expr(cond, f);
            stmts(then_body, f);
            if let Some(e) = else_body {
                stmts(e, f);
            }
        }
        StmtKind::While { cond, body } | StmtKind::Repeat { body, cond } => {
            expr(cond, f);
            stmts(body, f);
        }
        StmtKind::For {
            from,
            to,
            step,
            body,
            ..
        } => {
            expr(from, f);
            expr(to, f);
            step.iter().for_each(|e| expr(e, f));
            stmts(body, f);
        }
        StmtKind::Case {
            scrutinee,
            arms,
            else_body,
        } => {
            expr(scrutinee, f);
            arms.iter().for_each(|a| stmts(&a.body, f));
            if let Some(e) = else_body {
                stmts(e, f);
            }
        }
        StmtKind::Return(Some(e)) | StmtKind::WaitTime(e) | StmtKind::WaitFor(e) => expr(e, f),
        StmtKind::Move(m) => {
            m.via.iter().for_each(|e| expr(e, f));
            expr(&m.target, f);
            m.params.iter().for_each(|p| expr(&p.value, f));
        }
        _ => {}
    }
}

fn expr(e: &Expr, f: &mut dyn FnMut(&Expr)) {
    f(e);
    match &e.kind {
        ExprKind::Field { base, .. } => expr(base, f),
        ExprKind::Index { base, indices } => {
            expr(base, f);
            indices.iter().for_each(|i| expr(i, f));
        }
        ExprKind::Call { args, .. } | ExprKind::Aggregate(args) => {
            args.iter().for_each(|a| expr(a, f))
        }
        ExprKind::Unary { operand, .. } | ExprKind::Paren(operand) => expr(operand, f),
        ExprKind::Binary { lhs, rhs, .. } => {
            expr(lhs, f);
            expr(rhs, f);
        }
        _ => {}
    }
}

/// Check the expression invariants: ids unique and below `count`, children inside
/// their parent's span.
pub fn check_exprs(count: u32, walk: impl FnOnce(&mut dyn FnMut(&Expr))) {
    let mut seen = vec![false; count as usize];
    walk(&mut |e: &Expr| {
        let i = e.id.index();
        assert!(i < seen.len(), "id {i} >= expr_count {count}");
        assert!(!seen[i], "id {i} used twice");
        seen[i] = true;
        let inside = |c: &Expr| c.span.start >= e.span.start && c.span.end <= e.span.end;
        match &e.kind {
            ExprKind::Binary { lhs, rhs, .. } => assert!(inside(lhs) && inside(rhs)),
            ExprKind::Unary { operand, .. } | ExprKind::Paren(operand) => {
                assert!(inside(operand))
            }
            ExprKind::Field { base, .. } => assert!(inside(base)),
            ExprKind::Aggregate(items) | ExprKind::Call { args: items, .. } => {
                assert!(items.iter().all(inside))
            }
            _ => {}
        }
    });
}
