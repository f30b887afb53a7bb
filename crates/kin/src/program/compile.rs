//! A parsed program timed into way-points: each move lasts what the default speed (times the
//! program's `Speed`) allows on its longest joint (MoveJ) or along its line (MoveL); `Wait`
//! holds the last way-point; `Grip` and `Release` become events at their time. The result is a
//! [`TrajectorySpec`] for the trajectory planner, with each way-point's program line.

use super::error::{waypoint_name, ProgramError};
use super::parse::{Command, JointTarget, LineTarget, Name, Program};
use crate::fk;
use crate::ik::{IkOptions, IkSolver, IkTarget, LevenbergMarquardt};
use crate::model::Model;
use crate::pose::{pose_from_xyz_rpy, pose_to_rows, Pose};
use crate::robot::{Goal, Interp, TrajectorySpec, Waypoint, DEFAULT_RATE_HZ};
use crate::trajectory::plan::{goal_pose, PlannedTrajectory};

/// A revolute joint's fastest speed along a MoveJ at 100 % (rad/s).
pub const JOINT_SPEED_RAD_S: f64 = 1.0;
/// A prismatic joint's fastest speed along a MoveJ at 100 % (m/s).
pub const JOINT_SPEED_M_S: f64 = 0.25;
/// The tool's fastest speed along a MoveL at 100 % (m/s)…
pub const TOOL_SPEED_M_S: f64 = 0.25;
/// …and its fastest turn (rad/s).
pub const TOOL_SPEED_RAD_S: f64 = 1.0;
/// The shortest move (s), even for a move to where the arm is.
pub const MIN_MOVE_S: f64 = 0.1;
/// Peak over mean speed of a rest-to-rest quintic (the planner's joint segments): 15/8.
const QUINTIC_PEAK: f64 = 1.875;
/// Peak over mean speed of the planner's Cartesian lines (an LSPB path parameter at the
/// Toolbox's default cruise speed): 3/2.
const LINE_PEAK: f64 = 1.5;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventKind {
    Grip,
    Release,
}

/// A `Grip` or `Release` at its time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Event {
    pub t_s: f64,
    pub line: usize,
    pub kind: EventKind,
}

/// A program ready to plan.
#[derive(Clone, Debug, PartialEq)]
pub struct Compiled {
    /// The way-points: the start (the joint values the program runs from) at t = 0, then one per
    /// move or wait.
    pub spec: TrajectorySpec,
    /// Each way-point's program line (`None` for the start).
    pub lines: Vec<Option<usize>>,
    pub events: Vec<Event>,
}

impl Compiled {
    /// What went wrong in `plan` (of [`Compiled::spec`]), by program line: targets not reached,
    /// lines that cannot be followed, joint limits left, jumps between samples.
    pub fn problems(&self, plan: &PlannedTrajectory) -> Vec<String> {
        let place = |i: usize| match self.lines.get(i).copied().flatten() {
            Some(line) => format!("line {line}"),
            None => "the start".into(),
        };
        let reached = |i: usize| plan.waypoints.get(i).is_some_and(|w| w.status.reached());
        let mut out = Vec::new();
        for (i, w) in plan.waypoints.iter().enumerate() {
            if !w.status.reached() {
                let what = if i == 0 { "start" } else { "target" };
                out.push(format!("{}: the {what} {}", place(i), w.status.predicate()));
            }
        }
        for s in &plan.segments {
            if s.computed || (reached(s.end - 1) && reached(s.end)) {
                out.extend(s.problems.iter().map(|p| format!("{}: {p}", place(s.end))));
            }
        }
        out
    }
}

/// Where the program is while it is timed.
struct Cursor<'m> {
    model: &'m Model,
    ik: LevenbergMarquardt<'m>,
    /// Joint values (rad or m) after the last way-point: given, or IK's estimate of the planner's.
    q: Vec<f64>,
    t_s: f64,
    /// Fraction of the default speed.
    speed: f64,
}

impl Cursor<'_> {
    /// IK for `target` from the current joint values (the planner seeds the same way).
    fn solve(&mut self, target: &Pose) -> Vec<f64> {
        self.ik
            .solve(&IkTarget::pose(*target), &self.q, &IkOptions::default())
            .q
    }

    /// The time a MoveJ from here to `q` takes (s).
    fn joint_move_s(&self, q: &[f64]) -> f64 {
        let slowest = self
            .model
            .links()
            .iter()
            .zip(q.iter().zip(&self.q))
            .map(|(l, (a, b))| {
                let v = if l.revolute {
                    JOINT_SPEED_RAD_S
                } else {
                    JOINT_SPEED_M_S
                };
                (a - b).abs() / v
            })
            .fold(0.0, f64::max);
        (QUINTIC_PEAK * slowest / self.speed).max(MIN_MOVE_S)
    }

    /// The time a MoveL from the tool's pose to `target` takes (s).
    fn line_move_s(&self, target: &Pose) -> f64 {
        let from = fk::end_effector(self.model, &self.q);
        let distance = (target.translation.vector - from.translation.vector).norm();
        let angle = (from.rotation.inverse() * target.rotation).angle();
        let slowest = (distance / TOOL_SPEED_M_S).max(angle / TOOL_SPEED_RAD_S);
        (LINE_PEAK * slowest / self.speed).max(MIN_MOVE_S)
    }
}

