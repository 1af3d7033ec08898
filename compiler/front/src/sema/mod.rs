//! Semantic analysis: scopes, name resolution, type checking and flow checks of a parsed
//! program against its data list and the robot's axis counts.
//!
//! [`check`] makes one pass over the (possibly error-recovered) syntax tree, collects every
//! diagnostic and returns a [`CheckedProgram`]: the syntax tree stays as it is, and the
//! checked program holds side tables keyed by the tree's [`ExprId`]s and identifier spans.
//! The lowering walks the syntax tree and asks the checked program what each node means.
//!
//! Invariants of a [`CheckedProgram`] (when the diagnostics hold no error):
//! - every [`ExprId`] of the program (and of the data list) has an [`ExprInfo`] with its
//!   type; the type is never [`TypeId::ERROR`];
//! - every name expression has a [`Resolution`] (a symbol, a system variable, a predefined
//!   routine or a parameterless function call); every call expression its callee;
//!   every field selection the field's index;
//! - an implicit conversion is never left implicit: [`ExprInfo::coercion`] says when an
//!   expression's value must be converted (INT→REAL, CHAR→STRING, a scalar to every axis
//!   or every additional axis) before it is used; `ty` is the type *before* conversion;
//! - every aggregate has its [`AggregateForm`] and its type (from its context, or its
//!   default);
//! - every constant and data-list item has its folded [`Value`];
//! - identifiers that are not expressions (procedure-call statements, FOR variables,
//!   labels and GOTOs) are resolved in [`CheckedProgram::names`] by their span.
//!
//! With errors, the same tables exist; expressions that could not be typed have
//! [`TypeId::ERROR`], and no follow-on diagnostic was reported for them.
//!
//! Module map: [`types`] (type table), [`builtins`] (predefined routines, system
//! variables, motion parameters), [`symbols`] (symbols and scopes), [`value`] (folded
//! values), `checker` (declarations and lookup), `expr`, `aggregate`, `calls`, `stmt`,
//! `motion` (the checks of each kind of node), `flow` (labels, reachability, returns,
//! definite assignment), `fold` (constant folding), [`codes`] (diagnostic codes).

mod aggregate;
pub mod builtins;
mod calls;
mod checker;
pub mod codes;
mod expr;
mod flow;
mod fold;
mod motion;
mod stmt;
pub mod suggest;
pub mod symbols;
pub mod types;
pub mod value;

use irl_diagnostics::{Diagnostic, Span};
use irl_syntax::ast::{self, ExprId};
use std::collections::HashMap;

pub use builtins::{Builtin, MotionParam, SystemVar, SystemVarRules};
pub use symbols::{Owner, RoutineId, RoutineInfo, Symbol, SymbolId, SymbolKind};
pub use types::{Coercion, Field, TypeId, TypeKind, TypeTable};
pub use value::Value;

/// What semantic analysis needs from the system specification.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SemaConfig {
    /// Number of main axes: the fields `A1 … An` of `MAIN_JOINT`, the length of
    /// `R_SPEED_PTP` and `R_ACC_PTP`.
    pub main_axes: usize,
    /// Number of additional axes: the fields `AA1 … AAm` of `ADD_JOINT`.
    pub add_axes: usize,
}

impl Default for SemaConfig {
    fn default() -> Self {
        SemaConfig {
            main_axes: 6,
            add_axes: 0,
        }
    }
}

/// What a name (or a call's callee) refers to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Resolution {
    /// Not a name, or not resolved (after an error).
    None,
    /// A declared symbol (variable, parameter, signal, constant, data-list item).
    Symbol(SymbolId),
    /// A call of a user procedure or function (also a parameterless function named
    /// without parentheses).
    Routine(SymbolId),
    /// A predefined function or procedure.
    Builtin(Builtin),
    /// A system variable.
    SystemVar(SystemVar),
    /// `TypeName(args)`: a constructor of a record type, one argument per field (or one
    /// argument for every field of `ADD_JOINT`, see [`AggregateForm::Broadcast`]).
    Constructor(TypeId),
    /// A field selection: the index of the field in its record.
    Field(usize),
}

