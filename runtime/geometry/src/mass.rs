//! Mass properties of uniform-density polyhedra and of assemblies of parts.
//!
//! Conventions (the same as trimesh and Pinocchio):
//! - the inertia tensor is `I = ∫ (|r|²·E − r·rᵀ) dm`, so products of inertia carry a
//!   minus sign (`I_xy = −∫ x·y dm`), and it is taken about the centre of mass, with axes
//!   parallel to the frame the mesh is given in;
//! - SI units: a mesh in metres with a density in kg/m³ gives kg and kg·m².
//!
//! [`MassProperties::of_mesh`] is Mirtich's polyhedral algorithm ("Fast and Accurate
//! Computation of Polyhedral Mass Properties", 1996) in Eberly's form for triangles
//! ("Polyhedral Mass Properties (Revisited)", 2002): the divergence theorem turns the ten
//! volume integrals of 1, x, y, z, x², y², z², xy, yz, zx into exact sums over the
//! triangles. It is exact for any closed, outward-oriented polyhedron. The sums are
//! taken about the centre of the mesh's bounds, so a part far from the origin loses no
//! digits.
//!
//! Assemblies follow the seed paper's equations 1–5: every part's tensor is rotated into
//! the assembly frame (R·J·Rᵀ), shifted by the parallel-axis theorem, and summed; the sum
//! is shifted to the assembly's centre of mass with `J + M·s̃·s̃` (the paper's equation 5
//! lacks the second s̃).

use crate::mesh::TriMesh;
use nalgebra::{Isometry3, Matrix3, Point3, Vector3};

/// Volume, mass, centre of mass and the inertia tensor about the centre of mass.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassProperties {
    pub volume: f64,
    pub mass: f64,
    pub com: Vector3<f64>,
    /// About `com`, axes parallel to the frame the properties are expressed in.
    pub inertia: Matrix3<f64>,
}

/// The skew (cross-product) matrix `s̃` with `s̃·v = s × v`.
pub fn skew(s: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -s.z, s.y, s.z, 0.0, -s.x, -s.y, s.x, 0.0)
}

/// Eberly's per-coordinate subexpressions for one triangle.
#[inline(always)]
fn subexpressions(w0: f64, w1: f64, w2: f64) -> (f64, f64, f64, f64, f64, f64) {
    let temp0 = w0 + w1;
    let f1 = temp0 + w2;
    let temp1 = w0 * w0;
    let temp2 = temp1 + w1 * temp0;
    let f2 = temp2 + w2 * f1;
    let f3 = w0 * temp1 + w1 * temp2 + w2 * f2;
    let g0 = f2 + w0 * (f1 + w0);
    let g1 = f2 + w1 * (f1 + w1);
    let g2 = f2 + w2 * (f1 + w2);
    (f1, f2, f3, g0, g1, g2)
}

/// The ten volume integrals ∫1, ∫x, ∫y, ∫z, ∫x², ∫y², ∫z², ∫xy, ∫yz, ∫zx over the solid
/// bounded by `triangles`, with coordinates taken relative to `origin`.
fn volume_integrals(
    triangles: impl Iterator<Item = [Point3<f64>; 3]>,
    origin: Point3<f64>,
) -> [f64; 10] {
    let mut s = [0.0f64; 10];
    for [p0, p1, p2] in triangles {
        let (a, b, c) = (p0 - origin, p1 - origin, p2 - origin);
        let d = (b - a).cross(&(c - a));
        let (f1x, f2x, f3x, g0x, g1x, g2x) = subexpressions(a.x, b.x, c.x);
        let (_, f2y, f3y, g0y, g1y, g2y) = subexpressions(a.y, b.y, c.y);
        let (_, f2z, f3z, g0z, g1z, g2z) = subexpressions(a.z, b.z, c.z);
        s[0] += d.x * f1x;
        s[1] += d.x * f2x;
        s[2] += d.y * f2y;
        s[3] += d.z * f2z;
        s[4] += d.x * f3x;
        s[5] += d.y * f3y;
        s[6] += d.z * f3z;
        s[7] += d.x * (a.y * g0x + b.y * g1x + c.y * g2x);
        s[8] += d.y * (a.z * g0y + b.z * g1y + c.z * g2y);
        s[9] += d.z * (a.x * g0z + b.x * g1z + c.x * g2z);
    }
    const SCALE: [f64; 10] = [
        1.0 / 6.0,
        1.0 / 24.0,
        1.0 / 24.0,
        1.0 / 24.0,
        1.0 / 60.0,
        1.0 / 60.0,
        1.0 / 60.0,
        1.0 / 120.0,
        1.0 / 120.0,
        1.0 / 120.0,
    ];
    for (v, k) in s.iter_mut().zip(SCALE) {
        *v *= k;
    }
    s
}

impl MassProperties {
    /// A body with no mass (the neutral element of [`MassProperties::combine`]).
    pub fn zero() -> MassProperties {
        MassProperties {
            volume: 0.0,
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        }
    }

    /// Mass properties of the solid bounded by a closed, outward-oriented `mesh` of
    /// uniform `density`. A mesh enclosing no volume gives [`MassProperties::zero`] with
    /// the centre of its bounds as `com`; check the mesh with [`crate::validate`] first.
    pub fn of_mesh(mesh: &TriMesh, density: f64) -> MassProperties {
        let Some((lo, hi)) = mesh.bounds() else {
            return MassProperties::zero();
        };
        let origin = nalgebra::center(&lo, &hi);
        let s = volume_integrals(mesh.triangle_corners(), origin);
        Self::from_integrals(&s, origin, density)
    }

