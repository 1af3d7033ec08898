//! Rest-to-rest velocity profiles of one axis: constant velocity, constant acceleration
//! (triangular velocity), trapezoidal velocity and jerk-limited (S-curve, seven phases).
//!
//! Invariants:
//! - Every profile starts at `start` and ends at `goal` (to rounding), at rest, and never
//!   exceeds the limits it was planned with (the constant-velocity profile has, by
//!   definition, velocity steps at its ends: its acceleration is unbounded there).
//! - [`plan_time_optimal`] gives the shortest motion of its kind. For the jerk-limited kind
//!   this is the same time-optimal rest-to-rest profile as Ruckig's (closed form, no
//!   iteration), so durations agree with Ruckig to rounding.
//! - [`plan_with_duration`] gives a motion of exactly the requested duration (≥ the optimum)
//!   with the *same* acceleration and jerk limits and a lower cruise velocity, the way
//!   Ruckig synchronises the axes that are not the slowest.

use crate::error::{Result, TrajectoryError, finite, positive_limit};
use crate::piecewise::{Piece, Piecewise1d, ScalarState};

/// The shape of a rest-to-rest profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ProfileKind {
    /// Moves at the velocity limit from start to end (velocity steps at both ends: C0).
    ConstantVelocity,
    /// Accelerates then decelerates at a constant rate, no cruise (triangular velocity,
    /// C1). If the peak would exceed the velocity limit the acceleration is lowered.
    ConstantAcceleration,
    /// Trapezoidal velocity: constant acceleration, cruise, constant deceleration (C1).
    Trapezoidal,
    /// Jerk-limited S-curve with up to seven phases of constant jerk (C2).
    JerkLimited,
}

impl ProfileKind {
    /// Order of continuity of the position over the whole motion, ends included (the motion
    /// is held at rest before and after).
    pub fn continuity(self) -> crate::Continuity {
        match self {
            ProfileKind::ConstantVelocity => crate::Continuity::C0,
            ProfileKind::ConstantAcceleration | ProfileKind::Trapezoidal => crate::Continuity::C1,
            ProfileKind::JerkLimited => crate::Continuity::C2,
        }
    }
}

/// Kinematic limits of one axis (absolute values). `jerk` may be `f64::INFINITY` for every
/// kind except [`ProfileKind::JerkLimited`]; the acceleration may be infinite only for
/// [`ProfileKind::ConstantVelocity`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisLimits {
    /// Maximum |velocity|.
    pub velocity: f64,
    /// Maximum |acceleration|.
    pub acceleration: f64,
    /// Maximum |jerk|.
    pub jerk: f64,
}

impl AxisLimits {
    /// Limits with the given values.
    pub fn new(velocity: f64, acceleration: f64, jerk: f64) -> Self {
        AxisLimits {
            velocity,
            acceleration,
            jerk,
        }
    }

    fn validated(&self, kind: ProfileKind, axis: &str) -> Result<AxisLimits> {
        let v = positive_limit(|| format!("{axis}max_velocity"), self.velocity, false)?;
        let a = positive_limit(
            || format!("{axis}max_acceleration"),
            self.acceleration,
            kind == ProfileKind::ConstantVelocity,
        )?;
        let j = positive_limit(
            || format!("{axis}max_jerk"),
            self.jerk,
            kind != ProfileKind::JerkLimited,
        )?;
        Ok(AxisLimits {
            velocity: v,
            acceleration: a,
            jerk: j,
        })
    }
}

/// Phase durations of a symmetric rest-to-rest profile (accelerate, cruise, decelerate).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Phases {
    /// Jerk ramp time (0 without a jerk limit).
    ramp: f64,
    /// Constant-acceleration time in the acceleration phase.
    hold: f64,
    /// Cruise time.
    cruise: f64,
    /// Jerk during the ramps.
    jerk: f64,
    /// Acceleration during the hold.
    acceleration: f64,
    /// Velocity during the cruise (the peak velocity).
    velocity: f64,
}

