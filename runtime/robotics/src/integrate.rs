//! Integrators for `ẋ = f(t, x)`: fixed-step classic RK4 and adaptive Dormand–Prince
//! RK5(4) with error control and dense output (the 4th-order continuous extension of
//! Dormand and Prince, the one scipy's `RK45` uses).
//!
//! Invariants: the state length is fixed by `x0`; the right-hand side writes exactly that
//! many derivatives; the adaptive integrator never takes a step below `h_min` and reports
//! failure instead of looping.

/// A right-hand side: write `ẋ` into `dx` for time `t` and state `x`.
pub trait Rhs {
    fn eval(&mut self, t: f64, x: &[f64], dx: &mut [f64]);
}

impl<F: FnMut(f64, &[f64], &mut [f64])> Rhs for F {
    fn eval(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        self(t, x, dx)
    }
}

/// Classic fourth-order Runge–Kutta: `steps` steps of `dt` from `(t0, x0)`; returns the
/// final state.
pub fn rk4<F: Rhs>(f: &mut F, t0: f64, x0: &[f64], dt: f64, steps: usize) -> Vec<f64> {
    let n = x0.len();
    let mut x = x0.to_vec();
    let (mut k1, mut k2, mut k3, mut k4, mut tmp) = (
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
    );
    let mut t = t0;
    for _ in 0..steps {
        f.eval(t, &x, &mut k1);
        for i in 0..n {
            tmp[i] = x[i] + 0.5 * dt * k1[i];
        }
        f.eval(t + 0.5 * dt, &tmp, &mut k2);
        for i in 0..n {
            tmp[i] = x[i] + 0.5 * dt * k2[i];
        }
        f.eval(t + 0.5 * dt, &tmp, &mut k3);
        for i in 0..n {
            tmp[i] = x[i] + dt * k3[i];
        }
        f.eval(t + dt, &tmp, &mut k4);
        for i in 0..n {
            x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        t += dt;
    }
    x
}

/// Settings of the adaptive integrator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rk45Settings {
    pub rtol: f64,
    pub atol: f64,
    /// First step; `None` picks one from the initial derivative.
    pub h0: Option<f64>,
    pub h_min: f64,
    pub max_steps: usize,
}

impl Default for Rk45Settings {
    fn default() -> Self {
        Rk45Settings {
            rtol: 1e-6,
            atol: 1e-9,
            h0: None,
            h_min: 1e-12,
            max_steps: 1_000_000,
        }
    }
}

/// One accepted step with what dense output needs.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    pub t0: f64,
    pub h: f64,
    pub x0: Vec<f64>,
    /// The seven stages k1..k7 (k7 = f at the step's end).
    pub k: [Vec<f64>; 7],
}

/// The result of an adaptive integration.
#[derive(Clone, Debug, PartialEq)]
pub struct Rk45Solution {
    pub t_end: f64,
    pub x_end: Vec<f64>,
    pub steps: Vec<Step>,
    pub evaluations: usize,
    pub rejected: usize,
    /// False when the step size fell below `h_min` or `max_steps` ran out.
    pub success: bool,
}

// Dormand–Prince 5(4) tableau.
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// 5th-order minus 4th-order weights: the local error estimate.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];
/// Dense output: x(t0 + θh) = x0 + h Σ_i k_i Σ_j P[i][j] θ^(j+1).
const P: [[f64; 4]; 7] = [
    [
        1.0,
        -8048581381.0 / 2820520608.0,
        8663915743.0 / 2820520608.0,
        -12715105075.0 / 11282082432.0,
    ],
    [0.0; 4],
    [
        0.0,
        131558114200.0 / 32700410799.0,
        -68118460800.0 / 10900136933.0,
        87487479700.0 / 32700410799.0,
    ],
    [
        0.0,
        -1754552775.0 / 470086768.0,
        14199869525.0 / 1410260304.0,
        -10690763975.0 / 1880347072.0,
    ],
    [
        0.0,
        127303824393.0 / 49829197408.0,
        -318862633887.0 / 49829197408.0,
        701980252875.0 / 199316789632.0,
    ],
    [
        0.0,
        -282668133.0 / 205662961.0,
        2019193451.0 / 616988883.0,
        -1453857185.0 / 822651844.0,
    ],
    [
        0.0,
        40617522.0 / 29380423.0,
        -110615467.0 / 29380423.0,
        69997945.0 / 29380423.0,
    ],
];

