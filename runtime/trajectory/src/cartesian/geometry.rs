//! Geometric paths: straight line, arc through three points and full circle, each a curve
//! in arc length timed by a rest-to-rest profile on σ = s/length (shared with the SLERP).
//!
//! Invariant: the time law is planned with limits reduced for the curvature (see
//! [`tangential_limits`]), so the full linear vectors, not only their tangential parts, stay
//! within the [`CartesianLimits`].

use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};

use super::{
    CartesianLimits, CartesianPath, PathTiming, PositionLaw, check_point, check_pose,
    relative_rotation,
};
use crate::error::{Result, TrajectoryError, positive_limit};
use crate::piecewise::Piecewise1d;
use crate::profile::{self, AxisLimits, ProfileKind};

/// The curve of a geometric path as a function of arc length.
#[derive(Debug, Clone, PartialEq)]
pub enum PathGeometry {
    /// Straight line from `from` in the unit direction `direction` over `length`.
    Line {
        /// Start point.
        from: Point3<f64>,
        /// Unit direction (any unit vector when `length` is 0).
        direction: Vector3<f64>,
        /// Length (m).
        length: f64,
    },
    /// Circular arc `c + r·(cos θ·u + sin θ·w)`, `θ ∈ [0, sweep]`.
    Arc {
        /// Centre.
        center: Point3<f64>,
        /// Unit vector from the centre to the start point.
        u: Vector3<f64>,
        /// Unit vector in the plane of the arc, perpendicular to `u`, in the direction of travel.
        w: Vector3<f64>,
        /// Radius (m), > 0.
        radius: f64,
        /// Swept angle (rad), in `(0, 2π]`.
        sweep: f64,
    },
}

impl PathGeometry {
    /// Path length.
    pub fn length(&self) -> f64 {
        match self {
            PathGeometry::Line { length, .. } => *length,
            PathGeometry::Arc { radius, sweep, .. } => radius * sweep,
        }
    }

    /// Point and its first three derivatives with respect to arc length at `s`.
    pub fn eval(&self, s: f64) -> [Vector3<f64>; 4] {
        match self {
            PathGeometry::Line {
                from, direction, ..
            } => [
                from.coords + direction * s,
                *direction,
                Vector3::zeros(),
                Vector3::zeros(),
            ],
            PathGeometry::Arc {
                center,
                u,
                w,
                radius,
                ..
            } => {
                let theta = s / radius;
                let (sin, cos) = theta.sin_cos();
                let radial = u * cos + w * sin;
                let tangent = w * cos - u * sin;
                [
                    center.coords + radial * *radius,
                    tangent,
                    -radial / *radius,
                    -tangent / (radius * radius),
                ]
            }
        }
    }
}

/// Limits on the path speed ṡ, s̈ and s⃛ that keep the full vectors within `limits`.
///
/// On a line they are the limits themselves. On an arc of radius r the acceleration is
/// s̈·t − (ṡ²/r)·n and the jerk (s⃛ − ṡ³/r²)·t − (3ṡs̈/r)·n, so: the speed is capped so that
/// the centripetal part is at most a/√2, the tangential acceleration gets what is left
/// (√(a² − a_n²) ≥ a/√2), and the speed is lowered further until the curvature terms of
/// the jerk take at most half the jerk limit, the tangential jerk getting the rest.
fn tangential_limits(geometry: &PathGeometry, limits: &CartesianLimits) -> (f64, f64, f64) {
    let PathGeometry::Arc { radius, .. } = geometry else {
        return (limits.speed, limits.acceleration, limits.jerk);
    };
    let r = *radius;
    let (a, j) = (limits.acceleration, limits.jerk);
    let mut v = limits.speed;
    if a.is_finite() {
        v = v.min((a * r / std::f64::consts::SQRT_2).sqrt());
    }
    let tangential = |v: f64| {
        if a.is_finite() {
            (a * a - (v * v / r).powi(2)).max(0.0).sqrt()
        } else {
            a
        }
    };
    let residual = |v: f64| v.powi(3) / (r * r) + 3.0 * v * tangential(v) / r;
    if j.is_finite() && a.is_finite() {
        // residual decreases with v (tangential(v) is bounded by a); 0.9^400 ≈ 5e-19.
        for _ in 0..400 {
            if residual(v) <= 0.5 * j {
                break;
            }
            v *= 0.9;
        }
        return (v, tangential(v), j - residual(v));
    }
    (v, tangential(v), j)
}

