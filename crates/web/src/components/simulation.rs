//! The simulation panel ("Simulation"): the "Controller" and its gains ("Kp", "Kd" per joint),
//! the integrator, step and duration, the "Payload" at the tool and the controller model's error
//! in it; "Simulate" runs the arm forward in time in the compute worker (so the page never
//! waits on it; "Cancel" ends it), tracking the trajectory panel's plan when it is current, else holding the pose. The result
//! plays back and is plotted (joint values, tracking error, commanded torque with the spans
//! where a torque limit was reached), with its energy, and exports as CSV.

use std::sync::Arc;

use leptos::prelude::*;
use leptos::task::spawn_local;
use linklab_kin::api::job::{Job, JobReply};
use linklab_kin::sim::{ControllerKind, Integrator};

use crate::actions::SimulationAction;
use crate::browser;
use crate::components::player;
use crate::components::time_plot::{span, time_plot, Sampled, Series};
use crate::ctx::Ctx;
use crate::playback::Playhead;
use crate::simulation::{
    energy_text, gains_html, panel_issues, payload_html, settings_html, SimCurves, SimField,
    SimInputs,
};
use crate::state::PayloadField;
use crate::worker::{self, JobError};

/// What the app says of a worker's reply that does not fit the job.
const DAMAGED: &str = "The simulation's result was damaged on its way from the worker.";

/// The simulation's playback controls.
static PLAYBACK: player::BarLabels = player::BarLabels {
    group: "Simulation playback",
    play: "Play simulation",
    pause: "Pause simulation",
    time: "Simulation time",
    time_testid: "simulation-time",
    speed: "Simulation speed",
    looping: "Loop simulation",
};

impl Sampled for SimCurves {
    fn times(&self) -> &[f64] {
        &self.t
    }
    fn rows(&self, series: Series) -> &[Vec<f64>] {
        match series {
            Series::Simulated => &self.q,
            Series::TrackingError => &self.error,
            Series::Command => &self.tau,
            _ => &[],
        }
    }
    fn spans(&self, series: Series) -> &[(f64, f64)] {
        match series {
            Series::Command => &self.saturated,
            _ => &[],
        }
    }
}

/// A finished simulation and the design revision it ran on.
#[derive(Clone)]
struct Finished {
    /// The samples CSV (`linklab_kin::sim::samples_csv`), as the worker wrote it.
    csv: Arc<String>,
    curves: Arc<SimCurves>,
    revision: u64,
    /// The controller it ran with (the energy readout is for the uncontrolled arm).
    kind: ControllerKind,
}

