//! Joint-space inertia matrix M(q) by the composite-rigid-body algorithm, in world axes about the
//! world origin, plus the reflected armature G²·Jm on the diagonal.

use nalgebra::{DMatrix, Matrix3, Vector3};

use crate::fk::link_frames;
use crate::model::{Convention, Model};
use crate::Pose;

/// Buffers for [`inertia_matrix`], allocated once per model.
#[derive(Clone, Debug)]
pub struct InertiaScratch {
    frames: Vec<Pose>,
    /// Per joint: the motion subspace at the world origin, (ω, v₀).
    axis: Vec<(Vector3<f64>, Vector3<f64>)>,
}

impl InertiaScratch {
    pub fn new(model: &Model) -> Self {
        let n = model.dof();
        InertiaScratch {
            frames: vec![Pose::identity(); n + 1],
            axis: vec![(Vector3::zeros(), Vector3::zeros()); n],
        }
    }
}

/// Fills the n×n matrix `m` with M(q) (kg·m², kg·m or kg per entry).
pub fn inertia_matrix(model: &Model, s: &mut InertiaScratch, q: &[f64], m: &mut DMatrix<f64>) {
    let n = model.dof();
    assert_eq!(m.shape(), (n, n), "inertia buffer must be n×n");
    link_frames(model, q, &mut s.frames);
    let axis_frame = match model.convention() {
        Convention::Standard => 0,
        Convention::Modified => 1,
    };
    for (i, link) in model.links().iter().enumerate() {
        let f = &s.frames[i + axis_frame];
        let z: Vector3<f64> = f.rotation.matrix().column(2).into_owned();
        s.axis[i] = if link.revolute {
            (z, f.translation.vector.cross(&z))
        } else {
            (Vector3::zeros(), z)
        };
    }
    // Composite of bodies j..n−1 about the world origin: mass, first moment h = Σ m c, inertia J.
    let mut mass = 0.0;
    let mut h = Vector3::zeros();
    let mut jo = Matrix3::zeros();
    for j in (0..n).rev() {
        let link = &model.links()[j];
        let body = &s.frames[j + 1];
        let r = body.rotation.matrix();
        let c = body.translation.vector + r * link.com;
        let i_com = r * link.inertia * r.transpose();
        mass += link.mass;
        h += link.mass * c;
        jo += i_com + link.mass * (Matrix3::identity() * c.norm_squared() - c * c.transpose());
        // Momentum of the composite moving with joint j's unit motion.
        let (wj, vj) = s.axis[j];
        let ang = jo * wj + h.cross(&vj);
        let lin = mass * vj + wj.cross(&h);
        for i in 0..=j {
            let (wi, vi) = &s.axis[i];
            let mij = wi.dot(&ang) + vi.dot(&lin);
            m[(i, j)] = mij;
            m[(j, i)] = mij;
        }
        m[(j, j)] += link.armature;
    }
}
