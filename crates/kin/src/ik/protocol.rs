//! The TRAC-IK style benchmark: random reachable targets, one solve each from the middle of the
//! limits, success checked independently.

#[cfg(not(target_family = "wasm"))]
use super::lm::LevenbergMarquardt;
#[cfg(not(target_family = "wasm"))]
use super::types::{IkOptions, IkSolver, IkTarget};
#[cfg(not(target_family = "wasm"))]
use crate::{fk, model::Model, rng::SplitMix64};

/// Success tolerance of the protocol: position (m) and rotation angle (rad).
pub const PROTOCOL_TOL: f64 = 1e-6;

/// What [`trac_ik_protocol`] measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProtocolStats {
    pub samples: usize,
    pub successes: usize,
    /// `successes / samples` (0 for no samples).
    pub success_rate: f64,
    /// Wall time per solve, failures included (ns).
    pub ns_mean: f64,
    pub ns_median: f64,
    pub ns_min: f64,
}

/// For each of `samples` configurations drawn uniformly within the limits (SplitMix64 from
/// `seed`), solves for its FK pose with the default solver and options (restart seed derived
/// from `seed`) from [`Model::q_mid`]. A sample succeeds when an independent FK of the returned
/// `q` is within 1e-6 m and 1e-6 rad of the target and `q` is within the limits, whatever status
/// the solver reported. Times each solve with `std::time::Instant` (not available on wasm).
#[cfg(not(target_family = "wasm"))]
pub fn trac_ik_protocol(model: &Model, samples: usize, seed: u64) -> ProtocolStats {
    let opts = IkOptions {
        seed: restart_seed(seed),
        ..IkOptions::default()
    };
    protocol_with(
        model,
        &mut LevenbergMarquardt::new(model),
        &opts,
        samples,
        seed,
    )
}

/// The restart seed [`trac_ik_protocol`] gives the solver: derived from, but not equal to, the
/// sampling seed (so no restart starts at the very configuration a target came from).
pub fn restart_seed(seed: u64) -> u64 {
    crate::rng::SplitMix64::new(seed ^ 0xA076_1D64_78BD_642F).next_u64()
}

/// [`trac_ik_protocol`] with any solver and options (the solver must be built for `model`).
#[cfg(not(target_family = "wasm"))]
pub fn protocol_with<S: IkSolver>(
    model: &Model,
    solver: &mut S,
    opts: &IkOptions,
    samples: usize,
    seed: u64,
) -> ProtocolStats {
    use std::time::Instant;

    let n = model.dof();
    let mut rng = SplitMix64::new(seed);
    let q_mid = model.q_mid();
    let mut q_true = vec![0.0; n];
    let mut times = Vec::with_capacity(samples);
    let mut successes = 0;
    for _ in 0..samples {
        rng.config_within_limits(model, &mut q_true);
        let t = fk::end_effector(model, &q_true);
        let target = IkTarget::pose(t);
        let start = Instant::now();
        let r = solver.solve(&target, &q_mid, opts);
        times.push(start.elapsed().as_nanos() as f64);
        if r.q.len() != n {
            continue;
        }
        let t_got = fk::end_effector(model, &r.q);
        let pos = (t.translation.vector - t_got.translation.vector).norm();
        let rot = rotation_angle(&(t.rotation.matrix().transpose() * t_got.rotation.matrix()));
        let within = r.q.iter().enumerate().all(|(i, &qi)| {
            let [lo, hi] = model.qlim(i);
            qi >= lo && qi <= hi
        });
        if pos <= PROTOCOL_TOL && rot <= PROTOCOL_TOL && within {
            successes += 1;
        }
    }
    let (ns_mean, ns_median, ns_min) = if times.is_empty() {
        (0.0, 0.0, 0.0)
    } else {
        let mean = times.iter().sum::<f64>() / times.len() as f64;
        times.sort_by(f64::total_cmp);
        let k = times.len();
        let median = if k % 2 == 1 {
            times[k / 2]
        } else {
            0.5 * (times[k / 2 - 1] + times[k / 2])
        };
        (mean, median, times[0])
    };
    ProtocolStats {
        samples,
        successes,
        success_rate: if samples > 0 {
            successes as f64 / samples as f64
        } else {
            0.0
        },
        ns_mean,
        ns_median,
        ns_min,
    }
}

/// Angle of a rotation matrix (rad) from `atan2(|vee(R − Rᵀ)|/2, (tr R − 1)/2)`, accurate near
/// 0 (where an `acos` of the trace is not, and gives NaN past 1).
pub fn rotation_angle(r: &nalgebra::Matrix3<f64>) -> f64 {
    let v = nalgebra::Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    );
    (0.5 * v.norm()).atan2(0.5 * (r.trace() - 1.0))
}
