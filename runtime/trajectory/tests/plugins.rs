//! The extension points: a user-written planner and a user-written trajectory used in place
//! of the built-in ones, blended with built-in segments.

use std::sync::Arc;

use irl_trajectory::{
    AxisLimits, Blend, CompositeBuilder, Continuity, JointMotionPlanner, JointState, Placement,
    ProfileKind, PtpPlanner, Segment, Trajectory, TrajectoryError,
};
use nalgebra::{DVector, dvector};

/// A user's trajectory: a cosine (harmonic) rest-to-rest motion of fixed duration.
#[derive(Debug)]
struct Harmonic {
    start: DVector<f64>,
    goal: DVector<f64>,
    duration: f64,
}

impl Trajectory for Harmonic {
    type State = JointState;
    fn duration(&self) -> f64 {
        self.duration
    }
    fn sample(&self, t: f64) -> JointState {
        let d = &self.goal - &self.start;
        if t.is_nan() || t <= 0.0 {
            return JointState::rest(self.start.clone());
        }
        if t >= self.duration {
            return JointState::rest(self.goal.clone());
        }
        let w = std::f64::consts::PI / self.duration;
        let (s, c) = (w * t).sin_cos();
        JointState {
            position: &self.start + &d * (0.5 * (1.0 - c)),
            velocity: &d * (0.5 * w * s),
            acceleration: &d * (0.5 * w * w * c),
            jerk: &d * (-0.5 * w * w * w * s),
        }
    }
    fn end_state(&self) -> JointState {
        // The acceleration does not vanish at the ends of a harmonic motion.
        let w = std::f64::consts::PI / self.duration;
        let mut s = JointState::rest(self.goal.clone());
        s.acceleration = (&self.goal - &self.start) * (-0.5 * w * w);
        s
    }
    fn start_state(&self) -> JointState {
        let w = std::f64::consts::PI / self.duration;
        let mut s = JointState::rest(self.start.clone());
        s.acceleration = (&self.goal - &self.start) * (0.5 * w * w);
        s
    }
    fn interior_continuity(&self) -> Continuity {
        Continuity::C2
    }
}

/// A user's planner: harmonic motion timed so that no axis exceeds its velocity limit.
#[derive(Debug)]
struct HarmonicPlanner;

impl JointMotionPlanner for HarmonicPlanner {
    fn plan(
        &self,
        start: &DVector<f64>,
        goal: &DVector<f64>,
        limits: &[AxisLimits],
    ) -> Result<Box<dyn Trajectory<State = JointState>>, TrajectoryError> {
        // Peak velocity of the harmonic motion: π·Δ/(2T).
        let t = (0..start.len())
            .map(|i| std::f64::consts::FRAC_PI_2 * (goal[i] - start[i]).abs() / limits[i].velocity)
            .fold(1e-3, f64::max);
        Ok(Box::new(Harmonic {
            start: start.clone(),
            goal: goal.clone(),
            duration: t,
        }))
    }
}

fn plan_all(planner: &dyn JointMotionPlanner) -> Vec<Segment<JointState>> {
    let limits = [AxisLimits::new(1.0, 4.0, 40.0); 2];
    let points = [dvector![0.0, 0.0], dvector![1.0, 0.5], dvector![0.0, 1.0]];
    points
        .windows(2)
        .map(|w| Arc::from(planner.plan(&w[0], &w[1], &limits).unwrap()))
        .collect()
}

#[test]
fn user_planner_segments_blend_with_built_in_ones() {
    let user = plan_all(&HarmonicPlanner);
    let built_in = plan_all(&PtpPlanner::new(ProfileKind::JerkLimited));
    let c = CompositeBuilder::new()
        .push(user[0].clone(), Placement::AsGiven, Blend::Auto)
        .push(built_in[1].clone(), Placement::AsGiven, Blend::Time(0.3))
        .build()
        .unwrap();
    let r = c.transitions()[0];
    // The harmonic motion ends at rest with a non-zero acceleration: the overlap is C1.
    assert_eq!(r.continuity, Continuity::C1);
    assert!((c.end_state().position - dvector![0.0, 1.0]).amax() < 1e-12);
    let stop = CompositeBuilder::new()
        .push(built_in[0].clone(), Placement::AsGiven, Blend::Auto)
        .push(user[1].clone(), Placement::AsGiven, Blend::Auto)
        .build()
        .unwrap();
    assert_eq!(stop.transitions()[0].continuity, Continuity::C1);
}
