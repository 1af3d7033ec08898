//! Indexed triangle meshes.
//!
//! Invariant kept by every constructor: each vertex index of each triangle is smaller than
//! the number of vertices, so code that reads a triangle's corners may index directly.
//! Nothing else is assumed here (a mesh may be open, inconsistently oriented or contain
//! degenerate faces); [`crate::validate`] says what is wrong with one.

use nalgebra::{Matrix4, Point3, Vector3};
use std::fmt;

/// An indexed triangle mesh. Triangles are counter-clockwise seen from outside, so a
/// closed mesh with outward normals has a positive signed volume.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    vertices: Vec<Point3<f64>>,
    triangles: Vec<[u32; 3]>,
}

/// A triangle refers to a vertex the mesh does not have.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct IndexOutOfRange {
    pub triangle: usize,
    pub index: u32,
    pub vertex_count: usize,
}

impl fmt::Display for IndexOutOfRange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "triangle {} refers to vertex {} but the mesh has {} vertices",
            self.triangle, self.index, self.vertex_count
        )
    }
}

impl std::error::Error for IndexOutOfRange {}

impl TriMesh {
    /// A mesh from vertices and triangles; fails when a triangle refers to a missing vertex.
    pub fn new(
        vertices: Vec<Point3<f64>>,
        triangles: Vec<[u32; 3]>,
    ) -> Result<TriMesh, IndexOutOfRange> {
        let n = vertices.len();
        for (t, tri) in triangles.iter().enumerate() {
            if let Some(&index) = tri.iter().find(|&&i| i as usize >= n) {
                return Err(IndexOutOfRange {
                    triangle: t,
                    index,
                    vertex_count: n,
                });
            }
        }
        Ok(TriMesh {
            vertices,
            triangles,
        })
    }

    pub fn vertices(&self) -> &[Point3<f64>] {
        &self.vertices
    }

    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    pub fn is_empty(&self) -> bool {
        self.triangles.is_empty()
    }

    /// The three corners of triangle `t` (`t < triangles().len()`).
    pub fn corners(&self, t: usize) -> [Point3<f64>; 3] {
        let [a, b, c] = self.triangles[t];
        // Indices are in range: kept by every constructor (module invariant).
        [
            self.vertices[a as usize],
            self.vertices[b as usize],
            self.vertices[c as usize],
        ]
    }

