//! Triangle meshes, CSG and mass properties; knows nothing of IRL.
//!
//! Map of the crate and the invariants each module keeps: docs/simulator-geometry.md.
//! [`TriMesh`] and [`validate`] for meshes, [`primitives`] and [`csg`] for solid
//! modelling, [`MassProperties`] and [`assembly`] for mass properties, [`objects`] for
//! the objects file (TOML) with its diagnostics E3201–E3217, [`io`] for STL and OBJ.

// Numeric guards are written `!(x > limit)` on purpose: NaN must fail them, which the
// `x <= limit` form clippy suggests would let through.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod assembly;
pub mod csg;
pub mod io;
pub mod mass;
pub mod material;
pub mod mesh;
pub mod objects;
pub mod primitives;
pub mod validate;

pub use mass::MassProperties;
pub use mesh::TriMesh;
pub use objects::ObjectsFile;
