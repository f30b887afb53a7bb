//! Keeping and moving designs: save to the library, open / rename / delete (with undo),
//! export and import JSON (file picker or drag and drop), and the share link.

use leptos::prelude::*;
use leptos::task::spawn_local;
use linklab_kin::codec;

use crate::browser::{self, LocalStorage};
use crate::ctx::Ctx;
use crate::storage::{self, Stored};
use crate::worker;

/// Reads a picked or dropped file and replaces the design with it, or shows every message.
pub fn import_file(ctx: Ctx, file: web_sys::File) {
    let name = file.name();
    spawn_local(async move {
        let text = match wasm_bindgen_futures::JsFuture::from(file.text()).await {
            Ok(t) => t.as_string().unwrap_or_default(),
            Err(_) => {
                ctx.fail(format!("{name}: the file could not be read"));
                return;
            }
        };
        match codec::parse_robot(&text) {
            Ok(robot) => {
                ctx.act(|s| s.replace(robot, None));
                ctx.notice.set(Some(format!("Imported {name}.")));
            }
            Err(e) => ctx.fail(format!("{name} was not imported; nothing changed:\n{e}")),
        }
    });
}

#[component]
pub fn Library() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let entries = RwSignal::new(storage::list(&LocalStorage::open()));
    let refresh = move || entries.set(storage::list(&LocalStorage::open()));
    let save_name = RwSignal::new(String::new());
    // The last deletion, for undo: (id, name, raw value).
    let deleted = RwSignal::new(None::<(String, String, String)>);
    let share_url = RwSignal::new(None::<String>);
    let file_input = NodeRef::<leptos::html::Input>::new();

    let stored = move || {
        ctx.store.with_untracked(|s| Stored {
            robot: s.robot().clone(),
            q: s.q().to_vec(),
        })
    };

    let save = move || {
        let name = save_name.get_untracked();
        let name = if name.trim().is_empty() {
            ctx.store.with_untracked(|s| s.robot().name.clone())
        } else {
            name
        };
        match storage::save_as(
            &mut LocalStorage::open(),
            &name,
            &stored(),
            browser::now_ms(),
        ) {
            Ok(_) => {
                ctx.notice
                    .set(Some(format!("Saved “{name}” in this browser.")));
                ctx.error.set(None);
                save_name.set(String::new());
                refresh();
            }
            Err(e) => ctx.fail(e),
        }
    };
    // The design's file name: its name, or "design".
    let file_name = move |extension: &str| {
        let name = ctx
            .store
            .with_untracked(|s| s.robot().name.trim().to_string());
        let stem = if name.is_empty() { "design" } else { &name };
        format!("{stem}.{extension}")
    };
    // The design as a file: LinkLab's own, a Robotics Toolbox for Python script (`linklab export
    // rtb`) or a URDF (`linklab urdf export`).
    let export_as = move |extension: &str| {
        let text = ctx.store.with_untracked(|s| match extension {
            "py" => linklab_kin::toolbox::script(s.model()),
            "urdf" => linklab_kin::urdf::export(s.model()),
            _ => codec::robot_to_json(s.robot()),
        });
        if let Err(e) = browser::download(&file_name(extension), &text, "text/plain") {
            ctx.fail(e);
        }
    };
    let copy_link = move || {
        let s = stored();
        let args = js_sys::Array::of2(
            &codec::robot_to_json(&s.robot).into(),
            &serde_json::Value::from(s.q).to_string().into(),
        );
        spawn_local(async move {
            // The encoder (deflate) runs in the compute worker: the page's wasm does without it.
            let fragment = match worker::run("share", args, |_| {}).await {
                Ok(r) => worker::string(&r, "fragment"),
                Err(e) => return ctx.fail(format!("The link could not be made: {e}")),
            };
            let url = format!("{}#d={fragment}", browser::page_url());
            let Some(window) = web_sys::window() else {
                return;
            };
            let written = window.navigator().clipboard().write_text(&url);
            match wasm_bindgen_futures::JsFuture::from(written).await {
                Ok(_) => {
                    ctx.notice
                        .set(Some(format!("Link copied ({} characters).", url.len())));
                    share_url.set(Some(url));
                }
                Err(_) => {
                    ctx.notice.set(Some(
                        "The clipboard was refused: copy the link from the field below.".into(),
                    ));
                    share_url.set(Some(url));
                }
            }
        });
    };

    let entry_row = move |e: storage::Entry| {
        let id = e.id.clone();
        let name = e.name.clone();
        let (status, readable) = match &e.content {
            Ok(s) => (
                format!(
                    "{} links · {}",
                    s.robot.links.len(),
                    browser::local_date(e.modified_ms)
                ),
                true,
            ),
            Err(msg) => (format!("corrupted, left untouched: {msg}"), false),
        };
        let content = e.content.clone();
        let open = move |_| {
            if let Ok(s) = content.clone() {
                ctx.act(|st| st.replace(s.robot, Some(s.q)));
            }
        };
        let rename = {
            let id = id.clone();
            let name = name.clone();
            move |_| {
                let Some(w) = web_sys::window() else { return };
                if let Ok(Some(new_name)) = w.prompt_with_message_and_default("New name", &name) {
                    match storage::rename(
                        &mut LocalStorage::open(),
                        &id,
                        &new_name,
                        browser::now_ms(),
                    ) {
                        Ok(()) => refresh(),
                        Err(e) => ctx.fail(e),
                    }
                }
            }
        };
        let delete = {
            let id = id.clone();
            let name = name.clone();
            move |_| {
                if let Some(raw) = storage::delete(&mut LocalStorage::open(), &id) {
                    deleted.set(Some((id.clone(), name.clone(), raw)));
                    refresh();
                }
            }
        };
        view! {
            <li class:corrupted=!readable>
                <span class="entry-name">{name.clone()}</span>
                <span class="entry-meta">{status}</span>
                <button on:click=open disabled=!readable aria-label=format!("Open {name}")>"Open"</button>
                <button on:click=rename disabled=!readable aria-label=format!("Rename {name}")>"Rename"</button>
                <button on:click=delete aria-label=format!("Delete {name}")>"Delete"</button>
            </li>
        }
    };

    // The file actions' buttons, told apart by their data-action.
    let on_click = move |ev: web_sys::MouseEvent| {
        let Some((_, action)) = browser::target_with(&ev, "data-action") else {
            return;
        };
        match action.as_str() {
            "save" => save(),
            "import" => {
                if let Some(i) = file_input.get() {
                    i.click();
                }
            }
            "link" => copy_link(),
            extension => export_as(extension),
        }
    };

    view! {
        <h2>"Designs"</h2>
        <div class="file-actions" on:click=on_click>
            <input type="text" aria-label="Design name" placeholder="name (optional)"
                prop:value=move || save_name.get() on:input=move |ev| save_name.set(event_target_value(&ev)) />
            <button data-action="save">"Save design"</button>
            <button data-action="json">"Export JSON"</button>
            <button data-action="py">"Export Python"</button>
            <button data-action="urdf">"Export URDF"</button>
            <button data-action="import">"Import JSON"</button>
            <input type="file" accept=".json,application/json" hidden node_ref=file_input aria-hidden="true" tabindex="-1"
                on:change=move |ev| {
                    let input: web_sys::HtmlInputElement = event_target(&ev);
                    if let Some(file) = input.files().and_then(|f| f.get(0)) {
                        import_file(ctx, file);
                    }
                    input.set_value("");
                } />
            <button data-action="link">"Copy link"</button>
        </div>
        {move || share_url.get().map(|url| view! {
            <label class="share-field">"Share link " <input type="text" readonly aria-label="Share link" prop:value=url
                on:focus=|ev| { let i: web_sys::HtmlInputElement = event_target(&ev); i.select(); } /></label>
        })}
        {move || deleted.get().map(|(id, name, raw)| view! {
            <p class="notice">"Deleted “" {name.clone()} "”. "
                <button on:click=move |_| {
                    match storage::restore(&mut LocalStorage::open(), &id, &raw) {
                        Ok(()) => { deleted.set(None); refresh(); }
                        Err(e) => ctx.fail(e),
                    }
                }>"Undo delete"</button>
            </p>
        })}
        <ul class="library" aria-label="Saved designs">
            {move || {
                let list = entries.get();
                if list.is_empty() {
                    view! { <li class="empty">"No saved designs yet."</li> }.into_any()
                } else {
                    list.into_iter().map(entry_row).collect_view().into_any()
                }
            }}
        </ul>
    }
}

/// Accepts a design file dropped anywhere on the page.
pub fn install_drop_target(ctx: Ctx) {
    let over = window_event_listener(leptos::ev::dragover, |ev| ev.prevent_default());
    let drop = window_event_listener(leptos::ev::drop, move |ev| {
        ev.prevent_default();
        let file = ev
            .data_transfer()
            .and_then(|d| d.files())
            .and_then(|f| f.get(0));
        if let Some(file) = file {
            import_file(ctx, file);
        }
    });
    on_cleanup(move || {
        over.remove();
        drop.remove();
    });
}