/// Centre, unit vectors `u` and `w` spanning the plane, and radius of a circle.
type CircleFrame = (Point3<f64>, Vector3<f64>, Vector3<f64>, f64);

/// Centre, in-plane orthonormal frame (u towards `p0`, w towards the direction of travel
/// through `p1`) and radius of the circle through three points.
fn circle_through(p0: &Point3<f64>, p1: &Point3<f64>, p2: &Point3<f64>) -> Result<CircleFrame> {
    let a = p1 - p0;
    let b = p2 - p0;
    let normal = a.cross(&b);
    let scale = a.norm_squared().max(b.norm_squared());
    if normal.norm_squared() <= 1e-24 * scale * scale || scale == 0.0 {
        return Err(TrajectoryError::DegenerateGeometry {
            reason: "the three points of an arc or circle are collinear or coincide".into(),
        });
    }
    // Circumcentre: p0 + (|a|²·(b×n) + |b|²·(n×a)) / (2|n|²).
    let n2 = normal.norm_squared();
    let offset =
        (b.cross(&normal) * a.norm_squared() + normal.cross(&a) * b.norm_squared()) / (2.0 * n2);
    let center = p0 + offset;
    let radius = offset.norm();
    let u = -offset / radius;
    let n = normal / n2.sqrt();
    let w = n.cross(&u);
    Ok((center, u, w, radius))
}

impl CartesianPath {
    fn geometric(
        geometry: PathGeometry,
        start_rotation: UnitQuaternion<f64>,
        end_rotation: UnitQuaternion<f64>,
        timing: PathTiming,
        limits: &CartesianLimits,
    ) -> Result<Self> {
        let (axis, angle) = relative_rotation(&start_rotation, &end_rotation);
        let length = geometry.length();
        let kind = match timing {
            PathTiming::Fastest(k) | PathTiming::Duration(k, _) => k,
        };
        let need_acc = kind != ProfileKind::ConstantVelocity;
        let need_jerk = kind == ProfileKind::JerkLimited;
        positive_limit(|| "speed".into(), limits.speed, false)?;
        positive_limit(|| "acceleration".into(), limits.acceleration, !need_acc)?;
        positive_limit(|| "jerk".into(), limits.jerk, !need_jerk)?;
        positive_limit(|| "angular_speed".into(), limits.angular_speed, false)?;
        positive_limit(
            || "angular_acceleration".into(),
            limits.angular_acceleration,
            !need_acc,
        )?;
        positive_limit(|| "angular_jerk".into(), limits.angular_jerk, !need_jerk)?;
        let (speed, acceleration, jerk) = tangential_limits(&geometry, limits);
        // Limits of σ: the tighter of translation (scaled by length) and rotation (by angle).
        let bound = |lin: f64, ang: f64| {
            let a = if length > 0.0 {
                lin / length
            } else {
                f64::INFINITY
            };
            let b = if angle > 0.0 {
                ang / angle
            } else {
                f64::INFINITY
            };
            a.min(b)
        };
        let unit = AxisLimits::new(
            bound(speed, limits.angular_speed),
            bound(acceleration, limits.angular_acceleration),
            bound(jerk, limits.angular_jerk),
        );
        let sigma = if length == 0.0 && angle == 0.0 {
            let t = match timing {
                PathTiming::Fastest(_) => 0.0,
                PathTiming::Duration(_, t) => t.max(0.0),
            };
            Piecewise1d::constant(0.0, t)
        } else {
            match timing {
                PathTiming::Fastest(k) => profile::plan_time_optimal(k, 0.0, 1.0, unit)?,
                PathTiming::Duration(k, t) => profile::plan_with_duration(k, 0.0, 1.0, unit, t)?,
            }
        };
        Ok(CartesianPath {
            position: PositionLaw::Geometric(geometry),
            sigma,
            orientation_sigma: None,
            start_rotation,
            axis,
            angle,
            continuity: kind.continuity(),
        })
    }

