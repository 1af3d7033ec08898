//! Triangle meshes, CSG and mass properties; knows nothing of IRL.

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
