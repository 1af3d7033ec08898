//! MOVE statements: targets, paths, incremental offsets and motion parameters.
//!
//! Decisions: a JOINT target (or a path holding one) is only valid under `MOVE PTP`; LIN
//! and CIRCLE interpolate in Cartesian space, so a JOINT there is an error with the help
//! "use MOVE PTP for a JOINT target". `MOVE INC` takes one POSITION or POSE offset (or a
//! JOINT offset under PTP), never a path or a ROBTARGET. CIRCLE takes one via point and
//! one target. Literal (constant) parameter values are range-checked.

use super::builtins::MotionParam;
use super::checker::Checker;
use super::codes;
use super::expr::strip_parens;
use super::types::{Coercion, TypeId, TypeKind};
use super::value::Value;
use irl_diagnostics::{Diagnostic, Span};
use irl_syntax::ast::{self, Expr, ExprKind, MotionKind, MoveStmt};
use std::collections::HashMap;

impl Checker {
    pub fn move_stmt(&mut self, m: &MoveStmt) {
        let ptp = m.kind == MotionKind::Ptp;
        if let Some(via) = &m.via {
            let t = self.target_type(via, ptp);
            self.check_single(via, t, m.kind, "a CIRCLE via point");
        }
        let t = self.target_type(&m.target, ptp);
        if m.incremental {
            self.check_offset(&m.target, t, m.kind);
        } else if m.kind == MotionKind::Circle {
            self.check_single(&m.target, t, m.kind, "a CIRCLE target");
        } else {
            self.check_target(&m.target, t, m.kind);
        }
        self.motion_params(&m.params);
    }

    fn target_type(&mut self, e: &Expr, ptp: bool) -> TypeId {
        if matches!(strip_parens(e).kind, ExprKind::Aggregate(_)) {
            if ptp {
                self.expr_joint_hint(e)
            } else {
                self.expr(e, None)
            }
        } else {
            self.expr(e, None)
        }
    }

    fn report_joint_not_ptp(&mut self, e: &Expr, kind: MotionKind) {
        let k = if kind == MotionKind::Lin {
            "LIN"
        } else {
            "CIRCLE"
        };
        self.report(
            Diagnostic::error(
                codes::JOINT_NOT_PTP,
                format!("a JOINT target cannot be reached by a {k} motion"),
            )
            .with_primary(e.span, "this is a JOINT")
            .with_help("use MOVE PTP for a JOINT target")
            .with_note(format!(
                "{k} moves in a Cartesian path; a JOINT gives axis values"
            )),
        );
    }

    fn report_bad_target(&mut self, e: &Expr, t: TypeId, what: &str, allowed: &str) {
        let shown = self.types.display(t);
        self.report(
            Diagnostic::error(codes::MOTION_TARGET, format!("{shown} cannot be {what}"))
                .with_primary(e.span, format!("this is {shown}"))
                .with_note(format!("{what} is {allowed}")),
        );
    }

    /// One point: POSITION, POSE, ROBTARGET, or JOINT under PTP.
    fn check_single(&mut self, e: &Expr, t: TypeId, kind: MotionKind, what: &str) {
        if t.is_error() {
            return;
        }
        if t == TypeId::JOINT {
            if kind != MotionKind::Ptp {
                self.report_joint_not_ptp(e, kind);
            }
            return;
        }
        if !self.types.is_single_target(t) {
            self.report_bad_target(e, t, what, "a POSITION, POSE or ROBTARGET");
        }
    }

