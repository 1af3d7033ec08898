//! Spatial vector algebra (Featherstone, "Rigid Body Dynamics Algorithms", 2008), in the
//! local-frame form Pinocchio uses.
//!
//! Conventions kept by every type here:
//! - a [`Motion`] (twist or spatial acceleration) and a [`Force`] (wrench) are pairs of
//!   3-vectors, linear part first: `(v, ω)` and `(f, n)`, both taken at the origin of the
//!   frame they are expressed in;
//! - an [`Se3`] `X` with rotation `R` and translation `p` maps coordinates of its child
//!   frame to its parent frame: `x_parent = R x_child + p`; [`Se3::act_motion`] and
//!   [`Se3::act_force`] carry spatial vectors from child to parent, the `_inv` variants
//!   back again;
//! - an [`Inertia`] is stored as mass, first moment `h = m c` and rotational inertia
//!   about the frame origin, so adding two bodies is adding their fields;
//! - an [`ArticulatedInertia`] is a symmetric 6×6 operator stored as three 3×3 blocks.
//!
//! Everything is fixed-size and `Copy`: no heap allocation.

use nalgebra::{Matrix3, Matrix4, Vector3};

pub type Vec3 = Vector3<f64>;
pub type Mat3 = Matrix3<f64>;

/// The skew matrix `[a]×` with `[a]× b = a × b`.
#[inline]
pub fn skew(a: &Vec3) -> Mat3 {
    Mat3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// A rigid transform (rotation then translation), child frame to parent frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Se3 {
    pub rot: Mat3,
    pub trans: Vec3,
}

impl Default for Se3 {
    fn default() -> Self {
        Se3::identity()
    }
}

impl Se3 {
    pub fn identity() -> Se3 {
        Se3 {
            rot: Mat3::identity(),
            trans: Vec3::zeros(),
        }
    }

    pub fn new(rot: Mat3, trans: Vec3) -> Se3 {
        Se3 { rot, trans }
    }

    pub fn from_translation(trans: Vec3) -> Se3 {
        Se3 {
            rot: Mat3::identity(),
            trans,
        }
    }

