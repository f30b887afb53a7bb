//! Recursive Newton–Euler inverse dynamics for standard and modified DH, with armature and
//! friction. Quantities are expressed in each link's own frame.

use nalgebra::Vector3;

use super::friction::friction_one;
use super::terms::RneTerms;
use crate::data::Data;
use crate::dh::{for_each_joint_trig, link_transform_trig};
use crate::model::Model;
use crate::robot::Convention;

const Z: Vector3<f64> = Vector3::new(0.0, 0.0, 1.0);

/// Joint torques/forces `τ` (N·m or N) for motion `q`, `q̇`, `q̈` (rad, rad/s, rad/s² or m…):
/// rigid body + reflected armature `G²·Jm·q̈`, minus friction when `terms.friction`.
///
/// ```
/// use linklab_kin::dynamics::{rne, RneTerms};
/// use linklab_kin::{presets, Data, Model};
/// let model = Model::new(presets::robot("puma560").unwrap()).unwrap();
/// let mut data = Data::new(&model);
/// let (q, zero) = ([0.0, 0.8, -0.4, 0.0, 0.3, 0.0], [0.0; 6]);
/// let mut tau = [0.0; 6];
/// rne(&model, &mut data, &q, &zero, &zero, RneTerms::full(&model), &mut tau);
/// // At rest only gravity acts: the base joint (vertical axis) holds no torque.
/// assert!(tau[0].abs() < 1e-9 && tau[1].abs() > 1.0);
/// ```
#[allow(clippy::too_many_arguments)]
pub fn rne(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    terms: RneTerms,
    tau: &mut [f64],
) {
    let n = model.dof();
    assert!(
        q.len() == n && qd.len() == n && qdd.len() == n && tau.len() == n,
        "rne: wrong vector length"
    );
    let conv = model.convention();
    let links = model.links();
    // The base accelerates upwards at −g: gravity enters as a fictitious base acceleration.
    let r_world_base = model.t_world_base().rotation.matrix();
    let mut w = Vector3::zeros();
    let mut wd = Vector3::zeros();
    let mut vd: Vector3<f64> = r_world_base.transpose() * (-terms.gravity);
    // All the trigonometry first: independent of the recursion, so it overlaps well.
    let trig = &mut data.trig;
    for_each_joint_trig(links, q, |i, _, sc, d| trig[i] = (sc, d));
    let s = &mut data.rne;

    for i in 0..n {
        let link = &links[i];
        let (sc, d) = data.trig[i];
        let a = link_transform_trig(conv, link, model.fixed(i), sc, d);
        let r = *a.rotation.matrix();
        let rt = r.transpose();
        let p_prev_i = a.translation.vector; // origin i in frame i−1
        match conv {
            Convention::Standard => {
                // Joint i turns/slides about z_{i-1}; body i's origin is at p* from it (frame i).
                let pstar = rt * p_prev_i;
                if link.revolute {
                    let w_new = rt * (w + Z * qd[i]);
                    wd = rt * (wd + Z * qdd[i] + w.cross(&(Z * qd[i])));
                    w = w_new;
                    vd = wd.cross(&pstar) + w.cross(&w.cross(&pstar)) + rt * vd;
                } else {
                    w = rt * w;
                    wd = rt * wd;
                    let z_i = rt * Z;
                    vd = rt * (Z * qdd[i] + vd)
                        + wd.cross(&pstar)
                        + 2.0 * w.cross(&(z_i * qd[i]))
                        + w.cross(&w.cross(&pstar));
                }
                s.p[i] = pstar;
            }
            Convention::Modified | Convention::General => {
                // Joint i turns/slides about z_i at origin i, located at p in frame i−1.
                let p = p_prev_i;
                let vd_origin = rt * (wd.cross(&p) + w.cross(&w.cross(&p)) + vd);
                if link.revolute {
                    let w_rot = rt * w;
                    w = w_rot + Z * qd[i];
                    wd = rt * wd + w_rot.cross(&(Z * qd[i])) + Z * qdd[i];
                    vd = vd_origin;
                } else {
                    w = rt * w;
                    wd = rt * wd;
                    vd = vd_origin + 2.0 * w.cross(&(Z * qd[i])) + Z * qdd[i];
                }
                s.p[i] = p;
            }
        }
        s.r_prev_i[i] = r;
        let c = link.com;
        let vcd = wd.cross(&c) + w.cross(&w.cross(&c)) + vd;
        s.force[i] = link.mass * vcd;
        s.moment[i] = link.inertia * wd + w.cross(&(link.inertia * w));
    }

    // Backward: f = force on link i from link i−1; nm = moment about the joint-axis point.
    let mut f = Vector3::zeros();
    let mut nm = Vector3::zeros();
    for i in (0..n).rev() {
        let link = &links[i];
        let (f_child, n_child) = if i + 1 < n {
            let r = &s.r_prev_i[i + 1];
            (r * f, r * nm)
        } else {
            (Vector3::zeros(), Vector3::zeros())
        };
        let (t_rigid, f_new, n_new) = match conv {
            Convention::Standard => {
                // Child joint axis point is this link's origin, at p*_i from our axis point.
                let pstar = s.p[i];
                let f_new = s.force[i] + f_child;
                let n_new = n_child
                    + pstar.cross(&f_child)
                    + (pstar + link.com).cross(&s.force[i])
                    + s.moment[i];
                let axis = s.r_prev_i[i].transpose() * Z; // z_{i-1} in frame i
                let t = if link.revolute {
                    n_new.dot(&axis)
                } else {
                    f_new.dot(&axis)
                };
                (t, f_new, n_new)
            }
            Convention::Modified | Convention::General => {
                // Child joint origin is at p_{i+1} in this frame; our axis point is our origin.
                let p_child = if i + 1 < n {
                    s.p[i + 1]
                } else {
                    Vector3::zeros()
                };
                let f_new = s.force[i] + f_child;
                let n_new =
                    s.moment[i] + n_child + link.com.cross(&s.force[i]) + p_child.cross(&f_child);
                let t = if link.revolute { n_new.z } else { f_new.z };
                (t, f_new, n_new)
            }
        };
        f = f_new;
        nm = n_new;
        let mut t = t_rigid + link.armature * qdd[i];
        if terms.friction {
            t -= friction_one(link, qd[i]);
        }
        tau[i] = t;
    }
}
