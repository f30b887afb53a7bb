//! Keeping and moving designs: save to the library, open / rename / delete (with undo),
//! export JSON, Python (Toolbox) and URDF, import JSON and URDF (file picker or drag and drop),
//! "Convert to DH", and the share link.

use leptos::prelude::*;
use leptos::task::spawn_local;
use linklab_kin::codec;
use linklab_kin::Convention;

use crate::browser::{self, LocalStorage};
use crate::ctx::Ctx;
use crate::plot::escape;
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
        // A URDF is XML: read in the compute worker (its parser stays out of the page's wasm).
        let lower = name.to_ascii_lowercase();
        if lower.ends_with(".urdf") || lower.ends_with(".xml") || text.trim_start().starts_with('<')
        {
            return import_urdf(ctx, name, text).await;
        }
        match codec::parse_robot(&text) {
            Ok(robot) => {
                ctx.act(|s| s.replace(robot, None));
                ctx.notice.set(Some(format!("Imported {name}.")));
            }
            Err(e) => ctx.fail(format!("{name} was not imported; nothing changed:\n{e}")),
        }
    });
}

/// "Import URDF": the URDF `text` of file `name` read into a design in the general link form.
async fn import_urdf(ctx: Ctx, name: String, text: String) {
    let refused = |e: String| ctx.fail(format!("{name} was not imported; nothing changed:\n{e}"));
    let result = match worker::run(
        "urdf_import",
        js_sys::Array::of2(&text.into(), &"".into()),
        |_| {},
    )
    .await
    {
        Ok(r) => r,
        Err(e) => return refused(e),
    };
    if let Some(e) = worker::text_at(&result, "error") {
        return refused(e);
    }
    match codec::parse_robot(&worker::string(&result, "design")) {
        Ok(robot) => {
            let chain = worker::strings(&result, "chain");
            let mut notice = format!(
                "Imported {name}: {} joints, from {} to {}.",
                robot.links.len(),
                chain.first().map(String::as_str).unwrap_or("?"),
                chain.last().map(String::as_str).unwrap_or("?"),
            );
            for w in worker::strings(&result, "warnings") {
                notice.push(' ');
                notice.push_str(&w);
                notice.push('.');
            }
            ctx.act(|s| s.replace(robot, None));
            ctx.notice.set(Some(notice));
        }
        Err(e) => refused(e.to_string()),
    }
}

