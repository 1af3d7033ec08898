//! Constructive solid geometry: an n-ary tree of union, intersection and difference over
//! primitives and meshes, with a placement on every node, evaluated to one closed mesh.
//!
//! The booleans are computed by `manifold-rust` (a pure-Rust port of Manifold, the
//! kernel behind OpenSCAD's and Blender's booleans), whose result is a closed 2-manifold
//! whenever its inputs are. docs/simulator-geometry.md has the comparison with boolmesh
//! that led to this choice.
//!
//! Semantics: a node's placement maps the node's own frame into its parent's frame, and
//! is applied after the node's children are combined. `Difference` subtracts every child
//! after the first from the first. An operation without children is empty, which is
//! also what an intersection of disjoint solids gives.

use crate::mesh::TriMesh;
use crate::primitives::{Primitive, PrimitiveError};
use crate::validate::validate;
use manifold_rust::linalg::{Mat3x4, Vec3};
use manifold_rust::manifold::Manifold;
use manifold_rust::types::{Error as ManifoldStatus, MeshGL64, OpType};
use nalgebra::{Matrix4, Point3};
use std::fmt;
use std::sync::Arc;

/// The boolean operations.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CsgOp {
    Union,
    Intersection,
    /// The first child minus all the others.
    Difference,
}

impl CsgOp {
    pub fn name(self) -> &'static str {
        match self {
            CsgOp::Union => "union",
            CsgOp::Intersection => "intersection",
            CsgOp::Difference => "difference",
        }
    }
}

/// What a node is.
#[derive(Clone, Debug, PartialEq)]
pub enum CsgShape {
    Primitive(Primitive),
    /// A closed mesh (shared, since one imported file may appear in many nodes).
    Mesh(Arc<TriMesh>),
    Op(CsgOp, Vec<CsgNode>),
}

/// One node of a CSG tree with its placement in the parent's frame.
#[derive(Clone, Debug, PartialEq)]
pub struct CsgNode {
    pub shape: CsgShape,
    /// Homogeneous transform (affine: last row 0 0 0 1, invertible linear part).
    pub placement: Matrix4<f64>,
}

/// Where in the tree evaluation failed: the child indices from the root down.
pub type NodePath = Vec<usize>;

/// Why a tree could not be evaluated.
#[derive(Clone, Debug, PartialEq)]
pub enum CsgError {
    Primitive {
        path: NodePath,
        error: PrimitiveError,
    },
    /// A placement that is not affine or whose linear part is singular.
    BadPlacement { path: NodePath, reason: String },
    /// A mesh leaf that is not a closed, consistently oriented solid.
    InvalidMesh { path: NodePath, reason: String },
    /// The boolean library refused (should not happen for valid inputs).
    Library { path: NodePath, status: String },
}

impl fmt::Display for CsgError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CsgError::Primitive { error, .. } => write!(f, "{error}"),
            CsgError::BadPlacement { reason, .. } => write!(f, "bad placement: {reason}"),
            CsgError::InvalidMesh { reason, .. } => write!(f, "mesh is not a solid: {reason}"),
            CsgError::Library { status, .. } => write!(f, "mesh boolean failed: {status}"),
        }
    }
}

impl std::error::Error for CsgError {}

impl CsgError {
    pub fn path(&self) -> &[usize] {
        match self {
            CsgError::Primitive { path, .. }
            | CsgError::BadPlacement { path, .. }
            | CsgError::InvalidMesh { path, .. }
            | CsgError::Library { path, .. } => path,
        }
    }
}

/// Check that `m` is an affine transform with an invertible linear part.
pub fn check_placement(m: &Matrix4<f64>) -> Result<(), String> {
    if m.iter().any(|v| !v.is_finite()) {
        return Err("it has a non-finite entry".into());
    }
    let last = m.row(3);
    if last[0] != 0.0 || last[1] != 0.0 || last[2] != 0.0 || last[3] != 1.0 {
        return Err(format!(
            "its last row is [{}, {}, {}, {}], not [0, 0, 0, 1]",
            last[0], last[1], last[2], last[3]
        ));
    }
    let det = m.fixed_view::<3, 3>(0, 0).determinant();
    let scale = m
        .fixed_view::<3, 3>(0, 0)
        .norm()
        .powi(3)
        .max(f64::MIN_POSITIVE);
    if !(det.abs() > 1e-12 * scale) {
        return Err(format!("its linear part is singular (determinant {det})"));
    }
    Ok(())
}

