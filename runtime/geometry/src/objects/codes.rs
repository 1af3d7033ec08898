//! The diagnostic codes of objects files (range E3200–E3299). Every code has a page
//! docs/errors/CODE.md; a test checks both directions.

use irl_diagnostics::Code;

/// The file is not valid TOML.
pub const E3201_TOML_SYNTAX: Code = Code("E3201");
/// A key this format does not know.
pub const E3202_UNKNOWN_KEY: Code = Code("E3202");
/// A value of the wrong type or out of range.
pub const E3203_BAD_VALUE: Code = Code("E3203");
/// A required key is missing.
pub const E3204_MISSING_KEY: Code = Code("E3204");
/// A material that neither the built-in table nor `[materials]` defines.
pub const E3205_UNKNOWN_MATERIAL: Code = Code("E3205");
/// A part names an object the file does not define.
pub const E3206_UNKNOWN_OBJECT: Code = Code("E3206");
/// Objects contain each other through their parts.
pub const E3207_OBJECT_CYCLE: Code = Code("E3207");
/// A primitive whose parameters make no solid.
pub const E3208_BAD_PRIMITIVE: Code = Code("E3208");
/// A placement matrix that is not an invertible affine transform.
pub const E3209_BAD_PLACEMENT: Code = Code("E3209");
/// An input file (the objects file or a mesh it names) that cannot be read.
pub const E3210_MESH_UNREADABLE: Code = Code("E3210");
/// A mesh file that is not valid STL or OBJ.
pub const E3211_MESH_MALFORMED: Code = Code("E3211");
/// A mesh that is not a closed, consistently oriented solid.
pub const E3212_MESH_NOT_SOLID: Code = Code("E3212");
/// Keys that exclude each other, or a node with no shape or several.
pub const E3213_CONFLICTING_KEYS: Code = Code("E3213");
/// An object with neither `shape` nor `parts`.
pub const E3214_EMPTY_OBJECT: Code = Code("E3214");
/// An object asked for by name that the file does not define.
pub const E3216_NO_SUCH_OBJECT: Code = Code("E3216");
/// An object that evaluates to an empty solid (no volume, so no mass properties), or
/// whose boolean evaluation failed in the library (not seen with validated inputs).
pub const E3217_EMPTY_SOLID: Code = Code("E3217");

/// Every code this crate defines, for the documentation test.
pub const ALL: &[Code] = &[
    E3201_TOML_SYNTAX,
    E3202_UNKNOWN_KEY,
    E3203_BAD_VALUE,
    E3204_MISSING_KEY,
    E3205_UNKNOWN_MATERIAL,
    E3206_UNKNOWN_OBJECT,
    E3207_OBJECT_CYCLE,
    E3208_BAD_PRIMITIVE,
    E3209_BAD_PLACEMENT,
    E3210_MESH_UNREADABLE,
    E3211_MESH_MALFORMED,
    E3212_MESH_NOT_SOLID,
    E3213_CONFLICTING_KEYS,
    E3214_EMPTY_OBJECT,
    E3216_NO_SUCH_OBJECT,
    E3217_EMPTY_SOLID,
];