/// Adaptive Dormand–Prince integration from `t0` to `t1`.
pub fn rk45<F: Rhs>(f: &mut F, t0: f64, x0: &[f64], t1: f64, s: &Rk45Settings) -> Rk45Solution {
    let n = x0.len();
    let mut x = x0.to_vec();
    let mut t = t0;
    let mut k: [Vec<f64>; 7] = std::array::from_fn(|_| vec![0.0; n]);
    let mut tmp = vec![0.0; n];
    let mut evaluations = 0;
    f.eval(t, &x, &mut k[0]);
    evaluations += 1;
    let scale = |a: f64, b: f64| s.atol + s.rtol * a.abs().max(b.abs());
    let dir = if t1 >= t0 { 1.0 } else { -1.0 };
    let mut h = match s.h0 {
        Some(h) => h.abs(),
        None => {
            // Hairer's starting-step heuristic (first part).
            let d0 = rms(x.iter().map(|&xi| xi / scale(xi, xi)));
            let d1 = rms(k[0].iter().zip(&x).map(|(&ki, &xi)| ki / scale(xi, xi)));
            if d0 < 1e-5 || d1 < 1e-5 {
                1e-6
            } else {
                0.01 * d0 / d1
            }
        }
    }
    .min((t1 - t0).abs().max(s.h_min));
    let mut steps = Vec::new();
    let mut rejected = 0;
    let mut success = true;
    while dir * (t1 - t) > 0.0 {
        if steps.len() + rejected >= s.max_steps || h < s.h_min {
            success = false;
            break;
        }
        let hs = dir * h.min((t1 - t).abs());
        for stage in 1..7 {
            for i in 0..n {
                let mut acc = x[i];
                for (j, kj) in k.iter().enumerate().take(stage) {
                    acc += hs * A[stage][j] * kj[i];
                }
                tmp[i] = acc;
            }
            let (done, rest) = k.split_at_mut(stage);
            let _ = done;
            f.eval(t + C[stage] * hs, &tmp, &mut rest[0]);
            evaluations += 1;
        }
        // tmp holds the 5th-order solution (stage 7 is evaluated at it: FSAL).
        let err = rms((0..n).map(|i| {
            let e: f64 = (0..7).map(|j| E[j] * k[j][i]).sum::<f64>() * hs;
            e / scale(x[i], tmp[i])
        }));
        if err <= 1.0 {
            steps.push(Step {
                t0: t,
                h: hs,
                x0: x.clone(),
                k: k.clone(),
            });
            t += hs;
            x.copy_from_slice(&tmp);
            let k7 = k[6].clone();
            k[0].copy_from_slice(&k7);
            let fac = if err == 0.0 {
                10.0
            } else {
                (0.9 * err.powf(-0.2)).clamp(0.2, 10.0)
            };
            h = hs.abs() * fac;
        } else {
            rejected += 1;
            let fac = if err.is_finite() {
                (0.9 * err.powf(-0.2)).clamp(0.2, 1.0)
            } else {
                0.2
            };
            h = hs.abs() * fac;
        }
    }
    Rk45Solution {
        t_end: t,
        x_end: x,
        steps,
        evaluations,
        rejected,
        success,
    }
}

fn rms(it: impl Iterator<Item = f64>) -> f64 {
    let (mut s, mut n) = (0.0, 0usize);
    for v in it {
        s += v * v;
        n += 1;
    }
    if n == 0 { 0.0 } else { (s / n as f64).sqrt() }
}

impl Rk45Solution {
    /// The state at time `t` by dense output (4th order), `None` outside the solved span.
    pub fn at(&self, t: f64) -> Option<Vec<f64>> {
        let step = self.steps.iter().find(|st| {
            let (a, b) = if st.h >= 0.0 {
                (st.t0, st.t0 + st.h)
            } else {
                (st.t0 + st.h, st.t0)
            };
            t >= a - 1e-14 && t <= b + 1e-14
        })?;
        let th = (t - step.t0) / step.h;
        let pw = [th, th * th, th * th * th, th * th * th * th];
        let w: Vec<f64> = P
            .iter()
            .map(|row| row.iter().zip(&pw).map(|(p, q)| p * q).sum())
            .collect();
        Some(
            (0..step.x0.len())
                .map(|i| step.x0[i] + step.h * (0..7).map(|j| w[j] * step.k[j][i]).sum::<f64>())
                .collect(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rk4_is_fourth_order_on_exponential_decay() {
        let mut f = |_t: f64, x: &[f64], dx: &mut [f64]| dx[0] = -x[0];
        let e1 = (rk4(&mut f, 0.0, &[1.0], 0.1, 10)[0] - (-1.0f64).exp()).abs();
        let e2 = (rk4(&mut f, 0.0, &[1.0], 0.05, 20)[0] - (-1.0f64).exp()).abs();
        let order = (e1 / e2).log2();
        assert!((order - 4.0).abs() < 0.2, "order {order}");
    }

    #[test]
    fn rk45_harmonic_oscillator_and_dense_output() {
        let mut f = |_t: f64, x: &[f64], dx: &mut [f64]| {
            dx[0] = x[1];
            dx[1] = -x[0];
        };
        let s = Rk45Settings {
            rtol: 1e-10,
            atol: 1e-12,
            ..Default::default()
        };
        let sol = rk45(&mut f, 0.0, &[1.0, 0.0], 10.0, &s);
        assert!(sol.success);
        assert!((sol.x_end[0] - 10f64.cos()).abs() < 1e-8);
        for t in [0.05, 1.234, 5.5, 9.99] {
            let x = sol.at(t).unwrap_or_default();
            assert!((x[0] - t.cos()).abs() < 1e-8, "t {t}: {}", x[0] - t.cos());
            assert!((x[1] + t.sin()).abs() < 1e-8);
        }
        assert!(sol.at(11.0).is_none());
    }
}
