//! Cartesian trajectories: a tool pose (position + unit quaternion) and its derivatives over
//! time.
//!
//! Two families share [`CartesianPath`]:
//! - *geometric* paths (straight line, arc through three points, full circle): a curve in arc
//!   length `s` and a rest-to-rest time law `σ(t) ∈ [0, 1]` (one of the
//!   [`ProfileKind`]s) planned so that the speed, acceleration and jerk along the path *and*
//!   the angular ones of the SLERP stay within [`CartesianLimits`]; translation and rotation
//!   share `σ`, so they start and end together;
//! - *timed* curves (natural and clamped cubic splines, quartic splines with a velocity at
//!   every point, the seed's modified Bézier curves): polynomials in time through points at
//!   given times; [`CartesianPath::fitted_to_limits`] stretches time uniformly until the
//!   limits hold. Their orientation goes from the start to the end orientation by SLERP
//!   with a quintic time law (zero angular velocity and acceleration at both ends).
//!
//! Orientation by SLERP: `q(σ) = exp(σ·φ·n/2) ⊗ q0`, where `q1 ⊗ q0⁻¹` is a rotation of
//! angle `φ ∈ [0, π]` about the world axis `n`; hence `ω = n·φ·σ̇`, `ω̇ = n·φ·σ̈`.

use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::error::{Result, TrajectoryError, finite, positive_limit};
use crate::joint::solve_velocities;
use crate::piecewise::{Piece, Piecewise1d, sampled_peak};
use crate::profile::{self, AxisLimits, ProfileKind};
use crate::traits::{CartesianMotionPlanner, Continuity, PoseState, Trajectory};

/// Limits of a Cartesian motion (absolute values; SI units). Any of them may be
/// `f64::INFINITY` except `speed` and `angular_speed`, and except that the jerk-limited kind
/// needs finite jerks and the non-constant-velocity kinds finite accelerations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartesianLimits {
    /// Maximum path speed |v| (m/s).
    pub speed: f64,
    /// Maximum |a| (m/s²).
    pub acceleration: f64,
    /// Maximum |jerk| (m/s³).
    pub jerk: f64,
    /// Maximum |ω| (rad/s).
    pub angular_speed: f64,
    /// Maximum |ω̇| (rad/s²).
    pub angular_acceleration: f64,
    /// Maximum |ω̈| (rad/s³).
    pub angular_jerk: f64,
}

impl CartesianLimits {
    /// Translation limits with the same numbers for rotation (rad for m).
    pub fn uniform(speed: f64, acceleration: f64, jerk: f64) -> Self {
        CartesianLimits {
            speed,
            acceleration,
            jerk,
            angular_speed: speed,
            angular_acceleration: acceleration,
            angular_jerk: jerk,
        }
    }

    /// Whether `state` is within the limits, with relative slack `tolerance`.
    ///
    /// Only speed and angular speed are checked for the constant-velocity kind's states at
    /// its velocity steps, which by definition have unbounded acceleration.
    pub fn admits(&self, state: &PoseState, tolerance: f64) -> bool {
        let ok = |x: f64, l: f64| x <= l * (1.0 + tolerance);
        ok(state.linear_velocity.norm(), self.speed)
            && ok(state.linear_acceleration.norm(), self.acceleration)
            && ok(state.linear_jerk.norm(), self.jerk)
            && ok(state.angular_velocity.norm(), self.angular_speed)
            && ok(state.angular_acceleration.norm(), self.angular_acceleration)
            && ok(state.angular_jerk.norm(), self.angular_jerk)
    }
}

/// How a geometric path is timed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PathTiming {
    /// As fast as the limits allow with the given profile.
    Fastest(ProfileKind),
    /// Exactly this duration with the given profile (must be ≥ the fastest).
    Duration(ProfileKind, f64),
}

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

/// Position law of a [`CartesianPath`].
#[derive(Debug, Clone, PartialEq)]
enum PositionLaw {
    /// Geometry in arc length, `s(t) = length·σ(t)`.
    Geometric(PathGeometry),
    /// Three coordinates as polynomials in time.
    Timed([Piecewise1d; 3]),
}

