//! Analytic inverse kinematics for 6R arms with an ortho-parallel base and a spherical
//! wrist (OPW: Brandstötter, Angerer, Hofbaur, "An analytical solution of the inverse
//! kinematics problem of industrial serial manipulators with an ortho-parallel basis and a
//! spherical wrist", Austrian Robotics Workshop 2014).
//!
//! The OPW model: joint 1 about the base z axis; the shoulder at `(a1, b, c1)` in the
//! frame turned by θ1; joints 2 and 3 parallel (y axis of that frame); the upper arm `c2`
//! long and vertical at θ2 = 0; from the elbow to the wrist centre `c3` along the forearm
//! and `a2` across it; the flange `c4` beyond the wrist centre. Orientation:
//! `R = Rz(θ1) Ry(θ2+θ3) Rz(θ4) Ry(θ5) Rz(θ6)`.
//!
//! Relation to the robot's joints: `q_opw = signs · q − offsets`, `q = signs · (q_opw +
//! offsets)`. The OPW base frame is the robot's base frame; the flange differs from the
//! robot's flange by a constant transform `flange_fix`, measured at q = 0 and checked at
//! other configurations when the solver is built, so parameters that do not describe the
//! chain are rejected instead of giving wrong answers.
//!
//! Invariant: an [`OpwSolver`] only exists for a robot whose DH forward kinematics it
//! reproduces to 1e-9 m / rad.

use crate::data::Data;
use crate::error::RoboticsError;
use crate::kinematics::{flange_pose_from, forward_kinematics};
use crate::model::{JointKind, OpwParameters, Robot};
use crate::spatial::{Mat3, Se3, Vec3};
use std::f64::consts::PI;

/// Analytic solver for one robot.
#[derive(Clone, Debug)]
pub struct OpwSolver {
    params: OpwParameters,
    /// Robot flange in the OPW flange frame.
    flange_fix: Se3,
    base: Se3,
    tool: Se3,
}

/// OPW forward kinematics in OPW angles: the OPW flange in the OPW base frame.
pub fn opw_forward(p: &OpwParameters, t: &[f64; 6]) -> Se3 {
    let psi3 = p.a2.atan2(p.c3);
    let k = (p.a2 * p.a2 + p.c3 * p.c3).sqrt();
    let cx1 = p.c2 * t[1].sin() + k * (t[1] + t[2] + psi3).sin() + p.a1;
    let cz1 = p.c2 * t[1].cos() + k * (t[1] + t[2] + psi3).cos();
    let (s1, c1) = t[0].sin_cos();
    let c = Vec3::new(cx1 * c1 - p.b * s1, cx1 * s1 + p.b * c1, cz1 + p.c1);
    let r = (Se3::rot_z(t[0])
        * Se3::rot_y(t[1] + t[2])
        * Se3::rot_z(t[3])
        * Se3::rot_y(t[4])
        * Se3::rot_z(t[5]))
    .rot;
    Se3::new(r, c + r.column(2) * p.c4)
}

/// Wrap an angle into (−π, π].
pub fn wrap(a: f64) -> f64 {
    let mut x = a % (2.0 * PI);
    if x > PI {
        x -= 2.0 * PI;
    } else if x <= -PI {
        x += 2.0 * PI;
    }
    x
}

