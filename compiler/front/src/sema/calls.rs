//! Calls: user procedures and functions, predefined routines, type constructors.
//!
//! Decision: a function called as a statement is allowed with a warning (W0104): its
//! result is discarded. A procedure in an expression is an error (E0123).

use super::builtins::{Builtin, Signature};
use super::checker::{Checker, Found};
use super::codes;
use super::expr::{WriteKind, strip_parens};
use super::symbols::{Predefined, SymbolId, SymbolKind};
use super::types::TypeId;
use super::{Callee, NameRef, Resolution};
use irl_diagnostics::{Diagnostic, Span};
use irl_syntax::ast::{Expr, ExprKind, Ident, RoutineKind};

/// A routine's kind, result type and (type, by-reference) of each parameter.
type RoutineShape = (RoutineKind, TypeId, Vec<(TypeId, bool)>);

/// What a callee name denotes.
enum Target {
    Routine(SymbolId),
    Builtin(Builtin),
    Type(TypeId),
    NotCallable(Option<Span>, &'static str, bool),
    Unknown,
}

impl Checker {
    fn call_target(&self, name: &Ident) -> Target {
        match self.lookup(&name.key) {
            Some(Found::Symbol(id)) => match self.symbol(id).map(|s| (&s.kind, s.span)) {
                Some((SymbolKind::Routine(_), _)) => Target::Routine(id),
                Some((SymbolKind::Type(t), _)) => Target::Type(*t),
                Some((_, span)) => {
                    let s = self.symbol(id);
                    let what = s.map_or("name", |s| s.describe());
                    let indexable = s.is_some_and(|s| self.types.element(s.value_type()).is_some());
                    Target::NotCallable(Some(span), what, indexable)
                }
                None => Target::Unknown,
            },
            Some(Found::Predefined(Predefined::Builtin(b))) => Target::Builtin(b),
            Some(Found::Predefined(Predefined::Type(t))) => Target::Type(t),
            Some(Found::Predefined(Predefined::SystemVar(_))) => {
                Target::NotCallable(None, "system variable", true)
            }
            None => Target::Unknown,
        }
    }

    fn report_not_callable(&mut self, name: &Ident, decl: Option<Span>, what: &str, index: bool) {
        let mut d = Diagnostic::error(
            codes::NOT_CALLABLE,
            format!("`{}` is a {what}, not a routine", name.name),
        )
        .with_primary(name.span, "called here");
        if let Some(decl) = decl {
            d = d.with_secondary(decl, "declared here");
        }
        if index {
            d = d.with_help("index an array with brackets: `a[i]`");
        }
        self.report(d);
    }

    fn routine_info(&self, id: SymbolId) -> Option<RoutineShape> {
        let SymbolKind::Routine(rid) = self.symbol(id)?.kind else {
            return None;
        };
        let info = self.routines.get(rid.index())?;
        let params = info
            .params
            .iter()
            .filter_map(|p| match self.symbol(*p)?.kind {
                SymbolKind::Param { ty, by_ref, .. } => Some((ty, by_ref)),
                _ => None,
            })
            .collect();
        Some((info.kind, info.result, params))
    }

    /// `callee(args)` in an expression.
    pub fn call_expr(&mut self, e: &Expr, callee: &Ident, args: &[Expr]) -> TypeId {
        match self.call_target(callee) {
            Target::Routine(id) => {
                if let Some(r) = self.reads.get_mut(id.index()) {
                    *r += 1;
                }
                let Some((kind, result, params)) = self.routine_info(id) else {
                    return TypeId::ERROR;
                };
                self.user_args(callee, id, &params, args, e.span);
                if kind == RoutineKind::Procedure {
                    self.report_procedure_in_expr(callee, id);
                    return TypeId::ERROR;
                }
                if let Some(i) = self.info_mut(e) {
                    i.resolution = Resolution::Routine(id);
                }
                result
            }
            Target::Builtin(b) => {
                if let Some(i) = self.info_mut(e) {
                    i.resolution = Resolution::Builtin(b);
                }
                let t = self.builtin_args(b, callee, args, e.span);
                if b.is_procedure() {
                    self.report(
                        Diagnostic::error(
                            codes::PROCEDURE_IN_EXPR,
                            format!("predefined procedure `{}` has no value", callee.name),
                        )
                        .with_primary(callee.span, "used in an expression")
                        .with_help("call it as a statement"),
                    );
                    return TypeId::ERROR;
                }
                t
            }
            Target::Type(t) => {
                if let Some(i) = self.info_mut(e) {
                    i.resolution = Resolution::Constructor(t);
                }
                if t.is_error() {
                    self.check_loose(args);
                    return TypeId::ERROR;
                }
                self.build(e, args, t, true)
            }
            Target::NotCallable(decl, what, index) => {
                self.report_not_callable(callee, decl, what, index);
                self.check_loose(args);
                TypeId::ERROR
            }
            Target::Unknown => {
                self.report_undeclared(callee, "function", Checker::is_callable);
                self.check_loose(args);
                TypeId::ERROR
            }
        }
    }

