//! The error banner and the notice line, at the top of the work area (in the embed, over the
//! view): where a message never resizes the 3D view.

use leptos::prelude::*;

use crate::ctx::Ctx;

/// The error banner and the notice line (each hidden while empty).
#[component]
pub fn Messages() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    view! {
        <p class="error" role="alert" hidden=move || ctx.error.with(Option::is_none)>
            {move || ctx.error.with(|e| e.as_ref().map(ToString::to_string).unwrap_or_default())}
        </p>
        <p class="notice" role="status" hidden=move || ctx.notice.with(Option::is_none)>
            {move || ctx.notice.get().unwrap_or_default()}
        </p>
    }
}
