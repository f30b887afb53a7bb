//! Which terms [`super::rne::rne`] includes.

use nalgebra::Vector3;

use crate::model::Model;

/// Which terms [`super::rne::rne`] includes.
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
    /// Rigid body + armature only, in the given gravity (m/s²).
    pub fn rigid(gravity: Vector3<f64>) -> Self {
        RneTerms {
            gravity,
            friction: false,
        }
    }
}
