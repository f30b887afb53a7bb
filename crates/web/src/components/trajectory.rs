//! The trajectory panel ("Trajectory"): the way-point table under the design's undo, Compute
//! (IK for every way-point, seeded along the way, at "Samples per second"), each way-point's
//! status in words, playback ("Play", "Pause", "Playback time", "Speed", "Loop") that moves the
//! arm, and the four time plots with a cursor at the playback time, scrubbing, hover values and
//! PNG / SVG export. CSV import and export of the way-points, CSV export of the samples.

use std::sync::Arc;

use leptos::prelude::*;
use leptos::task::spawn_local;
use linklab_kin::robot::{Goal, Interp, JointType, Link, DEFAULT_RATE_HZ};
use linklab_kin::trajectory::plan::{samples_csv, PlanJob, PlannedTrajectory, WaypointStatus};
use linklab_kin::trajectory::waypoints_csv;
use linklab_kin::{fk, human, ValidationError};
use wasm_bindgen::JsCast;

use crate::browser;
use crate::ctx::Ctx;
use crate::playback::{sample_index, Playhead, SPEEDS};
use crate::plot::{ticks, PlotScale};
use crate::state::{xyz_rpy, WaypointCell, POSE_CELLS};
use crate::units::{format_number, Quantity, Units};

/// A plan and the design revision it was computed for.
#[derive(Clone)]
struct Computed {
    plan: Arc<PlannedTrajectory>,
    revision: u64,
}

/// What a plot draws for one plan, in SVG user units.
#[derive(Clone, PartialEq)]
struct PlotData {
    /// Each joint's polyline points (inside the plot area) and colour.
    lines: Vec<(String, &'static str)>,
    /// Tick positions (y or x) and labels.
    y_ticks: Vec<(f64, String)>,
    x_ticks: Vec<(f64, String)>,
    /// Joint names and colours.
    legend: Vec<(String, &'static str)>,
    unit: String,
}

/// One quantity plotted against time.
#[derive(Clone, Copy, PartialEq)]
enum Series {
    Position,
    Velocity,
    Acceleration,
    Torque,
}

impl Series {
    const ALL: [Series; 4] = [
        Series::Position,
        Series::Velocity,
        Series::Acceleration,
        Series::Torque,
    ];

    fn title(self) -> &'static str {
        match self {
            Series::Position => "Joint position",
            Series::Velocity => "Joint velocity",
            Series::Acceleration => "Joint acceleration",
            Series::Torque => "Joint torque",
        }
    }

    fn file(self) -> &'static str {
        match self {
            Series::Position => "joint-position",
            Series::Velocity => "joint-velocity",
            Series::Acceleration => "joint-acceleration",
            Series::Torque => "joint-torque",
        }
    }

    fn rows(self, p: &PlannedTrajectory) -> &[Vec<f64>] {
        match self {
            Series::Position => &p.samples.q,
            Series::Velocity => &p.samples.qd,
            Series::Acceleration => &p.samples.qdd,
            Series::Torque => &p.tau,
        }
    }

    /// Display factor for joint `l` (angles or lengths in display units; torques as they are).
    fn factor(self, l: &Link, units: Units) -> f64 {
        match (self, l.joint) {
            (Series::Torque, _) => 1.0,
            (_, JointType::Revolute) => units.factor(Quantity::Angle),
            (_, JointType::Prismatic) => units.factor(Quantity::Length),
        }
    }

    fn unit(self, units: Units) -> String {
        let (a, l) = (
            units.symbol(Quantity::Angle),
            units.symbol(Quantity::Length),
        );
        match self {
            Series::Position => format!("{a} | {l}"),
            Series::Velocity => format!("{a}/s | {l}/s"),
            Series::Acceleration => format!("{a}/s² | {l}/s²"),
            Series::Torque => "N·m | N".into(),
        }
    }
}

const W: f64 = 360.0;
const H: f64 = 150.0;
/// Plot margins: left (tick labels), right, top, bottom (time axis).
const ML: f64 = 46.0;
const MR: f64 = 8.0;
const MT: f64 = 16.0;
const MB: f64 = 24.0;
/// At most this many points per drawn line (the plan may hold many more samples).
const MAX_POINTS: usize = 500;
/// Compute plans in slices of about this long (ms) of main-thread time, between which the page
/// repaints and "Cancel" is heard…
const SLICE_MS: f64 = 16.0;
/// …checking the clock every this many Cartesian samples (well under a millisecond of IK).
const CHECK_SAMPLES: usize = 100;
/// A Compute that takes longer than this (ms) shows its progress bar and "Cancel".
const SHOW_PROGRESS_MS: f64 = 100.0;

