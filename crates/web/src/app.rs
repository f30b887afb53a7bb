//! The app shell: one store in context, the toolbar, and the panels.

use leptos::prelude::*;
use linklab_kin::presets::{self, PRESETS};
use linklab_kin::Convention;

use crate::components::{joints::JointSliders, link_table::LinkTable, matrices::Matrices, viewport::Viewport};
use crate::readout::{self, Readout};
use crate::state::Store;
use crate::units::Units;

/// Everything the components share, provided through context.
#[derive(Clone, Copy)]
pub struct Ctx {
    pub store: RwSignal<Store>,
    pub units: RwSignal<Units>,
    /// The last error, shown where it happened (`None` when all is well).
    pub error: RwSignal<Option<String>>,
    /// The design (changes only on edits, not on slider moves).
    pub robot: Memo<linklab_kin::Robot>,
    /// Frames, tool pose and matrices for the current joint values.
    pub kin: Memo<(Readout, Vec<linklab_kin::Pose>, linklab_kin::Pose)>,
}

impl Ctx {
    /// Runs a fallible store action, showing its error (or clearing the last one).
    pub fn act(&self, f: impl FnOnce(&mut Store) -> Result<(), String>) {
        let mut result = Ok(());
        self.store.update(|s| result = f(s));
        self.error.set(result.err());
    }
}

pub const DEFAULT_PRESET: &str = "puma560";

#[component]
pub fn App() -> impl IntoView {
    let robot = presets::robot(DEFAULT_PRESET).unwrap_or_else(|| PRESETS[0].robot());
    let store = RwSignal::new(Store::new(robot).expect("presets are valid (checked by tests)"));
    let robot = Memo::new(move |_| store.with(|s| s.robot().clone()));
    let kin = Memo::new(move |_| store.with(readout::compute));
    let ctx = Ctx { store, units: RwSignal::new(Units::default()), error: RwSignal::new(None), robot, kin };
    provide_context(ctx);

    // Ctrl+Z / Ctrl+Shift+Z (and Ctrl+Y) anywhere but in a text field.
    let _keys = window_event_listener(leptos::ev::keydown, move |ev| {
        let typing = ev
            .target()
            .and_then(|t| wasm_bindgen::JsCast::dyn_into::<web_sys::Element>(t).ok())
            .map(|e| matches!(e.tag_name().as_str(), "INPUT" | "TEXTAREA" | "SELECT"))
            .unwrap_or(false);
        if typing || !(ev.ctrl_key() || ev.meta_key()) {
            return;
        }
        match ev.key().as_str() {
            "z" | "Z" if ev.shift_key() => store.update(Store::redo),
            "z" | "Z" => store.update(Store::undo),
            "y" | "Y" => store.update(Store::redo),
            _ => return,
        }
        ev.prevent_default();
    });

    view! {
        <header class="toolbar">
            <h1>"LinkLab"</h1>
            <label>
                "Preset "
                <select aria-label="Preset" on:change=move |ev| {
                    let key = event_target_value(&ev);
                    if let Some(r) = presets::robot(&key) {
                        ctx.act(|s| s.replace(r, None).map_err(|e| e.to_string()));
                    }
                }>
                    <option value="" selected>"Load a preset…"</option>
                    {PRESETS.iter().map(|p| view! { <option value=p.key>{p.label}</option> }).collect_view()}
                </select>
            </label>
            <label>
                "DH "
                <select aria-label="DH convention"
                    prop:value=move || if robot.with(|r| r.convention) == Convention::Modified { "modified" } else { "standard" }
                    on:change=move |ev| {
                        let c = if event_target_value(&ev) == "modified" { Convention::Modified } else { Convention::Standard };
                        ctx.act(|s| s.set_convention(c));
                    }>
                    <option value="standard">"standard"</option>
                    <option value="modified">"modified"</option>
                </select>
            </label>
            <button on:click=move |_| store.update(Store::undo) prop:disabled=move || !store.with(Store::can_undo)>"Undo"</button>
            <button on:click=move |_| store.update(Store::redo) prop:disabled=move || !store.with(Store::can_redo)>"Redo"</button>
            <label>
                <input type="checkbox" prop:checked=move || ctx.units.get().degrees
                    on:change=move |ev| ctx.units.update(|u| u.degrees = event_target_checked(&ev)) />
                " degrees"
            </label>
            <label>
                <input type="checkbox" prop:checked=move || ctx.units.get().millimetres
                    on:change=move |ev| ctx.units.update(|u| u.millimetres = event_target_checked(&ev)) />
                " mm"
            </label>
        </header>
        <p class="error" role="alert" hidden=move || ctx.error.with(Option::is_none)>
            {move || ctx.error.get().unwrap_or_default()}
        </p>
        <main class="layout">
            <section class="panel table-panel">
                <LinkTable />
            </section>
            <section class="panel view-panel">
                <Viewport />
            </section>
            <section class="panel side-panel">
                <JointSliders />
                <Matrices />
            </section>
        </main>
    }
}
