//! Planning a design's timed way-point trajectory ([`crate::robot::TrajectorySpec`]): IK for every
//! pose way-point, seeded from the previous solution so the arm stays on one solution branch;
//! each segment moved as its way-point says (joint quintic, joint trapezoidal or a Cartesian
//! line solved sample by sample); torques by RNE along the samples; and a report per way-point
//! (converged, near a singularity, unreachable, …) and per segment (not computed and why, joint
//! limits left, joint jumps between samples). A failed way-point never hides the rest: every
//! segment that does not touch it still computes.

use std::f64::consts::TAU;

use super::cartesian::{central_difference, ctraj_poses};
use super::joint::{jtraj, lspb, JointTrajectory};
use crate::data::Data;
use crate::fk;
use crate::human;
use crate::ik::{IkOptions, IkSolver, IkStatus, IkTarget, LevenbergMarquardt};
use crate::jacobian::{self, NEAR_SINGULAR_INVERSE_CONDITION};
use crate::model::Model;
use crate::pose::{pose_from_rows, pose_from_xyz_rpy, Pose};
use crate::robot::{Goal, Interp, TrajectorySpec, Waypoint};

/// A joint step between two samples counts as a jump (a change of solution branch) when it is
/// larger than this many times the segment's median step for that joint…
const JUMP_FACTOR: f64 = 8.0;
/// …and larger than this (rad or m).
const JUMP_MIN: f64 = 0.05;
/// Joint values closer than this (rad or m) are the same configuration.
const SAME_JOINTS: f64 = 1e-6;

/// How a way-point ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WaypointStatus {
    /// Reached (a pose within the IK tolerances, or joint values within their limits).
    Converged,
    /// Reached, but the Jacobian there is near-singular.
    NearSingular,
    /// The pose is out of the arm's reach.
    Unreachable,
    /// IK found no solution within its budget.
    NoSolution,
    /// Joint values outside their limits.
    OutsideLimits,
}

impl WaypointStatus {
    pub const ALL: [WaypointStatus; 5] = [
        WaypointStatus::Converged,
        WaypointStatus::NearSingular,
        WaypointStatus::Unreachable,
        WaypointStatus::NoSolution,
        WaypointStatus::OutsideLimits,
    ];

    /// The status as a stable key, for scripts to test (`linklab plan`'s and the JS module's
    /// `status`; docs/cli.md lists them all).
    pub fn key(self) -> &'static str {
        match self {
            WaypointStatus::Converged => "converged",
            WaypointStatus::NearSingular => "near_singular",
            WaypointStatus::Unreachable => "unreachable",
            WaypointStatus::NoSolution => "no_solution",
            WaypointStatus::OutsideLimits => "outside_limits",
        }
    }

    /// The status in words, as the app says it (and `linklab plan`'s `message`).
    pub fn words(self) -> &'static str {
        match self {
            WaypointStatus::Converged => "converged",
            WaypointStatus::NearSingular => "near a singularity",
            WaypointStatus::Unreachable => "unreachable",
            WaypointStatus::NoSolution => "no solution found",
            WaypointStatus::OutsideLimits => "outside the joint limits",
        }
    }

    /// What the status says of a way-point, as the end of a sentence ("way-point 2 cannot be
    /// reached", "line 3: the target cannot be reached").
    pub fn predicate(self) -> &'static str {
        match self {
            WaypointStatus::Converged => "is reached",
            WaypointStatus::NearSingular => "is reached near a singularity",
            WaypointStatus::Unreachable => "cannot be reached",
            WaypointStatus::NoSolution => "has no solution: IK found none within its budget",
            WaypointStatus::OutsideLimits => "is outside the joint limits",
        }
    }

    /// Whether the way-point has joint values the motion can pass through.
    pub fn reached(self) -> bool {
        matches!(
            self,
            WaypointStatus::Converged | WaypointStatus::NearSingular
        )
    }
}

