//! Numerical inverse kinematics: Levenberg–Marquardt with Sugihara's damping
//! (`W_N = E·I + w̄·I`, "Solvability-unconcerned inverse kinematics by the
//! Levenberg–Marquardt method", Advanced Robotics 2011), joint limits by clamping, and
//! deterministic restarts from a seeded pseudo-random generator.
//!
//! Invariants: a solve allocates nothing after [`NumericalIk::new`] (all matrices live in
//! the solver); the same target, seed and settings always give the same answer.

use super::IkSolver;
use crate::data::Data;
use crate::error::RoboticsError;
use crate::kinematics::{forward_kinematics, jacobian_from_fk, pose_error, tool_pose_from};
use crate::model::{JointKind, Robot};
use crate::spatial::Se3;
use nalgebra::{DMatrix, DVector};

/// Settings of the numerical solver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NumericalIkSettings {
    /// Converged when the position error is below this (m) ...
    pub tol_position: f64,
    /// ... and the orientation error below this (rad).
    pub tol_rotation: f64,
    pub max_iterations: usize,
    /// Random restarts after the first attempt from the seed.
    pub max_restarts: usize,
    /// Sugihara's bias damping w̄.
    pub damping: f64,
    /// Seed of the restart generator.
    pub rng_seed: u64,
}

impl Default for NumericalIkSettings {
    fn default() -> Self {
        NumericalIkSettings {
            tol_position: 1e-10,
            tol_rotation: 1e-10,
            max_iterations: 40,
            max_restarts: 100,
            damping: 1e-3,
            rng_seed: 0x1234_5678_9abc_def0,
        }
    }
}

/// SplitMix64: a tiny, well-mixed, deterministic generator for restart seeds.
#[derive(Clone, Debug)]
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// The outcome of one numerical solve.
#[derive(Clone, Debug, PartialEq)]
pub struct IkOutcome {
    pub q: Vec<f64>,
    pub converged: bool,
    pub iterations: usize,
    pub restarts: usize,
    pub position_error: f64,
    pub rotation_error: f64,
}

/// Levenberg–Marquardt IK with restarts, for one robot.
#[derive(Clone, Debug)]
pub struct NumericalIk {
    pub settings: NumericalIkSettings,
    data: Data,
    lower: Vec<f64>,
    upper: Vec<f64>,
    q: Vec<f64>,
    q_try: Vec<f64>,
    h: DMatrix<f64>,
    g: DVector<f64>,
}

impl NumericalIk {
    pub fn new(robot: &Robot) -> NumericalIk {
        let n = robot.dof();
        // Unlimited revolute joints search one turn; unlimited prismatic ones ±1 m.
        let span = |j: &crate::model::Joint| match j.kind {
            JointKind::Revolute => std::f64::consts::PI,
            JointKind::Prismatic => 1.0,
        };
        NumericalIk {
            settings: NumericalIkSettings::default(),
            data: Data::new(robot),
            lower: robot
                .joints
                .iter()
                .map(|j| {
                    if j.limits.lower.is_finite() {
                        j.limits.lower
                    } else {
                        -span(j)
                    }
                })
                .collect(),
            upper: robot
                .joints
                .iter()
                .map(|j| {
                    if j.limits.upper.is_finite() {
                        j.limits.upper
                    } else {
                        span(j)
                    }
                })
                .collect(),
            q: vec![0.0; n],
            q_try: vec![0.0; n],
            h: DMatrix::zeros(n, n),
            g: DVector::zeros(n),
        }
    }

    fn clamp(&self, q: &mut [f64], robot: &Robot) {
        for ((x, j), (lo, hi)) in q
            .iter_mut()
            .zip(&robot.joints)
            .zip(self.lower.iter().zip(&self.upper))
        {
            let _ = j;
            *x = x.clamp(*lo, *hi);
        }
    }

    /// Solve for `target` (tool pose in world coordinates) starting at `seed`.
    pub fn solve_from(
        &mut self,
        robot: &Robot,
        target: &Se3,
        seed: &[f64],
    ) -> Result<IkOutcome, RoboticsError> {
        self.data.check(robot, "seed", seed)?;
        let mut rng = SplitMix64(self.settings.rng_seed);
        let mut q0 = seed.to_vec();
        self.clamp(&mut q0, robot);
        let mut best: Option<IkOutcome> = None;
        let mut total_iter = 0;
        for restart in 0..=self.settings.max_restarts {
            if restart > 0 {
                for ((x, lo), hi) in q0.iter_mut().zip(&self.lower).zip(&self.upper) {
                    *x = lo + (hi - lo) * rng.next_f64();
                }
            }
            let out = self.descend(robot, target, &q0)?;
            total_iter += out.iterations;
            let better = best.as_ref().is_none_or(|b| {
                out.position_error + out.rotation_error < b.position_error + b.rotation_error
            });
            let done = out.converged;
            if better {
                best = Some(IkOutcome {
                    restarts: restart,
                    iterations: total_iter,
                    ..out
                });
            }
            if done {
                break;
            }
        }
        // max_restarts >= 0 so the loop ran at least once and `best` is set.
        best.ok_or(RoboticsError::NotFinite("ik"))
    }

