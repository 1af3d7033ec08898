//! The built-in robots. Each is a robot file under `robots/` compiled into the crate, so
//! the numbers and their sources live in one place (the comments of those files).
//!
//! Invariant: every name in [`NAMES`] loads without diagnostics (a test checks it).

use crate::model::Robot;
use crate::robot_file::load_robot_str;
use crate::urdf::{UrdfOptions, load_urdf_str};

/// Library robots: name, format and text.
const ROBOTS: &[(&str, &str)] = &[
    ("puma560", include_str!("../robots/puma560.toml")),
    ("panda", include_str!("../robots/panda.toml")),
    ("stanford", include_str!("../robots/stanford.toml")),
    ("kr5", include_str!("../robots/kr5.toml")),
    ("pa10", include_str!("../robots/pa10.toml")),
    ("irb120", include_str!("../robots/irb120.toml")),
    ("rv6s", include_str!("../robots/rv6s.toml")),
];

/// The UR5 comes from its URDF (example-robot-data), which has full inertias.
const UR5_URDF: &str = include_str!("../robots/ur5.urdf");

/// Names of the library robots.
pub const NAMES: &[&str] = &[
    "puma560", "panda", "stanford", "kr5", "pa10", "irb120", "rv6s", "ur5",
];

/// The robot file text of a library robot (`None` for unknown names; `ur5` is URDF).
pub fn source_text(name: &str) -> Option<&'static str> {
    if name == "ur5" {
        return Some(UR5_URDF);
    }
    ROBOTS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// Load a library robot by name. `None` for an unknown name. A library file that fails to
/// load is a build defect caught by the tests; it also gives `None` rather than a panic.
pub fn robot(name: &str) -> Option<Robot> {
    if name == "ur5" {
        let opts = UrdfOptions {
            tool_link: Some("tool0".into()),
        };
        let (_, r) = load_urdf_str("ur5.urdf", UR5_URDF, &opts);
        return r.ok().map(|mut r| {
            r.name = "ur5".into();
            r.source = "example-robot-data 6.0.0 robots/ur_description/urdf/ur5_robot.urdf".into();
            r
        });
    }
    let text = source_text(name)?;
    let (_, r) = load_robot_str(&format!("{name}.toml"), text);
    r.ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_library_robot_loads() {
        for name in NAMES {
            if *name != "ur5" {
                let (map, r) = load_robot_str(name, source_text(name).unwrap_or(""));
                if let Err(d) = &r {
                    panic!("{name}: {}", irl_diagnostics::render::human(&map, d, false));
                }
            }
            let r = robot(name).unwrap_or_else(|| panic!("{name} does not load"));
            assert!(r.dof() >= 6, "{name}");
        }
        assert!(robot("nonesuch").is_none());
    }
}
