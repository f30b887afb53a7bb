//! Damped least squares / Levenberg–Marquardt.
//!
//! Each step solves `(J_wᵀJ_w + λI) Δq = J_wᵀe` (n ≤ masked rows: the n×n normal equations) or
//! `Δq = J_wᵀ (J_wJ_wᵀ + λI)⁻¹ e` (more joints than rows: the 6×6 form), both by an in-place
//! `LDLᵀ` Cholesky on a stack 6×6 matrix, with `J_w` the masked world-axes Jacobian and `e` the
//! masked pose error. The damping follows the error, `λ = ν·(k·E + λ₀)` with `E = ½eᵀe` (Chan &
//! Lawrence; Sugihara's `E + w̄`), so steps are cautious far away and Gauss–Newton (quadratic)
//! close in. A step is kept only if it lowers `E`; otherwise `ν` grows and the step is retried
//! from the same Jacobian (a retry costs one FK and one 6×6 factorisation).
//!
//! Joint limits: every trial `q` is projected into the limits (revolute joints wrapped by 2π
//! when that lands inside, else clamped to the nearer limit), and a joint already on a limit that
//! the step would push further out is taken out of the system for that step (an active set), so
//! the other joints make the best of it rather than fighting the clamp — this is what makes
//! targets near the limits (Panda, Puma) converge.
//!
//! An attempt ends when it converges, when it has made no real progress for a few steps (a local
//! minimum, usually a limit in the way: abandoning it fast and restarting is cheaper than
//! crawling), or at the iteration cap; the restart driver then tries a seeded random
//! configuration.

use nalgebra::{Matrix6, Vector6};

use super::driver::{drive, AttemptEnd, Stepper};
use super::eval::{accept_trial, eval, eval_trial, masked_jacobian};
use super::limits::{project_joint, stepped_joint};
use super::linalg::cholesky_solve;
use super::problem::Problem;
use super::types::{IkOptions, IkResult, IkSolver, IkTarget};
use crate::data::Data;
use crate::model::Model;

/// Tuning of [`LevenbergMarquardt`]; the defaults are what the benchmark was tuned with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LmParams {
    /// Gain `k` on the error in `λ = ν·(k·E + λ₀)`.
    pub k: f64,
    /// Damping floor `λ₀` (same units as `JᵀJ`: m² or 1).
    pub lambda_min: f64,
    /// `ν` is multiplied by this after a rejected step…
    pub reject_factor: f64,
    /// …and by this (down to 1) after an accepted one.
    pub accept_factor: f64,
    /// An attempt ends after this many consecutive accepted steps that each lowered `E` by
    /// less than the factor [`LmParams::stall_ratio`] (`E_new > ratio·E`).
    pub stall_steps: usize,
    /// See [`LmParams::stall_steps`].
    pub stall_ratio: f64,
    /// An attempt also ends after this many consecutive rejected steps.
    pub max_rejects: usize,
    /// Largest change of any joint in one step (rad or m).
    pub max_step: f64,
}

impl Default for LmParams {
    fn default() -> Self {
        LmParams {
            k: 0.1,
            lambda_min: 1e-8,
            reject_factor: 4.0,
            accept_factor: 0.5,
            stall_steps: 3,
            stall_ratio: 0.8,
            max_rejects: 6,
            max_step: 1.0,
        }
    }
}

/// The Levenberg–Marquardt solver for one model (the default solver).
#[derive(Clone, Debug)]
pub struct LevenbergMarquardt<'m> {
    model: &'m Model,
    data: Data,
    step: LmStep,
}

impl<'m> LevenbergMarquardt<'m> {
    pub fn new(model: &'m Model) -> Self {
        Self::with_params(model, LmParams::default())
    }

    pub fn with_params(model: &'m Model, params: LmParams) -> Self {
        LevenbergMarquardt {
            model,
            data: Data::new(model),
            step: LmStep {
                p: params,
                pinned: vec![false; model.dof()],
                joint_space: true,
                a: Matrix6::zeros(),
                b: Vector6::zeros(),
            },
        }
    }

    pub fn params(&self) -> &LmParams {
        &self.step.p
    }

    pub fn model(&self) -> &'m Model {
        self.model
    }
}

impl IkSolver for LevenbergMarquardt<'_> {
    fn solve(&mut self, target: &IkTarget, q0: &[f64], opts: &IkOptions) -> IkResult {
        drive(self.model, &mut self.data, &mut self.step, target, q0, opts)
    }
}

#[derive(Clone, Debug)]
struct LmStep {
    p: LmParams,
    /// Joints held at a limit during the current step.
    pinned: Vec<bool>,
    /// Solve the n×n normal equations (n ≤ masked rows) rather than the 6×6 row form.
    joint_space: bool,
    /// Normal matrix without damping (lower triangle).
    a: Matrix6<f64>,
    /// Right-hand side.
    b: Vector6<f64>,
}

impl LmStep {
    /// Normal equations at the current Jacobian.
    fn build(&mut self, data: &Data, e: &Vector6<f64>, w: &[f64; 6]) {
        let n = data.dof();
        let jac = &data.jacob0;
        if self.joint_space {
            for i in 0..n {
                let ci = jac.column(i);
                for j in 0..=i {
                    self.a[(i, j)] = ci.dot(&jac.column(j));
                }
                self.b[i] = ci.dot(e);
            }
        } else {
            self.a = Matrix6::zeros();
            for col in jac.column_iter() {
                for r in 0..6 {
                    let cr = col[r];
                    for s in 0..=r {
                        self.a[(r, s)] += cr * col[s];
                    }
                }
            }
            for (r, _) in w.iter().enumerate().filter(|(_, &wr)| wr == 0.0) {
                self.a[(r, r)] = 1.0;
            }
            self.b = *e;
        }
    }

