//! Cartesian straight-line paths: position linear and orientation by quaternion slerp along a
//! trapezoidal path parameter, solved into joint space by IK sample by sample.

use nalgebra::{Quaternion, Translation3, UnitQuaternion};

use super::joint::JointTrajectory;
use super::profile::trapezoidal;
use crate::pose::Pose;

/// Poses from `t0` to `t1` at times `t` (s) along a trapezoidal path parameter s ∈ [0, 1]
/// (the Toolbox's `ctraj`). Also returns the s values.
pub fn ctraj_poses(t0: &Pose, t1: &Pose, t: &[f64]) -> (Vec<Pose>, Vec<f64>) {
    let duration = t.iter().cloned().fold(0.0, f64::max);
    let profile = trapezoidal(0.0, 1.0, duration, None);
    let q0 = UnitQuaternion::from_rotation_matrix(&t0.rotation);
    let q1 = UnitQuaternion::from_rotation_matrix(&t1.rotation);
    let p0 = t0.translation.vector;
    let p1 = t1.translation.vector;
    let mut poses = Vec::with_capacity(t.len());
    let mut s_values = Vec::with_capacity(t.len());
    for &tk in t {
        let s = if duration > 0.0 {
            profile.eval(tk).0
        } else {
            1.0
        };
        let p = p0 + (p1 - p0) * s;
        let r = slerp_shortest(&q0, &q1, s).to_rotation_matrix();
        poses.push(Pose::from_parts(Translation3::from(p), r));
        s_values.push(s);
    }
    (poses, s_values)
}

/// Slerp along the shorter arc. (The reference data's `ctraj` follow the shorter arc too,
/// though its conventions note says `shortest=False`: the Cobra 600 case settles it.)
fn slerp_shortest(
    q0: &UnitQuaternion<f64>,
    q1: &UnitQuaternion<f64>,
    s: f64,
) -> UnitQuaternion<f64> {
    let (a, mut b) = (q0.into_inner(), q1.into_inner());
    let mut dot = a.coords.dot(&b.coords);
    if dot < 0.0 {
        b = -b;
        dot = -dot;
    }
    let theta = dot.clamp(-1.0, 1.0).acos();
    if theta < 1e-12 {
        return *q0;
    }
    let q: Quaternion<f64> = (a * ((1.0 - s) * theta).sin() + b * (s * theta).sin()) / theta.sin();
    UnitQuaternion::from_quaternion(q)
}

/// Why a Cartesian path could not be followed.
#[derive(Clone, Debug, PartialEq)]
pub struct CartesianError {
    /// The first sample (0-based) IK could not solve.
    pub sample: usize,
    /// Time of that sample (s).
    pub t: f64,
    /// What IK said.
    pub reason: String,
}

impl std::fmt::Display for CartesianError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "the straight line cannot be followed at t = {:.3} s (sample {}): {}",
            self.t,
            self.sample + 1,
            self.reason
        )
    }
}

impl std::error::Error for CartesianError {}

/// Joint trajectory along the straight line `t0 → t1` at times `t` (s), each sample solved by
/// `solve(target, seed)` seeded with the previous solution (the first with `q_seed`).
/// Velocities and accelerations are central finite differences of the solved samples.
pub fn cartesian_path(
    t0: &Pose,
    t1: &Pose,
    t: &[f64],
    q_seed: &[f64],
    mut solve: impl FnMut(&Pose, &[f64]) -> Result<Vec<f64>, String>,
) -> Result<JointTrajectory, CartesianError> {
    let (poses, _) = ctraj_poses(t0, t1, t);
    let mut out = JointTrajectory::with_capacity(t);
    let mut seed = q_seed.to_vec();
    for (k, pose) in poses.iter().enumerate() {
        let q = solve(pose, &seed).map_err(|reason| CartesianError {
            sample: k,
            t: t[k],
            reason,
        })?;
        seed.clone_from(&q);
        out.q.push(q);
    }
    out.qd = central_difference(t, &out.q);
    out.qdd = central_difference(t, &out.qd);
    Ok(out)
}

/// The central finite difference `(x[k+1] − x[k−1]) / (t[k+1] − t[k−1])` of sampled vectors `x`
/// at times `t` (s), one-sided at the ends; 0 where the times coincide.
pub(crate) fn central_difference(t: &[f64], x: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let m = t.len();
    (0..m)
        .map(|k| {
            let (a, b) = (k.saturating_sub(1), (k + 1).min(m - 1));
            let dt = t[b] - t[a];
            x[a].iter()
                .zip(&x[b])
                .map(|(xa, xb)| if dt > 0.0 { (xb - xa) / dt } else { 0.0 })
                .collect()
        })
        .collect()
}
