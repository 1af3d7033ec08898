//! The system specification file as written: strict serde types that keep spans.
//!
//! Invariants: every table denies unknown keys, so a misspelt key is an error rather than
//! a silently ignored setting; every value a later check may reject is `Spanned`, so its
//! diagnostic labels the value in the TOML file. Nothing here is validated beyond TOML
//! types: `resolve` does the checks.

use serde::Deserialize;
use std::collections::BTreeMap;
use toml::Spanned;

/// The whole file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SpecFile {
    /// A library robot name (`"kr5"`) or a path to a robot file (`"cell/r1.robot.toml"`).
    pub robot: Option<Spanned<String>>,
    pub axes: Option<Spanned<AxesFile>>,
    /// `A1 … An`, `AA1 … AAm` → limits.
    pub joints: Option<Spanned<BTreeMap<Spanned<String>, Spanned<JointFile>>>>,
    pub defaults: Option<DefaultsFile>,
    #[serde(default)]
    pub inputs: Vec<Spanned<PortFile>>,
    #[serde(default)]
    pub outputs: Vec<Spanned<PortFile>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct AxesFile {
    pub main: Spanned<i64>,
    #[serde(default)]
    pub add: Option<Spanned<i64>>,
}

/// One axis of `[joints]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct JointFile {
    pub lower: Spanned<f64>,
    pub upper: Spanned<f64>,
    pub max_speed: Option<Spanned<f64>>,
}

/// `[defaults]`: start values of the `R_` system variables, keyed by their IRL names.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct DefaultsFile {
    #[serde(rename = "R_SPEED")]
    pub speed: Option<Spanned<f64>>,
    #[serde(rename = "R_SPEED_ORI")]
    pub speed_ori: Option<Spanned<f64>>,
    #[serde(rename = "R_SPEED_PTP")]
    pub speed_ptp: Option<Spanned<f64>>,
    #[serde(rename = "R_ACC")]
    pub acc: Option<Spanned<f64>>,
    #[serde(rename = "R_ACC_PTP")]
    pub acc_ptp: Option<Spanned<f64>>,
    #[serde(rename = "R_C_PTP")]
    pub c_ptp: Option<Spanned<f64>>,
    #[serde(rename = "R_C_CP")]
    pub c_cp: Option<Spanned<f64>>,
    #[serde(rename = "R_TOOL")]
    pub tool: Option<Spanned<PoseFile>>,
    #[serde(rename = "R_BASE")]
    pub base: Option<Spanned<PoseFile>>,
}

/// A frame: position in mm, orientation as ZYX Euler angles in degrees. Omitted
/// components are 0.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct PoseFile {
    pub x: Option<Spanned<f64>>,
    pub y: Option<Spanned<f64>>,
    pub z: Option<Spanned<f64>>,
    pub a: Option<Spanned<f64>>,
    pub b: Option<Spanned<f64>>,
    pub c: Option<Spanned<f64>>,
}

/// One `[[inputs]]` / `[[outputs]]` entry.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct PortFile {
    pub port: Spanned<i64>,
    pub signal: Spanned<String>,
    #[serde(default)]
    pub kind: Option<Spanned<KindFile>>,
}

#[derive(Debug, Deserialize, Clone, Copy)]
#[serde(rename_all = "lowercase")]
pub(crate) enum KindFile {
    Digital,
    Group,
    Analog,
}
