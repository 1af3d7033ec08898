//! Times the jerk-limited planner exactly as `benches/reference/ruckig_bench.py` times
//! ruckig: 11 passes over the same 1024 pseudo-random rest-to-rest cases, reporting the
//! median and the best pass per call. Criterion (`cargo bench`) gives its own estimate; this
//! gives the like-for-like statistic on a machine too noisy for one number.
//!
//!     cargo run --release -p irl-trajectory --example ruckig_like_timing

use std::time::Instant;

use irl_trajectory::{AxisLimits, ProfileKind, PtpPlanner, Trajectory};
use nalgebra::DVector;

/// The generator of `benches/trajectory.rs` and of the Python script.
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

fn main() {
    for dof in [1usize, 6, 7] {
        let mut rng = Lcg(42);
        let cases: Vec<_> = (0..1024)
            .map(|_| {
                let (mut s, mut g, mut l) = (DVector::zeros(dof), DVector::zeros(dof), Vec::new());
                for i in 0..dof {
                    s[i] = rng.range(-3.0, 3.0);
                    g[i] = rng.range(-3.0, 3.0);
                    l.push(AxisLimits::new(
                        rng.range(0.5, 3.0),
                        rng.range(1.0, 10.0),
                        rng.range(5.0, 100.0),
                    ));
                }
                (s, g, l)
            })
            .collect();
        let planner = PtpPlanner::new(ProfileKind::JerkLimited);
        let mut passes = Vec::new();
        let mut checksum = 0.0;
        for _ in 0..11 {
            let t0 = Instant::now();
            for (s, g, l) in &cases {
                checksum += planner
                    .plan_joint(s, g, l)
                    .map(|t| t.duration())
                    .unwrap_or(0.0);
            }
            passes.push(t0.elapsed().as_secs_f64() / cases.len() as f64);
        }
        passes.sort_by(f64::total_cmp);
        println!(
            "irl-trajectory/rest_to_rest_{dof}dof: median {:.3} us, best {:.3} us per plan (11 passes x 1024 cases; checksum {checksum:.6})",
            passes[passes.len() / 2] * 1e6,
            passes[0] * 1e6
        );
    }
}
