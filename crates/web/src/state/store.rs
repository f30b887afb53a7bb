//! [`Store`]: the one app state — a valid design, the joint values, the selection and the edit
//! history — and the edit, undo and joint operations every action is built from.

use linklab_kin::{Model, Robot, ValidationError};

/// How many edits undo remembers.
pub const HISTORY_LIMIT: usize = 200;

#[derive(Clone, Debug, PartialEq)]
struct Snapshot {
    robot: Robot,
    q: Vec<f64>,
    selected: usize,
}

/// The app state: a valid design (held once, inside its [`Model`]), the joint values (rad or m)
/// and the selected link.
#[derive(Clone, Debug)]
pub struct Store {
    model: Model,
    q: Vec<f64>,
    selected: usize,
    undo: Vec<Snapshot>,
    redo: Vec<Snapshot>,
    /// Bumped by every change of design, so views can tell a new arm from a moved one.
    revision: u64,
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
            undo: Vec::new(),
            redo: Vec::new(),
            revision: 0,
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
    pub fn revision(&self) -> u64 {
        self.revision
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
        }
    }

    fn restore(&mut self, s: Snapshot) {
        // Snapshots were valid when taken, so the model always rebuilds.
        if let Ok(model) = Model::new(s.robot) {
            self.model = model;
            self.q = s.q;
            self.selected = s.selected.min(self.robot().links.len().saturating_sub(1));
            self.revision += 1;
        }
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
        let before = self.snapshot();
        self.undo.push(before);
        if self.undo.len() > HISTORY_LIMIT {
            self.undo.remove(0);
        }
        self.redo.clear();
        self.model = model;
        self.q = self.fit_joints(&self.q.clone());
        if let Some(s) = selected {
            self.selected = s;
        }
        self.selected = self
            .selected
            .min(self.robot().links.len().saturating_sub(1));
        self.revision += 1;
        Ok(())
    }

    /// Replaces the whole design (preset, import, shared link) as one undoable edit.
    pub fn replace(&mut self, robot: Robot, q: Option<Vec<f64>>) -> Result<(), ValidationError> {
        let q = q.unwrap_or_else(|| robot.q_home());
        self.edit(Some(0), |r| *r = robot)?;
        self.q = self.fit_joints(&q);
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
        self.undo.push(before);
        if self.undo.len() > HISTORY_LIMIT {
            self.undo.remove(0);
        }
        self.redo.clear();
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