    fn residual(
        &mut self,
        robot: &Robot,
        target: &Se3,
        q: &[f64],
    ) -> Result<[f64; 6], RoboticsError> {
        forward_kinematics(robot, &mut self.data, q)?;
        Ok(pose_error(&tool_pose_from(robot, &self.data), target))
    }

    fn descend(
        &mut self,
        robot: &Robot,
        target: &Se3,
        start: &[f64],
    ) -> Result<IkOutcome, RoboticsError> {
        let n = robot.dof();
        self.q.copy_from_slice(start);
        let q = std::mem::take(&mut self.q);
        let mut e = self.residual(robot, target, &q)?;
        self.q = q;
        let mut err = e.iter().map(|x| x * x).sum::<f64>();
        let mut iterations = 0;
        let st = self.settings;
        let norms = |e: &[f64; 6]| {
            (
                (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt(),
                (e[3] * e[3] + e[4] * e[4] + e[5] * e[5]).sqrt(),
            )
        };
        // Classic Levenberg–Marquardt: H = JᵀJ + μI, μ shrinks after a good step and grows
        // after a bad one; Sugihara's E-proportional term keeps far-away steps short.
        let mut mu = st.damping;
        let mut fresh_jacobian = true;
        // Accepted steps in a row that cut the error by less than 10 %: a descent that
        // crawls (along a limit, into a local minimum) is abandoned for a restart.
        let mut slow = 0;
        while iterations < st.max_iterations {
            let (ep, er) = norms(&e);
            if ep < st.tol_position && er < st.tol_rotation {
                break;
            }
            iterations += 1;
            if fresh_jacobian {
                // The FK of self.q is in self.data (the last accepted residual).
                jacobian_from_fk(robot, &mut self.data);
            }
            let j = &self.data.jacobian;
            let lambda = 0.5 * err * 1e-2 + mu;
            let ev = nalgebra::Vector6::from_row_slice(&e);
            for r in 0..n {
                let jr = j.column(r);
                self.g[r] = jr.dot(&ev);
                for c in 0..=r {
                    let v = jr.dot(&j.column(c));
                    self.h[(r, c)] = v;
                    self.h[(c, r)] = v;
                }
                self.h[(r, r)] += lambda;
            }
            if !solve_spd(&mut self.h, &mut self.g) {
                break;
            }
            for i in 0..n {
                self.q_try[i] = self.q[i] + self.g[i];
            }
            let mut qt = std::mem::take(&mut self.q_try);
            self.clamp(&mut qt, robot);
            let e_try = self.residual(robot, target, &qt)?;
            let err_try = e_try.iter().map(|x| x * x).sum::<f64>();
            if err_try < err {
                slow = if err_try > 0.9 * err { slow + 1 } else { 0 };
                std::mem::swap(&mut self.q, &mut qt);
                e = e_try;
                err = err_try;
                mu = (mu * 0.1).max(1e-12);
                fresh_jacobian = true;
                if slow >= 4 {
                    self.q_try = qt;
                    break;
                }
            } else {
                mu *= 10.0;
                // data.jacobian still belongs to the accepted point (the trial only
                // overwrote the frames), so the next try reuses it.
                fresh_jacobian = false;
                if mu > 1e4 {
                    // A local minimum or a joint limit: let a restart try elsewhere.
                    self.q_try = qt;
                    break;
                }
            }
            self.q_try = qt;
        }
        let (ep, er) = norms(&e);
        Ok(IkOutcome {
            q: self.q.clone(),
            converged: ep < st.tol_position && er < st.tol_rotation,
            iterations,
            restarts: 0,
            position_error: ep,
            rotation_error: er,
        })
    }
}

/// Solve `h x = g` for a symmetric positive definite `h` in place (`g` becomes `x`).
fn solve_spd(h: &mut DMatrix<f64>, g: &mut DVector<f64>) -> bool {
    let n = g.len();
    for j in 0..n {
        let mut d = h[(j, j)];
        for k in 0..j {
            d -= h[(j, k)] * h[(j, k)];
        }
        if d <= 0.0 || !d.is_finite() {
            return false;
        }
        let d = d.sqrt();
        h[(j, j)] = d;
        for i in (j + 1)..n {
            let mut s = h[(i, j)];
            for k in 0..j {
                s -= h[(i, k)] * h[(j, k)];
            }
            h[(i, j)] = s / d;
        }
    }
    for i in 0..n {
        let mut s = g[i];
        for k in 0..i {
            s -= h[(i, k)] * g[k];
        }
        g[i] = s / h[(i, i)];
    }
    for i in (0..n).rev() {
        let mut s = g[i];
        for k in (i + 1)..n {
            s -= h[(k, i)] * g[k];
        }
        g[i] = s / h[(i, i)];
    }
    true
}

impl IkSolver for NumericalIk {
    fn name(&self) -> &str {
        "levenberg-marquardt"
    }

    fn solve(
        &mut self,
        robot: &Robot,
        target: &Se3,
        current: &[f64],
    ) -> Result<Vec<Vec<f64>>, RoboticsError> {
        let out = self.solve_from(robot, target, current)?;
        Ok(if out.converged {
            vec![out.q]
        } else {
            Vec::new()
        })
    }
}
