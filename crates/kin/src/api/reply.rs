//! What each operation answers: one serde type per reply, fields named by the rule of
//! [`super`] (snake_case in JSON, camelCase in JavaScript), in SI units and radians.

use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::request::Rows4;

/// `fk`: the tool pose `T` in the world frame and each link's own frame (for an imported arm,
/// the URDF's link frame), base first.
#[derive(Clone, Debug, Serialize)]
pub struct FkReply {
    #[serde(rename = "T")]
    pub t_world_tool: Rows4,
    pub frames: Vec<Rows4>,
}

/// `jacobian`: the Jacobian in world axes and in tool axes (rows `vx vy vz wx wy wz`, a column
/// per joint) and Yoshikawa's manipulability.
#[derive(Clone, Debug, Serialize)]
pub struct JacobianReply {
    pub jacob0: Vec<Vec<f64>>,
    pub jacobe: Vec<Vec<f64>>,
    pub manipulability: f64,
}

/// `ik`: the joint values found, how the solve ended (`status`, a key of
/// [`crate::ik::IkStatus::ALL`], and `message`, its words), the steps it took and the errors
/// left at `q` (m, rad).
#[derive(Clone, Debug, Serialize)]
pub struct IkReply {
    pub q: Vec<f64>,
    pub status: &'static str,
    pub message: &'static str,
    pub iterations: usize,
    pub err_pos: f64,
    pub err_rot: f64,
}

/// One IK solution: the joint values and the errors left (m, rad).
#[derive(Clone, Debug, Serialize)]
pub struct SolutionReply {
    pub q: Vec<f64>,
    pub err_pos: f64,
    pub err_rot: f64,
}

/// `ik_all`: every distinct solution found, nearest the start first (none when the pose is out
/// of reach).
#[derive(Clone, Debug, Serialize)]
pub struct IkAllReply {
    pub solutions: Vec<SolutionReply>,
}

/// `rne`, `gravload`, `coriolis`: joint torques (N·m or N).
#[derive(Clone, Debug, Serialize)]
pub struct TauReply {
    pub tau: Vec<f64>,
}

/// `inertia`: the joint-space inertia matrix (kg·m², kg), n × n.
#[derive(Clone, Debug, Serialize)]
pub struct InertiaReply {
    #[serde(rename = "M")]
    pub m: Vec<Vec<f64>>,
}

/// `fdyn`: joint accelerations (rad/s² or m/s²).
#[derive(Clone, Debug, Serialize)]
pub struct QddReply {
    pub qdd: Vec<f64>,
}

/// `jtraj`, `ctraj`: times (s) and a row of joint values, velocities and accelerations per time.
#[derive(Clone, Debug, Serialize)]
pub struct TrajectoryReply {
    pub t: Vec<f64>,
    pub q: Vec<Vec<f64>>,
    pub qd: Vec<Vec<f64>>,
    pub qdd: Vec<Vec<f64>>,
}

/// One sample of a plan: time (s), joint values, velocities, accelerations and torques.
#[derive(Clone, Debug, Serialize)]
pub struct PlanSample {
    pub t: f64,
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
    pub tau: Vec<f64>,
}

/// How one way-point ended: its number (from 1), `status` (a key of
/// [`crate::trajectory::plan::WaypointStatus::ALL`]) and `message`, the errors left (m, rad)
/// and, in a program, the program `line` it comes from (none for the start).
#[derive(Clone, Debug, Serialize)]
pub struct WaypointReply {
    pub waypoint: usize,
    pub status: &'static str,
    pub message: &'static str,
    pub err_pos: f64,
    pub err_rot: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub line: Option<Option<usize>>,
}

/// `plan`, `program`: the samples, a report per way-point, and the problems in words (a
/// segment not computed, a limit left, a jump; in a program, each with its line).
#[derive(Clone, Debug, Serialize)]
pub struct PlanReply {
    pub samples: Vec<PlanSample>,
    pub waypoints: Vec<WaypointReply>,
    pub problems: Vec<String>,
}

/// One simulated sample: time (s), joint values, velocities, applied torques and whether each
/// joint's torque was at its limit.
#[derive(Clone, Debug, Serialize)]
pub struct SimulatedSample {
    pub t: f64,
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub tau: Vec<f64>,
    pub saturated: Vec<bool>,
}

/// Why a simulation stopped before its end: when (s), at which joint (from 1), in words.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Stopped {
    pub t: f64,
    pub joint: Option<usize>,
    pub message: String,
}

impl From<crate::sim::SimStop> for Stopped {
    /// The core's stop, its joint counted from 1.
    fn from(s: crate::sim::SimStop) -> Self {
        Stopped {
            t: s.t_s,
            joint: s.joint.map(|j| j + 1),
            message: s.message,
        }
    }
}

impl Stopped {
    /// "The simulation stopped at t = 0.52 s: …", as the app and `linklab simulate` say it.
    pub fn sentence(&self) -> String {
        format!(
            "The simulation stopped at t = {}: {}",
            crate::human::quantity(self.t, "s"),
            self.message
        )
    }
}

/// `simulate`: the samples, and `stopped` when it ended early (the samples are those so far).
#[derive(Clone, Debug, Serialize)]
pub struct SimulateReply {
    pub samples: Vec<SimulatedSample>,
    pub stopped: Option<Stopped>,
}

/// `convert`: the design in the form asked for (a design file's JSON tree).
#[derive(Clone, Debug, Serialize)]
pub struct DesignReply {
    pub design: Value,
}

/// `urdf_export`, `export_rtb`: the file's text, and each thing its format leaves out.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ExportReply {
    pub text: String,
    pub omitted: Vec<String>,
}

/// `urdf_import`: the chain as a design (a design file's JSON tree), its links' names from the
/// root, and what the import left out or changed.
#[derive(Clone, Debug, Serialize)]
pub struct UrdfImportReply {
    pub design: Value,
    pub chain: Vec<String>,
    pub warnings: Vec<String>,
}

/// Any operation's reply, written as the reply itself.
#[derive(Clone, Debug, Serialize)]
#[serde(untagged)]
pub enum Reply {
    Fk(FkReply),
    Jacobian(JacobianReply),
    Ik(IkReply),
    IkAll(IkAllReply),
    Tau(TauReply),
    Inertia(InertiaReply),
    Qdd(QddReply),
    Trajectory(TrajectoryReply),
    Plan(PlanReply),
    Simulate(SimulateReply),
    Design(DesignReply),
    Export(ExportReply),
}

impl Reply {
    /// The reply as a JSON tree (its fields sorted by name).
    pub fn to_value(&self) -> Value {
        serde_json::to_value(self).expect("replies hold only numbers, strings and flags")
    }

    /// The reply as one line of JSON, its fields in the order of its type.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("replies hold only numbers, strings and flags")
    }
}
