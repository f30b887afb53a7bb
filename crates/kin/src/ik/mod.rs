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

mod common;
pub mod lm;
pub mod newton;
pub mod protocol;

use nalgebra::Matrix6xX;

use crate::model::Model;
use crate::Pose;

pub use lm::{LevenbergMarquardt, LmParams};
pub use newton::NewtonRaphson;
pub use protocol::ProtocolStats;
#[cfg(not(target_family = "wasm"))]
pub use protocol::{protocol_with, trac_ik_protocol};

/// What to reach: a tool pose in the world frame and which error rows count.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkTarget {
    /// Desired world → tool transform.
    pub t_world_tool: Pose,
    /// Which rows of the error `[x y z rx ry rz]` (world axes) must vanish.
    /// `[true; 6]` is the full pose; `[true, true, true, false, false, false]` position only.
    pub mask: [bool; 6],
}

impl IkTarget {
    /// The full pose: position and orientation.
    pub fn pose(t: Pose) -> Self {
        IkTarget {
            t_world_tool: t,
            mask: [true; 6],
        }
    }

    /// Position only: the orientation of `t` is ignored.
    pub fn position_only(t: Pose) -> Self {
        IkTarget {
            t_world_tool: t,
            mask: [true, true, true, false, false, false],
        }
    }

    /// Whether every entry of the target transform is finite.
    pub fn is_finite(&self) -> bool {
        self.t_world_tool
            .translation
            .vector
            .iter()
            .all(|v| v.is_finite())
            && self
                .t_world_tool
                .rotation
                .matrix()
                .iter()
                .all(|v| v.is_finite())
    }
}

/// Solver settings. The defaults are tuned for the TRAC-IK style benchmark
/// ([`protocol::trac_ik_protocol`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkOptions {
    /// Iterations (steps tried) per attempt. An unsolved target gets one more such run to
    /// polish the closest pose.
    pub max_iterations: usize,
    /// Attempts after the first (which starts at `q0`); each restarts at a seeded random
    /// configuration within the joint limits.
    pub max_restarts: usize,
    /// Position tolerance (m), on the norm of the masked position rows.
    pub tol_pos_m: f64,
    /// Rotation tolerance (rad), on the norm of the masked angle-axis rows.
    pub tol_rot_rad: f64,
    /// Seed of the restart generator ([`crate::rng::SplitMix64`]).
    pub seed: u64,
    /// Keep `q` within the joint limits (revolute joints are first wrapped by 2π into the
    /// limits, otherwise clamped). When false the limits only bound the restart samples and
    /// are not part of success.
    pub joint_limits: bool,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions {
            max_iterations: 30,
            max_restarts: 100,
            tol_pos_m: 1e-6,
            tol_rot_rad: 1e-6,
            seed: 0,
            joint_limits: true,
        }
    }
}

/// How a solve ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum IkStatus {
    /// Within tolerance (and within the limits when they are enforced), away from singularities.
    Converged,
    /// Within tolerance, but the Jacobian at the solution is near-singular (task-row inverse
    /// condition below [`crate::jacobian::NEAR_SINGULAR_INVERSE_CONDITION`]).
    NearSingular,
    /// The target is out of reach (beyond the reach bound, or every restart ends at the same
    /// non-zero minimum), or not a finite pose; `q` is the closest pose found.
    Unreachable,
    /// Iterations and restarts ran out (or the seed was unusable); `q` is the closest pose
    /// found.
    Budget,
}

impl IkStatus {
    pub fn as_str(&self) -> &'static str {
        match self {
            IkStatus::Converged => "converged",
            IkStatus::NearSingular => "near_singular",
            IkStatus::Unreachable => "unreachable",
            IkStatus::Budget => "budget",
        }
    }

    /// Converged or NearSingular: the returned `q` reaches the target within tolerance.
    pub fn reached(&self) -> bool {
        matches!(self, IkStatus::Converged | IkStatus::NearSingular)
    }
}

