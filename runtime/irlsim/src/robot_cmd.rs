//! `irlsim robot ROBOT info|fk|jacobian|ik|rnea|mass-matrix|fd`: kinematics and dynamics of
//! a library robot or a robot file (TOML, or URDF by extension), for people and scripts.
//!
//! Vectors are comma-separated numbers in SI units and radians (`--q -0.5,1.2,…` works);
//! `--pose` is `x,y,z,qw,qx,qy,qz`. `--json` prints one object with the keys `T`, `J`,
//! `solutions`, `tau`, `M`, `qdd` (whichever the command computes). Errors are diagnostics
//! (codes E3120–E3125, plus the robot-file codes) on stderr; the exit code is 1 for them.
//! An argument with an error is registered in the source map as a pseudo-file named after
//! its flag, so the label points at the offending number.

use irl_diagnostics::{Code, Diagnostic, SourceMap, Span, render};
use irl_robotics::dynamics::{crba, forward_dynamics, inverse_dynamics};
use irl_robotics::kinematics::{jacobian, manipulability, singularity, tool_pose};
use irl_robotics::urdf::{UrdfOptions, load_urdf};
use irl_robotics::{Data, Robot, Se3, ik, library, robot_file};
use serde_json::{Value, json};
use std::process::ExitCode;

/// Neither a library robot nor an existing file.
pub const E3120: Code = Code("E3120");
/// The robot file exists but cannot be read.
pub const E3121: Code = Code("E3121");
/// A vector argument is not a comma-separated list of finite numbers.
pub const E3122: Code = Code("E3122");
/// A vector argument has the wrong number of values.
pub const E3123: Code = Code("E3123");
/// A pose argument is missing or is not a valid position + unit quaternion.
pub const E3124: Code = Code("E3124");
/// The command needs data the robot does not have (dynamics of a kinematics-only robot).
pub const E3125: Code = Code("E3125");

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum RobotCommand {
    /// Joints, limits, mass and the solvers available.
    Info,
    /// Tool pose (4×4).
    Fk,
    /// Geometric Jacobian (6×n, rows vx vy vz wx wy wz, base axes, at the tool origin).
    Jacobian,
    /// Every distinct inverse-kinematics solution inside the limits, nearest to --q first.
    Ik,
    /// Inverse dynamics (RNEA with armature and friction).
    Rnea,
    /// Joint-space mass matrix (CRBA).
    MassMatrix,
    /// Forward dynamics (ABA, friction included).
    Fd,
}

#[derive(clap::Args, Debug)]
pub struct RobotArgs {
    /// A library robot (puma560, panda, stanford, kr5, pa10, irb120, rv6s, ur5) or a robot
    /// file (.toml, or .urdf).
    pub robot: String,
    /// What to compute.
    #[arg(value_enum)]
    pub command: RobotCommand,
    /// Joint positions (rad, m), comma separated; default zero.
    #[arg(long, allow_hyphen_values = true)]
    pub q: Option<String>,
    /// Joint velocities; default zero.
    #[arg(long, allow_hyphen_values = true)]
    pub qd: Option<String>,
    /// Joint accelerations; default zero.
    #[arg(long, allow_hyphen_values = true)]
    pub qdd: Option<String>,
    /// Joint torques/forces; default zero.
    #[arg(long, allow_hyphen_values = true)]
    pub tau: Option<String>,
    /// Tool pose for ik: x,y,z,qw,qx,qy,qz (m, unit quaternion w first).
    #[arg(long, allow_hyphen_values = true)]
    pub pose: Option<String>,
    /// For URDF files: the link that carries the tool (default tool0, else the last link).
    #[arg(long)]
    pub tool_link: Option<String>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Everything a run reports: the value and diagnostics rendered against one map.
struct Run {
    map: SourceMap,
    diags: Vec<Diagnostic>,
}

impl Run {
    fn fail(&mut self, d: Diagnostic) -> Option<()> {
        self.diags.push(d);
        None
    }
}

/// Entry point of `irlsim robot`.
pub fn run(args: RobotArgs) -> ExitCode {
    let mut r = Run {
        map: SourceMap::new(),
        diags: Vec::new(),
    };
    match execute(&args, &mut r) {
        Some(v) => {
            if args.json {
                crate::out::stdout(&format!("{v}\n"));
            } else {
                crate::out::stdout(&text_output(&v));
            }
            ExitCode::SUCCESS
        }
        None => {
            if args.json {
                crate::out::stderr(&render::json_lines(&r.map, &r.diags));
            } else {
                crate::out::stderr(&render::human(&r.map, &r.diags, false));
            }
            ExitCode::from(1)
        }
    }
}

/// Resolve ROBOT: a library name first, then a file path.
fn resolve(spec: &str, tool_link: Option<&str>, r: &mut Run) -> Option<Robot> {
    if let Some(robot) = library::robot(spec) {
        return Some(robot);
    }
    let path = std::path::Path::new(spec);
    if !path.exists() {
        let arg = r.map.add("<ROBOT>", spec.to_string());
        r.fail(
            Diagnostic::error(
                E3120,
                format!("unknown robot `{spec}`: not a library robot and no such file"),
            )
            .with_primary(Span::new(arg, 0, spec.len()), "this robot")
            .with_help(format!("library robots: {}", library::NAMES.join(", "))),
        )?;
    }
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) => {
            let arg = r.map.add("<ROBOT>", spec.to_string());
            r.fail(
                Diagnostic::error(E3121, format!("cannot read robot file `{spec}`: {e}"))
                    .with_primary(Span::new(arg, 0, spec.len()), "this file"),
            )?;
            return None;
        }
    };
    let file = r.map.add(spec, text);
    let is_urdf = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("urdf"));
    let loaded = if is_urdf {
        load_urdf(
            &r.map,
            file,
            &UrdfOptions {
                tool_link: tool_link.map(str::to_string),
            },
        )
    } else {
        robot_file::load_robot_toml(&r.map, file)
    };
    match loaded {
        Ok(robot) => Some(robot),
        Err(d) => {
            r.diags.extend(d);
            None
        }
    }
}

