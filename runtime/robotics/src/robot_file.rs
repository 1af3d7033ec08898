//! Robot files (TOML): a DH table with limits, inertias, motors and friction, plus base,
//! tool and optional OPW parameters. The format is documented in
//! `docs/simulator-robots.md`.
//!
//! Loading never panics and never stops at the first problem: [`load_robot_toml`] returns
//! the robot when the file is valid and every diagnostic it found otherwise. Every
//! diagnostic points at the offending TOML span (the file is registered in the caller's
//! [`SourceMap`]). Codes: E3101–E3107 (see `docs/errors/`).

use crate::model::{
    DhConvention, DhLink, Friction, JointKind, JointLimits, MassProperties, Motor, OpwParameters,
    Robot,
};
use crate::spatial::{Se3, Vec3};
use irl_diagnostics::{Code, Diagnostic, FileId, SourceMap, Span};
use serde::Deserialize;
use toml::Spanned;

/// The file does not parse as a robot file (TOML syntax, unknown key, wrong type).
pub const E3101: Code = Code("E3101");
/// The robot has no joints.
pub const E3102: Code = Code("E3102");
/// Invalid joint limits.
pub const E3103: Code = Code("E3103");
/// Physically impossible inertial parameters.
pub const E3104: Code = Code("E3104");
/// A number that must be finite is NaN or infinite.
pub const E3105: Code = Code("E3105");
/// Invalid motor or friction parameters.
pub const E3106: Code = Code("E3106");
/// OPW parameters that do not describe the DH chain.
pub const E3107: Code = Code("E3107");

/// Every code this module defines.
pub const CODES: &[Code] = &[E3101, E3102, E3103, E3104, E3105, E3106, E3107];

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct RobotFile {
    robot: Spanned<Header>,
    base: Option<Spanned<FrameToml>>,
    tool: Option<Spanned<FrameToml>>,
    opw: Option<Spanned<OpwToml>>,
    #[serde(default)]
    joint: Vec<Spanned<JointToml>>,
    /// Free-form notes on sources, kept out of the numbers.
    #[serde(default)]
    sources: Option<toml::Table>,
}

