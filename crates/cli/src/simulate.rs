//! `linklab simulate`: one simulation request (JSON on stdin) → one JSON line per sample.

use std::io::{Read, Write};

use linklab_kin::sim::{simulate, SimRequest};
use linklab_kin::Robot;
use serde_json::json;

/// Runs the request on stdin against `design`; writes `{t,q,qd,tau,saturated}` per sample, then,
/// if the simulation stopped early, `{"stopped":{t,joint,message}}` and an error.
pub fn run(design: &Robot) -> Result<(), String> {
    let mut text = String::new();
    std::io::stdin()
        .read_to_string(&mut text)
        .map_err(|e| format!("reading stdin: {e}"))?;
    let request = SimRequest::parse(if text.trim().is_empty() { "{}" } else { &text })
        .map_err(|e| e.to_string())?;
    let (model, spec, reference) = request.resolve(design).map_err(|e| e.to_string())?;
    let run = simulate(&model, &spec, reference).map_err(|e| e.to_string())?;
    let mut lines = String::new();
    for s in &run.samples {
        // Written by hand to keep the fields in their documented order.
        lines.push_str(&format!(
            "{{\"t\":{},\"q\":{},\"qd\":{},\"tau\":{},\"saturated\":{}}}\n",
            json!(s.t),
            json!(s.q),
            json!(s.qd),
            json!(s.tau),
            json!(s.saturated)
        ));
    }
    if let Some(stop) = &run.stop {
        let line = json!({ "stopped": { "t": stop.t_s, "joint": stop.joint.map(|j| j + 1), "message": stop.message } });
        lines.push_str(&format!("{line}\n"));
    }
    let mut out = std::io::stdout().lock();
    out.write_all(lines.as_bytes())
        .and_then(|_| out.flush())
        .map_err(|e| format!("writing stdout: {e}"))?;
    match &run.stop {
        Some(stop) => Err(stop.to_string()),
        None => Ok(()),
    }
}
