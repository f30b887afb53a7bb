//! Forward dynamics: the joint accelerations a torque produces.

use nalgebra::{DMatrix, DVector};

use super::inertia::inertia_matrix;
use super::rne::rne;
use super::terms::RneTerms;
use crate::data::Data;
use crate::model::Model;

/// Why forward dynamics could not produce an acceleration.
#[derive(Clone, Debug, PartialEq)]
pub enum FdynError {
    /// M(q) is not positive definite (massless links with no armature, for example).
    SingularInertia,
}

impl std::fmt::Display for FdynError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FdynError::SingularInertia => write!(
                f,
                "the inertia matrix is singular at this configuration (a joint moves no mass and has no motor inertia)"
            ),
        }
    }
}

impl std::error::Error for FdynError {}

/// Forward dynamics `q̈ = M⁻¹(τ − C q̇ − g + friction)` (rad/s² or m/s²). Allocates the
/// Cholesky factor; use it per simulation step, not in an inner loop.
pub fn forward_dynamics(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    qdd_out: &mut [f64],
) -> Result<(), FdynError> {
    let n = model.dof();
    // τ evaluated with q̈ = 0 is C q̇ + g − friction: the bias to subtract.
    let mut bias = vec![0.0; n];
    let z = std::mem::take(&mut data.zeros);
    rne(model, data, q, qd, &z, RneTerms::full(model), &mut bias);
    data.zeros = z;
    let mut m = DMatrix::zeros(n, n);
    inertia_matrix(model, data, q, &mut m);
    let rhs = DVector::from_iterator(n, tau.iter().zip(&bias).map(|(t, b)| t - b));
    let chol = m.cholesky().ok_or(FdynError::SingularInertia)?;
    let qdd = chol.solve(&rhs);
    qdd_out.copy_from_slice(qdd.as_slice());
    Ok(())
}