impl Phases {
    fn duration(&self) -> f64 {
        4.0 * self.ramp + 2.0 * self.hold + self.cruise
    }
}

/// Plans the fastest rest-to-rest motion of `kind` from `start` to `goal`.
pub fn plan_time_optimal(
    kind: ProfileKind,
    start: f64,
    goal: f64,
    limits: AxisLimits,
) -> Result<Piecewise1d> {
    let (distance, limits) = prepare(kind, start, goal, limits)?;
    if distance == 0.0 {
        return Ok(Piecewise1d::constant(start, 0.0));
    }
    let phases = optimal_phases(kind, distance, &limits);
    Ok(build(start, goal, &phases))
}

/// Duration of the fastest rest-to-rest motion of `kind` (no allocation).
pub fn optimal_duration(
    kind: ProfileKind,
    start: f64,
    goal: f64,
    limits: AxisLimits,
) -> Result<f64> {
    let (distance, limits) = prepare(kind, start, goal, limits)?;
    if distance == 0.0 {
        return Ok(0.0);
    }
    Ok(optimal_phases(kind, distance, &limits).duration())
}

/// Plans a rest-to-rest motion of `kind` that lasts exactly `duration`, keeping the
/// acceleration and jerk limits and lowering the cruise velocity (or, for the constant-
/// velocity and constant-acceleration kinds, the velocity or acceleration).
///
/// Fails with [`TrajectoryError::InvalidDuration`] if `duration` is shorter than the
/// time-optimal duration (a relative slack of 1e-12 is accepted and treated as optimal).
pub fn plan_with_duration(
    kind: ProfileKind,
    start: f64,
    goal: f64,
    limits: AxisLimits,
    duration: f64,
) -> Result<Piecewise1d> {
    let (distance, limits) = prepare(kind, start, goal, limits)?;
    if !(duration.is_finite() && duration >= 0.0) {
        return Err(TrajectoryError::InvalidDuration {
            name: "duration".into(),
            value: duration,
            minimum: None,
        });
    }
    if distance == 0.0 {
        return Ok(Piecewise1d::constant(start, duration));
    }
    let optimal = optimal_phases(kind, distance, &limits);
    let t_min = optimal.duration();
    if duration < t_min * (1.0 - 1e-12) {
        return Err(TrajectoryError::InvalidDuration {
            name: "duration".into(),
            value: duration,
            minimum: Some(t_min),
        });
    }
    let phases = if duration <= t_min {
        optimal
    } else {
        stretched_phases(kind, distance, &limits, duration, &optimal)
    };
    Ok(build(start, goal, &phases))
}

fn prepare(
    kind: ProfileKind,
    start: f64,
    goal: f64,
    limits: AxisLimits,
) -> Result<(f64, AxisLimits)> {
    finite(|| "start".into(), start)?;
    finite(|| "goal".into(), goal)?;
    let limits = limits.validated(kind, "")?;
    let distance = (goal - start).abs();
    if !distance.is_finite() {
        return Err(TrajectoryError::NonFinite {
            name: "goal - start".into(),
        });
    }
    Ok((distance, limits))
}