    /// A target of PTP or LIN: one point or a path.
    fn check_target(&mut self, e: &Expr, t: TypeId, kind: MotionKind) {
        if t.is_error() {
            return;
        }
        if t == TypeId::PATH {
            if let ExprKind::Aggregate(elems) = &strip_parens(e).kind {
                for x in elems {
                    let xt = self.info(x).ty;
                    self.check_single(x, xt, kind, "a path point");
                }
            }
            return;
        }
        let elem = match self.kind(t) {
            TypeKind::Array { dims, elem } if dims.len() == 1 => Some(elem),
            TypeKind::List { elem } => Some(elem),
            _ => None,
        };
        match elem {
            Some(el) if el == TypeId::JOINT => {
                if kind != MotionKind::Ptp {
                    self.report_joint_not_ptp(e, kind);
                }
            }
            Some(el) if self.types.is_single_target(el) => {}
            _ => self.check_single(e, t, kind, "a motion target"),
        }
    }

    /// The offset of MOVE INC.
    fn check_offset(&mut self, e: &Expr, t: TypeId, kind: MotionKind) {
        match t {
            TypeId::ERROR | TypeId::POSITION | TypeId::POSE => {}
            TypeId::JOINT if kind == MotionKind::Ptp => {}
            TypeId::JOINT => self.report_joint_not_ptp(e, kind),
            _ => self.report_bad_target(
                e,
                t,
                "a MOVE INC offset",
                "one POSITION or POSE (or a JOINT under PTP)",
            ),
        }
    }

    fn motion_params(&mut self, params: &[ast::MotionParam]) {
        let mut seen: HashMap<MotionParam, Span> = HashMap::new();
        for p in params {
            let Some(mp) = MotionParam::lookup(&p.name.name) else {
                let names = MotionParam::ALL.iter().map(|m| m.name());
                let mut d = Diagnostic::error(
                    codes::UNKNOWN_MOTION_PARAM,
                    format!("unknown motion parameter `{}`", p.name.name),
                )
                .with_primary(p.name.span, "not a motion parameter");
                d = match super::suggest::best(&p.name.name, names) {
                    Some(s) => d.with_fix(format!("did you mean `{s}`?"), p.name.span, s),
                    None => d.with_help(
                        "motion parameters are SPEED, SPEED_ORI, SPEED_PTP, ACC, ACC_PTP, C_PTP, C_CP, TIME, TOOL, BASE",
                    ),
                };
                self.report(d);
                self.expr(&p.value, None);
                continue;
            };
            if let Some(first) = seen.get(&mp) {
                self.report(
                    Diagnostic::error(
                        codes::DUPLICATE_MOTION_PARAM,
                        format!("motion parameter {} is given twice", mp.name()),
                    )
                    .with_primary(p.name.span, "given again here")
                    .with_secondary(*first, "first given here")
                    .with_help("give each parameter once"),
                );
            } else {
                seen.insert(mp, p.name.span);
            }
            let want = mp.ty();
            let ok = if want == TypeId::AXIS_REALS {
                let t = self.expr(&p.value, Some(want));
                if self.types.is_numeric(t) {
                    self.set_coercion(&p.value, Coercion::ScalarToAxes);
                    true
                } else {
                    self.fit(&p.value, t, want, &format!("{} ({})", mp.name(), mp.unit()))
                }
            } else {
                self.expect_lazy(&p.value, want, || format!("{} ({})", mp.name(), mp.unit()))
            };
            if ok {
                self.check_param_range(mp, &p.value);
            }
        }
    }

    fn check_param_range(&mut self, mp: MotionParam, value: &Expr) {
        let Some(range) = mp.range() else { return };
        let values: Vec<f64> = match self.fold_quiet(value) {
            Some(Value::Array(vs)) => vs.iter().filter_map(Value::as_real).collect(),
            Some(v) => v.as_real().into_iter().collect(),
            None => return,
        };
        if let Some(bad) = values.into_iter().find(|v| !range.contains(*v)) {
            self.report(
                Diagnostic::error(
                    codes::MOTION_PARAM_RANGE,
                    format!("{} = {bad} is out of range", mp.name()),
                )
                .with_primary(
                    value.span,
                    format!("must be {} ({})", range.describe(), mp.unit()),
                ),
            );
        }
    }
}