    /// Straight line from `start` to `end` (LIN), orientation by SLERP.
    pub fn line(
        start: &Isometry3<f64>,
        end: &Isometry3<f64>,
        timing: PathTiming,
        limits: &CartesianLimits,
    ) -> Result<Self> {
        check_pose("start", start)?;
        check_pose("end", end)?;
        let from = Point3::from(start.translation.vector);
        let delta = end.translation.vector - start.translation.vector;
        let length = delta.norm();
        let direction = if length > 0.0 {
            delta / length
        } else {
            Vector3::x()
        };
        Self::geometric(
            PathGeometry::Line {
                from,
                direction,
                length,
            },
            start.rotation,
            end.rotation,
            timing,
            limits,
        )
    }

    /// Circular arc from `start` through `via` to `end` (CIRCLE), orientation by SLERP from
    /// the start to the end orientation.
    pub fn arc_through(
        start: &Isometry3<f64>,
        via: &Point3<f64>,
        end: &Isometry3<f64>,
        timing: PathTiming,
        limits: &CartesianLimits,
    ) -> Result<Self> {
        check_pose("start", start)?;
        check_point("via", via)?;
        check_pose("end", end)?;
        let p0 = Point3::from(start.translation.vector);
        let p2 = Point3::from(end.translation.vector);
        let (center, u, w, radius) = circle_through(&p0, via, &p2)?;
        let angle_of = |p: &Point3<f64>| {
            let d = p - center;
            let a = d.dot(&w).atan2(d.dot(&u));
            if a < 0.0 {
                a + std::f64::consts::TAU
            } else {
                a
            }
        };
        let sweep = angle_of(&p2);
        Self::geometric(
            PathGeometry::Arc {
                center,
                u,
                w,
                radius,
                sweep,
            },
            start.rotation,
            end.rotation,
            timing,
            limits,
        )
    }

    /// Full circle from `start` through `p1` and `p2` and back to `start`, keeping the start
    /// orientation.
    pub fn circle_through(
        start: &Isometry3<f64>,
        p1: &Point3<f64>,
        p2: &Point3<f64>,
        timing: PathTiming,
        limits: &CartesianLimits,
    ) -> Result<Self> {
        check_pose("start", start)?;
        check_point("p1", p1)?;
        check_point("p2", p2)?;
        let p0 = Point3::from(start.translation.vector);
        let (center, u, w, radius) = circle_through(&p0, p1, p2)?;
        let sweep = std::f64::consts::TAU;
        Self::geometric(
            PathGeometry::Arc {
                center,
                u,
                w,
                radius,
                sweep,
            },
            start.rotation,
            start.rotation,
            timing,
            limits,
        )
    }

