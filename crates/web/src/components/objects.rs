//! The objects panel ("Objects"): boxes, cylinders and spheres in the scene, added ("Add box", …),
//! edited field by field (name, centre, roll/pitch/yaw, size, colour, mass) and deleted under
//! the design's undo; "Grip" attaches the object the tool touches, which then moves with the
//! arm, and "Release" puts it down where it is (one undoable edit). Where a program run left an
//! object is shown beside it. Built as one HTML template with delegated events.

use leptos::prelude::*;
use linklab_kin::program::touched;
use linklab_kin::robot::SceneObject;
use linklab_kin::{human, objects, Pose};

use crate::browser;
use crate::ctx::{Ctx, Held};
use crate::plot::escape;
use crate::state::ObjectField;
use crate::units::{Quantity, Units};

/// The rows of the objects table, each input named for assistive technology ("box 1 x (mm)") and
/// tagged with `data-object` (its index) and `data-field` (its field's index in
/// [`ObjectField::all`], or `name`, `color`).
fn rows_html(objects: &[SceneObject], units: Units) -> String {
    let mut out = String::new();
    for (i, o) in objects.iter().enumerate() {
        let name = escape(&o.name);
        out.push_str(&format!(
            r#"<tr><th scope="row"><input type="text" class="name" aria-label="Object {n} name" data-object="{i}" data-field="name" value="{name}"></th><td>{shape}</td><td class="values">"#,
            n = i + 1,
            shape = o.shape.key()
        ));
        for (k, f) in ObjectField::all(o.shape).into_iter().enumerate() {
            let q = f.quantity();
            let unit = match f {
                ObjectField::Mass => "kg",
                _ => units.symbol(q),
            };
            out.push_str(&format!(
                r#"<label>{label} <input class="num" type="text" inputmode="decimal" aria-label="{name} {label} ({unit})" data-object="{i}" data-field="{k}" value="{value}"></label> "#,
                label = f.label(o.shape),
                value = units.show(q, f.get(o)),
            ));
        }
        let color = o
            .color
            .as_deref()
            .unwrap_or(linklab_kin::scene::OBJECT_COLOR);
        out.push_str(&format!(
            r#"<input type="color" aria-label="{name} colour" data-object="{i}" data-field="color" value="{color}"></td><td data-testid="object-now-{i}" data-now="{i}"></td><td><button data-object="{i}" data-action="delete">Delete</button></td></tr>"#
        ));
    }
    out
}

/// Where the objects are drawn now: the design's places, a program run's, and the gripped one
/// at the tool.
pub fn drawn_poses(ctx: Ctx) -> Option<Vec<Pose>> {
    let held = ctx.gripped.get();
    let run = ctx.object_poses.get();
    let Some(hold) = held else {
        return run;
    };
    let tool = ctx.kin.with(|k| k.2);
    let mut poses = run.unwrap_or_else(|| {
        ctx.with_robot(|r| r.objects.iter().map(objects::t_world_object).collect())
    });
    if let Some(p) = poses.get_mut(hold.object) {
        *p = tool * hold.t_tool_object;
    }
    Some(poses)
}

#[component]
pub fn Objects() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    // A design edit makes where a program run left the objects stale.
    Effect::new(move |seen: Option<u64>| {
        let revision = ctx.revision.get();
        if seen.is_some_and(|r| r != revision) {
            ctx.object_poses.set(None);
        }
        revision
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
        let now = ctx.object_poses.get();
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
        let Some((el, action)) = browser::target_with(&ev, "data-action") else {
            return;
        };
        let index = el
            .get_attribute("data-object")
            .and_then(|v| v.parse::<usize>().ok());
        match (action.as_str(), index) {
            ("delete", Some(i)) => {
                if ctx.gripped.get_untracked().is_some_and(|h| h.object == i) {
                    ctx.gripped.set(None);
                }
                ctx.act(|s| s.delete_object(i));
            }
            (shape @ ("box" | "cylinder" | "sphere"), None) => {
                // Just under the tool, so that "Grip" takes it at once.
                let tool = ctx.kin.with_untracked(|k| k.2).translation.vector;
                let xyz = [tool.x, tool.y, tool.z - 0.025];
                ctx.act(|s| s.add_object(shape, xyz));
            }
            ("grip", None) => grip(ctx),
            ("release", None) => release(ctx),
            _ => {}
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
            <span data-testid="gripped">{move || ctx.gripped.get().and_then(|h| ctx.with_robot(|r| r.objects.get(h.object).map(|o| format!("holding {}", o.name)))).unwrap_or_default()}</span>
        </div>
        <div class="table-scroll">
            <table aria-label="Objects" class="objects">
                <tbody node_ref=body on:change=on_change on:click=on_click inner_html=html></tbody>
            </table>
        </div>
    }
}

/// "Grip": attaches the object the tool touches (where it is drawn now).
fn grip(ctx: Ctx) {
    if ctx.gripped.get_untracked().is_some() {
        return ctx.fail("Grip: the tool already holds an object; Release it first.");
    }
    let tool = ctx.kin.with_untracked(|k| k.2);
    let placed = drawn_poses_untracked(ctx);
    let found = ctx.with_robot(|r| touched(&r.objects, &placed, &tool));
    match found {
        Ok(object) => {
            ctx.error.set(None);
            ctx.gripped.set(Some(Held {
                object,
                t_tool_object: tool.inverse() * placed[object],
            }));
        }
        Err(message) => ctx.fail(message),
    }
}

/// "Release": puts the held object down where it is now, as one edit of the design.
fn release(ctx: Ctx) {
    let Some(hold) = ctx.gripped.get_untracked() else {
        return ctx.fail("Release: the tool holds nothing.");
    };
    let t = ctx.kin.with_untracked(|k| k.2) * hold.t_tool_object;
    let (roll, pitch, yaw) = t.rotation.euler_angles();
    ctx.gripped.set(None);
    ctx.object_poses.set(None);
    ctx.act(|s| s.place_object(hold.object, t.translation.vector.into(), [roll, pitch, yaw]));
}

/// Where the objects are drawn now, grips aside (a program run's poses, else the design's),
/// without tracking.
pub fn drawn_poses_untracked(ctx: Ctx) -> Vec<Pose> {
    ctx.object_poses.get_untracked().unwrap_or_else(|| {
        ctx.store.with_untracked(|s| {
            s.robot()
                .objects
                .iter()
                .map(objects::t_world_object)
                .collect()
        })
    })
}