/// The up to 8 OPW solutions (OPW angles, wrapped) for an OPW flange pose; unreachable
/// branches are left out.
pub fn opw_inverse(p: &OpwParameters, pose: &Se3) -> Vec<[f64; 6]> {
    let r = &pose.rot;
    let c = pose.trans - r.column(2) * p.c4;
    let mut out = Vec::with_capacity(8);
    let rad2 = c.x * c.x + c.y * c.y - p.b * p.b;
    if rad2 < 0.0 {
        return out;
    }
    let nx1 = rad2.sqrt() - p.a1;
    let tmp1 = c.y.atan2(c.x);
    let tmp2 = p.b.atan2(nx1 + p.a1);
    let theta1 = [tmp1 - tmp2, tmp1 + tmp2 - PI];
    let dz = c.z - p.c1;
    let kappa2 = p.a2 * p.a2 + p.c3 * p.c3;
    let psi3 = p.a2.atan2(p.c3);
    let kappa = kappa2.sqrt();
    // Front (shoulder over the wrist) and back (reaching over the head) branches.
    for (branch, th1) in theta1.iter().enumerate() {
        let nx = if branch == 0 { nx1 } else { nx1 + 2.0 * p.a1 };
        let s2 = nx * nx + dz * dz;
        let s = s2.sqrt();
        let cos_a = (s2 + p.c2 * p.c2 - kappa2) / (2.0 * s * p.c2);
        let cos_b = (s2 - p.c2 * p.c2 - kappa2) / (2.0 * p.c2 * kappa);
        // Allow rounding just past ±1 at the workspace boundary.
        if !(cos_a.abs() <= 1.0 + 1e-12 && cos_b.abs() <= 1.0 + 1e-12) {
            continue;
        }
        let alpha = cos_a.clamp(-1.0, 1.0).acos();
        let beta = cos_b.clamp(-1.0, 1.0).acos();
        let phi = if branch == 0 {
            nx.atan2(dz)
        } else {
            -nx.atan2(dz)
        };
        for elbow in [0, 1] {
            let (th2, th3) = if elbow == 0 {
                (phi - alpha, beta - psi3)
            } else {
                (phi + alpha, -beta - psi3)
            };
            let r0c = (Se3::rot_z(*th1) * Se3::rot_y(th2 + th3)).rot;
            let rce: Mat3 = r0c.transpose() * r;
            let s5 = (rce[(0, 2)] * rce[(0, 2)] + rce[(1, 2)] * rce[(1, 2)]).sqrt();
            let th5 = s5.atan2(rce[(2, 2)]);
            let (th4, th6) = if s5 > 1e-12 {
                (
                    rce[(1, 2)].atan2(rce[(0, 2)]),
                    rce[(2, 1)].atan2(-rce[(2, 0)]),
                )
            } else {
                // Wrist singularity (θ5 = 0): only θ4 + θ6 is defined; put it all in θ6.
                (0.0, rce[(1, 0)].atan2(rce[(0, 0)]))
            };
            out.push([*th1, th2, th3, th4, th5, th6].map(wrap));
            out.push([*th1, th2, th3, th4 + PI, -th5, th6 - PI].map(wrap));
        }
    }
    out
}

impl OpwSolver {
    /// Build the solver for `robot`, checking that its `opw` parameters reproduce its
    /// forward kinematics.
    pub fn new(robot: &Robot) -> Result<OpwSolver, RoboticsError> {
        let Some(params) = robot.opw else {
            return Err(RoboticsError::NoAnalyticSolver(
                "the robot has no OPW parameters".into(),
            ));
        };
        if robot.dof() != 6 || robot.joints.iter().any(|j| j.kind != JointKind::Revolute) {
            return Err(RoboticsError::NoAnalyticSolver(
                "OPW needs six revolute joints".into(),
            ));
        }
        let mut data = Data::new(robot);
        let fl = |data: &mut Data, q: &[f64]| -> Result<Se3, RoboticsError> {
            forward_kinematics(robot, data, q)?;
            Ok(robot.base.inverse() * flange_pose_from(robot, data))
        };
        let zero = [0.0; 6];
        let opw0 = opw_forward(&params, &to_opw(&params, &zero));
        let flange_fix = opw0.inverse() * fl(&mut data, &zero)?;
        let solver = OpwSolver {
            params,
            flange_fix,
            base: robot.base,
            tool: robot.tool,
        };
        // A few fixed, generic configurations.
        let probes = [
            [0.3, -0.4, 0.5, 0.6, -0.7, 0.8],
            [-1.1, 0.9, -0.2, -1.5, 1.2, -2.0],
            [2.0, 0.1, 1.0, 0.4, 0.3, 1.9],
        ];
        for q in probes {
            let want = fl(&mut data, &q)?;
            let got = opw_forward(&params, &to_opw(&params, &q)) * flange_fix;
            let dp = (want.trans - got.trans).norm();
            let dr = (want.rot - got.rot).norm();
            if dp > 1e-9 || dr > 1e-9 {
                return Err(RoboticsError::NoAnalyticSolver(format!(
                    "at q = {q:?} the OPW model is {dp:.3e} m / {dr:.3e} away from the DH chain"
                )));
            }
        }
        Ok(solver)
    }

