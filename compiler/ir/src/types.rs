//! IR types: scalars, aggregates and the robot types of the IRL baseline.
//!
//! Types are interned in the module's [`UniqueArena`](crate::arena::UniqueArena): two
//! equal types have the same handle, so type equality is handle equality. The builtin
//! types are interned first, in a fixed order, by [`Module::new`](crate::Module::new);
//! their handles are the constants of [`builtin`]. The robot types are records whose
//! fields the baseline fixes (see [`Module::fields`](crate::Module::fields)), so a field
//! read on a POSE is the same instruction as a field read on a user record.

use crate::arena::Handle;

/// One dimension of an array: the declared bounds, inclusive (`lo <= hi` is validated).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Dim {
    pub lo: i64,
    pub hi: i64,
}

impl Dim {
    /// Number of elements (0 when `lo > hi`, which the validator rejects).
    pub fn len(self) -> u64 {
        if self.hi < self.lo {
            0
        } else {
            (self.hi as i128 - self.lo as i128 + 1).min(u64::MAX as i128) as u64
        }
    }

    pub fn is_empty(self) -> bool {
        self.len() == 0
    }
}

/// A named field of a user record.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Field {
    pub name: String,
    pub ty: Handle<Type>,
}

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Type {
    Bool,
    /// 64-bit signed integer.
    Int,
    /// IEEE 754 double.
    Real,
    /// A Unicode scalar value.
    Char,
    String,
    /// A text file handle.
    File,
    /// `x, y, z: real` in mm.
    Position,
    /// A rotation, stored as a unit quaternion (w, x, y, z); opaque: read through intrinsics.
    Orientation,
    /// `pos: position, ori: orientation`.
    Pose,
    /// `a1 … an: real`, n = the specification's main axis count.
    MainJoint,
    /// `aa1 … aam: real`, m = the specification's additional axis count.
    AddJoint,
    /// `m_joint: main_joint, a_joint: add_joint`.
    Joint,
    /// `pse: pose, status: int, turns: array[1..2] of int, a_joint: add_joint`.
    Robtarget,
    /// `lower, upper: real`.
    Bounds,
    /// Multi-dimensional array, row-major, with the declared bounds.
    Array {
        elem: Handle<Type>,
        dims: Vec<Dim>,
    },
    /// A growable list, 1-based.
    List {
        elem: Handle<Type>,
    },
    /// A user record: named, fields in declaration order.
    Record {
        name: String,
        fields: Vec<Field>,
    },
}

/// The handles of the builtin types, interned by `Module::new` in this order.
pub mod builtin {
    use super::Type;
    use crate::arena::Handle;

    pub const BOOL: Handle<Type> = Handle::from_index(0);
    pub const INT: Handle<Type> = Handle::from_index(1);
    pub const REAL: Handle<Type> = Handle::from_index(2);
    pub const CHAR: Handle<Type> = Handle::from_index(3);
    pub const STRING: Handle<Type> = Handle::from_index(4);
    pub const FILE: Handle<Type> = Handle::from_index(5);
    pub const POSITION: Handle<Type> = Handle::from_index(6);
    pub const ORIENTATION: Handle<Type> = Handle::from_index(7);
    pub const POSE: Handle<Type> = Handle::from_index(8);
    pub const MAIN_JOINT: Handle<Type> = Handle::from_index(9);
    pub const ADD_JOINT: Handle<Type> = Handle::from_index(10);
    pub const JOINT: Handle<Type> = Handle::from_index(11);
    pub const ROBTARGET: Handle<Type> = Handle::from_index(12);
    pub const BOUNDS: Handle<Type> = Handle::from_index(13);
    /// `array[1..2] of int`: the TURNS field of a ROBTARGET.
    pub const TURNS: Handle<Type> = Handle::from_index(14);
    /// Number of builtin types; user types start at this index.
    pub const COUNT: usize = 15;

    /// The builtin types in handle order (TURNS is built by `Module::new`).
    pub(crate) const SCALARS: [(Type, &str); 14] = [
        (Type::Bool, "bool"),
        (Type::Int, "int"),
        (Type::Real, "real"),
        (Type::Char, "char"),
        (Type::String, "string"),
        (Type::File, "file"),
        (Type::Position, "position"),
        (Type::Orientation, "orientation"),
        (Type::Pose, "pose"),
        (Type::MainJoint, "main_joint"),
        (Type::AddJoint, "add_joint"),
        (Type::Joint, "joint"),
        (Type::Robtarget, "robtarget"),
        (Type::Bounds, "bounds"),
    ];
}

impl Type {
    /// The keyword of a builtin type (`None` for arrays, lists and records).
    pub fn keyword(&self) -> Option<&'static str> {
        builtin::SCALARS
            .iter()
            .find(|(t, _)| t == self)
            .map(|(_, k)| *k)
    }

    /// The builtin type of a keyword.
    pub fn from_keyword(word: &str) -> Option<Type> {
        builtin::SCALARS
            .iter()
            .find(|(_, k)| *k == word)
            .map(|(t, _)| t.clone())
    }
}
