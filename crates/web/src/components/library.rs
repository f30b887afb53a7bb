//! Keeping and moving designs: save to the library, open / rename / delete (with undo),
//! export JSON, Python (Toolbox) and URDF, import JSON and URDF (file picker or drag and drop),
//! "Convert to DH", and the share link.

use leptos::prelude::*;
use leptos::task::spawn_local;
use linklab_kin::api::job::{ExportFormat, Job, JobReply};
use linklab_kin::api::{ConvertRequest, ConvertTo, UrdfImportRequest};
use linklab_kin::codec;
use linklab_kin::Convention;

use std::sync::Arc;

use linklab_kin::Robot;

use crate::actions::{DesignAction, FileAction};
use crate::browser::{self, LocalStorage};
use crate::ctx::Ctx;
use crate::markup::library::entries_html;
use crate::mesh_store;
use crate::meshes::{self, Meshes};
use crate::storage::{self, Stored};
use crate::worker;

/// Whether a file of a folder or a drop is one a URDF import reads: the URDF, a mesh, a zip.
fn read_in_package(path: &str) -> bool {
    let lower = path.to_ascii_lowercase();
    [".urdf", ".stl", ".zip"].iter().any(|e| lower.ends_with(e))
}

/// Reads picked or dropped files and replaces the design with what they hold, or shows every
/// message: a design file; a URDF alone; or a URDF with its meshes (a folder's files, several
/// files, or a `.zip`). Each file comes with its path in what was given.
pub fn import_files(ctx: Ctx, files: Vec<(String, web_sys::File)>) {
    spawn_local(async move {
        match files.as_slice() {
            [] => {}
            [(name, file)] if !name.to_ascii_lowercase().ends_with(".zip") => {
                import_one(ctx, name.clone(), file.clone()).await
            }
            _ => import_package(ctx, files).await,
        }
    });
}

/// One file: a design (JSON) or a URDF without its meshes.
async fn import_one(ctx: Ctx, name: String, file: web_sys::File) {
    let text = match wasm_bindgen_futures::JsFuture::from(file.text()).await {
        Ok(t) => t.as_string().unwrap_or_default(),
        Err(_) => {
            ctx.fail(format!("{name}: the file could not be read"));
            return;
        }
    };
    // A URDF is XML: read in the compute worker (its parser stays out of the page's wasm).
    let lower = name.to_ascii_lowercase();
    if lower.ends_with(".urdf") || lower.ends_with(".xml") || text.trim_start().starts_with('<') {
        return import_urdf(ctx, name, text).await;
    }
    match codec::parse_robot(&text) {
        Ok(robot) => {
            ctx.act(|s| s.replace(robot, None));
            ctx.notice.set(Some(format!("Imported {name}.")));
        }
        Err(e) => ctx.fail(format!("{name} was not imported; nothing changed:\n{e}")),
    }
}

/// The notice after a URDF import: joints and chain, the import's warnings, and what of the
/// visuals is drawn.
fn urdf_notice(
    name: &str,
    robot: &Robot,
    chain: &[String],
    warnings: &[String],
    visuals: &str,
) -> String {
    let mut notice = format!(
        "Imported {name}: {} joints, from {} to {}.",
        robot.links.len(),
        chain.first().map(String::as_str).unwrap_or("?"),
        chain.last().map(String::as_str).unwrap_or("?"),
    );
    for w in warnings {
        notice.push(' ');
        notice.push_str(w);
        notice.push('.');
    }
    if !visuals.is_empty() {
        notice.push(' ');
        notice.push_str(visuals);
    }
    notice
}

/// Keeps the working design's meshes (`ctx.meshes`) in IndexedDB; says so in the notice where
/// they cannot be kept.
async fn keep_meshes(ctx: Ctx) {
    let meshes = ctx.meshes.get_untracked();
    if let Err(e) = mesh_store::save(mesh_store::WORKING, &meshes).await {
        if !meshes.0.is_empty() {
            ctx.notice.update(|n| {
                let text = n.get_or_insert_with(String::new);
                text.push_str(&format!(" The meshes are not kept: {e}."));
            });
        }
    }
}

