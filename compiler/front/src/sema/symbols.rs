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
    names: FastMap<String, SymbolId>,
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
    names: FastMap<&'static str, Predefined>,
}

impl PredefinedNames {
    pub fn new() -> PredefinedNames {
        let mut names = FastMap::default();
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
            names.insert(v.name(), Predefined::SystemVar(v));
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
    fn fast_hasher_separates_keys() {
        use std::hash::{BuildHasher, BuildHasherDefault};
        let b = BuildHasherDefault::<FastHasher>::default();
        assert_ne!(b.hash_one("PREPOINT"), b.hash_one("PREPOINS"));
        assert_ne!(b.hash_one(SymbolId(1)), b.hash_one(SymbolId(2)));
        let mut m: FastMap<String, u32> = FastMap::default();
        m.insert("A".into(), 1);
        assert_eq!(m.get("A"), Some(&1));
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

/// A fast, non-cryptographic hasher for the checker's maps (FxHash's multiply-rotate:
/// the keys are names and small ids from one file, not adversarial input worth SipHash's
/// cost in a pass that must stay cheap on 100,000-line programs).
#[derive(Clone, Copy, Debug, Default)]
pub struct FastHasher(u64);

impl std::hash::Hasher for FastHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        const K: u64 = 0x51_7c_c1_b7_27_22_0a_95;
        for chunk in bytes.chunks(8) {
            let mut buf = [0u8; 8];
            buf[..chunk.len()].copy_from_slice(chunk);
            self.0 = (self.0.rotate_left(5) ^ u64::from_le_bytes(buf)).wrapping_mul(K);
        }
    }

    fn write_u32(&mut self, v: u32) {
        self.write_u64(u64::from(v));
    }

    fn write_u64(&mut self, v: u64) {
        const K: u64 = 0x51_7c_c1_b7_27_22_0a_95;
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(K);
    }

    fn write_usize(&mut self, v: usize) {
        self.write_u64(v as u64);
    }
}

/// A `HashMap` with [`FastHasher`].
pub type FastMap<K, V> = HashMap<K, V, std::hash::BuildHasherDefault<FastHasher>>;
/// A `HashSet` with [`FastHasher`].
pub type FastSet<K> = std::collections::HashSet<K, std::hash::BuildHasherDefault<FastHasher>>;
