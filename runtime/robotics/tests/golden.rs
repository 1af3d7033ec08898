//! The library robots against reference numbers computed by Pinocchio and
//! roboticstoolbox-python (`tests/data/reference.json`, a copy of the project's golden
//! data), within the tolerances that data states.

use irl_robotics::dynamics::{aba, crba, gravity_torques, inverse_dynamics, rnea};
use irl_robotics::kinematics::{jacobian, tool_pose};
use irl_robotics::urdf::{UrdfOptions, load_urdf_str};
use irl_robotics::{Data, Robot, library};
use serde_json::Value;

const FK_TOL: f64 = 1e-12;
const DYN_TOL: f64 = 1e-10;

fn reference() -> Value {
    let text = include_str!("data/reference.json");
    serde_json::from_str(text).expect("reference.json parses (test data invariant)")
}

fn vec(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

fn mat(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().expect("rows").iter().map(vec).collect()
}

fn close_vec(got: &[f64], want: &[f64], tol: f64, what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: length");
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= tol,
            "{what}[{i}]: got {g}, want {w} (diff {:.3e})",
            (g - w).abs()
        );
    }
}

fn close_rows(got: impl Fn(usize, usize) -> f64, want: &[Vec<f64>], tol: f64, what: &str) {
    for (r, row) in want.iter().enumerate() {
        for (c, w) in row.iter().enumerate() {
            let g = got(r, c);
            assert!(
                (g - w).abs() <= tol,
                "{what}[{r}][{c}]: got {g}, want {w} (diff {:.3e})",
                (g - w).abs()
            );
        }
    }
}

fn lib(name: &str) -> Robot {
    library::robot(name).unwrap_or_else(|| panic!("library robot {name}"))
}

#[test]
fn puma560_rigid_fk_jacobian_rnea_gravity_mass_matrix_aba() {
    let g = reference();
    let robot = lib("puma560").without_drives();
    let mut data = Data::new(&robot);
    let cases = g["puma560_rigid"]["cases"].as_array().expect("cases");
    assert_eq!(cases.len(), 12);
    for (k, c) in cases.iter().enumerate() {
        let (q, qd, qdd) = (vec(&c["q"]), vec(&c["qd"]), vec(&c["qdd"]));
        let t = tool_pose(&robot, &mut data, &q).expect("fk").to_rows();
        close_rows(
            |r, c| t[r][c],
            &mat(&c["T_tool"]),
            FK_TOL,
            &format!("case {k} T"),
        );
        let j = jacobian(&robot, &mut data, &q).expect("jac").clone();
        close_rows(
            |r, c| j[(r, c)],
            &mat(&c["J0"]),
            FK_TOL,
            &format!("case {k} J0"),
        );
        let tau = rnea(&robot, &mut data, &q, &qd, &qdd)
            .expect("rnea")
            .to_vec();
        close_vec(&tau, &vec(&c["tau"]), DYN_TOL, &format!("case {k} tau"));
        let gt = gravity_torques(&robot, &mut data, &q).expect("g").to_vec();
        close_vec(
            &gt,
            &vec(&c["gravity_tau"]),
            DYN_TOL,
            &format!("case {k} gravity"),
        );
        let m = crba(&robot, &mut data, &q).expect("crba").clone();
        close_rows(
            |r, c| m[(r, c)],
            &mat(&c["M"]),
            DYN_TOL,
            &format!("case {k} M"),
        );
        let qdd2 = aba(&robot, &mut data, &q, &qd, &tau).expect("aba").to_vec();
        close_vec(
            &qdd2,
            &vec(&c["aba_qdd_for_tau"]),
            DYN_TOL,
            &format!("case {k} aba"),
        );
    }
}

#[test]
fn puma560_textbook_gravity_load() {
    // Corke, Robotics, Vision & Control: gravload(qn) = [0, 31.6399, 6.0351, 0, 0.0283, 0].
    let robot = lib("puma560");
    let mut data = Data::new(&robot);
    let qn = [
        0.0,
        std::f64::consts::FRAC_PI_4,
        -std::f64::consts::PI,
        0.0,
        std::f64::consts::FRAC_PI_4,
        0.0,
    ];
    let g = gravity_torques(&robot, &mut data, &qn).expect("g");
    close_vec(
        g,
        &[0.0, 31.6399, 6.0351, 0.0, 0.0283, 0.0],
        1e-4,
        "gravload(qn)",
    );
}

#[test]
fn puma560_full_with_armature_and_friction() {
    let g = reference();
    let robot = lib("puma560");
    let motors = g["puma560_full"]["motor"].as_array().expect("motor");
    for (j, m) in robot.joints.iter().zip(motors) {
        let motor = j.motor.expect("puma560 has motors");
        assert_eq!(motor.inertia, m["Jm"].as_f64().expect("Jm"));
        assert_eq!(motor.gear, m["G"].as_f64().expect("G"));
    }
    let mut data = Data::new(&robot);
    for (k, c) in g["puma560_full"]["cases"]
        .as_array()
        .expect("cases")
        .iter()
        .enumerate()
    {
        let (q, qd, qdd) = (vec(&c["q"]), vec(&c["qd"]), vec(&c["qdd"]));
        let tau = inverse_dynamics(&robot, &mut data, &q, &qd, &qdd, None)
            .expect("id")
            .to_vec();
        close_vec(&tau, &vec(&c["tau"]), DYN_TOL, &format!("full case {k}"));
    }
}

