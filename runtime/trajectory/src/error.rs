//! The one error type of the crate. Every fallible constructor returns it; the message says
//! which input is wrong and what would be accepted, so a caller can show it to a user as is.

use std::fmt;

/// Why a trajectory could not be built.
#[derive(Debug, Clone, PartialEq)]
pub enum TrajectoryError {
    /// A limit (velocity, acceleration, jerk …) is zero, negative, NaN or, where a finite
    /// value is needed, infinite.
    InvalidLimit {
        /// Which limit, e.g. `"max_velocity[2]"`.
        name: String,
        /// The value given.
        value: f64,
    },
    /// An input value (position, time, velocity …) is NaN or infinite.
    NonFinite {
        /// Which input.
        name: String,
    },
    /// A duration or time is not usable (negative, zero where a motion needs time, or
    /// shorter than the fastest motion the limits allow).
    InvalidDuration {
        /// Which duration.
        name: String,
        /// The value given.
        value: f64,
        /// The smallest value that would be accepted, where there is one.
        minimum: Option<f64>,
    },
    /// Two inputs that must have the same length do not.
    DimensionMismatch {
        /// What was compared.
        what: String,
        /// Expected length.
        expected: usize,
        /// Length found.
        found: usize,
    },
    /// The geometry asked for does not exist (collinear arc points, coincident points …).
    DegenerateGeometry {
        /// What is wrong.
        reason: String,
    },
    /// The motion cannot be made to respect the limits (e.g. a prescribed via velocity above
    /// the velocity limit).
    Infeasible {
        /// What is wrong.
        reason: String,
    },
    /// Too few points for the requested curve.
    TooFewPoints {
        /// Points needed.
        needed: usize,
        /// Points given.
        found: usize,
    },
}

impl fmt::Display for TrajectoryError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TrajectoryError::InvalidLimit { name, value } => {
                write!(f, "limit `{name}` must be positive and finite, got {value}")
            }
            TrajectoryError::NonFinite { name } => write!(f, "`{name}` is not a finite number"),
            TrajectoryError::InvalidDuration {
                name,
                value,
                minimum: Some(min),
            } => write!(
                f,
                "`{name}` = {value} s is too short: the limits need at least {min} s"
            ),
            TrajectoryError::InvalidDuration {
                name,
                value,
                minimum: None,
            } => {
                write!(
                    f,
                    "`{name}` = {value} s must be a positive, finite duration"
                )
            }
            TrajectoryError::DimensionMismatch {
                what,
                expected,
                found,
            } => {
                write!(f, "{what}: expected {expected} values, found {found}")
            }
            TrajectoryError::DegenerateGeometry { reason } => {
                write!(f, "degenerate geometry: {reason}")
            }
            TrajectoryError::Infeasible { reason } => write!(f, "infeasible motion: {reason}"),
            TrajectoryError::TooFewPoints { needed, found } => {
                write!(f, "need at least {needed} points, got {found}")
            }
        }
    }
}

impl std::error::Error for TrajectoryError {}

/// Shorthand used throughout the crate.
pub type Result<T> = std::result::Result<T, TrajectoryError>;

/// Checks that `value` is finite.
pub(crate) fn finite(name: impl FnOnce() -> String, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(TrajectoryError::NonFinite { name: name() })
    }
}

/// Checks that a limit is positive; `allow_infinite` admits `f64::INFINITY` (no limit).
pub(crate) fn positive_limit(
    name: impl FnOnce() -> String,
    value: f64,
    allow_infinite: bool,
) -> Result<f64> {
    let ok = value > 0.0 && (value.is_finite() || (allow_infinite && value == f64::INFINITY));
    if ok {
        Ok(value)
    } else {
        Err(TrajectoryError::InvalidLimit {
            name: name(),
            value,
        })
    }
}
