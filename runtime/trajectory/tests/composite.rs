//! Composite trajectories: every kind of transition, reuse, Cartesian blending.

use std::sync::Arc;

use irl_trajectory::composite::cartesian_limit_check;
use irl_trajectory::{
    AxisLimits, Blend, CartesianLimits, CartesianPath, CompositeBuilder, Continuity, JointState,
    JointTrajectory, PathTiming, Placement, PoseState, ProfileKind, PtpPlanner, Segment,
    Trajectory, TransitionKind, joint,
};
use nalgebra::{DVector, Isometry3, Translation3, UnitQuaternion, Vector3, dvector};

fn ptp(from: DVector<f64>, to: DVector<f64>, kind: ProfileKind) -> Segment<JointState> {
    let l = AxisLimits::new(
        1.0,
        2.0,
        if kind == ProfileKind::JerkLimited {
            10.0
        } else {
            f64::INFINITY
        },
    );
    Arc::new(
        PtpPlanner::new(kind)
            .plan_joint(&from, &to, &vec![l; from.len()])
            .unwrap(),
    )
}

#[test]
fn stop_overlap_and_their_continuity() {
    let a = ptp(
        dvector![0.0, 0.0],
        dvector![1.0, 0.0],
        ProfileKind::JerkLimited,
    );
    let b = ptp(
        dvector![1.0, 0.0],
        dvector![1.0, 1.0],
        ProfileKind::JerkLimited,
    );
    let stop = CompositeBuilder::new()
        .push(a.clone(), Placement::AsGiven, Blend::Auto)
        .push(b.clone(), Placement::AsGiven, Blend::Auto)
        .build()
        .unwrap();
    assert_eq!(stop.transitions()[0].kind, TransitionKind::Stop);
    assert_eq!(stop.transitions()[0].continuity, Continuity::C2);
    assert!((stop.duration() - 3.4).abs() < 1e-9);

    let blended = CompositeBuilder::new()
        .push(a, Placement::AsGiven, Blend::Auto)
        .push(b, Placement::AsGiven, Blend::Time(0.5))
        .build()
        .unwrap();
    let r = blended.transitions()[0];
    assert_eq!(r.kind, TransitionKind::Overlap { overlap: 0.5 });
    assert_eq!(r.continuity, Continuity::C2);
    assert!((blended.duration() - 2.9).abs() < 1e-9);
    // The corner is cut: halfway through the overlap neither axis is at its corner value.
    let mid = blended.sample(1.45);
    assert!(mid.position[0] < 1.0 && mid.position[1] > 0.0);
    assert!((blended.end_state().position - dvector![1.0, 1.0]).amax() < 1e-12);
}

#[test]
fn trapezoidal_overlap_is_c1() {
    let a = ptp(dvector![0.0], dvector![1.0], ProfileKind::Trapezoidal);
    let b = ptp(dvector![1.0], dvector![3.0], ProfileKind::Trapezoidal);
    let c = CompositeBuilder::new()
        .push(a, Placement::AsGiven, Blend::Auto)
        .push(b, Placement::AsGiven, Blend::Distance(0.2))
        .build()
        .unwrap();
    let r = c.transitions()[0];
    assert!(matches!(r.kind, TransitionKind::Overlap { .. }));
    assert_eq!(r.continuity, Continuity::C1);
}

#[test]
fn velocity_jump_is_bridged_and_c2() {
    // Constant-velocity segments jump in velocity at their ends; Auto replaces the corner.
    let a = ptp(dvector![0.0], dvector![1.0], ProfileKind::ConstantVelocity);
    let b = ptp(dvector![1.0], dvector![0.0], ProfileKind::ConstantVelocity);
    let c = CompositeBuilder::new()
        .push(a, Placement::AsGiven, Blend::Auto)
        .push(b, Placement::AsGiven, Blend::Auto)
        .build()
        .unwrap();
    let r = c.transitions()[0];
    assert!(matches!(r.kind, TransitionKind::TrimAndBridge { .. }));
    assert_eq!(r.continuity, Continuity::C2);
    let (t0, t1) = r.region;
    for t in [t0, t1] {
        let (l, rr) = (c.sample(t - 1e-9), c.sample(t + 1e-9));
        assert!((&l.velocity - &rr.velocity).amax() < 1e-6);
    }
}

#[test]
fn separated_segments_need_a_bridge_time() {
    let a = ptp(dvector![0.0], dvector![1.0], ProfileKind::JerkLimited);
    let b = ptp(dvector![2.0], dvector![3.0], ProfileKind::JerkLimited);
    let err = CompositeBuilder::new()
        .push(a.clone(), Placement::AsGiven, Blend::Auto)
        .push(b.clone(), Placement::AsGiven, Blend::Auto)
        .build();
    assert!(err.is_err());
    let c = CompositeBuilder::new()
        .push(a, Placement::AsGiven, Blend::Auto)
        .push(b, Placement::AsGiven, Blend::Time(2.0))
        .build()
        .unwrap();
    let r = c.transitions()[0];
    assert_eq!(r.kind, TransitionKind::Bridge { duration: 2.0 });
    assert_eq!(r.continuity, Continuity::C2);
    assert!((c.sample(1.7 + 2.0).position[0] - 2.0).abs() < 1e-12);
}