    /// The damped step into `data.ik.dq` and the factor (≤ 1) that caps it at `max_step`; `None`
    /// when no finite step exists. With limits on, joints pinned at a limit that the step would
    /// push further out are taken out of the system (set to zero step) and the rest re-solved,
    /// so the free joints do the best they can instead of fighting the clamp.
    fn step(&mut self, model: &Model, data: &mut Data, lambda: f64, limits: bool) -> Option<f64> {
        let n = data.dof();
        let m = if self.joint_space { n } else { 6 };
        self.pinned.fill(false);
        let mut any_pinned = false;
        for _round in 0..=n {
            let mut a = self.a;
            let mut b = self.b;
            if any_pinned {
                if self.joint_space {
                    for i in 0..n {
                        if self.pinned[i] {
                            for j in 0..n {
                                a[(i, j)] = 0.0;
                                a[(j, i)] = 0.0;
                            }
                            a[(i, i)] = 1.0 - lambda;
                            b[i] = 0.0;
                        }
                    }
                } else {
                    for (i, col) in data.jacob0.column_iter().enumerate() {
                        if self.pinned[i] {
                            for r in 0..6 {
                                for c in 0..=r {
                                    a[(r, c)] -= col[r] * col[c];
                                }
                            }
                        }
                    }
                }
            }
            for i in 0..m {
                a[(i, i)] += lambda;
            }
            if !cholesky_solve(&mut a, &mut b, m) {
                return None;
            }
            let mut mx = 0.0f64;
            if self.joint_space {
                for i in 0..n {
                    data.ik.dq[i] = b[i];
                    mx = mx.max(b[i].abs());
                }
            } else {
                for (i, col) in data.jacob0.column_iter().enumerate() {
                    let d = if self.pinned[i] { 0.0 } else { col.dot(&b) };
                    data.ik.dq[i] = d;
                    mx = mx.max(d.abs());
                }
            }
            if !mx.is_finite() {
                return None;
            }
            let scale = if mx > self.p.max_step {
                self.p.max_step / mx
            } else {
                1.0
            };
            if !limits {
                return Some(scale);
            }
            let mut new_pin = false;
            for (i, link) in model.links().iter().enumerate() {
                if self.pinned[i] || data.ik.dq[i] == 0.0 {
                    continue;
                }
                let q = data.ik.q[i];
                let [lo, hi] = link.qlim;
                let at_limit = q <= lo || q >= hi;
                if at_limit && project_joint(q + scale * data.ik.dq[i], lo, hi, link.revolute) == q
                {
                    self.pinned[i] = true;
                    new_pin = true;
                }
            }
            if !new_pin {
                return Some(scale);
            }
            any_pinned = true;
        }
        None
    }
}

impl Stepper for LmStep {
    fn attempt(&mut self, model: &Model, data: &mut Data, p: &Problem) -> AttemptEnd {
        let prm = self.p;
        self.joint_space = data.dof() <= p.rows;
        let (mut t, mut err) = eval(model, data, p.target, &p.w);
        if err.within(p.tol_pos, p.tol_rot) {
            return AttemptEnd::converged(t, err, 0);
        }
        let mut nu = 1.0f64;
        let mut slow = 0usize;
        let mut rejects = 0usize;
        let mut its = 0usize;
        let mut need_jac = true;
        while its < p.max_iter {
            if need_jac {
                masked_jacobian(model, data, &t, &p.w);
                self.build(data, &err.e, &p.w);
                need_jac = false;
            }
            its += 1;
            let lambda = nu * (prm.k * err.big_e + prm.lambda_min);
            let mut good = false;
            if let Some(scale) = self.step(model, data, lambda, p.limits) {
                for (i, link) in model.links().iter().enumerate() {
                    data.ik.q_trial[i] =
                        stepped_joint(link, data.ik.q[i], data.ik.dq[i], scale, p.limits);
                }
                let (t_trial, err_trial) = eval_trial(model, data, p.target, &p.w);
                if err_trial.big_e < err.big_e {
                    let ratio = err_trial.big_e / err.big_e;
                    accept_trial(data);
                    t = t_trial;
                    err = err_trial;
                    need_jac = true;
                    if err.within(p.tol_pos, p.tol_rot) {
                        return AttemptEnd::converged(t, err, its);
                    }
                    nu = (nu * prm.accept_factor).max(1.0);
                    good = ratio
                        <= if p.polish {
                            1.0 - 1e-12
                        } else {
                            prm.stall_ratio
                        };
                }
            }
            if !need_jac {
                // Rejected (or no usable step): damp harder, same Jacobian.
                nu *= prm.reject_factor;
                rejects += 1;
            } else {
                rejects = 0;
                slow = if good { 0 } else { slow + 1 };
            }
            if slow >= prm.stall_steps || rejects >= prm.max_rejects {
                return AttemptEnd {
                    t,
                    converged: false,
                    stalled: true,
                    iterations: its,
                    err,
                };
            }
        }
        AttemptEnd {
            t,
            converged: false,
            stalled: false,
            iterations: its,
            err,
        }
    }
}
