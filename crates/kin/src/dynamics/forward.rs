//! Forward dynamics: the joint accelerations a torque produces.

use nalgebra::{Cholesky, DMatrix, DVector};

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

/// The equation of motion at one state, `M(q) q̈ + bias = τ`, in buffers allocated once: fill it
/// with [`EquationOfMotion::eval`], read [`EquationOfMotion::m`] and
/// [`EquationOfMotion::bias`], solve for q̈ with [`EquationOfMotion::solve`].
#[derive(Clone, Debug)]
pub struct EquationOfMotion {
    /// M(q), joint space (kg·m² or kg), with the reflected armature.
    pub m: DMatrix<f64>,
    /// τ at q̈ = 0: `C(q, q̇) q̇ + g(q)`, minus friction when the terms include it (N·m or N).
    pub bias: Vec<f64>,
    /// The Cholesky factor's storage.
    factor: DMatrix<f64>,
    rhs: DVector<f64>,
}

impl EquationOfMotion {
    /// Buffers for an `n`-joint arm.
    pub fn new(n: usize) -> Self {
        EquationOfMotion {
            m: DMatrix::zeros(n, n),
            bias: vec![0.0; n],
            factor: DMatrix::zeros(n, n),
            rhs: DVector::zeros(n),
        }
    }

    /// Fills M(q) and the bias at `q`, `qd` (rad, rad/s or m, m/s) with the RNE `terms`.
    pub fn eval(&mut self, model: &Model, data: &mut Data, q: &[f64], qd: &[f64], terms: RneTerms) {
        let z = std::mem::take(&mut data.zeros);
        rne(model, data, q, qd, &z, terms, &mut self.bias);
        data.zeros = z;
        inertia_matrix(model, data, q, &mut self.m);
    }

    /// `q̈ = M⁻¹(τ − bias)` for the state of the last [`EquationOfMotion::eval`] (rad/s² or m/s²).
    pub fn solve(&mut self, tau: &[f64], qdd_out: &mut [f64]) -> Result<(), FdynError> {
        let n = self.bias.len();
        for (r, (t, b)) in self.rhs.iter_mut().zip(tau.iter().zip(&self.bias)) {
            *r = t - b;
        }
        self.factor.copy_from(&self.m);
        let storage = std::mem::replace(&mut self.factor, DMatrix::zeros(0, 0));
        let Some(chol) = Cholesky::new(storage) else {
            self.factor = DMatrix::zeros(n, n);
            return Err(FdynError::SingularInertia);
        };
        chol.solve_mut(&mut self.rhs);
        self.factor = chol.unpack();
        qdd_out.copy_from_slice(self.rhs.as_slice());
        Ok(())
    }
}

/// Forward dynamics `q̈ = M⁻¹(τ − C q̇ − g + friction)` (rad/s² or m/s²). Allocates its
/// buffers; a loop keeps one [`EquationOfMotion`] instead.
pub fn forward_dynamics(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    qdd_out: &mut [f64],
) -> Result<(), FdynError> {
    let mut eom = EquationOfMotion::new(model.dof());
    eom.eval(model, data, q, qd, RneTerms::full(model));
    eom.solve(tau, qdd_out)
}
