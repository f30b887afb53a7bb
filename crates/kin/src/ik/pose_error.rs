//! The IK error: position difference and angle-axis rotation error, masked row by row.

use std::f64::consts::PI;

use nalgebra::{Matrix3, Vector3, Vector6};

use crate::pose::Pose;

/// The mask as 0/1 row weights.
pub(crate) fn weights(mask: &[bool; 6]) -> [f64; 6] {
    let mut w = [0.0; 6];
    for (wi, &m) in w.iter_mut().zip(mask) {
        *wi = if m { 1.0 } else { 0.0 };
    }
    w
}

/// Angle-axis vector of a rotation matrix, robust near θ = 0 and θ = π.
pub(crate) fn log_so3(r: &Matrix3<f64>) -> Vector3<f64> {
    // v = 2 sinθ · a, tr − 1 = 2 cosθ.
    let v = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    );
    let s = v.norm();
    let c = r[(0, 0)] + r[(1, 1)] + r[(2, 2)] - 1.0;
    let theta = s.atan2(c);
    if !theta.is_finite() {
        return Vector3::zeros();
    }
    if theta < 3.0 {
        // θ/(2 sinθ) → 1/2 as θ → 0.
        return if s < 1e-300 { v * 0.5 } else { v * (theta / s) };
    }
    // Near π the skew part vanishes: take the axis from the symmetric part,
    // (R + Rᵀ)/2 = cosθ·I + (1 − cosθ)·a·aᵀ.
    let cos_t = (0.5 * c).clamp(-1.0, 1.0);
    let one_minus = 1.0 - cos_t; // ≥ 1 here
    let sym = (r + r.transpose()) * 0.5;
    let mut k = 0;
    for i in 1..3 {
        if sym[(i, i)] > sym[(k, k)] {
            k = i;
        }
    }
    let mut a = Vector3::zeros();
    for i in 0..3 {
        a[i] = (sym[(i, k)] - if i == k { cos_t } else { 0.0 }) / one_minus;
    }
    let na = a.norm();
    if !(na > 0.0) {
        return Vector3::zeros();
    }
    a /= na;
    if a.dot(&v) < 0.0 {
        a = -a;
    }
    a * theta.min(PI)
}

/// The masked error of the current tool pose against the target.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PoseErr {
    /// `[p_t − p ; log(R_t Rᵀ)]`, unmasked rows zeroed.
    pub e: Vector6<f64>,
    /// `½ eᵀe` (∞ when not finite).
    pub big_e: f64,
    /// Norm of the position rows (m).
    pub pos: f64,
    /// Norm of the rotation rows (rad).
    pub rot: f64,
}

/// The 6-vector `[dp; dw]` with each row scaled by its mask weight.
#[inline]
pub(crate) fn masked(dp: &Vector3<f64>, dw: &Vector3<f64>, w: &[f64; 6]) -> Vector6<f64> {
    Vector6::new(
        dp.x * w[0],
        dp.y * w[1],
        dp.z * w[2],
        dw.x * w[3],
        dw.y * w[4],
        dw.z * w[5],
    )
}

impl PoseErr {
    #[inline]
    pub fn new(target: &Pose, t: &Pose, w: &[f64; 6]) -> Self {
        let dp = target.translation.vector - t.translation.vector;
        let r_err = target.rotation.matrix() * t.rotation.matrix().transpose();
        Self::from_e(masked(&dp, &log_so3(&r_err), w))
    }

    #[inline]
    pub fn from_e(e: Vector6<f64>) -> Self {
        let p2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
        let r2 = e[3] * e[3] + e[4] * e[4] + e[5] * e[5];
        let mut big_e = 0.5 * (p2 + r2);
        if !big_e.is_finite() {
            big_e = f64::INFINITY;
        }
        PoseErr {
            e,
            big_e,
            pos: p2.sqrt(),
            rot: r2.sqrt(),
        }
    }

    #[inline]
    pub fn within(&self, tol_pos: f64, tol_rot: f64) -> bool {
        self.pos <= tol_pos && self.rot <= tol_rot
    }
}
