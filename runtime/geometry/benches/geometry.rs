//! Criterion benchmarks, named `algorithm/case`. The reference numbers (trimesh,
//! manifold3d) come from benches/reference/geometry_reference.py on the same machine;
//! docs/performance.md has both side by side.

use criterion::{Criterion, criterion_group, criterion_main};
use irl_geometry::csg::{CsgNode, CsgOp};
use irl_geometry::primitives::{self, Primitive};
use irl_geometry::validate::validate;
use irl_geometry::{MassProperties, io};
use nalgebra::{Matrix4, Vector3};
use std::hint::black_box;
use std::time::Duration;

/// Segments giving a Manifold-style sphere of 8·354² = 1 002 528 triangles.
const MILLION_SEGMENTS: u32 = 4 * 354;

fn mass_properties(c: &mut Criterion) {
    let small = primitives::icosphere(1.0, 4).unwrap();
    c.bench_function("mass_properties/icosphere_5120", |b| {
        b.iter(|| MassProperties::of_mesh(black_box(&small), 1.0))
    });
    let big = primitives::sphere(1.0, MILLION_SEGMENTS).unwrap();
    c.bench_function("mass_properties/sphere_1m", |b| {
        b.iter(|| MassProperties::of_mesh(black_box(&big), 1.0))
    });
    c.bench_function("validate/sphere_1m", |b| {
        b.iter(|| validate(black_box(&big)))
    });
    let stl = io::write_stl(&big);
    c.bench_function("stl_read/sphere_1m", |b| {
        b.iter(|| io::read_stl(black_box(&stl)))
    });
}

fn csg(c: &mut Criterion) {
    // Two 32 768-triangle spheres (Manifold's tessellation at 256 segments), offset by
    // half a radius: the manifold3d anchor case.
    let sphere = || {
        CsgNode::primitive(Primitive::Sphere {
            radius: 1.0,
            segments: 256,
        })
    };
    let union = CsgNode::op(
        CsgOp::Union,
        vec![
            sphere(),
            sphere().placed(Matrix4::new_translation(&Vector3::new(0.5, 0.0, 0.0))),
        ],
    );
    c.bench_function("csg/union_two_spheres_32k", |b| {
        b.iter(|| black_box(&union).evaluate())
    });
    let cube_minus_ball = CsgNode::op(
        CsgOp::Difference,
        vec![
            CsgNode::primitive(Primitive::Box {
                size: Vector3::new(1.0, 1.0, 1.0),
            }),
            CsgNode::primitive(Primitive::Sphere {
                radius: 0.65,
                segments: 128,
            }),
        ],
    );
    c.bench_function("csg/cube_minus_ball_128", |b| {
        b.iter(|| black_box(&cube_minus_ball).evaluate())
    });
}

fn config() -> Criterion {
    Criterion::default()
        .measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_secs(1))
        .sample_size(10)
}

criterion_group! { name = benches; config = config(); targets = mass_properties, csg }
criterion_main!(benches);