    /// `name(args);` as a statement.
    pub fn call_stmt(&mut self, name: &Ident, args: &[Expr], span: Span) {
        match self.call_target(name) {
            Target::Routine(id) => {
                if let Some(r) = self.reads.get_mut(id.index()) {
                    *r += 1;
                }
                self.names
                    .insert(name.span, NameRef::Call(Callee::Routine(id)));
                let Some((kind, _, params)) = self.routine_info(id) else {
                    return;
                };
                self.user_args(name, id, &params, args, span);
                if kind == RoutineKind::Function {
                    self.warn_discarded(name);
                }
            }
            Target::Builtin(b) => {
                self.names
                    .insert(name.span, NameRef::Call(Callee::Builtin(b)));
                self.builtin_args(b, name, args, span);
                if !b.is_procedure() {
                    self.warn_discarded(name);
                }
            }
            Target::Type(_) => {
                self.report(
                    Diagnostic::error(
                        codes::NOT_CALLABLE,
                        format!(
                            "`{}` is a type: a constructor is not a statement",
                            name.name
                        ),
                    )
                    .with_primary(name.span, "used as a statement"),
                );
                self.check_loose(args);
            }
            Target::NotCallable(decl, what, index) => {
                self.report_not_callable(name, decl, what, index);
                self.check_loose(args);
            }
            Target::Unknown => {
                self.report_undeclared(name, "procedure", Checker::is_callable);
                self.check_loose(args);
            }
        }
    }

    fn warn_discarded(&mut self, name: &Ident) {
        self.report(
            Diagnostic::warning(
                codes::DISCARDED_RESULT,
                format!("the result of function `{}` is discarded", name.name),
            )
            .with_primary(name.span, "called as a statement")
            .with_help("assign the result to a variable, or make it a PROCEDURE"),
        );
    }

    fn report_arity(
        &mut self,
        name: &Ident,
        want: &str,
        got: usize,
        span: Span,
        decl: Option<Span>,
    ) {
        let mut d = Diagnostic::error(
            codes::ARITY,
            format!(
                "`{}` takes {want} argument(s) but {got} were given",
                name.name
            ),
        )
        .with_primary(span, format!("{got} argument(s)"));
        if let Some(decl) = decl {
            d = d.with_secondary(decl, "declared here");
        }
        self.report(d);
    }

    fn user_args(
        &mut self,
        name: &Ident,
        id: SymbolId,
        params: &[(TypeId, bool)],
        args: &[Expr],
        span: Span,
    ) {
        if params.len() != args.len() {
            let decl = self.symbol(id).map(|s| s.span);
            self.report_arity(name, &params.len().to_string(), args.len(), span, decl);
            self.check_loose(args);
            return;
        }
        for (i, (a, &(ty, by_ref))) in args.iter().zip(params).enumerate() {
            if by_ref {
                self.var_arg(a, ty);
            } else {
                self.expect_lazy(a, ty, || format!("argument {}", i + 1));
            }
        }
    }

    /// A VAR argument: a writable designator of exactly the parameter's type.
    pub fn var_arg(&mut self, a: &Expr, want: TypeId) {
        let (got, root) = self.designator(a, WriteKind::VarArg);
        self.mark_assigned(root);
        if got.is_error() || want.is_error() || got == want {
            return;
        }
        let (g, w) = (self.types.display(got), self.types.display(want));
        self.report(
            Diagnostic::error(
                codes::VAR_ARGUMENT,
                format!(
                    "a VAR parameter of type {w} needs a variable of exactly that type, found {g}"
                ),
            )
            .with_primary(a.span, format!("this is {g}"))
            .with_help(
                "no conversion happens through VAR: declare the variable with the parameter's type",
            ),
        );
    }

