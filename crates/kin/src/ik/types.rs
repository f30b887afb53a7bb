//! The vocabulary of inverse kinematics: targets, options, results and input errors.

use crate::model::Model;
use crate::pose::Pose;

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
/// ([`super::protocol::trac_ik_protocol`]).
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

    /// Every status.
    pub const ALL: [IkStatus; 4] = [
        IkStatus::Converged,
        IkStatus::NearSingular,
        IkStatus::Unreachable,
        IkStatus::Budget,
    ];

    /// The status in a sentence, for people (`message` beside the `status` key).
    pub fn message(&self) -> &'static str {
        match self {
            IkStatus::Converged => "converged: the target is reached",
            IkStatus::NearSingular => "reached, near a singularity",
            IkStatus::Unreachable => "the target is out of reach: the closest pose found",
            IkStatus::Budget => "no solution found within the budget: the closest pose found",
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
