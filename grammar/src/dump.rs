//! A compact, stable print of syntax trees for snapshots and debugging.
//!
//! One node per line, children indented by two spaces, each line `kind [details] @start..end`
//! (byte offsets). The format only changes when the tree changes: snapshot diffs show
//! exactly what a grammar change did. Expression ids are not printed (they follow from
//! the order of reductions and would make every snapshot churn).

use crate::ast::*;
use std::fmt::Write;

/// Print a program tree.
pub fn dump(program: &Program) -> String {
    let mut w = Dumper::default();
    w.line(&format!("program {}", program.name.name), program.span);
    w.nested(|w| {
        for d in &program.decls {
            w.decl(d);
        }
        w.block("begin", &program.body);
    });
    w.out
}

/// Print a data list tree.
pub fn dump_datalist(list: &DataList) -> String {
    let mut w = Dumper::default();
    w.line(&format!("datalist {}", list.name.name), list.span);
    w.nested(|w| {
        for g in &list.groups {
            w.group(g);
        }
    });
    w.out
}

#[derive(Default)]
struct Dumper {
    out: String,
    depth: usize,
}

fn at(span: irl_diagnostics::Span) -> String {
    format!("@{}..{}", span.start, span.end)
}

impl Dumper {
    fn line(&mut self, text: &str, span: irl_diagnostics::Span) {
        for _ in 0..self.depth {
            self.out.push_str("  ");
        }
        // Writing into a String cannot fail.
        let _ = writeln!(self.out, "{text} {}", at(span));
    }

    /// A line without a span (a grouping label such as `then` or `args`).
    fn label(&mut self, text: &str) {
        for _ in 0..self.depth {
            self.out.push_str("  ");
        }
        self.out.push_str(text);
        self.out.push('\n');
    }

    fn nested(&mut self, f: impl FnOnce(&mut Dumper)) {
        self.depth += 1;
        f(self);
        self.depth -= 1;
    }

    fn ident(&mut self, what: &str, i: &Ident) {
        self.line(&format!("{what} {}", i.name), i.span);
    }

    fn decl(&mut self, d: &Decl) {
        match d {
            Decl::Const(s) => self.section("const", s),
            Decl::Var(s) => self.section("var", s),
            Decl::Type(t) => {
                self.line("type-section", t.span);
                self.nested(|w| {
                    for td in &t.decls {
                        w.line(&format!("type-def {}", td.name.name), td.span);
                        w.nested(|w| w.ty(&td.ty));
                    }
                });
            }
            Decl::Routine(r) => self.routine(r),
            Decl::Error(span) => self.line("error-decl", *span),
        }
    }

    fn section(&mut self, kw: &str, s: &Section) {
        self.line(kw, s.span);
        self.nested(|w| {
            for g in &s.groups {
                w.group(g);
            }
        });
    }

    fn group(&mut self, g: &DeclGroup) {
        let dir = match g.direction.map(|d| d.kind) {
            Some(SignalDirection::Input) => " input",
            Some(SignalDirection::Output) => " output",
            None => "",
        };
        let kind = match &g.ty {
            GroupType::Given(_) => "group",
            GroupType::Continued => "group continued",
            GroupType::Error => "error-group",
        };
        self.line(&format!("{kind}{dir}"), g.span);
        self.nested(|w| {
            if let GroupType::Given(t) = &g.ty {
                w.ty(t);
            }
            for item in &g.items {
                w.line(&format!("item {}", item.name.name), item.span);
                w.nested(|w| {
                    if let Some(e) = &item.init {
                        w.label("init");
                        w.nested(|w| w.expr(e));
                    }
                    if let Some(e) = &item.port {
                        w.label("at");
                        w.nested(|w| w.expr(e));
                    }
                });
            }
        });
    }