/// A Cartesian motion: position and SLERP orientation over time.
#[derive(Debug, Clone, PartialEq)]
pub struct CartesianPath {
    position: PositionLaw,
    /// Time law σ(t) ∈ [0, 1] of the geometric path and of the orientation.
    sigma: Piecewise1d,
    /// Orientation law of timed curves (σ of the geometric path is used otherwise).
    orientation_sigma: Option<Piecewise1d>,
    start_rotation: UnitQuaternion<f64>,
    /// World rotation axis from start to end orientation.
    axis: Vector3<f64>,
    /// Rotation angle from start to end orientation, in [0, π].
    angle: f64,
    continuity: Continuity,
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

/// Angle and world axis of `q1 ⊗ q0⁻¹` (shortest rotation).
fn relative_rotation(q0: &UnitQuaternion<f64>, q1: &UnitQuaternion<f64>) -> (Vector3<f64>, f64) {
    match (q1 * q0.inverse()).axis_angle() {
        Some((axis, angle)) => (axis.into_inner(), angle),
        None => (Vector3::z(), 0.0),
    }
}

/// SLERP from `q0` to `q1` at fraction `f` (the geodesic, shortest way round).
pub fn slerp(q0: &UnitQuaternion<f64>, q1: &UnitQuaternion<f64>, f: f64) -> UnitQuaternion<f64> {
    let (axis, angle) = relative_rotation(q0, q1);
    UnitQuaternion::from_axis_angle(&Unit::new_unchecked(axis), f * angle) * q0
}

fn check_point(name: &str, p: &Point3<f64>) -> Result<()> {
    for (i, x) in p.iter().enumerate() {
        finite(|| format!("{name}[{i}]"), *x)?;
    }
    Ok(())
}

fn check_pose(name: &str, pose: &Isometry3<f64>) -> Result<()> {
    check_point(name, &Point3::from(pose.translation.vector))?;
    for (i, x) in pose.rotation.coords.iter().enumerate() {
        finite(|| format!("{name}.rotation[{i}]"), *x)?;
    }
    Ok(())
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

    fn timed(
        xyz: [Piecewise1d; 3],
        q0: UnitQuaternion<f64>,
        q1: UnitQuaternion<f64>,
        continuity: Continuity,
    ) -> Self {
        let duration = xyz.iter().map(Piecewise1d::duration).fold(0.0, f64::max);
        let (axis, angle) = relative_rotation(&q0, &q1);
        // Smoothstep 10τ³ − 15τ⁴ + 6τ⁵ from 0 to 1 over the whole curve.
        let orientation_sigma = if duration > 0.0 {
            let h = duration;
            Piecewise1d::from_pieces(
                vec![Piece {
                    coefficients: [
                        0.0,
                        0.0,
                        0.0,
                        10.0 / h.powi(3),
                        -15.0 / h.powi(4),
                        6.0 / h.powi(5),
                    ],
                    duration: h,
                }],
                0.0,
            )
        } else {
            Piecewise1d::constant(0.0, 0.0)
        };
        CartesianPath {
            position: PositionLaw::Timed(xyz),
            sigma: Piecewise1d::constant(0.0, duration),
            orientation_sigma: Some(orientation_sigma),
            start_rotation: q0,
            axis,
            angle,
            continuity,
        }
    }

    /// Cubic spline through `points` at `times` (strictly increasing, same length; the curve
    /// lasts `times.last() − times.first()` and starts at time 0). C2.
    pub fn cubic_spline(
        points: &[Point3<f64>],
        times: &[f64],
        ends: SplineEnds,
        orientation: (UnitQuaternion<f64>, UnitQuaternion<f64>),
    ) -> Result<Self> {
        let h = knot_intervals(points, times, 2)?;
        let (v_start, v_end) = match ends {
            SplineEnds::Natural => (None, None),
            SplineEnds::Clamped { start, end } => {
                for (i, x) in start.iter().chain(end.iter()).enumerate() {
                    finite(|| format!("clamped end velocity component {i}"), *x)?;
                }
                (Some(start), Some(end))
            }
        };
        let m = points.len();
        let xyz = [0, 1, 2].map(|c| {
            let p: Vec<f64> = points.iter().map(|q| q[c]).collect();
            let mut known = vec![None; m];
            known[0] = v_start.map(|v| v[c]);
            known[m - 1] = v_end.map(|v| v[c]);
            let v = solve_velocities(&p, &h, &known);
            let pieces = (0..m - 1)
                .map(|k| crate::joint::cubic_piece(p[k], v[k], p[k + 1], v[k + 1], h[k]))
                .collect();
            Piecewise1d::from_pieces(pieces, p[0])
        });
        Ok(Self::timed(
            xyz,
            orientation.0,
            orientation.1,
            Continuity::C2,
        ))
    }

    /// Quartic spline through `points` at `times` with the given velocity at every point;
    /// the acceleration starts at zero and is continuous at every point (C2).
    pub fn quartic_spline(
        points: &[Point3<f64>],
        velocities: &[Vector3<f64>],
        times: &[f64],
        orientation: (UnitQuaternion<f64>, UnitQuaternion<f64>),
    ) -> Result<Self> {
        let h = knot_intervals(points, times, 2)?;
        if velocities.len() != points.len() {
            return Err(TrajectoryError::DimensionMismatch {
                what: "velocities".into(),
                expected: points.len(),
                found: velocities.len(),
            });
        }
        for (k, v) in velocities.iter().enumerate() {
            for (i, x) in v.iter().enumerate() {
                finite(|| format!("velocities[{k}][{i}]"), *x)?;
            }
        }
        let m = points.len();
        let xyz = [0, 1, 2].map(|c| {
            let mut a0 = 0.0;
            let pieces = (0..m - 1)
                .map(|k| {
                    let (p0, p1, v0, v1, hk) = (
                        points[k][c],
                        points[k + 1][c],
                        velocities[k][c],
                        velocities[k + 1][c],
                        h[k],
                    );
                    let d = p1 - p0 - v0 * hk - 0.5 * a0 * hk * hk;
                    let dv = v1 - v0 - a0 * hk;
                    let x = 4.0 * d - dv * hk;
                    let y = dv * hk - 3.0 * d;
                    let piece = Piece {
                        coefficients: [p0, v0, 0.5 * a0, x / hk.powi(3), y / hk.powi(4), 0.0],
                        duration: hk,
                    };
                    a0 = piece.eval(hk).acceleration;
                    piece
                })
                .collect();
            Piecewise1d::from_pieces(pieces, points[0][c])
        });
        Ok(Self::timed(
            xyz,
            orientation.0,
            orientation.1,
            Continuity::C2,
        ))
    }

    /// The seed's modified Bézier curve (its equations 6–8): a cubic Bézier over the time
    /// interval `[a, b]` from `p0` with velocity `v0` to `p3` with velocity `v3`. The inner
    /// control points follow from P′(a) = 3(P1 − P0)/(b − a) and P′(b) = 3(P3 − P2)/(b − a)
    /// (the paper's equation 7 is misprinted). The trajectory runs over `[0, b − a]`.
    pub fn bezier_with_velocities(
        p0: &Point3<f64>,
        v0: &Vector3<f64>,
        p3: &Point3<f64>,
        v3: &Vector3<f64>,
        interval: (f64, f64),
        orientation: (UnitQuaternion<f64>, UnitQuaternion<f64>),
    ) -> Result<Self> {
        let (a, b) = interval;
        finite(|| "a".into(), a)?;
        finite(|| "b".into(), b)?;
        let h = b - a;
        for (name, v) in [("v0", v0), ("v3", v3)] {
            for (i, x) in v.iter().enumerate() {
                finite(|| format!("{name}[{i}]"), *x)?;
            }
        }
        let p1 = p0 + v0 * (h / 3.0);
        let p2 = p3 - v3 * (h / 3.0);
        Self::bezier(&[*p0, p1, p2, *p3], interval, orientation)
    }

    /// Bézier curve of degree `n = control.len() − 1 ≤ 5` over the time interval `[a, b]`
    /// (equation 6 of the seed: `P(t) = Σ Pi·C(n,i)·(t−a)^i·(b−t)^(n−i) / (b−a)^n`).
    pub fn bezier(
        control: &[Point3<f64>],
        interval: (f64, f64),
        orientation: (UnitQuaternion<f64>, UnitQuaternion<f64>),
    ) -> Result<Self> {
        if control.len() < 2 {
            return Err(TrajectoryError::TooFewPoints {
                needed: 2,
                found: control.len(),
            });
        }
        if control.len() > 6 {
            return Err(TrajectoryError::DimensionMismatch {
                what: "Bézier control points (degree at most 5)".into(),
                expected: 6,
                found: control.len(),
            });
        }
        for (k, p) in control.iter().enumerate() {
            check_point(&format!("control[{k}]"), p)?;
        }
        let (a, b) = interval;
        let h = b - a;
        if !(h.is_finite() && h > 0.0) {
            return Err(TrajectoryError::InvalidDuration {
                name: "b - a".into(),
                value: h,
                minimum: None,
            });
        }
        let n = control.len() - 1;
        let binom = |n: usize, k: usize| -> f64 {
            (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
        };
        let xyz = [0, 1, 2].map(|c| {
            // Power basis in u = τ/h: coefficient of u^k = Σ_{i≤k} Pi·C(n,i)·C(n−i,k−i)·(−1)^(k−i).
            let mut coefficients = [0.0; 6];
            for (k, coefficient) in coefficients.iter_mut().enumerate().take(n + 1) {
                let mut sum = 0.0;
                for (i, p) in control.iter().enumerate().take(k + 1) {
                    let sign = if (k - i) % 2 == 0 { 1.0 } else { -1.0 };
                    sum += p[c] * binom(n, i) * binom(n - i, k - i) * sign;
                }
                *coefficient = sum / h.powi(k as i32);
            }
            Piecewise1d::from_pieces(
                vec![Piece {
                    coefficients,
                    duration: h,
                }],
                control[0][c],
            )
        });
        Ok(Self::timed(
            xyz,
            orientation.0,
            orientation.1,
            Continuity::C2,
        ))
    }

    /// The same curve with time stretched uniformly (by the smallest factor ≥ 1) so that it
    /// stays within `limits`; velocities at the points scale by the inverse factor. Geometric
    /// paths are already within the limits they were planned with and are only checked.
    pub fn fitted_to_limits(&self, limits: &CartesianLimits) -> Result<Self> {
        let peaks = self.peaks();
        let ratio = |x: f64, l: f64, power: f64| {
            if l.is_finite() {
                (x / l).powf(1.0 / power)
            } else {
                0.0
            }
        };
        let factor = [
            ratio(peaks[0], limits.speed, 1.0),
            ratio(peaks[1], limits.acceleration, 2.0),
            ratio(peaks[2], limits.jerk, 3.0),
            ratio(peaks[3], limits.angular_speed, 1.0),
            ratio(peaks[4], limits.angular_acceleration, 2.0),
            ratio(peaks[5], limits.angular_jerk, 3.0),
        ]
        .into_iter()
        .fold(1.0, f64::max);
        if !factor.is_finite() {
            return Err(TrajectoryError::Infeasible {
                reason: "the curve cannot be slowed to the limits".into(),
            });
        }
        Ok(self.time_scaled(factor))
    }

    /// The same path played `factor` times slower.
    pub fn time_scaled(&self, factor: f64) -> Self {
        let mut out = self.clone();
        out.sigma = self.sigma.time_scaled(factor);
        out.orientation_sigma = self
            .orientation_sigma
            .as_ref()
            .map(|s| s.time_scaled(factor));
        if let PositionLaw::Timed(xyz) = &self.position {
            out.position = PositionLaw::Timed(xyz.clone().map(|c| c.time_scaled(factor)));
        }
        out
    }

    /// Peak |v|, |a|, |jerk|, |ω|, |ω̇|, |ω̈| over the motion (dense sampling of each piece
    /// refined by golden-section search).
    pub fn peaks(&self) -> [f64; 6] {
        let mut breaks: Vec<f64> = self.sigma.breakpoints().to_vec();
        if let Some(s) = &self.orientation_sigma {
            breaks.extend_from_slice(s.breakpoints());
        }
        if let PositionLaw::Timed(xyz) = &self.position {
            for c in xyz {
                breaks.extend_from_slice(c.breakpoints());
            }
        }
        let duration = self.duration();
        breaks.push(duration);
        breaks.sort_by(f64::total_cmp);
        breaks.dedup();
        let mut out = [0.0f64; 6];
        for w in breaks.windows(2) {
            let (lo, hi) = (w[0], w[1]);
            if hi <= lo {
                continue;
            }
            // Sample strictly inside the piece so one-sided values at breaks are not mixed.
            let eps = (hi - lo) * 1e-12;
            let extractors: [fn(&PoseState) -> f64; 6] = [
                |s| s.linear_velocity.norm(),
                |s| s.linear_acceleration.norm(),
                |s| s.linear_jerk.norm(),
                |s| s.angular_velocity.norm(),
                |s| s.angular_acceleration.norm(),
                |s| s.angular_jerk.norm(),
            ];
            for (k, f) in extractors.iter().enumerate() {
                let peak = sampled_peak(|t| f(&self.sample(t)), lo + eps, hi - eps, 32);
                out[k] = out[k].max(peak);
            }
        }
        out
    }

    /// Path length of a geometric path (`None` for timed curves).
    pub fn length(&self) -> Option<f64> {
        match &self.position {
            PositionLaw::Geometric(g) => Some(g.length()),
            PositionLaw::Timed(_) => None,
        }
    }

    fn eval(&self, t: f64, one_sided_end: bool) -> PoseState {
        let duration = self.duration();
        let inside = t.is_finite() && (0.0..=duration).contains(&t);
        let tt = if inside {
            t
        } else if t > duration {
            duration
        } else {
            0.0
        };
        let at = |law: &Piecewise1d| {
            if one_sided_end {
                law.end_state()
            } else {
                law.sample(tt.min(law.duration()))
            }
        };
        let mut state = match &self.position {
            PositionLaw::Geometric(g) => {
                let s = at(&self.sigma);
                let length = g.length();
                let (sd, sdd, sddd) = (
                    s.velocity * length,
                    s.acceleration * length,
                    s.jerk * length,
                );
                let [p, d1, d2, d3] = g.eval(s.position * length);
                let mut st = PoseState::rest(Isometry3::identity());
                st.pose.translation = Translation3::from(p);
                st.linear_velocity = d1 * sd;
                st.linear_acceleration = d2 * sd * sd + d1 * sdd;
                st.linear_jerk = d3 * sd * sd * sd + d2 * (3.0 * sd * sdd) + d1 * sddd;
                st
            }
            PositionLaw::Timed(xyz) => {
                let mut st = PoseState::rest(Isometry3::identity());
                for (c, law) in xyz.iter().enumerate() {
                    let s = at(law);
                    st.pose.translation.vector[c] = s.position;
                    st.linear_velocity[c] = s.velocity;
                    st.linear_acceleration[c] = s.acceleration;
                    st.linear_jerk[c] = s.jerk;
                }
                st
            }
        };
        let sigma = at(self.orientation_sigma.as_ref().unwrap_or(&self.sigma));
        let rotation_sigma = sigma;
        let axis = self.axis;
        state.pose.rotation = UnitQuaternion::from_axis_angle(
            &Unit::new_unchecked(axis),
            rotation_sigma.position * self.angle,
        ) * self.start_rotation;
        state.angular_velocity = axis * (self.angle * rotation_sigma.velocity);
        state.angular_acceleration = axis * (self.angle * rotation_sigma.acceleration);
        state.angular_jerk = axis * (self.angle * rotation_sigma.jerk);
        if !inside && !one_sided_end {
            return PoseState::rest(state.pose);
        }
        state
    }
}

impl Trajectory for CartesianPath {
    type State = PoseState;

    fn duration(&self) -> f64 {
        let mut d = self.sigma.duration();
        if let Some(s) = &self.orientation_sigma {
            d = d.max(s.duration());
        }
        if let PositionLaw::Timed(xyz) = &self.position {
            d = xyz.iter().map(Piecewise1d::duration).fold(d, f64::max);
        }
        d
    }

    fn sample(&self, t: f64) -> PoseState {
        self.eval(t, false)
    }

    fn end_state(&self) -> PoseState {
        self.eval(self.duration(), true)
    }

    fn interior_continuity(&self) -> Continuity {
        self.continuity
    }
}

/// End conditions of a cubic spline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SplineEnds {
    /// Zero acceleration at both ends.
    Natural,
    /// Given velocities at both ends.
    Clamped {
        /// Velocity at the first point.
        start: Vector3<f64>,
        /// Velocity at the last point.
        end: Vector3<f64>,
    },
}

/// Checks points and times and returns the knot intervals.
fn knot_intervals(points: &[Point3<f64>], times: &[f64], needed: usize) -> Result<Vec<f64>> {
    if points.len() < needed {
        return Err(TrajectoryError::TooFewPoints {
            needed,
            found: points.len(),
        });
    }
    if times.len() != points.len() {
        return Err(TrajectoryError::DimensionMismatch {
            what: "times".into(),
            expected: points.len(),
            found: times.len(),
        });
    }
    for (k, p) in points.iter().enumerate() {
        check_point(&format!("points[{k}]"), p)?;
    }
    let mut h = Vec::with_capacity(times.len() - 1);
    for (k, w) in times.windows(2).enumerate() {
        let d = w[1] - w[0];
        if !(d.is_finite() && d > 0.0) {
            return Err(TrajectoryError::InvalidDuration {
                name: format!(
                    "times[{}] - times[{k}] (times must increase strictly)",
                    k + 1
                ),
                value: d,
                minimum: None,
            });
        }
        h.push(d);
    }
    Ok(h)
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

/// The built-in Cartesian planner: straight lines with a profile kind (LIN).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct LinePlanner {
    /// Profile of the time law.
    pub kind: ProfileKind,
}

impl CartesianMotionPlanner for LinePlanner {
    fn plan(
        &self,
        start: &Isometry3<f64>,
        goal: &Isometry3<f64>,
        limits: &CartesianLimits,
    ) -> Result<Box<dyn Trajectory<State = PoseState>>> {
        Ok(Box::new(CartesianPath::line(
            start,
            goal,
            PathTiming::Fastest(self.kind),
            limits,
        )?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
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

    #[test]
    fn natural_spline_has_zero_end_acceleration_and_passes_through_points() {
        let pts = [
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 2.0, 0.0),
            Point3::new(3.0, 1.0, 1.0),
            Point3::new(4.0, 0.0, 0.0),
        ];
        let times = [0.0, 1.0, 2.5, 3.0];
        let q = UnitQuaternion::identity();
        let c = CartesianPath::cubic_spline(&pts, &times, SplineEnds::Natural, (q, q)).unwrap();
        assert!(c.start_state().linear_acceleration.norm() < 1e-12);
        assert!(c.end_state().linear_acceleration.norm() < 1e-12);
        for (p, t) in pts.iter().zip(times) {
            assert!((c.sample(t).pose.translation.vector - p.coords).norm() < 1e-12);
        }
    }

    #[test]
    fn bezier_end_velocities_follow_the_corrected_equation_7() {
        let q = UnitQuaternion::identity();
        let v0 = Vector3::new(1.0, 0.0, 0.0);
        let v3 = Vector3::new(0.0, -2.0, 0.0);
        let b = CartesianPath::bezier_with_velocities(
            &Point3::origin(),
            &v0,
            &Point3::new(1.0, 1.0, 0.0),
            &v3,
            (1.0, 3.0),
            (q, q),
        )
        .unwrap();
        assert!((b.duration() - 2.0).abs() < 1e-15);
        assert!((b.start_state().linear_velocity - v0).norm() < 1e-12);
        assert!((b.end_state().linear_velocity - v3).norm() < 1e-12);
        assert!(
            (b.end_state().pose.translation.vector - Vector3::new(1.0, 1.0, 0.0)).norm() < 1e-12
        );
    }

    #[test]
    fn quartic_spline_keeps_point_velocities_and_is_c2() {
        let pts = [
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(1.0, 1.0, 0.0),
        ];
        let vel = [
            Vector3::zeros(),
            Vector3::new(0.5, 0.5, 0.0),
            Vector3::zeros(),
        ];
        let q = UnitQuaternion::identity();
        let c = CartesianPath::quartic_spline(&pts, &vel, &[0.0, 1.0, 2.0], (q, q)).unwrap();
        let left = c.sample(1.0 - 1e-9);
        let right = c.sample(1.0);
        assert!((right.linear_velocity - vel[1]).norm() < 1e-12);
        assert!((left.linear_acceleration - right.linear_acceleration).norm() < 1e-6);
    }

    #[test]
    fn fitting_to_limits_slows_a_fast_spline() {
        let pts = [
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(2.0, 1.0, 0.0),
        ];
        let q = UnitQuaternion::identity();
        let c = CartesianPath::cubic_spline(&pts, &[0.0, 0.1, 0.2], SplineEnds::Natural, (q, q))
            .unwrap();
        let limits = CartesianLimits::uniform(1.0, 2.0, 10.0);
        let fitted = c.fitted_to_limits(&limits).unwrap();
        assert!(fitted.duration() > c.duration());
        let p = fitted.peaks();
        assert!(p[0] <= 1.0 + 1e-9 && p[1] <= 2.0 + 1e-9 && p[2] <= 10.0 + 1e-9);
    }
}
