//! The trajectory actions: the way-point table's rows and cells, the sample rate, a pasted pose
//! matrix and a CSV import. Every one is an undoable design edit, validated like the link table.

use linklab_kin::pose::{pose_from_rows, Pose};
use linklab_kin::robot::{Goal, Interp, JointType, TrajectorySpec, Waypoint, DEFAULT_RATE_HZ};
use linklab_kin::{fk, ValidationError};

use super::store::Store;
use crate::units::{Quantity, Units};

/// One editable value of a way-point row.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WaypointCell {
    /// Its time (s).
    Time,
    /// x, y, z (length) and roll, pitch, yaw (angle) of a pose, 0–5.
    Pose(usize),
    /// Joint `j`'s value.
    Joint(usize),
}

/// Names of the pose cells.
pub const POSE_CELLS: [&str; 6] = ["x", "y", "z", "roll", "pitch", "yaw"];

fn waypoint_path(i: usize, field: &str) -> String {
    format!("trajectory.waypoints[{i}].{field}")
}

fn no_waypoint(i: usize) -> ValidationError {
    ValidationError::single(
        format!("trajectory.waypoints[{i}]"),
        format!("there is no way-point {}", i + 1),
    )
}

/// A tool pose as a pose goal: position (m) and roll, pitch, yaw (rad).
pub fn pose_goal(t: &Pose) -> Goal {
    let v = t.translation.vector;
    let (roll, pitch, yaw) = t.rotation.euler_angles();
    Goal::Pose {
        xyz: [v.x, v.y, v.z],
        rpy: [roll, pitch, yaw],
    }
}

/// Position (m) and roll, pitch, yaw (rad) of a pose goal or matrix goal.
pub fn xyz_rpy(goal: &Goal) -> Option<([f64; 3], [f64; 3])> {
    match goal {
        Goal::Pose { xyz, rpy } => Some((*xyz, *rpy)),
        Goal::Matrix { t } => xyz_rpy(&pose_goal(&pose_from_rows(t))),
        Goal::Joints { .. } => None,
    }
}

/// Reads a pasted 3×4 or 4×4 pose matrix (numbers separated by spaces, tabs, commas or
/// semicolons, row by row; the 4×4's last row must be 0 0 0 1).
pub fn parse_matrix(text: &str) -> Result<[[f64; 4]; 4], String> {
    let numbers: Vec<f64> = text
        .split(|c: char| c.is_whitespace() || matches!(c, ',' | ';' | '[' | ']'))
        .filter(|s| !s.is_empty())
        .map(|s| {
            s.parse::<f64>()
                .map_err(|_| format!("{} is not a number", linklab_kin::human::quoted(s)))
        })
        .collect::<Result<_, _>>()?;
    if numbers.len() != 12 && numbers.len() != 16 {
        return Err(format!(
            "a pose matrix has 12 (3×4) or 16 (4×4) numbers; this has {}",
            numbers.len()
        ));
    }
    let mut t = [[0.0, 0.0, 0.0, 1.0]; 4];
    for r in 0..numbers.len() / 4 {
        t[r].copy_from_slice(&numbers[4 * r..4 * r + 4]);
    }
    Ok(t)
}

impl Store {
    /// The design's way-points and rate (none yet: an empty list at the default rate).
    pub fn trajectory(&self) -> TrajectorySpec {
        self.robot().trajectory.clone().unwrap_or(TrajectorySpec {
            rate_hz: DEFAULT_RATE_HZ,
            waypoints: Vec::new(),
        })
    }

    fn edit_trajectory(
        &mut self,
        f: impl FnOnce(&mut TrajectorySpec),
    ) -> Result<(), ValidationError> {
        let mut spec = self.trajectory();
        f(&mut spec);
        self.edit(None, |r| r.trajectory = Some(spec))
    }

    /// Adds the arm's current tool pose as a way-point one second after the last (at 0 s when
    /// it is the first), reached by a joint quintic.
    pub fn add_waypoint(&mut self) -> Result<(), ValidationError> {
        let t_tool = fk::end_effector(self.model(), self.q());
        self.add_pose_waypoint(&t_tool)
    }

    /// Adds a tool pose as a way-point (x, y, z, roll, pitch, yaw) one second after the last.
    pub fn add_pose_waypoint(&mut self, t: &Pose) -> Result<(), ValidationError> {
        self.push_waypoint(pose_goal(t))
    }

    /// Adds a pasted 3×4 or 4×4 pose matrix as a way-point one second after the last.
    pub fn add_matrix_waypoint(&mut self, text: &str) -> Result<(), ValidationError> {
        let t = parse_matrix(text).map_err(|m| ValidationError::single("pose matrix", m))?;
        self.push_waypoint(Goal::Matrix { t })
    }

    /// Appends `goal` one second after the last way-point (at 0 s when it is the first), reached
    /// by a joint quintic.
    fn push_waypoint(&mut self, goal: Goal) -> Result<(), ValidationError> {
        self.edit_trajectory(|s| {
            let t = s.waypoints.last().map_or(0.0, |w| w.t + 1.0);
            s.waypoints.push(Waypoint {
                t,
                goal,
                interp: Interp::JointQuintic,
            });
        })
    }

