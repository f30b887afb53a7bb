//! Joint friction: viscous and Coulomb, reflected through the gear ratio.

use crate::model::{LinkConst, Model};

/// The torque joint friction exerts, `−(G²·B·q̇ + |G|·Tc±)` per joint (N·m or N), for joint
/// velocities `qd` (rad/s or m/s).
pub fn friction(model: &Model, qd: &[f64], out: &mut [f64]) {
    for ((link, &v), f) in model.links().iter().zip(qd).zip(out.iter_mut()) {
        *f = friction_one(link, v);
    }
}

/// [`friction`] of one joint at velocity `qd`; Tc+ for `qd > 0`, Tc− for `qd < 0`, none at rest.
#[inline]
pub(crate) fn friction_one(link: &LinkConst, qd: f64) -> f64 {
    let coulomb = if qd > 0.0 {
        link.coulomb[0]
    } else if qd < 0.0 {
        link.coulomb[1]
    } else {
        0.0
    };
    -(link.viscous * qd + coulomb)
}
