//! Running a simulation: [`SimJob`] (a few samples at a time), [`simulate`] (at once), the
//! samples as CSV and packed for a thread, and the benchmark case.

use super::control::{Controller, ControllerKind};
use super::integrate::{DormandPrince, Rhs, Rk4};
use super::reference::Reference;
use super::spec::{Integrator, SimRun, SimSpec};
use super::system::System;
use crate::model::Model;
use crate::validate::ValidationError;

/// The integrator a job steps with.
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

/// Numbers per sample in [`pack`] for an `n`-joint arm: t, q, q̇, q_ref, τ, saturated (0/1),
/// energy.
pub fn packed_stride(n: usize) -> usize {
    5 * n + 2
}

/// The samples as one flat array, for handing across a thread (a Web Worker's message):
/// `[n, samples, then per sample t, q[n], qd[n], q_ref[n], tau[n], saturated[n], energy]`.
pub fn pack(run: &SimRun) -> Vec<f64> {
    let n = run.samples.first().map_or(0, |s| s.q.len());
    let mut out = Vec::with_capacity(2 + run.samples.len() * packed_stride(n));
    out.extend([n as f64, run.samples.len() as f64]);
    for s in &run.samples {
        out.push(s.t);
        for v in [&s.q, &s.qd, &s.q_ref, &s.tau] {
            out.extend_from_slice(v);
        }
        out.extend(s.saturated.iter().map(|&b| f64::from(u8::from(b))));
        out.push(s.energy_j);
    }
    out
}
