//! The Rust API for building modules (used by the lowering, the tests and the bench).
//!
//! ```
//! use irl_ir::*;
//! let mut mb = ModuleBuilder::new("demo");
//! mb.system_vars();
//! let mut rb = mb.routine("demo", RoutineKind::Main, &[]);
//! let t = rb.binary(BinOp::AddI, Literal::Int(1).into(), Literal::Int(2).into());
//! let c = rb.binary(BinOp::Cmp(CmpOp::Gt, CmpClass::Int), t.into(), Literal::Int(0).into());
//! rb.if_else(c.into(), |rb| rb.emit(Inst::Halt), |_| {});
//! rb.finish();
//! let module = mb.finish();
//! assert!(validate(&module).is_ok());
//! ```
//!
//! Invariants: a [`RoutineBuilder`] writes its routine back into the module on
//! [`RoutineBuilder::finish`]; nested blocks opened by the closure helpers are always
//! closed (the closure returns before the structured instruction is emitted).

use crate::arena::{Handle, NO_SPAN};
use crate::inst::{Block, CaseArm, Inst, Operand, Place, SrcLoc};
use crate::module::*;
use crate::types::{Dim, Field, Type, builtin};
use irl_diagnostics::Span;

/// Builds a [`Module`].
#[derive(Debug)]
pub struct ModuleBuilder {
    module: Module,
}

impl ModuleBuilder {
    pub fn new(name: impl Into<String>) -> ModuleBuilder {
        ModuleBuilder {
            module: Module::new(name),
        }
    }

    /// The module built so far (types, declarations).
    pub fn module(&self) -> &Module {
        &self.module
    }

    pub fn spec_mut(&mut self) -> &mut SystemSpec {
        &mut self.module.spec
    }

    /// Record the name of an IRL source file that locations refer to.
    pub fn source(&mut self, file: u32, name: impl Into<String>) {
        self.module.sources.push(SourceName {
            file,
            name: name.into(),
        });
    }

    pub fn intern(&mut self, ty: Type) -> Handle<Type> {
        self.module.intern(ty, NO_SPAN)
    }

    pub fn array(&mut self, elem: Handle<Type>, dims: &[(i64, i64)]) -> Handle<Type> {
        let dims = dims.iter().map(|&(lo, hi)| Dim { lo, hi }).collect();
        self.intern(Type::Array { elem, dims })
    }

    pub fn list(&mut self, elem: Handle<Type>) -> Handle<Type> {
        self.intern(Type::List { elem })
    }

    pub fn record(&mut self, name: &str, fields: &[(&str, Handle<Type>)]) -> Handle<Type> {
        let fields = fields
            .iter()
            .map(|(n, t)| Field {
                name: n.to_string(),
                ty: *t,
            })
            .collect();
        self.intern(Type::Record {
            name: name.into(),
            fields,
        })
    }

    /// An anonymous or named constant.
    pub fn constant(
        &mut self,
        name: Option<&str>,
        ty: Handle<Type>,
        value: ConstValue,
    ) -> Handle<Constant> {
        let c = Constant {
            name: name.map(str::to_string),
            ty,
            value,
            data_item: false,
        };
        self.module.constants.append(c, NO_SPAN)
    }

    /// A value of the program's data list.
    pub fn data_item(
        &mut self,
        name: &str,
        ty: Handle<Type>,
        value: ConstValue,
        span: Span,
    ) -> Handle<Constant> {
        let c = Constant {
            name: Some(name.into()),
            ty,
            value,
            data_item: true,
        };
        self.module.constants.append(c, span)
    }

    pub fn variable(
        &mut self,
        name: &str,
        ty: Handle<Type>,
        init: Option<ConstValue>,
    ) -> Handle<Global> {
        let g = Global {
            name: name.into(),
            ty,
            kind: GlobalKind::Variable { init },
        };
        self.module.globals.append(g, NO_SPAN)
    }

