//! The worker's jobs ([`linklab_kin::api::job`]): each read strictly, run in slices that report
//! their progress, and answered with one [`JobReply`]. Plain Rust, so that it is tested
//! natively; `main.rs` only moves the JSON and the arrays across the worker's boundary.

use linklab_kin::api::job::{ExportFormat, Job, JobReply};
use linklab_kin::api::{self, Api, Op, Stopped};
use linklab_kin::sim::{pack, samples_csv, SimJob};
use linklab_kin::trajectory::plan::PlanJob;
use linklab_kin::{codec, program, share, workspace, Model, ValidationError};

/// Samples (simulated, or Cartesian samples planned) per slice between progress reports.
const CHUNK: usize = 100;

/// Runs `job`; `files` are the bytes of a [`Job::UrdfPackage`]'s files, and `progress(fraction)`
/// hears how far a long job has come.
pub fn run(job: Job, files: Vec<Vec<u8>>, progress: &mut dyn FnMut(f64)) -> JobReply {
    match run_job(job, files, progress) {
        Ok(reply) => reply,
        Err(e) => e.into(),
    }
}

fn run_job(
    job: Job,
    files: Vec<Vec<u8>>,
    progress: &mut dyn FnMut(f64),
) -> Result<JobReply, ValidationError> {
    Ok(match job {
        Job::Call {
            design: text,
            name,
            request,
        } => {
            let op = Op::parse(&name).ok_or_else(|| {
                ValidationError::single("name", format!("unknown operation {name:?}"))
            })?;
            JobReply::Answer(Api::from_json(&text)?.call(op, request)?.to_value())
        }
        Job::Plan {
            design: text,
            request,
        } => {
            let api = Api::from_json(&text)?;
            let (spec, q0) = api.plan_inputs(&request)?;
            let mut job = PlanJob::new(api.model(), spec.clone(), &q0);
            while !job.step(CHUNK) {
                progress(job.progress());
            }
            let (packed, problems) = job.finish().pack();
            JobReply::Planned(problems, packed)
        }
        Job::Program {
            design: text,
            request,
        } => {
            let api = Api::from_json(&text)?;
            let model = api.model();
            let (text, q0) = api.program_inputs(&request)?;
            let failed =
                |e: program::ProgramError| JobReply::ProgramError(e.line, e.column, e.message);
            let compiled = match program::prepare(model, &text, &q0) {
                Ok(c) => c,
                Err(e) => return Ok(failed(e)),
            };
            let mut job = PlanJob::new(model, compiled.spec.clone(), &q0);
            while !job.step(CHUNK) {
                progress(job.progress());
            }
            let run = match program::finish(model, compiled, job.finish()) {
                Ok(r) => r,
                Err(e) => return Ok(failed(e)),
            };
            let (packed, problems) = run.plan.pack();
            JobReply::ProgramRun(
                problems,
                run.compiled.problems(&run.plan),
                packed,
                (run.compiled.lines.iter())
                    .map(|l| l.map_or(0.0, |l| l as f64))
                    .collect(),
                program::pack_carries(&run.carries),
            )
        }
        Job::Simulate {
            design: text,
            request,
        } => {
            let (model, spec, reference) = request.resolve(&codec::parse_robot(&text)?)?;
            let mut job = SimJob::new(&model, &spec, reference)?;
            while !job.step(CHUNK) {
                progress(job.progress());
            }
            let run = job.finish();
            let (csv, packed) = (samples_csv(&run), pack(&run));
            JobReply::Simulated(csv, run.stop.map(Stopped::from), packed)
        }
        Job::Workspace {
            design: text,
            request,
        } => {
            if !(1..=workspace::MAX_SAMPLES).contains(&request.samples) {
                return Err(ValidationError::single(
                    "samples",
                    format!("must be 1 to {}", workspace::MAX_SAMPLES),
                ));
            }
            let api = Api::from_json(&text)?;
            let model: &Model = api.model();
            let mut job = workspace::WorkspaceJob::new(model, request.samples, request.seed);
            while !job.step(10 * CHUNK) {
                progress(job.progress());
            }
            let cloud = crate::cloud::cloud(
                &job.finish(),
                model.t_world_base().translation.y as f32,
                linklab_kin::scene::arm_reach(model) as f32,
                request.max_vertices,
            );
            JobReply::Workspace(
                crate::cloud::legend_html(cloud.w_max),
                cloud.samples,
                // The vertices of the whole cloud before any thinning.
                2 * cloud.samples,
                cloud.whole,
                cloud.section,
            )
        }
        Job::Share { design: text, q } => {
            JobReply::Shared(share::encode(&codec::parse_robot(&text)?, q.as_deref()))
        }
        Job::Export {
            design: text,
            format,
        } => {
            let api = Api::from_json(&text)?;
            JobReply::Exported(match format {
                ExportFormat::Urdf => api.urdf_export(),
                ExportFormat::Python => api.export_rtb(),
            })
        }
        Job::Convert {
            design: text,
            request,
        } => JobReply::Converted(pretty(&Api::from_json(&text)?.convert(&request)?.design)),
        Job::UrdfImport { request } => {
            let imported = api::urdf_import(&request)?;
            JobReply::Imported(pretty(&imported.design), imported.chain, imported.warnings)
        }
        Job::UrdfPackage { names, tip } => {
            if names.len() != files.len() {
                return Err(ValidationError::single(
                    "names",
                    format!("{} names for {} files", names.len(), files.len()),
                ));
            }
            let package =
                linklab_package::read(names.into_iter().zip(files).collect(), tip.as_deref())
                    .map_err(|e| ValidationError::single("files", e))?;
            let meshes = &package.meshes;
            JobReply::Package(
                codec::robot_to_json(&package.imported.robot),
                package.imported.chain,
                package.imported.warnings,
                package.urdf,
                package.missing,
                meshes.iter().map(|(n, _)| n.clone()).collect(),
                (meshes.iter())
                    .flat_map(|(_, m)| m.lo.into_iter().chain(m.hi))
                    .collect(),
                meshes
                    .iter()
                    .map(|(_, m)| m.vertices.len() as f64)
                    .collect(),
                (meshes.iter())
                    .flat_map(|(_, m)| m.vertices.iter().copied())
                    .collect(),
            )
        }
    })
}