    pub fn rot_x(angle: f64) -> Se3 {
        let (s, c) = angle.sin_cos();
        Se3::new(
            Mat3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c),
            Vec3::zeros(),
        )
    }

    pub fn rot_y(angle: f64) -> Se3 {
        let (s, c) = angle.sin_cos();
        Se3::new(
            Mat3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c),
            Vec3::zeros(),
        )
    }

    pub fn rot_z(angle: f64) -> Se3 {
        let (s, c) = angle.sin_cos();
        Se3::new(
            Mat3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
            Vec3::zeros(),
        )
    }

    pub fn trans_x(d: f64) -> Se3 {
        Se3::from_translation(Vec3::new(d, 0.0, 0.0))
    }

    pub fn trans_z(d: f64) -> Se3 {
        Se3::from_translation(Vec3::new(0.0, 0.0, d))
    }

    /// URDF's `xyz`/`rpy`: rotation `Rz(yaw)·Ry(pitch)·Rx(roll)`, then the translation.
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Se3 {
        let r = Se3::rot_z(rpy[2]) * Se3::rot_y(rpy[1]) * Se3::rot_x(rpy[0]);
        Se3::new(r.rot, Vec3::new(xyz[0], xyz[1], xyz[2]))
    }

    /// A transform from a position and a unit quaternion `(w, x, y, z)`. The quaternion
    /// is normalised here; a zero quaternion gives `None`.
    pub fn from_position_quaternion(p: [f64; 3], q: [f64; 4]) -> Option<Se3> {
        let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
        if !n.is_finite() || n < 1e-12 {
            return None;
        }
        let quat = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            q[0] / n,
            q[1] / n,
            q[2] / n,
            q[3] / n,
        ));
        Some(Se3::new(
            quat.to_rotation_matrix().into_inner(),
            Vec3::new(p[0], p[1], p[2]),
        ))
    }

    /// The unit quaternion `(w, x, y, z)` of the rotation, `w >= 0`.
    pub fn quaternion_wxyz(&self) -> [f64; 4] {
        let rot = nalgebra::Rotation3::from_matrix_unchecked(self.rot);
        let q = nalgebra::UnitQuaternion::from_rotation_matrix(&rot);
        let s = if q.w < 0.0 { -1.0 } else { 1.0 };
        [s * q.w, s * q.i, s * q.j, s * q.k]
    }

    pub fn from_matrix(m: &Matrix4<f64>) -> Se3 {
        Se3::new(
            m.fixed_view::<3, 3>(0, 0).into_owned(),
            m.fixed_view::<3, 1>(0, 3).into_owned(),
        )
    }

    pub fn to_matrix(&self) -> Matrix4<f64> {
        let mut m = Matrix4::identity();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rot);
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.trans);
        m
    }

    /// The 4×4 homogeneous matrix as rows.
    pub fn to_rows(&self) -> [[f64; 4]; 4] {
        let m = self.to_matrix();
        let mut out = [[0.0; 4]; 4];
        for (r, row) in out.iter_mut().enumerate() {
            for (c, v) in row.iter_mut().enumerate() {
                *v = m[(r, c)];
            }
        }
        out
    }

    pub fn inverse(&self) -> Se3 {
        let rt = self.rot.transpose();
        Se3::new(rt, -(rt * self.trans))
    }

    #[inline]
    pub fn act_point(&self, p: &Vec3) -> Vec3 {
        self.rot * p + self.trans
    }

    /// `self · Rz(angle)` for a revolute joint about the local z axis, without building
    /// the rotation: only the first two columns change.
    #[inline]
    pub fn times_rot_z(&self, sin: f64, cos: f64) -> Se3 {
        let c0 = self.rot.column(0).into_owned();
        let c1 = self.rot.column(1).into_owned();
        let mut rot = self.rot;
        rot.set_column(0, &(c0 * cos + c1 * sin));
        rot.set_column(1, &(c1 * cos - c0 * sin));
        Se3::new(rot, self.trans)
    }

    /// `self · Tz(d)` for a prismatic joint along the local z axis.
    #[inline]
    pub fn times_trans_z(&self, d: f64) -> Se3 {
        Se3::new(self.rot, self.trans + self.rot.column(2) * d)
    }

    /// A motion in child coordinates, expressed in the parent frame.
    #[inline]
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let ang = self.rot * m.ang;
        Motion {
            lin: self.rot * m.lin + self.trans.cross(&ang),
            ang,
        }
    }

    /// A motion in parent coordinates, expressed in the child frame.
    #[inline]
    pub fn act_inv_motion(&self, m: &Motion) -> Motion {
        let rt = self.rot.transpose();
        Motion {
            lin: rt * (m.lin - self.trans.cross(&m.ang)),
            ang: rt * m.ang,
        }
    }

    /// A force in child coordinates, expressed in the parent frame.
    #[inline]
    pub fn act_force(&self, f: &Force) -> Force {
        let lin = self.rot * f.lin;
        Force {
            lin,
            ang: self.rot * f.ang + self.trans.cross(&lin),
        }
    }

    /// A force in parent coordinates, expressed in the child frame.
    #[inline]
    pub fn act_inv_force(&self, f: &Force) -> Force {
        let rt = self.rot.transpose();
        Force {
            lin: rt * f.lin,
            ang: rt * (f.ang - self.trans.cross(&f.lin)),
        }
    }

    /// A rigid-body inertia in child coordinates, expressed in the parent frame.
    pub fn act_inertia(&self, i: &Inertia) -> Inertia {
        let rh = self.rot * i.h;
        let t = self.trans;
        let rot_io = self.rot * i.i_o * self.rot.transpose();
        // I_O' = R I_O Rᵀ − (Rh tᵀ + t (Rh)ᵀ + m t tᵀ) + (2 Rh·t + m |t|²) E, the parallel
        // axis theorem written for inertia about the origin (derivation in the module docs
        // of `docs/simulator-robots.md`).
        let outer = rh * t.transpose() + t * rh.transpose() + t * t.transpose() * i.mass;
        let diag = 2.0 * rh.dot(&t) + i.mass * t.norm_squared();
        Inertia {
            mass: i.mass,
            h: rh + t * i.mass,
            i_o: rot_io - outer + Mat3::identity() * diag,
        }
    }

    /// An articulated inertia in child coordinates, expressed in the parent frame.
    pub fn act_articulated(&self, ia: &ArticulatedInertia) -> ArticulatedInertia {
        let r = &self.rot;
        let rt = r.transpose();
        let a = r * ia.a * rt;
        let b = r * ia.b * rt;
        let c = r * ia.c * rt;
        let t = skew(&self.trans);
        let at = a * t;
        let tb = t * b;
        // Blocks after moving the reference point by t (f = A v + B ω, n = Bᵀ v + C ω):
        // A' = A, B' = B − A T, C' = C − Bᵀ T + T B − T A T with T = [t]×.
        ArticulatedInertia {
            a,
            b: b - at,
            c: c + tb + tb.transpose() - t * at,
        }
    }
}