    pub fn signal(
        &mut self,
        name: &str,
        ty: Handle<Type>,
        direction: Direction,
        port: u32,
    ) -> Handle<Global> {
        let controller_name = self
            .module
            .spec
            .io
            .iter()
            .find(|m| m.direction == direction && m.port == port)
            .map(|m| m.name.clone());
        let g = Global {
            name: name.into(),
            ty,
            kind: GlobalKind::Signal(Signal {
                direction,
                port,
                controller_name,
            }),
        };
        self.module.globals.append(g, NO_SPAN)
    }

    /// The type a system variable has under the current specification.
    pub fn system_var_type(&mut self, var: SystemVar) -> Handle<Type> {
        match var {
            SystemVar::Speed
            | SystemVar::SpeedOri
            | SystemVar::Acc
            | SystemVar::CPtp
            | SystemVar::CCp => builtin::REAL,
            SystemVar::SpeedPtp | SystemVar::AccPtp => {
                let n = i64::from(self.module.spec.main_axes + self.module.spec.add_axes);
                self.array(builtin::REAL, &[(1, n)])
            }
            SystemVar::Tool | SystemVar::Base => builtin::POSE,
            SystemVar::RobtargetAct => builtin::ROBTARGET,
            SystemVar::JointAct => builtin::JOINT,
        }
    }

    /// Declare every system variable, initialised from the specification (set the
    /// specification first). Returns them in [`SystemVar::ALL`] order.
    pub fn system_vars(&mut self) -> Vec<Handle<Global>> {
        let d = self.module.spec.defaults.clone();
        let arr =
            |v: &[f64]| ConstValue::Aggregate(v.iter().map(|x| ConstValue::Real(*x)).collect());
        SystemVar::ALL
            .into_iter()
            .map(|var| {
                let ty = self.system_var_type(var);
                let init = match var {
                    SystemVar::Speed => Some(ConstValue::Real(d.speed)),
                    SystemVar::SpeedOri => Some(ConstValue::Real(d.speed_ori)),
                    SystemVar::SpeedPtp => Some(arr(&d.speed_ptp)),
                    SystemVar::Acc => Some(ConstValue::Real(d.acc)),
                    SystemVar::AccPtp => Some(arr(&d.acc_ptp)),
                    SystemVar::CPtp => Some(ConstValue::Real(d.c_ptp)),
                    SystemVar::CCp => Some(ConstValue::Real(d.c_cp)),
                    SystemVar::Tool => Some(d.tool.clone()),
                    SystemVar::Base => Some(d.base.clone()),
                    SystemVar::RobtargetAct | SystemVar::JointAct => None,
                };
                let g = Global {
                    name: var.name().into(),
                    ty,
                    kind: GlobalKind::System { var, init },
                };
                self.module.globals.append(g, NO_SPAN)
            })
            .collect()
    }

    /// The motion parameters a move has when the program gives none: each one the `R_…`
    /// system variable (declared with [`ModuleBuilder::system_vars`]), read at the move.
    /// `None` when a system variable is missing. Override fields for explicit `WITH`
    /// parameters.
    pub fn default_motion_params(&self) -> Option<crate::inst::MotionParams> {
        let g = |v: SystemVar| -> Option<Operand> {
            self.module.global_by_name(v.name()).map(Operand::from)
        };
        Some(crate::inst::MotionParams {
            speed: g(SystemVar::Speed)?,
            speed_ori: g(SystemVar::SpeedOri)?,
            speed_ptp: g(SystemVar::SpeedPtp)?,
            acc: g(SystemVar::Acc)?,
            acc_ptp: g(SystemVar::AccPtp)?,
            c_ptp: g(SystemVar::CPtp)?,
            c_cp: g(SystemVar::CCp)?,
            time: None,
            tool: g(SystemVar::Tool)?,
            base: g(SystemVar::Base)?,
        })
    }

