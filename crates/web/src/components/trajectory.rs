//! The trajectory panel ("Trajectory"): the way-point table under the design's undo, Compute
//! (in the compute worker: IK for every way-point, seeded along the way, at "Samples per
//! second"; "Cancel" ends it), each way-point's
//! status in words, playback ("Play", "Pause", "Playback time", "Speed", "Loop") that moves the
//! arm, and the four time plots with a cursor at the playback time, scrubbing, hover values and
//! PNG / SVG export. CSV import and export of the way-points, CSV export of the samples.

use std::sync::Arc;

use leptos::prelude::*;
use leptos::task::spawn_local;
use linklab_kin::api::job::{Job, JobReply};
use linklab_kin::api::PlanRequest;
use linklab_kin::robot::{Interp, DEFAULT_RATE_HZ};
use linklab_kin::trajectory::plan::{samples_csv, PlannedTrajectory};
use linklab_kin::trajectory::waypoints_csv;
use linklab_kin::{codec, fk, ValidationError};

use crate::actions::WaypointAction;
use crate::browser;
use crate::components::plan_view::plan_view;
use crate::components::player;
use crate::components::time_plot::{span, Series, MAX_POINTS};
use crate::ctx::{Computed, Ctx};
use crate::markup::trajectory::rows_html;
use crate::playback::Playhead;
use crate::state::WaypointCell;
use crate::worker::{self, JobError};

/// The trajectory's playback controls.
static PLAYBACK: player::BarLabels = player::BarLabels {
    group: "Playback",
    play: "Play",
    pause: "Pause",
    time: "Playback time",
    time_testid: "playback-time",
    speed: "Speed",
    looping: "Loop",
};

