//! Joint sliders: one per link, labelled with the link's name, within its limits.

use leptos::prelude::*;
use linklab_kin::robot::JointType;

use crate::ctx::Ctx;
use crate::units::Quantity;

#[component]
pub fn JointSliders() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let sliders = move || {
        let units = ctx.units.get();
        ctx.with_robot(|r| {
            r.links
                .iter()
                .enumerate()
                .map(|(i, l)| {
                    let q = if l.joint == JointType::Revolute { Quantity::Angle } else { Quantity::Length };
                    let k = units.factor(q);
                    let (lo, hi) = (l.qlim[0] * k, l.qlim[1] * k);
                    let value = move || ctx.store.with(|s| s.q().get(i).copied().unwrap_or(0.0) * k);
                    let name = l.name.clone();
                    view! {
                        <div class="slider">
                            <label for=format!("joint-{i}")>{name.clone()}</label>
                            <input id=format!("joint-{i}") type="range" aria-label=name
                                min=lo max=hi step="any" prop:value=value
                                on:input=move |ev| {
                                    if let Ok(v) = event_target_value(&ev).parse::<f64>() {
                                        ctx.store.update(|s| s.set_joint(i, v / k));
                                    }
                                } />
                            <output>{move || format!("{} {}", crate::units::format_number(value()), units.symbol(q))}</output>
                        </div>
                    }
                })
                .collect_view()
        })
    };
    view! {
        <h2>"Joints"</h2>
        <div class="sliders" role="group" aria-label="Joint values">{sliders}</div>
    }
}