/// What became of one way-point.
#[derive(Clone, Debug, PartialEq)]
pub struct WaypointReport {
    pub status: WaypointStatus,
    /// The joint values there (rad or m): the solution, or the closest pose found.
    pub q: Vec<f64>,
    /// Remaining position error (m) and rotation error (rad) of `q` against the way-point.
    pub err_pos_m: f64,
    pub err_rot_rad: f64,
}

/// What became of the segment that ends at way-point `end` (it starts at `end − 1`).
#[derive(Clone, Debug, PartialEq)]
pub struct SegmentReport {
    pub end: usize,
    /// Whether its samples are in the plan.
    pub computed: bool,
    /// Problems in words: why it was not computed, limits left, jumps between samples.
    pub problems: Vec<String>,
}

/// A planned trajectory: the samples of every computed segment, the torques along them, and a
/// report per way-point and per segment.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct PlannedTrajectory {
    /// Times (s), q, q̇, q̈ of the samples, in time order.
    pub samples: JointTrajectory,
    /// Joint torques at each sample (N·m or N): RNE with the design's gravity, friction and motor
    /// terms.
    pub tau: Vec<Vec<f64>>,
    pub waypoints: Vec<WaypointReport>,
    /// One per segment (way-points 1…).
    pub segments: Vec<SegmentReport>,
}

impl PlannedTrajectory {
    /// The plan's numbers as one flat array and the segments' problems, for handing across a
    /// thread (a Web Worker's message): `[n, samples, way-points, segments]`, then per sample
    /// `t, q[n], qd[n], qdd[n], tau[n]`, per way-point `status (index in WaypointStatus::ALL),
    /// err_pos, err_rot, q[n]`, per segment `end, computed (0/1)`.
    pub fn pack(&self) -> (Vec<f64>, Vec<Vec<String>>) {
        let s = &self.samples;
        let n =
            s.q.first()
                .or(self.waypoints.first().map(|w| &w.q))
                .map_or(0, Vec::len);
        let mut out = vec![
            n as f64,
            s.t.len() as f64,
            self.waypoints.len() as f64,
            self.segments.len() as f64,
        ];
        for k in 0..s.t.len() {
            out.push(s.t[k]);
            for v in [&s.q[k], &s.qd[k], &s.qdd[k], &self.tau[k]] {
                out.extend_from_slice(v);
            }
        }
        for w in &self.waypoints {
            let code = WaypointStatus::ALL
                .iter()
                .position(|&x| x == w.status)
                .unwrap_or(0);
            out.extend([code as f64, w.err_pos_m, w.err_rot_rad]);
            out.extend_from_slice(&w.q);
        }
        for g in &self.segments {
            out.extend([g.end as f64, f64::from(u8::from(g.computed))]);
        }
        (
            out,
            self.segments.iter().map(|g| g.problems.clone()).collect(),
        )
    }

    /// The plan from [`PlannedTrajectory::pack`]'s output; `None` when it does not fit together.
    pub fn unpack(packed: &[f64], problems: Vec<Vec<String>>) -> Option<PlannedTrajectory> {
        let head = packed.get(..4)?;
        let [n, samples, waypoints, segments] =
            [head[0], head[1], head[2], head[3]].map(|v| v as usize);
        let mut rest = packed.get(4..)?.iter().copied();
        let mut take = |count: usize| -> Option<Vec<f64>> {
            let v: Vec<f64> = rest.by_ref().take(count).collect();
            (v.len() == count).then_some(v)
        };
        let mut p = PlannedTrajectory::default();
        for _ in 0..samples {
            let row = take(1 + 4 * n)?;
            let part = |i: usize| row[1 + i * n..1 + (i + 1) * n].to_vec();
            p.samples.t.push(row[0]);
            p.samples.q.push(part(0));
            p.samples.qd.push(part(1));
            p.samples.qdd.push(part(2));
            p.tau.push(part(3));
        }
        for _ in 0..waypoints {
            let row = take(3 + n)?;
            p.waypoints.push(WaypointReport {
                status: *WaypointStatus::ALL.get(row[0] as usize)?,
                err_pos_m: row[1],
                err_rot_rad: row[2],
                q: row[3..].to_vec(),
            });
        }
        if problems.len() != segments {
            return None;
        }
        for problems in problems {
            let row = take(2)?;
            p.segments.push(SegmentReport {
                end: row[0] as usize,
                computed: row[1] != 0.0,
                problems,
            });
        }
        take(1).is_none().then_some(p)
    }
}

