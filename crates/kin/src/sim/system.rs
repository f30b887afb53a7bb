//! The simulated system's right-hand side: the controller's torque, saturated, applied to the
//! plant (the arm's forward dynamics with smoothed friction).

use super::control::{Controller, ControllerKind};
use super::energy;
use super::integrate::Rhs;
use super::reference::Reference;
use super::spec::{SimSample, SimSpec, SimStop, MAX_SPEED};
use crate::data::Data;
use crate::dynamics::{gravload, rne, EquationOfMotion, RneTerms};
use crate::model::Model;
use crate::robot::Robot;
use crate::validate::ValidationError;

/// The controller's own model, where it differs from the plant (a payload error).
struct ControlModel {
    model: Model,
    data: Data,
}

pub(crate) struct System<'m> {
    plant: &'m Model,
    data: Data,
    eom: EquationOfMotion,
    control_model: Option<ControlModel>,
    controller: Controller,
    reference: Reference,
    smoothing: f64,
    /// Per joint: |τ| limit (N·m or N; ∞ for none).
    tau_max: Vec<f64>,
    q_ref: Vec<f64>,
    qd_ref: Vec<f64>,
    qdd_ref: Vec<f64>,
    /// Scratch: the commanded acceleration or the gravity load.
    scratch: Vec<f64>,
    /// At the last evaluation: the applied torque, the friction torque, and saturation flags.
    tau: Vec<f64>,
    friction: Vec<f64>,
    saturated: Vec<bool>,
    qdd: Vec<f64>,
}

impl<'m> System<'m> {
    pub(crate) fn new(
        plant: &'m Model,
        spec: &SimSpec,
        reference: Reference,
    ) -> Result<Self, ValidationError> {
        let n = plant.dof();
        let robot = plant.robot();
        let control_model = match &robot.payload {
            Some(load) if spec.model_payload_error != 0.0 => {
                let believed = Robot {
                    payload: Some(load.scaled(1.0 + spec.model_payload_error)),
                    ..robot.clone()
                };
                let model = Model::new(believed)?;
                let data = Data::new(&model);
                Some(ControlModel { model, data })
            }
            _ => None,
        };
        Ok(System {
            plant,
            data: Data::new(plant),
            eom: EquationOfMotion::new(n),
            control_model,
            controller: spec.controller.clone(),
            reference,
            smoothing: spec.coulomb_smoothing,
            tau_max: robot
                .links
                .iter()
                .map(|l| l.tau_max.unwrap_or(f64::INFINITY))
                .collect(),
            q_ref: vec![0.0; n],
            qd_ref: vec![0.0; n],
            qdd_ref: vec![0.0; n],
            scratch: vec![0.0; n],
            tau: vec![0.0; n],
            friction: vec![0.0; n],
            saturated: vec![false; n],
            qdd: vec![0.0; n],
        })
    }

    /// Why the simulation cannot start at all: a controller with a joint allowed no torque.
    pub(crate) fn refuses(&self) -> Option<SimStop> {
        if self.controller.kind == ControllerKind::None {
            return None;
        }
        let j = self.tau_max.iter().position(|&t| t == 0.0)?;
        let link = &self.plant.robot().links[j];
        let unit = if link.is_revolute() { "N·m" } else { "N" };
        Some(SimStop {
            t_s: 0.0,
            joint: Some(j),
            message: format!(
                "joint {} ({}) has a torque limit of 0 {unit}, so the controller cannot move it; raise its tau_max or clear it",
                j + 1,
                link.name
            ),
        })
    }

    /// The sample at the point of the last evaluation.
    pub(crate) fn sample(&mut self, t_s: f64, y: &[f64]) -> SimSample {
        let n = self.plant.dof();
        let (q, qd) = y.split_at(n);
        let kinetic = energy::kinetic(&self.eom.m, qd);
        SimSample {
            t: t_s,
            q: q.to_vec(),
            qd: qd.to_vec(),
            q_ref: self.q_ref.clone(),
            tau: self.tau.clone(),
            saturated: self.saturated.clone(),
            energy_j: kinetic + energy::potential(self.plant, &mut self.data, q),
        }
    }

    fn diverged(&self, t_s: f64, joint: usize, what: String) -> SimStop {
        SimStop {
            t_s,
            joint: Some(joint),
            message: format!(
                "joint {} ({}) {what}: the motion diverged. Try a smaller step, lower gains or the adaptive integrator",
                joint + 1,
                self.plant.robot().links[joint].name
            ),
        }
    }

