//! Numerical inverse kinematics: find joint values `q` with `fk(q) ≈ T_target`.
//!
//! Two solvers share one trait, [`IkSolver`]:
//!
//! * [`LevenbergMarquardt`] (the default, [`solve`]) — damped least squares with an
//!   error-dependent damping λ = k·E + λ₀ (Chan / Sugihara), step acceptance, joint-limit
//!   projection and seeded random restarts;
//! * [`NewtonRaphson`] — undamped pseudo-inverse steps, switching to Paul's differential-motion
//!   ("derivative of T") form near singularities.
//!
//! Conventions are the Robotics Toolbox's (`ikine_LM`, `ikine_NR`): the error is
//! `e = [p_target − p ; log(R_target·Rᵀ)]` (metres, angle-axis radians, world axes) and
//! [`IkTarget::mask`] selects which of its six rows count. Unlike the Toolbox, success is
//! judged on the position error (m) and rotation angle (rad) separately, against
//! [`IkOptions::tol_pos_m`] and [`IkOptions::tol_rot_rad`].
//!
//! Status: [`IkStatus::Converged`] when the masked position and rotation errors are within
//! tolerance and `q` within the limits; [`IkStatus::NearSingular`] when so but the Jacobian's
//! task-row inverse condition at the solution is below
//! [`crate::jacobian::NEAR_SINGULAR_INVERSE_CONDITION`] (see [`task_inverse_condition`]: for a
//! full mask and six or more joints it is [`crate::jacobian::conditioning`]'s measure; for
//! smaller arms and partial masks it counts only the directions the arm can move in);
//! [`IkStatus::Unreachable`] when the masked target position is farther from the base than the
//! sum of the link offsets (known at once), or when the restarts keep ending at the same
//! non-zero minimum of the error with vanishing gradient `J_wᵀe` (e.g. a planar arm asked for a
//! point off its plane, an arm stretched towards a point just beyond its reach);
//! [`IkStatus::Budget`] otherwise. Unsolved results carry the closest pose found, polished to
//! its local minimum, and its error.
//!
//! Every solver owns preallocated scratch: the iterations (FK, Jacobian, normal equations,
//! Cholesky) never allocate; only the returned [`IkResult::q`] does. Results are a pure
//! function of the model, target, seed configuration and options (no clocks, no global state).
//!
//! **Bad input never panics.** A target with a non-finite entry gives
//! [`IkStatus::Unreachable`] with infinite errors and `q` = the (projected) seed; a seed of the
//! wrong length or with non-finite values gives [`IkStatus::Budget`] with `iterations == 0`,
//! `q` = the middle of the limits and the error there. [`check_inputs`] says which, in words,
//! for callers that want a message.

//!
//! The modules: [`types`] (targets, options, results), [`lm`] and [`newton`] (the iteration
//! rules), `driver` (the restart loop and the final status), `unreachable` (the evidence that a
//! target is out of reach), `pose_error`, `limits`, `linalg` (6×6 Cholesky and conditioning),
//! `rank` and `eval` (FK and the masked Jacobian into [`crate::data::Data`]), and [`protocol`]
//! (the TRAC-IK benchmark).

pub mod all;
mod driver;
mod eval;
mod limits;
mod linalg;
pub mod lm;
pub mod newton;
mod pose_error;
mod problem;
pub mod protocol;
mod rank;
pub mod types;
mod unreachable;

use nalgebra::Matrix6xX;

use crate::model::Model;
use crate::pose::Pose;

pub use lm::{LevenbergMarquardt, LmParams};
pub use newton::NewtonRaphson;
pub use protocol::ProtocolStats;
#[cfg(not(target_family = "wasm"))]
pub use protocol::{protocol_with, trac_ik_protocol};
pub use types::{check_inputs, IkInputError, IkOptions, IkResult, IkSolver, IkStatus, IkTarget};

/// Solves with the default solver ([`LevenbergMarquardt`]). Allocates the solver's scratch:
/// keep a solver around for repeated solves.
///
/// ```
/// use linklab_kin::ik::{self, IkOptions, IkStatus, IkTarget};
/// use linklab_kin::{fk, presets, Model};
/// let model = Model::new(presets::robot("puma560").unwrap()).unwrap();
/// let q_goal = [0.3, 0.7, -0.4, 0.2, 0.5, -0.1];
/// let target = IkTarget::pose(fk::end_effector(&model, &q_goal));
/// let r = ik::solve(&model, &target, &model.q_mid(), &IkOptions::default());
/// assert_eq!(r.status, IkStatus::Converged);
/// let (pos_err_m, rot_err_rad) = ik::pose_error(&target, &fk::end_effector(&model, &r.q));
/// assert!(pos_err_m < 1e-6 && rot_err_rad < 1e-6);
///
/// // A point 10 m away is out of reach, and the result says so.
/// let mut far = target;
/// far.t_world_tool.translation.vector.x = 10.0;
/// assert_eq!(ik::solve(&model, &far, &model.q_mid(), &IkOptions::default()).status, IkStatus::Unreachable);
/// ```
pub fn solve(model: &Model, target: &IkTarget, q0: &[f64], opts: &IkOptions) -> IkResult {
    LevenbergMarquardt::new(model).solve(target, q0, opts)
}

/// The IK error of `t_world_tool` against `target`:
/// `(‖masked position rows‖ (m), ‖masked angle-axis rows‖ (rad))`.
pub fn pose_error(target: &IkTarget, t_world_tool: &Pose) -> (f64, f64) {
    let e = pose_error::PoseErr::new(
        &target.t_world_tool,
        t_world_tool,
        &pose_error::weights(&target.mask),
    );
    (e.pos, e.rot)
}

/// The angle-axis vector `θ·a` of a rotation matrix (`|θ| ≤ π`), accurate near 0 and π.
pub fn log_so3(r: &nalgebra::Matrix3<f64>) -> nalgebra::Vector3<f64> {
    pose_error::log_so3(r)
}

/// The inverse condition σ_r/σ₁ of the masked rows of `jac`, where r is `rank` (the arm's
/// generic rank for that mask, see [`generic_rank`]); 1 when `rank` is 0. For a full mask on
/// an arm with six or more independent joints this is exactly
/// [`crate::jacobian::conditioning`]'s `inverse_condition`; for fewer joints or partial masks
/// it ignores the directions the arm can never move in, so a planar arm is not "always
/// singular". Allocation-free (6×6 symmetric eigenvalues).
pub fn task_inverse_condition(jac: &Matrix6xX<f64>, mask: &[bool; 6], rank: usize) -> f64 {
    let w = pose_error::weights(mask);
    let g = linalg::masked_gram(jac, &w);
    linalg::inverse_condition_from_gram(&g, rank)
}

/// The rank the masked rows of the arm's Jacobian have at a generic configuration (sampled at
/// two fixed pseudo-random configurations within the limits). Allocates a little.
pub fn generic_rank(model: &Model, mask: &[bool; 6]) -> usize {
    rank::generic_rank(model, &pose_error::weights(mask))
}
