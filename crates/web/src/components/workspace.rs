//! The workspace view ("Workspace"): the reachable workspace sampled in the compute worker
//! ("Workspace samples", default 20,000; progress and "Cancel") and drawn in the viewport as a
//! point cloud coloured by translational manipulability, with its legend, whole or as the
//! "Section view" through the base; "Clear workspace" removes it. The worker builds the cloud's
//! vertices and legend too (`linklab-worker`'s `cloud`), so the page only uploads them.

use leptos::prelude::*;
use leptos::task::spawn_local;
use linklab_kin::api::job::{Job, JobReply};
use linklab_kin::api::WorkspaceRequest;
use linklab_kin::{codec, workspace, ValidationError};
use std::sync::Arc;

use crate::actions::WorkspaceAction;
use crate::browser;
use crate::ctx::{Cloud, Ctx};
use crate::worker::{self, JobError};

#[component]
pub fn Workspace() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    // The typed settings (samples, section view), the worker's last result and the progress.
    let ws = StoredValue::new((workspace::DEFAULT_SAMPLES.to_string(), false));
    let ws_result = StoredValue::new(None::<Arc<JobReply>>);
    let ws_progress = RwSignal::new(None::<f64>);
    // The whole cloud or its section, copied out of the worker's reply for the viewport.
    let show_cloud = move || {
        let Some(r) = ws_result.get_value() else {
            return;
        };
        let JobReply::Workspace(legend, samples, total, whole, section) = &*r else {
            return;
        };
        let vertices = if ws.with_value(|w| w.1) {
            section
        } else {
            whole
        };
        ctx.cloud.set(Some(Arc::new(Cloud {
            vertices: vertices.clone(),
            samples: *samples,
            total_vertices: *total,
            legend: legend.clone(),
        })));
    };
    let sample_workspace = move || {
        let samples = ws.with_value(|w| w.0.trim().parse::<usize>());
        let samples = match samples {
            Ok(n) if (1..=workspace::MAX_SAMPLES).contains(&n) => n,
            _ => {
                return ctx.error.set(Some(ValidationError::single(
                    "workspace.samples",
                    format!(
                        "enter a whole number of samples from 1 to {}",
                        workspace::MAX_SAMPLES
                    ),
                )))
            }
        };
        ctx.error.set(None);
        let design = ctx
            .store
            .with_untracked(|s| codec::robot_to_json(s.robot()));
        let request = WorkspaceRequest {
            samples,
            seed: 1,
            max_vertices: ctx.cloud_limit.get_untracked(),
        };
        let job = Job::Workspace { design, request };
        spawn_local(async move {
            match worker::run_showing(&job, ws_progress).await {
                Ok(r @ JobReply::Workspace(..)) => {
                    ws_result.set_value(Some(Arc::new(r)));
                    // The reply's arrays were copied in this task: the cloud in the next one.
                    browser::next_task().await;
                    show_cloud();
                }
                Ok(JobReply::Issues(issues)) => ctx.fail(format!(
                    "The workspace could not be sampled: {}",
                    ValidationError { issues }
                )),
                Ok(_) => {
                    ctx.fail("The workspace could not be sampled: the worker's reply does not fit.")
                }
                Err(JobError::Cancelled) => ctx.notice.set(Some(
                    "The workspace sampling was cancelled; the last cloud is unchanged.".into(),
                )),
                Err(e) => ctx.fail(format!("The workspace could not be sampled: {e}")),
            }
        });
    };
    // The controls' events, told apart by their data-action and data-field.
    let on_click = move |ev: web_sys::MouseEvent| {
        let Some((_, action)) = browser::action(&ev, WorkspaceAction::parse) else {
            return;
        };
        match action {
            WorkspaceAction::Sample => sample_workspace(),
            WorkspaceAction::Clear => {
                ws_result.set_value(None);
                ctx.cloud.set(None);
            }
            WorkspaceAction::Cancel => worker::cancel(),
        }
    };
    let on_change = move |ev: web_sys::Event| {
        let Some((el, field)) = browser::target_with(&ev, "data-field") else {
            return;
        };
        let prop = |key: &str| browser::property(&el, key);
        match field.as_str() {
            "ws_samples" => {
                let value = prop("value").as_string().unwrap_or_default();
                ws.update_value(|w| w.0 = value);
            }
            "ws_section" => {
                ws.update_value(|w| w.1 = prop("checked").as_bool().unwrap_or(false));
                show_cloud();
            }
            _ => {}
        }
    };
    view! {
        <h3>"Workspace"</h3>
        <div class="file-actions" on:click=on_click on:change=on_change inner_html=CONTROLS_HTML.replace("{samples}", &workspace::DEFAULT_SAMPLES.to_string())></div>
        <div class="file-actions" on:click=on_click>
            {move || ws_progress.get().map(|f| view! {
                <progress aria-label="Workspace progress" max="1" value=f></progress>
                <button data-action="cancel">"Cancel"</button>
            })}
        </div>
        <p class="legend" data-testid="workspace-legend" data-samples=move || ctx.cloud.with(|c| c.as_ref().map_or(0, |c| c.samples))
            hidden=move || ctx.cloud.with(Option::is_none)
            inner_html=move || ctx.cloud.with(|c| c.as_ref().map(|c| c.legend.clone()).unwrap_or_default())></p>
    }
}

/// The workspace controls: "Workspace samples", "Section view", "Workspace" and "Clear workspace"
/// (events delegated by their data-field and data-action).
const CONTROLS_HTML: &str = r#"<label>Samples <input type="number" min="1" step="1" class="short" aria-label="Workspace samples" data-field="ws_samples" value="{samples}"></label> <label><input type="checkbox" data-field="ws_section"> Section view (the plane y = 0 through the base)</label> <button data-action="workspace">Workspace</button> <button data-action="clear_workspace">Clear workspace</button>"#;