    fn from_integrals(s: &[f64; 10], origin: Point3<f64>, density: f64) -> MassProperties {
        let volume = s[0];
        if !(volume.abs() > 0.0) || !volume.is_finite() {
            return MassProperties {
                com: origin.coords,
                ..MassProperties::zero()
            };
        }
        let c = Vector3::new(s[1], s[2], s[3]) / volume;
        // About `origin` (per unit density), then shifted to the centre of mass.
        let ixx = s[5] + s[6] - volume * (c.y * c.y + c.z * c.z);
        let iyy = s[4] + s[6] - volume * (c.z * c.z + c.x * c.x);
        let izz = s[4] + s[5] - volume * (c.x * c.x + c.y * c.y);
        let ixy = -(s[7] - volume * c.x * c.y);
        let iyz = -(s[8] - volume * c.y * c.z);
        let ixz = -(s[9] - volume * c.z * c.x);
        let inertia = Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz) * density;
        MassProperties {
            volume,
            mass: volume * density,
            com: origin.coords + c,
            inertia,
        }
    }

    /// The same body seen from a frame in which its own frame sits at `placement`
    /// (seed equation 2 without the shift): `com' = R·com + t`, `J' = R·J·Rᵀ`.
    pub fn transformed(&self, placement: &Isometry3<f64>) -> MassProperties {
        let r = placement.rotation.to_rotation_matrix();
        let r = r.matrix();
        MassProperties {
            volume: self.volume,
            mass: self.mass,
            com: placement.transform_point(&Point3::from(self.com)).coords,
            inertia: r * self.inertia * r.transpose(),
        }
    }

    /// Inertia about `point` (axes unchanged): `J − m·p̃·p̃` with `p = com − point`.
    pub fn inertia_about(&self, point: &Vector3<f64>) -> Matrix3<f64> {
        let p = skew(&(self.com - point));
        self.inertia - self.mass * p * p
    }

    /// Mass properties of bodies rigidly joined, all expressed in one frame: seed
    /// equations 1 (mass), 2–3 (tensors about the common origin), 4 (centre of mass) and
    /// 5, corrected (`J_cm = J_origin + M·s̃·s̃`). Parts must not overlap.
    pub fn combine(parts: &[MassProperties]) -> MassProperties {
        let mass: f64 = parts.iter().map(|p| p.mass).sum();
        let volume: f64 = parts.iter().map(|p| p.volume).sum();
        if !(mass.abs() > 0.0) {
            return MassProperties {
                volume,
                ..MassProperties::zero()
            };
        }
        // A reference point near the parts keeps the shifts small (exactness does not
        // depend on it; rounding does).
        let reference = parts.iter().map(|p| p.com).sum::<Vector3<f64>>() / parts.len() as f64;
        let about_reference: Matrix3<f64> = parts.iter().map(|p| p.inertia_about(&reference)).sum();
        let com = parts.iter().map(|p| p.com * p.mass).sum::<Vector3<f64>>() / mass;
        let s = skew(&(com - reference));
        MassProperties {
            volume,
            mass,
            com,
            inertia: about_reference + mass * s * s,
        }
    }

    /// Principal moments (ascending) of the inertia about the centre of mass.
    pub fn principal_moments(&self) -> Vector3<f64> {
        let e = self.inertia.symmetric_eigenvalues();
        let mut v = [e.x, e.y, e.z];
        v.sort_by(f64::total_cmp);
        Vector3::new(v[0], v[1], v[2])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitives::cuboid;
    use nalgebra::{Translation3, UnitQuaternion};

    #[test]
    fn unit_cube_about_its_centre() {
        let m = MassProperties::of_mesh(&cuboid(Vector3::new(1.0, 1.0, 1.0)).unwrap(), 2.0);
        assert!((m.mass - 2.0).abs() < 1e-15);
        assert!((m.inertia - Matrix3::identity() * (2.0 / 6.0)).norm() < 1e-15);
    }

    #[test]
    fn skew_is_the_cross_product() {
        let a = Vector3::new(1.0, -2.0, 3.0);
        let b = Vector3::new(0.5, 4.0, -1.0);
        assert!((skew(&a) * b - a.cross(&b)).norm() < 1e-15);
    }

    #[test]
    fn combine_of_one_part_is_the_part() {
        let m = MassProperties::of_mesh(&cuboid(Vector3::new(1.0, 2.0, 3.0)).unwrap(), 1.0)
            .transformed(&Isometry3::from_parts(
                Translation3::new(1.0, 2.0, 3.0),
                UnitQuaternion::from_euler_angles(0.3, 0.2, 0.1),
            ));
        let c = MassProperties::combine(&[m]);
        assert!((c.com - m.com).norm() < 1e-14);
        assert!((c.inertia - m.inertia).norm() < 1e-13);
    }

    #[test]
    fn empty_mesh_has_zero_mass() {
        assert_eq!(MassProperties::of_mesh(&TriMesh::default(), 1.0).mass, 0.0);
        assert_eq!(MassProperties::combine(&[]).mass, 0.0);
    }
}
