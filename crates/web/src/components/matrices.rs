//! The matrix viewer: selected link transforms, end-effector pose, Jacobian, manipulability and
//! the velocity ellipsoid's semi-axes.

use leptos::prelude::*;

use crate::ctx::Ctx;
use crate::readout::{condition_text, ellipsoid_text, matrix_text};
use crate::units::{format_number, Quantity};

fn matrix_view<R: AsRef<[f64]>>(title: &'static str, rows: &[R]) -> impl IntoView + use<R> {
    let text = matrix_text(rows);
    let body = rows
        .iter()
        .map(|r| view! { <tr>{r.as_ref().iter().map(|v| view! { <td>{format_number(*v)}</td> }).collect_view()}</tr> })
        .collect_view();
    view! {
        <figure class="matrix">
            <figcaption>
                {title}
                <button class="copy" aria-label=format!("Copy {title}") on:click=move |_| {
                    if let Some(w) = web_sys::window() {
                        let _ = w.navigator().clipboard().write_text(&text);
                    }
                }>"Copy"</button>
            </figcaption>
            <table aria-label=title><tbody>{body}</tbody></table>
        </figure>
    }
}

#[component]
pub fn Matrices() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let sel = move || ctx.store.with(|s| s.selected());
    let panel = move || {
        let units = ctx.units.get();
        ctx.kin.with(|(r, _, _)| {
            let p = r.position_m.map(|v| units.show(Quantity::Length, v));
            let rpy = r.rpy_rad.map(|v| units.show(Quantity::Angle, v));
            view! {
                <div class="readout">
                    <p class="pose" data-testid="ee-position">
                        "Tool position: x " <span data-testid="ee-x">{p[0].clone()}</span>
                        ", y " <span data-testid="ee-y">{p[1].clone()}</span>
                        ", z " <span data-testid="ee-z">{p[2].clone()}</span> " " {units.symbol(Quantity::Length)}
                    </p>
                    <p class="pose">"Roll, pitch, yaw: " {rpy.join(", ")} " " {units.symbol(Quantity::Angle)}</p>
                    <p class:warning=r.near_singular class="singularity" data-testid="singularity">
                        {r.singularity} " Manipulability " {format_number(r.manipulability)}
                        ", condition number " {condition_text(r.condition_number)}
                    </p>
                    <p class="pose" data-testid="ellipsoid">"Velocity ellipsoid semi-axes: "
                        {ellipsoid_text(&r.ellipsoid)} " m/s per unit joint speed"</p>
                    {matrix_view("Selected link, relative to previous frame", &r.t_prev_sel)}
                    {matrix_view("Selected link, relative to base", &r.t_world_sel)}
                    {matrix_view("End-effector pose", &r.t_world_tool)}
                    {matrix_view("Jacobian (world frame)", &r.jacob0)}
                </div>
            }
        })
    };
    view! {
        <h2>"Matrices " <small>"(link " {move || sel() + 1} ")"</small></h2>
        {panel}
    }
}
