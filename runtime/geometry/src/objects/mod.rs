//! Objects files: materials, CSG solids and assemblies in TOML (format in
//! docs/simulator-geometry.md), loaded with every error pointing at its TOML span.
//!
//! Invariants of a loaded [`ObjectsFile`]:
//! - it holds only objects without load errors (an object with an error, or an assembly
//!   using one, is left out and its diagnostic returned);
//! - every part of an assembly refers to an object of the same file by a valid index, and
//!   the part graph has no cycle, so evaluation terminates;
//! - every mesh leaf was validated as a closed, outward-oriented solid.
//!
//! Evaluation ([`ObjectsFile::mass_properties`], [`ObjectsFile::mesh`]) can still fail on
//! a primitive's parameters or in the boolean library; those errors carry the span of the
//! CSG node concerned.

// Errors are the project's `Diagnostic`, on the cold path: their size does not matter.
#![allow(clippy::result_large_err)]

pub mod codes;
mod parse;

pub use parse::{DEFAULT_SEGMENTS, MAX_DEPTH};

use crate::assembly::{Assembly, NodeId};
use crate::csg::{CsgError, CsgNode, CsgOp};
use crate::mass::MassProperties;
use crate::mesh::TriMesh;
use codes::*;
use irl_diagnostics::{Diagnostic, FileId, SourceMap, Span};
use nalgebra::Isometry3;
use std::path::Path;

/// Spans of a CSG tree, shaped like the tree.
#[derive(Clone, Debug)]
struct SpanTree {
    span: Span,
    children: Vec<SpanTree>,
}

impl SpanTree {
    fn at(&self, path: &[usize]) -> Span {
        match path.split_first() {
            Some((i, rest)) => self.children.get(*i).map_or(self.span, |c| c.at(rest)),
            None => self.span,
        }
    }
}

#[derive(Clone, Debug)]
enum Body {
    Solid {
        tree: CsgNode,
        spans: SpanTree,
        /// kg/m³
        density: f64,
    },
    Composite(Vec<PartDef>),
}

#[derive(Clone, Debug)]
struct PartDef {
    target: String,
    target_span: Span,
    /// Index of the target in `ObjectsFile::objects`.
    index: usize,
    placement: Isometry3<f64>,
}

#[derive(Clone, Debug)]
struct ObjectDef {
    name: String,
    span: Span,
    body: Body,
}

/// A loaded objects file.
#[derive(Clone, Debug)]
pub struct ObjectsFile {
    file: FileId,
    objects: Vec<ObjectDef>,
}

impl ObjectsFile {
    /// Read and load the objects file at `path` (mesh paths are relative to its folder).
    pub fn load(map: &mut SourceMap, path: &Path) -> (Option<ObjectsFile>, Vec<Diagnostic>) {
        match std::fs::read_to_string(path) {
            Ok(text) => {
                let base = path.parent().unwrap_or(Path::new("."));
                ObjectsFile::parse(map, &path.display().to_string(), &text, base)
            }
            Err(e) => (
                None,
                vec![
                    Diagnostic::error(
                        E3210_MESH_UNREADABLE,
                        format!("cannot read objects file `{}`: {e}", path.display()),
                    )
                    .with_help("check the path; objects files are UTF-8 TOML"),
                ],
            ),
        }
    }

    /// Load objects-file text named `name`; `base_dir` is where mesh paths start.
    /// Returns the file (possibly with fewer objects than written, see the module
    /// invariants) and every diagnostic found.
    pub fn parse(
        map: &mut SourceMap,
        name: &str,
        text: &str,
        base_dir: &Path,
    ) -> (Option<ObjectsFile>, Vec<Diagnostic>) {
        let file = map.add(name, text);
        let mut parser = parse::Parser::new(file, map, base_dir);
        let result = parser.document(text);
        (result, parser.diags)
    }