    fn ty(&mut self, t: &TypeExpr) {
        match t {
            TypeExpr::Named(i) => self.ident("type", i),
            TypeExpr::Array { bounds, elem, span } => {
                self.line("array", *span);
                self.nested(|w| {
                    for b in bounds {
                        w.line("bound", b.span);
                        w.nested(|w| {
                            w.expr(&b.lo);
                            w.expr(&b.hi);
                        });
                    }
                    w.ty(elem);
                });
            }
            TypeExpr::Record { fields, span } => {
                self.line("record", *span);
                self.nested(|w| {
                    for f in fields {
                        let names: Vec<&str> = f.names.iter().map(|n| n.name.as_str()).collect();
                        w.line(&format!("fields {}", names.join(" ")), f.span);
                        w.nested(|w| w.ty(&f.ty));
                    }
                });
            }
            TypeExpr::List { elem, span } => {
                self.line("list", *span);
                self.nested(|w| w.ty(elem));
            }
            TypeExpr::Error(span) => self.line("error-type", *span),
        }
    }

    fn routine(&mut self, r: &Routine) {
        let kind = match r.kind {
            RoutineKind::Procedure => "procedure",
            RoutineKind::Function => "function",
        };
        self.line(&format!("{kind} {}", r.name.name), r.span);
        self.nested(|w| {
            for p in &r.params {
                let names: Vec<&str> = p.names.iter().map(|n| n.name.as_str()).collect();
                let by_ref = if p.by_ref { " var" } else { "" };
                w.line(&format!("params{by_ref} {}", names.join(" ")), p.span);
                w.nested(|w| w.ty(&p.ty));
            }
            if let Some(t) = &r.return_type {
                w.label("returns");
                w.nested(|w| w.ty(t));
            }
            for d in &r.decls {
                w.decl(d);
            }
            w.block("begin", &r.body);
        });
    }

    fn block(&mut self, name: &str, stmts: &[Stmt]) {
        self.label(name);
        self.nested(|w| {
            for s in stmts {
                w.stmt(s);
            }
        });
    }

    fn stmt(&mut self, s: &Stmt) {
        let span = s.span;
        match &s.kind {
            StmtKind::Empty => self.line("empty", span),
            StmtKind::Assign { target, value } => {
                self.line("assign", span);
                self.nested(|w| {
                    w.expr(target);
                    w.expr(value);
                });
            }
            StmtKind::Call { name, args } => {
                self.line(&format!("call {}", name.name), span);
                self.nested(|w| {
                    for a in args {
                        w.expr(a);
                    }
                });
            }
            StmtKind::If {
                cond,
                then_body,
                else_body,
            } => {
                self.line("if", span);
                self.nested(|w| {
                    w.expr(cond);
                    w.block("then", then_body);
                    if let Some(e) = else_body {
                        w.block("else", e);
                    }
                });
            }
            StmtKind::While { cond, body } => {
                self.line("while", span);
                self.nested(|w| {
                    w.expr(cond);
                    w.block("do", body);
                });
            }
            StmtKind::Repeat { body, cond } => {
                self.line("repeat", span);
                self.nested(|w| {
                    w.block("do", body);
                    w.label("until");
                    w.nested(|w| w.expr(cond));
                });
            }
            StmtKind::For {
                var,
                from,
                to,
                step,
                body,
            } => {
                self.line(&format!("for {}", var.name), span);
                self.nested(|w| {
                    w.expr(from);
                    w.expr(to);
                    if let Some(st) = step {
                        w.label("by");
                        w.nested(|w| w.expr(st));
                    }
                    w.block("do", body);
                });
            }
            StmtKind::Case {
                scrutinee,
                arms,
                else_body,
            } => {
                self.line("case", span);
                self.nested(|w| {
                    w.expr(scrutinee);
                    for arm in arms {
                        let labels: Vec<String> = arm.labels.iter().map(case_label).collect();
                        w.line(&format!("arm {}", labels.join(", ")), arm.span);
                        w.nested(|w| {
                            for s in &arm.body {
                                w.stmt(s);
                            }
                        });
                    }
                    if let Some(e) = else_body {
                        w.block("else", e);
                    }
                });
            }
            StmtKind::Label(l) => self.line(&format!("label {}", l.name), span),
            StmtKind::Goto(l) => self.line(&format!("goto {}", l.name), span),
            StmtKind::Return(v) => {
                self.line("return", span);
                if let Some(v) = v {
                    self.nested(|w| w.expr(v));
                }
            }
            StmtKind::Halt => self.line("halt", span),
            StmtKind::Pause => self.line("pause", span),
            StmtKind::WaitTime(e) => {
                self.line("wait-sec", span);
                self.nested(|w| w.expr(e));
            }
            StmtKind::WaitFor(e) => {
                self.line("wait-for", span);
                self.nested(|w| w.expr(e));
            }
            StmtKind::Move(m) => {
                let kind = match m.kind {
                    MotionKind::Ptp => "ptp",
                    MotionKind::Lin => "lin",
                    MotionKind::Circle => "circle",
                };
                let inc = if m.incremental { " inc" } else { "" };
                self.line(&format!("move{inc} {kind}"), span);
                self.nested(|w| {
                    if let Some(v) = &m.via {
                        w.label("via");
                        w.nested(|w| w.expr(v));
                    }
                    w.expr(&m.target);
                    for p in &m.params {
                        w.line(&format!("param {}", p.name.name), p.span);
                        w.nested(|w| w.expr(&p.value));
                    }
                });
            }
            StmtKind::Error => self.line("error-stmt", span),
        }
    }

