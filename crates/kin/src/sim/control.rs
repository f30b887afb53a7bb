//! Joint controllers: none, PD (optionally with gravity compensation) and computed torque,
//! with default gains from the arm's inertia.

use serde::{Deserialize, Serialize};

use crate::data::Data;
use crate::dynamics::inertia_diagonal;
use crate::model::Model;
use crate::validate::Issues;

/// Closed-loop natural frequency of the default PD gains (rad/s), critically damped.
pub const PD_BANDWIDTH_RAD_S: f64 = 10.0;
/// Closed-loop natural frequency of the default computed-torque gains (rad/s), critically damped.
pub const CT_BANDWIDTH_RAD_S: f64 = 20.0;
/// Largest gain accepted.
pub const MAX_GAIN: f64 = 1.0e9;

/// Which control law drives the joints.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ControllerKind {
    /// No torque: the arm moves under gravity and friction alone.
    #[default]
    None,
    /// `τ = Kp e + Kd ė (+ g(q))`, gains in N·m/rad and N·m·s/rad (N/m, N·s/m).
    Pd,
    /// `τ = M(q)(q̈_ref + Kp e + Kd ė) + C q̇ + g − friction`, gains in 1/s² and 1/s.
    ComputedTorque,
}

impl ControllerKind {
    pub const ALL: [ControllerKind; 3] = [
        ControllerKind::None,
        ControllerKind::Pd,
        ControllerKind::ComputedTorque,
    ];

    /// The name in JSON (`linklab simulate`) and in the app's select.
    pub fn key(self) -> &'static str {
        match self {
            ControllerKind::None => "none",
            ControllerKind::Pd => "pd",
            ControllerKind::ComputedTorque => "computed_torque",
        }
    }

    /// The words the app shows.
    pub fn label(self) -> &'static str {
        match self {
            ControllerKind::None => "none",
            ControllerKind::Pd => "PD",
            ControllerKind::ComputedTorque => "computed torque",
        }
    }

    /// Reads a [`ControllerKind::key`].
    pub fn parse(key: &str) -> Option<ControllerKind> {
        ControllerKind::ALL.into_iter().find(|k| k.key() == key)
    }

    /// Units of Kp and Kd for a revolute (or prismatic) joint.
    pub fn gain_units(self, revolute: bool) -> (&'static str, &'static str) {
        match (self, revolute) {
            (ControllerKind::ComputedTorque, _) => ("1/s²", "1/s"),
            (_, true) => ("N·m/rad", "N·m·s/rad"),
            (_, false) => ("N/m", "N·s/m"),
        }
    }
}

/// A controller and its gains, one per joint.
#[derive(Clone, Debug, PartialEq)]
pub struct Controller {
    pub kind: ControllerKind,
    pub kp: Vec<f64>,
    pub kd: Vec<f64>,
    /// PD: add the gravity load `g(q)` of the controller's model.
    pub gravity_compensation: bool,
}

impl Controller {
    /// No controller on an `n`-joint arm.
    pub fn none(n: usize) -> Self {
        Controller {
            kind: ControllerKind::None,
            kp: vec![0.0; n],
            kd: vec![0.0; n],
            gravity_compensation: false,
        }
    }

    /// `kind` with [`default_gains`] at `q`; PD compensates gravity.
    pub fn with_default_gains(model: &Model, q: &[f64], kind: ControllerKind) -> Self {
        let (kp, kd) = default_gains(model, q, kind);
        Controller {
            kind,
            kp,
            kd,
            gravity_compensation: kind == ControllerKind::Pd,
        }
    }

    pub(crate) fn check(&self, issues: &mut Issues, n: usize) {
        for (key, gains) in [("kp", &self.kp), ("kd", &self.kd)] {
            if gains.len() != n {
                issues.push(
                    format!("controller.{key}"),
                    format!("expected {n} gains (one per joint), found {}", gains.len()),
                );
                continue;
            }
            for (i, &g) in gains.iter().enumerate() {
                issues.non_negative(|| format!("controller.{key}[{i}]"), g, MAX_GAIN, "");
            }
        }
    }
}

/// Critically damped gains per joint: for PD `Kp = M_ii ω²`, `Kd = 2 M_ii ω` from the diagonal of
/// M(q) (ω = [`PD_BANDWIDTH_RAD_S`]); for computed torque `Kp = ω²`, `Kd = 2ω`
/// (ω = [`CT_BANDWIDTH_RAD_S`]); zeros for none.
pub fn default_gains(model: &Model, q: &[f64], kind: ControllerKind) -> (Vec<f64>, Vec<f64>) {
    let n = model.dof();
    match kind {
        ControllerKind::None => (vec![0.0; n], vec![0.0; n]),
        ControllerKind::ComputedTorque => {
            let w = CT_BANDWIDTH_RAD_S;
            (vec![w * w; n], vec![2.0 * w; n])
        }
        ControllerKind::Pd => {
            let mut diag = vec![0.0_f64; n];
            inertia_diagonal(model, &mut Data::new(model), q, &mut diag);
            let w = PD_BANDWIDTH_RAD_S;
            // A joint that moves (almost) nothing still gets a usable gain.
            let m_ii = |i: usize| diag[i].max(1e-3);
            (
                (0..n).map(|i| round3(m_ii(i) * w * w)).collect(),
                (0..n).map(|i| round3(2.0 * m_ii(i) * w)).collect(),
            )
        }
    }
}

/// `x` to 3 significant digits (gains a person reads and types).
fn round3(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let scale = 10f64.powi(2 - x.abs().log10().floor() as i32);
    (x * scale).round() / scale
}
