//! [`Data`]: everything the algorithms write for one [`Model`], allocated once (Pinocchio's
//! `Model`/`Data` split). Every hot path takes `(&Model, &mut Data, …)` and allocates nothing.

use nalgebra::{Matrix3, Matrix6xX, Vector3};

use crate::model::Model;
use crate::pose::Pose;
use crate::spatial::Momentum;

/// A joint's `(sin θ, cos θ)` and its DH d (m) at the current q.
pub(crate) type JointTrig = ((f64, f64), f64);

/// The results and scratch of the algorithms for one model.
///
/// ```
/// use linklab_kin::{fk, presets, Data, Model};
/// let model = Model::new(presets::robot("ur5").unwrap()).unwrap();
/// let mut data = Data::new(&model);
/// let t_world_tool = fk::link_frames(&model, &mut data, &model.robot().q_home());
/// assert_eq!(data.t_world_frames.len(), model.dof() + 1);
/// assert!(t_world_tool.translation.vector.norm() > 0.1);
/// ```
#[derive(Clone, Debug)]
pub struct Data {
    /// World poses of the n+1 link frames, base first (tool not applied), from the last
    /// [`crate::fk::link_frames`] or [`crate::jacobian::jacob0`].
    pub t_world_frames: Vec<Pose>,
    /// The 6×n geometric Jacobian (rows `[vx vy vz wx wy wz]`, world axes) from the last
    /// [`crate::jacobian::jacob0`].
    pub jacob0: Matrix6xX<f64>,
    /// Per joint: trigonometry of the current q, computed ahead of a recursion.
    pub(crate) trig: Vec<JointTrig>,
    pub(crate) rne: RneData,
    /// Per joint k: column k's momentum in the inertia matrix pass.
    pub(crate) crba_momentum: Vec<Momentum>,
    pub(crate) ik: IkData,
    /// n zeros (the q̇ or q̈ of gravity load and Coriolis terms).
    pub(crate) zeros: Vec<f64>,
    /// n values, all zero between uses: a unit vector for the inertia matrix of a general
    /// design (one RNE pass per column).
    pub(crate) unit: Vec<f64>,
}

/// RNE's per-link buffers.
#[derive(Clone, Debug)]
pub(crate) struct RneData {
    /// Rotation of frame i in frame i−1.
    pub r_prev_i: Vec<Matrix3<f64>>,
    /// Origin of frame i relative to the joint-axis point, in frame i (standard) or frame i−1
    /// (modified) (m).
    pub p: Vec<Vector3<f64>>,
    /// Net force (N) on each link, in its frame.
    pub force: Vec<Vector3<f64>>,
    /// Net moment about the COM (N·m) on each link, in its frame.
    pub moment: Vec<Vector3<f64>>,
}

/// The IK solvers' buffers (the current frames and the masked Jacobian are
/// [`Data::t_world_frames`] and [`Data::jacob0`]).
#[derive(Clone, Debug)]
pub(crate) struct IkData {
    /// Link frames at `q_trial`.
    pub frames_trial: Vec<Pose>,
    /// Current configuration of an attempt (rad or m).
    pub q: Vec<f64>,
    pub q_trial: Vec<f64>,
    /// Closest configuration found so far.
    pub q_best: Vec<f64>,
    /// Step (rad or m).
    pub dq: Vec<f64>,
    /// Reach bounds `[with limits, without]` (m), computed on the first solve.
    pub reach: Option<[f64; 2]>,
    /// Generic Jacobian rank per mask (bit r = row r), 0xFF = not yet computed.
    pub rank_cache: [u8; 64],
}

impl Data {
    /// Buffers sized for `model`.
    pub fn new(model: &Model) -> Data {
        let n = model.dof();
        Data {
            t_world_frames: vec![Pose::identity(); n + 1],
            jacob0: Matrix6xX::zeros(n),
            trig: vec![((0.0, 1.0), 0.0); n],
            rne: RneData {
                r_prev_i: vec![Matrix3::identity(); n],
                p: vec![Vector3::zeros(); n],
                force: vec![Vector3::zeros(); n],
                moment: vec![Vector3::zeros(); n],
            },
            crba_momentum: vec![Momentum::ZERO; n],
            ik: IkData {
                frames_trial: vec![Pose::identity(); n + 1],
                q: vec![0.0; n],
                q_trial: vec![0.0; n],
                q_best: vec![0.0; n],
                dq: vec![0.0; n],
                reach: None,
                rank_cache: [0xFF; 64],
            },
            zeros: vec![0.0; n],
            unit: vec![0.0; n],
        }
    }

    /// Number of joints of the model this was made for.
    pub fn dof(&self) -> usize {
        self.zeros.len()
    }
}