impl std::ops::Mul for Se3 {
    type Output = Se3;
    #[inline]
    fn mul(self, o: Se3) -> Se3 {
        Se3::new(self.rot * o.rot, self.rot * o.trans + self.trans)
    }
}

/// A spatial motion vector: linear velocity `lin` of the frame origin, angular `ang`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Motion {
    pub lin: Vec3,
    pub ang: Vec3,
}

impl Motion {
    pub fn zero() -> Motion {
        Motion::default()
    }

    pub fn new(lin: Vec3, ang: Vec3) -> Motion {
        Motion { lin, ang }
    }

    /// Spatial cross product `self × m` (motion on motion).
    #[inline]
    pub fn cross_motion(&self, m: &Motion) -> Motion {
        Motion {
            lin: self.ang.cross(&m.lin) + self.lin.cross(&m.ang),
            ang: self.ang.cross(&m.ang),
        }
    }

    /// `self × S q̇` for a revolute joint about z: `S q̇ = (0, q̇ e_z)`.
    #[inline]
    pub fn cross_rot_z(&self, w: f64) -> Motion {
        Motion {
            lin: Vec3::new(self.lin.y * w, -self.lin.x * w, 0.0),
            ang: Vec3::new(self.ang.y * w, -self.ang.x * w, 0.0),
        }
    }

    /// `self × S q̇` for a prismatic joint along z: `S q̇ = (q̇ e_z, 0)`.
    #[inline]
    pub fn cross_trans_z(&self, v: f64) -> Motion {
        Motion {
            lin: Vec3::new(self.ang.y * v, -self.ang.x * v, 0.0),
            ang: Vec3::zeros(),
        }
    }

    /// Dual cross product `self ×* f` (motion on force).
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            lin: self.ang.cross(&f.lin),
            ang: self.ang.cross(&f.ang) + self.lin.cross(&f.lin),
        }
    }
}

impl std::ops::Add for Motion {
    type Output = Motion;
    #[inline]
    fn add(self, o: Motion) -> Motion {
        Motion::new(self.lin + o.lin, self.ang + o.ang)
    }
}

impl std::ops::Sub for Motion {
    type Output = Motion;
    #[inline]
    fn sub(self, o: Motion) -> Motion {
        Motion::new(self.lin - o.lin, self.ang - o.ang)
    }
}

/// A spatial force vector: force `lin`, moment `ang` about the frame origin.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Force {
    pub lin: Vec3,
    pub ang: Vec3,
}

impl Force {
    pub fn zero() -> Force {
        Force::default()
    }

    pub fn new(lin: Vec3, ang: Vec3) -> Force {
        Force { lin, ang }
    }

    /// The power pairing `fᵀ m`.
    #[inline]
    pub fn dot(&self, m: &Motion) -> f64 {
        self.lin.dot(&m.lin) + self.ang.dot(&m.ang)
    }
}

impl std::ops::Add for Force {
    type Output = Force;
    #[inline]
    fn add(self, o: Force) -> Force {
        Force::new(self.lin + o.lin, self.ang + o.ang)
    }
}

