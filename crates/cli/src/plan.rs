//! `linklab plan`: the design's trajectory planned as the app plans it.

use std::io::Write;

use linklab_kin::api::{Api, PlanReply, PlanRequest};
use linklab_kin::trajectory::plan::samples_csv;

/// Plans the trajectory of the design from its home configuration, and writes the samples
/// (JSON lines, or the samples CSV) then, for JSON, one line per way-point.
pub fn run(api: &mut Api, csv: bool) -> Result<(), String> {
    let planned = api
        .planned(&PlanRequest::default())
        .map_err(|e| e.to_string())?;
    write_stdout(&if csv {
        samples_csv(&planned)
    } else {
        json_lines(&PlanReply::of_plan(&planned))
    })
}

/// Writes `text` to stdout.
pub fn write_stdout(text: &str) -> Result<(), String> {
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    out.write_all(text.as_bytes())
        .and_then(|_| out.flush())
        .map_err(|e| format!("writing stdout: {e}"))
}

/// A JSON line per sample `{t,q,qd,qdd,tau}`, then per way-point `{waypoint,status,message,
/// err_pos,err_rot}` (status a key, message its words; in a program with its `line`).
pub fn json_lines(reply: &PlanReply) -> String {
    let mut text = String::new();
    let samples = reply.samples.iter().map(serde_json::to_string);
    let waypoints = reply.waypoints.iter().map(serde_json::to_string);
    for line in samples.chain(waypoints) {
        text.push_str(&line.expect("a reply always prints"));
        text.push('\n');
    }
    text
}
