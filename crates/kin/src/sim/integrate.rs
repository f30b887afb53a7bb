//! Integrators of `ẏ = f(t, y)`: fixed-step classic Runge–Kutta 4 and adaptive Dormand–Prince
//! 5(4) with error control. Both keep `f` at the current point in `k1` between calls, and the
//! last evaluation each makes is at the point it returns, so the caller reads each sample's
//! torques from that evaluation.

use super::spec::SimStop;

/// The right-hand side of the simulated system.
pub(crate) trait Rhs {
    /// `dy = f(t, y)`; an error stops the simulation.
    fn eval(&mut self, t_s: f64, y: &[f64], dy: &mut [f64]) -> Result<(), SimStop>;
}

/// Classic RK4 buffers.
#[derive(Clone, Debug)]
pub(crate) struct Rk4 {
    k: [Vec<f64>; 3],
    y_stage: Vec<f64>,
}

impl Rk4 {
    pub(crate) fn new(len: usize) -> Self {
        Rk4 {
            k: std::array::from_fn(|_| vec![0.0; len]),
            y_stage: vec![0.0; len],
        }
    }

    /// One step of `h_s` from `t_s`: `y` becomes y(t + h) and `k1` f(t + h, y).
    pub(crate) fn step(
        &mut self,
        f: &mut impl Rhs,
        t_s: f64,
        h_s: f64,
        y: &mut [f64],
        k1: &mut [f64],
    ) -> Result<(), SimStop> {
        let [k2, k3, k4] = &mut self.k;
        let ys = &mut self.y_stage;
        axpy(ys, y, 0.5 * h_s, k1);
        f.eval(t_s + 0.5 * h_s, ys, k2)?;
        axpy(ys, y, 0.5 * h_s, k2);
        f.eval(t_s + 0.5 * h_s, ys, k3)?;
        axpy(ys, y, h_s, k3);
        f.eval(t_s + h_s, ys, k4)?;
        for i in 0..y.len() {
            y[i] += h_s / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
        f.eval(t_s + h_s, y, k1)
    }
}

/// `out = y + a·x`.
fn axpy(out: &mut [f64], y: &[f64], a: f64, x: &[f64]) {
    for ((o, yi), xi) in out.iter_mut().zip(y).zip(x) {
        *o = yi + a * xi;
    }
}

/// Dormand–Prince 5(4) tableau.
const C: [f64; 6] = [1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [&[f64]; 6] = [
    &[1.0 / 5.0],
    &[3.0 / 40.0, 9.0 / 40.0],
    &[44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0],
    &[
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
    ],
    &[
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
    ],
    &[
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// Fifth-order minus embedded fourth-order weights (the error estimate).
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Adaptive Dormand–Prince buffers and its step size.
#[derive(Clone, Debug)]
pub(crate) struct DormandPrince {
    /// Stages 2–7 (stage 1 is the caller's `k1`).
    k: [Vec<f64>; 6],
    y_new: Vec<f64>,
    /// Relative and absolute tolerance per component.
    rtol: f64,
    atol: f64,
    /// Next step to try (s).
    h_s: f64,
    /// Steps taken and rejected, for reports.
    pub(crate) accepted: usize,
    pub(crate) rejected: usize,
}

impl DormandPrince {
    pub(crate) fn new(len: usize, rtol: f64, atol: f64, h0_s: f64) -> Self {
        DormandPrince {
            k: std::array::from_fn(|_| vec![0.0; len]),
            y_new: vec![0.0; len],
            rtol,
            atol,
            h_s: h0_s,
            accepted: 0,
            rejected: 0,
        }
    }

    /// Integrates from `*t_s` to exactly `t_end_s` in as many error-controlled steps as needed;
    /// `y` and `k1` follow, as for [`Rk4::step`].
    pub(crate) fn advance(
        &mut self,
        f: &mut impl Rhs,
        t_s: &mut f64,
        t_end_s: f64,
        y: &mut [f64],
        k1: &mut [f64],
    ) -> Result<(), SimStop> {
        while *t_s < t_end_s {
            let remaining = t_end_s - *t_s;
            let last = self.h_s >= remaining * (1.0 - 1e-9);
            let h = if last { remaining } else { self.h_s };
            if !(h > 1e-12 * t_end_s.abs().max(1.0)) {
                return Err(SimStop::step_underflow(*t_s));
            }
            // Stages 2..7; stage 7 is at the new point and becomes the next k1 (FSAL).
            for s in 0..6 {
                for i in 0..y.len() {
                    let mut acc = A[s][0] * k1[i];
                    for (j, a) in A[s].iter().enumerate().skip(1) {
                        acc += a * self.k[j - 1][i];
                    }
                    self.y_new[i] = y[i] + h * acc;
                }
                f.eval(*t_s + C[s] * h, &self.y_new, &mut self.k[s])?;
            }
            let mut sum = 0.0;
            for i in 0..y.len() {
                let mut e = E[0] * k1[i];
                for (e_j, k_j) in E[1..].iter().zip(&self.k) {
                    e += e_j * k_j[i];
                }
                let scale = self.atol + self.rtol * y[i].abs().max(self.y_new[i].abs());
                sum += (h * e / scale).powi(2);
            }
            let norm = (sum / y.len() as f64).sqrt();
            let factor = if norm > 0.0 {
                (0.9 * norm.powf(-0.2)).clamp(0.2, 5.0)
            } else {
                5.0
            };
            if norm <= 1.0 {
                y.copy_from_slice(&self.y_new);
                k1.copy_from_slice(&self.k[5]);
                *t_s = if last { t_end_s } else { *t_s + h };
                self.accepted += 1;
                self.h_s = h * factor;
            } else {
                self.rejected += 1;
                self.h_s = h * factor.min(1.0);
            }
        }
        Ok(())
    }
}
