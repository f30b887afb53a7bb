//! `linklab plan`: the design's trajectory planned as the app plans it.

use std::io::Write;

use linklab_kin::trajectory::plan::{plan, samples_csv, PlannedTrajectory};
use linklab_kin::Model;
use serde_json::json;

/// Plans the trajectory of `model`'s design, from its home configuration, and writes the samples
/// (JSON lines, or the samples CSV) then, for JSON, one line per way-point.
pub fn run(model: &Model, csv: bool) -> Result<(), String> {
    let spec = model
        .robot()
        .trajectory
        .as_ref()
        .ok_or("the design has no \"trajectory\" to plan")?;
    let p = plan(model, spec, &model.robot().q_home());
    let text = if csv {
        samples_csv(&p)
    } else {
        json_lines(&p, None)
    };
    write_stdout(&text)
}

/// Writes `text` to stdout.
pub fn write_stdout(text: &str) -> Result<(), String> {
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    out.write_all(text.as_bytes())
        .and_then(|_| out.flush())
        .map_err(|e| format!("writing stdout: {e}"))
}

/// A JSON line per sample `{t,q,qd,qdd,tau}`, then per way-point `{waypoint,status,message,
/// err_pos,err_rot}` (status a key, message its words), with `line` (the program line of each
/// way-point) when `lines` are given.
pub fn json_lines(p: &PlannedTrajectory, lines: Option<&[Option<usize>]>) -> String {
    let s = &p.samples;
    let mut text = String::new();
    for k in 0..s.t.len() {
        let line =
            json!({ "t": s.t[k], "q": s.q[k], "qd": s.qd[k], "qdd": s.qdd[k], "tau": p.tau[k] });
        text.push_str(&line.to_string());
        text.push('\n');
    }
    for (i, w) in p.waypoints.iter().enumerate() {
        let mut line = json!({ "waypoint": i + 1, "status": w.status.key(), "message": w.status.words(), "err_pos": w.err_pos_m, "err_rot": w.err_rot_rad });
        if let Some(lines) = lines {
            line["line"] = json!(lines.get(i).copied().flatten());
        }
        text.push_str(&line.to_string());
        text.push('\n');
    }
    text
}