#[derive(Deserialize, Debug, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
enum ConventionToml {
    Standard,
    Modified,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct Header {
    name: String,
    convention: ConventionToml,
    #[serde(default)]
    source: String,
    gravity: Option<Spanned<[f64; 3]>>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct FrameToml {
    #[serde(default)]
    xyz: [f64; 3],
    #[serde(default)]
    rpy: [f64; 3],
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct OpwToml {
    a1: f64,
    a2: f64,
    b: f64,
    c1: f64,
    c2: f64,
    c3: f64,
    c4: f64,
    #[serde(default)]
    offsets: [f64; 6],
    #[serde(default = "ones")]
    signs: [f64; 6],
}

fn ones() -> [f64; 6] {
    [1.0; 6]
}

#[derive(Deserialize, Debug, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
enum KindToml {
    Revolute,
    Prismatic,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct JointToml {
    #[serde(default)]
    name: String,
    #[serde(rename = "type", default = "revolute")]
    kind: KindToml,
    d: Option<Spanned<f64>>,
    a: Option<Spanned<f64>>,
    alpha: Option<Spanned<f64>>,
    offset: Option<Spanned<f64>>,
    theta: Option<Spanned<f64>>,
    limits: Option<Spanned<LimitsToml>>,
    mass: Option<Spanned<f64>>,
    com: Option<Spanned<[f64; 3]>>,
    /// `[Ixx, Iyy, Izz, Ixy, Iyz, Ixz]` about the centre of mass, link frame.
    inertia: Option<Spanned<[f64; 6]>>,
    motor: Option<Spanned<MotorToml>>,
    friction: Option<Spanned<FrictionToml>>,
}

fn revolute() -> KindToml {
    KindToml::Revolute
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct LimitsToml {
    lower: Option<f64>,
    upper: Option<f64>,
    velocity: Option<f64>,
    acceleration: Option<f64>,
    torque: Option<f64>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct MotorToml {
    inertia: f64,
    gear: f64,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct FrictionToml {
    #[serde(default)]
    viscous: f64,
    #[serde(default)]
    coulomb: [f64; 2],
}

/// Collects diagnostics against one file.
struct Checker {
    file: FileId,
    diags: Vec<Diagnostic>,
}

impl Checker {
    fn span(&self, r: std::ops::Range<usize>) -> Span {
        Span::new(self.file, r.start, r.end)
    }

    fn finite(&mut self, what: &str, values: &[f64], span: std::ops::Range<usize>) -> bool {
        if values.iter().all(|v| v.is_finite()) {
            return true;
        }
        let s = self.span(span);
        self.diags.push(
            Diagnostic::error(E3105, format!("{what} must be a finite number"))
                .with_primary(s, "NaN or infinity here")
                .with_help("write the value as a plain number (SI units, radians)"),
        );
        false
    }
}

/// Parse and check a robot file registered in `map` as `file`.
pub fn load_robot_toml(map: &SourceMap, file: FileId) -> Result<Robot, Vec<Diagnostic>> {
    let text = match map.get(file) {
        Some(f) => f.text(),
        None => {
            return Err(vec![Diagnostic::error(
                E3101,
                "robot file is not in the source map",
            )]);
        }
    };
    let parsed: RobotFile = match toml::from_str(text) {
        Ok(p) => p,
        Err(e) => {
            let span = e.span().unwrap_or(0..0);
            let msg = e.message().trim().to_string();
            let mut d = Diagnostic::error(E3101, format!("invalid robot file: {msg}"))
                .with_primary(Span::new(file, span.start, span.end), "here");
            if msg.contains("unknown field") {
                d = d.with_help("see docs/simulator-robots.md for the keys of a robot file");
            }
            return Err(vec![d]);
        }
    };
    let mut ck = Checker {
        file,
        diags: Vec::new(),
    };
    let robot = build(&mut ck, parsed);
    if ck.diags.is_empty() {
        Ok(robot)
    } else {
        Err(ck.diags)
    }
}

/// Parse a robot file from text (registers it in a fresh source map). Convenient for
/// tests and the library; diagnostics refer to the returned map.
pub fn load_robot_str(name: &str, text: &str) -> (SourceMap, Result<Robot, Vec<Diagnostic>>) {
    let mut map = SourceMap::new();
    let id = map.add(name, text);
    let r = load_robot_toml(&map, id);
    (map, r)
}

fn frame(ck: &mut Checker, f: &Option<Spanned<FrameToml>>, what: &str) -> Se3 {
    match f {
        Some(s) => {
            let v = s.get_ref();
            let all: Vec<f64> = v.xyz.iter().chain(&v.rpy).copied().collect();
            if ck.finite(what, &all, s.span()) {
                Se3::from_xyz_rpy(v.xyz, v.rpy)
            } else {
                Se3::identity()
            }
        }
        None => Se3::identity(),
    }
}

fn build(ck: &mut Checker, p: RobotFile) -> Robot {
    let header_span = p.robot.span();
    let header = p.robot.into_inner();
    let convention = match header.convention {
        ConventionToml::Standard => DhConvention::Standard,
        ConventionToml::Modified => DhConvention::Modified,
    };
    let base = frame(ck, &p.base, "base frame");
    let tool = frame(ck, &p.tool, "tool frame");
    if p.joint.is_empty() {
        let s = ck.span(header_span);
        ck.diags.push(
            Diagnostic::error(E3102, format!("robot `{}` has no joints", header.name))
                .with_primary(s, "this robot")
                .with_help("add one `[[joint]]` table per axis, base to tool"),
        );
    }
    let mut links = Vec::with_capacity(p.joint.len());
    for (i, js) in p.joint.iter().enumerate() {
        links.push(joint(ck, i, js));
    }
    let mut robot = Robot::from_dh(header.name.clone(), convention, &links, base, tool);
    robot.source = header.source;
    if let Some(g) = &header.gravity
        && ck.finite("gravity", g.get_ref(), g.span())
    {
        robot.gravity = Vec3::from(*g.get_ref());
    }
    if let Some(o) = &p.opw {
        let v = o.get_ref();
        let mut nums = vec![v.a1, v.a2, v.b, v.c1, v.c2, v.c3, v.c4];
        nums.extend(v.offsets);
        nums.extend(v.signs);
        if ck.finite("OPW parameter", &nums, o.span()) {
            let params = OpwParameters {
                a1: v.a1,
                a2: v.a2,
                b: v.b,
                c1: v.c1,
                c2: v.c2,
                c3: v.c3,
                c4: v.c4,
                offsets: v.offsets,
                signs: v.signs,
            };
            let s = ck.span(o.span());
            if v.signs.iter().any(|&x| x != 1.0 && x != -1.0) {
                ck.diags.push(
                    Diagnostic::error(E3107, "OPW `signs` must each be 1 or -1")
                        .with_primary(s, "in this table"),
                );
            } else if ck.diags.is_empty() {
                robot.opw = Some(params);
                if let Err(why) = crate::ik::opw::OpwSolver::new(&robot) {
                    robot.opw = None;
                    ck.diags.push(
                        Diagnostic::error(E3107, "the OPW parameters do not describe this robot's DH chain")
                            .with_primary(s, "these parameters")
                            .with_note(why.to_string())
                            .with_help("check a1, a2, b, c1..c4, the offsets and the signs against the DH table, or remove [opw]"),
                    );
                }
            }
        }
    }
    let _ = p.sources;
    robot
}

fn joint(ck: &mut Checker, i: usize, js: &Spanned<JointToml>) -> DhLink {
    let j = js.get_ref();
    let label = if j.name.is_empty() {
        format!("joint {}", i + 1)
    } else {
        format!("joint `{}`", j.name)
    };
    for (what, v) in [
        ("d", &j.d),
        ("a", &j.a),
        ("alpha", &j.alpha),
        ("offset", &j.offset),
        ("theta", &j.theta),
    ] {
        if let Some(v) = v {
            ck.finite(&format!("{label}: {what}"), &[*v.get_ref()], v.span());
        }
    }
    let mut limits = JointLimits::default();
    if let Some(ls) = &j.limits {
        let l = ls.get_ref();
        let lower = l.lower.unwrap_or(f64::NEG_INFINITY);
        let upper = l.upper.unwrap_or(f64::INFINITY);
        let s = ck.span(ls.span());
        if lower.is_nan() || upper.is_nan() {
            ck.finite(&format!("{label}: position limit"), &[f64::NAN], ls.span());
        } else if lower > upper {
            ck.diags.push(
                Diagnostic::error(
                    E3103,
                    format!("{label}: lower limit {lower} is above upper limit {upper}"),
                )
                .with_primary(s, "these limits")
                .with_help("swap `lower` and `upper`"),
            );
        }
        for (what, v) in [
            ("velocity", l.velocity),
            ("acceleration", l.acceleration),
            ("torque", l.torque),
        ] {
            if let Some(x) = v
                && !(x > 0.0 && x.is_finite())
            {
                ck.diags.push(
                    Diagnostic::error(
                        E3103,
                        format!("{label}: {what} limit must be a positive finite number, got {x}"),
                    )
                    .with_primary(s, "these limits")
                    .with_help(format!(
                        "give the maximum joint {what} as a positive number, or leave it out"
                    )),
                );
            }
        }
        limits = JointLimits {
            lower,
            upper,
            velocity: l.velocity,
            acceleration: l.acceleration,
            torque: l.torque,
        };
    }
    let mass = inertial(ck, &label, j, js.span());
    let motor = j.motor.as_ref().and_then(|ms| {
        let m = ms.get_ref();
        if !ck.finite(&format!("{label}: motor"), &[m.inertia, m.gear], ms.span()) {
            return None;
        }
        let s = ck.span(ms.span());
        if m.gear == 0.0 || m.inertia < 0.0 {
            ck.diags.push(
                Diagnostic::error(E3106, format!("{label}: motor needs a non-zero gear ratio and a non-negative rotor inertia"))
                    .with_primary(s, "this motor")
                    .with_help("gear = motor turns per joint turn (sign gives the direction); inertia in kg·m² on the motor side"),
            );
            return None;
        }
        Some(Motor {
            inertia: m.inertia,
            gear: m.gear,
        })
    });
    let friction = match &j.friction {
        Some(fs) => {
            let f = fs.get_ref();
            let s = ck.span(fs.span());
            if ck.finite(
                &format!("{label}: friction"),
                &[f.viscous, f.coulomb[0], f.coulomb[1]],
                fs.span(),
            ) && (f.viscous < 0.0 || f.coulomb[0] < 0.0 || f.coulomb[1] > 0.0)
            {
                ck.diags.push(
                    Diagnostic::error(E3106, format!("{label}: friction must oppose motion"))
                        .with_primary(s, "this friction")
                        .with_help("viscous >= 0, coulomb = [for q̇ > 0 (>= 0), for q̇ < 0 (<= 0)]"),
                );
            }
            Friction {
                viscous: f.viscous,
                coulomb: f.coulomb,
            }
        }
        None => Friction::default(),
    };
    DhLink {
        name: j.name.clone(),
        kind: match j.kind {
            KindToml::Revolute => JointKind::Revolute,
            KindToml::Prismatic => JointKind::Prismatic,
        },
        d: num(&j.d),
        a: num(&j.a),
        alpha: num(&j.alpha),
        offset: num(&j.offset),
        theta: num(&j.theta),
        limits,
        mass,
        motor,
        friction,
    }
}

fn num(v: &Option<Spanned<f64>>) -> f64 {
    v.as_ref().map_or(0.0, |x| *x.get_ref())
}

fn inertial(
    ck: &mut Checker,
    label: &str,
    j: &JointToml,
    joint_span: std::ops::Range<usize>,
) -> Option<MassProperties> {
    if j.mass.is_none() && j.com.is_none() && j.inertia.is_none() {
        return None;
    }
    let mass = j.mass.as_ref().map_or(0.0, |m| *m.get_ref());
    let com = j.com.as_ref().map_or([0.0; 3], |c| *c.get_ref());
    let ii = j.inertia.as_ref().map_or([0.0; 6], |c| *c.get_ref());
    let mut ok = true;
    if let Some(m) = &j.mass {
        ok &= ck.finite(&format!("{label}: mass"), &[*m.get_ref()], m.span());
    }
    if let Some(c) = &j.com {
        ok &= ck.finite(&format!("{label}: com"), c.get_ref(), c.span());
    }
    if let Some(c) = &j.inertia {
        ok &= ck.finite(&format!("{label}: inertia"), c.get_ref(), c.span());
    }
    if !ok {
        return None;
    }
    if mass < 0.0 {
        let span = j.mass.as_ref().map_or(joint_span.clone(), |m| m.span());
        let s = ck.span(span);
        ck.diags.push(
            Diagnostic::error(E3104, format!("{label}: mass {mass} kg is negative"))
                .with_primary(s, "negative mass")
                .with_help("a link's mass is zero or positive (kg)"),
        );
    }
    let [ixx, iyy, izz, ixy, iyz, ixz] = ii;
    let tensor = [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]];
    let m3 = nalgebra::Matrix3::from_fn(|r, c| tensor[r][c]);
    let eig = m3.symmetric_eigenvalues();
    let scale = ixx.abs() + iyy.abs() + izz.abs();
    if eig.iter().any(|&e| e < -1e-12 * scale.max(1e-30)) {
        let span = j.inertia.as_ref().map_or(joint_span, |m| m.span());
        let s = ck.span(span);
        ck.diags.push(
            Diagnostic::error(E3104, format!("{label}: inertia tensor is not positive semi-definite"))
                .with_primary(s, "this tensor")
                .with_note(format!("principal moments: {:.6e}, {:.6e}, {:.6e} kg·m²", eig[0], eig[1], eig[2]))
                .with_help("give [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] about the centre of mass with Ixy = -∫xy dm (the tensor, not the products)"),
        );
    }
    Some(MassProperties {
        mass,
        com,
        inertia: tensor,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"
[robot]
name = "two"
convention = "standard"

[[joint]]
a = 1.0
limits = { lower = -1.0, upper = 1.0 }

[[joint]]
a = 0.5
mass = 1.0
com = [-0.25, 0.0, 0.0]
inertia = [0.0, 0.02, 0.02, 0.0, 0.0, 0.0]
"#;

    #[test]
    fn minimal_file_loads() {
        let (_, r) = load_robot_str("two.toml", MINIMAL);
        let r = r.unwrap_or_else(|d| panic!("{d:?}"));
        assert_eq!(r.dof(), 2);
        assert_eq!(r.joints[0].limits.upper, 1.0);
        assert_eq!(r.total_mass(), 1.0);
    }

    #[test]
    fn several_errors_are_reported_together() {
        let text = MINIMAL
            .replace("lower = -1.0, upper = 1.0", "lower = 1.0, upper = -1.0")
            .replace("mass = 1.0", "mass = -1.0");
        let (_, r) = load_robot_str("two.toml", &text);
        let codes: Vec<_> = r.err().unwrap_or_default().iter().map(|d| d.code).collect();
        assert_eq!(codes, vec![E3103, E3104]);
    }

    #[test]
    fn syntax_error_points_into_the_file() {
        let (map, r) = load_robot_str(
            "bad.toml",
            "[robot]\nname = \"x\"\nconvention = \"sideways\"\n",
        );
        let d = r.err().unwrap_or_default();
        assert_eq!(d.len(), 1);
        assert_eq!(d[0].code, E3101);
        let span = d[0].primary_span().map(|s| map.snippet(s).to_string());
        assert_eq!(span.as_deref(), Some("\"sideways\""));
    }
}
