//! The operations on one design: [`Api`] checks each request against the design and answers it
//! with the core's algorithms.

use nalgebra::{DMatrix, Vector3};
use serde_json::Value;

use super::op::Op;
use super::reply::*;
use super::request::{self, *};
use crate::data::Data;
use crate::dynamics::{self, rne, RneTerms};
use crate::ik::{all, IkOptions, IkSolver, IkTarget, LevenbergMarquardt};

/// The most random starts an `ik_all` request may ask for.
const MAX_STARTS: usize = 100_000;
use crate::model::Model;
use crate::pose::{matrix_rows, pose_to_rows};
use crate::program::{self, ProgramRun};
use crate::robot::TrajectorySpec;
use crate::sim::SimRequest;
use crate::trajectory::plan::{plan, PlannedTrajectory};
use crate::trajectory::{self, JointTrajectory};
use crate::validate::ValidationError;
use crate::{codec, fk, general, jacobian, sim, toolbox, urdf};

/// One validated design and the buffers its algorithms write, kept between requests.
pub struct Api {
    model: Model,
    data: Data,
    /// Joint-space inertia matrix (n × n).
    m: DMatrix<f64>,
}

fn single(path: &str, message: impl Into<String>) -> ValidationError {
    ValidationError::single(path, message)
}

impl Api {
    pub fn new(model: Model) -> Api {
        let n = model.dof();
        Api {
            data: Data::new(&model),
            model,
            m: DMatrix::zeros(n, n),
        }
    }

    /// The design in `text` (a design file), or every problem found in it.
    pub fn from_json(text: &str) -> Result<Api, ValidationError> {
        Ok(Api::new(Model::new(codec::parse_robot(text)?)?))
    }

    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Answers `request` (a JSON object) for `op`.
    pub fn call(&mut self, op: Op, request: Value) -> Result<Reply, ValidationError> {
        Ok(match op {
            Op::Fk => Reply::Fk(self.fk(&request::parse(request)?)?),
            Op::Jacobian => Reply::Jacobian(self.jacobian(&request::parse(request)?)?),
            Op::Ik => Reply::Ik(self.ik(&request::parse(request)?)?),
            Op::IkAll => Reply::IkAll(self.ik_all(&request::parse(request)?)?),
            Op::Rne => Reply::Tau(self.rne(&request::parse(request)?)?),
            Op::Inertia => Reply::Inertia(self.inertia(&request::parse(request)?)?),
            Op::Gravload => Reply::Tau(self.gravload(&request::parse(request)?)?),
            Op::Coriolis => Reply::Tau(self.coriolis(&request::parse(request)?)?),
            Op::Fdyn => Reply::Qdd(self.fdyn(&request::parse(request)?)?),
            Op::Jtraj => Reply::Trajectory(self.jtraj(&request::parse(request)?)?),
            Op::Ctraj => Reply::Trajectory(self.ctraj(&request::parse(request)?)?),
            Op::Plan => Reply::Plan(self.plan(&request::parse(request)?)?),
            Op::Program => Reply::Plan(self.program(&request::parse(request)?)?),
            Op::Simulate => Reply::Simulate(self.simulate(&request::parse(request)?)?),
            Op::Convert => Reply::Design(self.convert(&request::parse(request)?)?),
            Op::UrdfExport => {
                request::parse::<ExportRequest>(request)?;
                Reply::Export(self.urdf_export())
            }
            Op::ExportRtb => {
                request::parse::<ExportRequest>(request)?;
                Reply::Export(self.export_rtb())
            }
        })
    }

    fn dof(&self) -> usize {
        self.model.dof()
    }

    /// `q0` when given (checked), else `default`.
    fn start(&self, q0: &Option<Vec<f64>>, default: Vec<f64>) -> Result<Vec<f64>, ValidationError> {
        match q0 {
            Some(q0) => {
                joints("q0", q0, self.dof())?;
                Ok(q0.clone())
            }
            None => Ok(default),
        }
    }