impl std::ops::Sub for Force {
    type Output = Force;
    #[inline]
    fn sub(self, o: Force) -> Force {
        Force::new(self.lin - o.lin, self.ang - o.ang)
    }
}

impl std::ops::Mul<f64> for Force {
    type Output = Force;
    #[inline]
    fn mul(self, s: f64) -> Force {
        Force::new(self.lin * s, self.ang * s)
    }
}

/// Rigid-body inertia: mass, first moment `h = m·c` and rotational inertia `i_o` about
/// the frame origin (not about the centre of mass).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia {
    pub mass: f64,
    pub h: Vec3,
    pub i_o: Mat3,
}

impl Default for Inertia {
    fn default() -> Self {
        Inertia::zero()
    }
}

impl Inertia {
    pub fn zero() -> Inertia {
        Inertia {
            mass: 0.0,
            h: Vec3::zeros(),
            i_o: Mat3::zeros(),
        }
    }

    /// From mass, centre of mass and the inertia tensor about the centre of mass.
    pub fn from_com(mass: f64, com: Vec3, i_com: Mat3) -> Inertia {
        let shift = (Mat3::identity() * com.norm_squared() - com * com.transpose()) * mass;
        Inertia {
            mass,
            h: com * mass,
            i_o: i_com + shift,
        }
    }

    /// The centre of mass (the origin for a massless body).
    pub fn com(&self) -> Vec3 {
        if self.mass > 0.0 {
            self.h / self.mass
        } else {
            Vec3::zeros()
        }
    }

    /// The inertia tensor about the centre of mass.
    pub fn i_com(&self) -> Mat3 {
        let c = self.com();
        self.i_o - (Mat3::identity() * c.norm_squared() - c * c.transpose()) * self.mass
    }

    /// `I v`: the momentum of a body moving with twist `v`.
    #[inline]
    pub fn mul_motion(&self, v: &Motion) -> Force {
        Force {
            lin: v.lin * self.mass - self.h.cross(&v.ang),
            ang: self.i_o * v.ang + self.h.cross(&v.lin),
        }
    }

    /// `I S` for a revolute joint about z (column 6 of the 6×6 matrix).
    #[inline]
    pub fn mul_rot_z(&self) -> Force {
        Force {
            lin: Vec3::new(-self.h.y, self.h.x, 0.0),
            ang: self.i_o.column(2).into_owned(),
        }
    }

    /// `I S` for a prismatic joint along z.
    #[inline]
    pub fn mul_trans_z(&self) -> Force {
        Force {
            lin: Vec3::new(0.0, 0.0, self.mass),
            ang: Vec3::new(self.h.y, -self.h.x, 0.0),
        }
    }
}

impl std::ops::Add for Inertia {
    type Output = Inertia;
    #[inline]
    fn add(self, o: Inertia) -> Inertia {
        Inertia {
            mass: self.mass + o.mass,
            h: self.h + o.h,
            i_o: self.i_o + o.i_o,
        }
    }
}

impl std::ops::AddAssign for Inertia {
    #[inline]
    fn add_assign(&mut self, o: Inertia) {
        self.mass += o.mass;
        self.h += o.h;
        self.i_o += o.i_o;
    }
}

/// A symmetric 6×6 articulated-body inertia: `f = A v + B ω`, `n = Bᵀ v + C ω`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArticulatedInertia {
    pub a: Mat3,
    pub b: Mat3,
    pub c: Mat3,
}

impl Default for ArticulatedInertia {
    fn default() -> Self {
        ArticulatedInertia {
            a: Mat3::zeros(),
            b: Mat3::zeros(),
            c: Mat3::zeros(),
        }
    }
}

impl From<&Inertia> for ArticulatedInertia {
    fn from(i: &Inertia) -> Self {
        ArticulatedInertia {
            a: Mat3::identity() * i.mass,
            b: -skew(&i.h),
            c: i.i_o,
        }
    }
}

impl ArticulatedInertia {
    #[inline]
    pub fn mul_motion(&self, v: &Motion) -> Force {
        Force {
            lin: self.a * v.lin + self.b * v.ang,
            ang: self.b.tr_mul(&v.lin) + self.c * v.ang,
        }
    }

