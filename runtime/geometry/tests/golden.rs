//! Mass properties and CSG against the golden data (trimesh 5.2.4, manifold3d 3.5.5 and
//! closed forms; copied from shared/golden/reference.json into tests/data/) within the
//! tolerances of shared/golden/README.md: polyhedra exact to 1e-12, meshed solids to
//! their discretisation error.

use irl_geometry::csg::{CsgNode, CsgOp};
use irl_geometry::primitives::{self, Primitive};
use irl_geometry::validate::validate;
use irl_geometry::{MassProperties, TriMesh};
use nalgebra::{Matrix3, Matrix4, Point3, Vector3};
use serde_json::Value;
use std::collections::HashSet;

fn golden() -> Value {
    let text = include_str!("data/golden_mass_properties.json");
    let v: Value = serde_json::from_str(text).expect("golden file is valid JSON");
    v["mass_properties"].clone()
}

fn f(v: &Value) -> f64 {
    v.as_f64().expect("number in golden data")
}

fn vec3(v: &Value) -> Vector3<f64> {
    Vector3::new(f(&v[0]), f(&v[1]), f(&v[2]))
}

fn mat3(v: &Value) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| f(&v[i][j]))
}

fn translated(m: &TriMesh, x: f64, y: f64, z: f64) -> TriMesh {
    m.transformed(&Matrix4::new_translation(&Vector3::new(x, y, z)))
}

#[test]
fn box_1x2x3_at_1_2_3_is_exact() {
    let g = &golden()["box_1x2x3_at_(1,2,3)_rho1"];
    let b = translated(
        &primitives::cuboid(Vector3::new(1.0, 2.0, 3.0)).unwrap(),
        1.0,
        2.0,
        3.0,
    );
    let m = MassProperties::of_mesh(&b, 1.0);
    assert!((m.volume - f(&g["volume"])).abs() < 1e-12);
    assert!((m.com - vec3(&g["com"])).norm() < 1e-12);
    assert!(
        (m.inertia - mat3(&g["I_com"])).amax() < 1e-12,
        "{}",
        m.inertia
    );
}

#[test]
fn unit_right_tetrahedron_is_exact() {
    let g = &golden()["unit_right_tetra_rho1"];
    let t = TriMesh::new(
        vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
            Point3::new(0.0, 0.0, 1.0),
        ],
        vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
    )
    .unwrap();
    let m = MassProperties::of_mesh(&t, 1.0);
    assert!((m.volume - f(&g["volume"])).abs() < 1e-12);
    assert!((m.com - vec3(&g["com"])).norm() < 1e-12);
    assert!(
        (m.inertia - mat3(&g["I_com"])).amax() < 1e-12,
        "{}",
        m.inertia
    );
    // About the origin: diagonal 1/30, off-diagonal −1/120 (golden note).
    let o = m.inertia_about(&Vector3::zeros());
    let expected = Matrix3::from_fn(|i, j| if i == j { 1.0 / 30.0 } else { -1.0 / 120.0 });
    assert!((o - expected).amax() < 1e-12);
}

#[test]
fn icospheres_match_trimesh_and_converge() {
    let g = golden();
    let exact_v = f(&g["sphere_analytic"]["volume"]);
    let exact_i = f(&g["sphere_analytic"]["Izz"]);
    let mut last_error = f64::INFINITY;
    for sub in 1..=5u32 {
        let r = &g[format!("icosphere_sub{sub}")];
        let mesh = primitives::icosphere(1.0, sub).unwrap();
        assert_eq!(mesh.triangles().len() as u64, r["faces"].as_u64().unwrap());
        let m = MassProperties::of_mesh(&mesh, 1.0);
        // Same tessellation as trimesh: agreement to rounding, not just discretisation.
        assert!(
            (m.volume - f(&r["volume"])).abs() < 1e-12,
            "sub {sub}: {}",
            m.volume
        );
        assert!(
            (m.inertia[(2, 2)] - f(&r["Izz"])).abs() < 1e-12,
            "sub {sub}"
        );
        let error = exact_v - m.volume;
        assert!(
            error > 0.0 && error < last_error,
            "inscribed meshes converge from below"
        );
        assert!(exact_i - m.inertia[(2, 2)] > 0.0);
        last_error = error;
    }
}

