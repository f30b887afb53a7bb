//! One IK problem as the attempts see it.

use crate::pose::Pose;

/// One problem, as the attempts see it.
pub(crate) struct Problem<'a> {
    /// The pose the iterations aim at (the target, or its clipped stand-in when out of reach).
    pub target: &'a Pose,
    /// Row weights of the mask (0 or 1).
    pub w: [f64; 6],
    /// Position tolerance (m).
    pub tol_pos: f64,
    /// Rotation tolerance (rad).
    pub tol_rot: f64,
    pub limits: bool,
    pub max_iter: usize,
    /// Number of masked rows.
    pub rows: usize,
    /// Iterate to the (local) minimum: only a numerically nil improvement counts as a stall.
    /// For the closest pose to an unreachable target.
    pub polish: bool,
}
