//! Simulation forward in time: the arm under gravity, friction and its joint controller,
//! integrated from the core's forward dynamics.
//!
//! The state is `y = [q, q̇]`; `q̈ = M(q)⁻¹ (τ + friction(q̇) − C(q, q̇) q̇ − g(q))`, where M
//! includes the reflected motor inertia G²·Jm. Coulomb friction is smoothed near rest,
//! `Tc± · tanh(|q̇| / v_s)` with `v_s` = [`SimSpec::coulomb_smoothing`] (default
//! [`DEFAULT_COULOMB_SMOOTHING`] rad/s or m/s), so the right-hand side stays continuous and the
//! integrators keep their order; far from rest it is the step of the Toolbox's model.
//!
//! [`control`] holds the controllers, [`reference`] the motion they track, [`integrate`] the
//! integrators (RK4 and adaptive Dormand–Prince 5(4)), [`system`] the right-hand side,
//! [`energy`] the arm's mechanical energy, [`request`] the JSON form `linklab simulate` reads.
//! [`SimJob`] runs a simulation a few samples at a time (so a page never blocks on it).

pub mod control;
pub mod energy;
pub(crate) mod integrate;
pub mod reference;
pub mod request;
pub(crate) mod system;

use serde::{Deserialize, Serialize};

pub use control::{Controller, ControllerKind};
pub use reference::Reference;
pub use request::SimRequest;

use crate::human::quantity;
use crate::model::Model;
use crate::validate::{Issues, ValidationError};
use integrate::{DormandPrince, Rhs, Rk4};
use system::System;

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

enum Stepper {
    Rk4(Rk4),
    Adaptive(DormandPrince),
}

/// A simulation in progress, advanced a few samples at a time by [`SimJob::step`].
pub struct SimJob<'m> {
    system: System<'m>,
    stepper: Stepper,
    dt_s: f64,
    steps: usize,
    /// Samples done after the first.
    done: usize,
    t_s: f64,
    /// The state `[q, q̇]` and its derivative there.
    y: Vec<f64>,
    dy: Vec<f64>,
    run: SimRun,
}

impl<'m> SimJob<'m> {
    /// Checks `spec` and starts at its initial state (the first sample is taken).
    pub fn new(
        model: &'m Model,
        spec: &SimSpec,
        reference: Reference,
    ) -> Result<Self, ValidationError> {
        spec.check(model)?;
        let n = model.dof();
        let mut system = System::new(model, spec, reference)?;
        let y: Vec<f64> = spec.q0.iter().chain(&spec.qd0).copied().collect();
        let mut dy = vec![0.0; 2 * n];
        let stepper = match spec.integrator {
            Integrator::Rk4 => Stepper::Rk4(Rk4::new(2 * n)),
            Integrator::Adaptive => {
                Stepper::Adaptive(DormandPrince::new(2 * n, spec.rtol, spec.atol, spec.dt_s))
            }
        };
        let mut run = SimRun {
            samples: Vec::with_capacity(spec.steps() + 1),
            stop: system.refuses(),
            steps_accepted: 0,
            steps_rejected: 0,
        };
        if let Err(stop) = system.eval(0.0, &y, &mut dy) {
            run.stop = Some(stop);
        }
        run.samples.push(system.sample(0.0, &y));
        Ok(SimJob {
            system,
            stepper,
            dt_s: spec.dt_s,
            steps: spec.steps(),
            done: 0,
            t_s: 0.0,
            y,
            dy,
            run,
        })
    }

    /// Advances by up to `max_samples` samples; true when the simulation is over.
    pub fn step(&mut self, max_samples: usize) -> bool {
        for _ in 0..max_samples {
            if self.is_over() {
                break;
            }
            let t_next = (self.done + 1) as f64 * self.dt_s;
            let result = match &mut self.stepper {
                Stepper::Rk4(rk) => {
                    let h = t_next - self.t_s;
                    let r = rk.step(&mut self.system, self.t_s, h, &mut self.y, &mut self.dy);
                    self.t_s = t_next;
                    r
                }
                Stepper::Adaptive(dp) => dp.advance(
                    &mut self.system,
                    &mut self.t_s,
                    t_next,
                    &mut self.y,
                    &mut self.dy,
                ),
            };
            match result {
                Ok(()) => {
                    self.done += 1;
                    self.run.samples.push(self.system.sample(self.t_s, &self.y));
                }
                Err(stop) => self.run.stop = Some(stop),
            }
        }
        self.is_over()
    }

