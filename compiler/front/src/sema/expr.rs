//! Typing of expressions: names, selections, operators, and the check of an expression
//! against the type its context expects (where the implicit conversions are recorded).

use super::Resolution;
use super::builtins::{SystemVar, SystemVarRules};
use super::checker::{Checker, Found};
use super::codes;
use super::symbols::{Predefined, SymbolId, SymbolKind};
use super::types::{Coercion, TypeId, TypeKind};
use irl_diagnostics::Diagnostic;
use irl_syntax::ast::{BinaryOp, Expr, ExprKind, Ident, SignalDirection, UnaryOp};

/// Why a designator is checked: what writing it means.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum WriteKind {
    /// The target of `:=`.
    Assign,
    /// A `VAR` argument (also READ's and OPEN's).
    VarArg,
}

/// The root of a designator, for the definite-assignment and usage facts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Root {
    Symbol(SymbolId),
    SystemVar(SystemVar),
    None,
}

/// Skip parentheses.
pub(super) fn strip_parens(e: &Expr) -> &Expr {
    let mut e = e;
    while let ExprKind::Paren(inner) = &e.kind {
        e = inner;
    }
    e
}

impl Checker {
    /// Type `e`. `hint` is the type the context expects: only aggregates use it (to take
    /// their type from the context); the caller checks compatibility.
    pub fn expr(&mut self, e: &Expr, hint: Option<TypeId>) -> TypeId {
        let ty = match &e.kind {
            ExprKind::Int(_) => TypeId::INT,
            ExprKind::Real(_) => TypeId::REAL,
            ExprKind::Str(_) => TypeId::STRING,
            ExprKind::Char(_) => TypeId::CHAR,
            ExprKind::Bool(_) => TypeId::BOOL,
            ExprKind::Name(n) => self.name_expr(e, n),
            ExprKind::Field { base, field } => {
                let bt = self.expr(base, None);
                self.field(e, bt, field)
            }
            ExprKind::Index { base, indices } => {
                let bt = self.expr(base, None);
                self.index(e, bt, indices)
            }
            ExprKind::Call { callee, args } => self.call_expr(e, callee, args),
            ExprKind::Unary { op, operand } => self.unary(*op, operand),
            ExprKind::Binary { op, lhs, rhs } => self.binary(e, *op, lhs, rhs),
            ExprKind::Paren(inner) => self.expr(inner, hint),
            ExprKind::Aggregate(elems) => self.aggregate(e, elems, hint, false),
            ExprKind::Error => TypeId::ERROR,
        };
        self.set_type(e, ty)
    }

    /// How `from` converts to `to`, including the number-as-ADD_JOINT rule.
    pub fn coerce(&self, from: TypeId, to: TypeId) -> Option<Coercion> {
        if let Some(c) = self.types.coercion(from, to) {
            return Some(c);
        }
        if to == TypeId::ADD_JOINT && self.types.is_numeric(from) {
            return Some(Coercion::ScalarToAddJoint);
        }
        None
    }

    pub fn set_coercion(&mut self, e: &Expr, c: Coercion) {
        if c != Coercion::None
            && let Some(i) = self.info_mut(e)
        {
            i.coercion = c;
        }
    }

    /// Type `e` where a value of type `want` is needed (`what` names the context).
    /// Records the conversion; reports a mismatch. True when `e` fits.
    pub fn expect(&mut self, e: &Expr, want: TypeId, what: &str) -> bool {
        let got = self.expr(e, Some(want));
        self.fit(e, got, want, what)
    }

    /// [`Checker::expect`] with a context name built only when a mismatch is reported.
    pub fn expect_lazy(&mut self, e: &Expr, want: TypeId, what: impl FnOnce() -> String) -> bool {
        let got = self.expr(e, Some(want));
        match self.coerce(got, want) {
            Some(c) => {
                self.set_coercion(e, c);
                true
            }
            None => {
                self.report_mismatch(e, got, want, &what());
                false
            }
        }
    }

    /// The compatibility half of [`Checker::expect`], for an already typed `e`.
    pub fn fit(&mut self, e: &Expr, got: TypeId, want: TypeId, what: &str) -> bool {
        match self.coerce(got, want) {
            Some(c) => {
                self.set_coercion(e, c);
                true
            }
            None => {
                self.report_mismatch(e, got, want, what);
                false
            }
        }
    }