impl CsgNode {
    pub fn new(shape: CsgShape) -> CsgNode {
        CsgNode {
            shape,
            placement: Matrix4::identity(),
        }
    }

    pub fn primitive(p: Primitive) -> CsgNode {
        CsgNode::new(CsgShape::Primitive(p))
    }

    pub fn mesh(m: TriMesh) -> CsgNode {
        CsgNode::new(CsgShape::Mesh(Arc::new(m)))
    }

    pub fn op(op: CsgOp, children: Vec<CsgNode>) -> CsgNode {
        CsgNode::new(CsgShape::Op(op, children))
    }

    /// The same node placed by `m` in front of its current placement.
    pub fn placed(mut self, m: Matrix4<f64>) -> CsgNode {
        self.placement = m * self.placement;
        self
    }

    /// Evaluate the tree to one closed, outward-oriented mesh (empty when the solid is).
    pub fn evaluate(&self) -> Result<TriMesh, CsgError> {
        let mut path = Vec::new();
        let solid = self.solid(&mut path)?;
        Ok(from_manifold(&solid))
    }

    fn solid(&self, path: &mut NodePath) -> Result<Manifold, CsgError> {
        check_placement(&self.placement).map_err(|reason| CsgError::BadPlacement {
            path: path.clone(),
            reason,
        })?;
        let local = match &self.shape {
            CsgShape::Primitive(p) => {
                let mesh = p.mesh().map_err(|error| CsgError::Primitive {
                    path: path.clone(),
                    error,
                })?;
                to_manifold(&mesh, path)?
            }
            CsgShape::Mesh(mesh) => {
                let report = validate(mesh);
                if let Some(issue) = report.issues.first() {
                    let more = report.issues.len() - 1;
                    let reason = if more > 0 {
                        format!("{issue} (and {more} more problems)")
                    } else {
                        issue.to_string()
                    };
                    return Err(CsgError::InvalidMesh {
                        path: path.clone(),
                        reason,
                    });
                }
                to_manifold(mesh, path)?
            }
            CsgShape::Op(op, children) => {
                let mut solids = Vec::with_capacity(children.len());
                for (i, child) in children.iter().enumerate() {
                    path.push(i);
                    let s = child.solid(path);
                    path.pop();
                    solids.push(s?);
                }
                combine(*op, solids)
            }
        };
        let result = if self.placement == Matrix4::identity() {
            local
        } else {
            local.transform(&to_mat3x4(&self.placement))
        };
        match result.status() {
            ManifoldStatus::NoError => Ok(result),
            status => Err(CsgError::Library {
                path: path.clone(),
                status: format!("{status:?}"),
            }),
        }
    }
}

fn combine(op: CsgOp, mut solids: Vec<Manifold>) -> Manifold {
    match op {
        CsgOp::Union => match solids.len() {
            0 => Manifold::empty(),
            1 => solids.remove(0),
            _ => Manifold::batch_boolean(&solids, OpType::Add),
        },
        CsgOp::Intersection => match solids.len() {
            0 => Manifold::empty(),
            1 => solids.remove(0),
            _ => Manifold::batch_boolean(&solids, OpType::Intersect),
        },
        CsgOp::Difference => match solids.len() {
            0 => Manifold::empty(),
            1 => solids.remove(0),
            _ => Manifold::batch_boolean(&solids, OpType::Subtract),
        },
    }
}

fn to_mat3x4(m: &Matrix4<f64>) -> Mat3x4 {
    let col = |j: usize| Vec3::new(m[(0, j)], m[(1, j)], m[(2, j)]);
    Mat3x4::from_cols(col(0), col(1), col(2), col(3))
}