    /// Smoothed friction torque at velocities `qd` into `self.friction`.
    fn friction_at(&mut self, qd: &[f64]) {
        for ((f, link), &v) in self.friction.iter_mut().zip(self.plant.links()).zip(qd) {
            let side = if v >= 0.0 {
                link.coulomb[0]
            } else {
                -link.coulomb[1]
            };
            *f = -(link.viscous * v + side * (v / self.smoothing).tanh());
        }
    }

    /// The controller's torque at `t_s`, `q`, `qd` into `self.tau` (before saturation).
    fn command(&mut self, t_s: f64, q: &[f64], qd: &[f64]) {
        self.reference
            .at(t_s, &mut self.q_ref, &mut self.qd_ref, &mut self.qdd_ref);
        let c = &self.controller;
        let n = q.len();
        match c.kind {
            ControllerKind::None => self.tau.fill(0.0),
            ControllerKind::Pd => {
                if c.gravity_compensation {
                    match &mut self.control_model {
                        Some(cm) => gravload(&cm.model, &mut cm.data, q, &mut self.scratch),
                        None => gravload(self.plant, &mut self.data, q, &mut self.scratch),
                    }
                } else {
                    self.scratch.fill(0.0);
                }
                for i in 0..n {
                    self.tau[i] = c.kp[i] * (self.q_ref[i] - q[i])
                        + c.kd[i] * (self.qd_ref[i] - qd[i])
                        + self.scratch[i];
                }
            }
            ControllerKind::ComputedTorque => {
                for i in 0..n {
                    self.scratch[i] = self.qdd_ref[i]
                        + c.kp[i] * (self.q_ref[i] - q[i])
                        + c.kd[i] * (self.qd_ref[i] - qd[i]);
                }
                match &mut self.control_model {
                    Some(cm) => {
                        let terms = RneTerms::rigid(cm.model.gravity());
                        rne(
                            &cm.model,
                            &mut cm.data,
                            q,
                            qd,
                            &self.scratch,
                            terms,
                            &mut self.tau,
                        );
                    }
                    // The plant's own M and bias, already evaluated at this state.
                    None => {
                        for i in 0..n {
                            let mut acc = self.eom.bias[i];
                            for j in 0..n {
                                acc += self.eom.m[(i, j)] * self.scratch[j];
                            }
                            self.tau[i] = acc;
                        }
                    }
                }
                for i in 0..n {
                    self.tau[i] -= self.friction[i];
                }
            }
        }
    }
}

impl Rhs for System<'_> {
    fn eval(&mut self, t_s: f64, y: &[f64], dy: &mut [f64]) -> Result<(), SimStop> {
        let n = self.plant.dof();
        let (q, qd) = y.split_at(n);
        for (j, link) in self.plant.links().iter().enumerate() {
            let (limit, unit) = if link.revolute {
                (MAX_SPEED.0, "rad/s")
            } else {
                (MAX_SPEED.1, "m/s")
            };
            if !q[j].is_finite() || !qd[j].is_finite() {
                return Err(self.diverged(
                    t_s,
                    j,
                    "reached a value that is not a finite number".into(),
                ));
            }
            if qd[j].abs() > limit {
                return Err(self.diverged(
                    t_s,
                    j,
                    format!("moved at {}", crate::human::quantity(qd[j], unit)),
                ));
            }
        }
        self.eom.eval(
            self.plant,
            &mut self.data,
            q,
            qd,
            RneTerms::rigid(self.plant.gravity()),
        );
        self.friction_at(qd);
        self.command(t_s, q, qd);
        for i in 0..n {
            let max = self.tau_max[i];
            self.saturated[i] = self.tau[i].abs() > max;
            self.tau[i] = self.tau[i].clamp(-max, max);
            self.scratch[i] = self.tau[i] + self.friction[i];
        }
        let tau_net = std::mem::take(&mut self.scratch);
        let solved = self.eom.solve(&tau_net, &mut self.qdd);
        self.scratch = tau_net;
        solved.map_err(|e| {
            // The joint with the least inertia is the one that moves nothing.
            let j = (0..n)
                .min_by(|&a, &b| self.eom.m[(a, a)].total_cmp(&self.eom.m[(b, b)]))
                .unwrap_or(0);
            SimStop {
                t_s,
                joint: Some(j),
                message: format!(
                    "{e}: joint {} ({}) has {} kg·m² of inertia; give its links a mass and inertia, or it a motor inertia",
                    j + 1,
                    self.plant.robot().links[j].name,
                    crate::human::number(self.eom.m[(j, j)])
                ),
            }
        })?;
        if let Some(j) = self.qdd.iter().position(|a| !a.is_finite()) {
            return Err(self.diverged(
                t_s,
                j,
                "had an acceleration that is not a finite number".into(),
            ));
        }
        dy[..n].copy_from_slice(qd);
        dy[n..].copy_from_slice(&self.qdd);
        Ok(())
    }
}