#[component]
pub fn Trajectory() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let selected = RwSignal::new(0usize);
    let computed = ctx.plan;
    let head = RwSignal::new(Playhead::new(0.0));
    let loop_token = StoredValue::new(0u32);
    let file_input = NodeRef::<leptos::html::Input>::new();
    let matrix_text = RwSignal::new(String::new());

    let current = move || ctx.current_plan();
    let show_at = move |p: &PlannedTrajectory, t: f64| {
        player::show_joints(ctx, &p.samples.t, &p.samples.q, t)
    };

    // Compute plans in the compute worker, so the page stays responsive; past
    // worker::SHOW_PROGRESS_MS it shows a progress bar and "Cancel".
    let progress = RwSignal::new(None::<f64>);
    // Plans applied so far, plots included (on the table as data-computes, for the specs to
    // wait on), and how many of the plots (in Series::ALL order) draw the latest one yet.
    let computes = RwSignal::new(0u32);
    let plotted = RwSignal::new(0usize);
    let computing = StoredValue::new(false);
    let apply = move |p: PlannedTrajectory, revision: u64| {
        let path: Vec<[f64; 3]> = ctx.store.with_untracked(|s| {
            let step = (p.samples.q.len() / MAX_POINTS).max(1);
            p.samples
                .q
                .iter()
                .step_by(step)
                .map(|q| fk::end_effector(s.model(), q).translation.vector.into())
                .collect()
        });
        let waypoints: Vec<[f64; 3]> = ctx.store.with_untracked(|s| {
            p.waypoints
                .iter()
                .filter(|w| w.status.reached())
                .map(|w| fk::end_effector(s.model(), &w.q).translation.vector.into())
                .collect()
        });
        ctx.overlay.update(|o| {
            o.path = path;
            o.waypoints = waypoints;
        });
        let (t0, _) = span(&p);
        head.set(Playhead {
            t: t0,
            playing: false,
            ..head.get_untracked()
        });
        if !p.samples.t.is_empty() {
            show_at(&p, t0);
        }
        computed.set(Some(Computed {
            plan: Arc::new(p),
            revision,
        }));
    };
    let compute = move |_| {
        if computing.get_value() {
            return;
        }
        computing.set_value(true);
        let (job, revision) = ctx.store.with_untracked(|s| {
            let mut robot = s.robot().clone();
            robot.trajectory = Some(s.trajectory());
            let request = PlanRequest {
                q0: Some(s.robot().q_home()),
            };
            let design = codec::robot_to_json(&robot);
            (Job::Plan { design, request }, s.plan_revision())
        });
        spawn_local(async move {
            let result = worker::run_showing(&job, progress).await;
            computing.set_value(false);
            let plan = match result {
                Ok(JobReply::Planned(problems, packed)) => {
                    PlannedTrajectory::unpack(&packed, problems)
                }
                Ok(JobReply::Issues(issues)) => {
                    return ctx.fail(format!(
                        "The trajectory could not be planned: {}",
                        ValidationError { issues }
                    ))
                }
                Ok(_) => None,
                Err(JobError::Cancelled) => {
                    return ctx.notice.set(Some(
                        "Compute was cancelled; the last plan is unchanged.".into(),
                    ))
                }
                Err(e) => return ctx.fail(format!("Compute failed: {e}")),
            };
            let Some(plan) = plan else {
                return ctx.fail("The plan was damaged on its way from the worker.");
            };
            // The rest in tasks of their own, so that none grows long: the table and the arm,
            // then one plot at a time.
            browser::next_task().await;
            plotted.set(0);
            apply(plan, revision);
            for n in 1..=Series::PLANNED.len() {
                browser::next_task().await;
                plotted.set(n);
            }
            computes.update(|n| *n += 1);
        });
    };

    let play = move |()| {
        let Some(p) = current() else {
            ctx.fail("Compute the trajectory first: it changed since it was last computed, or never was.");
            return;
        };
        player::play(head, loop_token, span(&*p), move |t| show_at(&p, t));
    };
    let scrub_to = move |t: f64| {
        if let Some(p) = current() {
            show_at(&p, player::seek(head, span(&*p), t));
        }
    };

    let import_csv = move |file: web_sys::File| {
        let name = file.name();
        spawn_local(async move {
            let text = match wasm_bindgen_futures::JsFuture::from(file.text()).await {
                Ok(t) => t.as_string().unwrap_or_default(),
                Err(_) => return ctx.fail(format!("{name}: the file could not be read")),
            };
            let parsed = ctx.store.with_untracked(|s| {
                waypoints_csv::from_csv(&text, &s.robot().links, s.trajectory().rate_hz)
            });
            match parsed {
                Ok(spec) => {
                    ctx.act(|s| s.replace_waypoints(spec.waypoints));
                    ctx.notice
                        .set(Some(format!("Imported the way-points of {name}.")));
                }
                Err(e) => ctx.error.set(Some(ValidationError {
                    issues: std::iter::once(linklab_kin::Issue {
                        path: String::new(),
                        message: format!("{name} was not imported; nothing changed:"),
                    })
                    .chain(e.issues)
                    .collect(),
                })),
            }
        });
    };
    let export_csv = move |_| {
        let text = ctx
            .store
            .with_untracked(|s| waypoints_csv::to_csv(&s.trajectory(), &s.robot().links));
        if let Err(e) = browser::download("waypoints.csv", &text, "text/csv") {
            ctx.fail(e);
        }
    };
    let export_samples = move |_| match current() {
        Some(p) => {
            if let Err(e) = browser::download("samples.csv", &samples_csv(&p), "text/csv") {
                ctx.fail(e);
            }
        }
        None => ctx.fail("Compute the trajectory first."),
    };

    let rows = move || {
        let units = ctx.units.get();
        let plan = current();
        ctx.with_robot(|r| {
            let waypoints = r.trajectory.as_ref().map_or(&[][..], |t| &t.waypoints[..]);
            rows_html(waypoints, &r.links, units, plan.as_deref())
        })
    };
    let body = NodeRef::<leptos::html::Tbody>::new();
    let select = move |ev: web_sys::Event| {
        if let Some((_, i)) = browser::indexed_target(&ev, "data-wp") {
            selected.set(i);
        }
    };
    // The cells' changes, told apart by their data-field.
    let on_change = move |ev: web_sys::Event| {
        let Some((i, field, text)) = browser::row_edit(&ev, "data-wp") else {
            return;
        };
        let units = ctx.units.get_untracked();
        let cell = match field.as_str() {
            "target" => return ctx.act(|s| s.set_waypoint_joints(i, text == "joints")),
            "interp" => {
                if let Some(v) = Interp::parse(&text) {
                    ctx.act(|s| s.set_waypoint_interp(i, v));
                }
                return;
            }
            "t" => Some(WaypointCell::Time),
            f => f
                .strip_prefix("pose")
                .and_then(|k| k.parse().ok())
                .map(WaypointCell::Pose)
                .or_else(|| {
                    f.strip_prefix('q')
                        .and_then(|j| j.parse().ok())
                        .map(WaypointCell::Joint)
                }),
        };
        if let Some(c) = cell {
            ctx.act(|s| s.set_waypoint_cell(i, c, &text, units));
        }
    };
    // The selected row and the cells the current error names, marked in place (after the rows
    // are rebuilt: this runs after the render effects).
    Effect::new(move |_| {
        let chosen = selected.get();
        ctx.error.track();
        ctx.revision.track();
        ctx.units.track();
        ctx.plan.track();
        let Some(tbody) = body.get() else {
            return;
        };
        browser::mark_selected_rows(&tbody, "data-wp", chosen);
        ctx.mark_fields(&tbody);
    });
    let problems = move || {
        current().map(|p| {
            p.segments
                .iter()
                .filter(|s| !s.problems.is_empty())
                .map(|s| {
                    let head = if s.computed { "" } else { "not computed: " };
                    view! { <li>{format!("Segment {} → {}: {head}{}", s.end, s.end + 1, s.problems.join("; "))}</li> }
                })
                .collect_view()
        })
    };
    let rate =
        move || ctx.with_robot(|r| r.trajectory.as_ref().map_or(DEFAULT_RATE_HZ, |t| t.rate_hz));

    // The way-point actions' buttons, told apart by their data-action, on the selected one.
    let on_action = move |ev: web_sys::MouseEvent| {
        let Some((_, action)) = browser::action(&ev, WaypointAction::parse) else {
            return;
        };
        let i = selected.get_untracked();
        match action {
            WaypointAction::Add => ctx.act(|s| s.add_waypoint()),
            WaypointAction::Delete => ctx.act(|s| s.delete_waypoint(i)),
            WaypointAction::Up => {
                ctx.act(|s| s.move_waypoint(i, -1));
                selected.set(i.saturating_sub(1));
            }
            WaypointAction::Down => {
                ctx.act(|s| s.move_waypoint(i, 1));
                selected.set(i + 1);
            }
            WaypointAction::Csv => {
                if let Some(input) = file_input.get() {
                    input.click();
                }
            }
        }
    };
    view! {
        <h2 id="trajectory-heading">"Trajectory"</h2>
        <div class="row-actions" role="toolbar" aria-label="Way-point actions" on:click=on_action>
            <button data-action="add">"Add way-point"</button>
            <button data-action="delete">"Delete way-point"</button>
            <button data-action="up">"Move up"</button>
            <button data-action="down">"Move down"</button>
            <button data-action="csv">"Import CSV"</button>
            <button on:click=export_csv>"Export CSV"</button>
        </div>
        // Outside the toolbar: its programmatic click must not bubble into the toolbar's handler,
        // which would re-enter itself ("closure invoked recursively").
        <input type="file" accept=".csv,text/csv" hidden node_ref=file_input aria-hidden="true" tabindex="-1"
            on:change=move |ev| {
                let input: web_sys::HtmlInputElement = event_target(&ev);
                if let Some(file) = input.files().and_then(|f| f.get(0)) {
                    import_csv(file);
                }
                input.set_value("");
            } />
        <div class="table-scroll">
            <table aria-label="Way-points" class="waypoints" data-computes=move || computes.get()>
                <thead><tr>
                    <th scope="col">"#"</th><th scope="col">"t (s)"</th><th scope="col">"target"</th>
                    <th scope="col">"values"</th><th scope="col">"interpolation"</th><th scope="col">"status"</th>
                </tr></thead>
                <tbody node_ref=body inner_html=rows on:focusin=move |ev: web_sys::FocusEvent| select(ev.into())
                    on:click=move |ev: web_sys::MouseEvent| select(ev.into()) on:change=on_change></tbody>
            </table>
        </div>
        <details class="paste">
            <summary>"Paste a pose matrix (3×4 or 4×4)"</summary>
            <textarea aria-label="Pose matrix to paste" rows="4" prop:value=move || matrix_text.get()
                on:input=move |ev| matrix_text.set(event_target_value(&ev))></textarea>
            <button on:click=move |_| { let t = matrix_text.get_untracked(); ctx.act(|s| s.add_matrix_waypoint(&t)); }>"Add as way-point"</button>
        </details>
        <div class="file-actions">
            <label>"Samples per second " <input type="number" class="short" min="1" max="10000" prop:value=move || rate().to_string()
                on:change=move |ev| { let v = event_target_value(&ev); ctx.act(|s| s.set_sample_rate(&v)); } /></label>
            <button on:click=compute>"Compute"</button>
            {move || progress.get().map(|f| view! {
                <progress aria-label="Compute progress" max="1" value=f></progress>
                <button on:click=move |_| worker::cancel()>"Cancel"</button>
            })}
            <button on:click=export_samples>"Export samples CSV"</button>
        </div>
        <ul class="segment-problems" data-testid="segment-problems">{problems}</ul>
        {plan_view(ctx, &PLAYBACK, "", "plot-hover", head, Signal::derive(current), Signal::derive(move || plotted.get()), Callback::new(play), Callback::new(scrub_to))}
    }
}
