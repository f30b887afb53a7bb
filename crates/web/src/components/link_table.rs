//! The link table: one row per link, every DH cell (or, for a general design, every origin and
//! axis cell) editable, and the row actions. The rows and the headings are HTML templates rebuilt
//! when the design or the units change, with delegated events; the
//! selection and the error marks are set on the rows in place, so that focusing a cell (which
//! selects its link) never rebuilds the table under the caret.

use leptos::prelude::*;
use linklab_kin::robot::JointType;

use crate::actions::LinkAction;
use crate::browser;
use crate::ctx::Ctx;
use crate::markup::link_table::{headings_html, rows_html};
use crate::state::Field;

#[component]
pub fn LinkTable() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let sel = move || ctx.store.with(|s| s.selected());
    let paste = RwSignal::new(String::new());
    let body = NodeRef::<leptos::html::Tbody>::new();
    let rows = move || {
        let units = ctx.units.get();
        ctx.with_robot(|r| rows_html(&r.links, r.convention, units))
    };
    let headings = move || {
        let units = ctx.units.get();
        ctx.with_robot(|r| headings_html(r.convention, units))
    };
    let select = move |ev: web_sys::Event| {
        if let Some((_, i)) = browser::indexed_target(&ev, "data-link") {
            ctx.store.update(|s| s.select(i));
        }
    };
    let on_change = move |ev: web_sys::Event| {
        let Some((i, field, text)) = browser::row_edit(&ev, "data-link") else {
            return;
        };
        let units = ctx.units.get_untracked();
        match field.as_str() {
            "name" => ctx.act(|s| s.set_name(i, &text)),
            "joint" => {
                let j = if text == "prismatic" {
                    JointType::Prismatic
                } else {
                    JointType::Revolute
                };
                ctx.act(|s| s.set_joint_type(i, j));
            }
            k => {
                if let Some(f) = k.parse::<usize>().ok().and_then(|k| Field::ALL.get(k)) {
                    ctx.act(|s| s.set_field(i, *f, &text, units));
                }
            }
        }
    };
    // The row actions' buttons, told apart by their data-action, on the selected link.
    let on_action = move |ev: web_sys::MouseEvent| {
        let Some((_, action)) = browser::action(&ev, LinkAction::parse) else {
            return;
        };
        ctx.act(|s| {
            let i = s.selected();
            match action {
                LinkAction::Add => s.add_link(),
                LinkAction::Before => s.insert_link(i),
                LinkAction::After => s.insert_link(i + 1),
                LinkAction::Duplicate => s.duplicate_link(i),
                LinkAction::Up => s.move_link(i, -1),
                LinkAction::Down => s.move_link(i, 1),
                LinkAction::Delete => s.delete_link(i),
            }
        });
    };
    let view = view! {
        <div class="row-actions" role="toolbar" aria-label="Link actions" on:click=on_action>
            <button data-action="add">"Add link"</button>
            <button data-action="before">"Insert before"</button>
            <button data-action="after">"Insert after"</button>
            <button data-action="duplicate">"Duplicate"</button>
            <button data-action="up">"Move up"</button>
            <button data-action="down">"Move down"</button>
            <button data-action="delete">"Delete link"</button>
        </div>
        <div class="table-scroll">
            <table aria-label="Links" class="links">
                <caption>"Links"</caption>
                <thead>
                    <tr inner_html=headings></tr>
                </thead>
                <tbody node_ref=body inner_html=rows on:focusin=move |ev: web_sys::FocusEvent| select(ev.into()) on:click=move |ev: web_sys::MouseEvent| select(ev.into()) on:change=on_change></tbody>
            </table>
        </div>
        <p class="hint">"Selected: link " {move || sel() + 1} ". Type a value and press Enter; angles accept pi/2."</p>
        <details class="paste">
            <summary>"Paste a DH table"</summary>
            <textarea aria-label="DH table to paste" rows="5" placeholder="a\tα\td\tθ\t[R|P] — one row per link, or a header row naming the columns"
                prop:value=move || paste.get() on:input=move |ev| paste.set(event_target_value(&ev))></textarea>
            <button on:click=move |_| {
                let units = ctx.units.get_untracked();
                let text = paste.get_untracked();
                match crate::state::parse_dh_table(&text, units) {
                    Ok(links) => ctx.act(|s| s.replace_links(links)),
                    Err(e) => ctx.fail(e),
                }
            }>"Create links from table"</button>
        </details>
    };
    // The selected row and the cells the current error names, marked in place (after the rows
    // are rebuilt: this runs after the render effects).
    Effect::new(move |_| {
        let selected = sel();
        ctx.error.track();
        ctx.revision.track();
        ctx.units.track();
        let Some(tbody) = body.get() else {
            return;
        };
        browser::mark_selected_rows(&tbody, "data-link", selected);
        ctx.mark_fields(&tbody);
    });
    view
}