#[test]
fn panda_modified_dh() {
    let g = reference();
    let robot = lib("panda");
    let mut data = Data::new(&robot);
    for (k, c) in g["panda_mdh_rtb"]["cases"]
        .as_array()
        .expect("cases")
        .iter()
        .enumerate()
    {
        let (q, qd, qdd) = (vec(&c["q"]), vec(&c["qd"]), vec(&c["qdd"]));
        let t = tool_pose(&robot, &mut data, &q).expect("fk").to_rows();
        close_rows(
            |r, c| t[r][c],
            &mat(&c["T"]),
            FK_TOL,
            &format!("panda {k} T"),
        );
        let tau = rnea(&robot, &mut data, &q, &qd, &qdd)
            .expect("rnea")
            .to_vec();
        close_vec(&tau, &vec(&c["tau"]), DYN_TOL, &format!("panda {k} tau"));
        let m = crba(&robot, &mut data, &q).expect("crba").clone();
        close_rows(
            |r, c| m[(r, c)],
            &mat(&c["M"]),
            DYN_TOL,
            &format!("panda {k} M"),
        );
    }
}

#[test]
fn stanford_prismatic_joint() {
    let g = reference();
    let robot = lib("stanford");
    let mut data = Data::new(&robot);
    for (k, c) in g["stanford_rtb"]["cases"]
        .as_array()
        .expect("cases")
        .iter()
        .enumerate()
    {
        let (q, qd, qdd) = (vec(&c["q"]), vec(&c["qd"]), vec(&c["qdd"]));
        let t = tool_pose(&robot, &mut data, &q).expect("fk").to_rows();
        close_rows(
            |r, c| t[r][c],
            &mat(&c["T_tool"]),
            FK_TOL,
            &format!("stanford {k} T"),
        );
        let j = jacobian(&robot, &mut data, &q).expect("jac").clone();
        close_rows(
            |r, c| j[(r, c)],
            &mat(&c["J0"]),
            FK_TOL,
            &format!("stanford {k} J0"),
        );
        let tau = rnea(&robot, &mut data, &q, &qd, &qdd)
            .expect("rnea")
            .to_vec();
        close_vec(&tau, &vec(&c["tau"]), DYN_TOL, &format!("stanford {k} tau"));
        let m = crba(&robot, &mut data, &q).expect("crba").clone();
        close_rows(
            |r, c| m[(r, c)],
            &mat(&c["M"]),
            DYN_TOL,
            &format!("stanford {k} M"),
        );
    }
}

#[test]
fn kr5_fk_and_jacobian() {
    let g = reference();
    let robot = lib("kr5");
    let mut data = Data::new(&robot);
    for (k, c) in g["kr5_rtb"]["cases"]
        .as_array()
        .expect("cases")
        .iter()
        .enumerate()
    {
        let q = vec(&c["q"]);
        let t = tool_pose(&robot, &mut data, &q).expect("fk").to_rows();
        close_rows(
            |r, c| t[r][c],
            &mat(&c["T_tool"]),
            FK_TOL,
            &format!("kr5 {k} T"),
        );
        let j = jacobian(&robot, &mut data, &q).expect("jac").clone();
        close_rows(
            |r, c| j[(r, c)],
            &mat(&c["J0"]),
            FK_TOL,
            &format!("kr5 {k} J0"),
        );
    }
}

fn urdf_case(key: &str, file: &str, text: &str) {
    let g = reference();
    let frame = g[key]["frame"].as_str().expect("frame").to_string();
    let (_, r) = load_urdf_str(
        file,
        text,
        &UrdfOptions {
            tool_link: Some(frame),
        },
    );
    let robot = r.unwrap_or_else(|d| panic!("{file}: {d:?}"));
    assert_eq!(robot.dof() as u64, g[key]["nq"].as_u64().expect("nq"));
    let want_mass = g[key]["total_mass"].as_f64().expect("mass");
    // Pinocchio's total counts the root link too (fixed to the world, not in our joints).
    assert!(robot.total_mass() <= want_mass + 1e-9);
    let mut data = Data::new(&robot);
    for (k, c) in g[key]["cases"]
        .as_array()
        .expect("cases")
        .iter()
        .enumerate()
    {
        let (q, qd, qdd) = (vec(&c["q"]), vec(&c["v"]), vec(&c["a"]));
        let t = tool_pose(&robot, &mut data, &q).expect("fk").to_rows();
        close_rows(
            |r, c| t[r][c],
            &mat(&c["T"]),
            FK_TOL,
            &format!("{key} {k} T"),
        );
        let tau = rnea(&robot, &mut data, &q, &qd, &qdd)
            .expect("rnea")
            .to_vec();
        close_vec(&tau, &vec(&c["tau"]), DYN_TOL, &format!("{key} {k} tau"));
        let m = crba(&robot, &mut data, &q).expect("crba").clone();
        close_rows(
            |r, c| m[(r, c)],
            &mat(&c["M"]),
            DYN_TOL,
            &format!("{key} {k} M"),
        );
    }
}

#[test]
fn ur5_from_urdf() {
    urdf_case(
        "ur5_urdf",
        "ur5_robot.urdf",
        include_str!("data/ur5_robot.urdf"),
    );
}

#[test]
fn panda_from_urdf_with_fingers() {
    urdf_case("panda_urdf", "panda.urdf", include_str!("data/panda.urdf"));
}

#[test]
fn library_ur5_is_the_urdf() {
    let g = reference();
    let robot = lib("ur5");
    let mut data = Data::new(&robot);
    let c = &g["ur5_urdf"]["cases"][0];
    let t = tool_pose(&robot, &mut data, &vec(&c["q"]))
        .expect("fk")
        .to_rows();
    close_rows(|r, c| t[r][c], &mat(&c["T"]), FK_TOL, "ur5 library T");
}
