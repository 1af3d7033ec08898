//! Timed curves: natural and clamped cubic splines, quartic splines with a velocity at every
//! point, and the seed's Bézier curves (its equations 6–8, equation 7 corrected). All are
//! polynomials in time through points at given times; their orientation goes from the start
//! to the end orientation by SLERP with a quintic time law.

use nalgebra::{Point3, UnitQuaternion, Vector3};

use super::{CartesianPath, PositionLaw, check_point, relative_rotation};
use crate::error::{Result, TrajectoryError, finite};
use crate::joint::solve_velocities;
use crate::piecewise::{Piece, Piecewise1d};
use crate::traits::Continuity;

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

impl CartesianPath {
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
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{CartesianLimits, Trajectory};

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
