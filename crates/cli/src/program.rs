//! `linklab program`: a robot program (`linklab_kin::program`) compiled and planned as the app
//! runs it, written in the format of `linklab plan`.

use linklab_kin::trajectory::plan::samples_csv;
use linklab_kin::Model;

use crate::failure::Failure;
use crate::plan::{json_lines, write_stdout};

/// Runs the program in the file `path` (the design's own `program` when `None`) on `model` from `q_start` (rad or m; the design's home
/// when `None`), with the design's objects to grip. A program error (a grip that touches nothing
/// among them) is printed as `line N, column C: …` and writes no samples; a
/// target that is not reached, or a move that cannot be followed, is printed with its line after
/// the samples, and fails.
pub fn run(
    model: &Model,
    path: Option<&str>,
    q_start: Option<Vec<f64>>,
    csv: bool,
) -> Result<(), Failure> {
    let text = match path {
        Some(path) => {
            std::fs::read_to_string(path).map_err(|e| format!("cannot read {path}: {e}"))?
        }
        None => model
            .robot()
            .program
            .clone()
            .ok_or("missing PROGRAM (a program file), and the design has no \"program\"")?,
    };
    let q_start = q_start.unwrap_or_else(|| model.robot().q_home());
    if q_start.len() != model.dof() {
        return Err(format!(
            "--q0 has {} values; the design has {} joints",
            q_start.len(),
            model.dof()
        )
        .into());
    }
    let run = linklab_kin::program::run(model, &text, &q_start)
        .map_err(|e| Failure::Bare(e.to_string()))?;
    let (compiled, p) = (&run.compiled, &run.plan);
    write_stdout(&if csv {
        samples_csv(p)
    } else {
        json_lines(p, Some(&compiled.lines))
    })?;
    for problem in compiled.problems(p) {
        eprintln!("{problem}");
    }
    let failed =
        p.waypoints.iter().any(|w| !w.status.reached()) || p.segments.iter().any(|s| !s.computed);
    if failed {
        return Err("the program cannot run to its end (see the lines above)".into());
    }
    Ok(())
}