    /// Every solution (robot joint angles, each wrapped into (−π, π]) for a tool pose in
    /// world coordinates. Limits are not applied here; see [`super::expand_within_limits`].
    pub fn solve_all(&self, target: &Se3) -> Vec<[f64; 6]> {
        let opw_pose =
            self.base.inverse() * *target * self.tool.inverse() * self.flange_fix.inverse();
        opw_inverse(&self.params, &opw_pose)
            .into_iter()
            .map(|t| from_opw(&self.params, &t))
            .collect()
    }

    pub fn params(&self) -> &OpwParameters {
        &self.params
    }

    /// The OPW branch of a robot configuration: (shoulder back, elbow down, wrist flipped).
    pub fn branch_of(&self, q: &[f64; 6]) -> (bool, bool, bool) {
        let t = to_opw(&self.params, q);
        let p = &self.params;
        let psi3 = p.a2.atan2(p.c3);
        // Wrist centre in the frame turned by θ1: in front of the shoulder when x > a1.
        let cx1 = p.c2 * t[1].sin()
            + (p.a2 * p.a2 + p.c3 * p.c3).sqrt() * (t[1] + t[2] + psi3).sin()
            + p.a1;
        (cx1 < 0.0, wrap(t[2] + psi3) < 0.0, wrap(t[4]) < 0.0)
    }
}

/// Robot joints to OPW angles.
pub fn to_opw(p: &OpwParameters, q: &[f64; 6]) -> [f64; 6] {
    std::array::from_fn(|i| q[i] * p.signs[i] - p.offsets[i])
}

/// OPW angles to robot joints, wrapped into (−π, π].
pub fn from_opw(p: &OpwParameters, t: &[f64; 6]) -> [f64; 6] {
    std::array::from_fn(|i| wrap((t[i] + p.offsets[i]) * p.signs[i]))
}

/// Search the signs and offsets (multiples of π/2) that make the OPW model with the given
/// lengths reproduce `robot`'s chain; `a2` and `b` may flip sign. A help for writing the
/// `[opw]` table of a new robot file.
pub fn fit_signs_and_offsets(robot: &Robot, lengths: [f64; 7]) -> Option<OpwParameters> {
    let [a1, a2, b, c1, c2, c3, c4] = lengths;
    let quarter = [0.0, PI / 2.0, -PI / 2.0, PI];
    let mut test = robot.clone();
    for sa2 in [1.0, -1.0] {
        for sb in [1.0, -1.0] {
            for mask in 0..(1u32 << 6) {
                let signs: [f64; 6] =
                    std::array::from_fn(|i| if mask >> i & 1 == 1 { -1.0 } else { 1.0 });
                for omask in 0..(4u32.pow(6)) {
                    let offsets: [f64; 6] =
                        std::array::from_fn(|i| quarter[(omask >> (2 * i) & 3) as usize]);
                    test.opw = Some(OpwParameters {
                        a1,
                        a2: a2 * sa2,
                        b: b * sb,
                        c1,
                        c2,
                        c3,
                        c4,
                        offsets,
                        signs,
                    });
                    if OpwSolver::new(&test).is_ok() {
                        return test.opw;
                    }
                }
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_inverts_forward_on_every_branch() {
        let p = OpwParameters {
            a1: 0.18,
            a2: -0.12,
            b: 0.05,
            c1: 0.4,
            c2: 0.6,
            c3: 0.62,
            c4: 0.115,
            offsets: [0.0; 6],
            signs: [1.0; 6],
        };
        let t = [0.3, -0.4, 0.9, 0.5, 0.7, -0.2];
        let pose = opw_forward(&p, &t);
        let sols = opw_inverse(&p, &pose);
        assert_eq!(sols.len(), 8);
        for (i, s) in sols.iter().enumerate() {
            let back = opw_forward(&p, s);
            let dp = (back.trans - pose.trans).norm();
            let dr = (back.rot - pose.rot).norm();
            assert!(
                dp < 1e-10 && dr < 1e-10,
                "solution {i} {s:?}: {dp:.3e} {dr:.3e}"
            );
        }
    }
}
