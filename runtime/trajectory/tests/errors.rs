//! The messages of the typed errors, as a user sees them.

use irl_trajectory::{
    AxisLimits, CartesianLimits, CartesianPath, PathTiming, ProfileKind, PtpPlanner, ViaPoint,
    ViaTiming, joint, profile,
};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, dvector};

fn message<T: std::fmt::Debug>(r: irl_trajectory::Result<T>) -> String {
    match r {
        Ok(v) => format!("unexpectedly Ok: {v:?}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn error_messages() {
    let l = AxisLimits::new(1.0, 2.0, 10.0);
    let lines = [
        message(PtpPlanner::new(ProfileKind::JerkLimited).plan_joint(
            &dvector![0.0, 0.0],
            &dvector![1.0, 1.0],
            &[l, AxisLimits::new(1.0, 2.0, f64::INFINITY)],
        )),
        message(profile::plan_with_duration(
            ProfileKind::JerkLimited,
            0.0,
            1.0,
            l,
            1.0,
        )),
        message(profile::plan_time_optimal(
            ProfileKind::Trapezoidal,
            0.0,
            f64::NAN,
            l,
        )),
        message(PtpPlanner::default().plan_joint(&dvector![0.0, 0.0], &dvector![1.0], &[l, l])),
        message(joint::via_points(
            &[
                ViaPoint::new(dvector![0.0]),
                ViaPoint::with_velocity(dvector![1.0], dvector![5.0]),
                ViaPoint::new(dvector![0.0]),
            ],
            ViaTiming::WithinLimits(&[l]),
        )),
        message(CartesianPath::arc_through(
            &Isometry3::identity(),
            &Point3::new(1.0, 0.0, 0.0),
            &Isometry3::from_parts(Translation3::new(2.0, 0.0, 0.0), UnitQuaternion::identity()),
            PathTiming::Fastest(ProfileKind::Trapezoidal),
            &CartesianLimits::uniform(1.0, 1.0, 1.0),
        )),
        message(CartesianPath::cubic_spline(
            &[Point3::origin(), Point3::new(1.0, 0.0, 0.0)],
            &[0.0, 0.0],
            irl_trajectory::SplineEnds::Natural,
            (UnitQuaternion::identity(), UnitQuaternion::identity()),
        )),
    ];
    insta::assert_snapshot!(lines.join("\n"));
}