/// A compute worker's job that answers with a design (`design`, a design file's text), and
/// the design; or why there is none.
async fn designed(job: &Job, files: js_sys::Array) -> Result<(Robot, JobReply), String> {
    let reply = worker::run(job, files, |_| {})
        .await
        .map_err(|e| e.to_string())?;
    let design = match &reply {
        JobReply::Imported(design, ..)
        | JobReply::Package(design, ..)
        | JobReply::Converted(design) => design,
        JobReply::Issues(issues) => {
            let messages: Vec<&str> = issues.iter().map(|i| i.message.as_str()).collect();
            return Err(messages.join("\n"));
        }
        _ => return Err("the compute worker's reply does not fit the job".into()),
    };
    let robot = codec::parse_robot(design).map_err(|e| e.to_string())?;
    Ok((robot, reply))
}

/// "Import URDF": the URDF `text` of file `name` read into a design in the general link form.
async fn import_urdf(ctx: Ctx, name: String, text: String) {
    let job = Job::UrdfImport {
        request: UrdfImportRequest {
            urdf: text,
            tip: None,
        },
    };
    match designed(&job, js_sys::Array::new()).await {
        Ok((robot, JobReply::Imported(_, chain, warnings))) => {
            let mut visuals = meshes::import_notice(&robot, &Meshes::default(), &[]);
            if robot.has_mesh_visuals() {
                visuals = format!("Its meshes are not drawn (LinkLab's solids stand in): import the URDF with its mesh files, a folder or a .zip, to see them.{}", meshes::SHARE_LINK_LEAVES_OUT);
            }
            let notice = urdf_notice(&name, &robot, &chain, &warnings, &visuals);
            ctx.meshes.set(Arc::default());
            ctx.act(|s| s.replace(robot, None));
            ctx.notice.set(Some(notice));
            keep_meshes(ctx).await;
        }
        Ok(_) => ctx.fail(format!("{name} was not imported; nothing changed.")),
        Err(e) => ctx.fail(format!("{name} was not imported; nothing changed:\n{e}")),
    }
}

/// "Import URDF" of a URDF with its meshes: a folder's files, several files, or a `.zip`, read
/// in the compute worker ([`linklab_package::read`]).
async fn import_package(ctx: Ctx, files: Vec<(String, web_sys::File)>) {
    let label = match files.as_slice() {
        [(name, _)] => name.clone(),
        _ => format!("{} files", files.len()),
    };
    let refused = |e: String| ctx.fail(format!("{label} was not imported; nothing changed:\n{e}"));
    let (mut names, blobs) = (Vec::new(), js_sys::Array::new());
    for (path, file) in &files {
        // Only what the import reads is read (a package's textures and sources are not).
        let bytes = if read_in_package(path) {
            match browser::file_bytes(file).await {
                Ok(b) => b,
                Err(e) => return refused(e),
            }
        } else {
            js_sys::Uint8Array::new_with_length(0)
        };
        names.push(path.clone());
        blobs.push(&bytes);
    }
    let job = Job::UrdfPackage { names, tip: None };
    match designed(&job, blobs).await {
        Ok((
            robot,
            JobReply::Package(
                _,
                chain,
                warnings,
                urdf,
                missing,
                mesh_names,
                mesh_bounds,
                mesh_floats,
                mesh_vertices,
            ),
        )) => {
            let floats: Vec<u32> = mesh_floats.iter().map(|&n| n as u32).collect();
            let meshes = mesh_store::meshes_of(mesh_names, &mesh_bounds, &floats, &mesh_vertices);
            let visuals = meshes::import_notice(&robot, &meshes, &missing);
            let notice = urdf_notice(&urdf, &robot, &chain, &warnings, &visuals);
            // The meshes first: the view frames the arm with them.
            ctx.meshes.set(Arc::new(meshes));
            ctx.act(|s| s.replace(robot, None));
            ctx.notice.set(Some(notice));
            keep_meshes(ctx).await;
        }
        Ok(_) => refused("the compute worker's reply does not fit the job".into()),
        Err(e) => refused(e),
    }
}

