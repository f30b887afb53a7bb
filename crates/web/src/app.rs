//! The app shell: one store in context, the toolbar, and the panels.

use leptos::prelude::*;
use linklab_kin::presets::{self, PRESETS};
use linklab_kin::{share, Convention};

use crate::browser::{self, LocalStorage};
use crate::components::library::{install_drop_target, Library};
use crate::components::motion::Motion;
use crate::components::properties::LinkProperties;
use crate::components::{
    joints::JointSliders, link_table::LinkTable, matrices::Matrices, viewport::Viewport,
};
use crate::readout::{self, Readout};
use crate::state::Store;
use crate::storage::{self, KeyValue, Stored};
use crate::units::Units;

/// What the viewport draws on top of the arm: the IK target and a planned move.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Overlay {
    pub target: Option<linklab_kin::Pose>,
    /// End-effector path of the planned move (world, m).
    pub path: Vec<[f64; 3]>,
    /// Way-points of the planned move (world, m).
    pub waypoints: Vec<[f64; 3]>,
}

/// Everything the components share, provided through context.
#[derive(Clone, Copy)]
pub struct Ctx {
    pub store: RwSignal<Store>,
    pub units: RwSignal<Units>,
    /// The last error, shown where it happened (`None` when all is well).
    pub error: RwSignal<Option<String>>,
    /// The last piece of good news or advice (saved, copied, opened a shared link…).
    pub notice: RwSignal<Option<String>>,
    /// The design (changes only on edits, not on slider moves).
    pub robot: Memo<linklab_kin::Robot>,
    pub overlay: RwSignal<Overlay>,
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

/// Where the design at start-up comes from: a shared link, the autosaved working copy, or the
/// default preset. Returns the store and what to tell the user.
fn initial_store() -> (Store, Option<String>, Option<String>) {
    let default = || {
        Store::new(presets::robot(DEFAULT_PRESET).unwrap_or_else(|| PRESETS[0].robot()))
            .expect("presets are valid (checked by tests)")
    };
    let mut error = None;
    let fragment = browser::fragment();
    if let Some(code) = fragment.strip_prefix("d=") {
        match share::decode(code).and_then(|s| {
            Store::with_joints(s.robot.clone(), s.q.unwrap_or_else(|| s.robot.q_home()))
        }) {
            Ok(store) => {
                let notice = format!("Opened a shared design, “{}”. It is not in your library: Save design to keep it.", store.robot().name);
                return (store, Some(notice), None);
            }
            Err(e) => {
                error = Some(format!(
                    "The shared link could not be opened, so nothing was loaded from it:\n{e}"
                ))
            }
        }
    }
    let mut kv = LocalStorage::open();
    match storage::load_working(&kv) {
        Some(Ok(s)) => match Store::with_joints(s.robot, s.q) {
            Ok(store) => (store, None, error),
            Err(e) => (default(), None, Some(format!("The autosaved design is invalid ({e}); starting from the {DEFAULT_PRESET} preset."))),
        },
        Some(Err(e)) => {
            // Keep the damaged copy under its own key before autosave replaces the working copy.
            let raw = kv.get(storage::WORKING_KEY).unwrap_or_default();
            let rescue = format!("linklab.v1.rescued.{}", browser::now_ms() as u64);
            let kept = kv.set(&rescue, &raw).is_ok();
            let where_ = if kept { format!("it was kept as {rescue}") } else { "it could not be copied aside".to_string() };
            (default(), None, Some(format!("The autosaved design was corrupted ({e}); {where_}. Starting from the {DEFAULT_PRESET} preset.")))
        }
        None => (default(), None, error),
    }
}

/// Milliseconds of quiet before the working copy is autosaved.
const AUTOSAVE_DELAY_MS: u64 = 300;

/// Mounts the app into the page body: the entry point of both builds.
pub fn start() {
    console_error_panic_hook::set_once();
    leptos::mount::mount_to_body(App);
}

#[component]
pub fn App() -> impl IntoView {
    let (store, notice, error) = initial_store();
    let store = RwSignal::new(store);
    let robot = Memo::new(move |_| store.with(|s| s.robot().clone()));
    let kin = Memo::new(move |_| store.with(readout::compute));
    let ctx = Ctx {
        store,
        units: RwSignal::new(Units::default()),
        error: RwSignal::new(error),
        notice: RwSignal::new(notice),
        overlay: RwSignal::new(Overlay::default()),
        robot,
        kin,
    };
    provide_context(ctx);
    install_drop_target(ctx);

    // Autosave after the first change made in this tab (opening a link alone saves nothing).
    let pending = StoredValue::new(None::<TimeoutHandle>);
    Effect::new(move |first: Option<()>| {
        store.track();
        if first.is_none() {
            return;
        }
        if let Some(h) = pending.get_value() {
            h.clear();
        }
        let handle = set_timeout_with_handle(
            move || {
                let s = store.with_untracked(|s| Stored {
                    robot: s.robot().clone(),
                    q: s.q().to_vec(),
                });
                if let Err(e) =
                    storage::save_working(&mut LocalStorage::open(), &s, browser::now_ms())
                {
                    ctx.error.set(Some(e));
                }
            },
            std::time::Duration::from_millis(AUTOSAVE_DELAY_MS),
        )
        .ok();
        pending.set_value(handle);
    });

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
                <input type="checkbox" on:change=move |ev| {
                    let on = event_target_checked(&ev);
                    if let Some(root) = web_sys::window().and_then(|w| w.document()).and_then(|d| d.document_element()) {
                        let _ = root.class_list().toggle_with_force("large-text", on);
                    }
                } />
                " large text"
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
        <p class="notice" role="status" hidden=move || ctx.notice.with(Option::is_none)>
            {move || ctx.notice.get().unwrap_or_default()}
        </p>
        <main class="layout">
            <section class="panel table-panel">
                <LinkTable />
                <LinkProperties />
            </section>
            <section class="panel view-panel">
                <Viewport />
            </section>
            <section class="panel side-panel">
                <JointSliders />
                <Matrices />
                <Motion />
                <Library />
            </section>
        </main>
    }
}