    /// Declare a routine (its signature) so that calls may refer to it before its body
    /// is built.
    pub fn declare(
        &mut self,
        name: &str,
        kind: RoutineKind,
        params: &[(&str, Handle<Type>, PassMode)],
    ) -> Handle<Routine> {
        let mut r = Routine::new(name, kind);
        for (n, t, m) in params {
            r.params.append(
                Param {
                    name: n.to_string(),
                    ty: *t,
                    mode: *m,
                },
                NO_SPAN,
            );
        }
        self.module.routines.append(r, NO_SPAN)
    }

    /// Build the body of a declared routine. An unknown handle gets a fresh routine.
    pub fn body(&mut self, handle: Handle<Routine>) -> RoutineBuilder<'_> {
        let routine = match self.module.routines.get_mut(handle) {
            Some(r) => std::mem::replace(r, Routine::new("", RoutineKind::Procedure)),
            None => Routine::new("", RoutineKind::Procedure),
        };
        RoutineBuilder {
            module: &mut self.module,
            handle,
            routine,
            blocks: vec![Block::new()],
            loc: None,
            span: NO_SPAN,
        }
    }

    /// Declare a routine and build its body.
    pub fn routine(
        &mut self,
        name: &str,
        kind: RoutineKind,
        params: &[(&str, Handle<Type>, PassMode)],
    ) -> RoutineBuilder<'_> {
        let h = self.declare(name, kind, params);
        self.body(h)
    }

    pub fn finish(self) -> Module {
        self.module
    }
}

/// A closure that builds one block of a structured instruction.
pub type BlockFn<'f, 'm> = Box<dyn FnOnce(&mut RoutineBuilder<'m>) + 'f>;

/// Builds one routine's body with block scopes.
#[derive(Debug)]
pub struct RoutineBuilder<'m> {
    module: &'m mut Module,
    handle: Handle<Routine>,
    routine: Routine,
    /// The open blocks; the last is where `emit` appends. Never empty.
    blocks: Vec<Block>,
    loc: Option<SrcLoc>,
    span: Span,
}

impl<'m> RoutineBuilder<'m> {
    pub fn module(&mut self) -> &mut Module {
        self.module
    }

    pub fn handle(&self) -> Handle<Routine> {
        self.handle
    }

    /// The `i`-th parameter.
    pub fn param(&self, i: usize) -> Handle<Param> {
        Handle::from_index(i)
    }

    pub fn local(&mut self, name: &str, ty: Handle<Type>) -> Handle<Local> {
        self.routine.locals.append(
            Local {
                name: name.into(),
                ty,
            },
            self.span,
        )
    }

    pub fn temp(&mut self, ty: Handle<Type>) -> Handle<Temp> {
        self.routine.temps.append(Temp { ty }, self.span)
    }

    /// Set the IRL source location of the instructions emitted from now on; their
    /// diagnostic span becomes the location's span.
    pub fn at(&mut self, loc: Option<SrcLoc>) {
        self.loc = loc;
        self.span = loc.map(|l| l.span).unwrap_or(NO_SPAN);
    }

    pub fn emit(&mut self, inst: Inst) {
        let (span, loc) = (self.span, self.loc);
        if let Some(b) = self.blocks.last_mut() {
            b.push(inst, span, loc);
        }
    }

    /// Build a nested block with `f`.
    pub fn block(&mut self, f: impl FnOnce(&mut Self)) -> Block {
        self.blocks.push(Block::new());
        f(self);
        // The block pushed above is still there: `f` cannot pop blocks it did not push.
        self.blocks.pop().unwrap_or_default()
    }

    pub fn if_else(
        &mut self,
        cond: Operand,
        then_: impl FnOnce(&mut Self),
        else_: impl FnOnce(&mut Self),
    ) {
        let then_ = self.block(then_);
        let else_ = self.block(else_);
        self.emit(Inst::If { cond, then_, else_ });
    }