    pub fn report_mismatch(&mut self, e: &Expr, got: TypeId, want: TypeId, what: &str) {
        if got.is_error() || want.is_error() {
            return;
        }
        let g = self.types.display(got);
        let w = self.types.display(want);
        let mut d = Diagnostic::error(
            codes::MISMATCH,
            format!("mismatched types: {what} must be {w}, found {g}"),
        )
        .with_primary(e.span, format!("expected {w}, found {g}"));
        d = match (got, want) {
            (TypeId::REAL, TypeId::INT) => {
                d.with_help("REAL never converts to INT implicitly: use ROUND(…) or TRUNC(…)")
            }
            (TypeId::INT, TypeId::BOOL) => d.with_help("compare the number, e.g. `x <> 0`"),
            (TypeId::VOID, _) => d.with_help("a procedure call has no value"),
            _ => d,
        };
        self.report(d);
    }

    /// Record a read of symbol `id` (usage count and definite assignment).
    pub fn note_read(&mut self, id: SymbolId, at: &Ident) {
        if let Some(r) = self.reads.get_mut(id.index()) {
            *r += 1;
        }
        if let Some(&slot) = self.body_flow.tracked.get(&id)
            && !self.def.is_set(slot)
            && self.body_flow.warned.insert(id)
        {
            let decl = self.symbol(id).map(|s| s.span);
            let mut d = Diagnostic::warning(
                codes::READ_BEFORE_ASSIGN,
                format!("`{}` may be read before it is assigned", at.name),
            )
            .with_primary(at.span, "read here, but not assigned on every path to here");
            if let Some(decl) = decl {
                d = d.with_secondary(decl, "declared without a value");
            }
            self.report(d.with_help("give it a value in its declaration or before this use"));
        }
    }

    /// Record a write of symbol `id`.
    pub fn note_write(&mut self, id: SymbolId) {
        if let Some(w) = self.writes.get_mut(id.index()) {
            *w += 1;
        }
        if let Some(&slot) = self.body_flow.tracked.get(&id) {
            self.def.set(slot);
        }
    }

    /// The type of `e` if it is a plain name of a declared value, found without
    /// recording a read (READ's optional FILE argument is told apart by it).
    pub fn peek_name_type(&self, e: &Expr) -> Option<TypeId> {
        let ExprKind::Name(n) = &strip_parens(e).kind else {
            return None;
        };
        match self.lookup(&n.key)? {
            Found::Symbol(id) => Some(self.symbol(id)?.value_type()),
            Found::Predefined(_) => None,
        }
    }

    fn set_resolution(&mut self, e: &Expr, r: Resolution) {
        if let Some(i) = self.info_mut(e) {
            i.resolution = r;
        }
    }

    fn name_expr(&mut self, e: &Expr, n: &Ident) -> TypeId {
        match self.lookup(&n.key) {
            Some(Found::Symbol(id)) => {
                let Some(sym) = self.symbol(id) else {
                    return TypeId::ERROR;
                };
                match &sym.kind {
                    SymbolKind::Variable { .. }
                    | SymbolKind::Param { .. }
                    | SymbolKind::Signal { .. }
                    | SymbolKind::Constant { .. }
                    | SymbolKind::DataItem { .. } => {
                        let ty = sym.value_type();
                        self.set_resolution(e, Resolution::Symbol(id));
                        self.note_read(id, n);
                        ty
                    }
                    SymbolKind::Routine(rid) => {
                        let rid = *rid;
                        self.routine_value(e, n, id, rid)
                    }
                    SymbolKind::Type(_) | SymbolKind::Label { .. } => {
                        let what = sym.describe();
                        let decl = sym.span;
                        self.report(
                            Diagnostic::error(
                                codes::NOT_A_VALUE,
                                format!("`{}` is a {what}, not a value", n.name),
                            )
                            .with_primary(n.span, "used as a value")
                            .with_secondary(decl, "declared here"),
                        );
                        TypeId::ERROR
                    }
                }
            }
            Some(Found::Predefined(Predefined::SystemVar(v))) => {
                self.set_resolution(e, Resolution::SystemVar(v));
                v.ty()
            }
            Some(Found::Predefined(Predefined::Builtin(b))) => {
                self.report(
                    Diagnostic::error(
                        codes::NOT_A_VALUE,
                        format!("`{}` is a predefined routine, not a value", n.name),
                    )
                    .with_primary(n.span, "used as a value")
                    .with_help(format!("call it: {}", b.describe())),
                );
                TypeId::ERROR
            }
            Some(Found::Predefined(Predefined::Type(_))) => {
                self.report(
                    Diagnostic::error(
                        codes::NOT_A_VALUE,
                        format!("`{}` is a type, not a value", n.name),
                    )
                    .with_primary(n.span, "used as a value")
                    .with_help(format!(
                        "build a value with `{}(…)` or an aggregate",
                        n.name
                    )),
                );
                TypeId::ERROR
            }
            None => {
                self.report_undeclared(n, "value", Checker::is_value);
                TypeId::ERROR
            }
        }
    }

