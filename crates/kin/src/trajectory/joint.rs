//! Joint-space trajectories: the sampled form every trajectory returns, and single-segment
//! quintic and trapezoidal moves between two configurations.

use super::profile::{quintic, trapezoidal, Profile1d};
use crate::data::Data;
use crate::dynamics::{rne, RneTerms};
use crate::model::Model;

/// A sampled joint trajectory: `q[k]` is the configuration at `t[k]`.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct JointTrajectory {
    /// Sample times (s).
    pub t: Vec<f64>,
    /// Positions (rad or m), one vector per sample.
    pub q: Vec<Vec<f64>>,
    /// Velocities (rad/s or m/s).
    pub qd: Vec<Vec<f64>>,
    /// Accelerations (rad/s² or m/s²).
    pub qdd: Vec<Vec<f64>>,
}

impl JointTrajectory {
    pub(crate) fn with_capacity(t: &[f64]) -> Self {
        JointTrajectory {
            t: t.to_vec(),
            q: Vec::with_capacity(t.len()),
            qd: Vec::with_capacity(t.len()),
            qdd: Vec::with_capacity(t.len()),
        }
    }

    /// Joint torques along the trajectory by RNE with the model's gravity and friction (N·m or N).
    pub fn torques(&self, model: &Model) -> Vec<Vec<f64>> {
        let mut data = Data::new(model);
        let terms = RneTerms::full(model);
        (0..self.t.len())
            .map(|k| {
                let mut tau = vec![0.0; model.dof()];
                rne(
                    model,
                    &mut data,
                    &self.q[k],
                    &self.qd[k],
                    &self.qdd[k],
                    terms,
                    &mut tau,
                );
                tau
            })
            .collect()
    }
}

/// Samples a per-joint 1-D profile builder at times `t` (s), the profiles spanning `[0, max t]`.
fn sample_joints(
    q0: &[f64],
    qf: &[f64],
    t: &[f64],
    make: impl Fn(f64, f64, f64) -> Profile1d,
) -> JointTrajectory {
    let duration = t.iter().cloned().fold(0.0, f64::max);
    let profiles: Vec<Profile1d> = q0
        .iter()
        .zip(qf)
        .map(|(&a, &b)| make(a, b, duration))
        .collect();
    let mut out = JointTrajectory::with_capacity(t);
    for &tk in t {
        let (mut q, mut qd, mut qdd) = (
            Vec::with_capacity(q0.len()),
            Vec::with_capacity(q0.len()),
            Vec::with_capacity(q0.len()),
        );
        for p in &profiles {
            let (x, v, a) = p.eval(tk);
            q.push(x);
            qd.push(v);
            qdd.push(a);
        }
        out.q.push(q);
        out.qd.push(qd);
        out.qdd.push(qdd);
    }
    out
}

/// Quintic joint trajectory from `q0` to `qf` with zero boundary velocity and acceleration,
/// lasting `max(t)` seconds (the Toolbox's `jtraj` with a time vector).
pub fn jtraj(q0: &[f64], qf: &[f64], t: &[f64]) -> JointTrajectory {
    assert_eq!(q0.len(), qf.len(), "jtraj: q0 and qf differ in length");
    sample_joints(q0, qf, t, |a, b, dur| quintic(a, b, 0.0, 0.0, dur))
}

/// Trapezoidal-velocity (LSPB) joint trajectory lasting `max(t)` seconds, cruise velocity 1.5×
/// the average (the Toolbox's default).
pub fn lspb(q0: &[f64], qf: &[f64], t: &[f64]) -> JointTrajectory {
    assert_eq!(q0.len(), qf.len(), "lspb: q0 and qf differ in length");
    sample_joints(q0, qf, t, |a, b, dur| trapezoidal(a, b, dur, None))
}

/// `n` evenly spaced times from 0 to `duration` (s), inclusive.
pub fn linspace(duration: f64, n: usize) -> Vec<f64> {
    match n {
        0 => Vec::new(),
        1 => vec![0.0],
        _ => (0..n)
            .map(|k| duration * k as f64 / (n - 1) as f64)
            .collect(),
    }
}
