//! Mesh files: STL (binary and ASCII) and Wavefront OBJ import, binary STL export.
//!
//! Readers never panic on input: every failure is a [`MeshFileError`] with the byte
//! offset (and for text formats the 1-based line) where the file stops making sense.
//! STL stores each triangle's corners separately; the reader merges bit-identical
//! corners so the result can be validated as a closed mesh.

mod obj;
mod stl;

pub use obj::read_obj;
pub use stl::{read_stl, write_stl};

use crate::mesh::TriMesh;
use std::fmt;
use std::path::Path;

/// Why a mesh file could not be read.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshFileError {
    /// Byte offset of the offending data.
    pub offset: usize,
    /// 1-based line for text formats.
    pub line: Option<usize>,
    pub message: String,
}

impl MeshFileError {
    fn at(offset: usize, line: Option<usize>, message: impl Into<String>) -> MeshFileError {
        MeshFileError {
            offset,
            line,
            message: message.into(),
        }
    }
}

impl fmt::Display for MeshFileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "line {line}: {}", self.message),
            None => write!(f, "byte {}: {}", self.offset, self.message),
        }
    }
}

impl std::error::Error for MeshFileError {}

/// The mesh formats this crate reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshFormat {
    Stl,
    Obj,
}

impl MeshFormat {
    /// The format a file name's extension names (case-insensitive).
    pub fn from_path(path: &Path) -> Option<MeshFormat> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "stl" => Some(MeshFormat::Stl),
            "obj" => Some(MeshFormat::Obj),
            _ => None,
        }
    }
}

/// Read a mesh from bytes in `format`.
pub fn read_mesh(bytes: &[u8], format: MeshFormat) -> Result<TriMesh, MeshFileError> {
    match format {
        MeshFormat::Stl => read_stl(bytes),
        MeshFormat::Obj => read_obj(bytes),
    }
}