/// Time-optimal phases for a positive `distance`.
fn optimal_phases(kind: ProfileKind, distance: f64, l: &AxisLimits) -> Phases {
    let (v, a, j) = (l.velocity, l.acceleration, l.jerk);
    match kind {
        ProfileKind::ConstantVelocity => Phases {
            ramp: 0.0,
            hold: 0.0,
            cruise: distance / v,
            jerk: 0.0,
            acceleration: 0.0,
            velocity: v,
        },
        ProfileKind::ConstantAcceleration => {
            // Triangle at full acceleration unless its peak would pass the velocity limit.
            let a_used = if (a * distance).sqrt() > v {
                v * v / distance
            } else {
                a
            };
            let peak = (a_used * distance).sqrt();
            Phases {
                ramp: 0.0,
                hold: peak / a_used,
                cruise: 0.0,
                jerk: 0.0,
                acceleration: a_used,
                velocity: peak,
            }
        }
        ProfileKind::Trapezoidal => {
            let peak = v.min((a * distance).sqrt());
            let hold = peak / a;
            Phases {
                ramp: 0.0,
                hold,
                cruise: (distance - peak * hold) / peak,
                jerk: 0.0,
                acceleration: a,
                velocity: peak,
            }
            .clamped()
        }
        ProfileKind::JerkLimited => jerk_limited_optimal(distance, v, a, j),
    }
}

impl Phases {
    /// Removes a negative cruise left by rounding.
    fn clamped(mut self) -> Self {
        self.cruise = self.cruise.max(0.0);
        self
    }
}

/// Jerk-limited phases that reach peak velocity `peak` (≤ the velocity limit) and cruise
/// for whatever distance is left.
fn jerk_limited_for_peak(distance: f64, peak: f64, a: f64, j: f64) -> Phases {
    let (ramp, hold, accel) = if peak * j >= a * a {
        (a / j, peak / a - a / j, a)
    } else {
        let ramp = (peak / j).sqrt();
        (ramp, 0.0, j * ramp)
    };
    // Distance covered while accelerating from rest to `peak` (symmetric phase).
    let accel_distance = peak * (2.0 * ramp + hold) / 2.0;
    Phases {
        ramp,
        hold,
        cruise: (distance - 2.0 * accel_distance) / peak,
        jerk: j,
        acceleration: accel,
        velocity: peak,
    }
    .clamped()
}

fn jerk_limited_optimal(distance: f64, v: f64, a: f64, j: f64) -> Phases {
    let with_cruise = jerk_limited_for_peak(distance, v, a, j);
    let accel_time = 2.0 * with_cruise.ramp + with_cruise.hold;
    if v * accel_time <= distance {
        return with_cruise;
    }
    // No cruise. With the acceleration limit reached: peak²/a + peak·a/j = distance; the
    // root is written in the cancellation-free form.
    let c = a * a / j;
    let peak = 2.0 * a * distance / (c + (c * c + 4.0 * a * distance).sqrt());
    if peak * j >= a * a {
        return Phases {
            cruise: 0.0,
            ..jerk_limited_for_peak(distance, peak, a, j)
        };
    }
    // Neither limit reached: four jerk ramps, distance = 2·j·ramp³.
    let ramp = (distance / (2.0 * j)).cbrt();
    Phases {
        ramp,
        hold: 0.0,
        cruise: 0.0,
        jerk: j,
        acceleration: j * ramp,
        velocity: j * ramp * ramp,
    }
}

