//! `irlsim robot …` end to end: outputs, JSON shape, negative numbers, and every
//! `irlsim robot` error page (E3120–E3125) raising its code.

use serde_json::Value;
use std::path::PathBuf;
use std::process::{Command, Output};

fn irlsim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_irlsim"))
        .arg("robot")
        .args(args)
        .output()
        .expect("irlsim runs")
}

fn json_ok(args: &[&str]) -> Value {
    let mut a = args.to_vec();
    a.push("--json");
    let out = irlsim(&a);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

fn codes(args: &[&str]) -> Vec<String> {
    let mut a = args.to_vec();
    a.push("--json");
    let out = irlsim(&a);
    assert_eq!(out.status.code(), Some(1), "{args:?} should fail");
    String::from_utf8_lossy(&out.stderr)
        .lines()
        .filter_map(|l| serde_json::from_str::<Value>(l).ok())
        .filter_map(|v| v["code"].as_str().map(str::to_string))
        .collect()
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

#[test]
fn fk_of_the_puma_at_zero_is_the_textbook_pose() {
    // Corke, Robotics, Vision & Control: fkine(qz) translation (0.4521, −0.15005, 1.10363)
    // with the pedestal.
    let v = json_ok(&["puma560", "fk"]);
    let t: Vec<Vec<f64>> = v["T"].as_array().expect("T").iter().map(numbers).collect();
    assert!(
        (t[0][3] - 0.4521).abs() < 1e-4
            && (t[1][3] + 0.15005).abs() < 1e-5
            && (t[2][3] - 1.10363).abs() < 1e-5,
        "{t:?}"
    );
    assert_eq!(t[3], vec![0.0, 0.0, 0.0, 1.0]);
}

#[test]
fn jacobian_is_six_by_n_and_negative_numbers_parse() {
    let v = json_ok(&[
        "panda",
        "jacobian",
        "--q",
        "-0.5,0.3,-0.2,-1.5,0.1,1.2,-0.7",
    ]);
    let j = v["J"].as_array().expect("J");
    assert_eq!(j.len(), 6);
    assert!(j.iter().all(|r| r.as_array().map(Vec::len) == Some(7)));
    // the same with --q=…
    let w = json_ok(&["panda", "jacobian", "--q=-0.5,0.3,-0.2,-1.5,0.1,1.2,-0.7"]);
    assert_eq!(v["J"], w["J"]);
}

#[test]
fn ik_lists_solutions_nearest_first_and_they_reach_the_pose() {
    let q = "0.3,-1.2,1.9,0.4,0.8,-0.5";
    let fk = json_ok(&["kr5", "fk", "--q", q]);
    let t: Vec<Vec<f64>> = fk["T"].as_array().expect("T").iter().map(numbers).collect();
    let m = irl_robotics::spatial::Mat3::from_fn(|r, c| t[r][c]);
    let quat = irl_robotics::Se3::new(m, irl_robotics::spatial::Vec3::zeros()).quaternion_wxyz();
    let pose = format!(
        "{},{},{},{},{},{},{}",
        t[0][3], t[1][3], t[2][3], quat[0], quat[1], quat[2], quat[3]
    );
    let v = json_ok(&["kr5", "ik", "--pose", &pose, "--q", q]);
    let sols = v["solutions"].as_array().expect("solutions");
    assert!(sols.len() >= 4, "{sols:?}");
    let first = numbers(&sols[0]);
    let want: Vec<f64> = q.split(',').map(|x| x.parse().expect("number")).collect();
    assert!(
        first.iter().zip(&want).all(|(a, b)| (a - b).abs() < 1e-6),
        "{first:?}"
    );
    for s in sols {
        let qs: Vec<String> = numbers(s).iter().map(|x| format!("{x}")).collect();
        let back = json_ok(&["kr5", "fk", "--q", &qs.join(",")]);
        let tb: Vec<Vec<f64>> = back["T"]
            .as_array()
            .expect("T")
            .iter()
            .map(numbers)
            .collect();
        for r in 0..3 {
            for c in 0..4 {
                assert!((tb[r][c] - t[r][c]).abs() < 1e-6, "{s}");
            }
        }
    }
}

#[test]
fn dynamics_commands_are_consistent() {
    let q = "0.1,0.7,-2.0,0.3,0.8,0.1";
    let qd = "0.2,-0.1,0.3,0.5,-0.4,0.2";
    let tau = json_ok(&[
        "puma560",
        "rnea",
        "--q",
        q,
        "--qd",
        qd,
        "--qdd",
        "0.5,0.4,0.3,0.2,0.1,0",
    ]);
    let t: Vec<String> = numbers(&tau["tau"])
        .iter()
        .map(|x| format!("{x}"))
        .collect();
    let fd = json_ok(&["puma560", "fd", "--q", q, "--qd", qd, "--tau", &t.join(",")]);
    let qdd = numbers(&fd["qdd"]);
    for (a, b) in qdd.iter().zip([0.5, 0.4, 0.3, 0.2, 0.1, 0.0]) {
        assert!((a - b).abs() < 1e-9, "{qdd:?}");
    }
    let m = json_ok(&["puma560", "mass-matrix", "--q", q]);
    assert_eq!(m["M"].as_array().map(Vec::len), Some(6));
    let info = json_ok(&["puma560", "info"]);
    assert_eq!(info["dof"], 6);
    assert_eq!(info["analytic_ik"], true);
}

#[test]
fn human_errors_point_at_the_bad_number() {
    let out = irlsim(&["puma560", "fk", "--q", "0,0,abc,0,0,0"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("error[E3122]") && err.contains("<--q>") && err.contains("^^^"),
        "{err}"
    );
    assert!(out.stdout.is_empty());
}

#[test]
fn a_robot_file_with_errors_reports_them_all() {
    let dir = std::env::temp_dir().join(format!("irlsim-robot-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp");
    let p = dir.join("bad.toml");
    std::fs::write(&p, "[robot]\nname = \"r\"\nconvention = \"standard\"\n\n[[joint]]\nlimits = { lower = 1.0, upper = -1.0 }\nmass = -1.0\n").expect("write");
    let c = codes(&[p.to_str().expect("utf-8 path"), "info"]);
    assert_eq!(c, vec!["E3103", "E3104"]);
    std::fs::remove_dir_all(&dir).ok();
}

fn pages_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../docs/errors")
}

fn example(page: &str) -> Option<(String, String)> {
    let after = page.split("## Example").nth(1)?;
    let rest = &after[after.find("```")? + 3..];
    let nl = rest.find('\n')?;
    let body = &rest[nl + 1..];
    Some((
        rest[..nl].trim().to_string(),
        body[..body.find("```")?].to_string(),
    ))
}

/// The codes `robot_cmd.rs` defines, read from its source (the module is private to the binary).
fn defined_codes() -> Vec<String> {
    let src = include_str!("../src/robot_cmd.rs");
    src.lines()
        .filter(|l| l.starts_with("pub const E31"))
        .filter_map(|l| l.split("Code(\"").nth(1).map(|r| r[..5].to_string()))
        .collect()
}

#[test]
fn every_cli_code_has_a_page_whose_example_raises_it() {
    let defined = defined_codes();
    assert_eq!(defined.len(), 6);
    for code in &defined {
        let page = std::fs::read_to_string(pages_dir().join(format!("{code}.md")))
            .unwrap_or_else(|_| panic!("{code}: no page"));
        let (tag, body) = example(&page).unwrap_or_else(|| panic!("{code}: no example"));
        assert_eq!(tag, "robot-cli", "{code}");
        let args: Vec<&str> = body.split_whitespace().collect();
        let got = codes(&args);
        assert!(
            got.iter().any(|c| c == code),
            "{code}: {args:?} gave {got:?}"
        );
    }
}