/// Plans `spec` for `model` in one go; the first pose way-point's IK is seeded with `q_seed`
/// (rad or m). `spec` must be valid (see [`crate::validate`]). [`PlanJob`] plans the same in
/// slices.
pub fn plan(model: &Model, spec: &TrajectorySpec, q_seed: &[f64]) -> PlannedTrajectory {
    let mut job = PlanJob::new(model, spec.clone(), q_seed);
    while !job.step(usize::MAX) {}
    job.finish()
}

/// A plan computed a slice at a time, so that an app stays responsive, shows progress and can
/// cancel: [`PlanJob::step`] solves at most a given number of Cartesian samples, then returns.
/// The result is the same as [`plan`]'s, whatever the slices.
pub struct PlanJob<'m> {
    planner: Planner<'m>,
    spec: TrajectorySpec,
    out: PlannedTrajectory,
    /// Seed of the next pose way-point's IK (the last reached solution).
    seed: Vec<f64>,
    /// The last segment whose samples are in `out` (its end way-point).
    last_included: Option<usize>,
    /// The way-point whose segment is being planned.
    next: usize,
    /// The Cartesian line of that segment, partly solved.
    line: Option<Line>,
}

/// A Cartesian line being solved sample by sample.
struct Line {
    times: Vec<f64>,
    poses: Vec<Pose>,
    q: Vec<Vec<f64>>,
    /// Why it cannot be followed, once a sample fails.
    failed: Option<String>,
}

impl<'m> PlanJob<'m> {
    pub fn new(model: &'m Model, spec: TrajectorySpec, q_seed: &[f64]) -> Self {
        PlanJob {
            planner: Planner {
                model,
                ik: LevenbergMarquardt::new(model),
                data: Data::new(model),
            },
            spec,
            out: PlannedTrajectory::default(),
            seed: q_seed.to_vec(),
            last_included: None,
            next: 0,
            line: None,
        }
    }

    /// Plans on, solving at most `max_samples` Cartesian samples (joint segments are analytic
    /// and not counted); true when every way-point is done.
    pub fn step(&mut self, max_samples: usize) -> bool {
        let mut budget = max_samples;
        while self.next < self.spec.waypoints.len() {
            let i = self.next;
            let wp = self.spec.waypoints[i].clone();
            let from = (i > 0)
                .then(|| &self.out.waypoints[i - 1])
                .filter(|prev| prev.status.reached() && wp.interp == Interp::CartesianLine)
                .map(|prev| (prev.q.clone(), self.spec.waypoints[i - 1].t));
            if let Some((q_prev, t_prev)) = from {
                let PlanJob {
                    planner,
                    line,
                    spec,
                    ..
                } = self;
                let line = line.get_or_insert_with(|| {
                    let target = goal_pose(planner.model, &wp.goal);
                    Line::new(planner.model, &q_prev, &target, t_prev, wp.t, spec.rate_hz)
                });
                while line.failed.is_none() && line.q.len() < line.poses.len() {
                    if budget == 0 {
                        return false;
                    }
                    planner.line_sample(line, &q_prev);
                    budget -= 1;
                }
            }
            let line = self.line.take();
            self.finish_waypoint(i, &wp, line.map(Line::into_path));
            self.next += 1;
        }
        true
    }

    /// Share of the way-points done, 0–1.
    pub fn progress(&self) -> f64 {
        let n = self.spec.waypoints.len().max(1) as f64;
        let within = self
            .line
            .as_ref()
            .map_or(0.0, |l| l.q.len() as f64 / l.poses.len().max(1) as f64);
        ((self.next as f64 + within) / n).min(1.0)
    }

