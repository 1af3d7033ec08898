//! Release-only statistical test: 20 000 random time-optimal and stretched jerk-limited
//! profiles, each checked against its limits on a dense grid and for its end state.
//!
//!     cargo test --release -p irl-trajectory --test heavy

#[cfg(not(debug_assertions))]
mod heavy {
    use irl_trajectory::{AxisLimits, ProfileKind, profile};

    struct Lcg(u64);

    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
        /// Log-uniform in [lo, hi]: limits spanning several orders of magnitude.
        fn log_range(&mut self, lo: f64, hi: f64) -> f64 {
            (lo.ln() + (hi.ln() - lo.ln()) * self.next()).exp()
        }
    }

    #[test]
    fn many_random_jerk_limited_profiles_respect_limits() {
        let mut rng = Lcg(7);
        for case in 0..20_000 {
            let distance = rng.log_range(1e-4, 1e2) * if rng.next() < 0.5 { -1.0 } else { 1.0 };
            let l = AxisLimits::new(
                rng.log_range(1e-2, 1e1),
                rng.log_range(1e-2, 1e2),
                rng.log_range(1e-1, 1e4),
            );
            let t_min =
                profile::optimal_duration(ProfileKind::JerkLimited, 0.0, distance, l).unwrap();
            let stretch = if case % 2 == 0 {
                1.0
            } else {
                1.0 + 3.0 * rng.next()
            };
            let m = profile::plan_with_duration(
                ProfileKind::JerkLimited,
                0.0,
                distance,
                l,
                t_min * stretch,
            )
            .unwrap();
            let end = m.end_state();
            let scale = distance.abs().max(1e-3);
            assert!(
                (end.position - distance).abs() <= 1e-9 * scale,
                "case {case}: end {end:?} vs {distance}"
            );
            assert!(
                end.velocity.abs() <= 1e-9 * l.velocity.max(1.0),
                "case {case}"
            );
            let n = 500;
            for k in 0..=n {
                let s = m.sample(m.duration() * k as f64 / n as f64);
                assert!(
                    s.velocity.abs() <= l.velocity * (1.0 + 1e-9),
                    "case {case}: v {}",
                    s.velocity
                );
                assert!(
                    s.acceleration.abs() <= l.acceleration * (1.0 + 1e-9),
                    "case {case}: a {}",
                    s.acceleration
                );
                assert!(s.jerk.abs() <= l.jerk * (1.0 + 1e-9), "case {case}");
            }
        }
    }
}
