//! The system specification: which robot a program drives, its axes and joint limits, the
//! start values of the `R_` system variables and the I/O map from IRL ports to controller
//! signals.
//!
//! - [`file`] holds the strict serde types of the TOML file (unknown keys are errors,
//!   values keep their spans);
//! - [`resolve`] checks them and produces a [`SystemSpec`] plus diagnostics E3001–E3099;
//! - [`SystemSpec::builtin_default`] is what applies when a program has no specification.
//!
//! Invariants of a [`SystemSpec`], whatever the input: `main_axes` is in
//! [`MAIN_AXES_RANGE`], `add_axes` in [`ADD_AXES_RANGE`]; `limits`, when present, has
//! exactly `main_axes + add_axes` entries (main axes first) with `lower <= upper`; every
//! number is finite and in its documented range; `inputs` and `outputs` are sorted by port
//! with unique ports and unique signal names. A value that failed its check is replaced by
//! its built-in default, so a spec with errors still yields a usable `SystemSpec` (the
//! diagnostics say what was wrong).

pub mod codes;
mod file;
mod resolve;

use crate::sema::SemaConfig;
use irl_diagnostics::{Diagnostic, FileId};
use std::ops::RangeInclusive;

pub use resolve::load;

/// Supported number of main axes (fields `A1 … An` of `MAIN_JOINT`).
pub const MAIN_AXES_RANGE: RangeInclusive<usize> = 1..=12;
/// Supported number of additional axes (fields `AA1 … AAm` of `ADD_JOINT`).
pub const ADD_AXES_RANGE: RangeInclusive<usize> = 0..=6;
/// Highest port number of an I/O map (KRC4 has `$IN[1..4096]`).
pub const MAX_PORT: u32 = 4096;

/// The robot a specification names. It is not resolved here: the robotics library and the
/// simulator look it up.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum RobotRef {
    /// A name of the built-in robot library, such as `kr5`, `puma560`, `pa10`.
    Library(String),
    /// A path to a robot file, as written (relative to the specification file).
    File(String),
}

impl RobotRef {
    pub fn as_str(&self) -> &str {
        match self {
            RobotRef::Library(s) | RobotRef::File(s) => s,
        }
    }
}

/// Limits of one axis: degrees for rotary axes, mm for linear ones.
#[derive(Clone, Debug, PartialEq)]
pub struct JointLimit {
    /// `A1 … An` for main axes, `AA1 … AAm` for additional ones.
    pub name: String,
    pub lower: f64,
    pub upper: f64,
    /// deg/s or mm/s; `None` when the specification leaves it to the robot model.
    pub max_speed: Option<f64>,
}

/// A frame in IRL units: x, y, z in mm and ZYX Euler angles a, b, c in degrees
/// (rotation = Rz(a)·Ry(b)·Rx(c), the `ORIZYX` convention).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Frame {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub a: f64,
    pub b: f64,
    pub c: f64,
}

/// Start values of the motion system variables.
#[derive(Clone, Debug, PartialEq)]
pub struct MotionDefaults {
    /// `R_SPEED`, mm/s, > 0.
    pub speed: f64,
    /// `R_SPEED_ORI`, deg/s, > 0.
    pub speed_ori: f64,
    /// `R_SPEED_PTP`, percent of the joint maxima, in (0, 100].
    pub speed_ptp: f64,
    /// `R_ACC`, mm/s², > 0.
    pub acc: f64,
    /// `R_ACC_PTP`, percent, in (0, 100].
    pub acc_ptp: f64,
    /// `R_C_PTP`, percent, in [0, 100]; 0 = exact stop.
    pub c_ptp: f64,
    /// `R_C_CP`, mm, ≥ 0; 0 = exact stop.
    pub c_cp: f64,
    /// `R_TOOL`.
    pub tool: Frame,
    /// `R_BASE`.
    pub base: Frame,
}

impl MotionDefaults {
    /// The built-in start values (documented in docs/language.md, "Companion files").
    pub fn builtin() -> MotionDefaults {
        MotionDefaults {
            speed: 250.0,
            speed_ori: 90.0,
            speed_ptp: 50.0,
            acc: 1000.0,
            acc_ptp: 50.0,
            c_ptp: 0.0,
            c_cp: 0.0,
            tool: Frame::default(),
            base: Frame::default(),
        }
    }
}

/// What a signal carries on the controller.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SignalKind {
    /// One bit: an IRL `BOOL` signal.
    Digital,
    /// A group of bits read as an integer: an IRL `INT` signal.
    Group,
    /// An analog value: an IRL `REAL` signal.
    Analog,
}

impl SignalKind {
    pub fn as_str(self) -> &'static str {
        match self {
            SignalKind::Digital => "digital",
            SignalKind::Group => "group",
            SignalKind::Analog => "analog",
        }
    }
}

/// One entry of the I/O map.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PortMapping {
    pub port: u32,
    /// The controller's name of the signal (RAPID `di_ready`, KRL alias …).
    pub signal: String,
    pub kind: SignalKind,
}

/// Signal direction, seen from the robot controller.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    Input,
    Output,
}

/// Where a [`SystemSpec`] came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpecOrigin {
    /// No specification file: [`SystemSpec::builtin_default`].
    BuiltIn,
    /// Loaded from this file of the run's source map.
    File(FileId),
}

