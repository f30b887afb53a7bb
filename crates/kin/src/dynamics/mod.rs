//! Rigid-body dynamics: `τ = M(q) q̈ + C(q, q̇) q̇ + g(q) − friction(q̇)`.
//!
//! [`rne`] is recursive Newton–Euler inverse dynamics; [`inertia`] is the composite-rigid-body
//! inertia matrix; this module adds the derived quantities (gravity load, Coriolis vector,
//! friction, forward dynamics).

pub mod inertia;
pub mod rne;

use nalgebra::{DMatrix, DVector, Vector3};

use crate::model::Model;
pub use inertia::{inertia_matrix, InertiaScratch};
pub use rne::{rne, RneScratch};

/// Which terms [`rne`] includes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RneTerms {
    /// Gravitational acceleration, world frame (m/s²).
    pub gravity: Vector3<f64>,
    /// Include viscous + Coulomb friction.
    pub friction: bool,
}

impl RneTerms {
    /// Everything: the model's gravity and friction.
    pub fn full(model: &Model) -> Self {
        RneTerms {
            gravity: model.gravity(),
            friction: true,
        }
    }
    /// Rigid body + armature only, in the given gravity.
    pub fn rigid(gravity: Vector3<f64>) -> Self {
        RneTerms {
            gravity,
            friction: false,
        }
    }
}

/// The torque joint friction exerts, `−(G²·B·q̇ + |G|·Tc±)` per joint (N·m or N).
pub fn friction(model: &Model, qd: &[f64], out: &mut [f64]) {
    for ((link, &v), f) in model.links().iter().zip(qd).zip(out.iter_mut()) {
        *f = friction_one(link, v);
    }
}

#[inline]
pub(crate) fn friction_one(link: &crate::model::LinkConst, qd: f64) -> f64 {
    let coulomb = if qd > 0.0 {
        link.coulomb[0]
    } else if qd < 0.0 {
        link.coulomb[1]
    } else {
        0.0
    };
    -(link.viscous * qd + coulomb)
}

/// Everything the derived quantities need, allocated once per model.
#[derive(Clone, Debug)]
pub struct Workspace {
    pub rne: RneScratch,
    pub crba: InertiaScratch,
    zeros: Vec<f64>,
}

impl Workspace {
    pub fn new(model: &Model) -> Self {
        Workspace {
            rne: RneScratch::new(model),
            crba: InertiaScratch::new(model),
            zeros: vec![0.0; model.dof()],
        }
    }
}

/// Gravity load `g(q)` (N·m or N per joint).
pub fn gravload(model: &Model, ws: &mut Workspace, q: &[f64], out: &mut [f64]) {
    let z = &ws.zeros;
    rne(
        model,
        &mut ws.rne,
        q,
        z,
        z,
        RneTerms::rigid(model.gravity()),
        out,
    );
}

/// Coriolis and centripetal vector `C(q, q̇) q̇` (no gravity, no friction).
pub fn coriolis(model: &Model, ws: &mut Workspace, q: &[f64], qd: &[f64], out: &mut [f64]) {
    let z = &ws.zeros;
    rne(
        model,
        &mut ws.rne,
        q,
        qd,
        z,
        RneTerms::rigid(Vector3::zeros()),
        out,
    );
}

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
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
    qdd_out: &mut [f64],
) -> Result<(), FdynError> {
    let n = model.dof();
    // τ evaluated with q̈ = 0 is C q̇ + g − friction: the bias to subtract.
    let mut bias = vec![0.0; n];
    let z = &ws.zeros;
    rne(
        model,
        &mut ws.rne,
        q,
        qd,
        z,
        RneTerms::full(model),
        &mut bias,
    );
    let mut m = DMatrix::zeros(n, n);
    inertia_matrix(model, &mut ws.crba, q, &mut m);
    let rhs = DVector::from_iterator(n, tau.iter().zip(&bias).map(|(t, b)| t - b));
    let chol = m.cholesky().ok_or(FdynError::SingularInertia)?;
    let qdd = chol.solve(&rhs);
    qdd_out.copy_from_slice(qdd.as_slice());
    Ok(())
}
