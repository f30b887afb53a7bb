//! The app shell: one store in context, the toolbar, and the panels.

use leptos::either::Either;
use leptos::prelude::*;
use linklab_kin::api::ConvertTo;
use linklab_kin::presets::{self, PRESETS};
use linklab_kin::Convention;

use crate::browser::{self, LocalStorage};
use crate::components::library::{convert, install_drop_target};
use crate::components::messages::Messages;
use crate::components::workarea::WorkArea;
use crate::components::{joints::JointSliders, viewport::Viewport};
use crate::ctx::{Ctx, Overlay};
use crate::readout;
use crate::startup::{embedded_store, initial_store, Startup};
use crate::state::Store;
use crate::storage::{self, Stored};
use crate::units::Units;

/// The latest (ms after start) the panels are built when the 3D view has not drawn yet.
const PANELS_LATEST_MS: u64 = 2_000;
/// Milliseconds of quiet before the working copy is autosaved.
const AUTOSAVE_DELAY_MS: u64 = 300;

/// Mounts the app into the page body: the entry point of both builds.
pub fn start() {
    console_error_panic_hook::set_once();
    browser::mark("linklab-start");
    if browser::webgl2_requested() {
        mount();
    } else {
        // The WebGPU device's request first (the WebGL2 build has none to make), then the page,
        // which is built while the device is on its way.
        wasm_bindgen_futures::spawn_local(async {
            linklab_render::web::prefetch_webgpu().await;
            mount();
        });
    }
}

fn mount() {
    leptos::mount::mount_to_body(App);
    browser::mark("linklab-mounted");
}

/// Draws the working design's meshes as last kept (IndexedDB), where its visuals name them.
fn restore_meshes(ctx: Ctx) {
    if !ctx.store.with_untracked(|s| s.robot().has_mesh_visuals()) {
        return;
    }
    leptos::task::spawn_local(async move {
        match crate::mesh_store::load(crate::mesh_store::WORKING).await {
            Ok(meshes) if ctx.store.with_untracked(|s| meshes.serve(s.robot())) => {
                ctx.meshes.set(std::sync::Arc::new(meshes))
            }
            Ok(_) => {}
            Err(e) => ctx.notice.set(Some(format!(
                "The design's meshes could not be read back ({e}): its links are drawn as LinkLab's solids; import the URDF with its meshes again to see them."
            ))),
        }
    });
}

