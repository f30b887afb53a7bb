//! The link-properties panel: the selected link's joint value (number field) and its dynamics
//! and display properties. One HTML template rebuilt when the design, the selection or the units
//! change, with delegated events (told apart by data-field); the joint value and the error marks
//! are set in place.

use leptos::prelude::*;

use crate::browser;
use crate::ctx::Ctx;
use crate::markup::properties::{fields_html, joint_quantity};
use crate::state::Prop;

#[component]
pub fn LinkProperties() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let sel = move || ctx.store.with(|s| s.selected());
    let html = move || {
        let units = ctx.units.get();
        let i = sel();
        ctx.with_robot(|r| {
            r.links
                .get(i)
                .map(|l| fields_html(i, l, units))
                .unwrap_or_default()
        })
    };
    let on_change = move |ev: web_sys::Event| {
        let Some((el, field)) = browser::target_with(&ev, "data-field") else {
            return;
        };
        let text = browser::property(&el, "value")
            .as_string()
            .unwrap_or_default();
        let units = ctx.units.get_untracked();
        let i = ctx.store.with_untracked(|s| s.selected());
        match field.as_str() {
            "q" => {
                let Some(jq) = ctx
                    .store
                    .with_untracked(|s| s.robot().links.get(i).map(joint_quantity))
                else {
                    return;
                };
                match units.parse(jq, &text) {
                    Ok(v) => {
                        ctx.store.update(|s| s.set_joint(i, v));
                        ctx.error.set(None);
                    }
                    Err(e) => ctx.error.set(Some(linklab_kin::ValidationError::single(
                        format!("links[{i}]"),
                        format!("joint value: {e}"),
                    ))),
                }
            }
            "color" => ctx.act(|s| s.set_color(i, &text)),
            k => {
                if let Some(p) = k.parse::<usize>().ok().and_then(|k| Prop::ALL.get(k)) {
                    ctx.act(|s| s.set_property(i, *p, &text, units));
                }
            }
        }
    };
    let root = NodeRef::<leptos::html::Div>::new();
    // The joint value follows the sliders.
    Effect::new(move |_| {
        let units = ctx.units.get();
        let i = sel();
        ctx.revision.track();
        let shown = ctx.store.with(|s| {
            let jq = s.robot().links.get(i).map(joint_quantity)?;
            Some(units.show(jq, s.q().get(i).copied().unwrap_or(0.0)))
        });
        let input = root
            .get()
            .and_then(|r| r.query_selector("[data-field=q]").ok().flatten());
        if let (Some(input), Some(text)) = (input, shown) {
            let _ = js_sys::Reflect::set(&input, &"value".into(), &text.as_str().into());
        }
    });
    // The fields the current error names are marked (after the template is rebuilt: this runs
    // after the render effects).
    Effect::new(move |_| {
        ctx.units.track();
        sel();
        ctx.revision.track();
        if let Some(root) = root.get() {
            ctx.mark_fields(&root);
        }
    });
    view! {
        <h2>"Link properties " <small>"(link " {move || sel() + 1} ")"</small></h2>
        <div node_ref=root on:change=on_change inner_html=html></div>
    }
}