/// A mesh as a Manifold solid.
fn to_manifold(mesh: &TriMesh, path: &NodePath) -> Result<Manifold, CsgError> {
    let mut gl = MeshGL64 {
        num_prop: 3,
        ..MeshGL64::default()
    };
    gl.vert_properties.reserve(mesh.vertices().len() * 3);
    for v in mesh.vertices() {
        gl.vert_properties.extend([v.x, v.y, v.z]);
    }
    gl.tri_verts.reserve(mesh.triangles().len() * 3);
    for t in mesh.triangles() {
        gl.tri_verts.extend(t.iter().map(|&i| u64::from(i)));
    }
    let solid = Manifold::from_mesh_gl64(&gl);
    match solid.status() {
        ManifoldStatus::NoError => Ok(solid),
        status => Err(CsgError::InvalidMesh {
            path: path.clone(),
            reason: format!("the boolean library rejects it ({status:?})"),
        }),
    }
}

/// A Manifold solid as a mesh.
fn from_manifold(solid: &Manifold) -> TriMesh {
    let gl = solid.get_mesh_gl64(0);
    let stride = (gl.num_prop as usize).max(3);
    let vertices: Vec<Point3<f64>> = gl
        .vert_properties
        .chunks_exact(stride)
        .map(|c| Point3::new(c[0], c[1], c[2]))
        .collect();
    let n = vertices.len();
    let triangles: Vec<[u32; 3]> = gl
        .tri_verts
        .chunks_exact(3)
        .filter_map(|c| {
            let t = [c[0], c[1], c[2]];
            t.iter()
                .all(|&i| (i as usize) < n)
                .then(|| t.map(|i| i as u32))
        })
        .collect();
    match TriMesh::new(vertices, triangles) {
        Ok(m) => m,
        // Out-of-range triangles were filtered just above.
        Err(e) => unreachable!("{e}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    fn unit_cube() -> CsgNode {
        CsgNode::primitive(Primitive::Box {
            size: Vector3::new(1.0, 1.0, 1.0),
        })
    }

    #[test]
    fn mirrored_placement_keeps_the_solid_outward() {
        let mirrored = unit_cube().placed(Matrix4::new_nonuniform_scaling(&Vector3::new(
            -2.0, 1.0, 1.0,
        )));
        let m = mirrored.evaluate().unwrap();
        assert!(validate(&m).is_valid());
        assert!((m.signed_volume() - 2.0).abs() < 1e-12);
    }

    #[test]
    fn empty_operations_and_disjoint_intersection_are_empty() {
        assert!(
            CsgNode::op(CsgOp::Union, vec![])
                .evaluate()
                .unwrap()
                .is_empty()
        );
        let far = unit_cube().placed(Matrix4::new_translation(&Vector3::new(5.0, 0.0, 0.0)));
        let m = CsgNode::op(CsgOp::Intersection, vec![unit_cube(), far])
            .evaluate()
            .unwrap();
        assert!(m.is_empty());
    }

    #[test]
    fn errors_name_the_node() {
        let bad = CsgNode::primitive(Primitive::Sphere {
            radius: -1.0,
            segments: 16,
        });
        let tree = CsgNode::op(CsgOp::Union, vec![unit_cube(), bad]);
        let e = tree.evaluate().unwrap_err();
        assert_eq!(e.path(), &[1]);
        let mut singular = unit_cube();
        singular.placement[(0, 0)] = 0.0;
        assert!(matches!(
            singular.evaluate(),
            Err(CsgError::BadPlacement { .. })
        ));
    }

    #[test]
    fn open_mesh_leaf_is_rejected() {
        let cube = crate::primitives::cuboid(Vector3::new(1.0, 1.0, 1.0)).unwrap();
        let open = TriMesh::new(cube.vertices().to_vec(), cube.triangles()[1..].to_vec()).unwrap();
        let e = CsgNode::mesh(open).evaluate().unwrap_err();
        assert!(matches!(e, CsgError::InvalidMesh { .. }), "{e}");
    }
}