    /// Object names in file order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.objects.iter().map(|o| o.name.as_str())
    }

    pub fn file(&self) -> FileId {
        self.file
    }

    fn find(&self, name: &str) -> Result<usize, Diagnostic> {
        self.objects
            .iter()
            .position(|o| o.name == name)
            .ok_or_else(|| {
                let names: Vec<&str> = self.names().collect();
                let d = Diagnostic::error(
                    E3216_NO_SUCH_OBJECT,
                    format!("the objects file has no (valid) object called `{name}`"),
                );
                match crate::material::closest(name, names.iter().copied()) {
                    Some(s) => d.with_help(format!("did you mean `{s}`?")),
                    None if names.is_empty() => d.with_help("the file defines no valid object"),
                    None => d.with_help(format!("its objects are: {}", names.join(", "))),
                }
            })
    }

    /// Mass properties of object `name`, in the object's own frame.
    pub fn mass_properties(&self, name: &str) -> Result<MassProperties, Diagnostic> {
        let (assembly, root) = self.assembly(name)?;
        assembly
            .total(root)
            .ok_or_else(|| Diagnostic::error(E3216_NO_SUCH_OBJECT, "internal: empty assembly"))
    }

    /// The object as an [`Assembly`] whose nodes keep their own properties: a solid is
    /// one node; an assembly has a node per part (recursively).
    pub fn assembly(&self, name: &str) -> Result<(Assembly, NodeId), Diagnostic> {
        let i = self.find(name)?;
        let mut a = Assembly::new();
        let root = self.add_to(&mut a, None, i, Isometry3::identity())?;
        Ok((a, root))
    }

    fn add_to(
        &self,
        a: &mut Assembly,
        parent: Option<NodeId>,
        i: usize,
        placement: Isometry3<f64>,
    ) -> Result<NodeId, Diagnostic> {
        let Some(obj) = self.objects.get(i) else {
            return Err(Diagnostic::error(
                E3216_NO_SUCH_OBJECT,
                "internal: bad part index",
            ));
        };
        match &obj.body {
            Body::Solid { density, .. } => {
                let mesh = self.solid_mesh(obj)?;
                let props = MassProperties::of_mesh(&mesh, *density);
                Ok(a.add(parent, obj.name.clone(), placement, props))
            }
            Body::Composite(parts) => {
                let id = a.add(parent, obj.name.clone(), placement, MassProperties::zero());
                for p in parts {
                    self.add_to(a, Some(id), p.index, p.placement)?;
                }
                Ok(id)
            }
        }
    }

    fn solid_mesh(&self, obj: &ObjectDef) -> Result<TriMesh, Diagnostic> {
        let Body::Solid { tree, spans, .. } = &obj.body else {
            return Err(Diagnostic::error(
                E3216_NO_SUCH_OBJECT,
                "internal: not a solid",
            ));
        };
        let mesh = tree.evaluate().map_err(|e| csg_diagnostic(&e, spans))?;
        if mesh.is_empty() || !(mesh.signed_volume() > 0.0) {
            return Err(Diagnostic::error(
                E3217_EMPTY_SOLID,
                format!("object `{}` evaluates to an empty solid", obj.name),
            )
            .with_primary(spans.span, "this shape has no volume")
            .with_help("check the placements: an intersection of parts that do not overlap, or a difference that removes everything, is empty"));
        }
        Ok(mesh)
    }

    /// The evaluated mesh of object `name` in its own frame (an assembly's parts are
    /// placed and united).
    pub fn mesh(&self, name: &str) -> Result<TriMesh, Diagnostic> {
        let i = self.find(name)?;
        let tree = self.as_csg(i)?;
        let mesh = tree
            .evaluate()
            .map_err(|e| Diagnostic::error(E3217_EMPTY_SOLID, e.to_string()))?;
        Ok(mesh)
    }

    fn as_csg(&self, i: usize) -> Result<CsgNode, Diagnostic> {
        let Some(obj) = self.objects.get(i) else {
            return Err(Diagnostic::error(
                E3216_NO_SUCH_OBJECT,
                "internal: bad part index",
            ));
        };
        match &obj.body {
            Body::Solid { .. } => Ok(CsgNode::mesh(self.solid_mesh(obj)?)),
            Body::Composite(parts) => {
                let mut children = Vec::new();
                for p in parts {
                    children.push(self.as_csg(p.index)?.placed(p.placement.to_homogeneous()));
                }
                Ok(CsgNode::op(CsgOp::Union, children))
            }
        }
    }

    /// Evaluate every object; the diagnostics of those that fail.
    pub fn check_all(&self) -> Vec<Diagnostic> {
        self.objects
            .iter()
            .filter_map(|o| self.mass_properties(&o.name).err())
            .collect()
    }
}

fn csg_diagnostic(e: &CsgError, spans: &SpanTree) -> Diagnostic {
    let span = spans.at(e.path());
    match e {
        CsgError::Primitive { error, .. } => Diagnostic::error(
            E3208_BAD_PRIMITIVE,
            format!("this primitive makes no solid: {error}"),
        )
        .with_primary(span, format!("`{}` is out of range", error.parameter))
        .with_help("lengths must be positive; segments at least 3; a torus needs minor < major"),
        CsgError::BadPlacement { reason, .. } => Diagnostic::error(
            E3209_BAD_PLACEMENT,
            format!("the placement is not usable: {reason}"),
        )
        .with_primary(span, "placement of this node"),
        CsgError::InvalidMesh { reason, .. } => Diagnostic::error(
            E3212_MESH_NOT_SOLID,
            format!("mesh is not a solid: {reason}"),
        )
        .with_primary(span, "this mesh"),
        CsgError::Library { status, .. } => Diagnostic::error(
            E3217_EMPTY_SOLID,
            format!("the mesh boolean failed ({status})"),
        )
        .with_primary(span, "while evaluating this node")
        .with_help(
            "this is a bug in the boolean library or its use; please report it with the file",
        ),
    }
}

#[cfg(test)]
mod tests;