    fn is_over(&self) -> bool {
        self.run.stop.is_some() || self.done >= self.steps
    }

    /// Share of the samples done, 0 to 1.
    pub fn progress(&self) -> f64 {
        self.done as f64 / self.steps as f64
    }

    /// The samples so far (all of them once [`SimJob::step`] returned true).
    pub fn finish(mut self) -> SimRun {
        if let Stepper::Adaptive(dp) = &self.stepper {
            self.run.steps_accepted = dp.accepted;
            self.run.steps_rejected = dp.rejected;
        }
        self.run
    }
}

/// Runs a whole simulation at once.
///
/// ```
/// use linklab_kin::sim::{simulate, Reference, SimSpec};
/// use linklab_kin::{presets, Model};
/// let model = Model::new(presets::robot("puma560").unwrap()).unwrap();
/// let q0 = model.robot().q_home();
/// let mut spec = SimSpec::new(&model, &q0);
/// spec.duration_s = 0.1;
/// let run = simulate(&model, &spec, Reference::hold(&q0)).unwrap();
/// assert_eq!(run.samples.len(), 101);
/// assert!(run.stop.is_none());
/// // No controller: the arm falls.
/// assert!((run.samples[100].q[1] - q0[1]).abs() > 1e-3);
/// ```
pub fn simulate(
    model: &Model,
    spec: &SimSpec,
    reference: Reference,
) -> Result<SimRun, ValidationError> {
    let mut job = SimJob::new(model, spec, reference)?;
    job.step(usize::MAX);
    Ok(job.finish())
}

/// The samples as CSV: `t`, then `q1..qn`, `qd1..qdn`, `q_ref1..`, `tau1..`, `saturated1..`
/// (0/1), `energy` — SI units, radians, shortest round-trip numbers.
pub fn samples_csv(run: &SimRun) -> String {
    let n = run.samples.first().map_or(0, |s| s.q.len());
    let mut header = vec!["t".to_string()];
    for name in ["q", "qd", "q_ref", "tau", "saturated"] {
        header.extend((1..=n).map(|j| format!("{name}{j}")));
    }
    header.push("energy".into());
    let mut out = header.join(",");
    out.push('\n');
    for s in &run.samples {
        let mut row = vec![s.t.to_string()];
        for v in [&s.q, &s.qd, &s.q_ref, &s.tau] {
            row.extend(v.iter().map(f64::to_string));
        }
        row.extend(
            s.saturated
                .iter()
                .map(|&b| if b { "1" } else { "0" }.to_string()),
        );
        row.push(s.energy_j.to_string());
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}

/// The case `linklab bench` and the wasm bench time: 1 s at 1 ms RK4 under computed torque
/// (default gains), tracking a quintic from home to 0.5 rad (0.05 m) further on every joint,
/// within its limits.
pub fn benchmark_case(model: &Model) -> (SimSpec, Reference) {
    let q0 = model.robot().q_home();
    let qf: Vec<f64> = model
        .links()
        .iter()
        .zip(&q0)
        .map(|(l, &q)| (q + if l.revolute { 0.5 } else { 0.05 }).clamp(l.qlim[0], l.qlim[1]))
        .collect();
    let traj = crate::trajectory::jtraj(&q0, &qf, &crate::trajectory::linspace(1.0, 101));
    let mut spec = SimSpec::new(model, &q0);
    spec.controller = Controller::with_default_gains(model, &q0, ControllerKind::ComputedTorque);
    (spec, Reference::follow(traj).expect("101 samples"))
}
