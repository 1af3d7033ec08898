//! Scalar piecewise polynomials in time: the one representation every 1-D motion in this
//! crate is stored in (velocity profiles, cubic and quintic polynomials, splines).
//!
//! Invariants kept by [`Piecewise1d`]:
//! - `pieces` is non-empty, piece `k` starts at time `starts[k]`, `starts[0] == 0`, starts are
//!   non-decreasing, and piece `k` lasts `durations[k] >= 0`; the pieces tile `[0, duration]`.
//! - Coefficients are in *local* time `τ = t - starts[k]`: `p(τ) = Σ c[i] τ^i`, degree ≤ 5.
//! - Outside `[0, duration]` the motion holds: the position of the nearest end, with zero
//!   velocity, acceleration and jerk.

/// Position, velocity, acceleration and jerk of one scalar coordinate at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ScalarState {
    /// Position.
    pub position: f64,
    /// First time derivative.
    pub velocity: f64,
    /// Second time derivative.
    pub acceleration: f64,
    /// Third time derivative.
    pub jerk: f64,
}

/// One polynomial piece: local coefficients (ascending powers) and its duration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    /// `p(τ) = Σ coefficients[i] τ^i` for `τ ∈ [0, duration]`.
    pub coefficients: [f64; 6],
    /// Length of the piece in seconds.
    pub duration: f64,
}

impl Piece {
    /// A piece of constant jerk starting from the given state.
    pub fn constant_jerk(start: ScalarState, jerk: f64, duration: f64) -> Self {
        Piece {
            coefficients: [
                start.position,
                start.velocity,
                start.acceleration / 2.0,
                jerk / 6.0,
                0.0,
                0.0,
            ],
            duration,
        }
    }

    /// Evaluates position and the first three derivatives at local time `tau`.
    pub fn eval(&self, tau: f64) -> ScalarState {
        let c = &self.coefficients;
        // Horner's scheme for the polynomial and its derivatives.
        let position =
            c[0] + tau * (c[1] + tau * (c[2] + tau * (c[3] + tau * (c[4] + tau * c[5]))));
        let velocity =
            c[1] + tau * (2.0 * c[2] + tau * (3.0 * c[3] + tau * (4.0 * c[4] + tau * 5.0 * c[5])));
        let acceleration =
            2.0 * c[2] + tau * (6.0 * c[3] + tau * (12.0 * c[4] + tau * 20.0 * c[5]));
        let jerk = 6.0 * c[3] + tau * (24.0 * c[4] + tau * 60.0 * c[5]);
        ScalarState {
            position,
            velocity,
            acceleration,
            jerk,
        }
    }

    /// Highest power with a non-zero coefficient (0 for a constant).
    pub fn degree(&self) -> usize {
        self.coefficients
            .iter()
            .rposition(|c| *c != 0.0)
            .unwrap_or(0)
    }
}

/// A scalar motion over `[0, duration]` made of polynomial pieces.
#[derive(Debug, Clone, PartialEq)]
pub struct Piecewise1d {
    starts: Vec<f64>,
    pieces: Vec<Piece>,
}

impl Piecewise1d {
    /// A motion that stays at `position` for `duration` seconds.
    pub fn constant(position: f64, duration: f64) -> Self {
        Piecewise1d {
            starts: vec![0.0],
            pieces: vec![Piece {
                coefficients: [position, 0.0, 0.0, 0.0, 0.0, 0.0],
                duration: duration.max(0.0),
            }],
        }
    }

    /// Builds a motion from consecutive pieces. Pieces of zero duration are dropped (they
    /// cannot be sampled); an empty list gives a zero-length motion at `fallback_position`.
    pub fn from_pieces(mut pieces: Vec<Piece>, fallback_position: f64) -> Self {
        pieces.retain(|p| p.duration > 0.0);
        let kept = pieces;
        if kept.is_empty() {
            return Self::constant(fallback_position, 0.0);
        }
        let mut starts = Vec::with_capacity(kept.len());
        let mut t = 0.0;
        for p in &kept {
            starts.push(t);
            t += p.duration;
        }
        Piecewise1d {
            starts,
            pieces: kept,
        }
    }