/// A resolved system specification in IRL units (mm, degrees, seconds).
#[derive(Clone, Debug, PartialEq)]
pub struct SystemSpec {
    pub origin: SpecOrigin,
    pub robot: RobotRef,
    pub main_axes: usize,
    pub add_axes: usize,
    /// Per axis, main axes first; `None` leaves the limits to the robot model.
    pub limits: Option<Vec<JointLimit>>,
    pub defaults: MotionDefaults,
    /// Explicitly mapped input ports, sorted by port.
    pub inputs: Vec<PortMapping>,
    /// Explicitly mapped output ports, sorted by port.
    pub outputs: Vec<PortMapping>,
}

/// Library name of the built-in default robot.
pub const BUILTIN_ROBOT: &str = "kr5";

/// Joint limits of the KUKA KR 5 arc (data sheet: axis ranges in degrees, speeds in
/// deg/s), the built-in default robot.
const KR5_LIMITS: [(f64, f64, f64); 6] = [
    (-155.0, 155.0, 154.0),
    (-180.0, 65.0, 154.0),
    (-15.0, 158.0, 228.0),
    (-350.0, 350.0, 343.0),
    (-130.0, 130.0, 384.0),
    (-350.0, 350.0, 721.0),
];

impl SystemSpec {
    /// The specification used when a program has none: a 6-axis KUKA KR 5 (library name
    /// `kr5`) with its data-sheet limits, the built-in motion defaults
    /// ([`MotionDefaults::builtin`]) and one-to-one port names (`di1`/`do1`, see
    /// [`SystemSpec::signal_name`]).
    pub fn builtin_default() -> SystemSpec {
        SystemSpec {
            origin: SpecOrigin::BuiltIn,
            robot: RobotRef::Library(BUILTIN_ROBOT.to_string()),
            main_axes: 6,
            add_axes: 0,
            limits: Some(kr5_limits()),
            defaults: MotionDefaults::builtin(),
            inputs: Vec::new(),
            outputs: Vec::new(),
        }
    }

    /// The configuration semantic analysis needs from the specification.
    pub fn to_sema_config(&self) -> SemaConfig {
        SemaConfig {
            main_axes: self.main_axes,
            add_axes: self.add_axes,
        }
    }

    /// The explicit mapping of a port, if the specification has one.
    pub fn mapping(&self, direction: Direction, port: u32) -> Option<&PortMapping> {
        let list = match direction {
            Direction::Input => &self.inputs,
            Direction::Output => &self.outputs,
        };
        list.binary_search_by_key(&port, |m| m.port)
            .ok()
            .and_then(|i| list.get(i))
    }

    /// The controller signal name of a port: the mapped name, or the one-to-one default
    /// `di<port>` / `do<port>` (`gi`/`go` for groups, `ai`/`ao` for analog signals).
    pub fn signal_name(&self, direction: Direction, port: u32, kind: SignalKind) -> String {
        if let Some(m) = self.mapping(direction, port) {
            return m.signal.clone();
        }
        let prefix = match (kind, direction) {
            (SignalKind::Digital, Direction::Input) => "di",
            (SignalKind::Digital, Direction::Output) => "do",
            (SignalKind::Group, Direction::Input) => "gi",
            (SignalKind::Group, Direction::Output) => "go",
            (SignalKind::Analog, Direction::Input) => "ai",
            (SignalKind::Analog, Direction::Output) => "ao",
        };
        format!("{prefix}{port}")
    }
}

/// The KR 5 arc limits as [`JointLimit`]s.
fn kr5_limits() -> Vec<JointLimit> {
    KR5_LIMITS
        .iter()
        .enumerate()
        .map(|(i, &(lower, upper, speed))| JointLimit {
            name: format!("A{}", i + 1),
            lower,
            upper,
            max_speed: Some(speed),
        })
        .collect()
}

/// Load a specification from its text (already registered as `file`). Convenience for
/// callers that do not need the diagnostics separately.
pub fn load_or_default(file: Option<(FileId, &str)>) -> (SystemSpec, Vec<Diagnostic>) {
    match file {
        Some((id, text)) => load(id, text),
        None => (SystemSpec::builtin_default(), Vec::new()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_default_is_a_six_axis_kr5() {
        let s = SystemSpec::builtin_default();
        assert_eq!(s.robot, RobotRef::Library("kr5".into()));
        assert_eq!((s.main_axes, s.add_axes), (6, 0));
        let limits = s.limits.as_ref().map(Vec::len);
        assert_eq!(limits, Some(6));
        assert_eq!(s.defaults.speed, 250.0);
        let cfg = s.to_sema_config();
        assert_eq!((cfg.main_axes, cfg.add_axes), (6, 0));
    }

    #[test]
    fn default_signal_names_are_one_to_one() {
        let s = SystemSpec::builtin_default();
        assert_eq!(
            s.signal_name(Direction::Input, 3, SignalKind::Digital),
            "di3"
        );
        assert_eq!(
            s.signal_name(Direction::Output, 12, SignalKind::Group),
            "go12"
        );
        assert_eq!(
            s.signal_name(Direction::Output, 1, SignalKind::Analog),
            "ao1"
        );
    }
}
