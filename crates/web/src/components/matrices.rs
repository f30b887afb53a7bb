//! The matrix viewer: selected link transforms, end-effector pose, Jacobian, manipulability and
//! the velocity ellipsoid's semi-axes. One HTML template rebuilt when the pose or the units
//! change; the "Copy" buttons are delegated by their data-copy.

use leptos::prelude::*;

use crate::browser;
use crate::ctx::Ctx;
use crate::readout::{condition_text, ellipsoid_text, matrix_text, Readout};
use crate::units::{format_number, Quantity, Units};

/// The matrices shown, by title, in the order of their data-copy index.
const TITLES: [&str; 4] = [
    "Selected link, relative to previous frame",
    "Selected link, relative to base",
    "End-effector pose",
    "Jacobian (world frame)",
];

/// Matrix `k` of [`TITLES`], as rows.
fn matrix(r: &Readout, k: usize) -> Vec<&[f64]> {
    match k {
        0 => r.t_prev_sel.iter().map(|row| &row[..]).collect(),
        1 => r.t_world_sel.iter().map(|row| &row[..]).collect(),
        2 => r.t_world_tool.iter().map(|row| &row[..]).collect(),
        _ => r.jacob0.iter().map(Vec::as_slice).collect(),
    }
}

/// The readout's markup (all of its text is numbers and fixed words).
fn readout_html(r: &Readout, units: Units) -> String {
    let p = r.position_m.map(|v| units.show(Quantity::Length, v));
    let rpy = r.rpy_rad.map(|v| units.show(Quantity::Angle, v));
    let mut out = format!(
        r#"<p class="pose" data-testid="ee-position">Tool position: x <span data-testid="ee-x">{}</span>, y <span data-testid="ee-y">{}</span>, z <span data-testid="ee-z">{}</span> {}</p><p class="pose">Roll, pitch, yaw: {} {}</p><p class="singularity{}" data-testid="singularity">{} Manipulability {}, condition number {}</p><p class="pose" data-testid="ellipsoid">Velocity ellipsoid semi-axes: {} m/s per unit joint speed</p>"#,
        p[0],
        p[1],
        p[2],
        units.symbol(Quantity::Length),
        rpy.join(", "),
        units.symbol(Quantity::Angle),
        if r.near_singular { " warning" } else { "" },
        r.singularity,
        format_number(r.manipulability),
        condition_text(r.condition_number),
        ellipsoid_text(&r.ellipsoid),
    );
    for (k, title) in TITLES.iter().enumerate() {
        out.push_str(&format!(
            r#"<figure class="matrix"><figcaption>{title}<button class="copy" aria-label="Copy {title}" data-copy="{k}">Copy</button></figcaption><table aria-label="{title}"><tbody>"#
        ));
        for row in matrix(r, k) {
            out.push_str("<tr>");
            for v in row {
                out.push_str(&format!("<td>{}</td>", format_number(*v)));
            }
            out.push_str("</tr>");
        }
        out.push_str("</tbody></table></figure>");
    }
    out
}

#[component]
pub fn Matrices() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let sel = move || ctx.store.with(|s| s.selected());
    let html = move || {
        let units = ctx.units.get();
        ctx.kin.with(|(r, _, _)| readout_html(r, units))
    };
    let copy = move |ev: web_sys::MouseEvent| {
        let Some(k) = browser::target_with(&ev, "data-copy").and_then(|(_, k)| k.parse().ok())
        else {
            return;
        };
        let text = ctx
            .kin
            .with_untracked(|(r, _, _)| matrix_text(&matrix(r, k)));
        if let Some(w) = web_sys::window() {
            let _ = w.navigator().clipboard().write_text(&text);
        }
    };
    view! {
        <h2>"Matrices " <small>"(link " {move || sel() + 1} ")"</small></h2>
        <div class="readout" on:click=copy inner_html=html></div>
    }
}
