//! The matrix viewer: selected link transforms, end-effector pose, Jacobian, manipulability and
//! the velocity ellipsoid's semi-axes. One HTML template rebuilt when the pose or the units
//! change; the "Copy" buttons are delegated by their data-copy.

use leptos::prelude::*;

use crate::browser;
use crate::ctx::Ctx;
use crate::markup::matrices::{matrix, readout_html};
use crate::readout::matrix_text;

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
