//! Symbols and scopes.
//!
//! Invariants:
//! - every declared name of the program and of its data list has exactly one [`Symbol`],
//!   named by a [`SymbolId`] index into [`CheckedProgram::symbols`](super::CheckedProgram);
//! - a [`Scope`] maps upper-case keys (IRL is case-insensitive) to symbols; the symbol
//!   keeps the spelling as declared;
//! - lookup order is: the routine's scope (parameters and locals), the program's scope,
//!   the data list, then the predefined names; so a user declaration shadows a
//!   predefined name and a program declaration a data-list item.

use super::builtins::Builtin;
use super::types::TypeId;
use super::value::Value;
use irl_diagnostics::Span;
use irl_syntax::ast::{RoutineKind, SignalDirection};
use std::collections::HashMap;

/// A handle to a [`Symbol`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
pub struct SymbolId(pub u32);

impl SymbolId {
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A handle to a [`RoutineInfo`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
pub struct RoutineId(pub u32);

impl RoutineId {
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// Where a variable lives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Owner {
    /// Declared at program level.
    Program,
    /// Declared in (or a parameter of) this routine.
    Routine(RoutineId),
}

/// What a name denotes.
#[derive(Clone, Debug, PartialEq)]
pub enum SymbolKind {
    /// A `VAR` item; `has_init` when declared with `:= expr`.
    Variable {
        owner: Owner,
        ty: TypeId,
        has_init: bool,
    },
    /// A routine parameter; `by_ref` for `VAR` parameters; `index` is its position.
    Param {
        routine: RoutineId,
        index: usize,
        ty: TypeId,
        by_ref: bool,
    },
    /// An `INPUT` or `OUTPUT` signal; `port` is the folded `AT` port.
    Signal {
        direction: SignalDirection,
        ty: TypeId,
        port: Option<i64>,
    },
    /// A `CONST` item with its folded value (`None` only after an error was reported).
    Constant {
        owner: Owner,
        ty: TypeId,
        value: Option<Value>,
    },
    /// A data-list item with its folded value (`None` only after an error was reported).
    DataItem { ty: TypeId, value: Option<Value> },
    /// A `TYPE` name.
    Type(TypeId),
    /// A procedure or function.
    Routine(RoutineId),
    /// A jump label.
    Label { owner: Owner },
}

/// One declared name.
#[derive(Clone, Debug, PartialEq)]
pub struct Symbol {
    /// The spelling as declared.
    pub name: String,
    /// The declaring identifier.
    pub span: Span,
    pub kind: SymbolKind,
}

impl Symbol {
    /// The type of the value the name denotes (ERROR for types, routines and labels).
    pub fn value_type(&self) -> TypeId {
        match &self.kind {
            SymbolKind::Variable { ty, .. }
            | SymbolKind::Param { ty, .. }
            | SymbolKind::Signal { ty, .. }
            | SymbolKind::Constant { ty, .. }
            | SymbolKind::DataItem { ty, .. } => *ty,
            _ => TypeId::ERROR,
        }
    }

    /// What the symbol is, in words, for messages.
    pub fn describe(&self) -> &'static str {
        match &self.kind {
            SymbolKind::Variable { .. } => "variable",
            SymbolKind::Param { .. } => "parameter",
            SymbolKind::Signal {
                direction: SignalDirection::Input,
                ..
            } => "input signal",
            SymbolKind::Signal { .. } => "output signal",
            SymbolKind::Constant { .. } => "constant",
            SymbolKind::DataItem { .. } => "data-list item",
            SymbolKind::Type(_) => "type",
            SymbolKind::Routine(_) => "routine",
            SymbolKind::Label { .. } => "label",
        }
    }
}

/// A procedure's or function's signature and members.
#[derive(Clone, Debug, PartialEq)]
pub struct RoutineInfo {
    pub symbol: SymbolId,
    pub kind: RoutineKind,
    /// Parameters in order (each a [`SymbolKind::Param`]).
    pub params: Vec<SymbolId>,
    /// The result type (VOID for procedures).
    pub result: TypeId,
    /// Local variables and constants in declaration order.
    pub locals: Vec<SymbolId>,
    /// Labels of the body.
    pub labels: Vec<SymbolId>,
}

/// One name space: keys are upper case.
#[derive(Clone, Debug, Default)]
pub struct Scope {
    names: HashMap<String, SymbolId>,
}

impl Scope {
    pub fn get(&self, key: &str) -> Option<SymbolId> {
        self.names.get(key).copied()
    }

    /// Insert `key`; returns the symbol already there (and keeps it) on a duplicate.
    pub fn insert(&mut self, key: &str, id: SymbolId) -> Result<(), SymbolId> {
        match self.names.get(key) {
            Some(&old) => Err(old),
            None => {
                self.names.insert(key.to_string(), id);
                Ok(())
            }
        }
    }

    pub fn ids(&self) -> impl Iterator<Item = SymbolId> + '_ {
        self.names.values().copied()
    }
}

/// A predefined name, found after every user scope.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Predefined {
    Type(TypeId),
    Builtin(Builtin),
    SystemVar(super::builtins::SystemVar),
}

/// The table of predefined names (built once per check).
#[derive(Debug, Clone)]
pub struct PredefinedNames {
    names: HashMap<&'static str, Predefined>,
}

impl PredefinedNames {
    pub fn new() -> PredefinedNames {
        let mut names = HashMap::new();
        for t in [
            "BOOL",
            "INT",
            "REAL",
            "CHAR",
            "STRING",
            "FILE",
            "ORIENTATION",
            "POSITION",
            "POSE",
            "MAIN_JOINT",
            "ADD_JOINT",
            "JOINT",
            "ROBTARGET",
            "BOUNDS",
        ] {
            if let Some(id) = super::types::TypeTable::predefined(t) {
                names.insert(t, Predefined::Type(id));
            }
        }
        for b in Builtin::ALL {
            names.insert(b.name(), Predefined::Builtin(*b));
        }
        for v in super::builtins::SystemVar::ALL {
            names.insert(v.name(), Predefined::SystemVar(*v));
        }
        PredefinedNames { names }
    }

    /// Look up an upper-case key.
    pub fn get(&self, key: &str) -> Option<Predefined> {
        self.names.get(key).copied()
    }

    pub fn keys(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.names.keys().copied()
    }
}

impl Default for PredefinedNames {
    fn default() -> Self {
        PredefinedNames::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scope_keeps_the_first_on_duplicates() {
        let mut s = Scope::default();
        assert_eq!(s.insert("A", SymbolId(0)), Ok(()));
        assert_eq!(s.insert("A", SymbolId(1)), Err(SymbolId(0)));
        assert_eq!(s.get("A"), Some(SymbolId(0)));
        assert_eq!(s.get("B"), None);
    }

    #[test]
    fn predefined_names_are_all_there() {
        let p = PredefinedNames::new();
        assert_eq!(p.get("POSE"), Some(Predefined::Type(TypeId::POSE)));
        assert_eq!(p.get("SIN"), Some(Predefined::Builtin(Builtin::Sin)));
        assert!(matches!(p.get("R_SPEED"), Some(Predefined::SystemVar(_))));
        assert_eq!(p.get("INC"), None);
    }
}
