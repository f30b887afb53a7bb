//! `linklab program`: a robot program (`linklab_kin::program`) compiled and planned as the app
//! runs it, written in the format of `linklab plan`.

use linklab_kin::api::{Api, PlanReply, ProgramRequest};
use linklab_kin::trajectory::plan::samples_csv;

use crate::failure::Failure;
use crate::plan::{json_lines, write_stdout};

/// Runs the program in the file `path` (the design's own `program` when `None`) from `q0` (rad
/// or m; the design's home when `None`), with the design's objects to grip. A program error (a
/// grip that touches nothing among them) is printed as `line N, column C: …` and writes no
/// samples; a target that is not reached, or a move that cannot be followed, is printed with
/// its line after the samples, and fails.
pub fn run(api: &Api, path: Option<&str>, q0: Option<Vec<f64>>, csv: bool) -> Result<(), Failure> {
    let program = path
        .map(|path| std::fs::read_to_string(path).map_err(|e| format!("cannot read {path}: {e}")))
        .transpose()?;
    let run =
        api.program_run(&ProgramRequest { program, q0 })
            .map_err(|e| match &e.issues[..] {
                [issue] if issue.path == "program" => Failure::Bare(issue.message.clone()),
                _ => Failure::Message(e.to_string()),
            })?;
    let reply = PlanReply::of_program(&run);
    write_stdout(&if csv {
        samples_csv(&run.plan)
    } else {
        json_lines(&reply)
    })?;
    for problem in &reply.problems {
        eprintln!("{problem}");
    }
    let p = &run.plan;
    let failed =
        p.waypoints.iter().any(|w| !w.status.reached()) || p.segments.iter().any(|s| !s.computed);
    if failed {
        return Err("the program cannot run to its end (see the lines above)".into());
    }
    Ok(())
}
