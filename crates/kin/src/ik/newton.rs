//! Newton–Raphson on the Jacobian, with Paul's differential-motion fallback near singularities.
//!
//! Away from singularities each step is the (minimum-norm) pseudo-inverse step
//! `Δq = J_w⁺ e` on the masked world-axes Jacobian and the angle-axis error, as the Toolbox's
//! `ikine_NR` does; no damping, so it converges quadratically but can jump far.
//!
//! When the task-row inverse condition σ_r/σ₁ of `J_w` drops below
//! [`NewtonRaphson::SINGULAR_SWITCH`] the pseudo-inverse would explode, and the step switches to
//! the "derivative of T" form (Paul's differential motion): to first order
//! `T(q + Δq) ≈ T + Σ ∂T/∂q_i Δq_i`, so `Δ = T⁻¹(T_target − T) ≈ Σ (T⁻¹ ∂T/∂q_i) Δq_i`, where each
//! `T⁻¹ ∂T/∂q_i` is joint i's twist in tool axes as a 4×4 matrix. The 12 entries of the top 3×4
//! block of `Δ` are solved in the least-squares sense with a Tikhonov term `(s·σ₁)²·min(1, ‖e‖)`
//! (s the switch threshold): it bounds the step far from the target and fades out close to it, so
//! a solution at the singularity is still reached quadratically. Because the Frobenius inner product of twist matrices is
//! `vᵀv' + 2ωᵀω'`, this is the weighted problem on `[p_t − p ; vee(skew(R_t Rᵀ))]` with rotation
//! rows counted twice, rotated back to world axes so the mask keeps its meaning — the error uses
//! `sin θ` rather than θ, which also tempers large rotation steps.

use nalgebra::{Matrix6, Vector3, Vector6};

use super::driver::{drive, AttemptEnd, Stepper};
use super::eval::{eval, masked_jacobian};
use super::limits::stepped_joint;
use super::linalg::{cholesky_solve, near_singular};
use super::pose_error::masked;
use super::problem::Problem;
use super::rank::cached_rank;
use super::types::{IkOptions, IkResult, IkSolver, IkTarget};
use crate::data::Data;
use crate::model::Model;
use crate::pose::Pose;

/// Newton–Raphson solver for one model.
#[derive(Clone, Debug)]
pub struct NewtonRaphson<'m> {
    model: &'m Model,
    data: Data,
    step: NrStep,
}

impl<'m> NewtonRaphson<'m> {
    /// Below this task-row inverse condition the step switches to the differential-motion form.
    pub const SINGULAR_SWITCH: f64 = 1e-2;

    pub fn new(model: &'m Model) -> Self {
        NewtonRaphson {
            model,
            data: Data::new(model),
            step: NrStep {
                best_q: vec![0.0; model.dof()],
                fallback_steps: 0,
            },
        }
    }

    /// Steps taken in the differential-motion form during the last solve.
    pub fn fallback_steps(&self) -> usize {
        self.step.fallback_steps
    }
}

impl IkSolver for NewtonRaphson<'_> {
    fn solve(&mut self, target: &IkTarget, q0: &[f64], opts: &IkOptions) -> IkResult {
        self.step.fallback_steps = 0;
        drive(self.model, &mut self.data, &mut self.step, target, q0, opts)
    }
}

#[derive(Clone, Debug)]
struct NrStep {
    best_q: Vec<f64>,
    fallback_steps: usize,
}

/// Consecutive steps without a 5 % improvement on the attempt's best error that end an attempt.
const STALL_STEPS: usize = 6;
/// Largest change of any joint in one step (rad or m).
const MAX_STEP: f64 = std::f64::consts::PI;

/// `[p_t − p ; vee(skew(R_t Rᵀ))]`, masked: Paul's differential motion in world axes.
fn differential_motion(target: &Pose, t: &Pose, w: &[f64; 6]) -> Vector6<f64> {
    let dp = target.translation.vector - t.translation.vector;
    let m = target.rotation.matrix() * t.rotation.matrix().transpose();
    let d = Vector3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    ) * 0.5;
    masked(&dp, &d, w)
}

