//! Standard and modified Denavit–Hartenberg link transforms.

use nalgebra::{Matrix3, Rotation3, Translation3};

use crate::model::{Convention, LinkConst};
use crate::Pose;

/// `A_i` for joint value `q` (rad or m): the transform from frame i−1 to frame i.
#[inline(always)]
pub fn link_transform(convention: Convention, link: &LinkConst, q: f64) -> Pose {
    let (theta, d) = joint_theta_d(link, q);
    link_transform_trig(convention, link, crate::trig::sin_cos(theta), d)
}

/// `A_i` from `(sin θ, cos θ)` and `d` (m) already computed.
#[inline(always)]
pub fn link_transform_trig(
    convention: Convention,
    link: &LinkConst,
    (st, ct): (f64, f64),
    d: f64,
) -> Pose {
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

/// Joints per block in [`for_each_accumulated`]: their sines and cosines are computed together,
/// ahead of the dependent chain of frame products, so the CPU overlaps them.
const TRIG_BLOCK: usize = 8;

/// `t ← t · A_i` in place for joint `i` with `(sin θ, cos θ)` and `d` given, using the DH
/// structure (24 multiplies for the rotation, no intermediate matrix).
#[inline(always)]
fn accumulate_trig(
    convention: Convention,
    link: &LinkConst,
    (st, ct): (f64, f64),
    d: f64,
    t: &mut Pose,
) {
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

/// Walks the chain from `t` (the world → base pose): after joint `i`'s transform is applied,
/// calls `visit(i, &t)`. The hot loop of FK, Jacobians and IK; allocation-free.
#[inline(always)]
pub fn for_each_accumulated(
    model: &crate::Model,
    q: &[f64],
    t: &mut Pose,
    mut visit: impl FnMut(usize, &Pose),
) {
    let conv = model.convention();
    let links = model.links();
    let mut trig = [(0.0, 0.0); TRIG_BLOCK];
    let mut dist = [0.0; TRIG_BLOCK];
    for start in (0..links.len()).step_by(TRIG_BLOCK) {
        let end = (start + TRIG_BLOCK).min(links.len());
        for k in start..end {
            let (theta, d) = joint_theta_d(&links[k], q[k]);
            trig[k - start] = crate::trig::sin_cos(theta);
            dist[k - start] = d;
        }
        for k in start..end {
            accumulate_trig(conv, &links[k], trig[k - start], dist[k - start], t);
            visit(k, t);
        }
    }
}