    fn expr(&mut self, e: &Expr) {
        let span = e.span;
        match &e.kind {
            ExprKind::Int(v) => self.line(&format!("int {v}"), span),
            ExprKind::Real(v) => self.line(&format!("real {v:?}"), span),
            ExprKind::Str(s) => self.line(&format!("string {s:?}"), span),
            ExprKind::Char(c) => self.line(&format!("char {c:?}"), span),
            ExprKind::Bool(b) => self.line(&format!("bool {b}"), span),
            ExprKind::Name(i) => self.line(&format!("name {}", i.name), span),
            ExprKind::Field { base, field } => {
                self.line(&format!("field {}", field.name), span);
                self.nested(|w| w.expr(base));
            }
            ExprKind::Index { base, indices } => {
                self.line("index", span);
                self.nested(|w| {
                    w.expr(base);
                    for i in indices {
                        w.expr(i);
                    }
                });
            }
            ExprKind::Call { callee, args } => {
                self.line(&format!("call {}", callee.name), span);
                self.nested(|w| {
                    for a in args {
                        w.expr(a);
                    }
                });
            }
            ExprKind::Unary { op, operand } => {
                self.line(&format!("unary {}", op.as_str()), span);
                self.nested(|w| w.expr(operand));
            }
            ExprKind::Binary { op, lhs, rhs } => {
                self.line(&format!("binary {}", op.as_str()), span);
                self.nested(|w| {
                    w.expr(lhs);
                    w.expr(rhs);
                });
            }
            ExprKind::Paren(inner) => {
                self.line("paren", span);
                self.nested(|w| w.expr(inner));
            }
            ExprKind::Aggregate(items) => {
                self.line("aggregate", span);
                self.nested(|w| {
                    for i in items {
                        w.expr(i);
                    }
                });
            }
            ExprKind::Error => self.line("error-expr", span),
        }
    }
}

fn case_const(c: &CaseConst) -> String {
    let sign = if c.negated { "-" } else { "" };
    match c.lit {
        CaseLit::Int(v) => format!("{sign}{v}"),
        CaseLit::Char(ch) => format!("{sign}{ch:?}"),
        CaseLit::Error => format!("{sign}<error>"),
    }
}

fn case_label(l: &CaseLabel) -> String {
    match l {
        CaseLabel::Value(c) => case_const(c),
        CaseLabel::Range { lo, hi, .. } => format!("{}..{}", case_const(lo), case_const(hi)),
    }
}
