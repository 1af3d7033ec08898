//! Benchmarks of trajectory computation, named `algorithm/case`. The jerk-limited cases are
//! the same 1024 pseudo-random rest-to-rest problems that `benches/reference/ruckig_bench.py`
//! gives to ruckig (same generator, same seed), so the two are compared per call.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use irl_trajectory::{AxisLimits, JointTrajectory, ProfileKind, PtpPlanner, Trajectory, profile};
use nalgebra::DVector;

/// 64-bit linear congruential generator (Knuth's MMIX constants), mirrored in the Python
/// script so that both sides plan the same motions.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

struct Case {
    start: DVector<f64>,
    goal: DVector<f64>,
    limits: Vec<AxisLimits>,
}

/// Cases: positions in [-3, 3], vmax in [0.5, 3], amax in [1, 10], jmax in [5, 100].
fn cases(dof: usize, count: usize) -> Vec<Case> {
    let mut rng = Lcg(42);
    (0..count)
        .map(|_| {
            let mut start = DVector::zeros(dof);
            let mut goal = DVector::zeros(dof);
            let mut limits = Vec::with_capacity(dof);
            for i in 0..dof {
                start[i] = rng.range(-3.0, 3.0);
                goal[i] = rng.range(-3.0, 3.0);
                limits.push(AxisLimits::new(
                    rng.range(0.5, 3.0),
                    rng.range(1.0, 10.0),
                    rng.range(5.0, 100.0),
                ));
            }
            Case {
                start,
                goal,
                limits,
            }
        })
        .collect()
}

fn jerk_limited(c: &mut Criterion) {
    let mut group = c.benchmark_group("jerk_limited");
    group
        .measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_secs(1));
    let one = cases(1, 1024);
    group.bench_function("rest_to_rest_1dof", |b| {
        let mut k = 0usize;
        b.iter(|| {
            let case = &one[k % one.len()];
            k += 1;
            let m = profile::plan_time_optimal(
                ProfileKind::JerkLimited,
                case.start[0],
                case.goal[0],
                case.limits[0],
            );
            black_box(m.map(|m| m.duration()).unwrap_or(0.0))
        })
    });
    for dof in [6usize, 7] {
        let many = cases(dof, 1024);
        let planner = PtpPlanner::new(ProfileKind::JerkLimited);
        group.bench_function(format!("rest_to_rest_{dof}dof_synchronised"), |b| {
            let mut k = 0usize;
            b.iter(|| {
                let case = &many[k % many.len()];
                k += 1;
                let t = planner.plan_joint(&case.start, &case.goal, &case.limits);
                black_box(t.map(|t| t.duration()).unwrap_or(0.0))
            })
        });
    }
    let six = cases(6, 1024);
    let planned: Vec<JointTrajectory> = six
        .iter()
        .filter_map(|c| {
            PtpPlanner::new(ProfileKind::JerkLimited)
                .plan_joint(&c.start, &c.goal, &c.limits)
                .ok()
        })
        .collect();
    group.bench_function("sample_6dof", |b| {
        let mut k = 0usize;
        b.iter(|| {
            let t = &planned[k % planned.len()];
            k += 1;
            black_box(t.sample(0.37 * t.duration()))
        })
    });
    group.bench_function("sample_into_6dof", |b| {
        let mut k = 0usize;
        let mut state = irl_trajectory::JointState::rest(DVector::zeros(6));
        b.iter(|| {
            let t = &planned[k % planned.len()];
            k += 1;
            t.sample_into(0.37 * t.duration(), &mut state);
            black_box(state.position[0])
        })
    });
    group.finish();
}

criterion_group!(benches, jerk_limited);
criterion_main!(benches);
