//! The Cartesian bridge of a composite: a motion of given duration from one pose state to
//! another that matches position, velocity and acceleration, linear *and* angular, at both
//! ends.
//!
//! Position: a quintic per coordinate. Orientation: `R(t) = exp([r(t)]×)·R_from` with a
//! quintic rotation vector `r(t)`, `r(0) = 0`. The world angular velocity is
//! `ω = J_l(r)·ṙ` (`J_l` the left Jacobian of SO(3)), so the end conditions on `ṙ` and `r̈`
//! are obtained through `J_l⁻¹`; at `r = 0`, `J_l = I` and the start conditions are direct.
//! The derivative of `J_l` along `ṙ` and the angular jerk are evaluated by central
//! differences (error about 1e-10 for unit-sized rates), everything else in closed form.

use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};

use crate::joint::quintic_piece;
use crate::piecewise::{Piecewise1d, ScalarState};
use crate::traits::{Continuity, PoseState, Trajectory};

fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// Left Jacobian of SO(3) at rotation vector `r`.
fn left_jacobian(r: &Vector3<f64>) -> Matrix3<f64> {
    let theta = r.norm();
    let k = skew(r);
    let (a, b) = if theta < 1e-4 {
        let t2 = theta * theta;
        (0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0)
    } else {
        let t2 = theta * theta;
        (
            (1.0 - theta.cos()) / t2,
            (theta - theta.sin()) / (t2 * theta),
        )
    };
    Matrix3::identity() + k * a + k * k * b
}

/// Inverse of the left Jacobian (defined for |r| < 2π).
fn left_jacobian_inverse(r: &Vector3<f64>) -> Matrix3<f64> {
    let theta = r.norm();
    let k = skew(r);
    let c = if theta < 1e-4 {
        1.0 / 12.0 + theta * theta / 720.0
    } else {
        1.0 / (theta * theta) - (1.0 + theta.cos()) / (2.0 * theta * theta.sin())
    };
    Matrix3::identity() - k * 0.5 + k * k * c
}

/// d/dt J_l(r(t)) applied to `x`, for rate `rd`, by a central difference.
fn left_jacobian_rate(r: &Vector3<f64>, rd: &Vector3<f64>, x: &Vector3<f64>) -> Vector3<f64> {
    let h = 1e-6 / rd.norm().max(1.0);
    (left_jacobian(&(r + rd * h)) - left_jacobian(&(r - rd * h))) * x / (2.0 * h)
}

/// A pose bridge (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PoseBridge {
    position: [Piecewise1d; 3],
    rotation_vector: [Piecewise1d; 3],
    start_rotation: UnitQuaternion<f64>,
    duration: f64,
}

impl PoseBridge {
    /// Bridge from `from` to `to` over `duration` (> 0, finite: checked by the caller).
    pub(crate) fn new(from: &PoseState, to: &PoseState, duration: f64) -> Self {
        let p = |s: &PoseState| {
            (
                s.pose.translation.vector,
                s.linear_velocity,
                s.linear_acceleration,
            )
        };
        let (p0, v0, a0) = p(from);
        let (p1, v1, a1) = p(to);
        let position = [0, 1, 2].map(|c| {
            Piecewise1d::from_pieces(
                vec![quintic_piece(
                    [p0[c], v0[c], a0[c]],
                    [p1[c], v1[c], a1[c]],
                    duration,
                )],
                p0[c],
            )
        });
        let r_end = (to.pose.rotation * from.pose.rotation.inverse()).scaled_axis();
        let j_inv = left_jacobian_inverse(&r_end);
        let rd_end = j_inv * to.angular_velocity;
        let rdd_end =
            j_inv * (to.angular_acceleration - left_jacobian_rate(&r_end, &rd_end, &rd_end));
        let (w0, al0) = (from.angular_velocity, from.angular_acceleration);
        let rotation_vector = [0, 1, 2].map(|c| {
            Piecewise1d::from_pieces(
                vec![quintic_piece(
                    [0.0, w0[c], al0[c]],
                    [r_end[c], rd_end[c], rdd_end[c]],
                    duration,
                )],
                0.0,
            )
        });
        PoseBridge {
            position,
            rotation_vector,
            start_rotation: from.pose.rotation,
            duration,
        }
    }

