//! The preallocated workspace of the algorithms (Pinocchio's `Data`).
//!
//! One [`Data`] belongs to one robot model: it is sized from it once, and every algorithm
//! writes its intermediate and final results here, so the hot loops never allocate.
//! Invariant: every per-joint vector has exactly `dof` entries and the matrices are
//! `dof × dof` (or `6 × dof`); algorithms check the inputs' lengths against `dof` before
//! touching anything.

use crate::error::RoboticsError;
use crate::model::Robot;
use crate::spatial::{ArticulatedInertia, Force, Inertia, Motion, Se3};
use nalgebra::{DMatrix, Matrix6xX};

/// Workspace and results of the kinematics and dynamics algorithms.
#[derive(Clone, Debug)]
pub struct Data {
    pub(crate) dof: usize,
    /// Joint frame i in its parent's frame, at the last configuration.
    pub li_m_i: Vec<Se3>,
    /// Joint frame i in the world, at the last configuration.
    pub o_m_i: Vec<Se3>,
    pub(crate) v: Vec<Motion>,
    pub(crate) a: Vec<Motion>,
    pub(crate) f: Vec<Force>,
    pub(crate) c: Vec<Motion>,
    pub(crate) ycrb: Vec<Inertia>,
    pub(crate) ia: Vec<ArticulatedInertia>,
    pub(crate) pa: Vec<Force>,
    pub(crate) u_vec: Vec<Force>,
    pub(crate) d_inv: Vec<f64>,
    pub(crate) u: Vec<f64>,
    /// Joint torques of the last inverse-dynamics call.
    pub tau: Vec<f64>,
    /// Joint accelerations of the last forward-dynamics call.
    pub qdd: Vec<f64>,
    /// Mass matrix of the last CRBA call (full, symmetric).
    pub mass: DMatrix<f64>,
    /// Geometric Jacobian of the last Jacobian call.
    pub jacobian: Matrix6xX<f64>,
    pub(crate) scratch: Vec<f64>,
    /// Always zero: the q̇ = 0 / q̈ = 0 argument of the RNEA variants.
    pub(crate) zeros: Vec<f64>,
    pub(crate) chol: DMatrix<f64>,
}

impl Data {
    pub fn new(robot: &Robot) -> Data {
        let n = robot.dof();
        Data {
            dof: n,
            li_m_i: vec![Se3::identity(); n],
            o_m_i: vec![Se3::identity(); n],
            v: vec![Motion::zero(); n],
            a: vec![Motion::zero(); n],
            f: vec![Force::zero(); n],
            c: vec![Motion::zero(); n],
            ycrb: vec![Inertia::zero(); n],
            ia: vec![ArticulatedInertia::default(); n],
            pa: vec![Force::zero(); n],
            u_vec: vec![Force::zero(); n],
            d_inv: vec![0.0; n],
            u: vec![0.0; n],
            tau: vec![0.0; n],
            qdd: vec![0.0; n],
            mass: DMatrix::zeros(n, n),
            jacobian: Matrix6xX::zeros(n),
            scratch: vec![0.0; n],
            zeros: vec![0.0; n],
            chol: DMatrix::zeros(n, n),
        }
    }

    pub fn dof(&self) -> usize {
        self.dof
    }

    /// Check that `data` was made for `robot` and that `v` has one entry per joint.
    pub(crate) fn check(
        &self,
        robot: &Robot,
        what: &'static str,
        v: &[f64],
    ) -> Result<(), RoboticsError> {
        if self.dof != robot.dof() {
            return Err(RoboticsError::Dimension {
                what: "workspace (Data made for another robot)",
                expected: robot.dof(),
                got: self.dof,
            });
        }
        // The parent-before-child invariant is what makes every recursion index safe; the
        // fields of Robot are public, so a hand-built model is checked (O(n), a few ns).
        let well_formed = robot
            .joints
            .iter()
            .enumerate()
            .all(|(i, j)| j.parent.is_none_or(|p| p < i))
            && (robot.joints.is_empty() || robot.flange_joint < robot.joints.len());
        if !well_formed {
            return Err(RoboticsError::InvalidModel);
        }
        if v.len() != self.dof {
            return Err(RoboticsError::Dimension {
                what,
                expected: self.dof,
                got: v.len(),
            });
        }
        Ok(())
    }
}