fn status_text(w: &linklab_kin::trajectory::plan::WaypointReport, units: Units) -> String {
    match w.status {
        WaypointStatus::Converged | WaypointStatus::NearSingular => w.status.words().to_string(),
        _ => format!(
            "{} (position error {}, rotation error {})",
            w.status.words(),
            human::quantity(
                w.err_pos_m * units.factor(Quantity::Length),
                units.symbol(Quantity::Length)
            ),
            human::quantity(
                w.err_rot_rad * units.factor(Quantity::Angle),
                units.symbol(Quantity::Angle)
            ),
        ),
    }
}

/// The first and last sample times of a plan (s); (0, 0) when it has none.
fn span(p: &PlannedTrajectory) -> (f64, f64) {
    let t = &p.samples.t;
    (
        t.first().copied().unwrap_or(0.0),
        t.last().copied().unwrap_or(0.0),
    )
}

/// Puts the arm at the sample shown at playback time `t` (s).
fn show_sample(ctx: Ctx, p: &PlannedTrajectory, t: f64) {
    if let Some(q) = p.samples.q.get(sample_index(&p.samples.t, t)) {
        let q = q.clone();
        ctx.store.update(|s| s.set_joints(&q));
    }
}

#[component]
pub fn Trajectory() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let selected = RwSignal::new(0usize);
    let computed = RwSignal::new(None::<Computed>);
    let head = RwSignal::new(Playhead::new(0.0));
    let loop_token = StoredValue::new(0u32);
    let hover = RwSignal::new(String::new());
    let file_input = NodeRef::<leptos::html::Input>::new();
    let matrix_text = RwSignal::new(String::new());

    let current = move || {
        computed.with(|c| {
            c.as_ref()
                .filter(|c| c.revision == ctx.revision.get())
                .map(|c| c.plan.clone())
        })
    };
    let show_at = move |p: &PlannedTrajectory, t: f64| show_sample(ctx, p, t);

    // Compute plans in slices (PlanJob), so the page stays responsive; past SHOW_PROGRESS_MS it
    // shows a progress bar and "Cancel".
    let progress = RwSignal::new(None::<f64>);
    // Plans applied so far, plots included (on the table as data-computes, for the specs to
    // wait on), and how many of the plots (in Series::ALL order) draw the latest one yet.
    let computes = RwSignal::new(0u32);
    let plotted = RwSignal::new(0usize);
    let computing = StoredValue::new(false);
    let cancel = StoredValue::new(false);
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
        cancel.set_value(false);
        let (model, spec, q0, revision) = ctx.store.with_untracked(|s| {
            (
                s.model().clone(),
                s.trajectory(),
                s.robot().q_home(),
                s.revision(),
            )
        });
        spawn_local(async move {
            let start = browser::now_ms();
            let mut job = PlanJob::new(&model, spec, &q0);
            loop {
                let slice = browser::now_ms();
                let mut done = false;
                while !done && browser::now_ms() - slice < SLICE_MS {
                    done = job.step(CHECK_SAMPLES);
                }
                if done {
                    break;
                }
                if browser::now_ms() - start > SHOW_PROGRESS_MS {
                    progress.set(Some(job.progress()));
                }
                browser::next_task().await;
                if cancel.get_value() {
                    progress.set(None);
                    computing.set_value(false);
                    ctx.notice.set(Some(
                        "Compute was cancelled; the last plan is unchanged.".into(),
                    ));
                    return;
                }
            }
            // The rest in tasks of their own, so that none grows long: the torques, the table
            // and the arm, then one plot at a time.
            browser::next_task().await;
            let plan = job.finish();
            browser::next_task().await;
            progress.set(None);
            computing.set_value(false);
            plotted.set(0);
            apply(plan, revision);
            for n in 1..=Series::ALL.len() {
                browser::next_task().await;
                plotted.set(n);
            }
            computes.update(|n| *n += 1);
        });
    };

    fn frame(
        ctx: Ctx,
        computed: RwSignal<Option<Computed>>,
        head: RwSignal<Playhead>,
        token: u32,
        loop_token: StoredValue<u32>,
        last_ms: f64,
    ) {
        request_animation_frame(move || {
            if loop_token.get_value() != token {
                return;
            }
            let now = web_sys::window()
                .and_then(|w| w.performance())
                .map_or(last_ms, |p| p.now());
            let Some(c) = computed.get_untracked() else {
                return;
            };
            let (t0, t1) = span(&c.plan);
            let mut h = head.get_untracked();
            h.advance((now - last_ms) / 1000.0, t0, t1);
            head.set(h);
            show_sample(ctx, &c.plan, h.t);
            if h.playing {
                frame(ctx, computed, head, token, loop_token, now);
            }
        });
    }
    let play = move |_| {
        let Some(p) = current() else {
            ctx.fail("Compute the trajectory first: it changed since it was last computed, or never was.");
            return;
        };
        let (t0, t1) = span(&p);
        head.update(|h| {
            if h.t >= t1 {
                h.t = t0;
            }
            h.playing = true;
        });
        let token = loop_token.get_value() + 1;
        loop_token.set_value(token);
        let now = web_sys::window()
            .and_then(|w| w.performance())
            .map_or(0.0, |p| p.now());
        frame(ctx, computed, head, token, loop_token, now);
    };
    let pause = move |_| head.update(|h| h.playing = false);
    let scrub_to = move |t: f64| {
        if let Some(p) = current() {
            let (t0, t1) = span(&p);
            let t = t.clamp(t0, t1);
            head.update(|h| {
                h.t = t;
                h.playing = false;
            });
            show_at(&p, t);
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
            r.trajectory
                .iter()
                .flat_map(|t| t.waypoints.iter())
                .enumerate()
                .map(|(i, w)| waypoint_row(ctx, selected, i, w, &r.links, units, plan.as_deref()))
                .collect_view()
        })
    };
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

    view! {
        <h2 id="trajectory-heading">"Trajectory"</h2>
        <div class="row-actions" role="toolbar" aria-label="Way-point actions">
            <button on:click=move |_| ctx.act(|s| s.add_waypoint())>"Add way-point"</button>
            <button on:click=move |_| { let i = selected.get_untracked(); ctx.act(|s| s.delete_waypoint(i)); }>"Delete way-point"</button>
            <button on:click=move |_| { let i = selected.get_untracked(); ctx.act(|s| s.move_waypoint(i, -1)); selected.set(i.saturating_sub(1)); }>"Move up"</button>
            <button on:click=move |_| { let i = selected.get_untracked(); ctx.act(|s| s.move_waypoint(i, 1)); selected.set(i + 1); }>"Move down"</button>
            <button on:click=move |_| { if let Some(i) = file_input.get() { i.click(); } }>"Import CSV"</button>
            <input type="file" accept=".csv,text/csv" hidden node_ref=file_input aria-hidden="true" tabindex="-1"
                on:change=move |ev| {
                    let input: web_sys::HtmlInputElement = event_target(&ev);
                    if let Some(file) = input.files().and_then(|f| f.get(0)) {
                        import_csv(file);
                    }
                    input.set_value("");
                } />
            <button on:click=export_csv>"Export CSV"</button>
        </div>
        <div class="table-scroll">
            <table aria-label="Way-points" class="waypoints" data-computes=move || computes.get()>
                <thead><tr>
                    <th scope="col">"#"</th><th scope="col">"t (s)"</th><th scope="col">"target"</th>
                    <th scope="col">"values"</th><th scope="col">"interpolation"</th><th scope="col">"status"</th>
                </tr></thead>
                <tbody>{rows}</tbody>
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
                <button on:click=move |_| cancel.set_value(true)>"Cancel"</button>
            })}
            <button on:click=export_samples>"Export samples CSV"</button>
        </div>
        <ul class="segment-problems" data-testid="segment-problems">{problems}</ul>
        <div class="playback" role="group" aria-label="Playback">
            <button on:click=play>"Play"</button>
            <button on:click=pause>"Pause"</button>
            <input type="range" aria-label="Playback time" step="any"
                min=move || current().map_or(0.0, |p| span(&p).0)
                max=move || current().map_or(0.0, |p| span(&p).1)
                prop:value=move || head.get().t
                on:input=move |ev| { if let Ok(t) = event_target_value(&ev).parse::<f64>() { scrub_to(t); } } />
            <output data-testid="playback-time">{move || format!("{} s", format_number(head.get().t))}</output>
            <label>"Speed "
                <select aria-label="Speed" on:change=move |ev| { if let Ok(v) = event_target_value(&ev).parse::<f64>() { head.update(|h| h.speed = v); } }>
                    {SPEEDS.iter().map(|&v| view! { <option value=v.to_string() selected=v == 1.0>{format!("{v}×")}</option> }).collect_view()}
                </select>
            </label>
            <label><input type="checkbox" prop:checked=move || head.get().looping
                on:change=move |ev| head.update(|h| h.looping = event_target_checked(&ev)) />" Loop"</label>
        </div>
        <div class="tplots">
            {Series::ALL.into_iter().enumerate().map(|(i, s)| {
                let plan = move || current().filter(|_| plotted.get() > i);
                series_plot(ctx, s, plan, head, hover, scrub_to)
            }).collect_view()}
        </div>
        <p class="plot-hover" data-testid="plot-hover">{move || hover.get()}</p>
    }
}

