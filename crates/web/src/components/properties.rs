//! The link-properties panel: the selected link's joint value (number field) and its dynamics
//! and display properties.

use leptos::prelude::*;
use linklab_kin::robot::JointType;

use crate::ctx::Ctx;
use crate::state::Prop;
use crate::units::Quantity;

#[component]
pub fn LinkProperties() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let panel = move || {
        let units = ctx.units.get();
        let i = ctx.store.with(|s| s.selected());
        ctx.with_robot(|r| {
            let Some(l) = r.links.get(i) else { return ().into_any() };
            let jq = if l.joint == JointType::Revolute { Quantity::Angle } else { Quantity::Length };
            let name = l.name.clone();
            let joint_value = move || ctx.store.with(|s| units.show(jq, s.q().get(i).copied().unwrap_or(0.0)));
            let fields = Prop::ALL
                .into_iter()
                .map(|p| {
                    let unit = if p.quantity() == Quantity::Plain { p.si_unit().to_string() } else { units.symbol(p.quantity()).to_string() };
                    let unset = p.unset(l);
                    let value = if unset.is_some() { String::new() } else { units.show(p.quantity(), p.get(l)) };
                    let label = format!("{} {}", name, p.label());
                    let path = p.path(i);
                    let bad = move || ctx.marks(&path);
                    view! {
                        <label class="prop">
                            <span>{format!("{} ", p.label())} <span class="unit">{unit}</span></span>
                            <input type="text" inputmode="decimal" aria-label=label prop:value=value
                                class:invalid=bad.clone() aria-invalid=move || bad().to_string()
                                placeholder=unset.unwrap_or("")
                                on:change=move |ev| {
                                    let text = event_target_value(&ev);
                                    ctx.act(|s| s.set_property(i, p, &text, units));
                                } />
                        </label>
                    }
                })
                .collect_view();
            let color = l.color.clone().unwrap_or_else(|| linklab_kin::scene::PALETTE[i % linklab_kin::scene::PALETTE.len()].to_string());
            view! {
                <div class="props">
                    <label class="prop">
                        <span>"joint value " <span class="unit">{units.symbol(jq)}</span></span>
                        <input type="text" inputmode="decimal" aria-label=format!("{name} joint value") prop:value=joint_value
                            on:change=move |ev| {
                                let text = event_target_value(&ev);
                                match units.parse(jq, &text) {
                                    Ok(v) => { ctx.store.update(|s| s.set_joint(i, v)); ctx.error.set(None); }
                                    Err(e) => ctx.error.set(Some(linklab_kin::ValidationError::single(format!("links[{i}]"), format!("joint value: {e}")))),
                                }
                            } />
                    </label>
                    {fields}
                    <label class="prop">
                        <span>"colour"</span>
                        <input type="color" aria-label=format!("{name} colour") prop:value=color
                            on:change=move |ev| { let c = event_target_value(&ev); ctx.act(|s| s.set_color(i, &c)); } />
                    </label>
                </div>
            }
            .into_any()
        })
    };
    view! {
        <h2>"Link properties " <small>"(link " {move || ctx.store.with(|s| s.selected()) + 1} ")"</small></h2>
        {panel}
    }
}