/// Phases of exactly `duration` (> the optimum) with a lowered peak velocity.
fn stretched_phases(
    kind: ProfileKind,
    distance: f64,
    l: &AxisLimits,
    duration: f64,
    optimal: &Phases,
) -> Phases {
    let (a, j) = (l.acceleration, l.jerk);
    match kind {
        ProfileKind::ConstantVelocity => Phases {
            cruise: duration,
            velocity: distance / duration,
            ..*optimal
        },
        ProfileKind::ConstantAcceleration => {
            let half = duration / 2.0;
            Phases {
                hold: half,
                acceleration: distance / (half * half),
                velocity: distance / half,
                ..*optimal
            }
        }
        ProfileKind::Trapezoidal => {
            // duration = distance/peak + peak/a; the smaller root has the longest cruise.
            let disc = (duration * duration - 4.0 * distance / a).max(0.0);
            let peak = 2.0 * distance / (duration + disc.sqrt());
            let hold = peak / a;
            Phases {
                hold,
                cruise: duration - 2.0 * hold,
                velocity: peak,
                ..*optimal
            }
            .clamped()
        }
        ProfileKind::JerkLimited => {
            // With the acceleration limit reached: duration = distance/peak + peak/a + a/j.
            let b = duration - a / j;
            let disc = b * b - 4.0 * distance / a;
            if disc >= 0.0 && b > 0.0 {
                let peak = 2.0 * distance / (b + disc.sqrt());
                if peak * j >= a * a && peak <= optimal.velocity * (1.0 + 1e-12) {
                    let mut p = jerk_limited_for_peak(distance, peak, a, j);
                    p.cruise = (duration - 2.0 * (2.0 * p.ramp + p.hold)).max(0.0);
                    return p;
                }
            }
            // Otherwise the acceleration limit is not reached: with u = √peak,
            // f(u) = 2u³/√j − duration·u² + distance = 0 on (0, √peak_opt]; f is positive at
            // 0 and non-positive at the optimum, so a safeguarded Newton iteration converges.
            let sj = j.sqrt();
            let f = |u: f64| 2.0 * u * u * u / sj - duration * u * u + distance;
            let df = |u: f64| 6.0 * u * u / sj - 2.0 * duration * u;
            let (mut lo, mut hi) = (0.0, optimal.velocity.min((a * a) / j).sqrt());
            let mut u = hi;
            for _ in 0..100 {
                let fu = f(u);
                if fu == 0.0 {
                    break;
                }
                if fu > 0.0 {
                    lo = u;
                } else {
                    hi = u;
                }
                let d = df(u);
                let mut next = if d != 0.0 {
                    u - fu / d
                } else {
                    0.5 * (lo + hi)
                };
                if !(next > lo && next < hi) {
                    next = 0.5 * (lo + hi);
                }
                // Converged to a few ulps (Newton may then alternate between neighbours).
                let converged = (next - u).abs() <= 4.0 * f64::EPSILON * u;
                u = next;
                if converged {
                    break;
                }
            }
            let peak = u * u;
            let ramp = (peak / j).sqrt();
            Phases {
                ramp,
                hold: 0.0,
                cruise: (duration - 4.0 * ramp).max(0.0),
                jerk: j,
                acceleration: j * ramp,
                velocity: peak,
            }
        }
    }
}