    /// The plan, with the torques along its samples.
    pub fn finish(mut self) -> PlannedTrajectory {
        self.out.tau = self.out.samples.torques(self.planner.model);
        self.out
    }

    /// Way-point `i`'s report and the samples of the segment that ends at it; `path` is its
    /// Cartesian line when one was solved.
    fn finish_waypoint(
        &mut self,
        i: usize,
        wp: &Waypoint,
        path: Option<Result<JointTrajectory, String>>,
    ) {
        let model = self.planner.model;
        let target = goal_pose(model, &wp.goal);
        let segment = (i > 0).then(|| {
            let prev = &self.out.waypoints[i - 1];
            (
                prev.status.reached(),
                prev.q.clone(),
                self.spec.waypoints[i - 1].t,
            )
        });
        let mut problems = Vec::new();
        // A Cartesian segment from a reached way-point decides this way-point's solution: the
        // path's last sample, so the arm does not switch branch at its end.
        let path = match path {
            Some(Ok(p)) => Some(p),
            Some(Err(e)) => {
                problems.push(e);
                None
            }
            None => None,
        };
        let report = match &path {
            Some(p) => {
                let q_end = p.q.last().expect("a path has samples");
                if let Goal::Joints { q } = &wp.goal {
                    let off = q
                        .iter()
                        .zip(q_end)
                        .map(|(a, b)| (a - b).abs())
                        .fold(0.0, f64::max);
                    if off > SAME_JOINTS {
                        problems.push(format!(
                            "the line ends on other joint values than way-point {}'s (by up to {}): another solution of the same pose",
                            i + 1,
                            human::number(off)
                        ));
                    }
                }
                self.planner.report_at(&wp.goal, &target, q_end)
            }
            None => self.planner.solve(&wp.goal, &target, &self.seed),
        };
        if report.status.reached() {
            self.seed.clone_from(&report.q);
        }
        if let Some((prev_reached, q_prev, t_prev)) = segment {
            let reached = prev_reached && report.status.reached();
            if !prev_reached {
                problems.push(format!(
                    "way-point {} {}",
                    i,
                    self.out.waypoints[i - 1].status.predicate()
                ));
            }
            if !report.status.reached() {
                problems.push(format!("way-point {} {}", i + 1, report.status.predicate()));
            }
            let samples = match (reached, path) {
                (true, Some(p)) => Some(p),
                (true, None) if wp.interp != Interp::CartesianLine => Some(joint_segment(
                    &q_prev,
                    &report.q,
                    t_prev,
                    wp.t,
                    self.spec.rate_hz,
                    wp.interp,
                )),
                _ => None,
            };
            let computed = samples.is_some();
            if let Some(s) = samples {
                problems.extend(limit_problems(model, &s));
                problems.extend(jump_problems(&s));
                // Each segment's first sample is the previous one's last: keep it once.
                let skip = usize::from(self.last_included == Some(i - 1));
                append(&mut self.out.samples, s, skip);
                self.last_included = Some(i);
            }
            self.out.segments.push(SegmentReport {
                end: i,
                computed,
                problems,
            });
        }
        self.out.waypoints.push(report);
    }
}

impl Line {
    /// The line from the tool pose at `q0` (time `t0`) to `target` (time `t1`, s), nothing solved.
    fn new(model: &Model, q0: &[f64], target: &Pose, t0: f64, t1: f64, rate_hz: f64) -> Line {
        let times = segment_times(t0, t1, rate_hz);
        let local: Vec<f64> = times.iter().map(|t| t - t0).collect();
        let (poses, _) = ctraj_poses(&fk::end_effector(model, q0), target, &local);
        Line {
            q: Vec::with_capacity(times.len()),
            times,
            poses,
            failed: None,
        }
    }

