//! Keyboard jogging ("Jog"): the arrow keys (and Page Up / Page Down) step the selected joint, or
//! the tool along and about the axes of the base or the tool frame ("Jog mode"), by the steps
//! set here. A step stops at a joint limit or near a singularity and says why; each burst of key
//! presses is one Undo step. The keys are listed under "Keys".

use leptos::prelude::*;

use crate::browser;
use crate::ctx::Ctx;
use crate::state::{JogMode, JogSteps};

/// Key presses further apart than this (ms) start a new Undo step.
const BURST_GAP_MS: f64 = 700.0;

/// What a key does in `mode`: step `(axis, sign)` — the selected joint (axis 0), or the tool
/// along (0–2) or, with Shift, about (3–5) x, y, z — or select a joint (`Err(index)`).
fn action(mode: JogMode, key: &str, shift: bool) -> Option<Result<(usize, f64), usize>> {
    if mode == JogMode::Joint {
        return match key {
            "ArrowRight" | "ArrowUp" => Some(Ok((0, 1.0))),
            "ArrowLeft" | "ArrowDown" => Some(Ok((0, -1.0))),
            k => {
                let d = k.parse::<usize>().ok().filter(|d| (1..=9).contains(d))?;
                Some(Err(d - 1))
            }
        };
    }
    let (axis, sign) = match key {
        "ArrowRight" => (0, 1.0),
        "ArrowLeft" => (0, -1.0),
        "ArrowUp" => (1, 1.0),
        "ArrowDown" => (1, -1.0),
        "PageUp" => (2, 1.0),
        "PageDown" => (2, -1.0),
        _ => return None,
    };
    Some(Ok((axis + if shift { 3 } else { 0 }, sign)))
}

#[component]
pub fn Jog() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let mode = RwSignal::new(JogMode::Joint);
    let steps = StoredValue::new(JogSteps::default());
    let last_ms = StoredValue::new(f64::NEG_INFINITY);
    let _keys = window_event_listener(leptos::ev::keydown, move |ev| {
        let typing = ev
            .target()
            .and_then(|t| wasm_bindgen::JsCast::dyn_into::<web_sys::Element>(t).ok())
            .is_some_and(|e| matches!(e.tag_name().as_str(), "INPUT" | "TEXTAREA" | "SELECT"));
        if typing || ev.ctrl_key() || ev.meta_key() || ev.alt_key() {
            return;
        }
        let m = mode.get_untracked();
        let Some(act) = action(m, &ev.key(), ev.shift_key()) else {
            return;
        };
        ev.prevent_default();
        let (axis, sign) = match act {
            Err(joint) => return ctx.store.update(|s| s.select(joint)),
            Ok(a) => a,
        };
        let now = browser::now_ms();
        let burst_start = now - last_ms.get_value() > BURST_GAP_MS;
        last_ms.set_value(now);
        let step = steps.get_value();
        let mut result = Ok(());
        ctx.store.update(|s| {
            let q_before = s.q().to_vec();
            result = match m {
                JogMode::Joint => s.jog_joint(s.selected(), sign, step),
                _ => s.jog_tool(m, axis, sign, step),
            };
            if burst_start {
                s.record_pose(q_before);
            }
        });
        match result {
            Ok(()) => ctx.error.set(None),
            Err(message) => {
                if burst_start {
                    last_ms.set_value(f64::NEG_INFINITY);
                }
                ctx.fail(message)
            }
        }
    });
    // The controls' changes, told apart by their data-field.
    let on_change = move |ev: web_sys::Event| {
        let Some((el, field)) = browser::target_with(&ev, "data-field") else {
            return;
        };
        let value = browser::property(&el, "value")
            .as_string()
            .unwrap_or_default();
        if field == "mode" {
            if let Some(m) = JogMode::ALL.into_iter().find(|m| m.key() == value) {
                mode.set(m);
            }
            return;
        }
        match value.trim().parse::<f64>() {
            Ok(v) if v > 0.0 && v.is_finite() => steps.update_value(|s| {
                if field == "angle" {
                    s.angle_rad = v.to_radians();
                } else {
                    s.length_m = v / 1000.0;
                }
            }),
            _ => ctx.fail("Jog step: enter a number more than 0"),
        }
    };
    view! {
        <h3>"Jog"</h3>
        <div on:change=on_change inner_html=CONTROLS_HTML></div>
    }
}

/// The jog controls and the "Keys" help (changes delegated by data-field).
const CONTROLS_HTML: &str = r#"<div class="file-actions"><label>Jog mode <select aria-label="Jog mode" data-field="mode"><option value="joint">joints</option><option value="base">tool, base frame</option><option value="tool">tool, tool frame</option></select></label> <label>angle step (°) <input type="number" class="short" min="0" step="any" value="1" aria-label="Jog angle step (°)" data-field="angle"></label> <label>length step (mm) <input type="number" class="short" min="0" step="any" value="5" aria-label="Jog length step (mm)" data-field="length"></label></div><details class="keys"><summary>Keys</summary><ul><li>Joints: 1–9 select a joint; → or ↑ steps it forward, ← or ↓ back.</li><li>Tool: → ← along x, ↑ ↓ along y, Page Up / Page Down along z; with Shift, turns about x, y, z (roll, pitch, yaw), in the base or the tool frame.</li><li>A step stops at a joint limit or near a singularity and says why; each burst of presses is one Undo step (Ctrl+Z).</li><li>Keys act when no text field has the focus.</li></ul></details>"#;