    /// A routine named without parentheses: a call of a parameterless function.
    fn routine_value(
        &mut self,
        e: &Expr,
        n: &Ident,
        id: SymbolId,
        rid: super::symbols::RoutineId,
    ) -> TypeId {
        let Some(info) = self.routines.get(rid.index()) else {
            return TypeId::ERROR;
        };
        let (kind, result, arity) = (info.kind, info.result, info.params.len());
        if let Some(r) = self.reads.get_mut(id.index()) {
            *r += 1;
        }
        if kind == irl_syntax::ast::RoutineKind::Procedure {
            self.report_procedure_in_expr(n, id);
            return TypeId::ERROR;
        }
        if arity > 0 {
            self.report(
                Diagnostic::error(
                    codes::ARITY,
                    format!(
                        "function `{}` takes {arity} argument(s) but none were given",
                        n.name
                    ),
                )
                .with_primary(n.span, "called without arguments"),
            );
            return TypeId::ERROR;
        }
        self.set_resolution(e, Resolution::Routine(id));
        result
    }

    pub fn report_procedure_in_expr(&mut self, n: &Ident, id: SymbolId) {
        let decl = self.symbol(id).map(|s| s.span);
        let mut d = Diagnostic::error(
            codes::PROCEDURE_IN_EXPR,
            format!("procedure `{}` has no value", n.name),
        )
        .with_primary(n.span, "used in an expression")
        .with_help("call it as a statement, or declare it as a FUNCTION with a result type");
        if let Some(decl) = decl {
            d = d.with_secondary(decl, "declared as a procedure here");
        }
        self.report(d);
    }

    /// `base.field` where `base` has type `bt`.
    pub fn field(&mut self, e: &Expr, bt: TypeId, field: &Ident) -> TypeId {
        if bt.is_error() {
            return TypeId::ERROR;
        }
        if !self.types.is_record(bt) {
            let shown = self.types.display(bt);
            let mut d = Diagnostic::error(codes::NOT_RECORD, format!("type {shown} has no fields"))
                .with_primary(
                    field.span,
                    format!("`.{}` on a value of type {shown}", field.name),
                );
            if bt == TypeId::ORIENTATION {
                d = d.with_help(
                    "ORIENTATION is opaque: read it with QUATA…QUATD, VECTORN/O/A, ROTAXIS, ROTANGLE or ANGLEX/Y/Z",
                );
            }
            self.report(d);
            return TypeId::ERROR;
        }
        match self.types.field(bt, &field.name) {
            Some((i, ft)) => {
                self.set_resolution(e, Resolution::Field(i));
                ft
            }
            None => {
                let shown = self.types.display(bt);
                let names: Vec<&str> = self
                    .types
                    .fields(bt)
                    .iter()
                    .map(|f| f.name.as_str())
                    .collect();
                let mut d = Diagnostic::error(
                    codes::NO_FIELD,
                    format!("type {shown} has no field `{}`", field.name),
                )
                .with_primary(field.span, "unknown field");
                if let Some(s) = super::suggest::best(&field.name, names.iter().copied()) {
                    let s = s.to_string();
                    d = d.with_fix(format!("a similar field exists: `{s}`"), field.span, s);
                } else {
                    d = d.with_note(format!("the fields of {shown} are: {}", names.join(", ")));
                }
                self.report(d);
                TypeId::ERROR
            }
        }
    }

