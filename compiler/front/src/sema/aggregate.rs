//! Aggregates `(a, b, …)` and type constructors `T(a, b, …)`: typed from their context,
//! or by the default rules when there is none.
//!
//! Default rules (no context): three numbers make a POSITION; n numbers (n = main axes,
//! n ≠ 3) a MAIN_JOINT; (POSITION, ORIENTATION) a POSE; (MAIN_JOINT, ADD_JOINT) or
//! (n numbers, ADD_JOINT) a JOINT; a tuple of motion targets a path. Under `MOVE PTP`
//! (the `joint_hint`), n numbers make a JOINT.

use super::AggregateForm;
use super::checker::Checker;
use super::codes;
use super::expr::strip_parens;
use super::types::{Coercion, TypeId, TypeKind};
use irl_diagnostics::Diagnostic;
use irl_syntax::ast::{Expr, ExprKind};

impl Checker {
    fn set_form(&mut self, e: &Expr, form: AggregateForm) {
        if let Some(i) = self.info_mut(e) {
            i.form = Some(form);
        }
    }

    /// Type the aggregate `e` with elements `elems`, in the context `hint`.
    pub fn aggregate(
        &mut self,
        e: &Expr,
        elems: &[Expr],
        hint: Option<TypeId>,
        joint_hint: bool,
    ) -> TypeId {
        match hint {
            Some(t) if !t.is_error() && t != TypeId::PATH => self.build(e, elems, t, false),
            _ => self.infer(e, elems, joint_hint),
        }
    }

    /// Build a value of type `t` from `elems` (an aggregate in context, or a constructor).
    pub fn build(&mut self, e: &Expr, elems: &[Expr], t: TypeId, constructor: bool) -> TypeId {
        match self.kind(t) {
            TypeKind::Record { fields, .. } => {
                if t == TypeId::JOINT && self.try_flat_joint(e, elems) {
                    return t;
                }
                if t == TypeId::ADD_JOINT && constructor && elems.len() == 1 && fields.len() != 1 {
                    self.set_form(e, AggregateForm::Broadcast);
                    if let Some(x) = elems.first() {
                        self.expect(x, TypeId::REAL, "an ADD_JOINT value");
                    }
                    return t;
                }
                if elems.len() != fields.len() {
                    let shown = self.types.display(t);
                    let names: Vec<&str> = fields.iter().map(|f| f.name.as_str()).collect();
                    self.report(
                        Diagnostic::error(
                            codes::AGGREGATE,
                            format!(
                                "{shown} has {} field(s) but {} value(s) were given",
                                fields.len(),
                                elems.len()
                            ),
                        )
                        .with_primary(e.span, format!("expected {} value(s)", fields.len()))
                        .with_note(format!("the fields of {shown} are: {}", names.join(", "))),
                    );
                    self.check_loose(elems);
                    return TypeId::ERROR;
                }
                self.set_form(e, AggregateForm::Fields);
                for (x, f) in elems.iter().zip(&fields) {
                    self.expect_lazy(x, f.ty, || format!("field `{}`", f.name));
                }
                t
            }
            TypeKind::Array { dims, elem } => {
                let (lo, hi) = dims.first().copied().unwrap_or((1, 0));
                let n = usize::try_from(hi.saturating_sub(lo).saturating_add(1)).unwrap_or(0);
                let sub = if dims.len() > 1 {
                    self.types.array(dims[1..].to_vec(), elem)
                } else {
                    elem
                };
                if elems.len() != n {
                    let shown = self.types.display(t);
                    self.report(
                        Diagnostic::error(
                            codes::AGGREGATE,
                            format!("{shown} has {n} element(s) but {} were given", elems.len()),
                        )
                        .with_primary(e.span, format!("expected {n} value(s)")),
                    );
                    self.check_loose(elems);
                    return TypeId::ERROR;
                }
                self.set_form(e, AggregateForm::Elements);
                for x in elems {
                    self.expect(x, sub, "an array element");
                }
                t
            }
            TypeKind::List { elem } => {
                self.set_form(e, AggregateForm::Elements);
                for x in elems {
                    self.expect(x, elem, "a list element");
                }
                t
            }
            _ if constructor => {
                let shown = self.types.display(t);
                self.report(
                    Diagnostic::error(
                        codes::NOT_CALLABLE,
                        format!("type {shown} has no constructor"),
                    )
                    .with_primary(e.span, "not a record, array or list type")
                    .with_help(match t {
                        TypeId::REAL => "convert an INT with FLOAT(…)",
                        TypeId::INT => "convert a REAL with ROUND(…) or TRUNC(…)",
                        TypeId::ORIENTATION => "build an ORIENTATION with ORIZYX(…), ORIQUAT(…) …",
                        _ => "write a value of the type directly",
                    }),
                );
                self.check_loose(elems);
                TypeId::ERROR
            }
            _ => {
                // The context wants a scalar: type the aggregate on its own and let the
                // caller report the mismatch.
                self.infer(e, elems, false)
            }
        }
    }

