//! The JSON form of a simulation that `linklab simulate` reads:
//! `{"q0","qd0","duration","dt","integrator","rtol","atol","controller":{"kind","kp","kd",
//! "gravity_compensation"},"payload":{"mass","com","inertia","model_error"},"coulomb_smoothing"}`,
//! every field optional. The reference is the design's trajectory (or, without one, holding q0).

use serde::{Deserialize, Serialize};

use super::control::{default_gains, Controller, ControllerKind};
use super::reference::Reference;
use super::spec::{Integrator, SimSpec};
use crate::model::Model;
use crate::robot::{Payload, Robot};
use crate::trajectory::plan::plan;
use crate::validate::ValidationError;

/// A simulation request; absent fields take the defaults of [`SimSpec::new`].
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimRequest {
    /// Initial joint values (rad or m); default: the reference's start.
    pub q0: Option<Vec<f64>>,
    /// Initial velocities (rad/s or m/s); default: rest.
    pub qd0: Option<Vec<f64>>,
    /// Simulated time (s); default: the trajectory's duration, or 1 s.
    pub duration: Option<f64>,
    /// Sample interval and RK4 step (s); default 1 ms.
    pub dt: Option<f64>,
    pub integrator: Option<Integrator>,
    pub rtol: Option<f64>,
    pub atol: Option<f64>,
    pub controller: Option<ControllerRequest>,
    /// Replaces the design's payload.
    pub payload: Option<PayloadRequest>,
    pub coulomb_smoothing: Option<f64>,
}

/// The `controller` object; absent gains are [`default_gains`] at q0.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerRequest {
    #[serde(default)]
    pub kind: ControllerKind,
    pub kp: Option<Vec<f64>>,
    pub kd: Option<Vec<f64>>,
    #[serde(default)]
    pub gravity_compensation: bool,
}

/// The `payload` object: the load at the tool, and the controller model's error in its mass.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PayloadRequest {
    pub mass: f64,
    #[serde(default)]
    pub com: [f64; 3],
    #[serde(default)]
    pub inertia: [[f64; 3]; 3],
    /// Relative error of the controller's model (0.2: it believes the load 20 % heavier).
    #[serde(default)]
    pub model_error: f64,
}

impl SimRequest {
    /// Parses one JSON object; an error names the field.
    pub fn parse(text: &str) -> Result<SimRequest, ValidationError> {
        serde_json::from_str(text).map_err(|e| {
            ValidationError::single("simulation", format!("not a simulation request: {e}"))
        })
    }

    /// The model (the design with the request's payload), the settings and the reference:
    /// everything [`super::simulate`] takes.
    pub fn resolve(&self, design: &Robot) -> Result<(Model, SimSpec, Reference), ValidationError> {
        let mut robot = design.clone();
        if let Some(p) = &self.payload {
            robot.payload = Some(Payload {
                mass: p.mass,
                com: p.com,
                inertia: p.inertia,
            });
        }
        let model = Model::new(robot)?;
        let home = model.robot().q_home();
        let planned = model
            .robot()
            .trajectory
            .as_ref()
            .map(|spec| plan(&model, spec, self.q0.as_deref().unwrap_or(&home)));
        let reference = planned
            .as_ref()
            .and_then(|p| Reference::follow(p.samples.clone()));
        let q0 = match (&self.q0, &reference) {
            (Some(q0), _) => q0.clone(),
            (None, Some(r)) => r.q_start().to_vec(),
            (None, None) => home,
        };
        let reference = match reference {
            Some(r) => r,
            None if q0.len() == model.dof() => Reference::hold(&q0),
            None => Reference::hold(&model.robot().q_home()),
        };
        let mut spec = SimSpec::new(&model, &q0);
        if let Some(qd0) = &self.qd0 {
            spec.qd0 = qd0.clone();
        }
        spec.duration_s = self.duration.unwrap_or_else(|| {
            if planned.is_some() {
                reference.end_s()
            } else {
                1.0
            }
        });
        spec.dt_s = self.dt.unwrap_or(spec.dt_s);
        spec.integrator = self.integrator.unwrap_or_default();
        spec.rtol = self.rtol.unwrap_or(spec.rtol);
        spec.atol = self.atol.unwrap_or(spec.atol);
        spec.coulomb_smoothing = self.coulomb_smoothing.unwrap_or(spec.coulomb_smoothing);
        spec.model_payload_error = self.payload.as_ref().map_or(0.0, |p| p.model_error);
        if let Some(c) = &self.controller {
            let (kp, kd) = if spec.q0.len() == model.dof() {
                default_gains(&model, &spec.q0, c.kind)
            } else {
                (Vec::new(), Vec::new())
            };
            spec.controller = Controller {
                kind: c.kind,
                kp: c.kp.clone().unwrap_or(kp),
                kd: c.kd.clone().unwrap_or(kd),
                gravity_compensation: c.gravity_compensation,
            };
        }
        spec.check(&model)?;
        Ok((model, spec, reference))
    }
}
