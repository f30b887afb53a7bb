//! The program panel ("Program"): the robot program (`linklab_kin::program`) edited in a code
//! area with line numbers and saved with the design; "Run program" compiles and plans it in the
//! compute worker from the arm's joint values and plays it back with the trajectory panel's
//! playback and plots, the objects it grips moving with the tool; "Export program CSV" writes
//! its samples as `linklab program --csv` does. An error names its line and column under the
//! editor, marks the line and runs nothing.

use std::sync::Arc;

use leptos::prelude::*;
use leptos::task::spawn_local;
use linklab_kin::api::job::{Job, JobReply};
use linklab_kin::api::ProgramRequest;
use linklab_kin::program::{poses_at, unpack_carries, Carry};
use linklab_kin::trajectory::plan::{samples_csv, PlannedTrajectory};
use linklab_kin::{codec, fk, ValidationError};

use crate::components::plan_view::plan_view;
use crate::components::player;
use crate::components::time_plot::{span, Series};
use crate::ctx::Ctx;
use crate::playback::{sample_index, Playhead};
use crate::worker::{self, JobError};

/// What the app says of a worker's reply that does not fit the job.
const DAMAGED: &str = "The program's plan was damaged on its way from the worker.";

/// The program's playback controls.
static PLAYBACK: player::BarLabels = player::BarLabels {
    group: "Program playback",
    play: "Play program",
    pause: "Pause program",
    time: "Program time",
    time_testid: "program-time",
    speed: "Program speed",
    looping: "Loop program",
};

/// A planned program and the design revision it ran on.
#[derive(Clone)]
struct Ran {
    plan: Arc<PlannedTrajectory>,
    carries: Arc<Vec<Carry>>,
    revision: u64,
}

/// Where a program error is: 1-based line and column, and the message.
#[derive(Clone, Debug, PartialEq)]
struct Mistake {
    line: usize,
    column: usize,
    message: String,
}

