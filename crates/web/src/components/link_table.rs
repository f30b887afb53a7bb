//! The link table: one row per link, every DH cell editable, and the row actions. The rows are
//! one HTML template rebuilt when the design or the units change, with delegated events; the
//! selection and the error marks are set on the rows in place, so that focusing a cell (which
//! selects its link) never rebuilds the table under the caret.

use leptos::prelude::*;
use linklab_kin::robot::{JointType, Link, LinkField};

use crate::browser;
use crate::ctx::Ctx;
use crate::plot::escape;
use crate::state::Field;
use crate::units::Units;

/// The rows: inputs tagged with `data-link` (the link's index), `data-field` (`name`, `joint`
/// or the index in [`Field::ALL`]) and `data-path` (the design-file path errors name).
fn rows_html(links: &[Link], units: Units) -> String {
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
        for (k, f) in Field::ALL.into_iter().enumerate() {
            let q = f.quantity(l.joint);
            out.push_str(&format!(
                r#"<td><input class="num" type="text" inputmode="decimal" aria-label="{name} {label} ({unit})" data-link="{i}" data-field="{k}" data-path="{path}" value="{value}"{disabled}></td>"#,
                name = escape(&l.name),
                label = f.label(),
                unit = units.symbol(q),
                path = f.path(i),
                value = units.show(q, f.get(l)),
                disabled = if f.applies(l.joint) { "" } else { " disabled" },
            ));
        }
        out.push_str("</tr>");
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
        ctx.with_robot(|r| rows_html(&r.links, units))
    };
    // The unit follows the display units (a reactive text, so headings update with them).
    let heading = move |f: Field| {
        let unit = move || {
            let u = ctx.units.get();
            let unit = u.symbol(f.quantity(JointType::Revolute));
            if matches!(
                f,
                Field::Offset | Field::QlimLo | Field::QlimHi | Field::Home
            ) {
                format!(" ({unit} | {})", u.symbol(f.quantity(JointType::Prismatic)))
            } else {
                format!(" ({unit})")
            }
        };
        view! { <th scope="col">{f.label()}<span class="unit">{unit}</span></th> }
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
    let view = view! {
        <div class="row-actions" role="toolbar" aria-label="Link actions">
            <button on:click=move |_| ctx.act(|s| s.add_link())>"Add link"</button>
            <button on:click=move |_| ctx.act(|s| s.insert_link(s.selected()))>"Insert before"</button>
            <button on:click=move |_| ctx.act(|s| s.insert_link(s.selected() + 1))>"Insert after"</button>
            <button on:click=move |_| ctx.act(|s| s.duplicate_link(s.selected()))>"Duplicate"</button>
            <button on:click=move |_| ctx.act(|s| s.move_link(s.selected(), -1))>"Move up"</button>
            <button on:click=move |_| ctx.act(|s| s.move_link(s.selected(), 1))>"Move down"</button>
            <button on:click=move |_| ctx.act(|s| s.delete_link(s.selected()))>"Delete link"</button>
        </div>
        <div class="table-scroll">
            <table aria-label="Links" class="links">
                <caption>"Links"</caption>
                <thead>
                    <tr>
                        <th scope="col">"#"</th>
                        <th scope="col">"name"</th>
                        <th scope="col">"joint"</th>
                        {Field::ALL.into_iter().map(heading).collect_view()}
                    </tr>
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
