//! Standard and modified Denavit–Hartenberg link transforms.

use nalgebra::{Matrix3, Rotation3, Translation3};

use crate::model::{Convention, LinkConst};
use crate::Pose;

/// `A_i` for joint value `q` (rad or m): the transform from frame i−1 to frame i.
#[inline(always)]
pub fn link_transform(convention: Convention, link: &LinkConst, q: f64) -> Pose {
    let (theta, d) = joint_theta_d(link, q);
    let (st, ct) = crate::trig::sin_cos(theta);
    let (sa, ca) = (link.sin_alpha, link.cos_alpha);
    let a = link.a;
    let (r, p) = match convention {
        // Rz(θ) Tz(d) Tx(a) Rx(α)
        Convention::Standard => (
            Matrix3::new(ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0, sa, ca),
            Translation3::new(a * ct, a * st, d),
        ),
        // Rx(α) Tx(a) Rz(θ) Tz(d)
        Convention::Modified => (
            Matrix3::new(ct, -st, 0.0, st * ca, ct * ca, -sa, st * sa, ct * sa, ca),
            Translation3::new(a, -sa * d, ca * d),
        ),
    };
    Pose::from_parts(p, Rotation3::from_matrix_unchecked(r))
}

/// The DH θ (rad) and d (m) of a link at joint value `q`.
#[inline(always)]
pub fn joint_theta_d(link: &LinkConst, q: f64) -> (f64, f64) {
    if link.revolute {
        (q + link.offset, link.d)
    } else {
        (link.theta, q + link.offset)
    }
}
