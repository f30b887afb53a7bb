//! A planned trajectory as the trajectory and program panels show it: the playback bar, the four
//! time plots (joint position, velocity, acceleration, torque) with the playback cursor, and the
//! value under the pointer. One copy of the code for both panels.

use std::sync::Arc;

use leptos::prelude::*;
use linklab_kin::trajectory::plan::PlannedTrajectory;

use crate::components::player::{self, BarLabels};
use crate::components::time_plot::{span, time_plot, Sampled, Series};
use crate::ctx::Ctx;
use crate::playback::Playhead;

/// The bar and plots of `plan` (the first `plotted` plots drawn, so a panel can draw them a task
/// at a time); plot titles after `prefix`; the hover readout tagged `hover_testid`.
#[allow(clippy::too_many_arguments)]
pub fn plan_view(
    ctx: Ctx,
    labels: &'static BarLabels,
    prefix: &'static str,
    hover_testid: &'static str,
    head: RwSignal<Playhead>,
    plan: Signal<Option<Arc<PlannedTrajectory>>>,
    plotted: Signal<usize>,
    on_play: Callback<()>,
    scrub_to: Callback<f64>,
) -> impl IntoView {
    let hover = RwSignal::new(String::new());
    let span_of = Signal::derive(move || plan.get().map_or((0.0, 0.0), |p| span(&*p)));
    view! {
        {player::bar(labels, head, span_of, on_play, scrub_to)}
        <div class="tplots">
            {Series::PLANNED.into_iter().enumerate().map(|(i, s)| {
                let shown = Signal::derive(move || plan.get().filter(|_| plotted.get() > i).map(|p| p as Arc<dyn Sampled>));
                time_plot(ctx, prefix, s, shown, head, hover, scrub_to)
            }).collect_view()}
        </div>
        <p class="plot-hover" data-testid=hover_testid>{move || hover.get()}</p>
    }
}