    /// A JOINT written flat: n numbers (and an ADD_JOINT). False when the elements do
    /// not have that shape (then the per-field form is tried).
    fn try_flat_joint(&mut self, e: &Expr, elems: &[Expr]) -> bool {
        let n = self.types.main_axes();
        let first_is_agg = elems
            .first()
            .is_some_and(|x| matches!(strip_parens(x).kind, ExprKind::Aggregate(_)));
        if elems.len() == 2 && first_is_agg {
            return false;
        }
        let with_add = if elems.len() == n + 1 {
            true
        } else if elems.len() == n && !(elems.len() == 2 && n == 2 && first_is_agg) {
            false
        } else {
            return false;
        };
        self.set_form(e, AggregateForm::FlatJoint { with_add });
        for (i, x) in elems.iter().enumerate() {
            if i < n {
                self.expect(x, TypeId::REAL, "a joint value");
            } else {
                self.expect(x, TypeId::ADD_JOINT, "the additional axes");
            }
        }
        true
    }

    /// Type elements without a context (after a shape error), skipping nested aggregates
    /// so one mistake makes one diagnostic.
    pub fn check_loose(&mut self, elems: &[Expr]) {
        for x in elems {
            if !matches!(strip_parens(x).kind, ExprKind::Aggregate(_)) {
                self.expr(x, None);
            }
        }
    }

    /// Type `x` with no context but the MOVE PTP hint (n numbers make a JOINT).
    pub fn expr_joint_hint(&mut self, x: &Expr) -> TypeId {
        let t = match &x.kind {
            ExprKind::Paren(inner) => self.expr_joint_hint(inner),
            ExprKind::Aggregate(elems) => self.aggregate(x, elems, None, true),
            _ => return self.expr(x, None),
        };
        self.set_type(x, t)
    }

    /// The default rules.
    fn infer(&mut self, e: &Expr, elems: &[Expr], joint_hint: bool) -> TypeId {
        // Under MOVE PTP the hint reaches nested aggregates too (a path of joint tuples).
        let tys: Vec<TypeId> = elems
            .iter()
            .map(|x| {
                if joint_hint {
                    self.expr_joint_hint(x)
                } else {
                    self.expr(x, None)
                }
            })
            .collect();
        if tys.iter().any(|t| t.is_error()) {
            return TypeId::ERROR;
        }
        let n = self.types.main_axes();
        let numeric = |t: &TypeId| *t == TypeId::INT || *t == TypeId::REAL;
        let all_numeric = tys.iter().all(numeric);
        let widen_all = |c: &mut Checker, xs: &[Expr], ts: &[TypeId]| {
            for (x, t) in xs.iter().zip(ts) {
                if *t == TypeId::INT {
                    c.set_coercion(x, Coercion::IntToReal);
                }
            }
        };
        if joint_hint && n != 3 && all_numeric && tys.len() == n {
            widen_all(self, elems, &tys);
            self.set_form(e, AggregateForm::FlatJoint { with_add: false });
            return TypeId::JOINT;
        }
        if all_numeric && tys.len() == 3 {
            widen_all(self, elems, &tys);
            self.set_form(e, AggregateForm::Fields);
            return TypeId::POSITION;
        }
        if all_numeric && tys.len() == n {
            widen_all(self, elems, &tys);
            self.set_form(e, AggregateForm::Fields);
            return TypeId::MAIN_JOINT;
        }
        if tys == [TypeId::POSITION, TypeId::ORIENTATION] {
            self.set_form(e, AggregateForm::Fields);
            return TypeId::POSE;
        }
        if tys == [TypeId::MAIN_JOINT, TypeId::ADD_JOINT] {
            self.set_form(e, AggregateForm::Fields);
            return TypeId::JOINT;
        }
        if tys.len() == n + 1
            && tys[..n].iter().all(numeric)
            && tys.last() == Some(&TypeId::ADD_JOINT)
        {
            widen_all(self, &elems[..n], &tys[..n]);
            self.set_form(e, AggregateForm::FlatJoint { with_add: true });
            return TypeId::JOINT;
        }
        if !tys.is_empty() && tys.iter().all(|t| self.types.is_single_target(*t)) {
            self.set_form(e, AggregateForm::Path);
            return TypeId::PATH;
        }
        let shown: Vec<String> = tys.iter().map(|t| self.types.display(*t)).collect();
        self.report(
            Diagnostic::error(
                codes::AGGREGATE,
                format!("cannot tell the type of the aggregate ({})", shown.join(", ")),
            )
            .with_primary(e.span, "no type from the context, and no default rule fits")
            .with_help(
                "use it where a typed variable or parameter gives its type, or write a constructor such as POSE(…)",
            )
            .with_note(
                "without context: 3 numbers make a POSITION, (POSITION, ORIENTATION) a POSE, (numbers…, ADD_JOINT) a JOINT, motion targets a path",
            ),
        );
        TypeId::ERROR
    }
}