/// Solves the row-weighted damped least squares (n×n normal equations when n ≤ masked rows,
/// else the 6×6 row form) `min ‖V^½(J Δq − e)‖² + λ‖Δq‖²` into `data.ik.dq`.
fn weighted_step(
    data: &mut Data,
    e: &Vector6<f64>,
    v: &[f64; 6],
    w: &[f64; 6],
    rows: usize,
    lambda: f64,
) -> bool {
    let n = data.dof();
    let jac = &data.jacob0;
    let mut a = Matrix6::zeros();
    let mut b = Vector6::zeros();
    if n <= rows {
        for i in 0..n {
            let ci = jac.column(i);
            for j in 0..=i {
                let cj = jac.column(j);
                a[(i, j)] = (0..6).map(|r| v[r] * ci[r] * cj[r]).sum::<f64>();
            }
            a[(i, i)] += lambda;
            b[i] = (0..6).map(|r| v[r] * ci[r] * e[r]).sum::<f64>();
        }
        if !cholesky_solve(&mut a, &mut b, n) {
            return false;
        }
        data.ik.dq[..n].copy_from_slice(&b.as_slice()[..n]);
    } else {
        // Δq = Jᵀ V (J Jᵀ V + λI)⁻¹ e  ⇔  with S = V^½: Δq = Jᵀ S (S J Jᵀ S + λI)⁻¹ S e.
        let s: [f64; 6] = std::array::from_fn(|r| v[r].sqrt());
        for col in jac.column_iter() {
            for r in 0..6 {
                for c in 0..=r {
                    a[(r, c)] += s[r] * col[r] * col[c] * s[c];
                }
            }
        }
        for r in 0..6 {
            a[(r, r)] += if w[r] == 0.0 { 1.0 } else { lambda };
            b[r] = s[r] * e[r];
        }
        if !cholesky_solve(&mut a, &mut b, 6) {
            return false;
        }
        for (i, col) in jac.column_iter().enumerate() {
            data.ik.dq[i] = (0..6).map(|r| col[r] * s[r] * b[r]).sum::<f64>();
        }
    }
    data.ik.dq.iter().all(|d| d.is_finite())
}

impl Stepper for NrStep {
    fn attempt(&mut self, model: &Model, data: &mut Data, p: &Problem) -> AttemptEnd {
        let n = data.dof();
        let rank = cached_rank(model, data, &p.w);
        let (mut t, mut err) = eval(model, data, p.target, &p.w);
        let mut best = err;
        self.best_q.copy_from_slice(&data.ik.q);
        if err.within(p.tol_pos, p.tol_rot) {
            return AttemptEnd::converged(t, err, 0);
        }
        let ones = [1.0; 6];
        let paul = [
            p.w[0],
            p.w[1],
            p.w[2],
            2.0 * p.w[3],
            2.0 * p.w[4],
            2.0 * p.w[5],
        ];
        let mut slow = 0usize;
        let mut its = 0usize;
        let mut stalled = false;
        while its < p.max_iter {
            its += 1;
            masked_jacobian(model, data, &t, &p.w);
            let trace = data.jacob0.norm_squared(); // = trace(J_w J_wᵀ) = Σσ²
            let singular = near_singular(&data.jacob0, &p.w, rank, NewtonRaphson::SINGULAR_SWITCH);
            let ok = if !singular {
                // Pseudo-inverse step (a whisper of regularisation keeps Cholesky well defined
                // for structurally rank-deficient rows).
                weighted_step(data, &err.e, &ones, &p.w, p.rows, 1e-12 * trace.max(1e-300))
            } else {
                self.fallback_steps += 1;
                let e = differential_motion(p.target, &t, &p.w);
                // Tikhonov term (s·σ₁)² scaled down with the error, so the fallback still
                // converges quadratically onto a solution at the singularity.
                let lam = (NewtonRaphson::SINGULAR_SWITCH * NewtonRaphson::SINGULAR_SWITCH)
                    * trace.max(1e-300)
                    * e.norm().min(1.0);
                weighted_step(data, &e, &paul, &p.w, p.rows, lam)
            };
            if !ok {
                stalled = true;
                break;
            }
            let mx = data.ik.dq.iter().fold(0.0f64, |m, d| m.max(d.abs()));
            let scale = if mx > MAX_STEP { MAX_STEP / mx } else { 1.0 };
            for (i, link) in model.links().iter().enumerate() {
                data.ik.q[i] = stepped_joint(link, data.ik.q[i], data.ik.dq[i], scale, p.limits);
            }
            let (t_new, err_new) = eval(model, data, p.target, &p.w);
            t = t_new;
            err = err_new;
            if err.big_e < best.big_e {
                let needed = if p.polish { 1.0 - 1e-12 } else { 0.95 };
                slow = if err.big_e <= needed * best.big_e {
                    0
                } else {
                    slow + 1
                };
                best = err;
                self.best_q.copy_from_slice(&data.ik.q);
                if err.within(p.tol_pos, p.tol_rot) {
                    return AttemptEnd::converged(t, err, its);
                }
            } else {
                slow += 1;
            }
            if slow >= STALL_STEPS {
                stalled = true;
                break;
            }
        }
        data.ik.q[..n].copy_from_slice(&self.best_q);
        AttemptEnd {
            t,
            converged: false,
            stalled,
            iterations: its,
            err: best,
        }
    }
}