    /// `base[indices]` where `base` has type `bt`.
    pub fn index(&mut self, e: &Expr, bt: TypeId, indices: &[Expr]) -> TypeId {
        for i in indices {
            self.expect(i, TypeId::INT, "an index");
        }
        if bt.is_error() {
            return TypeId::ERROR;
        }
        let (dims, elem) = match self.kind(bt) {
            TypeKind::Array { dims, elem } => (Some(dims), elem),
            TypeKind::List { elem } => (None, elem),
            TypeKind::String => (None, TypeId::CHAR),
            _ => {
                let shown = self.types.display(bt);
                self.report(
                    Diagnostic::error(codes::INDEXING, format!("type {shown} cannot be indexed"))
                        .with_primary(e.span, "not an array, list or string"),
                );
                return TypeId::ERROR;
            }
        };
        let want = dims.as_ref().map_or(1, Vec::len);
        if indices.len() != want {
            let shown = self.types.display(bt);
            self.report(
                Diagnostic::error(
                    codes::INDEXING,
                    format!("{shown} takes {want} index(es), found {}", indices.len()),
                )
                .with_primary(e.span, "wrong number of indices"),
            );
            return TypeId::ERROR;
        }
        if let Some(dims) = dims {
            for (i, &(lo, hi)) in indices.iter().zip(&dims) {
                if let Some(super::value::Value::Int(v)) = self.fold_quiet(i)
                    && (v < lo || v > hi)
                {
                    self.report(
                        Diagnostic::error(
                            codes::INDEXING,
                            format!("index {v} is outside the bounds {lo}..{hi}"),
                        )
                        .with_primary(i.span, "out of bounds"),
                    );
                }
            }
        }
        elem
    }

    fn unary(&mut self, op: UnaryOp, operand: &Expr) -> TypeId {
        let t = self.expr(operand, None);
        if t.is_error() {
            return TypeId::ERROR;
        }
        let ok = match op {
            UnaryOp::Neg => self.types.is_numeric(t) || t == TypeId::POSITION,
            UnaryOp::Plus => self.types.is_numeric(t),
            UnaryOp::Not => t == TypeId::BOOL,
        };
        if ok {
            return t;
        }
        let shown = self.types.display(t);
        let want = match op {
            UnaryOp::Not => "BOOL",
            UnaryOp::Neg => "INT, REAL or POSITION",
            UnaryOp::Plus => "INT or REAL",
        };
        self.report(
            Diagnostic::error(
                codes::OPERATOR,
                format!("`{}` cannot be applied to {shown}", op.as_str()),
            )
            .with_primary(operand.span, format!("this is {shown}, expected {want}")),
        );
        TypeId::ERROR
    }

    fn binary(&mut self, e: &Expr, op: BinaryOp, lhs: &Expr, rhs: &Expr) -> TypeId {
        use BinaryOp::*;
        // An aggregate operand of a comparison or of `+`/`-` takes the other operand's type.
        let l_agg = matches!(strip_parens(lhs).kind, ExprKind::Aggregate(_));
        let r_agg = matches!(strip_parens(rhs).kind, ExprKind::Aggregate(_));
        let contextual = matches!(op, Eq | Ne | Add | Sub);
        let (lt, rt) = if contextual && l_agg && !r_agg {
            let rt = self.expr(rhs, None);
            (self.expr(lhs, Some(rt)), rt)
        } else if contextual && r_agg && !l_agg {
            let lt = self.expr(lhs, None);
            (lt, self.expr(rhs, Some(lt)))
        } else {
            (self.expr(lhs, None), self.expr(rhs, None))
        };
        if lt.is_error() || rt.is_error() {
            return TypeId::ERROR;
        }
        let num = |t: TypeId| t == TypeId::INT || t == TypeId::REAL;
        let result = match op {
            Add | Sub | Mul if num(lt) && num(rt) => {
                if lt == TypeId::INT && rt == TypeId::INT {
                    Some(TypeId::INT)
                } else {
                    self.widen(lhs, lt);
                    self.widen(rhs, rt);
                    Some(TypeId::REAL)
                }
            }
            Div if num(lt) && num(rt) => {
                self.widen(lhs, lt);
                self.widen(rhs, rt);
                Some(TypeId::REAL)
            }
            IntDiv | Mod if lt == TypeId::INT && rt == TypeId::INT => Some(TypeId::INT),
            Add | Sub if lt == TypeId::POSITION && rt == TypeId::POSITION => Some(TypeId::POSITION),
            Mul => match (lt, rt) {
                (TypeId::POSE, TypeId::POSE) => Some(TypeId::POSE),
                (TypeId::POSE, TypeId::POSITION) => Some(TypeId::POSITION),
                (TypeId::ORIENTATION, TypeId::ORIENTATION) => Some(TypeId::ORIENTATION),
                (TypeId::ORIENTATION, TypeId::POSITION) => Some(TypeId::POSITION),
                (TypeId::INT | TypeId::REAL, TypeId::POSITION) => {
                    self.widen(lhs, lt);
                    Some(TypeId::POSITION)
                }
                (TypeId::POSITION, TypeId::INT | TypeId::REAL) => {
                    self.widen(rhs, rt);
                    Some(TypeId::POSITION)
                }
                _ => None,
            },
            Eq | Ne | Lt | Le | Gt | Ge => self.comparison(op, lhs, lt, rhs, rt),
            And | Or | Xor if lt == TypeId::BOOL && rt == TypeId::BOOL => Some(TypeId::BOOL),
            _ => None,
        };
        match result {
            Some(t) => t,
            None => {
                let (l, r) = (self.types.display(lt), self.types.display(rt));
                let mut d = Diagnostic::error(
                    codes::OPERATOR,
                    format!("`{}` cannot be applied to {l} and {r}", op.as_str()),
                )
                .with_primary(e.span, format!("{l} {} {r}", op.as_str()))
                .with_secondary(lhs.span, format!("this is {l}"))
                .with_secondary(rhs.span, format!("this is {r}"));
                d = match op {
                    IntDiv | Mod => d.with_help("DIV and MOD take INT operands; use `/` for REAL"),
                    And | Or | Xor => d.with_help("AND, OR and XOR take BOOL operands"),
                    _ => d,
                };
                self.report(d);
                TypeId::ERROR
            }
        }
    }