#[component]
pub fn Simulation() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    // The typed settings live in the inputs and here; only the controller's kind (which sets the
    // gains' defaults and units) re-renders anything.
    let settings = StoredValue::new(
        ctx.store
            .with_untracked(|s| SimInputs::new(s.model(), s.q())),
    );
    let kind = RwSignal::new(ControllerKind::Pd);
    let finished = RwSignal::new(None::<Finished>);
    let current = move || {
        let revision = ctx.plan_revision.get();
        finished.with(|f| f.as_ref().filter(|f| f.revision == revision).cloned())
    };
    let head = RwSignal::new(Playhead::new(0.0));
    let token = StoredValue::new(0u32);
    let hover = RwSignal::new(String::new());
    let progress = RwSignal::new(None::<f64>);
    let running = StoredValue::new(false);
    let runs = RwSignal::new(0u32);
    let stop = RwSignal::new(String::new());

    let show = move |curves: &SimCurves, t: f64| player::show_joints(ctx, &curves.t, &curves.q, t);
    let simulate = move || {
        if running.get_value() {
            return;
        }
        let plan = ctx.current_plan();
        let (job, revision) = ctx.store.with_untracked(|s| {
            (
                settings.with_value(|i| i.request(s.robot(), s.q(), plan.as_deref())),
                s.plan_revision(),
            )
        });
        let (design, request) = match job {
            Ok(job) => job,
            Err(e) => return ctx.error.set(Some(e)),
        };
        ctx.error.set(None);
        running.set_value(true);
        stop.set(String::new());
        let kind = settings.with_value(|i| i.kind);
        let job = Job::Simulate { design, request };
        spawn_local(async move {
            let result = worker::run_showing(&job, progress).await;
            running.set_value(false);
            let (csv, stopped, packed) = match result {
                Ok(JobReply::Simulated(csv, stop, packed)) => (csv, stop, packed),
                Ok(JobReply::Issues(issues)) => return ctx.error.set(Some(panel_issues(issues))),
                Ok(_) => return ctx.fail(DAMAGED),
                Err(JobError::Cancelled) => {
                    return ctx.notice.set(Some(
                        "The simulation was cancelled; the last result is unchanged.".into(),
                    ))
                }
                Err(e) => return ctx.fail(format!("The simulation could not run: {e}")),
            };
            let Some(curves) = SimCurves::from_packed(&packed) else {
                return ctx.fail(DAMAGED);
            };
            if let Some(s) = stopped {
                stop.set(s.sentence());
                ctx.fail(s.sentence());
            }
            let curves = Arc::new(curves);
            head.set(Playhead {
                t: 0.0,
                playing: false,
                ..head.get_untracked()
            });
            show(&curves, 0.0);
            finished.set(Some(Finished {
                csv: Arc::new(csv),
                curves,
                revision,
                kind,
            }));
            runs.update(|n| *n += 1);
        });
    };
    let play = move |()| match current() {
        Some(f) => {
            let curves = f.curves.clone();
            player::play(head, token, span(&*f.curves), move |t| show(&curves, t));
        }
        None => {
            ctx.fail("Simulate first: the design changed since the last run, or there was none.")
        }
    };
    let scrub_to = move |t: f64| {
        if let Some(f) = current() {
            show(&f.curves, player::seek(head, span(&*f.curves), t));
        }
    };
    let export = move || match current() {
        Some(f) => {
            if let Err(e) = browser::download("simulation.csv", &f.csv, "text/csv") {
                ctx.fail(e);
            }
        }
        None => ctx.fail("Simulate first."),
    };
    // The gains' rows, with default gains whenever the controller or the arm changes.
    let gain_rows = move || {
        let k = kind.get();
        // Not on a colour change: the gains typed stay.
        let _ = ctx.plan_revision.get();
        ctx.store.with_untracked(|s| {
            settings.update_value(|i| {
                i.kind = k;
                i.reset_gains(s.model(), s.q());
            });
            settings.with_value(|i| gains_html(i, &s.robot().links))
        })
    };
    let payload_fields = move || {
        let units = ctx.units.get();
        ctx.with_robot(|r| settings.with_value(|i| payload_html(r.payload.as_ref(), i, units)))
    };
    // The buttons, told apart by their data-action.
    let on_click = move |ev: web_sys::MouseEvent| {
        let Some((_, action)) = browser::action(&ev, SimulationAction::parse) else {
            return;
        };
        match action {
            SimulationAction::Simulate => simulate(),
            SimulationAction::Export => export(),
            SimulationAction::Cancel => worker::cancel(),
        }
    };
    // One handler for every input of the templates above, told apart by their data-field.
    let on_change = move |ev: web_sys::Event| {
        let Some((el, field)) = browser::target_with(&ev, "data-field") else {
            return;
        };
        let prop = |key: &str| browser::property(&el, key);
        let value = prop("value").as_string().unwrap_or_default();
        let index = el
            .get_attribute("data-index")
            .and_then(|i| i.parse::<usize>().ok())
            .unwrap_or(0);
        let field = match field.as_str() {
            "controller" => {
                return kind.set(ControllerKind::parse(&value).unwrap_or(ControllerKind::None))
            }
            "gravity" => {
                let on = prop("checked").as_bool().unwrap_or(false);
                return settings.update_value(|i| i.gravity_compensation = on);
            }
            "integrator" => {
                let adaptive = value == "adaptive";
                return settings.update_value(|i| {
                    i.integrator = if adaptive {
                        Integrator::Adaptive
                    } else {
                        Integrator::Rk4
                    }
                });
            }
            "payload" => {
                let units = ctx.units.get_untracked();
                if let Some(&f) = PayloadField::ALL.get(index) {
                    ctx.act(|s| s.set_payload_field(f, &value, units));
                }
                return;
            }
            "step" => SimField::Step,
            "duration" => SimField::Duration,
            "model_error" => SimField::ModelError,
            "kp" => SimField::Kp(index),
            "kd" => SimField::Kd(index),
            _ => return,
        };
        settings.update_value(|i| i.set(field, value));
    };
    let energy = move || {
        current()
            .filter(|f| f.kind == ControllerKind::None)
            .map(|f| {
                let (e0, e1, drift) = f.curves.energy;
                energy_text(e0, e1, drift)
            })
    };

    view! {
        <h2 id="simulation-heading">"Simulation"</h2>
        <div class="file-actions" on:click=on_click>
            <button data-action="simulate">"Simulate"</button>
            <button data-action="export">"Export simulation CSV"</button>
            {move || progress.get().map(|f| view! {
                <progress aria-label="Simulation progress" max="1" value=f></progress>
                <button data-action="cancel">"Cancel"</button>
            })}
        </div>
        <p class="sim-stop" data-testid="sim-stop" data-runs=move || runs.get() hidden=move || stop.with(String::is_empty)>{move || stop.get()}</p>
        <p class="sim-energy" data-testid="sim-energy" hidden=move || energy().is_none()>{energy}</p>
        {player::bar(&PLAYBACK, head, Signal::derive(move || current().map_or((0.0, 0.0), |f| span(&*f.curves))), Callback::new(play), Callback::new(scrub_to))}
        <div class="tplots">
            {Series::SIMULATED.into_iter().map(|s| {
                let source = Signal::derive(move || current().map(|f| f.curves as Arc<dyn Sampled>));
                time_plot(ctx, "", s, source, head, hover, Callback::new(scrub_to))
            }).collect_view()}
        </div>
        <p class="plot-hover" data-testid="sim-plot-hover">{move || hover.get()}</p>
        // The set-up after the run and its plots: those stay in sight beside the arm.
        <h3>"Controller and payload"</h3>
        <div class="sim-settings" on:change=on_change inner_html=settings.with_value(settings_html)></div>
        <table class="gains" aria-label="Gains" on:change=on_change inner_html=gain_rows></table>
        <fieldset class="payload" on:change=on_change inner_html=payload_fields></fieldset>
    }
}
