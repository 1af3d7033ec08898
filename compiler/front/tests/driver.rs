//! The driver end to end from files: companion files by convention, the resolved
//! specification of the examples, the outcome's invariants.

use irl_compiler::driver::{CheckOptions, check_file, check_source};
use irl_compiler::spec::{Direction, RobotRef, SignalKind, SpecOrigin};
use std::path::{Path, PathBuf};

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name)
}

#[test]
fn seed_program_finds_its_companions_and_checks() {
    let o = check_file(&example("p_a_p.irl"), &CheckOptions::default());
    assert!(o.io_errors.is_empty(), "{:?}", o.io_errors);
    assert!(!o.has_errors(), "{:?}", o.diagnostics);
    assert!(o.files.datalist.is_some() && o.files.spec.is_some());
    assert!(o.program.is_some() && o.ast.is_some() && o.datalist.is_some());
    assert!(matches!(o.spec.origin, SpecOrigin::File(_)));
    assert_eq!(o.spec.robot, RobotRef::Library("kr5".into()));
    assert_eq!(o.spec.defaults.tool.z, 120.0);
    assert_eq!(
        o.spec.signal_name(Direction::Input, 1, SignalKind::Digital),
        "di_ready"
    );
    assert_eq!(
        o.spec.signal_name(Direction::Input, 2, SignalKind::Digital),
        "di_again"
    );
    assert_eq!(
        o.spec
            .signal_name(Direction::Output, 2, SignalKind::Digital),
        "do_magnet"
    );
    // the only findings are the seed's `: =` warnings
    assert!(o.diagnostics.iter().all(|d| d.code.as_str() == "W0001"));
    assert_eq!(o.exit_code(), 0);
}

#[test]
fn explicit_companions_override_the_convention() {
    // hanoi's program with palletising's data list: hanoi's points are missing
    let options = CheckOptions {
        datalist: Some(example("palletising.irld")),
        spec: None,
    };
    let o = check_file(&example("hanoi.irl"), &options);
    assert!(o.has_errors());
    let names: Vec<&str> = o.sources.iter().map(|(_, f)| f.name()).collect();
    assert!(
        names.iter().any(|n| n.ends_with("palletising.irld")),
        "{names:?}"
    );
    assert!(
        names.iter().any(|n| n.ends_with("hanoi.spec.toml")),
        "{names:?}"
    );
}

#[test]
fn without_a_spec_the_builtin_default_applies() {
    let o = check_source(
        "p.irl",
        "PROGRAM p;\nBEGIN\n    MOVE PTP R_JOINT_ACT;\nENDPROGRAM\n",
        None,
        None,
    );
    assert!(!o.has_errors(), "{:?}", o.diagnostics);
    assert_eq!(o.spec.origin, SpecOrigin::BuiltIn);
    assert_eq!(o.spec.main_axes, 6);
    assert_eq!(o.spec.defaults.speed, 250.0);
}

#[test]
fn spec_axis_counts_reach_sema() {
    // With 7 main axes MAIN_JOINT has a field A7; with the default 6 it has not.
    let program = "PROGRAM p;\nVAR JOINT : j;\nBEGIN\n    j := R_JOINT_ACT;\n    j.M_JOINT.A7 := 10.0;\n    MOVE PTP j;\nENDPROGRAM\n";
    let seven = check_source(
        "p.irl",
        program,
        None,
        Some(("p.spec.toml", "[axes]\nmain = 7\n")),
    );
    assert!(!seven.has_errors(), "{:?}", seven.diagnostics);
    let six = check_source("p.irl", program, None, None);
    assert!(six.has_errors());
}

#[test]
fn diagnostics_of_all_files_are_sorted_program_first() {
    let o = check_source(
        "p.irl",
        "PROGRAM p;\nBEGIN\n    x := 1;\nENDPROGRAM\n",
        Some(("p.irld", "DATALIST p;\n    INT : n := TRUE;\nENDDATALIST\n")),
        Some(("p.spec.toml", "[defaults]\nR_SPEED = -1\n")),
    );
    let files: Vec<u32> = o
        .diagnostics
        .iter()
        .filter_map(|d| d.primary_span())
        .map(|s| s.file.0)
        .collect();
    let mut sorted = files.clone();
    sorted.sort();
    assert_eq!(files, sorted);
    assert!(files.len() >= 3, "{:?}", o.diagnostics);
}