    pub fn fk(&mut self, r: &AtQ) -> Result<FkReply, ValidationError> {
        joints("q", &r.q, self.dof())?;
        let t = fk::link_frames(&self.model, &mut self.data, &r.q);
        let frames = (self.data.t_world_frames.iter().enumerate())
            .map(|(k, t)| pose_to_rows(&self.model.t_world_link(k, t)))
            .collect();
        Ok(FkReply {
            t_world_tool: pose_to_rows(&t),
            frames,
        })
    }

    pub fn jacobian(&mut self, r: &AtQ) -> Result<JacobianReply, ValidationError> {
        joints("q", &r.q, self.dof())?;
        let t = jacobian::jacob0(&self.model, &mut self.data, &r.q);
        let j0 = &self.data.jacob0;
        let mut je = j0.clone();
        jacobian::world_to_tool_axes(&t, &mut je);
        Ok(JacobianReply {
            jacob0: matrix_rows(j0),
            jacobe: matrix_rows(&je),
            manipulability: jacobian::manipulability(j0, jacobian::Axes::All),
        })
    }

    pub fn ik(&mut self, r: &IkRequest) -> Result<IkReply, ValidationError> {
        let t_world_tool = pose("T", &r.t_world_tool)?;
        let q0 = self.start(&r.q0, self.model.q_mid())?;
        let target = IkTarget {
            t_world_tool,
            mask: r.mask.unwrap_or([true; 6]),
        };
        let s = LevenbergMarquardt::new(&self.model).solve(&target, &q0, &IkOptions::default());
        Ok(IkReply {
            q: s.q,
            status: s.status.as_str(),
            message: s.status.message(),
            iterations: s.iterations,
            err_pos: s.pos_err_m,
            err_rot: s.rot_err_rad,
        })
    }

    pub fn ik_all(&mut self, r: &IkAllRequest) -> Result<IkAllReply, ValidationError> {
        let t_world_tool = pose("T", &r.t_world_tool)?;
        let q0 = self.start(&r.q0, self.model.q_mid())?;
        let starts = r.starts.unwrap_or(all::DEFAULT_STARTS);
        if starts > MAX_STARTS {
            return Err(single("starts", format!("must be at most {MAX_STARTS}")));
        }
        let solutions = all::all_solutions(&self.model, &t_world_tool, &q0, starts, 1)
            .into_iter()
            .map(|s| SolutionReply {
                q: s.q,
                err_pos: s.err_pos_m,
                err_rot: s.err_rot_rad,
            })
            .collect();
        Ok(IkAllReply { solutions })
    }

    pub fn rne(&mut self, r: &RneRequest) -> Result<TauReply, ValidationError> {
        let n = self.dof();
        joints("q", &r.q, n)?;
        joints("qd", &r.qd, n)?;
        joints("qdd", &r.qdd, n)?;
        let mut terms = RneTerms::full(&self.model);
        if let Some(g) = r.gravity {
            joints("gravity", &g, 3)
                .map_err(|_| single("gravity", "must be 3 finite numbers (m/s²)"))?;
            terms.gravity = Vector3::from(g);
        }
        let mut tau = vec![0.0; n];
        rne(
            &self.model,
            &mut self.data,
            &r.q,
            &r.qd,
            &r.qdd,
            terms,
            &mut tau,
        );
        Ok(TauReply { tau })
    }

    pub fn inertia(&mut self, r: &AtQ) -> Result<InertiaReply, ValidationError> {
        joints("q", &r.q, self.dof())?;
        dynamics::inertia_matrix(&self.model, &mut self.data, &r.q, &mut self.m);
        Ok(InertiaReply {
            m: matrix_rows(&self.m),
        })
    }

    pub fn gravload(&mut self, r: &AtQ) -> Result<TauReply, ValidationError> {
        joints("q", &r.q, self.dof())?;
        let mut tau = vec![0.0; self.dof()];
        dynamics::gravload(&self.model, &mut self.data, &r.q, &mut tau);
        Ok(TauReply { tau })
    }

    pub fn coriolis(&mut self, r: &CoriolisRequest) -> Result<TauReply, ValidationError> {
        joints("q", &r.q, self.dof())?;
        joints("qd", &r.qd, self.dof())?;
        let mut tau = vec![0.0; self.dof()];
        dynamics::coriolis(&self.model, &mut self.data, &r.q, &r.qd, &mut tau);
        Ok(TauReply { tau })
    }