    fn widen(&mut self, e: &Expr, t: TypeId) {
        if t == TypeId::INT {
            self.set_coercion(e, Coercion::IntToReal);
        }
    }

    fn comparison(
        &mut self,
        op: BinaryOp,
        lhs: &Expr,
        lt: TypeId,
        rhs: &Expr,
        rt: TypeId,
    ) -> Option<TypeId> {
        let num = |t: TypeId| t == TypeId::INT || t == TypeId::REAL;
        let text = |t: TypeId| t == TypeId::CHAR || t == TypeId::STRING;
        let equality = matches!(op, BinaryOp::Eq | BinaryOp::Ne);
        if num(lt) && num(rt) {
            if lt != rt {
                self.widen(lhs, lt);
                self.widen(rhs, rt);
            }
            return Some(TypeId::BOOL);
        }
        if text(lt) && text(rt) {
            if lt != rt {
                // CHAR against STRING compares as strings.
                if lt == TypeId::CHAR {
                    self.set_coercion(lhs, Coercion::CharToString);
                }
                if rt == TypeId::CHAR {
                    self.set_coercion(rhs, Coercion::CharToString);
                }
            }
            return Some(TypeId::BOOL);
        }
        // `=` and `<>` compare any two values of one type (records, arrays, BOOL …)
        // except files, orientations and paths.
        if equality && lt == rt && !matches!(lt, TypeId::FILE | TypeId::PATH | TypeId::VOID) {
            return Some(TypeId::BOOL);
        }
        None
    }

    /// Check a designator (the target of `:=`, a VAR argument): returns its type and its
    /// root. Reports what cannot be written. Does not mark the root as assigned: the
    /// caller does that after checking the value (so `x := x + 1` reads `x` first).
    pub fn designator(&mut self, e: &Expr, how: WriteKind) -> (TypeId, Root) {
        match &e.kind {
            ExprKind::Name(n) => {
                let (ty, root) = self.designator_root(e, n, how);
                (self.set_type(e, ty), root)
            }
            ExprKind::Field { base, field } => {
                let (bt, root) = self.designator(base, how);
                let t = self.field(e, bt, field);
                (self.set_type(e, t), root)
            }
            ExprKind::Index { base, indices } => {
                let (bt, root) = self.designator(base, how);
                let t = self.index(e, bt, indices);
                (self.set_type(e, t), root)
            }
            ExprKind::Error => (TypeId::ERROR, Root::None),
            _ => {
                self.expr(e, None);
                let msg = match how {
                    WriteKind::Assign => "cannot assign to this expression",
                    WriteKind::VarArg => "a VAR parameter needs a variable",
                };
                self.report(
                    Diagnostic::error(
                        if how == WriteKind::Assign {
                            codes::NOT_ASSIGNABLE
                        } else {
                            codes::VAR_ARGUMENT
                        },
                        msg,
                    )
                    .with_primary(e.span, "not a variable, field or element")
                    .with_help("pass a variable, a field of one or an element of one"),
                );
                (TypeId::ERROR, Root::None)
            }
        }
    }

