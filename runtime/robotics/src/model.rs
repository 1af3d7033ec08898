//! The robot model: a kinematic tree of revolute and prismatic joints (a serial chain is
//! the common case), each with its link's inertia, limits, motor and friction, plus base,
//! flange and tool frames.
//!
//! Invariants (kept by the constructors, relied on by every algorithm):
//! - joints are in topological order: `joints[i].parent` is `None` or `Some(j)` with
//!   `j < i`, so one forward sweep visits parents before children;
//! - every joint moves about or along the local z axis of its *joint frame*; the joint
//!   frame at `q = 0` sits at `placement` in the parent joint's frame (the robot base for a
//!   root joint). Denavit–Hartenberg offsets and URDF axes are folded into `placement` and
//!   `link_frame` when the model is built, so the hot loops never look at a convention;
//! - `inertia` is the link's rigid-body inertia expressed in its joint frame;
//! - `flange_joint < joints.len()` whenever there are joints.
//!
//! SI units and radians everywhere.

use crate::spatial::{Inertia, Mat3, Se3, Vec3};

/// Revolute (about z of the joint frame) or prismatic (along z).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    Revolute,
    Prismatic,
}

impl JointKind {
    pub fn as_str(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        }
    }
}

/// Limits of one joint. Position limits are always present (±∞ means none); the others
/// are optional.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    pub lower: f64,
    pub upper: f64,
    pub velocity: Option<f64>,
    pub acceleration: Option<f64>,
    pub torque: Option<f64>,
}

impl Default for JointLimits {
    fn default() -> Self {
        JointLimits {
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            velocity: None,
            acceleration: None,
            torque: None,
        }
    }
}

impl JointLimits {
    pub fn contains(&self, q: f64, tol: f64) -> bool {
        q >= self.lower - tol && q <= self.upper + tol
    }
}

/// A motor driving the joint through a gearbox: rotor inertia `inertia` (kg·m², motor
/// side) and gear ratio `gear` (motor turns per joint turn; its sign is the mounting
/// direction). The joint sees the armature `gear² · inertia`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motor {
    pub inertia: f64,
    pub gear: f64,
}

/// Joint friction. With a motor the coefficients are on the motor side and reflected
/// through the gear as roboticstoolbox does: `τ_f = |G| (B |G| q̇ + Tc)`, with
/// `Tc = coulomb[0]` for `q̇ > 0`, `coulomb[1]` for `q̇ < 0` and 0 at rest. Without a motor
/// `G = 1`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Friction {
    pub viscous: f64,
    pub coulomb: [f64; 2],
}

/// Mass properties of one body: mass, centre of mass and inertia tensor about the centre
/// of mass, in the link frame. This is the plain struct through which geometry (meshes,
/// CSG) hands a link's inertia to the robot model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassProperties {
    pub mass: f64,
    pub com: [f64; 3],
    pub inertia: [[f64; 3]; 3],
}

impl MassProperties {
    pub fn to_inertia(&self) -> Inertia {
        Inertia::from_com(
            self.mass,
            Vec3::from(self.com),
            Mat3::from_fn(|r, c| self.inertia[r][c]),
        )
    }
}

/// One joint and the link it moves.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    pub name: String,
    pub kind: JointKind,
    pub parent: Option<usize>,
    /// The joint frame at q = 0, in the parent joint's frame (or the base frame).
    pub placement: Se3,
    /// The link frame (DH frame, URDF link frame) in the joint frame.
    pub link_frame: Se3,
    /// The link's inertia in the joint frame.
    pub inertia: Inertia,
    pub limits: JointLimits,
    pub motor: Option<Motor>,
    pub friction: Friction,
}

impl Joint {
    /// The armature `G² Jm` seen by the joint (0 without a motor).
    pub fn armature(&self) -> f64 {
        self.motor.map_or(0.0, |m| m.gear * m.gear * m.inertia)
    }

    /// Friction torque (or force) at joint velocity `qd`.
    pub fn friction_torque(&self, qd: f64) -> f64 {
        let g = self.motor.map_or(1.0, |m| m.gear.abs());
        let tc = if qd > 0.0 {
            self.friction.coulomb[0]
        } else if qd < 0.0 {
            self.friction.coulomb[1]
        } else {
            0.0
        };
        g * (self.friction.viscous * g * qd + tc)
    }
}

/// A named frame fixed to a link (or to the base when `joint` is `None`).
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    pub name: String,
    pub joint: Option<usize>,
    pub placement: Se3,
}

