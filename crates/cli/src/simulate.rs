//! `linklab simulate`: one simulation request (JSON on stdin) → one JSON line per sample.

use std::io::Read;

use linklab_kin::api::{self, Api};
use linklab_kin::sim::SimRequest;
use linklab_kin::ValidationError;
use serde_json::json;

use crate::plan::write_stdout;

/// Runs the request on stdin; writes `{t,q,qd,tau,saturated}` per sample, then, if the
/// simulation stopped early, `{"stopped":{t,joint,message}}` and an error.
pub fn run(api: &mut Api) -> Result<(), String> {
    let mut text = String::new();
    std::io::stdin()
        .read_to_string(&mut text)
        .map_err(|e| format!("reading stdin: {e}"))?;
    let text = if text.trim().is_empty() { "{}" } else { &text };
    let request: SimRequest = serde_json::from_str::<serde_json::Value>(text)
        .map_err(|e| ValidationError::single("", format!("not valid JSON: {e}")))
        .and_then(api::parse)
        .map_err(|e| e.to_string())?;
    let reply = api.simulate(&request).map_err(|e| e.to_string())?;
    let mut lines = String::new();
    for s in &reply.samples {
        lines.push_str(&serde_json::to_string(s).expect("a sample always prints"));
        lines.push('\n');
    }
    if let Some(stop) = &reply.stopped {
        lines.push_str(&format!("{}\n", json!({ "stopped": stop })));
    }
    write_stdout(&lines)?;
    match &reply.stopped {
        Some(stop) => Err(stop.sentence()),
        None => Ok(()),
    }
}
