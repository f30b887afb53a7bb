//! The velocity and gravity terms of the equation of motion, from RNE with q̈ = 0.

use nalgebra::Vector3;

use super::rne::rne;
use super::terms::RneTerms;
use crate::data::Data;
use crate::model::Model;

/// Gravity load `g(q)` (N·m or N per joint) at joint values `q` (rad or m).
pub fn gravload(model: &Model, data: &mut Data, q: &[f64], out: &mut [f64]) {
    let z = std::mem::take(&mut data.zeros);
    rne(
        model,
        data,
        q,
        &z,
        &z,
        RneTerms::rigid(model.gravity()),
        out,
    );
    data.zeros = z;
}

/// Coriolis and centripetal vector `C(q, q̇) q̇` (no gravity, no friction; N·m or N).
pub fn coriolis(model: &Model, data: &mut Data, q: &[f64], qd: &[f64], out: &mut [f64]) {
    let z = std::mem::take(&mut data.zeros);
    rne(
        model,
        data,
        q,
        qd,
        &z,
        RneTerms::rigid(Vector3::zeros()),
        out,
    );
    data.zeros = z;
}