    /// The solved line with q̇ and q̈ by central differences, or why it cannot be followed.
    fn into_path(self) -> Result<JointTrajectory, String> {
        if let Some(e) = self.failed {
            return Err(e);
        }
        let mut out = JointTrajectory::with_capacity(&self.times);
        out.qd = central_difference(&self.times, &self.q);
        out.qdd = central_difference(&self.times, &out.qd);
        out.q = self.q;
        Ok(out)
    }
}

/// The tool pose a goal asks for (FK for joint values).
pub(crate) fn goal_pose(model: &Model, goal: &Goal) -> Pose {
    match goal {
        Goal::Joints { q } => fk::end_effector(model, q),
        Goal::Pose { xyz, rpy } => pose_from_xyz_rpy(*xyz, *rpy),
        Goal::Matrix { t } => pose_from_rows(t),
    }
}

/// The sample times of a segment from `t0` to `t1` (s) at `rate_hz`: `t0`, the grid points of
/// `t0 + k / rate` inside, and `t1`.
fn segment_times(t0: f64, t1: f64, rate_hz: f64) -> Vec<f64> {
    let mut t = vec![t0];
    let steps = ((t1 - t0) * rate_hz).ceil() as usize;
    t.extend(
        (1..steps)
            .map(|k| t0 + k as f64 / rate_hz)
            .filter(|&tk| tk < t1),
    );
    t.push(t1);
    t
}

/// A rest-to-rest joint segment from `q0` at `t0` to `q1` at `t1` (s): the Toolbox's `jtraj`, or
/// its LSPB for a trapezoidal segment, on the segment's own clock.
fn joint_segment(
    q0: &[f64],
    q1: &[f64],
    t0: f64,
    t1: f64,
    rate_hz: f64,
    interp: Interp,
) -> JointTrajectory {
    let times = segment_times(t0, t1, rate_hz);
    let local: Vec<f64> = times.iter().map(|t| t - t0).collect();
    let mut out = match interp {
        Interp::JointTrapezoidal => lspb(q0, q1, &local),
        _ => jtraj(q0, q1, &local),
    };
    out.t = times;
    out
}

struct Planner<'m> {
    model: &'m Model,
    ik: LevenbergMarquardt<'m>,
    data: Data,
}