    pub fn fdyn(&mut self, r: &FdynRequest) -> Result<QddReply, ValidationError> {
        let n = self.dof();
        joints("q", &r.q, n)?;
        joints("qd", &r.qd, n)?;
        joints("tau", &r.tau, n)?;
        let mut qdd = vec![0.0; n];
        dynamics::forward_dynamics(&self.model, &mut self.data, &r.q, &r.qd, &r.tau, &mut qdd)
            .map_err(|e| single("", e.to_string()))?;
        Ok(QddReply { qdd })
    }

    pub fn jtraj(&mut self, r: &JtrajRequest) -> Result<TrajectoryReply, ValidationError> {
        joints("q0", &r.q0, self.dof())?;
        joints("qf", &r.qf, self.dof())?;
        times("t", &r.t)?;
        Ok(trajectory_reply(trajectory::jtraj(&r.q0, &r.qf, &r.t)))
    }

    pub fn ctraj(&mut self, r: &CtrajRequest) -> Result<TrajectoryReply, ValidationError> {
        let (t0, tf) = (pose("T0", &r.t0)?, pose("Tf", &r.tf)?);
        times("t", &r.t)?;
        let q_seed = self.start(&r.q0, self.model.q_mid())?;
        let opts = IkOptions::default();
        let mut solver = LevenbergMarquardt::new(&self.model);
        let path = trajectory::cartesian_path(&t0, &tf, &r.t, &q_seed, |pose, seed| {
            let s = solver.solve(&IkTarget::pose(*pose), seed, &opts);
            if s.status.reached() {
                Ok(s.q)
            } else {
                Err(format!(
                    "IK ended {} (position error {})",
                    s.status,
                    crate::human::quantity(s.pos_err_m, "m")
                ))
            }
        })
        .map_err(|e| single("Tf", e.to_string()))?;
        Ok(trajectory_reply(path))
    }

    /// What a plan starts from: the design's trajectory and `q0` (the design's home when not
    /// given).
    pub fn plan_inputs(
        &self,
        r: &PlanRequest,
    ) -> Result<(&TrajectorySpec, Vec<f64>), ValidationError> {
        let spec = (self.model.robot().trajectory.as_ref())
            .ok_or_else(|| single("", "the design has no \"trajectory\" to plan"))?;
        Ok((spec, self.start(&r.q0, self.model.robot().q_home())?))
    }

    /// The design's trajectory planned from `q0`, as [`Api::plan`] reports it.
    pub fn planned(&self, r: &PlanRequest) -> Result<PlannedTrajectory, ValidationError> {
        let (spec, q0) = self.plan_inputs(r)?;
        Ok(plan(&self.model, spec, &q0))
    }

    pub fn plan(&mut self, r: &PlanRequest) -> Result<PlanReply, ValidationError> {
        Ok(PlanReply::of_plan(&self.planned(r)?))
    }

    /// What a program run starts from: the program's text (the design's own when not given)
    /// and `q0` (the design's home when not given).
    pub fn program_inputs(
        &self,
        r: &ProgramRequest,
    ) -> Result<(String, Vec<f64>), ValidationError> {
        let text = match (&r.program, &self.model.robot().program) {
            (Some(text), _) | (None, Some(text)) => text.clone(),
            (None, None) => {
                return Err(single(
                    "program",
                    "missing, and the design has no \"program\"",
                ))
            }
        };
        Ok((text, self.start(&r.q0, self.model.robot().q_home())?))
    }

    /// The robot program run, as [`Api::program`] reports it.
    pub fn program_run(&self, r: &ProgramRequest) -> Result<ProgramRun, ValidationError> {
        let (text, q0) = self.program_inputs(r)?;
        program::run(&self.model, &text, &q0).map_err(|e| single("program", e.to_string()))
    }

    pub fn program(&mut self, r: &ProgramRequest) -> Result<PlanReply, ValidationError> {
        Ok(PlanReply::of_program(&self.program_run(r)?))
    }

