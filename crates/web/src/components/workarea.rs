//! The work area beside the 3D view: seven tabs ([`crate::tabs::Tab`]; WAI-ARIA tabs: arrow
//! keys, Home and End on the tab list, Alt+1 … Alt+7 anywhere), the open one in the address,
//! and the splitter between the view and the work area (dragged, or moved with the arrow keys;
//! remembered in localStorage).

use leptos::prelude::*;
use wasm_bindgen::JsCast;

use crate::browser::{self, LocalStorage};
use crate::components::jog::Jog;
use crate::components::joints::JointSliders;
use crate::components::library::Library;
use crate::components::link_table::LinkTable;
use crate::components::matrices::Matrices;
use crate::components::messages::Messages;
use crate::components::motion::Motion;
use crate::components::objects::Objects;
use crate::components::program::Program;
use crate::components::properties::LinkProperties;
use crate::components::simulation::Simulation;
use crate::components::trajectory::Trajectory;
use crate::components::workspace::Workspace;
use crate::ctx::Ctx;
use crate::storage::KeyValue;
use crate::tabs::{clamp_split, split_after_key, split_from_storage, Tab, SPLIT_MAX, SPLIT_MIN};

/// Where the split is remembered.
const SPLIT_KEY: &str = "linklab.split";

/// Puts the split on the page (the `--view-share` the layout reads).
fn apply_split(share: f64) {
    if let Some(root) = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.document_element())
        .and_then(|e| e.dyn_into::<web_sys::HtmlElement>().ok())
    {
        let _ = root
            .style()
            .set_property("--view-share", &format!("{:.2}%", 100.0 * share));
    }
}

/// Whether the layout puts the view above the work area (a narrow window).
fn stacked() -> bool {
    web_sys::window()
        .and_then(|w| w.match_media("(max-width: 900px)").ok().flatten())
        .is_some_and(|m| m.matches())
}