/// The whole app; or, embedded (`?embed=1`, see [`browser::embed_requested`]), only the 3D view
/// and the joint sliders, filling the frame, keeping nothing in storage.
#[component]
pub fn App() -> impl IntoView {
    let embed = browser::embed_requested();
    let Startup {
        store,
        notice,
        error,
    } = if embed {
        embedded_store(&browser::fragment())
    } else {
        initial_store(
            &browser::fragment(),
            &mut LocalStorage::open(),
            browser::now_ms(),
        )
    };
    let mut store = store;
    store.set_tab(browser::requested_tab().unwrap_or_default());
    let store = RwSignal::new(store);
    let revision = Memo::new(move |_| store.with(Store::revision));
    let plan_revision = Memo::new(move |_| store.with(Store::plan_revision));
    let tab = Memo::new(move |_| store.with(Store::tab));
    let kin = Memo::new(move |_| store.with(readout::compute));
    let ctx = Ctx {
        store,
        units: RwSignal::new(Units::default()),
        error: RwSignal::new(None),
        notice: RwSignal::new(notice),
        overlay: RwSignal::new(Overlay::default()),
        revision,
        plan_revision,
        kin,
        first_frame_shown: RwSignal::new(false),
        plan: RwSignal::new(None),
        cloud: RwSignal::new(None),
        meshes: RwSignal::new(Default::default()),
        tab,
        skeleton: RwSignal::new(false),
        cloud_limit: RwSignal::new(None),
    };
    // The panels wait for the view's first frame, but never longer than this.
    set_timeout(
        move || {
            if !ctx.first_frame_shown.get_untracked() {
                ctx.first_frame_shown.set(true)
            }
        },
        std::time::Duration::from_millis(PANELS_LATEST_MS),
    );
    if let Some(e) = error {
        ctx.fail(e);
    }
    provide_context(ctx);
    if !embed {
        install_drop_target(ctx);
        autosave(ctx);
        restore_meshes(ctx);
    }

    // The panels around the view, once its first frame is on the screen: mounted into the layout
    // once (so that no code is built to rebuild them), owned by the app, not by the effect that
    // notices the frame (whose next run would dispose of them).
    let layout = NodeRef::<leptos::html::Main>::new();
    let app_owner = Owner::current();
    let mounted = StoredValue::new(false);
    Effect::new(move |_| {
        if !ctx.first_frame_shown.get() || mounted.get_value() {
            return;
        }
        let Some(main) = layout.get_untracked() else {
            return;
        };
        mounted.set_value(true);
        let mount = move || {
            leptos::mount::mount_to(main, move || {
                provide_context(ctx);
                view! { <Panels embed /> }
            })
            .forget()
        };
        match &app_owner {
            Some(owner) => owner.with(mount),
            None => mount(),
        }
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

    let toolbar = move || {
        view! {
        <header class="toolbar">
            <h1>"LinkLab"</h1>
            <label>
                "Preset "
                <select aria-label="Preset" on:change=move |ev| {
                    let key = event_target_value(&ev);
                    if let Some(r) = presets::robot(&key) {
                        ctx.act(|s| s.replace(r, None));
                    }
                }>
                    <option value="" selected>"Load a preset…"</option>
                    {PRESETS.iter().map(|p| view! { <option value=p.key>{p.label}</option> }).collect_view()}
                </select>
            </label>
            <label>
                "DH "
                <select aria-label="DH convention"
                    prop:value=move || match ctx.with_robot(|r| r.convention) {
                        Convention::Standard => "standard",
                        Convention::Modified => "modified",
                        Convention::General => "general",
                    }
                    on:change=move |ev| {
                        let general = ctx.with_robot(|r| r.convention) == Convention::General;
                        match event_target_value(&ev).as_str() {
                            // Another form of the same arm: converted (in the compute worker).
                            "general" => convert(ctx, ConvertTo::General),
                            _ if general => convert(ctx, ConvertTo::Dh),
                            // Another reading of the same DH table.
                            "modified" => ctx.act(|s| s.set_convention(Convention::Modified)),
                            _ => ctx.act(|s| s.set_convention(Convention::Standard)),
                        }
                    }>
                    <option value="standard">"standard"</option>
                    <option value="modified">"modified"</option>
                    <option value="general">"general (origin, axis)"</option>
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
        }
    };
    view! {
        {(!embed).then(toolbar)}
        // In the work area where there is one: a message never resizes the 3D view.
        {embed.then(|| view! { <Messages /> })}
        <main class=if embed { "layout embed" } else { "layout" } node_ref=layout>
            <section class="panel view-panel">
                <Viewport />
            </section>
        </main>
    }
}

/// Autosaves the working copy after the first change made in this tab (opening a link alone
/// saves nothing), once edits pause for [`AUTOSAVE_DELAY_MS`].
fn autosave(ctx: Ctx) {
    let store = ctx.store;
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
                    ctx.fail(e);
                }
            },
            std::time::Duration::from_millis(AUTOSAVE_DELAY_MS),
        )
        .ok();
        pending.set_value(handle);
    });
}

/// The work area beside the view (its tabs and the split); or, `embed`ded, the joint sliders
/// only.
#[component]
fn Panels(embed: bool) -> impl IntoView {
    if embed {
        return Either::Left(view! {
            <section class="panel sliders-panel">
                <JointSliders />
            </section>
        });
    }
    Either::Right(view! { <WorkArea /> })
}