/// Parse a comma-separated vector; `None` after reporting E3122/E3123.
fn vector(flag: &str, text: Option<&str>, len: usize, r: &mut Run) -> Option<Vec<f64>> {
    let Some(text) = text else {
        return Some(vec![0.0; len]);
    };
    let file = r.map.add(format!("<{flag}>"), text.to_string());
    let mut out = Vec::new();
    let mut offset = 0;
    for part in text.split(',') {
        let trimmed = part.trim();
        let lead = part.len() - part.trim_start().len();
        match trimmed.parse::<f64>() {
            Ok(v) if v.is_finite() => out.push(v),
            _ => {
                let s = Span::new(file, offset + lead, offset + lead + trimmed.len());
                return r
                    .fail(
                        Diagnostic::error(E3122, format!("{flag}: `{trimmed}` is not a finite number"))
                            .with_primary(s, "not a number")
                            .with_help("write numbers separated by commas, e.g. 0,-0.5,1.2 (SI units, radians)"),
                    )
                    .map(|_| Vec::new());
            }
        }
        offset += part.len() + 1;
    }
    if out.len() != len {
        let s = Span::new(file, 0, text.len());
        return r
            .fail(
                Diagnostic::error(
                    E3123,
                    format!("{flag} has {} values; this robot needs {len}", out.len()),
                )
                .with_primary(s, format!("{} values", out.len()))
                .with_help(format!("give one value per joint ({len})")),
            )
            .map(|_| Vec::new());
    }
    Some(out)
}

fn pose_arg(text: Option<&str>, r: &mut Run) -> Option<Se3> {
    let Some(t) = text else {
        let f = r.map.add("<--pose>", String::new());
        r.fail(
            Diagnostic::error(E3124, "ik needs --pose x,y,z,qw,qx,qy,qz")
                .with_primary(Span::point(f, 0), "missing")
                .with_help("for example --pose 0.45,-0.15,1.10,0,0.7071,0,0.7071"),
        )?;
        return None;
    };
    let v = vector("--pose", Some(t), 7, r)?;
    match Se3::from_position_quaternion([v[0], v[1], v[2]], [v[3], v[4], v[5], v[6]]) {
        Some(p) => Some(p),
        None => {
            let f = r.map.add("<--pose>", t.to_string());
            r.fail(
                Diagnostic::error(E3124, "the quaternion of --pose is zero")
                    .with_primary(Span::new(f, 0, t.len()), "this pose")
                    .with_help("give a unit quaternion w,x,y,z after the position"),
            )?;
            None
        }
    }
}

fn needs_dynamics(robot: &Robot, what: &str, r: &mut Run) -> Option<()> {
    if robot.has_dynamics() {
        return Some(());
    }
    let f = r.map.add("<ROBOT>", robot.name.clone());
    r.fail(
        Diagnostic::error(E3125, format!("{what} needs dynamic parameters; robot `{}` has kinematics only", robot.name))
            .with_primary(Span::new(f, 0, robot.name.len()), "this robot")
            .with_help("use a robot with masses and inertias (puma560, panda, stanford, ur5) or add them to the robot file"),
    )
}

fn rows(m: impl Fn(usize, usize) -> f64, nr: usize, nc: usize) -> Value {
    Value::Array(
        (0..nr)
            .map(|r| Value::Array((0..nc).map(|c| json!(m(r, c))).collect()))
            .collect(),
    )
}

fn numerics_error(e: irl_robotics::RoboticsError, r: &mut Run) -> Option<Value> {
    let f = r.map.add("<ROBOT>", String::new());
    r.fail(Diagnostic::error(E3125, e.to_string()).with_primary(Span::point(f, 0), "here"))?;
    None
}

