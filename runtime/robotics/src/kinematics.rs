//! Forward kinematics of every frame, geometric Jacobians, manipulability and singularity
//! detection.
//!
//! Conventions: poses are in world coordinates (the robot `base` included); the geometric
//! Jacobian has rows `vx vy vz wx wy wz` and maps joint velocities to the linear velocity
//! of the tool origin and the angular velocity of the tool, both in base (world) axes
//! ([`jacobian`]) or in tool axes ([`jacobian_tool`]). This is roboticstoolbox's `jacob0` /
//! `jacobe` and Pinocchio's `LOCAL_WORLD_ALIGNED` / `LOCAL`.

use crate::data::Data;
use crate::error::RoboticsError;
use crate::model::{Joint, JointKind, Robot};
use crate::spatial::{Se3, Vec3};
use nalgebra::{Matrix6xX, SVD};

/// The joint frame in its parent frame at joint value `q`.
#[inline]
pub fn joint_transform(joint: &Joint, q: f64) -> Se3 {
    match joint.kind {
        JointKind::Revolute => {
            let (s, c) = q.sin_cos();
            joint.placement.times_rot_z(s, c)
        }
        JointKind::Prismatic => joint.placement.times_trans_z(q),
    }
}

/// Forward kinematics of every joint frame: fills `data.li_m_i` and `data.o_m_i`.
pub fn forward_kinematics(robot: &Robot, data: &mut Data, q: &[f64]) -> Result<(), RoboticsError> {
    data.check(robot, "q", q)?;
    for (i, (joint, &qi)) in robot.joints.iter().zip(q).enumerate() {
        let li = joint_transform(joint, qi);
        data.li_m_i[i] = li;
        data.o_m_i[i] = match joint.parent {
            // parent < i is a model invariant, so data.o_m_i[p] is already set.
            Some(p) => data.o_m_i[p] * li,
            None => robot.base * li,
        };
    }
    Ok(())
}

/// The tool pose after [`forward_kinematics`].
pub fn tool_pose_from(robot: &Robot, data: &Data) -> Se3 {
    flange_pose_from(robot, data) * robot.tool
}

/// The flange pose after [`forward_kinematics`].
pub fn flange_pose_from(robot: &Robot, data: &Data) -> Se3 {
    match data.o_m_i.get(robot.flange_joint) {
        Some(m) => *m * robot.flange,
        None => robot.base * robot.flange,
    }
}

/// The tool pose at `q` (world coordinates).
pub fn tool_pose(robot: &Robot, data: &mut Data, q: &[f64]) -> Result<Se3, RoboticsError> {
    forward_kinematics(robot, data, q)?;
    Ok(tool_pose_from(robot, data))
}

/// The pose of every link frame (DH or URDF link frame), in joint order, after
/// [`forward_kinematics`].
pub fn link_poses_from(robot: &Robot, data: &Data) -> Vec<Se3> {
    robot
        .joints
        .iter()
        .zip(&data.o_m_i)
        .map(|(j, m)| *m * j.link_frame)
        .collect()
}

/// Every named frame after [`forward_kinematics`]: base, each link, extra frames, flange
/// and tool.
pub fn all_frames_from(robot: &Robot, data: &Data) -> Vec<(String, Se3)> {
    let mut out = vec![("base".to_string(), robot.base)];
    for (j, pose) in robot.joints.iter().zip(link_poses_from(robot, data)) {
        out.push((j.name.clone(), pose));
    }
    for f in &robot.frames {
        let parent = match f.joint {
            Some(j) => data.o_m_i.get(j).copied().unwrap_or(robot.base),
            None => robot.base,
        };
        out.push((f.name.clone(), parent * f.placement));
    }
    out.push(("flange".to_string(), flange_pose_from(robot, data)));
    out.push(("tool".to_string(), tool_pose_from(robot, data)));
    out
}

/// Geometric Jacobian at the tool origin in base (world) axes, into `data.jacobian`.
pub fn jacobian<'d>(
    robot: &Robot,
    data: &'d mut Data,
    q: &[f64],
) -> Result<&'d Matrix6xX<f64>, RoboticsError> {
    forward_kinematics(robot, data, q)?;
    jacobian_from_fk(robot, data);
    Ok(&data.jacobian)
}

