//! The motion a controller tracks: a sampled joint trajectory read at any time by quintic
//! Hermite interpolation (exact for the quintic segments the planner makes), or a pose to hold.

use crate::trajectory::JointTrajectory;

/// A reference motion `q_ref(t)`, `q̇_ref(t)`, `q̈_ref(t)`.
#[derive(Clone, Debug)]
pub struct Reference {
    traj: JointTrajectory,
}

impl Reference {
    /// Holds `q` (rad or m) at rest for all time.
    pub fn hold(q: &[f64]) -> Self {
        let zero = vec![0.0; q.len()];
        Reference {
            traj: JointTrajectory {
                t: vec![0.0],
                q: vec![q.to_vec()],
                qd: vec![zero.clone()],
                qdd: vec![zero],
            },
        }
    }

    /// Follows a sampled trajectory (times ascending); before its start it holds the first
    /// sample, after its end the last one at rest. `None` when it has no sample.
    pub fn follow(traj: JointTrajectory) -> Option<Self> {
        (!traj.t.is_empty()).then_some(Reference { traj })
    }

    /// Joint values at the reference's start (rad or m).
    pub fn q_start(&self) -> &[f64] {
        &self.traj.q[0]
    }

    /// Time of the last sample (s).
    pub fn end_s(&self) -> f64 {
        *self.traj.t.last().expect("a reference has a sample")
    }

    /// The reference at time `t_s` (s) into `q`, `qd`, `qdd`.
    pub fn at(&self, t_s: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let tr = &self.traj;
        let last = tr.t.len() - 1;
        if !(t_s > tr.t[0]) || last == 0 {
            q.copy_from_slice(&tr.q[0]);
            qd.copy_from_slice(&tr.qd[0]);
            qdd.copy_from_slice(&tr.qdd[0]);
            return;
        }
        if t_s >= tr.t[last] {
            q.copy_from_slice(&tr.q[last]);
            qd.fill(0.0);
            qdd.fill(0.0);
            return;
        }
        // The segment [k, k+1] that holds t.
        let k = tr.t.partition_point(|&tk| tk <= t_s) - 1;
        let h = tr.t[k + 1] - tr.t[k];
        let s = (t_s - tr.t[k]) / h;
        for j in 0..q.len() {
            let (p0, v0, a0) = (tr.q[k][j], tr.qd[k][j] * h, tr.qdd[k][j] * h * h);
            let (p1, v1, a1) = (
                tr.q[k + 1][j],
                tr.qd[k + 1][j] * h,
                tr.qdd[k + 1][j] * h * h,
            );
            let dp = p1 - p0;
            let c3 = 10.0 * dp - 6.0 * v0 - 4.0 * v1 - 1.5 * a0 + 0.5 * a1;
            let c4 = -15.0 * dp + 8.0 * v0 + 7.0 * v1 + 1.5 * a0 - a1;
            let c5 = 6.0 * dp - 3.0 * v0 - 3.0 * v1 - 0.5 * a0 + 0.5 * a1;
            let c2 = 0.5 * a0;
            q[j] = p0 + s * (v0 + s * (c2 + s * (c3 + s * (c4 + s * c5))));
            qd[j] = (v0 + s * (2.0 * c2 + s * (3.0 * c3 + s * (4.0 * c4 + s * 5.0 * c5)))) / h;
            qdd[j] = (2.0 * c2 + s * (6.0 * c3 + s * (12.0 * c4 + s * 20.0 * c5))) / (h * h);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trajectory::{jtraj, linspace};

    #[test]
    fn interpolation_between_samples_is_exact_for_a_quintic() {
        let (q0, qf) = ([0.0, 1.0], [2.0, -1.0]);
        let coarse = jtraj(&q0, &qf, &linspace(2.0, 11));
        let fine_t = [0.05, 0.37, 1.0, 1.234, 1.999];
        let fine = jtraj(&q0, &qf, &linspace(2.0, 2001));
        let r = Reference::follow(coarse).unwrap();
        let (mut q, mut qd, mut qdd) = ([0.0; 2], [0.0; 2], [0.0; 2]);
        for t in fine_t {
            r.at(t, &mut q, &mut qd, &mut qdd);
            let k = (t * 1000.0).round() as usize;
            assert!((fine.t[k] - t).abs() < 1e-12);
            for j in 0..2 {
                assert!((q[j] - fine.q[k][j]).abs() < 1e-12, "q at {t}");
                assert!((qd[j] - fine.qd[k][j]).abs() < 1e-10, "qd at {t}");
                assert!((qdd[j] - fine.qdd[k][j]).abs() < 1e-8, "qdd at {t}");
            }
        }
        r.at(5.0, &mut q, &mut qd, &mut qdd);
        assert_eq!((q, qd, qdd), (qf, [0.0; 2], [0.0; 2]));
    }
}
