//! The restart loop around one solver's iteration rule ([`Stepper`]), the input checks and the
//! final status.

use nalgebra::Vector6;

use super::eval::{eval, masked_jacobian};
use super::limits::project_into_limits;
use super::linalg::near_singular;
use super::pose_error::{weights, PoseErr};
use super::problem::Problem;
use super::rank::cached_rank;
use super::types::{IkOptions, IkResult, IkStatus, IkTarget};
use super::unreachable::{cached_reach, classify_stall, confirm_minimum, Evidence};
use crate::data::Data;
use crate::jacobian::NEAR_SINGULAR_INVERSE_CONDITION;
use crate::model::Model;
use crate::pose::Pose;
use crate::rng::SplitMix64;

/// How one attempt ended; its final (best) configuration is left in `data.ik.q`.
pub(crate) struct AttemptEnd {
    pub converged: bool,
    /// Tool pose at the final `q` (its frames are current in `data` when converged).
    pub t: Pose,
    /// Ended early for lack of progress (a local minimum candidate).
    pub stalled: bool,
    pub iterations: usize,
    pub err: PoseErr,
}

impl AttemptEnd {
    /// Within tolerance after `iterations` steps (0: the start already was).
    pub(crate) fn converged(t: Pose, err: PoseErr, iterations: usize) -> Self {
        AttemptEnd {
            t,
            converged: true,
            stalled: false,
            iterations,
            err,
        }
    }
}

/// One solver's iteration rule.
pub(crate) trait Stepper {
    /// Iterates from `data.ik.q` (already within limits when they are enforced).
    fn attempt(&mut self, model: &Model, data: &mut Data, p: &Problem) -> AttemptEnd;
}

/// A masked target farther from the base than this many reach bounds (plus 1 m) is aimed at
/// through a stand-in point in the same direction.
const FAR_TARGET_REACHES: f64 = 2.0;
/// Relative slack on the reach bound (rounding of the link sums).
const REACH_SLACK: f64 = 1e-9;
/// Attempts after the first for a target beyond the reach bound (they only look for the closest
/// pose).
const OUT_OF_REACH_RESTARTS: usize = 2;

