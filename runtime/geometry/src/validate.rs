//! Mesh validation: is a mesh the boundary of a solid?
//!
//! A mesh passes when it is non-empty, every triangle has three distinct corners and a
//! non-zero area, every edge is shared by exactly two triangles that traverse it in
//! opposite directions (closed, 2-manifold, consistently oriented) and its signed volume
//! is positive (normals point outwards). Every finding names the triangle(s) and vertex
//! indices concerned, so a user can find the fault in a modelling tool.

use crate::mesh::TriMesh;
use std::fmt;

/// Relative area below which a triangle counts as degenerate: |(b−a)×(c−a)| compared
/// with the square of its longest edge (a sliver with this ratio has an angle of about
/// 1e-12 rad).
pub const DEGENERATE_RATIO: f64 = 1e-12;

/// One thing wrong with a mesh.
#[derive(Clone, Debug, PartialEq)]
pub enum MeshIssue {
    /// The mesh has no triangles.
    Empty,
    /// A triangle uses the same vertex twice.
    RepeatedVertex { triangle: usize },
    /// A triangle has (numerically) zero area.
    ZeroArea { triangle: usize },
    /// An edge belongs to one triangle only: the mesh has a hole there.
    OpenEdge { a: u32, b: u32, triangle: usize },
    /// An edge belongs to more than two triangles.
    NonManifoldEdge {
        a: u32,
        b: u32,
        triangles: Vec<usize>,
    },
    /// Two triangles traverse edge a→b in the same direction: one of them is flipped.
    InconsistentOrientation {
        a: u32,
        b: u32,
        triangles: [usize; 2],
    },
    /// The mesh is closed but encloses a negative volume: all normals point inwards.
    InsideOut { signed_volume: f64 },
}

impl fmt::Display for MeshIssue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MeshIssue::Empty => write!(f, "the mesh has no triangles"),
            MeshIssue::RepeatedVertex { triangle } => {
                write!(f, "triangle {triangle} uses one vertex twice")
            }
            MeshIssue::ZeroArea { triangle } => write!(f, "triangle {triangle} has zero area"),
            MeshIssue::OpenEdge { a, b, triangle } => write!(
                f,
                "edge {a}-{b} of triangle {triangle} has no neighbour: the mesh is open"
            ),
            MeshIssue::NonManifoldEdge { a, b, triangles } => write!(
                f,
                "edge {a}-{b} is shared by {} triangles ({}): not a 2-manifold",
                triangles.len(),
                triangles
                    .iter()
                    .map(|t| t.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            MeshIssue::InconsistentOrientation { a, b, triangles } => write!(
                f,
                "triangles {} and {} both run along edge {a}->{b}: one is flipped",
                triangles[0], triangles[1]
            ),
            MeshIssue::InsideOut { signed_volume } => write!(
                f,
                "the mesh encloses a negative volume ({signed_volume}): its normals point inwards"
            ),
        }
    }
}

/// What [`validate`] found.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeshReport {
    pub issues: Vec<MeshIssue>,
}

impl MeshReport {
    pub fn is_valid(&self) -> bool {
        self.issues.is_empty()
    }
}

