//! The arm's mechanical energy: kinetic `½ q̇ᵀ M(q) q̇` (links and reflected motor inertia) plus
//! the links' potential energy in gravity.

use nalgebra::{DMatrix, Point3};

use crate::data::Data;
use crate::fk;
use crate::model::Model;

/// Kinetic energy (J) for velocities `qd` and the inertia matrix `m` at the same q.
pub fn kinetic(m: &DMatrix<f64>, qd: &[f64]) -> f64 {
    let n = qd.len();
    let mut e = 0.0;
    for i in 0..n {
        let mut row = 0.0;
        for j in 0..n {
            row += m[(i, j)] * qd[j];
        }
        e += qd[i] * row;
    }
    0.5 * e
}

/// Potential energy (J) at `q`, zero at the world origin: `−Σ mᵢ g·cᵢ` over the links' centres
/// of mass (a payload is part of the last link). Writes the link frames into `data`.
pub fn potential(model: &Model, data: &mut Data, q: &[f64]) -> f64 {
    fk::link_frames(model, data, q);
    let g = model.gravity();
    model
        .links()
        .iter()
        .zip(&data.t_world_frames[1..])
        .map(|(link, t_world_link)| {
            let c_world = t_world_link * Point3::from(link.com);
            -link.mass * g.dot(&c_world.coords)
        })
        .sum()
}
