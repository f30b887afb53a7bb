//! [`Store`]: the one app state — a valid design, the joint values, the selection, the object
//! held at the tool, where a run left the objects, the open tab and the edit history — and the
//! edit, undo and joint operations every action is built from.

use linklab_kin::{Model, Pose, Robot, ValidationError};

use super::revisions::Revisions;
use crate::tabs::Tab;

/// How many edits undo remembers.
pub const HISTORY_LIMIT: usize = 200;

/// An object held at the tool ("Grip").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grip {
    /// Its index in the design's objects (kept on the same object when an object before it is
    /// deleted).
    pub object: usize,
    /// Where it sits in the tool frame.
    pub t_tool_object: Pose,
}

/// What Undo restores: the design, the joints, the selection, the grip and the objects' poses.
#[derive(Clone, Debug, PartialEq)]
struct Snapshot {
    robot: Robot,
    q: Vec<f64>,
    selected: usize,
    grip: Option<Grip>,
    object_poses: Option<Vec<Pose>>,
}

/// The app state: a valid design (held once, inside its [`Model`]), the joint values (rad or m),
/// the selected link, the gripped object, the objects' poses a run or a drag left (world), and
/// the open tab (not an Undo step: Undo does not switch tabs).
#[derive(Clone, Debug)]
pub struct Store {
    model: Model,
    q: Vec<f64>,
    selected: usize,
    grip: Option<Grip>,
    /// Where a program run or a drag in the view has the objects (one per object, world);
    /// `None`: where the design puts them.
    object_poses: Option<Vec<Pose>>,
    tab: Tab,
    undo: Vec<Snapshot>,
    redo: Vec<Snapshot>,
    /// What changed so far, by what it invalidates (model, plan, appearance).
    revisions: Revisions,
}

impl Store {
    /// A store for a design, joints at home. Fails with every validation problem.
    pub fn new(robot: Robot) -> Result<Store, ValidationError> {
        let q = robot.q_home();
        Store::with_joints(robot, q)
    }

    /// A store for a design and joint values (clamped into the limits).
    pub fn with_joints(robot: Robot, q: Vec<f64>) -> Result<Store, ValidationError> {
        let model = Model::new(robot)?;
        let mut store = Store {
            model,
            q: Vec::new(),
            selected: 0,
            grip: None,
            object_poses: None,
            tab: Tab::default(),
            undo: Vec::new(),
            redo: Vec::new(),
            revisions: Revisions::default(),
        };
        store.q = store.fit_joints(&q);
        Ok(store)
    }

    /// The design.
    pub fn robot(&self) -> &Robot {
        self.model.robot()
    }
    pub fn model(&self) -> &Model {
        &self.model
    }
    /// Joint values (rad or m).
    pub fn q(&self) -> &[f64] {
        &self.q
    }
    pub fn selected(&self) -> usize {
        self.selected
    }
    /// Bumped by every change of the design (what views of it redraw on); not by joint moves.
    pub fn revision(&self) -> u64 {
        self.revisions.any()
    }
    /// Bumped by a change of what plans, program runs and simulations are computed from (the
    /// arm's kinematics and dynamics, way-points, program, objects), not by appearance (names,
    /// colours, visuals): a result computed at this revision is still current.
    pub fn plan_revision(&self) -> u64 {
        self.revisions.plan_inputs()
    }
    pub fn revisions(&self) -> Revisions {
        self.revisions
    }
    /// The object held at the tool.
    pub fn grip(&self) -> Option<Grip> {
        self.grip
    }
    /// Where a run or a drag left the objects (world), `None`: where the design puts them.
    pub fn object_poses(&self) -> Option<&[Pose]> {
        self.object_poses.as_deref()
    }
    pub fn tab(&self) -> Tab {
        self.tab
    }
    pub(super) fn set_grip(&mut self, grip: Option<Grip>) {
        self.grip = grip;
    }
    /// Where a program run (at a frame of its playback) or a drag in the view has the objects
    /// (world, one per object); `None` puts them back where the design has them. Not an Undo
    /// step of its own: an edit or a grip records it with the rest.
    pub fn set_object_poses(&mut self, poses: Option<Vec<Pose>>) {
        self.object_poses = poses.filter(|p| p.len() == self.robot().objects.len());
    }
    /// Opens a tab of the work area.
    pub fn set_tab(&mut self, tab: Tab) {
        self.tab = tab;
    }
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    fn snapshot(&self) -> Snapshot {
        Snapshot {
            robot: self.robot().clone(),
            q: self.q.clone(),
            selected: self.selected,
            grip: self.grip,
            object_poses: self.object_poses.clone(),
        }
    }