    pub fn delete_waypoint(&mut self, i: usize) -> Result<(), ValidationError> {
        if i >= self.trajectory().waypoints.len() {
            return Err(no_waypoint(i));
        }
        self.edit_trajectory(|s| {
            s.waypoints.remove(i);
        })
    }

    /// Swaps way-point `i`'s target and interpolation with its neighbour `i + delta` (±1); the
    /// times stay in their rows, so they keep increasing.
    pub fn move_waypoint(&mut self, i: usize, delta: isize) -> Result<(), ValidationError> {
        let n = self.trajectory().waypoints.len();
        let Some(other) = i.checked_add_signed(delta).filter(|&o| o < n && i < n) else {
            return Ok(());
        };
        self.edit_trajectory(|s| {
            let (a, b) = (s.waypoints[i].clone(), s.waypoints[other].clone());
            s.waypoints[i] = Waypoint { t: a.t, ..b };
            s.waypoints[other] = Waypoint { t: b.t, ..a };
        })
    }

    /// Sets one cell from typed text in display units. A pose cell of a matrix way-point turns
    /// it into a pose (x, y, z, roll, pitch, yaw) first.
    pub fn set_waypoint_cell(
        &mut self,
        i: usize,
        cell: WaypointCell,
        text: &str,
        units: Units,
    ) -> Result<(), ValidationError> {
        let spec = self.trajectory();
        let w = spec.waypoints.get(i).ok_or_else(|| no_waypoint(i))?;
        let (quantity, path) = match cell {
            WaypointCell::Time => (Quantity::Plain, waypoint_path(i, "t")),
            WaypointCell::Pose(k) if k < 3 => {
                (Quantity::Length, waypoint_path(i, &format!("xyz[{k}]")))
            }
            WaypointCell::Pose(k) => (
                Quantity::Angle,
                waypoint_path(i, &format!("rpy[{}]", k - 3)),
            ),
            WaypointCell::Joint(j) => {
                let joint = self.robot().links.get(j).map(|l| l.joint);
                let q = if joint == Some(JointType::Prismatic) {
                    Quantity::Length
                } else {
                    Quantity::Angle
                };
                (q, waypoint_path(i, &format!("q[{j}]")))
            }
        };
        let v = units
            .parse(quantity, text)
            .map_err(|m| ValidationError::single(path.clone(), m))?;
        let goal = match (cell, &w.goal) {
            (WaypointCell::Time, g) => g.clone(),
            (WaypointCell::Pose(k), g) => match xyz_rpy(g) {
                Some((mut xyz, mut rpy)) => {
                    if k < 3 {
                        xyz[k] = v;
                    } else {
                        rpy[k - 3] = v;
                    }
                    Goal::Pose { xyz, rpy }
                }
                None => {
                    return Err(ValidationError::single(
                        path,
                        "this way-point holds joint values, not a pose",
                    ))
                }
            },
            (WaypointCell::Joint(j), Goal::Joints { q }) if j < q.len() => {
                let mut q = q.clone();
                q[j] = v;
                Goal::Joints { q }
            }
            (WaypointCell::Joint(_), _) => {
                return Err(ValidationError::single(
                    path,
                    "this way-point holds a pose, not joint values",
                ))
            }
        };
        self.edit_trajectory(|s| {
            let w = &mut s.waypoints[i];
            if cell == WaypointCell::Time {
                w.t = v;
            }
            w.goal = goal;
        })
    }

    pub fn set_waypoint_interp(&mut self, i: usize, interp: Interp) -> Result<(), ValidationError> {
        if i >= self.trajectory().waypoints.len() {
            return Err(no_waypoint(i));
        }
        self.edit_trajectory(|s| s.waypoints[i].interp = interp)
    }

    /// Turns way-point `i` into joint values (the arm's current ones) or into a pose (the tool
    /// pose its joint values give).
    pub fn set_waypoint_joints(&mut self, i: usize, joints: bool) -> Result<(), ValidationError> {
        let spec = self.trajectory();
        let w = spec.waypoints.get(i).ok_or_else(|| no_waypoint(i))?;
        let goal = match (&w.goal, joints) {
            (Goal::Joints { .. }, true) | (Goal::Pose { .. } | Goal::Matrix { .. }, false) => {
                return Ok(())
            }
            (_, true) => Goal::Joints {
                q: self.q().to_vec(),
            },
            (Goal::Joints { q }, false) => pose_goal(&fk::end_effector(self.model(), q)),
        };
        self.edit_trajectory(|s| s.waypoints[i].goal = goal)
    }

    /// Sets the sample rate (samples per second) from typed text.
    pub fn set_sample_rate(&mut self, text: &str) -> Result<(), ValidationError> {
        let v = text.trim().parse::<f64>().map_err(|_| {
            ValidationError::single(
                "trajectory.rate_hz",
                format!("{} is not a number", linklab_kin::human::quoted(text)),
            )
        })?;
        self.edit_trajectory(|s| s.rate_hz = v)
    }