    /// Full circle about `center` with unit `normal` (right-hand rule gives the direction of
    /// travel) from `start`, keeping the start orientation.
    pub fn circle(
        start: &Isometry3<f64>,
        center: &Point3<f64>,
        normal: &Vector3<f64>,
        timing: PathTiming,
        limits: &CartesianLimits,
    ) -> Result<Self> {
        check_pose("start", start)?;
        check_point("center", center)?;
        let radial = start.translation.vector - center.coords;
        let n = normal
            .try_normalize(1e-12)
            .ok_or_else(|| TrajectoryError::DegenerateGeometry {
                reason: "the circle normal is zero".into(),
            })?;
        let in_plane = radial - n * radial.dot(&n);
        let radius = in_plane.norm();
        if radius <= 1e-12 || (radial.dot(&n)).abs() > 1e-9 * radius.max(1.0) {
            return Err(TrajectoryError::DegenerateGeometry {
                reason: "the start point must lie in the circle's plane, away from its centre"
                    .into(),
            });
        }
        let u = in_plane / radius;
        let w = n.cross(&u);
        let geometry = PathGeometry::Arc {
            center: *center,
            u,
            w,
            radius,
            sweep: std::f64::consts::TAU,
        };
        Self::geometric(geometry, start.rotation, start.rotation, timing, limits)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Trajectory;
    use nalgebra::Translation3;
    use std::f64::consts::{FRAC_PI_2, PI};

    fn pose(x: f64, y: f64, z: f64, rz: f64) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::new(x, y, z),
            UnitQuaternion::from_euler_angles(0.0, 0.0, rz),
        )
    }

    #[test]
    fn line_reaches_its_end_and_respects_limits() {
        let limits = CartesianLimits::uniform(0.5, 2.0, 20.0);
        let path = CartesianPath::line(
            &pose(0.0, 0.0, 0.0, 0.0),
            &pose(1.0, 0.0, 0.0, FRAC_PI_2),
            PathTiming::Fastest(ProfileKind::JerkLimited),
            &limits,
        )
        .unwrap();
        let end = path.end_state();
        assert!((end.pose.translation.vector - Vector3::new(1.0, 0.0, 0.0)).norm() < 1e-12);
        assert!(
            end.pose
                .rotation
                .angle_to(&UnitQuaternion::from_euler_angles(0.0, 0.0, FRAC_PI_2))
                < 1e-12
        );
        let peaks = path.peaks();
        assert!(peaks[0] <= 0.5 * (1.0 + 1e-9) && peaks[3] <= 0.5 * (1.0 + 1e-9));
        assert!(peaks[1] <= 2.0 * (1.0 + 1e-9) && peaks[2] <= 20.0 * (1.0 + 1e-9));
    }

    #[test]
    fn arc_passes_through_its_three_points() {
        let limits = CartesianLimits::uniform(1.0, 1.0, 10.0);
        let via = Point3::new(1.0, 1.0, 0.0);
        let path = CartesianPath::arc_through(
            &pose(0.0, 0.0, 0.0, 0.0),
            &via,
            &pose(2.0, 0.0, 0.0, 0.0),
            PathTiming::Fastest(ProfileKind::Trapezoidal),
            &limits,
        )
        .unwrap();
        assert!((path.length().unwrap() - PI).abs() < 1e-12);
        let mid = path.sample(path.duration() / 2.0);
        assert!((mid.pose.translation.vector - via.coords).norm() < 1e-9);
        assert!(matches!(
            CartesianPath::arc_through(
                &pose(0.0, 0.0, 0.0, 0.0),
                &Point3::new(1.0, 0.0, 0.0),
                &pose(2.0, 0.0, 0.0, 0.0),
                PathTiming::Fastest(ProfileKind::Trapezoidal),
                &limits
            ),
            Err(TrajectoryError::DegenerateGeometry { .. })
        ));
    }

    #[test]
    fn full_circle_returns_to_start() {
        let limits = CartesianLimits::uniform(1.0, 1.0, 10.0);
        let path = CartesianPath::circle(
            &pose(1.0, 0.0, 0.0, 0.0),
            &Point3::origin(),
            &Vector3::z(),
            PathTiming::Fastest(ProfileKind::JerkLimited),
            &limits,
        )
        .unwrap();
        assert!((path.length().unwrap() - 2.0 * PI).abs() < 1e-12);
        assert!((path.end_state().pose.translation.vector - Vector3::x()).norm() < 1e-9);
        let quarter = path.sample(path.duration() / 2.0);
        assert!((quarter.pose.translation.vector + Vector3::x()).norm() < 1e-9);
    }
}
