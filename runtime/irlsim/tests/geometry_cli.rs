//! `irlsim mass` and `irlsim mesh` end to end, on the sample objects file of
//! irl-geometry (runtime/geometry/tests/data/sample.objects.toml).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn sample() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../geometry/tests/data/sample.objects.toml")
}

fn irlsim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_irlsim"))
        .args(args)
        .output()
        .expect("irlsim runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("irlsim-geometry-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

fn num(v: &serde_json::Value) -> f64 {
    v.as_f64().expect("number")
}

#[test]
fn mass_json_of_the_golden_box() {
    let s = sample();
    let out = irlsim(&[
        "mass",
        s.to_str().unwrap(),
        "--object",
        "golden_box",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert!((num(&v["volume"]) - 6.0).abs() < 1e-12);
    assert!((num(&v["mass"]) - 6.0).abs() < 1e-12);
    for (k, c) in [1.0, 2.0, 3.0].iter().enumerate() {
        assert!((num(&v["com"][k]) - c).abs() < 1e-12);
    }
    let diag = [6.5, 5.0, 2.5];
    for i in 0..3 {
        for j in 0..3 {
            let expected = if i == j { diag[i] } else { 0.0 };
            assert!((num(&v["inertia"][i][j]) - expected).abs() < 1e-12);
        }
    }
}

#[test]
fn mass_of_every_object_and_the_composite() {
    let s = sample();
    let out = irlsim(&["mass", s.to_str().unwrap(), "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let all = v.as_array().expect("array of objects");
    assert_eq!(all.len(), 8);
    let two = all
        .iter()
        .find(|o| o["object"] == "two_cubes")
        .expect("two_cubes");
    assert!((num(&two["com"][0]) - 0.5).abs() < 1e-12);
    assert!((num(&two["inertia"][0][0]) - 1.0 / 3.0).abs() < 1e-12);
    assert!((num(&two["inertia"][1][1]) - 5.0 / 6.0).abs() < 1e-12);
    let csg = all
        .iter()
        .find(|o| o["object"] == "cube_minus_ball")
        .expect("csg");
    assert!((num(&csg["volume"]) - 0.10467838519342773).abs() < 1e-9);
    // human output names every object
    let out = irlsim(&["mass", s.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("object handwheel") && text.contains("inertia about the com"));
}

#[test]
fn mesh_exports_a_closed_stl() {
    let dir = scratch("mesh");
    let stl = dir.join("flange.stl");
    let s = sample();
    let out = irlsim(&[
        "mesh",
        s.to_str().unwrap(),
        "--object",
        "flange",
        "-o",
        stl.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bytes = std::fs::read(&stl).expect("STL written");
    let count = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
    assert!(count > 100);
    assert_eq!(bytes.len(), 84 + 50 * count);
    // Round trip: the STL loads as a mesh object with the same volume.
    let objects = dir.join("objects.toml");
    std::fs::write(
        &objects,
        "[objects.back]\ndensity = 1\nshape = { mesh = \"flange.stl\" }\n",
    )
    .unwrap();
    let out = irlsim(&["mass", objects.to_str().unwrap(), "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let flange = irlsim(&["mass", s.to_str().unwrap(), "--object", "flange", "--json"]);
    let f: serde_json::Value = serde_json::from_slice(&flange.stdout).expect("JSON");
    let rel = (num(&v[0]["volume"]) - num(&f["volume"])).abs() / num(&f["volume"]);
    assert!(rel < 1e-5, "single-precision STL keeps the volume: {rel}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn errors_point_into_the_file_and_exit_1() {
    let dir = scratch("errors");
    let objects = dir.join("bad.toml");
    std::fs::write(
        &objects,
        "[objects.a]\nmaterial = \"aluminum\"\nshape = { box = [1, 1, 1] }\n",
    )
    .unwrap();
    let out = irlsim(&["mass", objects.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("error[E3205]"), "{err}");
    assert!(err.contains("bad.toml:2:12"), "{err}");
    assert!(err.contains("did you mean `aluminium`"), "{err}");
    let out = irlsim(&["mass", objects.to_str().unwrap(), "--json"]);
    let line = String::from_utf8_lossy(&out.stderr);
    let v: serde_json::Value =
        serde_json::from_str(line.lines().next().unwrap()).expect("JSON line");
    assert_eq!(v["code"], "E3205");
    assert_eq!(v["line"], 2);
    // unknown object and unreadable file
    let s = sample();
    let out = irlsim(&["mass", s.to_str().unwrap(), "--object", "flang"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("E3216"));
    let out = irlsim(&["mass", dir.join("missing.toml").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("E3210"));
    // usage error
    assert_eq!(
        irlsim(&["mesh", s.to_str().unwrap()]).status.code(),
        Some(2)
    );
    std::fs::remove_dir_all(&dir).ok();
}