#[component]
pub fn WorkArea() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let tab = ctx.tab;
    let split = RwSignal::new(split_from_storage(
        LocalStorage::open().get(SPLIT_KEY).as_deref(),
    ));
    Effect::new(move |_| apply_split(split.get()));
    let set_split = move |share: f64| {
        let share = clamp_split(share);
        split.set(share);
        let _ = LocalStorage::open().set(SPLIT_KEY, &format!("{share:.3}"));
    };
    // The open tab in the address (not on the first run: the address already says it, or
    // says nothing and the default is meant).
    Effect::new(move |first: Option<()>| {
        let t = tab.get();
        if first.is_some() {
            browser::show_tab_in_address(t);
        }
    });
    // The open tab shown: one effect for all the tabs and panels (the tab is store state, and
    // the store changes with every joint move: one subscriber, not three per tab).
    Effect::new(move |_| show_tab(tab.get()));
    // Alt+1 … Alt+7 anywhere.
    let keys = window_event_listener(leptos::ev::keydown, move |ev| {
        if !ev.alt_key() || ev.ctrl_key() || ev.meta_key() {
            return;
        }
        // The digit key whatever the layout (Alt+digit types a symbol on some keyboards).
        let digit = ev.code().strip_prefix("Digit").map(str::to_string);
        if let Some(t) = digit.as_deref().and_then(Tab::of_digit) {
            ev.prevent_default();
            open_tab(ctx, t);
        }
    });
    on_cleanup(move || keys.remove());

    let on_tab_key = move |ev: web_sys::KeyboardEvent| {
        if let Some(t) = tab.get_untracked().after_key(&ev.key()) {
            ev.prevent_default();
            open_tab(ctx, t);
        }
    };
    let on_splitter_key = move |ev: web_sys::KeyboardEvent| {
        if let Some(share) = split_after_key(split.get_untracked(), &ev.key()) {
            ev.prevent_default();
            set_split(share);
        }
    };
    // A drag of the splitter: the share is where the pointer is, of the layout's width (or
    // height, stacked).
    let dragging = StoredValue::new(false);
    let on_down = move |ev: web_sys::PointerEvent| {
        if let Some(el) = ev
            .target()
            .and_then(|t| t.dyn_into::<web_sys::Element>().ok())
        {
            let _ = el.set_pointer_capture(ev.pointer_id());
        }
        dragging.set_value(true);
        ev.prevent_default();
    };
    let on_move = move |ev: web_sys::PointerEvent| {
        if !dragging.get_value() {
            return;
        }
        let Some(layout) = web_sys::window()
            .and_then(|w| w.document())
            .and_then(|d| d.query_selector("main.layout").ok().flatten())
        else {
            return;
        };
        let r = layout.get_bounding_client_rect();
        let share = if stacked() {
            (ev.client_y() as f64 - r.top()) / r.height().max(1.0)
        } else {
            (ev.client_x() as f64 - r.left()) / r.width().max(1.0)
        };
        set_split(share);
    };
    let on_up = move |_| dragging.set_value(false);

    let panel = move |t: Tab| {
        let content = match t {
            Tab::Design => view! { <LinkTable /><LinkProperties /> }.into_any(),
            Tab::Joints => view! { <JointSliders /><Jog /><Matrices /><Motion /> }.into_any(),
            Tab::Trajectory => view! { <Trajectory /> }.into_any(),
            Tab::Program => view! { <Program /><Objects /> }.into_any(),
            Tab::Simulation => view! { <Simulation /> }.into_any(),
            Tab::Workspace => view! { <Workspace /> }.into_any(),
            Tab::Files => view! { <Library /> }.into_any(),
        };
        view! {
            <div class=format!("tabpanel {}-panel", t.key()) role="tabpanel" id=format!("panel-{}", t.key())
                aria-labelledby=format!("tab-{}", t.key()) tabindex="0" hidden=tab.get_untracked() != t>
                {content}
            </div>
        }
    };

    view! {
        <div class="splitter" role="separator" tabindex="0" aria-label="Resize the 3D view"
            aria-orientation=move || if stacked() { "horizontal" } else { "vertical" }
            aria-valuemin=format!("{:.0}", 100.0 * SPLIT_MIN) aria-valuemax=format!("{:.0}", 100.0 * SPLIT_MAX)
            aria-valuenow=move || format!("{:.0}", 100.0 * split.get())
            on:keydown=on_splitter_key on:pointerdown=on_down on:pointermove=on_move
            on:pointerup=on_up on:pointercancel=on_up></div>
        <section class="panel workarea">
            <Messages />
            <div class="tabs" role="tablist" aria-label="Tools" on:keydown=on_tab_key>
                {Tab::ALL.into_iter().enumerate().map(|(i, t)| view! {
                    <button role="tab" id=format!("tab-{}", t.key()) aria-controls=format!("panel-{}", t.key())
                        aria-selected=if tab.get_untracked() == t { "true" } else { "false" }
                        tabindex=if tab.get_untracked() == t { "0" } else { "-1" }
                        title=format!("Alt+{}", i + 1)
                        on:click=move |_| ctx.open_tab(t)>{t.label()}</button>
                }).collect_view()}
            </div>
            {Tab::ALL.into_iter().map(panel).collect_view()}
        </section>
    }
}

/// Marks tab `open` selected (and the only one in the tab order) and shows its panel alone.
fn show_tab(open: Tab) {
    let Some(document) = web_sys::window().and_then(|w| w.document()) else {
        return;
    };
    for t in Tab::ALL {
        let shown = t == open;
        if let Some(button) = document.get_element_by_id(&format!("tab-{}", t.key())) {
            let _ = button.set_attribute("aria-selected", if shown { "true" } else { "false" });
            let _ = button.set_attribute("tabindex", if shown { "0" } else { "-1" });
        }
        if let Some(panel) = document
            .get_element_by_id(&format!("panel-{}", t.key()))
            .and_then(|e| e.dyn_into::<web_sys::HtmlElement>().ok())
        {
            panel.set_hidden(!shown);
        }
    }
}

/// Opens tab `t` and moves the focus to it (as the keyboard on a tab list does).
fn open_tab(ctx: Ctx, t: Tab) {
    ctx.open_tab(t);
    if let Some(el) = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.get_element_by_id(&format!("tab-{}", t.key())))
        .and_then(|e| e.dyn_into::<web_sys::HtmlElement>().ok())
    {
        let _ = el.focus();
    }
}