/// How an aggregate (or constructor) builds its value.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum AggregateForm {
    /// One element per record field, in order.
    Fields,
    /// One element per element of the first dimension of an array, or of a list.
    Elements,
    /// A JOINT written flat: `n` main-axis numbers, then an optional ADD_JOINT value
    /// (`with_add`; without it the additional axes are 0).
    FlatJoint { with_add: bool },
    /// One value for every field of the record (`ADD_JOINT(x)`).
    Broadcast,
    /// A path: each element one motion target.
    Path,
}

/// What semantic analysis knows about one expression.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct ExprInfo {
    /// The expression's own type (before `coercion`).
    pub ty: TypeId,
    /// The conversion its context applies.
    pub coercion: Coercion,
    pub resolution: Resolution,
    /// For aggregates and constructors.
    pub form: Option<AggregateForm>,
}

impl Default for ExprInfo {
    fn default() -> Self {
        ExprInfo {
            ty: TypeId::ERROR,
            coercion: Coercion::None,
            resolution: Resolution::None,
            form: None,
        }
    }
}

/// The callee of a procedure-call statement.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Callee {
    Routine(SymbolId),
    Builtin(Builtin),
}

/// What an identifier that is not an expression refers to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum NameRef {
    /// A procedure-call statement's callee.
    Call(Callee),
    /// A FOR variable, a label or a GOTO's label.
    Symbol(SymbolId),
}

/// The typed, resolved view of a program: side tables over its syntax tree.
#[derive(Clone, Debug)]
pub struct CheckedProgram {
    pub types: TypeTable,
    pub symbols: Vec<Symbol>,
    pub routines: Vec<RoutineInfo>,
    /// Program-level declarations (variables, signals, constants, types, routines) in
    /// source order.
    pub globals: Vec<SymbolId>,
    /// Program-level labels.
    pub labels: Vec<SymbolId>,
    /// Data-list items in source order.
    pub datalist_items: Vec<SymbolId>,
    /// Indexed by the program's [`ExprId`]s.
    pub exprs: Vec<ExprInfo>,
    /// Indexed by the data list's [`ExprId`]s.
    pub datalist_exprs: Vec<ExprInfo>,
    /// Identifiers that are not expressions, keyed by their span.
    pub names: HashMap<Span, NameRef>,
    pub config: SemaConfig,
}

impl CheckedProgram {
    /// Facts about a program expression (a default, ERROR-typed entry for an unknown id).
    pub fn expr(&self, id: ExprId) -> ExprInfo {
        self.exprs.get(id.index()).copied().unwrap_or_default()
    }

    /// Facts about a data-list expression.
    pub fn datalist_expr(&self, id: ExprId) -> ExprInfo {
        self.datalist_exprs
            .get(id.index())
            .copied()
            .unwrap_or_default()
    }

    /// The type of a program expression after its coercion.
    pub fn converted_type(&self, id: ExprId) -> TypeId {
        let e = self.expr(id);
        match e.coercion {
            Coercion::None => e.ty,
            Coercion::IntToReal => TypeId::REAL,
            Coercion::CharToString => TypeId::STRING,
            Coercion::ScalarToAxes => TypeId::AXIS_REALS,
            Coercion::ScalarToAddJoint => TypeId::ADD_JOINT,
        }
    }

    pub fn symbol(&self, id: SymbolId) -> Option<&Symbol> {
        self.symbols.get(id.index())
    }

    pub fn routine(&self, id: RoutineId) -> Option<&RoutineInfo> {
        self.routines.get(id.index())
    }

    /// What the identifier at `span` (call statement, FOR variable, label, GOTO) refers to.
    pub fn name(&self, span: Span) -> Option<NameRef> {
        self.names.get(&span).copied()
    }
}

/// Check `program` (and its data list) and return the checked program and every
/// diagnostic found. Never panics; works on error-recovered trees.
pub fn check(
    program: &ast::Program,
    datalist: Option<&ast::DataList>,
    config: &SemaConfig,
) -> (CheckedProgram, Vec<Diagnostic>) {
    checker::Checker::run(program, datalist, config)
}
