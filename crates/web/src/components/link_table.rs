//! The link table: one row per link, every DH cell (or, for a general design, every origin and
//! axis cell) editable, and the row actions. The rows and the headings are HTML templates rebuilt
//! when the design or the units change, with delegated events; the
//! selection and the error marks are set on the rows in place, so that focusing a cell (which
//! selects its link) never rebuilds the table under the caret.

use leptos::prelude::*;
use linklab_kin::robot::{Convention, JointType, Link, LinkField};

use crate::browser;
use crate::ctx::Ctx;
use crate::plot::escape;
use crate::state::Field;
use crate::units::Units;

/// The rows: inputs tagged with `data-link` (the link's index), `data-field` (`name`, `joint`
/// or the index in [`Field::ALL`]) and `data-path` (the design-file path errors name).
fn rows_html(links: &[Link], convention: Convention, units: Units) -> String {
    let mut out = String::new();
    for (i, l) in links.iter().enumerate() {
        let n = i + 1;
        let revolute = l.joint == JointType::Revolute;
        let chosen = |yes: bool| if yes { " selected" } else { "" };
        out.push_str(&format!(
            r#"<tr data-link="{i}"><th scope="row">{n}</th><td><input type="text" aria-label="Link {n} name" data-link="{i}" data-field="name" data-path="{path}" value="{name}"></td><td><select aria-label="Link {n} joint type" data-link="{i}" data-field="joint"><option value="revolute"{r}>revolute</option><option value="prismatic"{p}>prismatic</option></select></td>"#,
            path = LinkField::Name.path(i, &[]),
            name = escape(&l.name),
            r = chosen(revolute),
            p = chosen(!revolute),
        ));
        for k in Field::columns(convention) {
            let f = Field::ALL[k];
            let q = f.quantity(l.joint);
            out.push_str(&format!(
                r#"<td><input class="num" type="text" inputmode="decimal" aria-label="{name} {label}{unit}" data-link="{i}" data-field="{k}" data-path="{path}" value="{value}"{disabled}></td>"#,
                name = escape(&l.name),
                label = f.label(),
                unit = match units.symbol(q) {
                    "" => String::new(),
                    u => format!(" ({u})"),
                },
                path = f.path(i),
                value = units.show(q, f.get(l)),
                disabled = if f.applies(l.joint) { "" } else { " disabled" },
            ));
        }
        out.push_str("</tr>");
    }
    out
}

/// The heading row of a design of `convention`: each column with its unit (the joint's own
/// values in both joint types' units).
fn headings_html(convention: Convention, units: Units) -> String {
    let mut out = String::from(
        r#"<th scope="col">#</th><th scope="col">name</th><th scope="col">joint</th>"#,
    );
    for k in Field::columns(convention) {
        let f = Field::ALL[k];
        let (rev, pri) = (
            units.symbol(f.quantity(JointType::Revolute)),
            units.symbol(f.quantity(JointType::Prismatic)),
        );
        let unit = match (rev, pri) {
            ("", _) => String::new(),
            (r, p) if r == p => format!(" ({r})"),
            (r, p) => format!(" ({r} | {p})"),
        };
        out.push_str(&format!(
            r#"<th scope="col">{}<span class="unit">{unit}</span></th>"#,
            f.label()
        ));
    }
    out
}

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
        let Some((_, action)) = browser::target_with(&ev, "data-action") else {
            return;
        };
        ctx.act(|s| {
            let i = s.selected();
            match action.as_str() {
                "add" => s.add_link(),
                "before" => s.insert_link(i),
                "after" => s.insert_link(i + 1),
                "duplicate" => s.duplicate_link(i),
                "up" => s.move_link(i, -1),
                "down" => s.move_link(i, 1),
                "delete" => s.delete_link(i),
                _ => Ok(()),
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