    /// `Ia S` for a revolute joint about z.
    #[inline]
    pub fn mul_rot_z(&self) -> Force {
        Force {
            lin: self.b.column(2).into_owned(),
            ang: self.c.column(2).into_owned(),
        }
    }

    /// `Ia S` for a prismatic joint along z.
    #[inline]
    pub fn mul_trans_z(&self) -> Force {
        Force {
            lin: self.a.column(2).into_owned(),
            ang: self.b.row(2).transpose(),
        }
    }

    /// `self − u uᵀ · s`, the rank-one update of ABA's second pass.
    #[inline]
    pub fn sub_outer(&mut self, u: &Force, s: f64) {
        let fl = u.lin * s;
        let fa = u.ang * s;
        self.a -= fl * u.lin.transpose();
        self.b -= fl * u.ang.transpose();
        self.c -= fa * u.ang.transpose();
    }
}

impl std::ops::AddAssign for ArticulatedInertia {
    #[inline]
    fn add_assign(&mut self, o: ArticulatedInertia) {
        self.a += o.a;
        self.b += o.b;
        self.c += o.c;
    }
}

/// The rotation vector (axis × angle) of a rotation matrix: the logarithm of SO(3).
/// Stable near 0 and near π.
pub fn rotation_log(r: &Mat3) -> Vec3 {
    // sin θ · axis from the skew part and cos θ from the trace: atan2 keeps full precision
    // for small angles, where acos of the trace alone loses half the digits (an error of
    // about 1e-8 rad near the identity, which IK convergence tests would see).
    let v = Vec3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    ) * 0.5;
    let s = v.norm();
    let c = (r.trace() - 1.0) * 0.5;
    if c > 0.0 || s > 1e-6 {
        let theta = s.atan2(c);
        if s < 1e-300 {
            return Vec3::zeros();
        }
        return v * (theta / s);
    }
    // Near π the skew part vanishes: take the axis from the symmetric part,
    // (R + Rᵀ)/2 = c I + (1 − c) a aᵀ, using its largest diagonal entry, and its sign from
    // the (small) skew part.
    let theta = s.atan2(c);
    let b = (r + r.transpose()) * 0.5 - Mat3::identity() * c;
    let k = (0..3).fold(0, |k, i| if b[(i, i)] > b[(k, k)] { i } else { k });
    let col: Vec3 = b.column(k).into_owned();
    let n = col.norm();
    if n < 1e-300 {
        return Vec3::zeros();
    }
    let mut a = col / n;
    if a.dot(&v) < 0.0 {
        a = -a;
    }
    a * theta
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_se3() -> Se3 {
        Se3::from_xyz_rpy([0.3, -0.2, 0.5], [0.4, -0.7, 1.1])
    }

    fn as6(m: &Motion) -> [f64; 6] {
        [m.lin.x, m.lin.y, m.lin.z, m.ang.x, m.ang.y, m.ang.z]
    }

    #[test]
    fn motion_transform_round_trips_and_matches_point_velocity() {
        let x = sample_se3();
        let m = Motion::new(Vec3::new(0.1, 0.2, -0.3), Vec3::new(0.7, -0.4, 0.2));
        let back = x.act_inv_motion(&x.act_motion(&m));
        for (a, b) in as6(&back).iter().zip(as6(&m)) {
            assert!((a - b).abs() < 1e-14);
        }
        // The parent-frame linear velocity at the parent origin equals the velocity of the
        // child origin minus ω × p.
        let p = x.act_motion(&m);
        let v_child_origin = x.rot * m.lin;
        let expect = v_child_origin - p.ang.cross(&x.trans);
        assert!((p.lin - expect).norm() < 1e-14);
    }

    #[test]
    fn power_is_frame_invariant() {
        let x = sample_se3();
        let m = Motion::new(Vec3::new(0.1, 0.2, -0.3), Vec3::new(0.7, -0.4, 0.2));
        let f = Force::new(Vec3::new(-1.0, 2.0, 0.5), Vec3::new(0.3, 0.1, -0.9));
        let p_child = f.dot(&m);
        let p_parent = x.act_force(&f).dot(&x.act_motion(&m));
        assert!((p_child - p_parent).abs() < 1e-13);
    }

    #[test]
    fn inertia_transform_commutes_with_mul() {
        let x = sample_se3();
        let i = Inertia::from_com(
            2.5,
            Vec3::new(0.1, -0.05, 0.2),
            Mat3::new(0.3, 0.01, 0.02, 0.01, 0.2, -0.03, 0.02, -0.03, 0.1),
        );
        let m = Motion::new(Vec3::new(0.1, 0.2, -0.3), Vec3::new(0.7, -0.4, 0.2));
        // X* (I v) = (X I) (X v)
        let lhs = x.act_force(&i.mul_motion(&m));
        let xi = x.act_inertia(&i);
        let rhs = xi.mul_motion(&x.act_motion(&m));
        assert!((lhs.lin - rhs.lin).norm() < 1e-13);
        assert!((lhs.ang - rhs.ang).norm() < 1e-13);
        // the same through the articulated form
        let ia = x.act_articulated(&ArticulatedInertia::from(&i));
        let rhs2 = ia.mul_motion(&x.act_motion(&m));
        assert!((lhs.lin - rhs2.lin).norm() < 1e-13);
        assert!((lhs.ang - rhs2.ang).norm() < 1e-13);
        // the centre of mass moves like a point
        assert!((xi.com() - x.act_point(&i.com())).norm() < 1e-14);
    }

    #[test]
    fn joint_shortcuts_equal_general_products() {
        let x = sample_se3();
        let (s, c) = 0.8f64.sin_cos();
        let a = x.times_rot_z(s, c);
        let b = x * Se3::rot_z(0.8);
        assert!((a.rot - b.rot).norm() < 1e-15 && (a.trans - b.trans).norm() < 1e-15);
        let a = x.times_trans_z(0.3);
        let b = x * Se3::trans_z(0.3);
        assert!((a.trans - b.trans).norm() < 1e-15);
        let v = Motion::new(Vec3::new(0.1, 0.2, -0.3), Vec3::new(0.7, -0.4, 0.2));
        let sz = Motion::new(Vec3::zeros(), Vec3::new(0.0, 0.0, 1.3));
        assert_eq!(v.cross_motion(&sz), v.cross_rot_z(1.3));
        let pz = Motion::new(Vec3::new(0.0, 0.0, 1.3), Vec3::zeros());
        assert_eq!(v.cross_motion(&pz), v.cross_trans_z(1.3));
        let i = Inertia::from_com(2.0, Vec3::new(0.1, 0.2, 0.3), Mat3::identity() * 0.1);
        let full = i.mul_motion(&Motion::new(Vec3::zeros(), Vec3::z()));
        assert!((full.lin - i.mul_rot_z().lin).norm() < 1e-15);
        assert!((full.ang - i.mul_rot_z().ang).norm() < 1e-15);
        let full = i.mul_motion(&Motion::new(Vec3::z(), Vec3::zeros()));
        assert!((full.lin - i.mul_trans_z().lin).norm() < 1e-15);
        assert!((full.ang - i.mul_trans_z().ang).norm() < 1e-15);
    }

    #[test]
    fn rotation_log_is_precise_near_zero_and_right_near_pi() {
        for angle in [1e-9, 1e-5, 0.3, 2.0, 3.1, std::f64::consts::PI - 1e-9] {
            let axis = Vec3::new(0.3, -0.5, 0.8).normalize();
            let r =
                nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle);
            let w = rotation_log(r.matrix());
            assert!(
                (w - axis * angle).norm() < 1e-12 * angle.max(1.0) + 2e-9 * f64::from(angle > 3.0),
                "{angle}: {w:?}"
            );
        }
    }

    #[test]
    fn quaternion_round_trip() {
        let x = sample_se3();
        let q = x.quaternion_wxyz();
        let y = Se3::from_position_quaternion([0.0; 3], q).unwrap_or_default();
        assert!((x.rot - y.rot).norm() < 1e-14);
        assert!(Se3::from_position_quaternion([0.0; 3], [0.0; 4]).is_none());
    }
}