/// The restart loop around a [`Stepper`].
///
/// Attempt 0 starts at `q0` (projected into the limits), the others at seeded uniform random
/// configurations. Unreachable is reported as [`super::unreachable`] describes: at once beyond
/// the reach bound (then only up to three attempts look for the closest pose, aiming at a
/// stand-in point in the same direction), early on agreement, or when the restarts are exhausted
/// and the closest pose, polished to its minimum, is confirmed a minimum. Otherwise an unsolved
/// target is Budget. None of the tests can cost a reachable target its solution except the early
/// exit, whose minima are regular ones.
pub(crate) fn drive<S: Stepper>(
    model: &Model,
    data: &mut Data,
    stepper: &mut S,
    target: &IkTarget,
    q0: &[f64],
    opts: &IkOptions,
) -> IkResult {
    let n = model.dof();
    let w = weights(&target.mask);
    let seed_ok = q0.len() == n && q0.iter().all(|v| v.is_finite());
    if !target.is_finite() {
        let mut q = if seed_ok { q0.to_vec() } else { model.q_mid() };
        if opts.joint_limits {
            project_into_limits(model, &mut q);
        }
        return IkResult {
            q,
            status: IkStatus::Unreachable,
            iterations: 0,
            pos_err_m: f64::INFINITY,
            rot_err_rad: f64::INFINITY,
        };
    }
    if !seed_ok {
        data.ik.q.copy_from_slice(&model.q_mid());
        let (_, err) = eval(model, data, &target.t_world_tool, &w);
        return IkResult {
            q: data.ik.q.clone(),
            status: IkStatus::Budget,
            iterations: 0,
            pos_err_m: err.pos,
            rot_err_rad: err.rot,
        };
    }
    let tol_pos = if opts.tol_pos_m.is_nan() {
        0.0
    } else {
        opts.tol_pos_m
    };
    let tol_rot = if opts.tol_rot_rad.is_nan() {
        0.0
    } else {
        opts.tol_rot_rad
    };

    // Out of reach: the masked distance from the base origin exceeds the reach bound.
    let reach = cached_reach(model, data, opts.joint_limits);
    let base = model.t_world_base().translation.vector;
    let dp = target.t_world_tool.translation.vector - base;
    let dist = (0..3).map(|r| w[r] * dp[r] * dp[r]).sum::<f64>().sqrt();
    let out_of_reach = dist > reach * (1.0 + REACH_SLACK) + tol_pos;
    let mut aim = target.t_world_tool;
    let far = FAR_TARGET_REACHES * reach + 1.0;
    let stand_in = out_of_reach && dist > far;
    if stand_in {
        // Aim at a stand-in in the same direction: the closest pose is (nearly) the same and the
        // error stays well scaled (no overflow for absurd targets).
        aim.translation.vector = base + dp * (far / dist);
    }
    let mut problem = Problem {
        target: &aim,
        w,
        tol_pos,
        tol_rot,
        limits: opts.joint_limits,
        max_iter: opts.max_iterations,
        rows: target.mask.iter().filter(|&&m| m).count(),
        polish: out_of_reach,
    };

    let attempts = if out_of_reach {
        1 + opts.max_restarts.min(OUT_OF_REACH_RESTARTS)
    } else {
        1 + opts.max_restarts
    };
    let mut rng = SplitMix64::new(opts.seed);
    let mut best_e = f64::INFINITY;
    let mut iterations = 0usize;
    let mut converged = false;
    let mut unreachable = out_of_reach;
    let mut last_t = Pose::identity();
    let mut last_err = PoseErr::from_e(Vector6::zeros());
    // Cached after the first solve with this mask; computing it uses the frame buffers.
    let rank = cached_rank(model, data, &w);
    let mut evidence = Evidence::new(rank, problem.rows);
    for a in 0..attempts {
        if a == 0 {
            data.ik.q.copy_from_slice(q0);
            if opts.joint_limits {
                project_into_limits(model, &mut data.ik.q);
            }
        } else {
            rng.config_within_limits(model, &mut data.ik.q);
        }
        let end = stepper.attempt(model, data, &problem);
        iterations += end.iterations;
        last_t = end.t;
        last_err = end.err;
        if a == 0 || end.err.big_e < best_e {
            best_e = end.err.big_e;
            data.ik.q_best.copy_from_slice(&data.ik.q);
        }
        if end.converged {
            converged = true;
            break;
        }
        if out_of_reach {
            continue;
        }
        let kind = if end.stalled {
            classify_stall(model, data, &problem, rank)
        } else {
            Default::default()
        };
        if evidence.record(end.err.big_e, kind) {
            unreachable = true;
            break;
        }
    }

    if !converged && !out_of_reach {
        // Settle the closest pose at its minimum (the stall test gives up on progress relative
        // to a large residual), then judge an exhausted budget.
        problem.polish = true;
        data.ik.q.copy_from_slice(&data.ik.q_best);
        let end = stepper.attempt(model, data, &problem);
        iterations += end.iterations;
        if end.converged || end.err.big_e < best_e {
            best_e = end.err.big_e;
            data.ik.q_best.copy_from_slice(&data.ik.q);
        }
        if end.converged {
            converged = true;
            last_t = end.t;
            last_err = end.err;
        } else if !unreachable && evidence.most_ended_near(best_e) {
            data.ik.q.copy_from_slice(&data.ik.q_best);
            unreachable = confirm_minimum(model, data, &problem, rank);
        }
    }

    // Final answer, judged against the real target: an attempt that met a stand-in aim has
    // reached the stand-in, not the target (which the reach bound puts beyond the arm).
    if converged && stand_in {
        let (_, err) = eval(model, data, &target.t_world_tool, &w);
        converged = err.pos <= tol_pos && err.rot <= tol_rot;
        unreachable = !converged;
    }
    let status = if converged {
        // The converged attempt left `q`, its frames and tool pose current.
        masked_jacobian(model, data, &last_t, &w);
        if near_singular(&data.jacob0, &w, rank, NEAR_SINGULAR_INVERSE_CONDITION) {
            IkStatus::NearSingular
        } else {
            IkStatus::Converged
        }
    } else {
        data.ik.q.copy_from_slice(&data.ik.q_best);
        let (_, err) = eval(model, data, &target.t_world_tool, &w);
        last_err = err;
        if unreachable {
            IkStatus::Unreachable
        } else {
            IkStatus::Budget
        }
    };
    IkResult {
        q: data.ik.q.clone(),
        status,
        iterations,
        pos_err_m: last_err.pos,
        rot_err_rad: last_err.rot,
    }
}