    pub fn simulate(&mut self, r: &SimRequest) -> Result<SimulateReply, ValidationError> {
        let (model, spec, reference) = r.resolve(self.model.robot())?;
        let run = sim::simulate(&model, &spec, reference)?;
        let samples = (run.samples.into_iter())
            .map(|s| SimulatedSample {
                t: s.t,
                q: s.q,
                qd: s.qd,
                tau: s.tau,
                saturated: s.saturated,
            })
            .collect();
        let stopped = run.stop.map(Stopped::from);
        Ok(SimulateReply { samples, stopped })
    }

    pub fn convert(&mut self, r: &ConvertRequest) -> Result<DesignReply, ValidationError> {
        let robot = self.model.robot();
        let converted = match r.to {
            ConvertTo::Dh => general::to_dh(robot).map_err(|e| single("to", e))?,
            ConvertTo::General => general::from_dh(robot),
        };
        Ok(DesignReply {
            design: codec::robot_to_value(&converted),
        })
    }
}

impl Api {
    /// The design as a URDF (world → base → link1 … linkN → tool).
    pub fn urdf_export(&self) -> ExportReply {
        exported(urdf::export(&self.model))
    }

    /// The design as a Robotics Toolbox for Python script (a `DHRobot` named `robot`).
    pub fn export_rtb(&self) -> ExportReply {
        exported(toolbox::script(&self.model))
    }
}

/// `urdf_import`: the serial chain of a URDF as a design, which must itself be valid.
pub fn urdf_import(r: &UrdfImportRequest) -> Result<UrdfImportReply, ValidationError> {
    let imported = urdf::import(&r.urdf, r.tip.as_deref()).map_err(|e| single("urdf", e))?;
    Model::new(imported.robot.clone()).map_err(|e| {
        single(
            "urdf",
            format!(
                "the chain makes no valid design: {}",
                e.to_string().replace('\n', "; ")
            ),
        )
    })?;
    Ok(UrdfImportReply {
        design: codec::robot_to_value(&imported.robot),
        chain: imported.chain,
        warnings: imported.warnings,
    })
}

fn exported(e: crate::exported::Exported) -> ExportReply {
    ExportReply {
        text: e.text,
        omitted: e.omitted,
    }
}

fn trajectory_reply(t: JointTrajectory) -> TrajectoryReply {
    TrajectoryReply {
        t: t.t,
        q: t.q,
        qd: t.qd,
        qdd: t.qdd,
    }
}

/// Each segment's problems, as "way-point 1 → 2: …".
fn segment_problems(p: &PlannedTrajectory) -> Vec<String> {
    (p.segments.iter())
        .flat_map(|g| {
            let place = format!("way-point {} → {}", g.end, g.end + 1);
            g.problems.iter().map(move |m| format!("{place}: {m}"))
        })
        .collect()
}

impl PlanReply {
    /// A planned trajectory's samples, way-points and segment problems.
    pub fn of_plan(p: &PlannedTrajectory) -> PlanReply {
        PlanReply::new(p, None, segment_problems(p))
    }

    /// A program run's plan, each way-point with its program line, and the problems by line.
    pub fn of_program(run: &ProgramRun) -> PlanReply {
        let problems = run.compiled.problems(&run.plan);
        PlanReply::new(&run.plan, Some(&run.compiled.lines), problems)
    }

    fn new(p: &PlannedTrajectory, lines: Option<&[Option<usize>]>, problems: Vec<String>) -> Self {
        let s = &p.samples;
        let samples = (0..s.t.len())
            .map(|k| PlanSample {
                t: s.t[k],
                q: s.q[k].clone(),
                qd: s.qd[k].clone(),
                qdd: s.qdd[k].clone(),
                tau: p.tau[k].clone(),
            })
            .collect();
        let waypoints = (p.waypoints.iter().enumerate())
            .map(|(i, w)| WaypointReply {
                waypoint: i + 1,
                status: w.status.key(),
                message: w.status.words(),
                err_pos: w.err_pos_m,
                err_rot: w.err_rot_rad,
                line: lines.map(|l| l.get(i).copied().flatten()),
            })
            .collect();
        PlanReply {
            samples,
            waypoints,
            problems,
        }
    }
}