    fn restore(&mut self, s: Snapshot) {
        // Snapshots were valid when taken, so the model always rebuilds.
        if let Ok(model) = Model::new(s.robot) {
            self.revisions.count(self.model.robot(), model.robot());
            self.model = model;
            self.q = s.q;
            self.selected = s.selected.min(self.robot().links.len().saturating_sub(1));
            self.grip = s.grip;
            self.object_poses = s.object_poses;
        }
    }

    /// Records the state as it is now as one Undo step (clearing Redo).
    pub(super) fn push_undo(&mut self) {
        let before = self.snapshot();
        self.push_snapshot(before);
    }

    fn push_snapshot(&mut self, before: Snapshot) {
        self.undo.push(before);
        if self.undo.len() > HISTORY_LIMIT {
            self.undo.remove(0);
        }
        self.redo.clear();
    }

    /// Joint values for the current model: kept per index where possible, clamped into limits,
    /// new joints at home.
    fn fit_joints(&self, q: &[f64]) -> Vec<f64> {
        self.robot()
            .links
            .iter()
            .enumerate()
            .map(|(i, l)| {
                let v = q
                    .get(i)
                    .copied()
                    .filter(|v| v.is_finite())
                    .unwrap_or(l.home);
                v.clamp(l.qlim[0], l.qlim[1])
            })
            .collect()
    }

    /// Applies a design edit if the result is valid; records it for undo. `selected` is the
    /// link to select afterwards (clamped).
    pub fn edit(
        &mut self,
        selected: Option<usize>,
        f: impl FnOnce(&mut Robot),
    ) -> Result<(), ValidationError> {
        let mut robot = self.robot().clone();
        f(&mut robot);
        if robot == *self.robot() {
            return Ok(());
        }
        let model = Model::new(robot)?;
        self.push_undo();
        let changed = self.revisions.count(self.model.robot(), model.robot());
        if changed.plan_inputs() {
            // A run's or a drag's object poses were for the design as it was.
            self.object_poses = None;
        }
        self.model = model;
        self.q = self.fit_joints(&self.q.clone());
        if let Some(s) = selected {
            self.selected = s;
        }
        self.selected = self
            .selected
            .min(self.robot().links.len().saturating_sub(1));
        if self
            .grip
            .is_some_and(|g| g.object >= self.robot().objects.len())
        {
            self.grip = None;
        }
        Ok(())
    }

    /// Replaces the whole design (preset, import, shared link) as one undoable edit; the tool
    /// lets go of what it held (the objects are the new design's).
    pub fn replace(&mut self, robot: Robot, q: Option<Vec<f64>>) -> Result<(), ValidationError> {
        let q = q.unwrap_or_else(|| robot.q_home());
        self.edit(Some(0), |r| *r = robot)?;
        self.q = self.fit_joints(&q);
        self.grip = None;
        self.object_poses = None;
        Ok(())
    }

    pub fn undo(&mut self) {
        if let Some(s) = self.undo.pop() {
            let now = self.snapshot();
            self.redo.push(now);
            self.restore(s);
        }
    }

    pub fn redo(&mut self) {
        if let Some(s) = self.redo.pop() {
            let now = self.snapshot();
            self.undo.push(now);
            self.restore(s);
        }
    }

    pub fn select(&mut self, i: usize) {
        self.selected = i.min(self.robot().links.len().saturating_sub(1));
    }

    /// Records the joint values the arm had before a direct move (a drag of the tool handle) as
    /// one Undo step; nothing when they did not change.
    pub fn record_pose(&mut self, q_before: Vec<f64>) {
        if q_before == self.q {
            return;
        }
        let mut before = self.snapshot();
        before.q = q_before;
        self.push_snapshot(before);
    }

    /// Moves joint `i` to `value` (rad or m), clamped into its limits. Not an undoable edit.
    pub fn set_joint(&mut self, i: usize, value: f64) {
        if let (Some(q), Some(l)) = (self.q.get_mut(i), self.model.robot().links.get(i)) {
            if value.is_finite() {
                *q = value.clamp(l.qlim[0], l.qlim[1]);
            }
        }
    }

    /// Sets every joint at once (clamped); ignores a vector of the wrong length.
    pub fn set_joints(&mut self, q: &[f64]) {
        if q.len() == self.q.len() {
            self.q = self.fit_joints(q);
        }
    }
}