/// Denavit–Hartenberg convention.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DhConvention {
    /// Standard (distal) DH: `T_i = Rz(θ) Tz(d) Tx(a) Rx(α)`.
    Standard,
    /// Modified (proximal, Craig) DH: `T_i = Rx(α_{i−1}) Tx(a_{i−1}) Rz(θ) Tz(d)`.
    Modified,
}

/// One row of a DH table. For a revolute joint θ = q + `offset` and `d` is constant; for a
/// prismatic joint d = q + `offset` and θ = `theta` is constant.
#[derive(Clone, Debug, PartialEq)]
pub struct DhLink {
    pub name: String,
    pub kind: JointKind,
    pub d: f64,
    pub a: f64,
    pub alpha: f64,
    pub offset: f64,
    pub theta: f64,
    pub limits: JointLimits,
    /// Mass properties in the DH link frame.
    pub mass: Option<MassProperties>,
    pub motor: Option<Motor>,
    pub friction: Friction,
}

impl DhLink {
    /// A kinematic-only revolute row.
    pub fn revolute(d: f64, a: f64, alpha: f64) -> DhLink {
        DhLink {
            name: String::new(),
            kind: JointKind::Revolute,
            d,
            a,
            alpha,
            offset: 0.0,
            theta: 0.0,
            limits: JointLimits::default(),
            mass: None,
            motor: None,
            friction: Friction::default(),
        }
    }
}

/// Parameters of the Ortho-Parallel-Wrist model (Brandstötter, Angerer, Hofbaur 2014)
/// used by the analytic inverse kinematics. `offsets` and `signs` map OPW angles to the
/// robot's joints: `q_robot = signs · q_opw + offsets`... see `ik::opw` for the exact
/// relation and the frame corrections.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OpwParameters {
    pub a1: f64,
    pub a2: f64,
    pub b: f64,
    pub c1: f64,
    pub c2: f64,
    pub c3: f64,
    pub c4: f64,
    pub offsets: [f64; 6],
    pub signs: [f64; 6],
}

/// A robot model. Build it with [`Robot::from_dh`], from a robot file
/// ([`crate::robot_file`]), from a URDF ([`crate::urdf`]) or from the library
/// ([`crate::library`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    pub name: String,
    pub joints: Vec<Joint>,
    /// The robot's base frame in the world.
    pub base: Se3,
    /// The joint whose link carries the flange.
    pub flange_joint: usize,
    /// The flange in that joint's frame.
    pub flange: Se3,
    /// The tool frame in the flange frame.
    pub tool: Se3,
    /// Gravity in world coordinates (m/s²).
    pub gravity: Vec3,
    /// Extra named frames (URDF links without joints of their own, user frames).
    pub frames: Vec<Frame>,
    /// Analytic-IK parameters when the arm is a 6R ortho-parallel spherical-wrist arm.
    pub opw: Option<OpwParameters>,
    /// Where the numbers come from.
    pub source: String,
}

/// Standard gravity along −z, as the golden data and both toolboxes use.
pub const GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

fn dh_fixed_standard(d: f64, a: f64, alpha: f64) -> Se3 {
    Se3::trans_z(d) * Se3::trans_x(a) * Se3::rot_x(alpha)
}

impl Robot {
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Build a serial chain from a DH table. `base` is the robot base in the world and
    /// `tool` the tool in the last link frame (the flange).
    pub fn from_dh(
        name: impl Into<String>,
        convention: DhConvention,
        links: &[DhLink],
        base: Se3,
        tool: Se3,
    ) -> Robot {
        let mut joints = Vec::with_capacity(links.len());
        // Transform from the previous joint frame to the previous DH link frame.
        let mut prev_link = Se3::identity();
        for (i, l) in links.iter().enumerate() {
            let (placement, link_frame) = match convention {
                DhConvention::Standard => {
                    let pre = match l.kind {
                        JointKind::Revolute => Se3::rot_z(l.offset),
                        JointKind::Prismatic => Se3::rot_z(l.theta) * Se3::trans_z(l.offset),
                    };
                    let lf = match l.kind {
                        JointKind::Revolute => dh_fixed_standard(l.d, l.a, l.alpha),
                        JointKind::Prismatic => dh_fixed_standard(0.0, l.a, l.alpha),
                    };
                    (prev_link * pre, lf)
                }
                DhConvention::Modified => {
                    let pre = Se3::rot_x(l.alpha) * Se3::trans_x(l.a);
                    let rest = match l.kind {
                        // Tz(d) commutes with Rz(q): it moves into the placement.
                        JointKind::Revolute => Se3::trans_z(l.d) * Se3::rot_z(l.offset),
                        JointKind::Prismatic => Se3::rot_z(l.theta) * Se3::trans_z(l.offset),
                    };
                    (prev_link * pre * rest, Se3::identity())
                }
            };
            let inertia = l
                .mass
                .map(|m| link_frame.act_inertia(&m.to_inertia()))
                .unwrap_or_default();
            joints.push(Joint {
                name: if l.name.is_empty() {
                    format!("j{}", i + 1)
                } else {
                    l.name.clone()
                },
                kind: l.kind,
                parent: i.checked_sub(1),
                placement,
                link_frame,
                inertia,
                limits: l.limits,
                motor: l.motor,
                friction: l.friction,
            });
            prev_link = link_frame;
        }
        Robot {
            name: name.into(),
            flange_joint: joints.len().saturating_sub(1),
            flange: prev_link,
            joints,
            base,
            tool,
            gravity: Vec3::from(GRAVITY),
            frames: Vec::new(),
            opw: None,
            source: String::new(),
        }
    }