    /// Total duration in seconds.
    pub fn duration(&self) -> f64 {
        match (self.starts.last(), self.pieces.last()) {
            (Some(s), Some(p)) => s + p.duration,
            _ => 0.0,
        }
    }

    /// The pieces, in time order.
    pub fn pieces(&self) -> &[Piece] {
        &self.pieces
    }

    /// Start time of every piece (the breakpoints, without the final end time).
    pub fn breakpoints(&self) -> &[f64] {
        &self.starts
    }

    /// State at the very start (right limit at t = 0).
    pub fn start_state(&self) -> ScalarState {
        self.pieces.first().map(|p| p.eval(0.0)).unwrap_or_default()
    }

    /// State at the very end (left limit at t = duration).
    pub fn end_state(&self) -> ScalarState {
        self.pieces
            .last()
            .map(|p| p.eval(p.duration))
            .unwrap_or_default()
    }

    /// Evaluates the motion at time `t`. Outside `[0, duration]` the nearest end position is
    /// held with zero derivatives; at a breakpoint the right-hand piece is used.
    pub fn sample(&self, t: f64) -> ScalarState {
        let hold = |position: f64| ScalarState {
            position,
            ..ScalarState::default()
        };
        if t.is_nan() || t < 0.0 {
            return hold(self.start_state().position);
        }
        if t > self.duration() {
            return hold(self.end_state().position);
        }
        // Last piece whose start is <= t (partition_point is never 0 because starts[0] == 0).
        let k = self.starts.partition_point(|s| *s <= t).saturating_sub(1);
        match (self.pieces.get(k), self.starts.get(k)) {
            (Some(piece), Some(start)) => piece.eval((t - start).min(piece.duration)),
            _ => hold(self.end_state().position),
        }
    }

    /// The same motion played `factor` times slower (`factor > 1` stretches it): velocity
    /// scales by `1/factor`, acceleration by `1/factor²`, jerk by `1/factor³`.
    pub fn time_scaled(&self, factor: f64) -> Self {
        let factor = if factor.is_finite() && factor > 0.0 {
            factor
        } else {
            1.0
        };
        let pieces = self
            .pieces
            .iter()
            .map(|p| {
                let mut c = p.coefficients;
                let mut scale = 1.0;
                for ci in c.iter_mut() {
                    *ci /= scale;
                    scale *= factor;
                }
                Piece {
                    coefficients: c,
                    duration: p.duration * factor,
                }
            })
            .collect();
        let starts = self.starts.iter().map(|s| s * factor).collect();
        Piecewise1d { starts, pieces }
    }

    /// The same motion with every position multiplied by `gain` and shifted by `offset`.
    pub fn affine(&self, gain: f64, offset: f64) -> Self {
        let pieces = self
            .pieces
            .iter()
            .map(|p| {
                let mut c = p.coefficients.map(|ci| ci * gain);
                c[0] += offset;
                Piece {
                    coefficients: c,
                    duration: p.duration,
                }
            })
            .collect();
        Piecewise1d {
            starts: self.starts.clone(),
            pieces,
        }
    }

    /// Peak absolute velocity, acceleration and jerk over the whole motion.
    ///
    /// Exact for pieces of degree ≤ 3 (the extrema of a quadratic velocity are at the ends or
    /// the vertex); for higher degrees each piece is sampled densely and the best sample is
    /// refined by golden-section search, which finds the peak to about 1e-12 relative.
    pub fn peaks(&self) -> (f64, f64, f64) {
        let mut peak = (0.0f64, 0.0f64, 0.0f64);
        for p in &self.pieces {
            let v = piece_peak(p, |s| s.velocity);
            let a = piece_peak(p, |s| s.acceleration);
            let j = piece_peak(p, |s| s.jerk);
            peak = (peak.0.max(v), peak.1.max(a), peak.2.max(j));
        }
        peak
    }
}