/// Converts the design `to` standard DH or the general link form in the compute worker,
/// keeping the joint values (a conversion keeps their meaning); a refusal says why and changes
/// nothing.
pub fn convert(ctx: Ctx, to: ConvertTo) {
    let (design, q) = ctx
        .store
        .with_untracked(|s| (codec::robot_to_json(s.robot()), s.q().to_vec()));
    let job = Job::Convert {
        design,
        request: ConvertRequest { to },
    };
    spawn_local(async move {
        match designed(&job, js_sys::Array::new())
            .await
            .map(|(robot, _)| robot)
        {
            Err(e) if to == ConvertTo::Dh => ctx.fail(format!(
                "The design cannot be written in DH form; nothing changed: {e}"
            )),
            Ok(robot) => {
                ctx.act(|s| s.replace(robot, Some(q)));
                ctx.notice.set(Some(
                    if to == ConvertTo::Dh {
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
            Ok(id) => {
                ctx.notice
                    .set(Some(format!("Saved “{name}” in this browser.")));
                ctx.error.set(None);
                save_name.set(String::new());
                refresh();
                // Its meshes beside it, in IndexedDB.
                let meshes = ctx.meshes.get_untracked();
                if ctx.store.with_untracked(|s| meshes.serve(s.robot())) {
                    spawn_local(async move {
                        if let Err(e) = mesh_store::save(&id, &meshes).await {
                            ctx.notice.set(Some(format!(
                                "Saved “{name}” in this browser, without its meshes: {e}."
                            )));
                        }
                    });
                }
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
                let format = if extension == "py" {
                    ExportFormat::Python
                } else {
                    ExportFormat::Urdf
                };
                let job = Job::Export {
                    design: json,
                    format,
                };
                match worker::run(&job, js_sys::Array::new(), |_| {}).await {
                    Ok(JobReply::Exported(e)) => (e.text, e.omitted),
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
        let job = Job::Share {
            design: codec::robot_to_json(&s.robot),
            q: Some(s.q),
        };
        spawn_local(async move {
            // The encoder (deflate) runs in the compute worker: the page's wasm does without it.
            let fragment = match worker::run(&job, js_sys::Array::new(), |_| {}).await {
                Ok(JobReply::Shared(fragment)) => fragment,
                Ok(_) => return ctx.fail("The link could not be made: the design is invalid."),
                Err(e) => return ctx.fail(format!("The link could not be made: {e}")),
            };
            let url = format!("{}#d={fragment}", browser::page_url());
            let leaves_out = if ctx.store.with_untracked(|s| s.robot().visuals.is_empty()) {
                ""
            } else {
                meshes::SHARE_LINK_LEAVES_OUT
            };
            let Some(window) = web_sys::window() else {
                return;
            };
            let written = window.navigator().clipboard().write_text(&url);
            match wasm_bindgen_futures::JsFuture::from(written).await {
                Ok(_) => {
                    ctx.notice.set(Some(format!(
                        "Link copied ({} characters).{leaves_out}",
                        url.len()
                    )));
                    share_url.set(Some(url));
                }
                Err(_) => {
                    ctx.notice.set(Some(format!(
                        "The clipboard was refused: copy the link from the field below.{leaves_out}"
                    )));
                    share_url.set(Some(url));
                }
            }
        });
    };

    // The saved designs' buttons, told apart by data-action, their entry by data-entry.
    let on_entry = move |ev: web_sys::MouseEvent| {
        let Some((el, action)) = browser::action(&ev, DesignAction::parse) else {
            return;
        };
        let Some(e) = el
            .get_attribute("data-entry")
            .and_then(|k| k.parse::<usize>().ok())
            .and_then(|k| entries.with_untracked(|list| list.get(k).cloned()))
        else {
            return;
        };
        match action {
            DesignAction::Open => {
                if let Ok(s) = e.content {
                    let wants_meshes = s.robot.has_mesh_visuals();
                    ctx.act(|st| st.replace(s.robot, Some(s.q)));
                    if wants_meshes {
                        spawn_local(async move {
                            if let Ok(meshes) = mesh_store::load(&e.id).await {
                                if ctx.store.with_untracked(|s| meshes.serve(s.robot())) {
                                    ctx.meshes.set(Arc::new(meshes));
                                    keep_meshes(ctx).await;
                                }
                            }
                        });
                    }
                }
            }
            DesignAction::Rename => {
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
            DesignAction::Delete => {
                if let Some(raw) = storage::delete(&mut LocalStorage::open(), &e.id) {
                    deleted.set(Some((e.id, e.name, raw)));
                    refresh();
                }
            }
        }
    };

    // The file picker, for files of type `accept` (empty: any), several or a folder's.
    let pick = move |accept: &str, multiple: bool, folder: bool| {
        if let Some(i) = file_input.get() {
            i.set_accept(accept);
            i.set_multiple(multiple);
            i.set_webkitdirectory(folder);
            i.click();
        }
    };
    // The file actions' buttons, told apart by their data-action.
    let on_click = move |ev: web_sys::MouseEvent| {
        let Some((_, action)) = browser::action(&ev, FileAction::parse) else {
            return;
        };
        match action {
            FileAction::Save => save(),
            FileAction::ImportJson => pick(".json,application/json", false, false),
            FileAction::ImportUrdf => pick(
                ".urdf,.xml,.zip,.stl,application/xml,text/xml,application/zip",
                true,
                false,
            ),
            FileAction::ImportUrdfFolder => pick("", false, true),
            FileAction::ConvertToDh => convert(ctx, ConvertTo::Dh),
            FileAction::CopyLink => copy_link(),
            FileAction::ExportJson => export_as("json"),
            FileAction::ExportPython => export_as("py"),
            FileAction::ExportUrdf => export_as("urdf"),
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
            <button data-action="import-urdf" title="A .urdf file; with its meshes: the .urdf and its .stl files, or a .zip of its folder">"Import URDF"</button>
            <button data-action="import-urdf-folder" title="A folder holding a .urdf file and its meshes">"Import URDF folder"</button>
            <button data-action="to-dh" hidden=move || ctx.with_robot(|r| r.convention != Convention::General)>"Convert to DH"</button>
            <button data-action="link">"Copy link"</button>
        </div>
        // Outside the buttons' box: its programmatic click must not bubble into their handler.
        <input type="file" accept=".json,application/json" hidden node_ref=file_input aria-hidden="true" tabindex="-1"
                on:change=move |ev| {
                    let input: web_sys::HtmlInputElement = event_target(&ev);
                    let files = input.files().map(|list| {
                        (0..list.length())
                            .filter_map(|i| list.get(i))
                            .map(|f| (browser::file_path(&f), f))
                            .collect()
                    });
                    if let Some(files) = files {
                        import_files(ctx, files);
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
            inner_html=move || entries.with(|list| entries_html(list, browser::local_date))></ul>
    }
}

/// Accepts a design file, a URDF, or a URDF's folder or .zip dropped anywhere on the page.
pub fn install_drop_target(ctx: Ctx) {
    let over = window_event_listener(leptos::ev::dragover, |ev| ev.prevent_default());
    let drop = window_event_listener(leptos::ev::drop, move |ev| {
        ev.prevent_default();
        if let Some(data) = ev.data_transfer() {
            let files = browser::dropped(&data);
            spawn_local(async move { import_files(ctx, files.await) });
        }
    });
    on_cleanup(move || {
        over.remove();
        drop.remove();
    });
}