    /// Replaces every way-point (a CSV import), keeping the sample rate; one undoable edit.
    pub fn replace_waypoints(&mut self, waypoints: Vec<Waypoint>) -> Result<(), ValidationError> {
        self.edit_trajectory(|s| s.waypoints = waypoints)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::names_field;
    use linklab_kin::presets;

    fn puma() -> Store {
        Store::new(presets::robot("puma560").unwrap()).unwrap()
    }

    #[test]
    fn add_edit_move_and_delete_way_points_with_undo() {
        let mut s = puma();
        let u = Units::default();
        s.add_waypoint().unwrap();
        s.set_joint(0, 0.5);
        s.add_waypoint().unwrap();
        let spec = s.trajectory();
        assert_eq!(
            spec.waypoints.iter().map(|w| w.t).collect::<Vec<_>>(),
            [0.0, 1.0]
        );
        // The second way-point is the tool pose at the new joint values.
        let t = fk::end_effector(s.model(), s.q());
        let (xyz, _) = xyz_rpy(&spec.waypoints[1].goal).unwrap();
        assert!((xyz[0] - t.translation.x).abs() < 1e-12);
        s.set_waypoint_cell(1, WaypointCell::Time, "2.5", u)
            .unwrap();
        s.set_waypoint_cell(1, WaypointCell::Pose(2), "0.3", u)
            .unwrap();
        assert_eq!(
            xyz_rpy(&s.trajectory().waypoints[1].goal).unwrap().0[2],
            0.3
        );
        s.set_waypoint_interp(1, Interp::CartesianLine).unwrap();
        s.move_waypoint(1, -1).unwrap();
        let w = s.trajectory().waypoints;
        assert_eq!((w[0].t, w[1].t), (0.0, 2.5), "times stay in their rows");
        assert_eq!(w[0].interp, Interp::CartesianLine);
        s.delete_waypoint(0).unwrap();
        assert_eq!(s.trajectory().waypoints.len(), 1);
        s.undo();
        assert_eq!(s.trajectory().waypoints.len(), 2);
    }

    #[test]
    fn a_direct_move_of_the_arm_is_one_undo_step() {
        let mut s = puma();
        let q0 = s.q().to_vec();
        s.set_joint(0, 0.4);
        s.set_joint(1, 0.2);
        s.record_pose(q0.clone());
        s.undo();
        assert_eq!(s.q(), &q0[..]);
        s.redo();
        assert_eq!((s.q()[0], s.q()[1]), (0.4, 0.2));
        // Recording without a change adds no step.
        s.undo();
        let q = s.q().to_vec();
        s.record_pose(q);
        assert!(!s.can_undo());
    }

    #[test]
    fn a_bad_cell_changes_nothing_and_names_its_place() {
        let mut s = puma();
        let u = Units::default();
        s.add_waypoint().unwrap();
        s.add_waypoint().unwrap();
        let before = s.trajectory();
        let e = s
            .set_waypoint_cell(1, WaypointCell::Time, "0", u)
            .unwrap_err();
        assert!(names_field(&e, "trajectory.waypoints[1].t"), "{e}");
        let e = s
            .set_waypoint_cell(0, WaypointCell::Pose(4), "abc", u)
            .unwrap_err();
        assert!(names_field(&e, "trajectory.waypoints[0].rpy[1]"), "{e}");
        assert!(s.set_sample_rate("0").is_err());
        assert!(s
            .set_waypoint_cell(0, WaypointCell::Joint(0), "1", u)
            .is_err());
        assert_eq!(s.trajectory(), before);
    }

    #[test]
    fn joint_values_and_poses_convert_and_a_pasted_matrix_becomes_a_way_point() {
        let mut s = puma();
        s.add_waypoint().unwrap();
        s.set_waypoint_joints(0, true).unwrap();
        assert_eq!(
            s.trajectory().waypoints[0].goal,
            Goal::Joints { q: s.q().to_vec() }
        );
        s.set_waypoint_cell(
            0,
            WaypointCell::Joint(1),
            "30",
            Units {
                degrees: true,
                millimetres: false,
            },
        )
        .unwrap();
        s.set_waypoint_joints(0, false).unwrap();
        assert!(matches!(
            s.trajectory().waypoints[0].goal,
            Goal::Pose { .. }
        ));
        s.add_matrix_waypoint("1 0 0 0.4\n0 1 0 0\n0 0 1 0.3")
            .unwrap();
        let w = s.trajectory().waypoints;
        assert_eq!(w[1].t, 1.0);
        assert_eq!(xyz_rpy(&w[1].goal).unwrap().0, [0.4, 0.0, 0.3]);
        assert!(s
            .add_matrix_waypoint("1 2 3")
            .unwrap_err()
            .to_string()
            .contains("12 (3×4) or 16"));
        assert!(parse_matrix("1,0,0,0;0,1,0,0;0,0,1,0;0,0,0,1").is_ok());
    }
}
