//! The objects panel ("Objects"): boxes, cylinders and spheres in the scene, added ("Add box", …),
//! edited field by field (name, centre, roll/pitch/yaw, size, colour, mass) and deleted under
//! the design's undo; "Grip" attaches the object the tool touches, which then moves with the
//! arm, and "Release" puts it down where it is (one undoable edit). Where a program run left an
//! object is shown beside it. Built as one HTML template with delegated events.

use leptos::prelude::*;
use linklab_kin::{human, Pose};

use crate::actions::ObjectAction;
use crate::browser;
use crate::ctx::Ctx;
use crate::markup::objects::rows_html;
use crate::state::{ObjectField, Store};
use crate::units::Quantity;

/// Where the objects are drawn now: the design's places, a program run's, and the gripped one
/// at the tool (`None`: all where the design puts them).
pub fn drawn_poses(ctx: Ctx) -> Option<Vec<Pose>> {
    let tool = ctx.kin.with(|k| k.2);
    ctx.store.with(|s| s.drawn_objects(&tool))
}

#[component]
pub fn Objects() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    // Memos: the store changes on every joint move, these rarely.
    let run_poses = Memo::new(move |_| ctx.store.with(|s| s.object_poses().map(<[Pose]>::to_vec)));
    let holding = Memo::new(move |_| {
        ctx.store.with(|s| {
            s.grip()
                .and_then(|g| s.robot().objects.get(g.object))
                .map(|o| format!("holding {}", o.name))
                .unwrap_or_default()
        })
    });
    let html = move || {
        let units = ctx.units.get();
        ctx.with_robot(|r| rows_html(&r.objects, units))
    };
    // Where a program run (or a drag in the view) has the objects now, written into the rows in
    // place: the table is not rebuilt every frame of a playback.
    let body = NodeRef::<leptos::html::Tbody>::new();
    Effect::new(move |_| {
        let units = ctx.units.get();
        ctx.revision.track();
        let now = run_poses.get();
        let Some(tbody) = body.get() else {
            return;
        };
        let (f, unit) = (
            units.factor(Quantity::Length),
            units.symbol(Quantity::Length),
        );
        for td in browser::select_all(&tbody, "[data-now]") {
            let i = td
                .get_attribute("data-now")
                .and_then(|v| v.parse::<usize>().ok());
            let text = now.as_ref().zip(i).and_then(|(p, i)| p.get(i)).map(|p| {
                let v = p.translation.vector;
                format!(
                    "now at {}, {}, {} {unit}",
                    human::number(v.x * f),
                    human::number(v.y * f),
                    human::number(v.z * f)
                )
            });
            td.set_text_content(text.as_deref());
        }
    });
    let on_change = move |ev: web_sys::Event| {
        let Some((el, field)) = browser::target_with(&ev, "data-field") else {
            return;
        };
        let Some(i) = el
            .get_attribute("data-object")
            .and_then(|v| v.parse::<usize>().ok())
        else {
            return;
        };
        let value = browser::property(&el, "value")
            .as_string()
            .unwrap_or_default();
        let units = ctx.units.get_untracked();
        match field.as_str() {
            "name" => ctx.act(|s| s.set_object_name(i, &value)),
            "color" => ctx.act(|s| s.set_object_color(i, &value)),
            k => {
                let shape = ctx.with_robot(|r| r.objects.get(i).map(|o| o.shape));
                let f = shape.and_then(|sh| {
                    k.parse::<usize>()
                        .ok()
                        .and_then(|k| ObjectField::all(sh).get(k).copied())
                });
                if let Some(f) = f {
                    ctx.act(|s| s.set_object_field(i, f, &value, units));
                }
            }
        }
    };
    let on_click = move |ev: web_sys::MouseEvent| {
        let Some((el, action)) = browser::action(&ev, ObjectAction::parse) else {
            return;
        };
        let tool = ctx.kin.with_untracked(|k| k.2);
        match action {
            ObjectAction::Delete => {
                if let Some(i) = el
                    .get_attribute("data-object")
                    .and_then(|v| v.parse::<usize>().ok())
                {
                    ctx.act(|s| s.delete_object(i));
                }
            }
            ObjectAction::AddBox | ObjectAction::AddCylinder | ObjectAction::AddSphere => {
                // Just under the tool, so that "Grip" takes it at once.
                let at = tool.translation.vector;
                ctx.act(|s| s.add_object(action.key(), [at.x, at.y, at.z - 0.025]));
            }
            ObjectAction::Grip => ctx.act(|s| s.grip_touched(&tool)),
            ObjectAction::Release => ctx.act(|s| s.release(&tool)),
        }
    };
    view! {
        <h2 id="objects-heading">"Objects"</h2>
        <div class="row-actions" role="toolbar" aria-label="Object actions" on:click=on_click>
            <button data-action="box">"Add box"</button>
            <button data-action="cylinder">"Add cylinder"</button>
            <button data-action="sphere">"Add sphere"</button>
            <button data-action="grip">"Grip"</button>
            <button data-action="release">"Release"</button>
            <span data-testid="gripped">{move || holding.get()}</span>
        </div>
        <div class="table-scroll">
            <table aria-label="Objects" class="objects">
                <tbody node_ref=body on:change=on_change on:click=on_click inner_html=html></tbody>
            </table>
        </div>
    }
}

/// Where the objects are drawn now, grips aside (a program run's poses, else the design's),
/// without tracking.
pub fn drawn_poses_untracked(ctx: Ctx) -> Vec<Pose> {
    ctx.store.with_untracked(Store::placed_objects)
}
