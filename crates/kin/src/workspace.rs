//! The reachable workspace, sampled: seeded random configurations within the joint limits, each
//! giving the tool position and the arm's translational manipulability there.

use crate::data::Data;
use crate::jacobian::{self, Axes};
use crate::model::Model;
use crate::rng::SplitMix64;

/// Numbers per sample: the tool position x, y, z (world, m) and the translational Yoshikawa
/// manipulability `sqrt(det(J_v J_vᵀ))` there (m³/s³ per unit joint speed³).
pub const STRIDE: usize = 4;
/// Samples the app takes unless told otherwise.
pub const DEFAULT_SAMPLES: usize = 20_000;
/// The most samples one request may take.
pub const MAX_SAMPLES: usize = 2_000_000;

/// A workspace sampling in progress, a few samples at a time ([`WorkspaceJob::step`]).
pub struct WorkspaceJob<'m> {
    model: &'m Model,
    data: Data,
    rng: SplitMix64,
    q: Vec<f64>,
    samples: usize,
    /// `samples × STRIDE` numbers when done.
    out: Vec<f32>,
}

impl<'m> WorkspaceJob<'m> {
    /// `samples` configurations drawn uniformly within the joint limits from `seed`
    /// (capped at [`MAX_SAMPLES`]).
    pub fn new(model: &'m Model, samples: usize, seed: u64) -> Self {
        let samples = samples.min(MAX_SAMPLES);
        WorkspaceJob {
            model,
            data: Data::new(model),
            rng: SplitMix64::new(seed),
            q: vec![0.0; model.dof()],
            samples,
            out: Vec::with_capacity(samples * STRIDE),
        }
    }

    /// Takes up to `max_samples` more samples; true when all are taken.
    pub fn step(&mut self, max_samples: usize) -> bool {
        for _ in 0..max_samples {
            if self.out.len() >= self.samples * STRIDE {
                break;
            }
            self.rng.config_within_limits(self.model, &mut self.q);
            let t_world_tool = jacobian::jacob0(self.model, &mut self.data, &self.q);
            let p = t_world_tool.translation.vector;
            let w = jacobian::manipulability(&self.data.jacob0, Axes::Trans);
            self.out
                .extend([p.x as f32, p.y as f32, p.z as f32, w as f32]);
        }
        self.out.len() >= self.samples * STRIDE
    }

    /// Share of the samples taken, 0 to 1.
    pub fn progress(&self) -> f64 {
        self.out.len() as f64 / (self.samples * STRIDE).max(1) as f64
    }

    /// The samples, [`STRIDE`] numbers each.
    pub fn finish(self) -> Vec<f32> {
        self.out
    }
}

/// Samples the workspace at once (see [`WorkspaceJob`]).
///
/// ```
/// use linklab_kin::{presets, workspace, Model};
/// let model = Model::new(presets::robot("planar3").unwrap()).unwrap();
/// let cloud = workspace::sample(&model, 1000, 7);
/// assert_eq!(cloud.len(), 1000 * workspace::STRIDE);
/// // A planar arm stays in its plane, within its reach (3 m).
/// assert!(cloud.chunks(4).all(|p| p[2].abs() < 1e-5 && (p[0].hypot(p[1])) <= 3.0 + 1e-5));
/// ```
pub fn sample(model: &Model, samples: usize, seed: u64) -> Vec<f32> {
    let mut job = WorkspaceJob::new(model, samples, seed);
    job.step(usize::MAX);
    job.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{fk, presets};

    #[test]
    fn samples_are_seeded_reachable_and_their_manipulability_matches_the_jacobian() {
        let model = Model::new(presets::robot("puma560").unwrap()).unwrap();
        let a = sample(&model, 500, 3);
        assert_eq!(a, sample(&model, 500, 3), "the same seed, the same cloud");
        assert_ne!(a, sample(&model, 500, 4));
        // Sliced or at once: the same samples.
        let mut job = WorkspaceJob::new(&model, 500, 3);
        while !job.step(37) {}
        assert_eq!(job.finish(), a);
        // Each point is the tool at some configuration within the limits: replay the seed.
        let mut rng = SplitMix64::new(3);
        let mut q = vec![0.0; 6];
        let mut data = Data::new(&model);
        for p in a.chunks(STRIDE).take(20) {
            rng.config_within_limits(&model, &mut q);
            let t = fk::end_effector(&model, &q).translation.vector;
            assert!((0..3).all(|k| (p[k] as f64 - t[k]).abs() < 1e-5));
            jacobian::jacob0(&model, &mut data, &q);
            let w = jacobian::manipulability(&data.jacob0, Axes::Trans);
            assert!((p[3] as f64 - w).abs() < 1e-6 * w.max(1.0));
            assert!(w >= 0.0);
        }
    }
}