/// Maximum of a non-negative smooth `g` on `[lo, hi]`: dense samples, then golden-section
/// refinement around the best one (finds an isolated smooth peak to about 1e-12 relative).
pub(crate) fn sampled_peak(g: impl Fn(f64) -> f64, lo: f64, hi: f64, samples: usize) -> f64 {
    let samples = samples.max(2);
    let step = (hi - lo) / samples as f64;
    let (mut best, mut best_k) = (g(lo).max(g(hi)), 0usize);
    for k in 0..=samples {
        let value = g(lo + k as f64 * step);
        if value > best {
            best = value;
            best_k = k;
        }
    }
    let (mut a, mut b) = (
        lo + (best_k as f64 - 1.0).max(0.0) * step,
        (lo + (best_k + 1) as f64 * step).min(hi),
    );
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..60 {
        let m1 = b - ratio * (b - a);
        let m2 = a + ratio * (b - a);
        if g(m1) > g(m2) {
            b = m2;
        } else {
            a = m1;
        }
    }
    best.max(g(0.5 * (a + b)))
}

/// Peak of `|f(piece(τ))|` over the piece.
fn piece_peak(piece: &Piece, f: impl Fn(&ScalarState) -> f64) -> f64 {
    let h = piece.duration;
    let g = |tau: f64| f(&piece.eval(tau)).abs();
    let mut best = g(0.0).max(g(h));
    if piece.degree() <= 3 {
        // Velocity is at most quadratic: its vertex is where acceleration vanishes.
        let c = &piece.coefficients;
        if c[3] != 0.0 {
            let tau = -2.0 * c[2] / (6.0 * c[3]);
            if tau > 0.0 && tau < h {
                best = best.max(g(tau));
            }
        }
        return best;
    }
    best.max(sampled_peak(g, 0.0, h, 64))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_jerk_piece_integrates_exactly() {
        let start = ScalarState {
            position: 1.0,
            velocity: 2.0,
            acceleration: 3.0,
            jerk: 0.0,
        };
        let p = Piece::constant_jerk(start, 4.0, 1.0);
        let s = p.eval(1.0);
        assert!((s.position - (1.0 + 2.0 + 1.5 + 4.0 / 6.0)).abs() < 1e-15);
        assert!((s.velocity - (2.0 + 3.0 + 2.0)).abs() < 1e-15);
        assert!((s.acceleration - 7.0).abs() < 1e-15);
        assert_eq!(s.jerk, 4.0);
    }

    #[test]
    fn sampling_holds_outside_and_picks_right_piece() {
        let a = Piece::constant_jerk(ScalarState::default(), 6.0, 1.0);
        let end = a.eval(1.0);
        let b = Piece::constant_jerk(end, -6.0, 1.0);
        let m = Piecewise1d::from_pieces(vec![a, b], 0.0);
        assert_eq!(m.duration(), 2.0);
        assert_eq!(m.sample(1.0).jerk, -6.0);
        assert_eq!(m.sample(-1.0).position, 0.0);
        let after = m.sample(5.0);
        assert_eq!(after.velocity, 0.0);
        assert!((after.position - m.end_state().position).abs() < 1e-15);
        assert_eq!(m.sample(f64::NAN).position, 0.0);
    }

    #[test]
    fn time_scaling_scales_derivatives() {
        let p = Piece {
            coefficients: [0.0, 0.0, 3.0, -2.0, 0.0, 0.0],
            duration: 1.0,
        };
        let m = Piecewise1d::from_pieces(vec![p], 0.0);
        let s = m.time_scaled(2.0);
        assert_eq!(s.duration(), 2.0);
        let (a, b) = (m.sample(0.3), s.sample(0.6));
        assert!((a.position - b.position).abs() < 1e-15);
        assert!((a.velocity / 2.0 - b.velocity).abs() < 1e-15);
        assert!((a.acceleration / 4.0 - b.acceleration).abs() < 1e-15);
        assert!((a.jerk / 8.0 - b.jerk).abs() < 1e-15);
    }

    #[test]
    fn peaks_of_a_quintic_are_found() {
        // 10t³ − 15t⁴ + 6t⁵: peak velocity 15/8, peak acceleration 10/√3.
        let p = Piece {
            coefficients: [0.0, 0.0, 0.0, 10.0, -15.0, 6.0],
            duration: 1.0,
        };
        let (v, a, j) = Piecewise1d::from_pieces(vec![p], 0.0).peaks();
        assert!((v - 1.875).abs() < 1e-12);
        assert!((a - 10.0 / 3f64.sqrt()).abs() < 1e-10);
        assert!((j - 60.0).abs() < 1e-12);
    }
}
