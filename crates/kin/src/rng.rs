//! A tiny seeded random generator (SplitMix64) so IK restarts, benches and tests are
//! deterministic for a given seed on every platform.

/// SplitMix64: fast, 64-bit state, good enough equidistribution for sampling configurations.
#[derive(Clone, Debug)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }

    /// A configuration uniformly within the model's joint limits, written into `q`.
    pub fn config_within_limits(&mut self, model: &crate::model::Model, q: &mut [f64]) {
        for (i, qi) in q.iter_mut().enumerate() {
            let [lo, hi] = model.qlim(i);
            *qi = self.uniform(lo, hi);
        }
    }
}

/// What `linklab bench` and the wasm bench cycle through, so that no result can be hoisted
/// out of their loops: `count` configurations within the joint limits (rad or m), then `count`
/// joint-rate vectors with entries uniform in [−1, 1) (rad/s or m/s), from seed 42.
pub fn benchmark_pool(model: &crate::model::Model, count: usize) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let n = model.dof();
    let mut rng = SplitMix64::new(42);
    let q = (0..count)
        .map(|_| {
            let mut q = vec![0.0; n];
            rng.config_within_limits(model, &mut q);
            q
        })
        .collect();
    let qd = (0..count)
        .map(|_| (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect())
        .collect();
    (q, qd)
}
