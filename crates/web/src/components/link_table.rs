//! The link table: one row per link, every DH cell editable, and the row actions.

use leptos::prelude::*;
use linklab_kin::robot::{JointType, Link, LinkField};

use crate::ctx::Ctx;
use crate::state::Field;

#[component]
pub fn LinkTable() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let sel = move || ctx.store.with(|s| s.selected());
    let paste = RwSignal::new(String::new());
    let rows = move || {
        let units = ctx.units.get();
        ctx.with_robot(|r| {
            r.links
                .iter()
                .enumerate()
                .map(|(i, l)| link_row(ctx, i, l, units))
                .collect_view()
        })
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
    view! {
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
                <tbody>{rows}</tbody>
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
    }
}

fn link_row(ctx: Ctx, i: usize, l: &Link, units: crate::units::Units) -> impl IntoView {
    let selected = move || ctx.store.with(|s| s.selected() == i);
    let joint = l.joint;
    let cells = Field::ALL
        .into_iter()
        .map(|f| {
            let q = f.quantity(joint);
            let value = units.show(q, f.get(l));
            let label = format!("{} {} ({})", l.name, f.label(), units.symbol(q));
            let used = f.applies(joint);
            let path = f.path(i);
            let bad = move || ctx.marks(&path);
            view! {
                <td>
                    <input class="num" type="text" inputmode="decimal" aria-label=label prop:value=value
                        class:invalid=bad.clone() aria-invalid=move || bad().to_string()
                        disabled=!used
                        on:focus=move |_| ctx.store.update(|s| s.select(i))
                        on:change=move |ev| {
                            let text = event_target_value(&ev);
                            ctx.act(|s| s.set_field(i, f, &text, units));
                        } />
                </td>
            }
        })
        .collect_view();
    let name = l.name.clone();
    view! {
        <tr class:selected=selected aria-selected=move || selected().to_string() on:click=move |_| ctx.store.update(|s| s.select(i))>
            <th scope="row">{i + 1}</th>
            <td>
                <input type="text" aria-label=format!("Link {} name", i + 1) prop:value=name
                    class:invalid=move || ctx.marks(&LinkField::Name.path(i, &[]))
                    on:focus=move |_| ctx.store.update(|s| s.select(i))
                    on:change=move |ev| {
                        let text = event_target_value(&ev);
                        ctx.act(|s| s.set_name(i, &text));
                    } />
            </td>
            <td>
                <select aria-label=format!("Link {} joint type", i + 1)
                    prop:value=if joint == JointType::Prismatic { "prismatic" } else { "revolute" }
                    on:change=move |ev| {
                        let j = if event_target_value(&ev) == "prismatic" { JointType::Prismatic } else { JointType::Revolute };
                        ctx.act(|s| s.set_joint_type(i, j));
                    }>
                    <option value="revolute" selected=joint == JointType::Revolute>"revolute"</option>
                    <option value="prismatic" selected=joint == JointType::Prismatic>"prismatic"</option>
                </select>
            </td>
            {cells}
        </tr>
    }
}
