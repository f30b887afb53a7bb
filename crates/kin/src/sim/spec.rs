//! A simulation's settings ([`SimSpec`]) and what it produces ([`SimSample`], [`SimRun`],
//! [`SimStop`]).

use serde::{Deserialize, Serialize};

use super::control::Controller;
use crate::human::quantity;
use crate::model::Model;
use crate::validate::{Issues, ValidationError};

/// Default sample interval and RK4 step (s).
pub const DEFAULT_DT_S: f64 = 1e-3;
/// Default Coulomb smoothing velocity (rad/s or m/s).
pub const DEFAULT_COULOMB_SMOOTHING: f64 = 1e-2;
/// Default tolerances of the adaptive integrator (relative, absolute).
pub const DEFAULT_TOLERANCES: (f64, f64) = (1e-6, 1e-9);
/// The most samples one simulation may produce.
pub const MAX_SAMPLES: f64 = 2.0e6;
/// Joint speeds beyond these are divergence, not motion (rad/s, m/s).
pub const MAX_SPEED: (f64, f64) = (1.0e3, 1.0e2);

/// How the state is advanced.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Integrator {
    /// Classic Runge–Kutta 4 with the fixed step [`SimSpec::dt_s`].
    #[default]
    Rk4,
    /// Dormand–Prince 5(4) with error control; [`SimSpec::dt_s`] is then only the sample interval.
    Adaptive,
}

/// One simulation's settings (the arm, its payload and its friction come from the [`Model`]).
#[derive(Clone, Debug, PartialEq)]
pub struct SimSpec {
    /// Initial joint values (rad or m) and velocities (rad/s or m/s).
    pub q0: Vec<f64>,
    pub qd0: Vec<f64>,
    /// Simulated time (s).
    pub duration_s: f64,
    /// Sample interval, and RK4's step (s).
    pub dt_s: f64,
    pub integrator: Integrator,
    /// Adaptive integrator: relative and absolute tolerance per state component.
    pub rtol: f64,
    pub atol: f64,
    pub controller: Controller,
    /// The controller's model believes the payload `1 + error` times as heavy as it is
    /// (mass and inertia; 0.2 = 20 % heavier). Computed torque and gravity compensation use it.
    pub model_payload_error: f64,
    /// Coulomb smoothing velocity `v_s` (rad/s or m/s).
    pub coulomb_smoothing: f64,
}

impl SimSpec {
    /// Settings with the defaults: at rest at `q0`, 1 s, 1 ms RK4, no controller.
    pub fn new(model: &Model, q0: &[f64]) -> Self {
        let n = model.dof();
        SimSpec {
            q0: q0.to_vec(),
            qd0: vec![0.0; n],
            duration_s: 1.0,
            dt_s: DEFAULT_DT_S,
            integrator: Integrator::Rk4,
            rtol: DEFAULT_TOLERANCES.0,
            atol: DEFAULT_TOLERANCES.1,
            controller: Controller::none(n),
            model_payload_error: 0.0,
            coulomb_smoothing: DEFAULT_COULOMB_SMOOTHING,
        }
    }

    /// Every problem with the settings, each with its field's path.
    pub fn check(&self, model: &Model) -> Result<(), ValidationError> {
        let n = model.dof();
        let mut issues = Issues::default();
        for (key, v) in [("q0", &self.q0), ("qd0", &self.qd0)] {
            vector(&mut issues, key, v, n, 1.0e4, "rad or m");
        }
        if issues.number(|| "duration".into(), self.duration_s, 3600.0, "s")
            && !(self.duration_s > 0.0)
        {
            issues.push(
                "duration",
                format!("must be positive (got {} s)", self.duration_s),
            );
        }
        if issues.number(|| "dt".into(), self.dt_s, 1.0, "s") && !(self.dt_s >= 1e-6) {
            issues.push(
                "dt",
                format!("must be at least 1e-6 s (got {} s)", self.dt_s),
            );
        }
        let samples = self.duration_s / self.dt_s;
        if samples > MAX_SAMPLES {
            issues.push(
                "dt",
                format!("{samples:.0} samples is more than the {MAX_SAMPLES} supported; use a longer step"),
            );
        }
        for (key, tol) in [("rtol", self.rtol), ("atol", self.atol)] {
            if !(tol > 1e-15 && tol < 1.0) {
                issues.push(key, format!("must be between 1e-15 and 1 (got {tol})"));
            }
        }
        self.controller.check(&mut issues, n);
        if !(self.model_payload_error > -1.0 && self.model_payload_error <= 10.0) {
            issues.push(
                "payload.model_error",
                format!(
                    "must be above −1 (−100 %) and at most 10 (got {})",
                    self.model_payload_error
                ),
            );
        }
        if !(self.coulomb_smoothing > 0.0 && self.coulomb_smoothing <= 10.0) {
            issues.push(
                "coulomb_smoothing",
                format!(
                    "must be above 0 and at most 10 (got {})",
                    self.coulomb_smoothing
                ),
            );
        }
        issues.into()
    }

    /// Number of samples after the first.
    pub fn steps(&self) -> usize {
        (self.duration_s / self.dt_s).round().max(1.0) as usize
    }
}

/// `key` is `n` finite numbers within `±max`.
fn vector(issues: &mut Issues, key: &str, v: &[f64], n: usize, max: f64, unit: &str) {
    if v.len() != n {
        issues.push(
            key,
            format!("expected {n} values (one per joint), found {}", v.len()),
        );
        return;
    }
    for (i, &x) in v.iter().enumerate() {
        issues.number(|| format!("{key}[{i}]"), x, max, unit);
    }
}

/// One sample of a simulation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SimSample {
    /// Time (s).
    pub t: f64,
    /// Joint values (rad or m) and velocities (rad/s or m/s).
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    /// The reference the controller tracks here (rad or m).
    pub q_ref: Vec<f64>,
    /// Torque applied at each joint after saturation (N·m or N).
    pub tau: Vec<f64>,
    /// Whether the controller asked more than the joint's `tau_max` (and got `tau_max`).
    pub saturated: Vec<bool>,
    /// Kinetic plus potential energy, zero potential at the world origin (J).
    pub energy_j: f64,
}

/// Why a simulation stopped before its end.
#[derive(Clone, Debug, PartialEq)]
pub struct SimStop {
    /// When (s).
    pub t_s: f64,
    /// Which joint (0-based), where one is to blame.
    pub joint: Option<usize>,
    pub message: String,
}

impl SimStop {
    pub(crate) fn step_underflow(t_s: f64) -> SimStop {
        SimStop {
            t_s,
            joint: None,
            message: "the adaptive integrator's step shrank to nothing (the motion is diverging or too stiff); loosen the tolerances or lower the gains".into(),
        }
    }
}

impl std::fmt::Display for SimStop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "The simulation stopped at t = {}: {}",
            quantity(self.t_s, "s"),
            self.message
        )
    }
}

/// A finished simulation: its samples, and why it stopped early if it did.
#[derive(Clone, Debug, PartialEq)]
pub struct SimRun {
    pub samples: Vec<SimSample>,
    pub stop: Option<SimStop>,
    /// Adaptive integrator: steps accepted and rejected.
    pub steps_accepted: usize,
    pub steps_rejected: usize,
}