    fn designator_root(&mut self, e: &Expr, n: &Ident, how: WriteKind) -> (TypeId, Root) {
        match self.lookup(&n.key) {
            Some(Found::Symbol(id)) => {
                let Some(sym) = self.symbol(id) else {
                    return (TypeId::ERROR, Root::None);
                };
                let (ty, decl, what) = (sym.value_type(), sym.span, sym.describe());
                match &sym.kind {
                    SymbolKind::Variable { .. }
                    | SymbolKind::Param { .. }
                    | SymbolKind::DataItem { .. } => {
                        self.set_resolution(e, Resolution::Symbol(id));
                        if how == WriteKind::VarArg
                            && let Some(r) = self.reads.get_mut(id.index())
                        {
                            *r += 1;
                        }
                        (ty, Root::Symbol(id))
                    }
                    SymbolKind::Signal { direction, .. } => {
                        let direction = *direction;
                        self.set_resolution(e, Resolution::Symbol(id));
                        if direction == SignalDirection::Input {
                            self.report(
                                Diagnostic::error(
                                    codes::WRITE_INPUT,
                                    format!("cannot write to input signal `{}`", n.name),
                                )
                                .with_primary(n.span, "written here")
                                .with_secondary(decl, "declared as an INPUT here")
                                .with_help("inputs are read from the controller; declare an OUTPUT to set a signal"),
                            );
                            (TypeId::ERROR, Root::None)
                        } else if how == WriteKind::VarArg {
                            self.report(
                                Diagnostic::error(
                                    codes::VAR_ARGUMENT,
                                    format!(
                                        "signal `{}` cannot be passed as a VAR argument",
                                        n.name
                                    ),
                                )
                                .with_primary(n.span, "a signal is not a variable")
                                .with_help("copy it into a variable first"),
                            );
                            (TypeId::ERROR, Root::None)
                        } else {
                            (ty, Root::Symbol(id))
                        }
                    }
                    SymbolKind::Constant { .. } => {
                        self.set_resolution(e, Resolution::Symbol(id));
                        self.report(
                            Diagnostic::error(
                                codes::ASSIGN_CONST,
                                format!("cannot assign to constant `{}`", n.name),
                            )
                            .with_primary(n.span, "assigned here")
                            .with_secondary(decl, "declared as a constant here")
                            .with_help("declare it in a VAR section to change it"),
                        );
                        (TypeId::ERROR, Root::None)
                    }
                    _ => {
                        self.report(
                            Diagnostic::error(
                                codes::NOT_ASSIGNABLE,
                                format!("cannot assign to {what} `{}`", n.name),
                            )
                            .with_primary(n.span, "not a variable")
                            .with_secondary(decl, "declared here"),
                        );
                        (TypeId::ERROR, Root::None)
                    }
                }
            }
            Some(Found::Predefined(Predefined::SystemVar(v))) => {
                self.set_resolution(e, Resolution::SystemVar(v));
                if !v.is_writable() {
                    self.report(
                        Diagnostic::error(
                            codes::ASSIGN_READ_ONLY,
                            format!("system variable `{}` is read-only", n.name),
                        )
                        .with_primary(n.span, "written here")
                        .with_note("it reports the robot's state; move the robot to change it"),
                    );
                    return (TypeId::ERROR, Root::None);
                }
                if how == WriteKind::VarArg {
                    self.report(
                        Diagnostic::error(
                            codes::VAR_ARGUMENT,
                            format!(
                                "system variable `{}` cannot be passed as a VAR argument",
                                n.name
                            ),
                        )
                        .with_primary(n.span, "not a variable"),
                    );
                    return (TypeId::ERROR, Root::None);
                }
                (v.ty(), Root::SystemVar(v))
            }
            Some(Found::Predefined(_)) => {
                self.report(
                    Diagnostic::error(
                        codes::NOT_ASSIGNABLE,
                        format!("cannot assign to predefined `{}`", n.name),
                    )
                    .with_primary(n.span, "not a variable"),
                );
                (TypeId::ERROR, Root::None)
            }
            None => {
                self.report_undeclared(n, "value", Checker::is_value);
                (TypeId::ERROR, Root::None)
            }
        }
    }
}