/// A design file's JSON tree as "Export JSON" writes it.
fn pretty(design: &serde_json::Value) -> String {
    serde_json::to_string_pretty(design).expect("a JSON tree always prints")
}

#[cfg(test)]
mod tests {
    use super::*;
    use linklab_kin::api::PlanRequest;
    use linklab_kin::presets;
    use linklab_kin::trajectory::plan::{benchmark_line, PlannedTrajectory};

    /// A UR5 configuration away from its singularities (rad).
    const START: [f64; 6] = [0.2, -1.0, 1.2, -0.5, 0.8, 0.3];

    fn puma() -> String {
        codec::robot_to_json(&presets::robot("puma560").unwrap())
    }

    #[test]
    fn a_call_answers_as_the_api_and_bad_arguments_are_issues_not_defaults() {
        let mut reports = 0;
        let mut progress = |_: f64| reports += 1;
        let job = Job::parse(&format!(
            r#"{{"call":{{"design":{},"name":"fk","request":{{"q":[0,0,0,0,0,0]}}}}}}"#,
            serde_json::Value::from(puma())
        ))
        .unwrap();
        let JobReply::Answer(reply) = run(job, vec![], &mut progress) else {
            panic!("not an answer")
        };
        assert_eq!(reply["T"][3], serde_json::json!([0.0, 0.0, 0.0, 1.0]));
        // A start of the wrong length was replaced by the home before: now it is refused.
        let mut robot = presets::robot("ur5").unwrap();
        robot.trajectory = Some(benchmark_line(
            &Model::new(robot.clone()).unwrap(),
            &START,
            11,
        ));
        let job = Job::Plan {
            design: codec::robot_to_json(&robot),
            request: PlanRequest {
                q0: Some(vec![0.0; 5]),
            },
        };
        let reply = run(job, vec![], &mut progress);
        assert!(
            matches!(&reply, JobReply::Issues(issues) if issues[0].path == "q0"),
            "{reply:?}"
        );
        let job = Job::Call {
            design: puma(),
            name: "fkk".into(),
            request: serde_json::json!({}),
        };
        assert!(
            matches!(run(job, vec![], &mut progress), JobReply::Issues(issues) if issues[0].path == "name")
        );
    }

    #[test]
    fn a_plan_reports_progress_and_unpacks_to_the_design_s_plan() {
        let mut robot = presets::robot("ur5").unwrap();
        let model = Model::new(robot.clone()).unwrap();
        // The benchmark's Cartesian line: planned in slices, so that its progress is heard.
        let q_start = START.to_vec();
        let spec = benchmark_line(&model, &q_start, 401);
        robot.trajectory = Some(spec);
        let mut fractions = Vec::new();
        let request = PlanRequest { q0: Some(q_start) };
        let job = Job::Plan {
            design: codec::robot_to_json(&robot),
            request,
        };
        let JobReply::Planned(problems, packed) = run(job, vec![], &mut |f| fractions.push(f))
        else {
            panic!("not a plan")
        };
        let p = PlannedTrajectory::unpack(&packed, problems).unwrap();
        assert_eq!(p.samples.t.len(), 401, "{:?} {:?}", p.segments, p.waypoints);
        assert!(p.segments.iter().all(|s| s.computed));
        assert!(fractions.len() >= 3, "{fractions:?}");
        assert!(
            fractions.windows(2).all(|w| w[0] <= w[1] && w[1] <= 1.0),
            "{fractions:?}"
        );
    }
}