/// The base-axes Jacobian from the frames of the last [`forward_kinematics`].
pub fn jacobian_from_fk(robot: &Robot, data: &mut Data) {
    let p_tool = tool_pose_from(robot, data).trans;
    data.jacobian.fill(0.0);
    // Walk from the flange joint to the root: only ancestors move the tool.
    let mut k = Some(robot.flange_joint);
    // At most one step per joint, so a malformed (cyclic) hand-built model cannot hang;
    // `get` keeps a workspace of another robot from indexing out of bounds.
    let mut steps = 0;
    while let Some(j) = k {
        steps += 1;
        let (Some(joint), Some(m)) = (robot.joints.get(j), data.o_m_i.get(j)) else {
            break;
        };
        if steps > robot.joints.len() || j >= data.jacobian.ncols() {
            break;
        }
        let z: Vec3 = m.rot.column(2).into_owned();
        let (lin, ang) = match joint.kind {
            JointKind::Revolute => (z.cross(&(p_tool - m.trans)), z),
            JointKind::Prismatic => (z, Vec3::zeros()),
        };
        let mut col = data.jacobian.column_mut(j);
        col[0] = lin.x;
        col[1] = lin.y;
        col[2] = lin.z;
        col[3] = ang.x;
        col[4] = ang.y;
        col[5] = ang.z;
        k = joint.parent;
    }
}

/// Geometric Jacobian at the tool origin in tool axes.
pub fn jacobian_tool(
    robot: &Robot,
    data: &mut Data,
    q: &[f64],
) -> Result<Matrix6xX<f64>, RoboticsError> {
    jacobian(robot, data, q)?;
    let rt = tool_pose_from(robot, data).rot.transpose();
    let mut out = data.jacobian.clone();
    for mut col in out.column_iter_mut() {
        let v = rt * Vec3::new(col[0], col[1], col[2]);
        let w = rt * Vec3::new(col[3], col[4], col[5]);
        col.copy_from_slice(&[v.x, v.y, v.z, w.x, w.y, w.z]);
    }
    Ok(out)
}

/// Yoshikawa's manipulability `sqrt(det(J Jᵀ))` of a Jacobian, computed as the product of
/// its singular values (stable for rank-deficient J).
pub fn manipulability(j: &Matrix6xX<f64>) -> f64 {
    let svd = SVD::new(j.clone(), false, false);
    let n = j.nrows().min(j.ncols());
    let mut sv: Vec<f64> = svd.singular_values.iter().copied().collect();
    sv.sort_by(|a, b| b.total_cmp(a));
    if j.ncols() < j.nrows() {
        // Fewer joints than task directions: J Jᵀ is singular by construction; use the
        // joint-space measure sqrt(det(Jᵀ J)) instead, as roboticstoolbox does.
        return sv.iter().take(n).product();
    }
    sv.iter().take(6).product()
}

/// Singular values of the Jacobian, largest first.
pub fn singular_values(j: &Matrix6xX<f64>) -> Vec<f64> {
    let svd = SVD::new(j.clone(), false, false);
    let mut sv: Vec<f64> = svd.singular_values.iter().copied().collect();
    sv.sort_by(|a, b| b.total_cmp(a));
    sv
}

/// A singularity report: the smallest singular value, the condition number and whether
/// the configuration counts as singular (`σ_min < tol`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Singularity {
    pub sigma_min: f64,
    pub condition: f64,
    pub singular: bool,
}

/// Check the Jacobian for a singularity with threshold `tol` on the smallest singular value.
pub fn singularity(j: &Matrix6xX<f64>, tol: f64) -> Singularity {
    let sv = singular_values(j);
    let max = sv.first().copied().unwrap_or(0.0);
    let rank_dirs = j.nrows().min(j.ncols());
    let min = sv.get(rank_dirs.saturating_sub(1)).copied().unwrap_or(0.0);
    Singularity {
        sigma_min: min,
        condition: if min > 0.0 { max / min } else { f64::INFINITY },
        singular: min < tol,
    }
}

/// The pose error `(p_target − p, log(R_target Rᵀ))` in world axes, the residual that
/// numerical IK drives to zero.
pub fn pose_error(current: &Se3, target: &Se3) -> [f64; 6] {
    let dp = target.trans - current.trans;
    let dr = crate::spatial::rotation_log(&(target.rot * current.rot.transpose()));
    [dp.x, dp.y, dp.z, dr.x, dr.y, dr.z]
}