    pub fn loop_(&mut self, body: impl FnOnce(&mut Self)) {
        let body = self.block(body);
        self.emit(Inst::Loop { body });
    }

    pub fn for_(
        &mut self,
        var: Place,
        from: Operand,
        to: Operand,
        step: Operand,
        body: impl FnOnce(&mut Self),
    ) {
        let body = self.block(body);
        self.emit(Inst::For {
            var,
            from,
            to,
            step,
            body,
        });
    }

    /// `case` with arms built by closures.
    pub fn case(
        &mut self,
        selector: Operand,
        arms: Vec<(Vec<(i64, i64)>, BlockFn<'_, 'm>)>,
        default: Option<BlockFn<'_, 'm>>,
    ) {
        let arms = arms
            .into_iter()
            .map(|(labels, f)| CaseArm {
                labels,
                body: self.block(f),
            })
            .collect();
        let default = default.map(|f| self.block(f));
        self.emit(Inst::Case {
            selector,
            arms,
            default,
        });
    }

    /// `wait_until`: `cond` builds the condition block and returns the bool operand.
    pub fn wait_until(&mut self, cond: impl FnOnce(&mut Self) -> Operand) {
        self.blocks.push(Block::new());
        let c = cond(self);
        let cond_block = self.blocks.pop().unwrap_or_default();
        self.emit(Inst::WaitUntil {
            cond_block,
            cond: c,
        });
    }

    /// A binary operation into a fresh temporary of the operator's result type.
    pub fn binary(&mut self, op: crate::inst::BinOp, lhs: Operand, rhs: Operand) -> Handle<Temp> {
        let t = self.temp(op.signature().2);
        self.emit(Inst::Binary {
            dst: t.into(),
            op,
            lhs,
            rhs,
        });
        t
    }

    /// A unary operation into a fresh temporary.
    pub fn unary(&mut self, op: crate::inst::UnOp, arg: Operand) -> Handle<Temp> {
        let t = self.temp(op.signature().1);
        self.emit(Inst::Unary {
            dst: t.into(),
            op,
            arg,
        });
        t
    }

    /// An intrinsic call into a fresh temporary.
    pub fn intrinsic(&mut self, func: crate::inst::Intrinsic, args: Vec<Operand>) -> Handle<Temp> {
        let t = self.temp(func.signature().1);
        self.emit(Inst::Intrinsic {
            dst: t.into(),
            func,
            args,
        });
        t
    }

    /// `read_input` into a fresh temporary of the signal's type.
    pub fn read_input(&mut self, signal: Handle<Global>) -> Handle<Temp> {
        let ty = self
            .module
            .globals
            .get(signal)
            .map(|g| g.ty)
            .unwrap_or(builtin::BOOL);
        let t = self.temp(ty);
        self.emit(Inst::ReadInput {
            dst: t.into(),
            signal,
        });
        t
    }

    /// Write the routine back into the module.
    pub fn finish(mut self) -> Handle<Routine> {
        let mut body = self.blocks.pop().unwrap_or_default();
        // Blocks left open (impossible through the closure API) are appended in order.
        while let Some(mut outer) = self.blocks.pop() {
            outer.insts.append(&mut body.insts);
            outer.spans.append(&mut body.spans);
            outer.locs.append(&mut body.locs);
            body = outer;
        }
        self.routine.body = body;
        let routine =
            std::mem::replace(&mut self.routine, Routine::new("", RoutineKind::Procedure));
        match self.module.routines.get_mut(self.handle) {
            Some(r) => {
                r.locals = routine.locals;
                r.temps = routine.temps;
                r.body = routine.body;
                if r.name.is_empty() {
                    r.name = routine.name;
                    r.kind = routine.kind;
                    r.params = routine.params;
                }
                self.handle
            }
            None => self.module.routines.append(routine, NO_SPAN),
        }
    }
}