fn waypoint_row(
    ctx: Ctx,
    selected: RwSignal<usize>,
    i: usize,
    w: &linklab_kin::robot::Waypoint,
    links: &[Link],
    units: Units,
    plan: Option<&PlannedTrajectory>,
) -> impl IntoView {
    let path = move |f: &str| format!("trajectory.waypoints[{i}].{f}");
    let cell = move |label: String, value: String, c: WaypointCell, field: String| {
        let bad = move || ctx.marks(&path(&field));
        view! {
            <input class="num" type="text" inputmode="decimal" aria-label=label prop:value=value
                class:invalid=bad.clone() aria-invalid=move || bad().to_string()
                on:focus=move |_| selected.set(i)
                on:change=move |ev| { let t = event_target_value(&ev); ctx.act(|s| s.set_waypoint_cell(i, c, &t, units)); } />
        }
    };
    let is_joints = matches!(w.goal, Goal::Joints { .. });
    let values = match xyz_rpy(&w.goal) {
        Some((xyz, rpy)) => POSE_CELLS
            .iter()
            .enumerate()
            .map(|(k, name)| {
                let (q, v, field) = if k < 3 {
                    (Quantity::Length, xyz[k], format!("xyz[{k}]"))
                } else {
                    (Quantity::Angle, rpy[k - 3], format!("rpy[{}]", k - 3))
                };
                cell(
                    format!("Way-point {} {name} ({})", i + 1, units.symbol(q)),
                    units.show(q, v),
                    WaypointCell::Pose(k),
                    field,
                )
                .into_any()
            })
            .collect::<Vec<_>>(),
        None => {
            let Goal::Joints { q } = &w.goal else {
                unreachable!("xyz_rpy covers poses")
            };
            q.iter()
                .enumerate()
                .map(|(j, v)| {
                    let quantity = if links.get(j).map(|l| l.joint) == Some(JointType::Prismatic) {
                        Quantity::Length
                    } else {
                        Quantity::Angle
                    };
                    cell(
                        format!(
                            "Way-point {} q{} ({})",
                            i + 1,
                            j + 1,
                            units.symbol(quantity)
                        ),
                        units.show(quantity, *v),
                        WaypointCell::Joint(j),
                        format!("q[{j}]"),
                    )
                    .into_any()
                })
                .collect::<Vec<_>>()
        }
    };
    let report = plan.and_then(|p| p.waypoints.get(i).cloned());
    let failed = report.as_ref().is_some_and(|r| !r.status.reached());
    let status = report.map_or_else(|| "not computed".to_string(), |r| status_text(&r, units));
    let interp = w.interp;
    let t_bad = move || ctx.marks(&path("t"));
    view! {
        <tr class:selected=move || selected.get() == i aria-selected=move || (selected.get() == i).to_string()
            class:failed=failed on:click=move |_| selected.set(i)>
            <th scope="row">{i + 1}</th>
            <td><input class="num" type="text" inputmode="decimal" aria-label=format!("Way-point {} t (s)", i + 1)
                prop:value=format_number(w.t) class:invalid=t_bad aria-invalid=move || t_bad().to_string()
                on:focus=move |_| selected.set(i)
                on:change=move |ev| { let t = event_target_value(&ev); ctx.act(|s| s.set_waypoint_cell(i, WaypointCell::Time, &t, units)); } /></td>
            <td><select aria-label=format!("Way-point {} target", i + 1)
                on:change=move |ev| { let joints = event_target_value(&ev) == "joints"; ctx.act(|s| s.set_waypoint_joints(i, joints)); }>
                <option value="pose" selected=!is_joints>"pose"</option>
                <option value="joints" selected=is_joints>"joints"</option>
            </select></td>
            <td class="values">{values}</td>
            <td><select aria-label="Interpolation"
                on:change=move |ev| {
                    if let Some(v) = Interp::parse(&event_target_value(&ev)) { ctx.act(|s| s.set_waypoint_interp(i, v)); }
                }>
                {Interp::ALL.map(|v| view! { <option value=v.key() selected=v == interp>{v.label()}</option> }).into_iter().collect_view()}
            </select></td>
            <td class="status" data-testid=format!("waypoint-status-{}", i + 1)>{status}</td>
        </tr>
    }
}

