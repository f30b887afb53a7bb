//! The workspace view ("Workspace"): the reachable workspace sampled in the compute worker
//! ("Workspace samples", default 20,000; progress and "Cancel") and drawn in the viewport as a
//! point cloud coloured by translational manipulability, with its legend, whole or as the
//! "Section view" through the base; "Clear workspace" removes it.
//!
//! In the WebGPU build only: the WebGL2 build has no room for it in its size budget yet
//! (README, "Size"), and says so.

use leptos::prelude::*;

#[cfg(feature = "webgpu")]
use {
    crate::browser,
    crate::ctx::Ctx,
    crate::worker,
    crate::workspace_view::{cloud, controls_html, legend_html},
    leptos::task::spawn_local,
    linklab_kin::{codec, workspace, ValidationError},
    std::sync::Arc,
};

#[cfg(feature = "webgpu")]
#[component]
pub fn Workspace() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    // The workspace: its samples (as the worker sent them), the typed settings (samples, section
    // view), and its own progress.
    let ws = StoredValue::new((workspace::DEFAULT_SAMPLES.to_string(), false));
    let ws_packed = StoredValue::new(None::<Arc<Vec<f32>>>);
    let ws_progress = RwSignal::new(None::<f64>);
    // The cloud for the viewport, then (in a task of its own, so that neither grows long) its
    // upload to the GPU.
    let show_cloud = move || {
        spawn_local(async move {
            let Some(packed) = ws_packed.get_value() else {
                return;
            };
            let y0 = ctx
                .store
                .with_untracked(|s| s.model().t_world_base().translation.y as f32);
            let section = ws.with_value(|w| w.1).then_some(y0);
            let drawn = Arc::new(cloud(&packed, section));
            browser::next_task().await;
            ctx.cloud.set(Some(drawn));
        })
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
        let options = serde_json::json!({ "samples": samples, "seed": 1 }).to_string();
        spawn_local(async move {
            match worker::run_showing("workspace", (design, options), ws_progress).await {
                Ok(r) => {
                    let packed = js_sys::Float32Array::from(
                        js_sys::Reflect::get(&r, &"packed".into()).unwrap_or_default(),
                    )
                    .to_vec();
                    ws_packed.set_value(Some(Arc::new(packed)));
                    browser::next_task().await;
                    show_cloud();
                }
                Err(e) if e == worker::CANCELLED => ctx.notice.set(Some(
                    "The workspace sampling was cancelled; the last cloud is unchanged.".into(),
                )),
                Err(e) => ctx.fail(format!("The workspace could not be sampled: {e}")),
            }
        });
    };
    // The controls' events, told apart by their data-action and data-field.
    let on_click = move |ev: web_sys::MouseEvent| {
        let action = browser::target_with(&ev, "data-action").map(|(_, a)| a);
        match action.as_deref() {
            Some("workspace") => sample_workspace(),
            Some("clear_workspace") => {
                ws_packed.set_value(None);
                ctx.cloud.set(None);
            }
            Some("cancel") => worker::cancel(),
            _ => {}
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
        <div class="file-actions" on:click=on_click on:change=on_change inner_html=ws.with_value(|w| controls_html(&w.0, w.1))></div>
        <div class="file-actions" on:click=on_click>
            {move || ws_progress.get().map(|f| view! {
                <progress aria-label="Workspace progress" max="1" value=f></progress>
                <button data-action="cancel">"Cancel"</button>
            })}
        </div>
        <p class="legend" data-testid="workspace-legend" data-samples=move || ctx.cloud.with(|c| c.as_ref().map_or(0, |c| c.samples))
            hidden=move || ctx.cloud.with(Option::is_none)
            inner_html=move || ctx.cloud.with(|c| c.as_ref().map(|c| legend_html(c.w_max)).unwrap_or_default())></p>
    }
}

#[cfg(not(feature = "webgpu"))]
#[component]
pub fn Workspace() -> impl IntoView {
    view! {
        <h3>"Workspace"</h3>
        <p class="notice" data-testid="workspace-unavailable">
            "The workspace view is in the WebGPU build of LinkLab; this browser runs the WebGL2 build, which has no room for it yet."
        </p>
    }
}