#[test]
fn a_reused_segment_is_attached_where_the_previous_one_ends() {
    let step = ptp(
        dvector![0.0, 0.0],
        dvector![0.5, 0.25],
        ProfileKind::JerkLimited,
    );
    let mut builder = CompositeBuilder::new();
    for k in 0..4 {
        builder = builder.push(
            step.clone(),
            Placement::Attached,
            if k == 0 {
                Blend::Auto
            } else {
                Blend::Time(0.2)
            },
        );
    }
    let c = builder.build().unwrap();
    assert!((c.end_state().position - dvector![2.0, 1.0]).amax() < 1e-12);
    assert!(
        c.transitions()
            .iter()
            .all(|r| r.continuity == Continuity::C2)
    );
}

#[test]
fn via_point_segment_joins_directly() {
    let pts = [
        joint::ViaPoint::new(dvector![0.0]),
        joint::ViaPoint::with_velocity(dvector![1.0], dvector![0.5]),
    ];
    let a: Segment<JointState> =
        Arc::new(joint::via_points(&pts, joint::ViaTiming::Durations(&[2.0])).unwrap());
    // b starts at 1.0 with velocity 0.5 and acceleration equal to a's end acceleration.
    let a_end = a.end_state();
    let b: Segment<JointState> = Arc::new(
        JointTrajectory::quintic(
            &dvector![1.0],
            &dvector![0.5],
            &a_end.acceleration,
            &dvector![2.0],
            &dvector![0.0],
            &dvector![0.0],
            2.0,
        )
        .unwrap(),
    );
    let c = CompositeBuilder::new()
        .push(a, Placement::AsGiven, Blend::Auto)
        .push(b, Placement::AsGiven, Blend::Auto)
        .build()
        .unwrap();
    assert_eq!(c.transitions()[0].kind, TransitionKind::Join);
    assert_eq!(c.transitions()[0].continuity, Continuity::C2);
}

fn pose(x: f64, y: f64, rz: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(x, y, 0.0),
        UnitQuaternion::from_euler_angles(0.0, 0.0, rz),
    )
}

fn corner(
    segment_limits: &CartesianLimits,
    check: CartesianLimits,
    blend: Blend,
) -> irl_trajectory::Composite<PoseState> {
    let timing = PathTiming::Fastest(ProfileKind::JerkLimited);
    let a: Segment<PoseState> = Arc::new(
        CartesianPath::line(
            &pose(0.0, 0.0, 0.0),
            &pose(1.0, 0.0, 0.5),
            timing,
            segment_limits,
        )
        .unwrap(),
    );
    let b: Segment<PoseState> = Arc::new(
        CartesianPath::line(
            &pose(1.0, 0.0, 0.5),
            &pose(1.0, 1.0, 1.0),
            timing,
            segment_limits,
        )
        .unwrap(),
    );
    CompositeBuilder::new()
        .with_limit_check(cartesian_limit_check(check, 1e-9))
        .push(a, Placement::AsGiven, Blend::Auto)
        .push(b, Placement::AsGiven, blend)
        .build()
        .unwrap()
}

#[test]
fn cartesian_corner_blend_keeps_limits_and_orientation() {
    let limits = CartesianLimits::uniform(0.5, 2.0, 20.0);
    // Segments planned with half the acceleration and jerk leave room for the superposition
    // at a right-angle corner (|a_A + a_B| ≤ |a_A| + |a_B|).
    let half = CartesianLimits {
        acceleration: 1.0,
        jerk: 10.0,
        angular_acceleration: 1.0,
        angular_jerk: 10.0,
        ..limits
    };
    // 0.1 m is inside the braking phase (0.15 m), so the speeds do not add up past the limit.
    let c = corner(&half, limits, Blend::Distance(0.1));
    let r = c.transitions()[0];
    assert!(matches!(r.kind, TransitionKind::Overlap { .. }), "{r:?}");
    assert!(!r.shortened);
    assert_eq!(r.continuity, Continuity::C2);
    for k in 0..=2000 {
        let s = c.sample(c.duration() * k as f64 / 2000.0);
        assert!(limits.admits(&s, 1e-9), "{s:?}");
    }
    let end = c.end_state();
    assert!((end.pose.translation.vector - Vector3::new(1.0, 1.0, 0.0)).norm() < 1e-12);
    assert!(
        end.pose
            .rotation
            .angle_to(&UnitQuaternion::from_euler_angles(0.0, 0.0, 1.0))
            < 1e-12
    );
    // The superposed angular velocity is the derivative of the superposed orientation.
    let (t, h) = (r.region.0 + 0.5 * (r.region.1 - r.region.0), 1e-6);
    let (q0, q1) = (c.sample(t - h).pose.rotation, c.sample(t + h).pose.rotation);
    let omega_fd = (q1 * q0.inverse()).scaled_axis() / (2.0 * h);
    assert!((omega_fd - c.sample(t).angular_velocity).norm() < 1e-6);
    let (w0, w1) = (
        c.sample(t - h).angular_velocity,
        c.sample(t + h).angular_velocity,
    );
    assert!(((w1 - w0) / (2.0 * h) - c.sample(t).angular_acceleration).norm() < 1e-5);
}