    /// Iterate over the corners of every triangle.
    pub fn triangle_corners(&self) -> impl Iterator<Item = [Point3<f64>; 3]> + '_ {
        (0..self.triangles.len()).map(|t| self.corners(t))
    }

    /// Apply a homogeneous transform to every vertex. A transform that mirrors
    /// (negative determinant of its linear part) also reverses every triangle, so that a
    /// closed outward-oriented mesh stays outward-oriented.
    pub fn transform(&mut self, m: &Matrix4<f64>) {
        for v in &mut self.vertices {
            *v = m.transform_point(v);
        }
        let linear = m.fixed_view::<3, 3>(0, 0).into_owned();
        if linear.determinant() < 0.0 {
            self.flip();
        }
    }

    /// A transformed copy.
    pub fn transformed(&self, m: &Matrix4<f64>) -> TriMesh {
        let mut c = self.clone();
        c.transform(m);
        c
    }

    /// Reverse the orientation of every triangle.
    pub fn flip(&mut self) {
        for t in &mut self.triangles {
            t.swap(1, 2);
        }
    }

    /// Append another mesh (its vertices are not merged with ours).
    pub fn append(&mut self, other: &TriMesh) {
        let offset = self.vertices.len() as u32;
        self.vertices.extend_from_slice(&other.vertices);
        self.triangles.extend(
            other
                .triangles
                .iter()
                .map(|t| [t[0] + offset, t[1] + offset, t[2] + offset]),
        );
    }

    /// Axis-aligned bounds `(min, max)`, or `None` for a mesh without vertices.
    pub fn bounds(&self) -> Option<(Point3<f64>, Point3<f64>)> {
        let first = *self.vertices.first()?;
        let mut lo = first;
        let mut hi = first;
        for v in &self.vertices {
            lo = lo.inf(v);
            hi = hi.sup(v);
        }
        Some((lo, hi))
    }

    /// Signed volume enclosed (positive for a closed outward-oriented mesh).
    pub fn signed_volume(&self) -> f64 {
        let origin = self
            .bounds()
            .map(|(lo, hi)| nalgebra::center(&lo, &hi))
            .unwrap_or_else(Point3::origin);
        self.triangle_corners()
            .map(|[a, b, c]| {
                let (a, b, c) = (a - origin, b - origin, c - origin);
                a.dot(&b.cross(&c))
            })
            .sum::<f64>()
            / 6.0
    }

    /// Total surface area.
    pub fn surface_area(&self) -> f64 {
        self.triangle_corners()
            .map(|[a, b, c]| 0.5 * (b - a).cross(&(c - a)).norm())
            .sum()
    }

    /// Unnormalised normal (twice the area) of triangle `t`.
    pub fn area_normal(&self, t: usize) -> Vector3<f64> {
        let [a, b, c] = self.corners(t);
        (b - a).cross(&(c - a))
    }

    /// Merge vertices with bit-identical coordinates (what STL import needs: STL stores
    /// every triangle's corners separately). Triangles keep their order.
    pub fn weld_exact(&mut self) {
        // Sort vertex ids by their coordinates' bits; equal points become neighbours.
        // (+0.0 and -0.0 are the same point: adding 0.0 turns -0.0 into +0.0.)
        let key = |v: &Point3<f64>| [v.x + 0.0, v.y + 0.0, v.z + 0.0].map(f64::to_bits);
        let mut order: Vec<([u64; 3], u32)> = self
            .vertices
            .iter()
            .enumerate()
            .map(|(i, v)| (key(v), i as u32))
            .collect();
        order.sort_unstable();
        let mut remap = vec![0u32; self.vertices.len()];
        let mut new_vertices: Vec<Point3<f64>> = Vec::new();
        let mut last: Option<[u64; 3]> = None;
        for &(k, i) in &order {
            if last != Some(k) {
                new_vertices.push(self.vertices[i as usize]); // ids come from 0..len
                last = Some(k);
            }
            remap[i as usize] = (new_vertices.len() - 1) as u32;
        }
        for t in &mut self.triangles {
            // every old index is < remap.len() by the module invariant
            *t = t.map(|i| remap[i as usize]);
        }
        self.vertices = new_vertices;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tetra() -> TriMesh {
        TriMesh::new(
            vec![
                Point3::new(0.0, 0.0, 0.0),
                Point3::new(1.0, 0.0, 0.0),
                Point3::new(0.0, 1.0, 0.0),
                Point3::new(0.0, 0.0, 1.0),
            ],
            vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
        )
        .unwrap()
    }

    #[test]
    fn rejects_out_of_range_index() {
        let e = TriMesh::new(vec![Point3::origin()], vec![[0, 0, 5]]).unwrap_err();
        assert_eq!(e.index, 5);
        assert_eq!(e.triangle, 0);
    }

    #[test]
    fn volume_and_mirror_keep_orientation() {
        let mut m = tetra();
        assert!((m.signed_volume() - 1.0 / 6.0).abs() < 1e-15);
        m.transform(&Matrix4::new_nonuniform_scaling(&Vector3::new(
            -1.0, 1.0, 1.0,
        )));
        assert!((m.signed_volume() - 1.0 / 6.0).abs() < 1e-15);
    }

    #[test]
    fn weld_merges_equal_points() {
        let mut a = tetra();
        let b = tetra();
        a.append(&b);
        assert_eq!(a.vertices().len(), 8);
        a.weld_exact();
        assert_eq!(a.vertices().len(), 4);
        assert_eq!(a.triangles().len(), 8);
    }
}