/// Converts the design `to` `"dh"` or `"general"` in the compute worker, keeping the joint
/// values (a conversion keeps their meaning); a refusal says why and changes nothing.
pub fn convert(ctx: Ctx, to: &'static str) {
    let (json, q) = ctx
        .store
        .with_untracked(|s| (codec::robot_to_json(s.robot()), s.q().to_vec()));
    spawn_local(async move {
        let result = match worker::run(
            "convert",
            js_sys::Array::of2(&json.into(), &to.into()),
            |_| {},
        )
        .await
        {
            Ok(r) => r,
            Err(e) => return ctx.fail(format!("The design was not converted: {e}")),
        };
        if let Some(e) = worker::text_at(&result, "error") {
            return ctx.fail(format!(
                "The design cannot be written in DH form; nothing changed: {e}"
            ));
        }
        match codec::parse_robot(&worker::string(&result, "design")) {
            Ok(robot) => {
                ctx.act(|s| s.replace(robot, Some(q)));
                ctx.notice.set(Some(
                    if to == "dh" {
                        "Converted to standard DH: the same arm, the same joint values."
                    } else {
                        "Written in the general link form (origin and axis per joint): the same arm."
                    }
                    .into(),
                ));
            }
            Err(e) => ctx.fail(format!("The design was not converted: {e}")),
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
    // The design as a file: LinkLab's own, or (written in the compute worker) a Robotics Toolbox
    // for Python script (`linklab export rtb`) or a URDF (`linklab urdf export`).
    let export_as = move |extension: &'static str| {
        let json = ctx
            .store
            .with_untracked(|s| codec::robot_to_json(s.robot()));
        let file = file_name(extension);
        spawn_local(async move {
            let (text, omitted) = if extension == "json" {
                (json, Vec::new())
            } else {
                match worker::run(
                    "export_file",
                    js_sys::Array::of2(&json.into(), &extension.into()),
                    |_| {},
                )
                .await
                {
                    Ok(r) if worker::issues(&r).is_none() => {
                        (worker::string(&r, "text"), worker::strings(&r, "omitted"))
                    }
                    Ok(_) => {
                        return ctx.fail(format!("{file} was not written: the design is invalid"))
                    }
                    Err(e) => return ctx.fail(format!("{file} was not written: {e}")),
                }
            };
            if let Err(e) = browser::download(&file, &text, "text/plain") {
                return ctx.fail(e);
            }
            if !omitted.is_empty() {
                let mut notice = format!("{file} leaves out what its format cannot carry:");
                for o in &omitted {
                    notice.push_str(&format!(" {o}."));
                }
                ctx.notice.set(Some(notice));
            }
        });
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

    // The saved designs' buttons, told apart by data-action, their entry by data-entry.
    let on_entry = move |ev: web_sys::MouseEvent| {
        let Some((el, action)) = browser::target_with(&ev, "data-action") else {
            return;
        };
        let Some(e) = el
            .get_attribute("data-entry")
            .and_then(|k| k.parse::<usize>().ok())
            .and_then(|k| entries.with_untracked(|list| list.get(k).cloned()))
        else {
            return;
        };
        match action.as_str() {
            "open" => {
                if let Ok(s) = e.content {
                    ctx.act(|st| st.replace(s.robot, Some(s.q)));
                }
            }
            "rename" => {
                let Some(w) = web_sys::window() else { return };
                if let Ok(Some(new_name)) = w.prompt_with_message_and_default("New name", &e.name) {
                    match storage::rename(
                        &mut LocalStorage::open(),
                        &e.id,
                        &new_name,
                        browser::now_ms(),
                    ) {
                        Ok(()) => refresh(),
                        Err(err) => ctx.fail(err),
                    }
                }
            }
            "delete" => {
                if let Some(raw) = storage::delete(&mut LocalStorage::open(), &e.id) {
                    deleted.set(Some((e.id, e.name, raw)));
                    refresh();
                }
            }
            _ => {}
        }
    };

    // The file actions' buttons, told apart by their data-action.
    let on_click = move |ev: web_sys::MouseEvent| {
        let Some((_, action)) = browser::target_with(&ev, "data-action") else {
            return;
        };
        match action.as_str() {
            "save" => save(),
            "import" | "import-urdf" => {
                if let Some(i) = file_input.get() {
                    i.set_accept(if action == "import" {
                        ".json,application/json"
                    } else {
                        ".urdf,.xml,application/xml,text/xml"
                    });
                    i.click();
                }
            }
            "to-dh" => convert(ctx, "dh"),
            "link" => copy_link(),
            "json" => export_as("json"),
            "py" => export_as("py"),
            "urdf" => export_as("urdf"),
            _ => {}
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
            <button data-action="import-urdf">"Import URDF"</button>
            <button data-action="to-dh" hidden=move || ctx.with_robot(|r| r.convention != Convention::General)>"Convert to DH"</button>
            <button data-action="link">"Copy link"</button>
        </div>
        // Outside the buttons' box: its programmatic click must not bubble into their handler.
        <input type="file" accept=".json,application/json" hidden node_ref=file_input aria-hidden="true" tabindex="-1"
                on:change=move |ev| {
                    let input: web_sys::HtmlInputElement = event_target(&ev);
                    if let Some(file) = input.files().and_then(|f| f.get(0)) {
                        import_file(ctx, file);
                    }
                    input.set_value("");
                } />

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
        <ul class="library" aria-label="Saved designs" on:click=on_entry
            inner_html=move || entries.with(|list| entries_html(list))></ul>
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

/// The saved designs as list items (text escaped): name, links and date (or why the entry cannot
/// be read), and "Open", "Rename" and "Delete" tagged with `data-action` and `data-entry` (its
/// index in `list`).
fn entries_html(list: &[storage::Entry]) -> String {
    if list.is_empty() {
        return r#"<li class="empty">No saved designs yet.</li>"#.into();
    }
    let mut out = String::new();
    for (k, e) in list.iter().enumerate() {
        let name = escape(&e.name);
        let (status, off) = match &e.content {
            Ok(s) => (
                format!(
                    "{} links · {}",
                    s.robot.links.len(),
                    browser::local_date(e.modified_ms)
                ),
                "",
            ),
            Err(msg) => (format!("corrupted, left untouched: {msg}"), " disabled"),
        };
        out.push_str(&format!(
            r#"<li{}><span class="entry-name">{name}</span><span class="entry-meta">{}</span><button data-action="open" data-entry="{k}" aria-label="Open {name}"{off}>Open</button><button data-action="rename" data-entry="{k}" aria-label="Rename {name}"{off}>Rename</button><button data-action="delete" data-entry="{k}" aria-label="Delete {name}">Delete</button></li>"#,
            if off.is_empty() { "" } else { r#" class="corrupted""# },
            escape(&status),
        ));
    }
    out
}