#[test]
fn a_blend_that_would_break_the_limits_is_shortened() {
    // Segments at full acceleration: at a right angle any overlap of their braking and
    // accelerating phases exceeds the acceleration limit, so the blend shrinks to a stop.
    let limits = CartesianLimits::uniform(0.5, 2.0, 20.0);
    let c = corner(&limits, limits, Blend::Distance(0.2));
    let r = c.transitions()[0];
    assert!(r.shortened);
    for k in 0..=2000 {
        assert!(limits.admits(&c.sample(c.duration() * k as f64 / 2000.0), 1e-9));
    }
}

#[test]
fn fixed_step_sampling_covers_the_whole_motion() {
    let a = ptp(dvector![0.0], dvector![1.0], ProfileKind::JerkLimited);
    let samples = a.sample_fixed_step(0.25);
    assert_eq!(samples.len(), 8); // 0, 0.25, …, 1.5, then 1.7
    assert!((samples.last().map_or(0.0, |s| s.0) - 1.7).abs() < 1e-12);
    assert!(a.sample_fixed_step(0.0).is_empty());
    assert!(a.sample_fixed_step(f64::NAN).is_empty());
}

#[test]
fn moving_cartesian_junction_is_bridged_c2_with_rotation() {
    use nalgebra::Point3;
    let q = |rz: f64| UnitQuaternion::from_euler_angles(0.0, 0.0, rz);
    let corner = Point3::new(1.0, 0.0, 0.0);
    // Two Bézier curves meeting at a corner with a velocity jump, rotating throughout.
    let a: Segment<PoseState> = Arc::new(
        CartesianPath::bezier_with_velocities(
            &Point3::origin(),
            &Vector3::new(0.5, 0.0, 0.0),
            &corner,
            &Vector3::new(0.5, 0.0, 0.0),
            (0.0, 2.0),
            (q(0.0), q(0.6)),
        )
        .unwrap(),
    );
    let b: Segment<PoseState> = Arc::new(
        CartesianPath::bezier_with_velocities(
            &corner,
            &Vector3::new(0.0, 0.5, 0.0),
            &Point3::new(1.0, 1.0, 0.0),
            &Vector3::zeros(),
            (0.0, 2.0),
            (q(0.6), q(1.2)),
        )
        .unwrap(),
    );
    let c = CompositeBuilder::new()
        .push(a, Placement::AsGiven, Blend::Auto)
        .push(b, Placement::AsGiven, Blend::Time(0.6))
        .build()
        .unwrap();
    let r = c.transitions()[0];
    assert_eq!(r.kind, TransitionKind::TrimAndBridge { duration: 0.6 });
    assert_eq!(r.continuity, Continuity::C2);
    for t in [r.region.0, r.region.1] {
        let (l, rr) = (c.sample(t - 1e-8), c.sample(t + 1e-8));
        assert!((l.linear_velocity - rr.linear_velocity).norm() < 1e-6);
        assert!((l.angular_velocity - rr.angular_velocity).norm() < 1e-6);
        assert!((l.linear_acceleration - rr.linear_acceleration).norm() < 1e-6);
        assert!((l.angular_acceleration - rr.angular_acceleration).norm() < 1e-5);
    }
    assert!(c.end_state().pose.rotation.angle_to(&q(1.2)) < 1e-12);
}

#[test]
fn a_reused_cartesian_segment_is_moved_rigidly() {
    let limits = CartesianLimits::uniform(0.5, 1.0, 10.0);
    let step: Segment<PoseState> = Arc::new(
        CartesianPath::line(
            &pose(0.0, 0.0, 0.0),
            &pose(0.2, 0.0, 0.3),
            PathTiming::Fastest(ProfileKind::JerkLimited),
            &limits,
        )
        .unwrap(),
    );
    let mut builder = CompositeBuilder::new();
    for k in 0..3 {
        builder = builder.push(
            step.clone(),
            Placement::Attached,
            if k == 0 {
                Blend::Auto
            } else {
                Blend::Time(0.3)
            },
        );
    }
    let c = builder.build().unwrap();
    // Each step moves 0.2 along the tool's current x and turns 0.3 rad about z.
    let expected =
        pose(0.0, 0.0, 0.0) * pose(0.2, 0.0, 0.3) * pose(0.2, 0.0, 0.3) * pose(0.2, 0.0, 0.3);
    let end = c.end_state().pose;
    assert!((end.translation.vector - expected.translation.vector).norm() < 1e-12);
    assert!(end.rotation.angle_to(&expected.rotation) < 1e-12);
}