impl std::fmt::Display for IkStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The outcome of a solve.
#[derive(Clone, Debug, PartialEq)]
pub struct IkResult {
    /// The solution, or the closest configuration found (one value per joint).
    pub q: Vec<f64>,
    pub status: IkStatus,
    /// Steps tried, over all attempts (plus the final polish of the closest pose when the
    /// target was not reached).
    pub iterations: usize,
    /// Norm of the masked position error at `q` (m).
    pub pos_err_m: f64,
    /// Norm of the masked angle-axis error at `q` (rad).
    pub rot_err_rad: f64,
}

/// An inverse-kinematics solver bound to one model, owning its scratch buffers.
pub trait IkSolver {
    /// Solves for `target` starting at `q0` (one value per joint).
    fn solve(&mut self, target: &IkTarget, q0: &[f64], opts: &IkOptions) -> IkResult;
}

/// Solves with the default solver ([`LevenbergMarquardt`]). Allocates the solver's scratch:
/// keep a solver around for repeated solves.
pub fn solve(model: &Model, target: &IkTarget, q0: &[f64], opts: &IkOptions) -> IkResult {
    LevenbergMarquardt::new(model).solve(target, q0, opts)
}

/// Why an input cannot be solved as given (see the module notes on bad input).
#[derive(Clone, Debug, PartialEq)]
pub enum IkInputError {
    /// The target transform has a NaN or infinite entry.
    NonFiniteTarget,
    /// `q0` has the wrong number of values.
    SeedLength { expected: usize, got: usize },
    /// `q0` has a NaN or infinite value.
    NonFiniteSeed,
}

impl std::fmt::Display for IkInputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            IkInputError::NonFiniteTarget => write!(f, "the target pose has a non-finite entry"),
            IkInputError::SeedLength { expected, got } => {
                write!(
                    f,
                    "the seed has {got} joint values, the robot has {expected} joints"
                )
            }
            IkInputError::NonFiniteSeed => write!(f, "the seed has a non-finite joint value"),
        }
    }
}

impl std::error::Error for IkInputError {}

/// Checks the inputs the solvers refuse to iterate on.
pub fn check_inputs(model: &Model, target: &IkTarget, q0: &[f64]) -> Result<(), IkInputError> {
    if !target.is_finite() {
        return Err(IkInputError::NonFiniteTarget);
    }
    if q0.len() != model.dof() {
        return Err(IkInputError::SeedLength {
            expected: model.dof(),
            got: q0.len(),
        });
    }
    if !q0.iter().all(|v| v.is_finite()) {
        return Err(IkInputError::NonFiniteSeed);
    }
    Ok(())
}

/// The IK error of `t_world_tool` against `target`:
/// `(‖masked position rows‖ (m), ‖masked angle-axis rows‖ (rad))`.
pub fn pose_error(target: &IkTarget, t_world_tool: &Pose) -> (f64, f64) {
    let e = common::PoseErr::new(
        &target.t_world_tool,
        t_world_tool,
        &common::weights(&target.mask),
    );
    (e.pos, e.rot)
}

/// The angle-axis vector `θ·a` of a rotation matrix (`|θ| ≤ π`), accurate near 0 and π.
pub fn log_so3(r: &nalgebra::Matrix3<f64>) -> nalgebra::Vector3<f64> {
    common::log_so3(r)
}

/// The inverse condition σ_r/σ₁ of the masked rows of `jac`, where r is `rank` (the arm's
/// generic rank for that mask, see [`generic_rank`]); 1 when `rank` is 0. For a full mask on
/// an arm with six or more independent joints this is exactly
/// [`crate::jacobian::conditioning`]'s `inverse_condition`; for fewer joints or partial masks
/// it ignores the directions the arm can never move in, so a planar arm is not "always
/// singular". Allocation-free (6×6 symmetric eigenvalues).
pub fn task_inverse_condition(jac: &Matrix6xX<f64>, mask: &[bool; 6], rank: usize) -> f64 {
    let w = common::weights(mask);
    let g = common::masked_gram(jac, &w);
    common::inverse_condition_from_gram(&g, rank)
}

/// The rank the masked rows of the arm's Jacobian have at a generic configuration (sampled at
/// two fixed pseudo-random configurations within the limits). Allocates a little.
pub fn generic_rank(model: &Model, mask: &[bool; 6]) -> usize {
    common::generic_rank(model, &common::weights(mask))
}