/// Check that `mesh` bounds a solid (see the module documentation).
pub fn validate(mesh: &TriMesh) -> MeshReport {
    let mut issues = Vec::new();
    if mesh.is_empty() {
        issues.push(MeshIssue::Empty);
        return MeshReport { issues };
    }
    // Every directed edge as (smaller index, larger index, triangle, runs low -> high),
    // sorted so that the uses of one undirected edge are adjacent: cheaper than a hash
    // map of vectors for million-triangle meshes, and the report order is deterministic.
    let mut uses: Vec<(u32, u32, u32, bool)> = Vec::with_capacity(mesh.triangles().len() * 3);
    for (t, tri) in mesh.triangles().iter().enumerate() {
        let [a, b, c] = *tri;
        if a == b || b == c || c == a {
            issues.push(MeshIssue::RepeatedVertex { triangle: t });
            continue;
        }
        let [pa, pb, pc] = mesh.corners(t);
        let longest = (pb - pa)
            .norm_squared()
            .max((pc - pb).norm_squared())
            .max((pa - pc).norm_squared());
        let twice_area = (pb - pa).cross(&(pc - pa)).norm();
        if !(twice_area > DEGENERATE_RATIO * longest) {
            issues.push(MeshIssue::ZeroArea { triangle: t });
        }
        for (p, q) in [(a, b), (b, c), (c, a)] {
            uses.push((p.min(q), p.max(q), t as u32, p < q));
        }
    }
    uses.sort_unstable();
    let mut topology_ok = true;
    for group in uses.chunk_by(|x, y| (x.0, x.1) == (y.0, y.1)) {
        let (lo, hi) = (group[0].0, group[0].1); // chunks are never empty
        match group {
            [(_, _, t, forward)] => {
                topology_ok = false;
                let (a, b) = if *forward { (lo, hi) } else { (hi, lo) };
                issues.push(MeshIssue::OpenEdge {
                    a,
                    b,
                    triangle: *t as usize,
                });
            }
            [(_, _, t0, f0), (_, _, t1, f1)] => {
                if f0 == f1 {
                    topology_ok = false;
                    let (a, b) = if *f0 { (lo, hi) } else { (hi, lo) };
                    issues.push(MeshIssue::InconsistentOrientation {
                        a,
                        b,
                        triangles: [*t0 as usize, *t1 as usize],
                    });
                }
            }
            _ => {
                topology_ok = false;
                issues.push(MeshIssue::NonManifoldEdge {
                    a: lo,
                    b: hi,
                    triangles: group.iter().map(|u| u.2 as usize).collect(),
                });
            }
        }
    }
    if topology_ok {
        let v = mesh.signed_volume();
        if !(v > 0.0) {
            issues.push(MeshIssue::InsideOut { signed_volume: v });
        }
    }
    MeshReport { issues }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point3;

    fn tetra(tris: Vec<[u32; 3]>) -> TriMesh {
        TriMesh::new(
            vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(0.0, 1.0, 0.0),
                Point3::new(0.0, 0.0, 1.0),
            ],
            tris,
        )
        .unwrap()
    }

    #[test]
    fn closed_tetrahedron_is_valid() {
        assert!(validate(&tetra(vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])).is_valid());
    }

    #[test]
    fn missing_face_is_open() {
        let r = validate(&tetra(vec![[0, 2, 1], [0, 1, 3], [0, 3, 2]]));
        assert_eq!(r.issues.len(), 3);
        assert!(
            r.issues
                .iter()
                .all(|i| matches!(i, MeshIssue::OpenEdge { .. }))
        );
        assert!(r.issues.contains(&MeshIssue::OpenEdge {
            a: 2,
            b: 1,
            triangle: 0
        }));
    }

    #[test]
    fn flipped_face_is_reported_with_both_triangles() {
        let r = validate(&tetra(vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 3, 2]]));
        assert!(r.issues.iter().any(|i| matches!(
            i,
            MeshIssue::InconsistentOrientation { triangles, .. } if triangles.contains(&3)
        )));
    }

    #[test]
    fn all_flipped_is_inside_out() {
        let r = validate(&tetra(vec![[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]]));
        assert!(matches!(r.issues.as_slice(), [MeshIssue::InsideOut { .. }]));
    }

    #[test]
    fn degenerate_and_empty() {
        let r = validate(&tetra(vec![[0, 0, 1]]));
        assert_eq!(r.issues[0], MeshIssue::RepeatedVertex { triangle: 0 });
        let m = TriMesh::new(
            vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(2.0, 0.0, 0.0),
            ],
            vec![[0, 1, 2]],
        )
        .unwrap();
        assert!(
            validate(&m)
                .issues
                .contains(&MeshIssue::ZeroArea { triangle: 0 })
        );
        assert_eq!(validate(&TriMesh::default()).issues, vec![MeshIssue::Empty]);
    }

    #[test]
    fn three_triangles_on_an_edge_are_non_manifold() {
        let m = TriMesh::new(
            vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(0.0, 1.0, 0.0),
                Point3::new(0.0, -1.0, 0.0),
                Point3::new(0.0, 0.0, 1.0),
            ],
            vec![[0, 1, 2], [1, 0, 3], [0, 1, 4]],
        )
        .unwrap();
        assert!(
            validate(&m)
                .issues
                .iter()
                .any(|i| matches!(i, MeshIssue::NonManifoldEdge { a: 0, b: 1, .. }))
        );
    }
}