/// Builds the pieces of a profile from `start` towards `goal`.
fn build(start: f64, goal: f64, p: &Phases) -> Piecewise1d {
    // Built directly in the direction of the goal from `start`; the end lands on `goal` to
    // rounding. Zero-length phases are skipped (every phase sets the rates it needs).
    let sign = if goal >= start { 1.0 } else { -1.0 };
    let mut pieces = Vec::with_capacity(7);
    let mut state = ScalarState {
        position: start,
        ..ScalarState::default()
    };
    let mut push = |jerk: f64, acceleration: Option<f64>, velocity: Option<f64>, duration: f64| {
        if let Some(a) = acceleration {
            state.acceleration = sign * a;
        }
        if let Some(v) = velocity {
            state.velocity = sign * v;
        }
        if duration > 0.0 {
            let piece = Piece::constant_jerk(state, sign * jerk, duration);
            state = piece.eval(duration);
            pieces.push(piece);
        }
    };
    if p.ramp > 0.0 {
        // Seven constant-jerk phases.
        push(p.jerk, None, None, p.ramp);
        push(0.0, Some(p.acceleration), None, p.hold);
        push(-p.jerk, None, None, p.ramp);
        push(0.0, Some(0.0), Some(p.velocity), p.cruise);
        push(-p.jerk, None, None, p.ramp);
        push(0.0, Some(-p.acceleration), None, p.hold);
        push(p.jerk, None, None, p.ramp);
    } else {
        // Steps in acceleration (or, for constant velocity, in velocity).
        push(0.0, Some(p.acceleration), None, p.hold);
        push(0.0, Some(0.0), Some(p.velocity), p.cruise);
        push(0.0, Some(-p.acceleration), None, p.hold);
    }
    Piecewise1d::from_pieces(pieces, start)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lim(v: f64, a: f64, j: f64) -> AxisLimits {
        AxisLimits::new(v, a, j)
    }

    #[test]
    fn jerk_limited_with_cruise_is_analytic() {
        let m = plan_time_optimal(ProfileKind::JerkLimited, 0.0, 1.0, lim(1.0, 2.0, 10.0)).unwrap();
        assert!((m.duration() - 1.7).abs() < 1e-12);
        assert!((m.end_state().position - 1.0).abs() < 1e-12);
        let (v, a, j) = m.peaks();
        assert!(v <= 1.0 + 1e-12 && a <= 2.0 + 1e-12 && j <= 10.0 + 1e-12);
    }

    #[test]
    fn negative_direction_mirrors() {
        let m = plan_time_optimal(
            ProfileKind::Trapezoidal,
            2.0,
            -1.0,
            lim(1.0, 1.0, f64::INFINITY),
        )
        .unwrap();
        assert!((m.end_state().position + 1.0).abs() < 1e-12);
        assert!(m.sample(1.0).velocity < 0.0);
        assert!((m.duration() - 4.0).abs() < 1e-12);
    }

    #[test]
    fn stretched_profiles_last_exactly_the_duration() {
        for kind in [
            ProfileKind::ConstantVelocity,
            ProfileKind::ConstantAcceleration,
            ProfileKind::Trapezoidal,
            ProfileKind::JerkLimited,
        ] {
            for &(d, t) in &[(1.0, 5.0), (0.1, 0.9), (0.05, 10.0), (3.0, 3.5)] {
                let l = lim(1.0, 2.0, 10.0);
                let tmin = optimal_duration(kind, 0.0, d, l).unwrap();
                if t < tmin {
                    assert!(plan_with_duration(kind, 0.0, d, l, t).is_err());
                    continue;
                }
                let m = plan_with_duration(kind, 0.0, d, l, t).unwrap();
                assert!(
                    (m.duration() - t).abs() < 1e-9,
                    "{kind:?} {d} {t}: {}",
                    m.duration()
                );
                assert!(
                    (m.end_state().position - d).abs() < 1e-9,
                    "{kind:?} {d} {t}"
                );
                let (v, a, j) = m.peaks();
                assert!(v <= 1.0 + 1e-9, "{kind:?} v {v}");
                if kind != ProfileKind::ConstantVelocity {
                    assert!(a <= 2.0 + 1e-9, "{kind:?} a {a}");
                }
                if kind == ProfileKind::JerkLimited {
                    assert!(j <= 10.0 + 1e-9);
                }
            }
        }
    }

    #[test]
    fn bad_limits_are_errors() {
        assert!(matches!(
            plan_time_optimal(
                ProfileKind::JerkLimited,
                0.0,
                1.0,
                lim(1.0, 1.0, f64::INFINITY)
            ),
            Err(TrajectoryError::InvalidLimit { .. })
        ));
        assert!(
            plan_time_optimal(ProfileKind::Trapezoidal, 0.0, 1.0, lim(-1.0, 1.0, 1.0)).is_err()
        );
        assert!(
            plan_time_optimal(ProfileKind::Trapezoidal, f64::NAN, 1.0, lim(1.0, 1.0, 1.0)).is_err()
        );
        assert!(
            plan_with_duration(ProfileKind::Trapezoidal, 0.0, 1.0, lim(1.0, 1.0, 1.0), 0.5)
                .is_err()
        );
    }

    #[test]
    fn zero_distance_is_a_hold() {
        let m = plan_with_duration(ProfileKind::JerkLimited, 3.0, 3.0, lim(1.0, 1.0, 1.0), 2.0)
            .unwrap();
        assert_eq!(m.duration(), 2.0);
        assert_eq!(m.sample(1.0).position, 3.0);
    }
}