#[component]
pub fn Program() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let text = RwSignal::new(
        ctx.store
            .with_untracked(|s| s.robot().program.clone().unwrap_or_default()),
    );
    // The design's program changes with undo, a new design or a shared link: show it.
    Effect::new(move |_| {
        let saved = ctx.with_robot(|r| r.program.clone().unwrap_or_default());
        if saved != text.get_untracked() {
            text.set(saved);
        }
    });
    let mistake = RwSignal::new(None::<Mistake>);
    let messages = RwSignal::new(Vec::<String>::new());
    let ran = RwSignal::new(None::<Ran>);
    let progress = RwSignal::new(None::<f64>);
    let runs = RwSignal::new(0u32);
    let head = RwSignal::new(Playhead::new(0.0));
    let loop_token = StoredValue::new(0u32);
    let editor = NodeRef::<leptos::html::Textarea>::new();

    let current = move || {
        let revision = ctx.plan_revision.get();
        ran.with(|r| r.clone().filter(|r| r.revision == revision))
    };
    // The arm and the objects at time `t` of a run.
    // One store update a frame: the joints, then the objects where they are then.
    let show_at = move |r: &Ran, t: f64| {
        let samples = &r.plan.samples;
        let Some(row) = samples.q.get(sample_index(&samples.t, t)) else {
            return;
        };
        ctx.store.update(|s| {
            s.set_joints(row);
            let tool = fk::end_effector(s.model(), s.q());
            let poses = poses_at(s.model(), &s.robot().objects, &r.plan, &r.carries, t, &tool);
            s.set_object_poses(Some(poses));
        });
    };
    let save = move || {
        let t = text.get_untracked();
        ctx.act(|s| s.set_program(&t));
    };
    let run = move |_| {
        save();
        mistake.set(None);
        let (job, revision) = ctx.store.with_untracked(|s| {
            let request = ProgramRequest {
                program: None,
                q0: Some(s.q().to_vec()),
            };
            let design = codec::robot_to_json(s.robot());
            (Job::Program { design, request }, s.plan_revision())
        });
        spawn_local(async move {
            let (problems, found, packed, carries) = match worker::run_showing(&job, progress).await
            {
                Ok(JobReply::ProgramRun(problems, messages, packed, _, carries)) => {
                    (problems, messages, packed, carries)
                }
                Ok(JobReply::ProgramError(line, column, message)) => {
                    let m = Mistake {
                        line,
                        column,
                        message,
                    };
                    select_at(editor, &text.get_untracked(), m.line, m.column);
                    return mistake.set(Some(m));
                }
                Ok(JobReply::Issues(issues)) => {
                    return ctx.fail(format!(
                        "The program could not run: {}",
                        ValidationError { issues }
                    ))
                }
                Ok(_) => return ctx.fail(DAMAGED),
                Err(JobError::Cancelled) => {
                    return ctx
                        .notice
                        .set(Some("The program run was cancelled.".into()))
                }
                Err(e) => return ctx.fail(format!("The program could not run: {e}")),
            };
            let plan = PlannedTrajectory::unpack(&packed, problems);
            let carries = unpack_carries(&carries);
            let (Some(plan), Some(carries)) = (plan, carries) else {
                return ctx.fail(DAMAGED);
            };
            messages.set(found);
            let r = Ran {
                plan: Arc::new(plan),
                carries: Arc::new(carries),
                revision,
            };
            let (t0, t1) = span(&*r.plan);
            head.set(Playhead {
                t: t0,
                playing: false,
                ..head.get_untracked()
            });
            ran.set(Some(r.clone()));
            runs.update(|n| *n += 1);
            player::play(head, loop_token, (t0, t1), move |t| show_at(&r, t));
        });
    };
    let play = move |()| match current() {
        Some(r) => {
            let s = span(&*r.plan);
            player::play(head, loop_token, s, move |t| show_at(&r, t));
        }
        None => ctx
            .fail("Run the program first: the design changed since it last ran, or it never did."),
    };
    let scrub_to = move |t: f64| {
        if let Some(r) = current() {
            let t = player::seek(head, span(&*r.plan), t);
            show_at(&r, t);
        }
    };
    let gutter = move || {
        let bad = mistake.with(|m| m.as_ref().map(|m| m.line));
        let n = text.with(|t| t.lines().count().max(1) + usize::from(t.ends_with('\n')));
        (1..=n)
            .map(|k| {
                let mark = if Some(k) == bad { " class=\"bad\"" } else { "" };
                format!("<span{mark}>{k}</span>\n")
            })
            .collect::<String>()
    };

    view! {
        <h2 id="program-heading">"Program"</h2>
        <div class="program-editor">
            <pre class="gutter" aria-hidden="true" inner_html=gutter></pre>
            <textarea aria-label="Program" spellcheck="false" node_ref=editor
                rows=move || text.with(|t| t.lines().count() + 1).max(12)
                aria-invalid=move || mistake.with(Option::is_some).to_string()
                aria-describedby="program-error"
                prop:value=move || text.get()
                on:input=move |ev| text.set(event_target_value(&ev))
                on:change=move |_| save()></textarea>
        </div>
        <p class="error" id="program-error" data-testid="program-error" hidden=move || mistake.with(Option::is_none)>
            {move || mistake.with(|m| m.as_ref().map(|m| format!("line {}, column {}: {}", m.line, m.column, m.message)).unwrap_or_default())}
        </p>
        <div class="file-actions" data-testid="program-runs" data-runs=move || runs.get()>
            <button on:click=run>"Run program"</button>
            <button on:click=move |_| match current() {
                Some(r) => { if let Err(e) = crate::browser::download("program.csv", &samples_csv(&r.plan), "text/csv") { ctx.fail(e); } }
                None => ctx.fail("Run the program first."),
            }>"Export program CSV"</button>
            {move || progress.get().map(|f| view! {
                <progress aria-label="Program progress" max="1" value=f></progress>
                <button on:click=move |_| worker::cancel()>"Cancel"</button>
            })}
        </div>
        <ul class="segment-problems" data-testid="program-problems">
            {move || messages.get().into_iter().map(|m| view! { <li>{m}</li> }).collect_view()}
        </ul>
        {plan_view(ctx, &PLAYBACK, "Program ", "program-plot-hover", head, Signal::derive(move || current().map(|r| r.plan)), Signal::derive(|| Series::PLANNED.len()), Callback::new(play), Callback::new(scrub_to))}
    }
}

/// Puts the editor's caret at 1-based `line`, `column` of `text` and focuses it.
fn select_at(editor: NodeRef<leptos::html::Textarea>, text: &str, line: usize, column: usize) {
    let Some(area) = editor.get_untracked() else {
        return;
    };
    let offset: usize = text
        .split_inclusive('\n')
        .take(line.saturating_sub(1))
        .map(|l| l.encode_utf16().count())
        .sum::<usize>()
        + column.saturating_sub(1);
    let _ = area.focus();
    let _ = area.set_selection_range(offset as u32, offset as u32);
}