fn series_plot(
    ctx: Ctx,
    series: Series,
    current: impl Fn() -> Option<Arc<PlannedTrajectory>> + Copy + Send + Sync + 'static,
    head: RwSignal<Playhead>,
    hover: RwSignal<String>,
    scrub_to: impl Fn(f64) + Copy + Send + Sync + 'static,
) -> impl IntoView {
    let svg_ref = NodeRef::<leptos::svg::Svg>::new();
    // The scaled lines, axes and legend of the current plan in display units.
    // The scaled lines, ticks and legend of the current plan in display units, computed once per
    // plan (or unit) change; playback only moves the cursor.
    let drawing = Memo::new(move |_| {
        let p = current()?;
        let units = ctx.units.get();
        let links = ctx.with_robot(|r| r.links.clone());
        let factors: Vec<f64> = links.iter().map(|l| series.factor(l, units)).collect();
        let t = &p.samples.t;
        let (t0, t1) = (t.first().copied()?, t.last().copied()?);
        let step = (t.len() / MAX_POINTS).max(1);
        // Decimated first: only the drawn points are scaled (the range still covers every sample).
        let all = series.rows(&p);
        let scale_of =
            |row: &Vec<f64>| -> Vec<f64> { row.iter().zip(&factors).map(|(v, k)| v * k).collect() };
        let (lo, hi) = all
            .iter()
            .flat_map(|r| r.iter().zip(&factors).map(|(v, k)| v * k))
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        let range = PlotScale::of(&[t1 - t0], &[vec![lo, hi]]);
        let ts: Vec<f64> = t.iter().step_by(step).map(|x| x - t0).collect();
        let rs: Vec<Vec<f64>> = all.iter().step_by(step).map(scale_of).collect();
        let (pw, ph) = (W - ML - MR, H - MT - MB);
        let y = |v: f64| MT + ph - (v - range.lo) / (range.hi - range.lo) * ph;
        let x = |tt: f64| ML + (tt - t0) / (t1 - t0).max(1e-9) * pw;
        let color = |j: usize| linklab_kin::scene::PALETTE[j % linklab_kin::scene::PALETTE.len()];
        Some(PlotData {
            lines: (0..links.len())
                .map(|j| (range.polyline(&ts, &rs, j, pw, ph), color(j)))
                .collect(),
            y_ticks: ticks(range.lo, range.hi, 4)
                .into_iter()
                .map(|v| (y(v), format_number(v)))
                .collect(),
            x_ticks: ticks(t0, t1, 5)
                .into_iter()
                .map(|v| (x(v), format_number(v)))
                .collect(),
            legend: links
                .iter()
                .enumerate()
                .map(|(j, l)| (l.name.clone(), color(j)))
                .collect(),
            unit: series.unit(units),
        })
    });
    let cursor_x = move || {
        let p = current().filter(|p| !p.samples.t.is_empty())?;
        let (t0, t1) = span(&p);
        Some(ML + (head.get().t - t0) / (t1 - t0).max(1e-9) * (W - ML - MR))
    };
    let time_at = move |ev: &web_sys::MouseEvent| -> Option<f64> {
        let svg = svg_ref.get()?;
        let el: &web_sys::Element = svg.unchecked_ref();
        let rect = el.get_bounding_client_rect();
        let frac = ((ev.client_x() as f64 - rect.left()) / rect.width() * W - ML) / (W - ML - MR);
        let p = current().filter(|p| !p.samples.t.is_empty())?;
        let (t0, t1) = span(&p);
        Some(t0 + frac.clamp(0.0, 1.0) * (t1 - t0))
    };
    let describe = move |t: f64| -> String {
        let Some(p) = current() else {
            return String::new();
        };
        let k = sample_index(&p.samples.t, t);
        let units = ctx.units.get_untracked();
        let links = ctx.store.with_untracked(|s| s.robot().links.clone());
        let row = series.rows(&p).get(k).cloned().unwrap_or_default();
        let values: Vec<String> = links
            .iter()
            .zip(&row)
            .map(|(l, v)| format!("{} {}", l.name, format_number(v * series.factor(l, units))))
            .collect();
        format!(
            "{} at t = {} s: {}",
            series.title(),
            format_number(p.samples.t[k]),
            values.join(", ")
        )
    };
    // The plot's SVG markup, as exported.
    let markup = move || {
        svg_ref
            .get()
            .map(|svg| svg.unchecked_ref::<web_sys::Element>().outer_html())
    };
    let export_svg = move |_| {
        if let Some(svg) = markup() {
            let file = format!("{}.svg", series.file());
            if let Err(e) = browser::download(&file, &svg, "image/svg+xml") {
                ctx.fail(e);
            }
        }
    };
    let export_png = move |_| {
        if let Some(svg) = markup() {
            let file = format!("{}.png", series.file());
            if let Err(e) = browser::download_svg_as_png(&file, &svg, W as u32, H as u32) {
                ctx.fail(e);
            }
        }
    };
    view! {
        <figure class="tplot" aria-label=series.title()>
            <figcaption>
                {series.title()} <span class="unit">{move || drawing.with(|d| d.as_ref().map(|d| format!(" ({})", d.unit)).unwrap_or_default())}</span>
                <button on:click=export_png>"Export PNG"</button>
                <button on:click=export_svg>"Export SVG"</button>
            </figcaption>
            <div class="tplot-area">
            <svg node_ref=svg_ref xmlns="http://www.w3.org/2000/svg" viewBox=format!("0 0 {W} {H}") width=W height=H role="img"
                aria-label=format!("{} against time", series.title())
                on:pointerdown=move |ev| { if let Some(t) = time_at(&ev) { scrub_to(t); } }
                on:pointermove=move |ev| {
                    if let Some(t) = time_at(&ev) {
                        hover.set(describe(t));
                        if ev.buttons() & 1 == 1 { scrub_to(t); }
                    }
                }>
                <rect x="0" y="0" width=W height=H fill="#151922" />
                {move || drawing.get().map(|d| view! {
                    {d.y_ticks.into_iter().map(|(y, label)| view! {
                        <line x1=ML - 3.0 x2=W - MR y1=y y2=y class="grid" />
                        <text x=ML - 5.0 y=y + 3.0 text-anchor="end" class="tick">{label}</text>
                    }).collect_view()}
                    {d.x_ticks.into_iter().map(|(x, label)| view! {
                        <line x1=x x2=x y1=MT y2=H - MB + 3.0 class="grid" />
                        <text x=x y=H - MB + 13.0 text-anchor="middle" class="tick">{label}</text>
                    }).collect_view()}
                    <line x1=ML x2=ML y1=MT y2=H - MB class="axis" />
                    <line x1=ML x2=W - MR y1=H - MB y2=H - MB class="axis" />
                    <text x=W - MR y=H - 4.0 text-anchor="end" class="label">"t (s)"</text>
                    <text x="4" y="10" class="label">{d.unit}</text>
                    {d.lines.into_iter().map(|(pts, color)| view! {
                        <polyline points=pts fill="none" stroke=color stroke-width="1.5" transform=format!("translate({ML},{MT})") />
                    }).collect_view()}
                })}
            </svg>
            // The cursor on a layer of its own, so that playback moves it without repainting
            // the plot's lines.
            <svg class="tplot-cursor" viewBox=format!("0 0 {W} {H}") aria-hidden="true">
                {move || cursor_x().map(|x| view! { <line class="cursor" x1=x x2=x y1=MT y2=H - MB stroke="#ffffff" stroke-width="1" /> })}
            </svg>
            </div>
            <p class="legend">{move || drawing.get().map(|d| d.legend.into_iter().map(|(name, color)| view! {
                // A drawn swatch: the page's policy allows no inline styles.
                <span class="key"><svg class="swatch" viewBox="0 0 10 10" width="10" height="10" aria-hidden="true"><rect width="10" height="10" rx="2" fill=color /></svg>{name}</span>
            }).collect_view())}</p>
        </figure>
    }
}
