//! Errors of the numerical API (wrong vector lengths, singular matrices). Errors in robot
//! files are diagnostics instead (see [`crate::robot_file`]).

use std::fmt;

#[derive(Clone, Debug, PartialEq)]
pub enum RoboticsError {
    /// An input vector or workspace has the wrong length.
    Dimension {
        what: &'static str,
        expected: usize,
        got: usize,
    },
    /// The mass matrix is not positive definite (a link without inertia, say).
    NotPositiveDefinite,
    /// An input contains NaN or an infinity.
    NotFinite(&'static str),
    /// A hand-built model breaks an invariant: a joint's parent does not come before it,
    /// or the flange joint does not exist.
    InvalidModel,
    /// The analytic solver does not apply to this robot.
    NoAnalyticSolver(String),
}

impl fmt::Display for RoboticsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RoboticsError::Dimension {
                what,
                expected,
                got,
            } => write!(f, "{what}: expected {expected} values, got {got}"),
            RoboticsError::NotPositiveDefinite => {
                write!(
                    f,
                    "the mass matrix is not positive definite (links without inertia?)"
                )
            }
            RoboticsError::InvalidModel => write!(
                f,
                "invalid robot model: every joint's parent must come before it and the flange joint must exist"
            ),
            RoboticsError::NotFinite(what) => write!(f, "{what} contains NaN or infinity"),
            RoboticsError::NoAnalyticSolver(why) => {
                write!(f, "no analytic inverse kinematics for this robot: {why}")
            }
        }
    }
}

impl std::error::Error for RoboticsError {}
