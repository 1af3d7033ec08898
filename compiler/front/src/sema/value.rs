//! Compile-time values: folded constants and data-list items.
//!
//! Invariants: a [`Value`] always matches the type it was folded for — a record value
//! holds one value per field in declaration order, an array value its elements in
//! row-major order, an orientation a unit quaternion `[w, x, y, z]`.

/// A folded constant value.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub enum Value {
    Bool(bool),
    Int(i64),
    Real(f64),
    Char(char),
    Str(String),
    /// A unit quaternion `[w, x, y, z]`.
    Orientation([f64; 4]),
    /// A record, one value per field in declaration order.
    Record(Vec<Value>),
    /// An array (row-major) or list.
    Array(Vec<Value>),
}

impl Value {
    /// The value as a REAL, for INT and REAL values.
    pub fn as_real(&self) -> Option<f64> {
        match self {
            Value::Int(i) => Some(*i as f64),
            Value::Real(r) => Some(*r),
            _ => None,
        }
    }

    pub fn as_int(&self) -> Option<i64> {
        match self {
            Value::Int(i) => Some(*i),
            _ => None,
        }
    }
}

/// Quaternion maths for folding the orientation constructors (angles in degrees).
pub mod quat {
    pub type Quat = [f64; 4];

    pub fn mul(a: Quat, b: Quat) -> Quat {
        let [aw, ax, ay, az] = a;
        let [bw, bx, by, bz] = b;
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ]
    }

    /// Rotation by `deg` degrees about the unit axis `axis`.
    pub fn axis_angle(axis: [f64; 3], deg: f64) -> Option<Quat> {
        let n = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
        if n.is_nan() || n <= 1e-12 || !deg.is_finite() {
            return None;
        }
        let h = deg.to_radians() / 2.0;
        let s = h.sin() / n;
        Some([h.cos(), axis[0] * s, axis[1] * s, axis[2] * s])
    }

    fn rot(axis: usize, deg: f64) -> Option<Quat> {
        let mut a = [0.0; 3];
        a[axis] = 1.0;
        axis_angle(a, deg)
    }

    /// The product of three elementary rotations about `axes` (0 = x, 1 = y, 2 = z),
    /// applied left to right as written (`ORIZYX(a,b,c) = Rz(a)·Ry(b)·Rx(c)`).
    pub fn euler(axes: [usize; 3], angles: [f64; 3]) -> Option<Quat> {
        let q0 = rot(axes[0], angles[0])?;
        let q1 = rot(axes[1], angles[1])?;
        let q2 = rot(axes[2], angles[2])?;
        Some(mul(mul(q0, q1), q2))
    }

    pub fn normalise(q: Quat) -> Option<Quat> {
        let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
        if n.is_nan() || n <= 1e-12 || !n.is_finite() {
            return None;
        }
        Some([q[0] / n, q[1] / n, q[2] / n, q[3] / n])
    }

    /// From the columns n, o, a of a rotation matrix (Shepperd's method).
    pub fn from_columns(n: [f64; 3], o: [f64; 3], a: [f64; 3]) -> Option<Quat> {
        let (m00, m10, m20) = (n[0], n[1], n[2]);
        let (m01, m11, m21) = (o[0], o[1], o[2]);
        let (m02, m12, m22) = (a[0], a[1], a[2]);
        let tr = m00 + m11 + m22;
        let q = if tr > 0.0 {
            let s = (tr + 1.0).sqrt() * 2.0;
            [s / 4.0, (m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s]
        } else if m00 > m11 && m00 > m22 {
            let s = (1.0 + m00 - m11 - m22).sqrt() * 2.0;
            [(m21 - m12) / s, s / 4.0, (m01 + m10) / s, (m02 + m20) / s]
        } else if m11 > m22 {
            let s = (1.0 + m11 - m00 - m22).sqrt() * 2.0;
            [(m02 - m20) / s, (m01 + m10) / s, s / 4.0, (m12 + m21) / s]
        } else {
            let s = (1.0 + m22 - m00 - m11).sqrt() * 2.0;
            [(m10 - m01) / s, (m02 + m20) / s, (m12 + m21) / s, s / 4.0]
        };
        normalise(q)
    }

    #[cfg(test)]
    mod tests {
        use super::*;

        fn close(a: Quat, b: Quat) -> bool {
            // q and -q are the same rotation
            let d1: f64 = a.iter().zip(b).map(|(x, y)| (x - y).abs()).sum();
            let d2: f64 = a.iter().zip(b).map(|(x, y)| (x + y).abs()).sum();
            d1.min(d2) < 1e-9
        }

        #[test]
        fn euler_orders_compose_left_to_right() {
            let z90 = euler([2, 1, 0], [90.0, 0.0, 0.0]).unwrap_or_default();
            let h = std::f64::consts::FRAC_1_SQRT_2;
            assert!(close(z90, [h, 0.0, 0.0, h]));
            // Rz(90)·Rx(90) differs from Rx(90)·Rz(90)
            let zx = euler([2, 1, 0], [90.0, 0.0, 90.0]).unwrap_or_default();
            let xz = euler([0, 1, 2], [90.0, 0.0, 90.0]).unwrap_or_default();
            assert!(!close(zx, xz));
        }

        #[test]
        fn matrix_round_trip_of_z90() {
            let q = from_columns([0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0])
                .unwrap_or_default();
            let h = std::f64::consts::FRAC_1_SQRT_2;
            assert!(close(q, [h, 0.0, 0.0, h]));
            assert_eq!(axis_angle([0.0, 0.0, 0.0], 1.0), None);
            assert_eq!(normalise([0.0; 4]), None);
        }
    }
}
