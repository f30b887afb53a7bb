//! The playback loop shared by the trajectory and simulation panels: animation frames advance a
//! [`Playhead`] through a span of samples at its speed and show each time.

use std::rc::Rc;

use leptos::prelude::*;

use crate::ctx::Ctx;
use crate::playback::{sample_index, Playhead};

/// Milliseconds since the page started.
fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map_or(0.0, |p| p.now())
}

/// Puts the arm at the joint values `q` (one row per time in `times`, s) shown at time `t_s`:
/// the last sample at or before it.
pub fn show_joints(ctx: Ctx, times: &[f64], q: &[Vec<f64>], t_s: f64) {
    if let Some(row) = q.get(sample_index(times, t_s)) {
        let row = row.clone();
        ctx.store.update(|s| s.set_joints(&row));
    }
}

/// Stops playback at `t_s` (s) within `t0..=t1`; returns the time it stopped at.
pub fn seek(head: RwSignal<Playhead>, (t0, t1): (f64, f64), t_s: f64) -> f64 {
    let t = t_s.clamp(t0, t1);
    head.update(|h| {
        h.t = t;
        h.playing = false;
    });
    t
}

/// Plays from the playhead (from the start if it is at the end) over `t0..=t1` (s), calling
/// `show(t)` each frame until paused, stopped or replaced by a later `play` on the same `token`.
pub fn play(
    head: RwSignal<Playhead>,
    token: StoredValue<u32>,
    (t0, t1): (f64, f64),
    show: impl Fn(f64) + 'static,
) {
    head.update(|h| {
        if h.t >= t1 {
            h.t = t0;
        }
        h.playing = true;
    });
    let mine = token.get_value().wrapping_add(1);
    token.set_value(mine);
    frame(head, token, mine, (t0, t1), Rc::new(show), now_ms());
}

fn frame(
    head: RwSignal<Playhead>,
    token: StoredValue<u32>,
    mine: u32,
    span: (f64, f64),
    show: Rc<dyn Fn(f64)>,
    last_ms: f64,
) {
    request_animation_frame(move || {
        if token.get_value() != mine {
            return;
        }
        let now = now_ms();
        let mut h = head.get_untracked();
        if !h.playing {
            return;
        }
        h.advance((now - last_ms) / 1000.0, span.0, span.1);
        head.set(h);
        show(h.t);
        if h.playing {
            frame(head, token, mine, span, show, now);
        }
    });
}

/// The names a playback bar's controls go by.
pub struct BarLabels {
    /// The group's label.
    pub group: &'static str,
    pub play: &'static str,
    pub pause: &'static str,
    /// The time slider.
    pub time: &'static str,
    /// The `data-testid` of the time readout.
    pub time_testid: &'static str,
    pub speed: &'static str,
    pub looping: &'static str,
}

/// A playback bar: play, pause, a time slider over `span` (s), the time, the speed and looping.
/// Type-erased arguments, so that every bar shares one copy of this code.
pub fn bar(
    labels: &'static BarLabels,
    head: RwSignal<Playhead>,
    span: Signal<(f64, f64)>,
    on_play: Callback<()>,
    scrub_to: Callback<f64>,
) -> impl IntoView {
    use crate::playback::SPEEDS;
    use crate::units::format_number;
    view! {
        <div class="playback" role="group" aria-label=labels.group>
            <button on:click=move |_| on_play.run(())>{labels.play}</button>
            <button on:click=move |_| head.update(|h| h.playing = false)>{labels.pause}</button>
            <input type="range" aria-label=labels.time step="any"
                min=move || span.get().0
                max=move || span.get().1
                prop:value=move || head.get().t
                on:input=move |ev| { if let Ok(t) = event_target_value(&ev).parse::<f64>() { scrub_to.run(t); } } />
            <output data-testid=labels.time_testid>{move || format!("{} s", format_number(head.get().t))}</output>
            <label>"Speed "
                <select aria-label=labels.speed on:change=move |ev| { if let Ok(v) = event_target_value(&ev).parse::<f64>() { head.update(|h| h.speed = v); } }>
                    {SPEEDS.iter().map(|&v| view! { <option value=v.to_string() selected=v == 1.0>{format!("{v}×")}</option> }).collect_view()}
                </select>
            </label>
            <label><input type="checkbox" aria-label=labels.looping prop:checked=move || head.get().looping
                on:change=move |ev| head.update(|h| h.looping = event_target_checked(&ev)) />" Loop"</label>
        </div>
    }
}
