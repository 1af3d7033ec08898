//! Joint and Cartesian trajectories, velocity profiles and blending; knows nothing of IRL.
//!
//! The crate is a library of motions sampled over time:
//!
//! - [`profile`]: rest-to-rest profiles of one axis (constant velocity, constant
//!   acceleration, trapezoidal, jerk-limited S-curve time-optimal like Ruckig);
//! - [`joint`]: motions of `n` joints ([`JointTrajectory`]): cubic and quintic polynomials
//!   with boundary conditions, synchronised point-to-point motion ([`PtpPlanner`]), via
//!   points with optional velocities ([`joint::via_points`]);
//! - [`cartesian`]: tool-pose motions ([`CartesianPath`]): line, arc through three points,
//!   full circle with SLERP orientation, cubic and quartic splines, the seed's Bézier curves;
//! - [`composite`]: segments in sequence with blended transitions and a continuity report
//!   per transition ([`Composite`]);
//! - [`Trajectory`]: the trait all of them implement (duration, sample at any time, fixed-step
//!   sampling), and [`JointMotionPlanner`] / [`CartesianMotionPlanner`], through which a user
//!   plugs in their own generator.
//!
//! Units are SI (m, rad, s). Every scalar motion is stored as a [`Piecewise1d`]; all sampling
//! is total (never panics; outside the time range the nearest end is held at rest). Errors
//! are [`TrajectoryError`] values with a message naming the offending input.

mod bridge;
pub mod cartesian;
pub mod composite;
pub mod error;
pub mod joint;
pub mod piecewise;
pub mod profile;
mod traits;

pub use cartesian::{
    CartesianLimits, CartesianPath, LinePlanner, PathGeometry, PathTiming, SplineEnds, slerp,
};
pub use composite::{
    Blend, Blendable, Composite, CompositeBuilder, Placement, Segment, TransitionKind,
    TransitionReport,
};
pub use error::{Result, TrajectoryError};
pub use joint::{JointTrajectory, PtpPlanner, Synchronization, ViaPoint, ViaTiming};
pub use piecewise::{Piece, Piecewise1d, ScalarState};
pub use profile::{AxisLimits, ProfileKind};
pub use traits::{
    CartesianMotionPlanner, Continuity, JointMotionPlanner, JointState, MotionState, PoseState,
    Trajectory,
};
