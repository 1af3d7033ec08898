//! Fixed-step sampling as a plot or a simulator would read it, pinned by a snapshot, and the
//! Cartesian planner trait.

use irl_trajectory::{
    AxisLimits, CartesianLimits, CartesianMotionPlanner, CartesianPath, LinePlanner, PathTiming,
    ProfileKind, PtpPlanner, Trajectory,
};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, dvector};

#[test]
fn jerk_limited_profile_sampled_every_100_ms() {
    // The golden 0 → 1 case (vmax 1, amax 2, jmax 10): 1.7 s.
    let t = PtpPlanner::new(ProfileKind::JerkLimited)
        .plan_joint(
            &dvector![0.0],
            &dvector![1.0],
            &[AxisLimits::new(1.0, 2.0, 10.0)],
        )
        .unwrap();
    let mut table = String::from("t        q          qd         qdd        qddd\n");
    for (time, s) in t.sample_fixed_step(0.1) {
        table.push_str(&format!(
            "{time:<8.3} {:<10.6} {:<10.6} {:<10.6} {:.6}\n",
            s.position[0], s.velocity[0], s.acceleration[0], s.jerk[0]
        ));
    }
    insta::assert_snapshot!(table);
}

#[test]
fn a_line_of_given_duration_through_the_planner_trait() {
    let limits = CartesianLimits::uniform(1.0, 2.0, 20.0);
    let start = Isometry3::identity();
    let goal = Isometry3::from_parts(
        Translation3::new(0.3, 0.4, 0.0),
        UnitQuaternion::from_euler_angles(0.0, 0.0, 0.2),
    );
    let planner: &dyn CartesianMotionPlanner = &LinePlanner {
        kind: ProfileKind::Trapezoidal,
    };
    let fastest = planner.plan(&start, &goal, &limits).unwrap();
    let slow = CartesianPath::line(
        &start,
        &goal,
        PathTiming::Duration(ProfileKind::Trapezoidal, 2.0),
        &limits,
    )
    .unwrap();
    assert!(fastest.duration() < 2.0);
    assert!((slow.duration() - 2.0).abs() < 1e-12);
    let (a, b) = (fastest.end_state(), slow.end_state());
    assert!((a.pose.translation.vector - b.pose.translation.vector).norm() < 1e-12);
    assert!(a.pose.rotation.angle_to(&b.pose.rotation) < 1e-12);
    let too_fast = CartesianPath::line(
        &start,
        &goal,
        PathTiming::Duration(ProfileKind::Trapezoidal, 0.1),
        &limits,
    );
    assert!(too_fast.is_err());
}
