//! Robot models, kinematics and dynamics; the API for user algorithms. Knows nothing of IRL.
//!
//! Map of the crate:
//! - [`spatial`]: spatial vector algebra (twists, wrenches, rigid transforms, inertias);
//! - [`model`]: the robot model (a kinematic tree of revolute/prismatic joints with
//!   limits, inertia, motors, friction, base/flange/tool frames) and DH construction;
//! - [`data`]: the preallocated workspace every algorithm writes into;
//! - [`kinematics`]: forward kinematics of every frame, Jacobians, manipulability;
//! - [`dynamics`]: RNEA, gravity/Coriolis terms, CRBA, unit-column mass matrix, ABA,
//!   Cholesky forward dynamics, energies;
//! - [`ik`]: the [`ik::IkSolver`] trait (plug in your own solver), damped least squares /
//!   Levenberg–Marquardt with restarts, analytic OPW, configuration selection;
//! - [`integrate`]: RK4 and adaptive Dormand–Prince RK45 with dense output;
//! - [`robot_file`] and [`urdf`]: loading robots, with diagnostics (codes E3101–E3199);
//! - [`library`]: the built-in robots (`puma560`, `panda`, `stanford`, `kr5`, `pa10`,
//!   `irb140`, `rv6s`, `ur5`).
//!
//! Invariants: SI units and radians everywhere; no function panics on any input (wrong
//! lengths are [`RoboticsError`]s, bad files are diagnostics).

pub mod data;
pub mod dynamics;
pub mod error;
pub mod kinematics;
pub mod model;
pub mod spatial;

pub use data::Data;
pub use error::RoboticsError;
pub use model::{DhConvention, DhLink, Joint, JointKind, JointLimits, MassProperties, Robot};
pub use spatial::Se3;
pub mod ik;
pub mod integrate;
pub mod library;
pub mod robot_file;
pub mod urdf;