impl Planner<'_> {
    /// The way-point's joint values: given, or IK for its pose seeded with `seed`.
    fn solve(&mut self, goal: &Goal, target: &Pose, seed: &[f64]) -> WaypointReport {
        if let Goal::Joints { q } = goal {
            return self.report_at(goal, target, q);
        }
        let r = self
            .ik
            .solve(&IkTarget::pose(*target), seed, &IkOptions::default());
        let status = match r.status {
            IkStatus::Converged => WaypointStatus::Converged,
            IkStatus::NearSingular => WaypointStatus::NearSingular,
            IkStatus::Unreachable => WaypointStatus::Unreachable,
            IkStatus::Budget => WaypointStatus::NoSolution,
        };
        WaypointReport {
            status,
            q: r.q,
            err_pos_m: r.pos_err_m,
            err_rot_rad: r.rot_err_rad,
        }
    }

    /// The report for joint values `q` already chosen for a way-point: within limits, its error
    /// against the target, and whether the Jacobian there is near-singular.
    fn report_at(&mut self, goal: &Goal, target: &Pose, q: &[f64]) -> WaypointReport {
        let (err_pos_m, err_rot_rad) =
            crate::ik::pose_error(&IkTarget::pose(*target), &fk::end_effector(self.model, q));
        let within = q
            .iter()
            .zip(self.model.links())
            .all(|(v, l)| (l.qlim[0]..=l.qlim[1]).contains(v));
        let status = if !within {
            WaypointStatus::OutsideLimits
        } else {
            jacobian::jacob0(self.model, &mut self.data, q);
            let c = jacobian::conditioning(&self.data.jacob0);
            let singular =
                self.model.dof() >= 6 && c.inverse_condition < NEAR_SINGULAR_INVERSE_CONDITION;
            // Joint values are reached by definition; a pose within the IK tolerances (NaN-aware).
            let tol = IkOptions::default();
            let within = err_pos_m <= tol.tol_pos_m && err_rot_rad <= tol.tol_rot_rad;
            if !matches!(goal, Goal::Joints { .. }) && !within {
                WaypointStatus::NoSolution
            } else if singular {
                WaypointStatus::NearSingular
            } else {
                WaypointStatus::Converged
            }
        };
        WaypointReport {
            status,
            q: q.to_vec(),
            err_pos_m,
            err_rot_rad,
        }
    }

    /// Solves the next sample of `line` by IK seeded from the sample before (from `q0` for the
    /// first), without restarts first so it cannot leave the branch unless it must.
    fn line_sample(&mut self, line: &mut Line, q0: &[f64]) {
        let k = line.q.len();
        let seed = line.q.last().map_or(q0, Vec::as_slice).to_vec();
        let goal = IkTarget::pose(line.poses[k]);
        let seeded = IkOptions {
            max_restarts: 0,
            ..IkOptions::default()
        };
        let mut r = self.ik.solve(&goal, &seed, &seeded);
        if !r.status.reached() {
            r = self.ik.solve(&goal, &seed, &IkOptions::default());
        }
        if r.status.reached() {
            line.q.push(self.nearest_turn(r.q, &seed));
        } else {
            line.failed = Some(format!(
                "the straight line cannot be followed at t = {:.3} s: the pose there is {} (position error {})",
                line.times[k],
                if r.status == IkStatus::Unreachable { "out of reach" } else { "not solved" },
                human::quantity(r.pos_err_m, "m")
            ));
        }
    }

    /// `q` with each revolute joint moved by whole turns (2π) towards `reference` where that stays
    /// within its limits: the same configuration, without a jump of a turn between samples.
    fn nearest_turn(&self, mut q: Vec<f64>, reference: &[f64]) -> Vec<f64> {
        for ((v, &r), l) in q.iter_mut().zip(reference).zip(self.model.links()) {
            if l.revolute {
                let shifted = *v + TAU * ((r - *v) / TAU).round();
                if (l.qlim[0]..=l.qlim[1]).contains(&shifted) {
                    *v = shifted;
                }
            }
        }
        q
    }
}

/// Appends `s` to `out`, leaving out its first `skip` samples.
fn append(out: &mut JointTrajectory, s: JointTrajectory, skip: usize) {
    out.t.extend(s.t.into_iter().skip(skip));
    out.q.extend(s.q.into_iter().skip(skip));
    out.qd.extend(s.qd.into_iter().skip(skip));
    out.qdd.extend(s.qdd.into_iter().skip(skip));
}

/// Where a segment's samples leave the joint limits, one problem per joint.
fn limit_problems(model: &Model, s: &JointTrajectory) -> Vec<String> {
    model
        .links()
        .iter()
        .enumerate()
        .filter_map(|(j, l)| {
            let k =
                s.q.iter()
                    .position(|q| !(l.qlim[0]..=l.qlim[1]).contains(&q[j]))?;
            Some(format!(
                "joint {} leaves its limits at t = {:.3} s",
                j + 1,
                s.t[k]
            ))
        })
        .collect()
}

/// Joint steps between consecutive samples far above the segment's usual step (a change of
/// solution branch), one problem per joint.
fn jump_problems(s: &JointTrajectory) -> Vec<String> {
    let n = s.q.first().map_or(0, Vec::len);
    (0..n)
        .filter_map(|j| {
            let steps: Vec<f64> = s.q.windows(2).map(|w| (w[1][j] - w[0][j]).abs()).collect();
            let mut sorted = steps.clone();
            sorted.sort_by(f64::total_cmp);
            let median = *sorted.get(sorted.len() / 2)?;
            let bound = (JUMP_FACTOR * median).max(JUMP_MIN);
            let k = steps.iter().position(|&d| d > bound)?;
            Some(format!(
                "joint {} jumps by {} between t = {:.3} s and {:.3} s (a change of solution branch)",
                j + 1,
                human::number(steps[k]),
                s.t[k],
                s.t[k + 1]
            ))
        })
        .collect()
}