    /// The same robot with motors and friction removed: the rigid-body model.
    pub fn without_drives(&self) -> Robot {
        let mut r = self.clone();
        for j in &mut r.joints {
            j.motor = None;
            j.friction = Friction::default();
        }
        r
    }

    /// Attach a payload (mass properties in the tool frame) to the flange link.
    pub fn with_payload(&self, payload: &MassProperties) -> Robot {
        let mut r = self.clone();
        let in_joint = (r.flange * r.tool).act_inertia(&payload.to_inertia());
        if let Some(j) = r.joints.get_mut(r.flange_joint) {
            j.inertia += in_joint;
        }
        r
    }

    /// Gravity in the robot base frame.
    pub fn gravity_in_base(&self) -> Vec3 {
        self.base.rot.transpose() * self.gravity
    }

    /// True when joint `j` moves the flange (it is the flange joint or an ancestor).
    pub fn supports_flange(&self, j: usize) -> bool {
        let mut k = Some(self.flange_joint);
        for _ in 0..=self.joints.len() {
            let Some(i) = k else {
                return false;
            };
            if i == j {
                return true;
            }
            k = self.joints.get(i).and_then(|jt| jt.parent);
        }
        false
    }

    /// Lower and upper position limits as two vectors.
    pub fn position_limits(&self) -> (Vec<f64>, Vec<f64>) {
        (
            self.joints.iter().map(|j| j.limits.lower).collect(),
            self.joints.iter().map(|j| j.limits.upper).collect(),
        )
    }

    /// True when every joint of `q` is inside its limits (with tolerance `tol`).
    pub fn within_limits(&self, q: &[f64], tol: f64) -> bool {
        q.len() == self.dof()
            && self
                .joints
                .iter()
                .zip(q)
                .all(|(j, &v)| j.limits.contains(v, tol))
    }

    /// Total mass of the links.
    pub fn total_mass(&self) -> f64 {
        self.joints.iter().map(|j| j.inertia.mass).sum()
    }

    /// True when the model carries any inertia (dynamics make sense).
    pub fn has_dynamics(&self) -> bool {
        self.total_mass() > 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn friction_follows_the_toolbox_convention() {
        let j = Joint {
            name: "j".into(),
            kind: JointKind::Revolute,
            parent: None,
            placement: Se3::identity(),
            link_frame: Se3::identity(),
            inertia: Inertia::zero(),
            limits: JointLimits::default(),
            motor: Some(Motor {
                inertia: 2e-4,
                gear: -62.6111,
            }),
            friction: Friction {
                viscous: 1.48e-3,
                coulomb: [0.395, -0.435],
            },
        };
        let g = 62.6111;
        assert!((j.friction_torque(0.5) - g * (1.48e-3 * g * 0.5 + 0.395)).abs() < 1e-12);
        assert!((j.friction_torque(-0.5) - g * (-1.48e-3 * g * 0.5 - 0.435)).abs() < 1e-12);
        assert_eq!(j.friction_torque(0.0), 0.0);
        assert!((j.armature() - g * g * 2e-4).abs() < 1e-12);
    }

    #[test]
    fn payload_adds_mass_at_the_tool() {
        let r = Robot::from_dh(
            "one",
            DhConvention::Standard,
            &[DhLink::revolute(0.0, 1.0, 0.0)],
            Se3::identity(),
            Se3::identity(),
        );
        let p = r.with_payload(&MassProperties {
            mass: 2.0,
            com: [0.0; 3],
            inertia: [[0.0; 3]; 3],
        });
        assert_eq!(p.total_mass(), 2.0);
        // the payload sits at the flange, 1 m along x of the joint frame
        assert!((p.joints[0].inertia.com() - Vec3::new(1.0, 0.0, 0.0)).norm() < 1e-15);
    }
}
