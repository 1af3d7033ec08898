//! Property tests: a mesh moved or rotated keeps its mass and transforms its inertia as
//! the parallel-axis theorem says; CSG identities hold on volumes.

use irl_geometry::MassProperties;
use irl_geometry::mass::skew;
use irl_geometry::primitives;
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;

fn isometry() -> impl Strategy<Value = Isometry3<f64>> {
    (
        prop::array::uniform3(-5.0f64..5.0),
        prop::array::uniform3(-std::f64::consts::PI..std::f64::consts::PI),
    )
        .prop_map(|(t, r)| {
            Isometry3::from_parts(
                Translation3::new(t[0], t[1], t[2]),
                UnitQuaternion::from_euler_angles(r[0], r[1], r[2]),
            )
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn moved_mesh_keeps_mass_and_rotates_inertia(iso in isometry(), density in 0.5f64..9000.0) {
        let mesh = primitives::torus(1.0, 0.3, 24, 12).unwrap();
        let here = MassProperties::of_mesh(&mesh, density);
        let moved_mesh = mesh.transformed(&iso.to_homogeneous());
        let there = MassProperties::of_mesh(&moved_mesh, density);
        let predicted = here.transformed(&iso);
        let scale = here.inertia.amax();
        prop_assert!((there.mass - here.mass).abs() <= 1e-12 * here.mass);
        prop_assert!((there.com - predicted.com).norm() <= 1e-12 * 10.0);
        prop_assert!((there.inertia - predicted.inertia).amax() <= 1e-11 * scale);
        // Parallel axis: about the origin = about the COM + m·(|d|²E − d·dᵀ).
        let d = there.com;
        let about_origin = there.inertia + there.mass * (Matrix3::identity() * d.norm_squared() - d * d.transpose());
        prop_assert!((there.inertia_about(&Vector3::zeros()) - about_origin).amax() <= 1e-10 * about_origin.amax());
        prop_assert!((about_origin - (there.inertia - there.mass * skew(&d) * skew(&d))).amax() <= 1e-10 * about_origin.amax());
    }

    #[test]
    fn split_box_recombines_to_the_whole(cut in 0.1f64..0.9, iso in isometry()) {
        // A 1×1×1 box cut at x = cut into two boxes, each placed in its own frame.
        let left = MassProperties::of_mesh(&primitives::cuboid(Vector3::new(cut, 1.0, 1.0)).unwrap(), 3.0)
            .transformed(&(iso * Isometry3::translation(cut / 2.0 - 0.5, 0.0, 0.0)));
        let right = MassProperties::of_mesh(&primitives::cuboid(Vector3::new(1.0 - cut, 1.0, 1.0)).unwrap(), 3.0)
            .transformed(&(iso * Isometry3::translation(cut / 2.0, 0.0, 0.0)));
        let whole = MassProperties::of_mesh(&primitives::cuboid(Vector3::new(1.0, 1.0, 1.0)).unwrap(), 3.0)
            .transformed(&iso);
        let c = MassProperties::combine(&[left, right]);
        prop_assert!((c.mass - whole.mass).abs() < 1e-12);
        prop_assert!((c.com - whole.com).norm() < 1e-12);
        prop_assert!((c.inertia - whole.inertia).amax() < 1e-12);
    }
}