/// The planning benchmark's line and its start: [`benchmark_line`] from the first of the first
/// 16 configurations of `pool` from which it plans in full (else from the first).
pub fn benchmark_start(
    model: &Model,
    pool: &[Vec<f64>],
    samples: usize,
) -> (TrajectorySpec, Vec<f64>) {
    let q = pool
        .iter()
        .take(16)
        .find(|q| {
            plan(model, &benchmark_line(model, q, samples), q)
                .segments
                .iter()
                .all(|s| s.computed)
        })
        .unwrap_or(&pool[0]);
    (benchmark_line(model, q, samples), q.clone())
}

/// The planning benchmark's case (`linklab bench` and the wasm bench time the same work): a
/// one-second Cartesian line of `samples` samples from joint values `q_start`, to a pose 5 cm
/// along each axis and 0.1 rad about each away.
pub fn benchmark_line(model: &Model, q_start: &[f64], samples: usize) -> TrajectorySpec {
    let t = fk::end_effector(model, q_start);
    let p = t.translation.vector;
    let (roll, pitch, yaw) = t.rotation.euler_angles();
    TrajectorySpec {
        rate_hz: samples.saturating_sub(1).max(1) as f64,
        waypoints: vec![
            Waypoint {
                t: 0.0,
                goal: Goal::Joints {
                    q: q_start.to_vec(),
                },
                interp: Interp::JointQuintic,
            },
            Waypoint {
                t: 1.0,
                goal: Goal::Pose {
                    xyz: [p.x + 0.05, p.y - 0.05, p.z + 0.05],
                    rpy: [roll + 0.1, pitch - 0.1, yaw + 0.1],
                },
                interp: Interp::CartesianLine,
            },
        ],
    }
}