    fn components(laws: &[Piecewise1d; 3], t: f64) -> [Vector3<f64>; 4] {
        let s: [ScalarState; 3] = [0, 1, 2].map(|c| laws[c].sample(t));
        [
            Vector3::new(s[0].position, s[1].position, s[2].position),
            Vector3::new(s[0].velocity, s[1].velocity, s[2].velocity),
            Vector3::new(s[0].acceleration, s[1].acceleration, s[2].acceleration),
            Vector3::new(s[0].jerk, s[1].jerk, s[2].jerk),
        ]
    }

    /// ω and ω̇ at `t` (inside the bridge).
    fn angular(&self, t: f64) -> (Vector3<f64>, Vector3<f64>) {
        let [r, rd, rdd, _] = Self::components(&self.rotation_vector, t);
        let j = left_jacobian(&r);
        (j * rd, j * rdd + left_jacobian_rate(&r, &rd, &rd))
    }

    fn eval(&self, t: f64) -> PoseState {
        let t = t.clamp(0.0, self.duration);
        let [p, v, a, jerk] = Self::components(&self.position, t);
        let [r, ..] = Self::components(&self.rotation_vector, t);
        let rotation = UnitQuaternion::from_scaled_axis(r) * self.start_rotation;
        let mut state = PoseState::rest(Isometry3::from_parts(Translation3::from(p), rotation));
        state.linear_velocity = v;
        state.linear_acceleration = a;
        state.linear_jerk = jerk;
        let (w, wd) = self.angular(t);
        state.angular_velocity = w;
        state.angular_acceleration = wd;
        // Angular jerk by a one-sided difference at the ends, central inside.
        let h = 1e-6 * self.duration.max(1e-3);
        let (lo, hi) = ((t - h).max(0.0), (t + h).min(self.duration));
        if hi > lo {
            state.angular_jerk = (self.angular(hi).1 - self.angular(lo).1) / (hi - lo);
        }
        state
    }
}

impl Trajectory for PoseBridge {
    type State = PoseState;

    fn duration(&self) -> f64 {
        self.duration
    }

    fn sample(&self, t: f64) -> PoseState {
        if t.is_nan() || t < 0.0 {
            return PoseState::rest(self.eval(0.0).pose);
        }
        if t > self.duration {
            return PoseState::rest(self.eval(self.duration).pose);
        }
        self.eval(t)
    }

    fn end_state(&self) -> PoseState {
        self.eval(self.duration)
    }

    fn interior_continuity(&self) -> Continuity {
        Continuity::C2
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobian_and_inverse_are_inverse() {
        for r in [
            Vector3::new(0.3, -1.2, 0.7),
            Vector3::new(1e-6, 0.0, 2e-6),
            Vector3::new(0.0, 3.0, 0.0),
        ] {
            let err = (left_jacobian(&r) * left_jacobian_inverse(&r) - Matrix3::identity()).amax();
            assert!(err < 1e-12, "{r:?}: {err}");
        }
    }

    #[test]
    fn bridge_matches_both_end_states() {
        let mut from = PoseState::rest(Isometry3::identity());
        from.linear_velocity = Vector3::new(0.2, 0.0, 0.1);
        from.angular_velocity = Vector3::new(0.0, 0.3, -0.2);
        from.angular_acceleration = Vector3::new(0.1, 0.0, 0.0);
        let mut to = PoseState::rest(Isometry3::from_parts(
            Translation3::new(0.5, 0.2, 0.0),
            UnitQuaternion::from_euler_angles(0.4, -0.2, 1.0),
        ));
        to.angular_velocity = Vector3::new(0.5, 0.1, 0.0);
        to.angular_acceleration = Vector3::new(0.0, -0.4, 0.2);
        let b = PoseBridge::new(&from, &to, 1.5);
        use crate::traits::MotionState;
        assert_eq!(b.start_state().agreement(&from, 1e-9), Some(2));
        assert_eq!(b.end_state().agreement(&to, 1e-9), Some(2));
        // ω is the derivative of the orientation.
        let (t, h) = (0.7, 1e-6);
        let (q0, q1) = (b.sample(t - h).pose.rotation, b.sample(t + h).pose.rotation);
        let w = (q1 * q0.inverse()).scaled_axis() / (2.0 * h);
        assert!((w - b.sample(t).angular_velocity).norm() < 1e-7);
    }
}
