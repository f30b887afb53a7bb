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

/// `t ← t · A_i(q)` in place, using the DH structure (24 multiplies for the rotation instead of
/// a general 3×3 product, and no intermediate matrix). The hot loop of FK and IK.
#[inline(always)]
pub fn accumulate(convention: Convention, link: &LinkConst, q: f64, t: &mut Pose) {
    let (theta, d) = joint_theta_d(link, q);
    let (st, ct) = crate::trig::sin_cos(theta);
    let (sa, ca) = (link.sin_alpha, link.cos_alpha);
    let m = t.rotation.matrix_mut_unchecked();
    let c0 = m.column(0).into_owned();
    let c1 = m.column(1).into_owned();
    let c2 = m.column(2).into_owned();
    let p = &mut t.translation.vector;
    match convention {
        Convention::Standard => {
            // R·Rz(θ)·Rx(α); p += R·(a cθ, a sθ, d)
            let x = c0 * ct + c1 * st;
            let v = c1 * ct - c0 * st;
            *p += x * link.a + c2 * d;
            m.set_column(0, &x);
            m.set_column(1, &(v * ca + c2 * sa));
            m.set_column(2, &(c2 * ca - v * sa));
        }
        Convention::Modified => {
            // R·Rx(α)·Rz(θ); p += R·(a, −sα d, cα d)
            let w = c1 * ca + c2 * sa;
            let z = c2 * ca - c1 * sa;
            *p += c0 * link.a + z * d;
            m.set_column(0, &(c0 * ct + w * st));
            m.set_column(1, &(w * ct - c0 * st));
            m.set_column(2, &z);
        }
    }
}
