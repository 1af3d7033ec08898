//! Tests against the reference numbers in `tests/data/trajectories.json` (a copy of the
//! `trajectories` key of the project's golden data: roboticstoolbox-python `jtraj` and
//! `trapezoidal`, ruckig 0.19.4 and spatialmath), with the tolerances given there.

use irl_trajectory::{
    AxisLimits, JointTrajectory, ProfileKind, PtpPlanner, Synchronization, Trajectory, profile,
    slerp,
};
use nalgebra::{UnitQuaternion, dvector};
use serde_json::Value;

fn golden() -> Value {
    let text = include_str!("data/trajectories.json");
    serde_json::from_str(text).unwrap_or(Value::Null)
}

fn num(v: &Value, path: &[&str]) -> f64 {
    let mut cur = v;
    for key in path {
        cur = &cur[*key];
    }
    cur.as_f64().unwrap_or(f64::NAN)
}

/// Peak |velocity| and |acceleration| on the 101-point grid RTB used, plus s(0.25).
fn grid_peaks(t: &JointTrajectory) -> (f64, f64, f64) {
    let mut v: f64 = 0.0;
    let mut a: f64 = 0.0;
    for k in 0..=100 {
        let s = t.sample(k as f64 / 100.0);
        v = v.max(s.velocity[0].abs());
        a = a.max(s.acceleration[0].abs());
    }
    (v, a, t.sample(0.25).position[0])
}

#[test]
fn quintic_peaks_match_rtb_jtraj() {
    let g = golden();
    let z = dvector![0.0];
    let t = JointTrajectory::quintic(&z, &z, &z, &dvector![1.0], &z, &z, 1.0).unwrap();
    let (v, a, s) = grid_peaks(&t);
    // On RTB's grid: peak_v exactly 1.875 (at t = 0.5), peak_a the grid maximum.
    assert!((v - num(&g, &["quintic_0to1_T1", "peak_v"])).abs() < 1e-12);
    assert!(
        (a - num(&g, &["quintic_0to1_T1", "peak_a"])).abs() < 1e-9,
        "{a}"
    );
    assert!((s - num(&g, &["quintic_0to1_T1", "s_at_0_25"])).abs() < 1e-15);
    // Exact peaks of the continuous polynomial: 15/8 and 10/√3.
    let (pv, pa, _) = t.peaks()[0];
    assert!((pv - num(&g, &["quintic_0to1_T1", "analytic_peak_v"])).abs() < 1e-12);
    assert!((pa - num(&g, &["quintic_0to1_T1", "analytic_peak_a"])).abs() < 1e-10);
}

#[test]
fn trapezoid_matches_rtb_default() {
    let g = golden();
    // RTB's default cruise V = 1.5·Δ/T over T = 1 gives a blend of 1/3 s at a = 4.5.
    let m = profile::plan_with_duration(
        ProfileKind::Trapezoidal,
        0.0,
        1.0,
        AxisLimits::new(10.0, 4.5, f64::INFINITY),
        1.0,
    )
    .unwrap();
    let t = JointTrajectory::from_axes(vec![m], ProfileKind::Trapezoidal.continuity());
    let (v, a, s) = grid_peaks(&t);
    let key = "trapezoidal_rtb_default_0to1_T1";
    assert!((v - num(&g, &[key, "peak_v"])).abs() < 1e-12, "{v}");
    assert!((a - num(&g, &[key, "peak_a"])).abs() < 1e-12, "{a}");
    assert!((s - num(&g, &[key, "s_at_0_25"])).abs() < 1e-12, "{s}");
}

#[test]
fn jerk_limited_durations_match_ruckig_to_1e_8() {
    let g = golden();
    let cases = [
        ("0->1 v1 a2 j10", 1.0, AxisLimits::new(1.0, 2.0, 10.0)),
        (
            "0->0.1 v1 a2 j10 (no cruise)",
            0.1,
            AxisLimits::new(1.0, 2.0, 10.0),
        ),
        ("0->10 v1 a1 j1", 10.0, AxisLimits::new(1.0, 1.0, 1.0)),
    ];
    for (key, goal, limits) in cases {
        let expected = num(&g, &["ruckig_rest_to_rest", key]);
        let m = profile::plan_time_optimal(ProfileKind::JerkLimited, 0.0, goal, limits).unwrap();
        assert!(
            (m.duration() - expected).abs() < 1e-8,
            "{key}: {} vs {expected}",
            m.duration()
        );
        let end = m.end_state();
        assert!(
            (end.position - goal).abs() < 1e-8
                && end.velocity.abs() < 1e-8
                && end.acceleration.abs() < 1e-12
        );
    }
}

#[test]
fn multi_axis_jerk_limited_is_synchronised() {
    // Axis 0 is the golden 1.7 s case; axes 1 and 2 are faster alone and are stretched.
    let limits = [
        AxisLimits::new(1.0, 2.0, 10.0),
        AxisLimits::new(1.0, 2.0, 10.0),
        AxisLimits::new(3.0, 5.0, 50.0),
    ];
    let t = PtpPlanner::new(ProfileKind::JerkLimited)
        .plan_joint(&dvector![0.0, 0.0, 0.0], &dvector![1.0, 0.1, -2.0], &limits)
        .unwrap();
    assert!((t.duration() - 1.7).abs() < 1e-8);
    for (i, axis) in t.axes().iter().enumerate() {
        assert!(
            (axis.duration() - 1.7).abs() < 1e-8,
            "axis {i} ends at {}",
            axis.duration()
        );
    }
    assert!(t.within_limits(&limits, 1e-9));
    let e = t.end_state();
    assert!((e.position - dvector![1.0, 0.1, -2.0]).amax() < 1e-9);
    assert!(e.velocity.amax() < 1e-9);
    let unsynchronised = PtpPlanner {
        kind: ProfileKind::JerkLimited,
        synchronization: Synchronization::None,
    }
    .plan_joint(&dvector![0.0, 0.0, 0.0], &dvector![1.0, 0.1, -2.0], &limits)
    .unwrap();
    assert!((unsynchronised.axes()[1].duration() - 0.6839903786706788).abs() < 1e-8);
}

#[test]
fn slerp_halfway_matches_spatialmath() {
    let g = golden();
    let q = slerp(
        &UnitQuaternion::identity(),
        &UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_2),
        0.5,
    );
    let expected: Vec<f64> = g["slerp_Rz90_half"]["q_wxyz"]
        .as_array()
        .map(|a| a.iter().map(|x| x.as_f64().unwrap_or(f64::NAN)).collect())
        .unwrap_or_default();
    assert_eq!(expected.len(), 4);
    let got = [q.w, q.i, q.j, q.k];
    for (a, b) in got.iter().zip(&expected) {
        assert!((a - b).abs() < 1e-12, "{got:?} vs {expected:?}");
    }
}