#[test]
fn cylinder_64_segments_matches_trimesh() {
    let g = &golden()["cylinder_r0.5_h2_64seg"];
    let m = MassProperties::of_mesh(&primitives::cylinder(0.5, 2.0, 64).unwrap(), 1.0);
    assert!((m.volume - f(&g["volume"])).abs() < 1e-12);
    assert!((m.volume - f(&g["polygon_volume"])).abs() < 1e-12);
    let i = vec3(&g["I_com"]);
    for k in 0..3 {
        assert!((m.inertia[(k, k)] - i[k]).abs() < 1e-12, "axis {k}");
    }
    // Discretisation error against the analytic cylinder, as the golden data shows it.
    let analytic = vec3(&g["analytic_I"]);
    assert!(((m.inertia[(2, 2)] - analytic[2]) / analytic[2]).abs() < 4e-3);
}

#[test]
fn two_unit_cubes_composite_by_parallel_axis() {
    let g = &golden()["two_unit_cubes_composite"];
    let cube = primitives::cuboid(Vector3::new(1.0, 1.0, 1.0)).unwrap();
    let a = MassProperties::of_mesh(&cube, 1.0);
    let b = a.transformed(&nalgebra::Isometry3::translation(1.0, 0.0, 0.0));
    let c = MassProperties::combine(&[a, b]);
    assert!((c.mass - f(&g["mass"])).abs() < 1e-12);
    assert!((c.com - vec3(&g["com"])).norm() < 1e-12);
    let diag = vec3(&g["I_com"]);
    assert!((c.inertia - Matrix3::from_diagonal(&diag)).amax() < 1e-12);
}

fn genus(m: &TriMesh) -> i64 {
    let edges: HashSet<(u32, u32)> = m
        .triangles()
        .iter()
        .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
        .map(|(a, b)| (a.min(b), a.max(b)))
        .collect();
    let chi = m.vertices().len() as i64 - edges.len() as i64 + m.triangles().len() as i64;
    (2 - chi) / 2
}

#[test]
fn cube_minus_ball_matches_manifold3d() {
    let g = &golden()["csg_cube1_minus_ball0.65"];
    let exact = f(&g["exact_volume"]);
    let mut last = f64::INFINITY;
    for seg in [32u32, 64, 128, 256] {
        let r = &g["manifold3d"][format!("seg{seg}")];
        let tree = CsgNode::op(
            CsgOp::Difference,
            vec![
                CsgNode::primitive(Primitive::Box {
                    size: Vector3::new(1.0, 1.0, 1.0),
                }),
                CsgNode::primitive(Primitive::Sphere {
                    radius: 0.65,
                    segments: seg,
                }),
            ],
        );
        let mesh = tree.evaluate().unwrap();
        assert!(validate(&mesh).is_valid(), "seg {seg}");
        let v = MassProperties::of_mesh(&mesh, 1.0).volume;
        assert!((v - f(&r["volume"])).abs() < 1e-9, "seg {seg}: {v}");
        assert_eq!(mesh.triangles().len() as u64, r["tris"].as_u64().unwrap());
        assert_eq!(genus(&mesh), r["genus"].as_i64().unwrap());
        assert!(
            v > exact && v < last,
            "converges to the exact volume from above"
        );
        last = v;
    }
}

#[test]
fn offset_cubes_union_and_intersection_are_exact() {
    let g = &golden()["csg_two_unit_cubes_offset_0.5"];
    let unit = || {
        CsgNode::primitive(Primitive::Box {
            size: Vector3::new(1.0, 1.0, 1.0),
        })
    };
    let shifted = || unit().placed(Matrix4::new_translation(&Vector3::new(0.5, 0.5, 0.5)));
    for (op, key) in [
        (CsgOp::Union, "union_volume"),
        (CsgOp::Intersection, "intersection_volume"),
    ] {
        let mesh = CsgNode::op(op, vec![unit(), shifted()]).evaluate().unwrap();
        assert!(validate(&mesh).is_valid());
        let v = MassProperties::of_mesh(&mesh, 1.0).volume;
        assert!((v - f(&g[key])).abs() < 1e-12, "{key}: {v}");
    }
}