fn execute(args: &RobotArgs, r: &mut Run) -> Option<Value> {
    let robot = resolve(&args.robot, args.tool_link.as_deref(), r)?;
    let n = robot.dof();
    let mut data = Data::new(&robot);
    let q = vector("--q", args.q.as_deref(), n, r)?;
    let out = match args.command {
        RobotCommand::Info => info(&robot),
        RobotCommand::Fk => match tool_pose(&robot, &mut data, &q) {
            Ok(t) => json!({ "T": t.to_rows() }),
            Err(e) => return numerics_error(e, r),
        },
        RobotCommand::Jacobian => match jacobian(&robot, &mut data, &q) {
            Ok(j) => {
                let j = j.clone();
                let s = singularity(&j, 1e-6);
                json!({
                    "J": rows(|a, b| j[(a, b)], 6, n),
                    "manipulability": manipulability(&j),
                    "sigma_min": s.sigma_min,
                    "singular": s.singular,
                })
            }
            Err(e) => return numerics_error(e, r),
        },
        RobotCommand::Ik => {
            let target = pose_arg(args.pose.as_deref(), r)?;
            match ik::solve_all(&robot, &target, &q, 16) {
                Ok(s) => {
                    json!({ "solutions": s, "solver": if ik::opw::OpwSolver::new(&robot).is_ok() { "opw" } else { "levenberg-marquardt" } })
                }
                Err(e) => return numerics_error(e, r),
            }
        }
        RobotCommand::Rnea => {
            needs_dynamics(&robot, "rnea", r)?;
            let qd = vector("--qd", args.qd.as_deref(), n, r)?;
            let qdd = vector("--qdd", args.qdd.as_deref(), n, r)?;
            match inverse_dynamics(&robot, &mut data, &q, &qd, &qdd, None) {
                Ok(t) => json!({ "tau": t }),
                Err(e) => return numerics_error(e, r),
            }
        }
        RobotCommand::MassMatrix => {
            needs_dynamics(&robot, "mass-matrix", r)?;
            match crba(&robot, &mut data, &q) {
                Ok(m) => json!({ "M": rows(|a, b| m[(a, b)], n, n) }),
                Err(e) => return numerics_error(e, r),
            }
        }
        RobotCommand::Fd => {
            needs_dynamics(&robot, "fd", r)?;
            let qd = vector("--qd", args.qd.as_deref(), n, r)?;
            let tau = vector("--tau", args.tau.as_deref(), n, r)?;
            match forward_dynamics(&robot, &mut data, &q, &qd, &tau) {
                Ok(a) => json!({ "qdd": a }),
                Err(e) => return numerics_error(e, r),
            }
        }
    };
    Some(out)
}

fn info(robot: &Robot) -> Value {
    let joints: Vec<Value> = robot
        .joints
        .iter()
        .map(|j| {
            json!({
                "name": j.name,
                "type": j.kind.as_str(),
                "lower": finite_or_null(j.limits.lower),
                "upper": finite_or_null(j.limits.upper),
                "mass": j.inertia.mass,
                "motor": j.motor.is_some(),
            })
        })
        .collect();
    json!({
        "name": robot.name,
        "dof": robot.dof(),
        "joints": joints,
        "total_mass": robot.total_mass(),
        "dynamics": robot.has_dynamics(),
        "analytic_ik": ik::opw::OpwSolver::new(robot).is_ok(),
        "source": robot.source,
    })
}

fn finite_or_null(x: f64) -> Value {
    if x.is_finite() { json!(x) } else { Value::Null }
}

fn fmt_num(v: &Value) -> String {
    match v.as_f64() {
        Some(x) => format!("{x:>12.6}"),
        None => v.to_string(),
    }
}

/// Plain-text rendering of the result object: matrices as aligned rows, vectors on one
/// line, everything else as `key: value`.
fn text_output(v: &Value) -> String {
    let mut s = String::new();
    let Some(obj) = v.as_object() else {
        return format!("{v}\n");
    };
    for (k, val) in obj {
        match val {
            Value::Array(items) if items.iter().all(|i| i.is_array()) && k != "joints" => {
                s.push_str(&format!("{k} =\n"));
                for row in items {
                    let cells: Vec<String> = row
                        .as_array()
                        .map(|r| r.iter().map(fmt_num).collect())
                        .unwrap_or_default();
                    s.push_str(&format!("  {}\n", cells.join(" ")));
                }
            }
            Value::Array(items) if k == "joints" => {
                s.push_str("joints:\n");
                for j in items {
                    s.push_str(&format!(
                        "  {:<22} {:<9} [{}, {}] mass {}\n",
                        j["name"].as_str().unwrap_or(""),
                        j["type"].as_str().unwrap_or(""),
                        j["lower"],
                        j["upper"],
                        j["mass"]
                    ));
                }
            }
            Value::Array(items) => {
                let cells: Vec<String> = items.iter().map(fmt_num).collect();
                s.push_str(&format!("{k} = {}\n", cells.join(" ")));
            }
            Value::String(t) => s.push_str(&format!("{k}: {t}\n")),
            other => s.push_str(&format!("{k}: {other}\n")),
        }
    }
    s
}