    /// Check the arguments of a predefined routine; returns its result type.
    fn builtin_args(&mut self, b: Builtin, name: &Ident, args: &[Expr], span: Span) -> TypeId {
        let arity = |c: &mut Checker, want: usize| -> bool {
            if args.len() == want {
                true
            } else {
                c.report_arity(name, &want.to_string(), args.len(), span, None);
                c.check_loose(args);
                false
            }
        };
        match b.signature() {
            Signature::Fixed(ps, ret) => {
                if !arity(self, ps.len()) {
                    return ret;
                }
                for (i, (a, &p)) in args.iter().zip(ps).enumerate() {
                    self.expect_lazy(a, p, || format!("argument {} of {}", i + 1, b.name()));
                }
                ret
            }
            Signature::Abs | Signature::Inv => {
                if !arity(self, 1) {
                    return TypeId::ERROR;
                }
                let Some(a) = args.first() else {
                    return TypeId::ERROR;
                };
                let t = self.expr(a, None);
                let ok = match b.signature() {
                    Signature::Abs => matches!(t, TypeId::INT | TypeId::REAL),
                    _ => matches!(t, TypeId::POSE | TypeId::ORIENTATION),
                };
                if t.is_error() || ok {
                    return t;
                }
                let shown = self.types.display(t);
                self.report(
                    Diagnostic::error(
                        codes::MISMATCH,
                        format!("mismatched types: {} cannot take {shown}", b.name()),
                    )
                    .with_primary(a.span, format!("this is {shown}"))
                    .with_help(format!("it takes {}", b.describe())),
                );
                TypeId::ERROR
            }
            Signature::Eof => {
                if arity(self, 1)
                    && let Some(a) = args.first()
                {
                    self.expect(a, TypeId::FILE, "the argument of EOF");
                }
                TypeId::BOOL
            }
            Signature::Close => {
                if arity(self, 1)
                    && let Some(a) = args.first()
                {
                    self.var_arg(a, TypeId::FILE);
                }
                TypeId::VOID
            }
            Signature::Open => {
                if !arity(self, 3) {
                    return TypeId::VOID;
                }
                if let [f, file_name, mode] = args {
                    self.var_arg(f, TypeId::FILE);
                    self.expect(file_name, TypeId::STRING, "the file name");
                    if self.expect(mode, TypeId::STRING, "the file mode") {
                        self.check_open_mode(mode);
                    }
                }
                TypeId::VOID
            }
            Signature::Write => {
                let mut rest = args;
                if let Some(first) = args.first() {
                    let t = self.expr(first, None);
                    if t == TypeId::FILE {
                        rest = &args[1..];
                    } else {
                        self.check_printable(first, t);
                        rest = &args[1..];
                    }
                }
                for a in rest {
                    let t = self.expr(a, None);
                    self.check_printable(a, t);
                }
                TypeId::VOID
            }
            Signature::Read => {
                let mut rest = args;
                if let Some(first) = args.first()
                    && self.peek_name_type(first) == Some(TypeId::FILE)
                {
                    // A FILE first argument is read from, not written.
                    self.expr(first, None);
                    rest = &args[1..];
                }
                if rest.is_empty() {
                    self.report_arity(name, "at least one variable", 0, span, None);
                }
                for a in rest {
                    let (t, root) = self.designator(a, WriteKind::VarArg);
                    self.mark_assigned(root);
                    if !t.is_error()
                        && !matches!(
                            t,
                            TypeId::BOOL
                                | TypeId::INT
                                | TypeId::REAL
                                | TypeId::CHAR
                                | TypeId::STRING
                        )
                    {
                        let shown = self.types.display(t);
                        self.report(
                            Diagnostic::error(
                                codes::MISMATCH,
                                format!("mismatched types: READ cannot read a {shown}"),
                            )
                            .with_primary(a.span, format!("this is {shown}"))
                            .with_help("READ reads BOOL, INT, REAL, CHAR and STRING variables"),
                        );
                    }
                }
                TypeId::VOID
            }
        }
    }

    fn check_printable(&mut self, a: &Expr, t: TypeId) {
        if matches!(t, TypeId::FILE | TypeId::VOID | TypeId::PATH) {
            let shown = self.types.display(t);
            self.report(
                Diagnostic::error(
                    codes::MISMATCH,
                    format!("mismatched types: cannot write a {shown}"),
                )
                .with_primary(a.span, format!("this is {shown}"))
                .with_help("a FILE argument goes first: WRITE(f, values…)"),
            );
        }
    }

    fn check_open_mode(&mut self, mode: &Expr) {
        if let ExprKind::Str(s) = &strip_parens(mode).kind
            && !matches!(s.as_str(), "r" | "w" | "a")
        {
            let fix = match s.to_ascii_lowercase().as_str() {
                "r" | "read" => Some("\"r\""),
                "w" | "write" => Some("\"w\""),
                "a" | "append" => Some("\"a\""),
                _ => None,
            };
            let mut d = Diagnostic::error(codes::OPEN_MODE, format!("unknown file mode \"{s}\""))
                .with_primary(mode.span, "not \"r\", \"w\" or \"a\"");
            d = match fix {
                Some(f) => d.with_fix(format!("write {f}"), mode.span, f),
                None => d.with_help("use \"r\" (read), \"w\" (write) or \"a\" (append)"),
            };
            self.report(d);
        }
    }
}