/// Times `program` for `model` from the joint values `q_start` (rad or m). Way-point names
/// (`P1`, …) refer to the design's trajectory. Fails on a name that is not there and on a
/// program that moves nothing.
pub fn compile(
    model: &Model,
    program: &Program,
    q_start: &[f64],
) -> Result<Compiled, ProgramError> {
    let named = model
        .robot()
        .trajectory
        .as_ref()
        .map_or(&[][..], |t| t.waypoints.as_slice());
    let mut cursor = Cursor {
        model,
        ik: LevenbergMarquardt::new(model),
        q: q_start.to_vec(),
        t_s: 0.0,
        speed: 1.0,
    };
    let mut out = Compiled {
        spec: TrajectorySpec {
            rate_hz: model
                .robot()
                .trajectory
                .as_ref()
                .map_or(DEFAULT_RATE_HZ, |t| t.rate_hz),
            waypoints: vec![Waypoint {
                t: 0.0,
                goal: Goal::Joints {
                    q: q_start.to_vec(),
                },
                interp: Interp::JointQuintic,
            }],
        },
        lines: vec![None],
        events: Vec::new(),
    };
    for st in &program.statements {
        let lookup = |Name { name, column }: &Name| {
            let column = *column;
            named
                .iter()
                .enumerate()
                .find(|(i, _)| waypoint_name(*i).eq_ignore_ascii_case(name))
                .map(|(_, w)| w.goal.clone())
                .ok_or_else(|| ProgramError {
                    line: st.line,
                    column,
                    message: match named.len() {
                        0 => format!("no way-point named `{name}`: the design's trajectory has no way-points"),
                        n => format!(
                            "no way-point named `{name}`: the trajectory has {} to {}",
                            waypoint_name(0),
                            waypoint_name(n - 1)
                        ),
                    },
                })
        };
        let (goal, q_next, duration, interp) = match &st.command {
            Command::Speed(fraction) => {
                cursor.speed = *fraction;
                continue;
            }
            Command::Grip | Command::Release => {
                out.events.push(Event {
                    t_s: cursor.t_s,
                    line: st.line,
                    kind: if st.command == Command::Grip {
                        EventKind::Grip
                    } else {
                        EventKind::Release
                    },
                });
                continue;
            }
            Command::Wait(s) => {
                if *s == 0.0 {
                    continue;
                }
                let last = out.spec.waypoints.last().map(|w| w.goal.clone());
                let goal = last.unwrap_or(Goal::Joints {
                    q: cursor.q.clone(),
                });
                (goal, cursor.q.clone(), *s, Interp::JointQuintic)
            }
            Command::MoveJ(target) => {
                let (goal, q) = match target {
                    JointTarget::Joints(q) => (Goal::Joints { q: q.clone() }, q.clone()),
                    JointTarget::Named(name) => {
                        let goal = lookup(name)?;
                        let q = match &goal {
                            Goal::Joints { q } => q.clone(),
                            pose => cursor.solve(&goal_pose(model, pose)),
                        };
                        (goal, q)
                    }
                };
                let duration = cursor.joint_move_s(&q);
                (goal, q, duration, Interp::JointQuintic)
            }
            Command::Home => {
                let q = model.robot().q_home();
                let duration = cursor.joint_move_s(&q);
                (
                    Goal::Joints { q: q.clone() },
                    q,
                    duration,
                    Interp::JointQuintic,
                )
            }
            Command::MoveL(target) => {
                let (goal, pose) = match target {
                    LineTarget::Named(name) => {
                        let goal = lookup(name)?;
                        let pose = goal_pose(model, &goal);
                        (goal, pose)
                    }
                    LineTarget::Position(xyz) => {
                        let mut pose = fk::end_effector(model, &cursor.q);
                        pose.translation.vector = (*xyz).into();
                        (
                            Goal::Matrix {
                                t: pose_to_rows(&pose),
                            },
                            pose,
                        )
                    }
                    LineTarget::Pose(v) => {
                        let pose = pose_from_xyz_rpy([v[0], v[1], v[2]], [v[3], v[4], v[5]]);
                        (
                            Goal::Pose {
                                xyz: [v[0], v[1], v[2]],
                                rpy: [v[3], v[4], v[5]],
                            },
                            pose,
                        )
                    }
                };
                let duration = cursor.line_move_s(&pose);
                let q = cursor.solve(&pose);
                (goal, q, duration, Interp::CartesianLine)
            }
        };
        cursor.t_s += duration;
        cursor.q = q_next;
        out.spec.waypoints.push(Waypoint {
            t: cursor.t_s,
            goal,
            interp,
        });
        out.lines.push(Some(st.line));
    }
    if out.spec.waypoints.len() < 2 {
        return Err(ProgramError {
            line: program.statements.last().map_or(1, |s| s.line),
            column: 1,
            message: "the program moves nothing: add a MoveJ, MoveL, Home or Wait".into(),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets;
    use crate::program::parse;
    use crate::trajectory::plan::{plan, WaypointStatus};
    use std::f64::consts::{FRAC_PI_4, PI};

    fn puma() -> Model {
        Model::new(presets::robot("puma560").unwrap()).unwrap()
    }

    /// The Puma 560's home (rad): the Toolbox's nominal pose, elbow at −π.
    const QN: [f64; 6] = [0.0, FRAC_PI_4, -PI, 0.0, FRAC_PI_4, 0.0];

    fn run(model: &Model, text: &str) -> (Compiled, PlannedTrajectory) {
        let program = parse(text, model).unwrap();
        let c = compile(model, &program, &QN).unwrap();
        let p = plan(model, &c.spec, &QN);
        (c, p)
    }

    #[test]
    fn moves_are_timed_by_the_default_speed_and_plan_as_the_planner_plans_the_same_way_points() {
        let model = puma();
        let (c, p) = run(
            &model,
            "MoveJ 0.5 45deg -180deg 0 45deg 0\nSpeed 50\nMoveJ 0.5 45deg -180deg 0 45deg 1\nMoveL 0.5 0.2 0.3\n",
        );
        // Joint 1 moves 0.5 rad at 1 rad/s peak; then joint 6 moves 1 rad at half speed.
        let t1 = QUINTIC_PEAK * 0.5;
        let t2 = t1 + QUINTIC_PEAK * 1.0 / 0.5;
        let times: Vec<f64> = c.spec.waypoints.iter().map(|w| w.t).collect();
        assert!(
            (times[1] - t1).abs() < 1e-12 && (times[2] - t2).abs() < 1e-12,
            "{times:?}"
        );
        assert_eq!(c.lines, [None, Some(1), Some(3), Some(4)]);
        assert_eq!(c.spec.waypoints[3].interp, Interp::CartesianLine);
        // The same way-points written by hand plan to the very same samples.
        let q_at = |w: usize| match &c.spec.waypoints[w].goal {
            Goal::Joints { q } => q.clone(),
            g => panic!("{g:?}"),
        };
        let t_start = fk::end_effector(&model, &q_at(2));
        let mut target = t_start;
        target.translation.vector = [0.5, 0.2, 0.3].into();
        let line_s = {
            let d = (target.translation.vector - t_start.translation.vector).norm();
            (LINE_PEAK * d / TOOL_SPEED_M_S / 0.5).max(MIN_MOVE_S)
        };
        assert!((times[3] - (t2 + line_s)).abs() < 1e-12);
        let by_hand = TrajectorySpec {
            rate_hz: DEFAULT_RATE_HZ,
            waypoints: vec![
                Waypoint {
                    t: 0.0,
                    goal: Goal::Joints { q: QN.to_vec() },
                    interp: Interp::JointQuintic,
                },
                Waypoint {
                    t: t1,
                    goal: Goal::Joints { q: q_at(1) },
                    interp: Interp::JointQuintic,
                },
                Waypoint {
                    t: t2,
                    goal: Goal::Joints { q: q_at(2) },
                    interp: Interp::JointQuintic,
                },
                Waypoint {
                    t: t2 + line_s,
                    goal: Goal::Matrix {
                        t: pose_to_rows(&target),
                    },
                    interp: Interp::CartesianLine,
                },
            ],
        };
        assert_eq!(c.spec, by_hand);
        assert_eq!(p, plan(&model, &by_hand, &QN));
        assert!(
            p.waypoints
                .iter()
                .all(|w| w.status == WaypointStatus::Converged),
            "{:?}",
            c.problems(&p)
        );
        assert!(c.problems(&p).is_empty());
        // The line keeps the tool's orientation and ends at the target.
        let k0 = p.samples.t.iter().position(|&t| t >= t2).unwrap();
        for q in &p.samples.q[k0..] {
            let r = fk::end_effector(&model, q).rotation;
            let off =
                nalgebra::UnitQuaternion::from_rotation_matrix(&(r.inverse() * t_start.rotation))
                    .angle();
            assert!(off < 1e-6, "turned by {off} rad");
        }
        let end = fk::end_effector(&model, p.samples.q.last().unwrap());
        assert!((end.translation.vector - target.translation.vector).norm() < 1e-6);
    }

    #[test]
    fn wait_holds_home_returns_and_grip_and_release_are_events_at_their_time() {
        let model = puma();
        let (c, p) = run(
            &model,
            "MoveL 0.45 -0.1 0.2\nGrip\nWait 0.5\n\nRelease # done\nHome\nWait 0\n",
        );
        let t1 = c.spec.waypoints[1].t;
        assert_eq!(c.spec.waypoints.len(), 4, "Wait 0 adds nothing");
        assert!((c.spec.waypoints[2].t - (t1 + 0.5)).abs() < 1e-12);
        assert_eq!(
            c.spec.waypoints[2].goal, c.spec.waypoints[1].goal,
            "the wait holds the last target"
        );
        assert_eq!(
            c.spec.waypoints[3].goal,
            Goal::Joints {
                q: model.robot().q_home()
            }
        );
        assert_eq!(
            c.events,
            [
                Event {
                    t_s: t1,
                    line: 2,
                    kind: EventKind::Grip
                },
                Event {
                    t_s: t1 + 0.5,
                    line: 5,
                    kind: EventKind::Release
                },
            ]
        );
        // Still during the wait.
        let during: Vec<&Vec<f64>> = p
            .samples
            .t
            .iter()
            .zip(&p.samples.q)
            .filter(|(t, _)| **t >= t1 && **t <= t1 + 0.5)
            .map(|(_, q)| q)
            .collect();
        assert!(during.len() > 40);
        assert!(during
            .windows(2)
            .all(|w| w[0].iter().zip(w[1]).all(|(a, b)| (a - b).abs() < 1e-9)));
        let last = p.samples.q.last().unwrap();
        assert!(last
            .iter()
            .zip(model.robot().q_home())
            .all(|(a, b)| (a - b).abs() < 1e-12));
        assert!(c.problems(&p).is_empty(), "{:?}", c.problems(&p));
    }

    #[test]
    fn named_way_points_come_from_the_trajectory_and_a_missing_one_is_an_error() {
        let mut robot = presets::robot("puma560").unwrap();
        let model = Model::new(robot.clone()).unwrap();
        let program = parse("MoveJ P1\nMoveL p2\n", &model).unwrap();
        let e = compile(&model, &program, &QN).unwrap_err();
        assert_eq!(
            e.to_string(),
            "line 1, column 7: no way-point named `P1`: the design's trajectory has no way-points"
        );
        let pose = fk::end_effector(&model, &QN);
        let mut lower = pose;
        lower.translation.vector.z -= 0.1;
        robot.trajectory = Some(TrajectorySpec {
            rate_hz: 50.0,
            waypoints: vec![
                Waypoint {
                    t: 0.0,
                    goal: Goal::Joints { q: QN.to_vec() },
                    interp: Interp::JointQuintic,
                },
                Waypoint {
                    t: 1.0,
                    goal: Goal::Matrix {
                        t: pose_to_rows(&lower),
                    },
                    interp: Interp::CartesianLine,
                },
            ],
        });
        let model = Model::new(robot).unwrap();
        let c = compile(&model, &parse("MoveJ P1\nMoveL p2\n", &model).unwrap(), &QN).unwrap();
        assert_eq!(c.spec.rate_hz, 50.0);
        assert_eq!(
            c.spec.waypoints[2].goal,
            model.robot().trajectory.as_ref().unwrap().waypoints[1].goal
        );
        let e = compile(&model, &parse("Home\nMoveJ P3", &model).unwrap(), &QN).unwrap_err();
        assert_eq!(
            e.to_string(),
            "line 2, column 7: no way-point named `P3`: the trajectory has P1 to P2"
        );
    }

    #[test]
    fn an_unreachable_target_names_its_line_and_a_program_that_moves_nothing_is_refused() {
        let model = puma();
        let (c, p) = run(
            &model,
            "Speed 100\nMoveJ 0 0.7 -3 0 0.7 0\nMoveL 3 0 0.5\nHome\n",
        );
        let problems = c.problems(&p);
        assert!(
            problems
                .iter()
                .any(|m| m == "line 3: the target cannot be reached"),
            "{problems:?}"
        );
        assert!(
            problems.iter().all(|m| m.starts_with("line 3:")),
            "{problems:?}"
        );
        let e = compile(
            &model,
            &parse("# nothing\nSpeed 20\nGrip\n", &model).unwrap(),
            &QN,
        )
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "line 3, column 1: the program moves nothing: add a MoveJ, MoveL, Home or Wait"
        );
    }
}