/// The samples as CSV: a header `t_s,q1…qn,qd1…qdn,qdd1…qddn,tau1…taun`, then one row per
/// sample, every number in its shortest form that reads back as the same value.
pub fn samples_csv(p: &PlannedTrajectory) -> String {
    let n = p.samples.q.first().map_or(0, Vec::len);
    let mut header = vec!["t_s".to_string()];
    for prefix in ["q", "qd", "qdd", "tau"] {
        header.extend((1..=n).map(|j| format!("{prefix}{j}")));
    }
    let mut out = header.join(",");
    out.push('\n');
    let s = &p.samples;
    for k in 0..s.t.len() {
        let row: Vec<String> = std::iter::once(s.t[k])
            .chain(
                s.q[k]
                    .iter()
                    .chain(&s.qd[k])
                    .chain(&s.qdd[k])
                    .chain(&p.tau[k])
                    .copied(),
            )
            .map(|v| format!("{v}"))
            .collect();
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sampled(q: Vec<Vec<f64>>) -> JointTrajectory {
        let t = (0..q.len()).map(|k| k as f64 * 0.01).collect();
        JointTrajectory {
            t,
            qd: q.clone(),
            qdd: q.clone(),
            q,
        }
    }

    #[test]
    fn a_plan_packs_and_unpacks_to_itself() {
        let robot = crate::presets::robot("puma560").unwrap();
        let model = Model::new(robot).unwrap();
        let q0 = model.robot().q_home();
        let spec = TrajectorySpec {
            rate_hz: 20.0,
            waypoints: vec![
                Waypoint {
                    t: 0.0,
                    goal: Goal::Joints { q: q0.clone() },
                    interp: Interp::JointQuintic,
                },
                Waypoint {
                    t: 1.0,
                    goal: Goal::Pose {
                        xyz: [5.0, 0.0, 0.0],
                        rpy: [0.0; 3],
                    },
                    interp: Interp::JointQuintic,
                },
                Waypoint {
                    t: 2.0,
                    goal: Goal::Joints { q: vec![0.1; 6] },
                    interp: Interp::JointTrapezoidal,
                },
            ],
        };
        let p = plan(&model, &spec, &q0);
        assert!(p.segments.iter().any(|g| !g.problems.is_empty()));
        let (packed, problems) = p.pack();
        assert_eq!(
            PlannedTrajectory::unpack(&packed, problems.clone()),
            Some(p)
        );
        assert_eq!(
            PlannedTrajectory::unpack(&packed[..packed.len() - 1], problems.clone()),
            None
        );
        assert_eq!(PlannedTrajectory::unpack(&packed, Vec::new()), None);
    }

    #[test]
    fn a_jump_between_samples_is_reported_and_a_smooth_ramp_is_not() {
        let smooth = sampled(
            (0..50)
                .map(|k| vec![0.01 * k as f64, -0.02 * k as f64])
                .collect(),
        );
        assert!(jump_problems(&smooth).is_empty());
        let mut q: Vec<Vec<f64>> = (0..50).map(|k| vec![0.01 * k as f64, 0.0]).collect();
        for row in &mut q[30..] {
            row[0] += std::f64::consts::PI; // a wrist flip
        }
        let problems = jump_problems(&sampled(q));
        assert_eq!(problems.len(), 1, "{problems:?}");
        assert!(
            problems[0].starts_with("joint 1 jumps by 3.15"),
            "{}",
            problems[0]
        );
        assert!(problems[0].contains("t = 0.290 s"), "{}", problems[0]);
    }

    #[test]
    fn planning_in_slices_gives_the_same_plan_as_in_one_go() {
        let model = Model::new(crate::presets::robot("puma560").unwrap()).unwrap();
        let q0 = [0.1, 0.6, -0.4, 0.3, 0.7, -0.2];
        let mut spec = benchmark_line(&model, &q0, 301);
        spec.waypoints.push(Waypoint {
            t: 2.0,
            goal: Goal::Joints { q: q0.to_vec() },
            interp: Interp::JointTrapezoidal,
        });
        let whole = plan(&model, &spec, &q0);
        let mut job = PlanJob::new(&model, spec.clone(), &q0);
        let mut slices = 0;
        let mut progress = 0.0;
        while !job.step(7) {
            slices += 1;
            assert!(job.progress() >= progress && job.progress() < 1.0);
            progress = job.progress();
        }
        assert!(
            slices >= 40,
            "{slices} slices of 7 samples for a 301-sample line"
        );
        assert_eq!(job.finish(), whole);
    }

    #[test]
    fn segment_times_include_both_ends_and_the_grid_between() {
        assert_eq!(segment_times(1.0, 1.5, 4.0), vec![1.0, 1.25, 1.5]);
        assert_eq!(segment_times(0.0, 0.3, 10.0).len(), 4);
        // A segment shorter than one sample period: just its ends.
        assert_eq!(segment_times(2.0, 2.001, 100.0), vec![2.0, 2.001]);
    }

    #[test]
    fn the_samples_csv_reads_back_to_the_same_numbers() {
        let mut p = PlannedTrajectory {
            samples: sampled(vec![
                vec![0.1, 1.0 / 3.0],
                vec![-2.5e-7, std::f64::consts::PI],
            ]),
            ..Default::default()
        };
        p.tau = vec![vec![9.81, -0.0], vec![1e-300, 12.0]];
        let csv = samples_csv(&p);
        let mut lines = csv.lines();
        assert_eq!(lines.next(), Some("t_s,q1,q2,qd1,qd2,qdd1,qdd2,tau1,tau2"));
        let row: Vec<f64> = lines
            .nth(1)
            .unwrap()
            .split(',')
            .map(|v| v.parse().unwrap())
            .collect();
        assert_eq!(row[2].to_bits(), std::f64::consts::PI.to_bits());
        assert_eq!(row[7], 1e-300);
        assert_eq!(csv.lines().count(), 3);
    }
}
