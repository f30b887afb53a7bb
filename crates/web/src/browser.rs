//! Thin adapters over browser APIs: localStorage as a [`KeyValue`], the clock, file download,
//! the URL fragment. No logic lives here.

use wasm_bindgen::{JsCast, JsValue};

use crate::storage::KeyValue;

/// `window.localStorage`; every call degrades to "unavailable" instead of panicking.
pub struct LocalStorage(Option<web_sys::Storage>);

impl LocalStorage {
    pub fn open() -> Self {
        LocalStorage(web_sys::window().and_then(|w| w.local_storage().ok().flatten()))
    }
}

fn js_error_text(e: wasm_bindgen::JsValue) -> String {
    e.dyn_ref::<js_sys::Error>()
        .map(|e| String::from(e.name()))
        .or_else(|| e.as_string())
        .unwrap_or_else(|| "the browser refused".into())
}

impl KeyValue for LocalStorage {
    fn get(&self, key: &str) -> Option<String> {
        self.0.as_ref()?.get_item(key).ok().flatten()
    }
    fn set(&mut self, key: &str, value: &str) -> Result<(), String> {
        let s = self
            .0
            .as_ref()
            .ok_or("localStorage is not available in this browser or mode")?;
        s.set_item(key, value).map_err(js_error_text)
    }
    fn remove(&mut self, key: &str) {
        if let Some(s) = &self.0 {
            let _ = s.remove_item(key);
        }
    }
    fn keys(&self) -> Vec<String> {
        let Some(s) = &self.0 else { return Vec::new() };
        let n = s.length().unwrap_or(0);
        (0..n).filter_map(|i| s.key(i).ok().flatten()).collect()
    }
}

/// Resolves in a later task of the event loop (after the page has had a chance to repaint and
/// handle input): where long work yields between slices.
pub async fn next_task() {
    let promise = js_sys::Promise::new(&mut |resolve, _| {
        if let Some(w) = web_sys::window() {
            let _ = w.set_timeout_with_callback_and_timeout_and_arguments_0(&resolve, 0);
        }
    });
    let _ = wasm_bindgen_futures::JsFuture::from(promise).await;
}

/// Resolves at the next animation frame (after the page has drawn the one before).
pub async fn next_frame() {
    let promise = js_sys::Promise::new(&mut |resolve, _| {
        if let Some(w) = web_sys::window() {
            let _ = w.request_animation_frame(&resolve);
        }
    });
    let _ = wasm_bindgen_futures::JsFuture::from(promise).await;
}

/// Milliseconds since the Unix epoch.
pub fn now_ms() -> f64 {
    js_sys::Date::now()
}

/// A date for people, in the browser's locale.
pub fn local_date(ms: f64) -> String {
    if ms <= 0.0 {
        return "unknown date".into();
    }
    String::from(
        js_sys::Date::new(&wasm_bindgen::JsValue::from_f64(ms))
            .to_locale_string("default", &wasm_bindgen::JsValue::UNDEFINED),
    )
}

/// Offers `text` as a file download named `file_name`.
pub fn download(file_name: &str, text: &str, mime: &str) -> Result<(), String> {
    let fail = |what: &str| format!("could not export the file ({what})");
    let parts = js_sys::Array::of1(&wasm_bindgen::JsValue::from_str(text));
    let opts = web_sys::BlobPropertyBag::new();
    opts.set_type(mime);
    let blob = web_sys::Blob::new_with_str_sequence_and_options(&parts, &opts)
        .map_err(|_| fail("blob"))?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(|_| fail("object URL"))?;
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or_else(|| fail("no document"))?;
    let a: web_sys::HtmlAnchorElement = document
        .create_element("a")
        .map_err(|_| fail("link"))?
        .unchecked_into();
    a.set_href(&url);
    a.set_download(file_name);
    a.click();
    let _ = web_sys::Url::revoke_object_url(&url);
    Ok(())
}

/// Draws SVG markup onto a canvas at twice `width` × `height` (crisp on a projector) and
/// downloads it as a PNG file. The drawing happens once the image has loaded.
pub fn download_svg_as_png(
    file_name: &str,
    svg: &str,
    width: u32,
    height: u32,
) -> Result<(), String> {
    let fail = |what: &str| format!("could not export the image ({what})");
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or_else(|| fail("no document"))?;
    let img = web_sys::HtmlImageElement::new().map_err(|_| fail("image"))?;
    let src = format!(
        "data:image/svg+xml;charset=utf-8,{}",
        String::from(js_sys::encode_uri_component(svg))
    );
    let (name, image) = (file_name.to_string(), img.clone());
    let draw = wasm_bindgen::closure::Closure::once_into_js(move || {
        let canvas: web_sys::HtmlCanvasElement = match document.create_element("canvas") {
            Ok(c) => c.unchecked_into(),
            Err(_) => return,
        };
        canvas.set_width(2 * width);
        canvas.set_height(2 * height);
        let Some(ctx) = canvas
            .get_context("2d")
            .ok()
            .flatten()
            .and_then(|c| c.dyn_into::<web_sys::CanvasRenderingContext2d>().ok())
        else {
            return;
        };
        let (w, h) = (2.0 * width as f64, 2.0 * height as f64);
        if ctx
            .draw_image_with_html_image_element_and_dw_and_dh(&image, 0.0, 0.0, w, h)
            .is_err()
        {
            return;
        }
        let Ok(url) = canvas.to_data_url_with_type("image/png") else {
            return;
        };
        if let Ok(a) = document.create_element("a") {
            let a: web_sys::HtmlAnchorElement = a.unchecked_into();
            a.set_href(&url);
            a.set_download(&name);
            a.click();
        }
    });
    img.set_onload(Some(draw.unchecked_ref()));
    img.set_src(&src);
    Ok(())
}

/// The URL fragment without `#` (empty when none).
pub fn fragment() -> String {
    web_sys::window()
        .and_then(|w| w.location().hash().ok())
        .map(|h| h.trim_start_matches('#').to_string())
        .unwrap_or_default()
}

/// Whether `params` (a query or fragment without its `?`/`#`, `k=v` pairs joined by `&`) has
/// the pair `pair`.
fn has_pair(params: &str, pair: &str) -> bool {
    params.split('&').any(|kv| kv == pair)
}

/// The query without `?` (empty when none).
fn query() -> String {
    web_sys::window()
        .and_then(|w| w.location().search().ok())
        .map(|q| q.trim_start_matches('?').to_string())
        .unwrap_or_default()
}

/// The work-area tab the address names (`?tab=trajectory`, or `tab=…` among the fragment's
/// pairs).
pub fn requested_tab() -> Option<crate::tabs::Tab> {
    crate::tabs::Tab::from_params(&query(), &fragment())
}

/// Writes `tab` into the address (`?…&tab=…`, the fragment kept) without a new history entry,
/// so that a reload, a bookmark and a share link open on it.
pub fn show_tab_in_address(tab: crate::tabs::Tab) {
    let Some(window) = web_sys::window() else {
        return;
    };
    let l = window.location();
    let search = crate::tabs::query_with_tab(&query(), tab);
    let url = format!(
        "{}?{search}{}",
        l.pathname().unwrap_or_default(),
        l.hash().unwrap_or_default()
    );
    if let Ok(history) = window.history() {
        let _ = history.replace_state_with_url(&JsValue::NULL, "", Some(&url));
    }
}

/// Whether the page was opened with `?backend=gl`: the loader then runs the WebGL2 build and
/// the viewport goes straight to WebGL2.
pub fn webgl2_requested() -> bool {
    has_pair(&query(), "backend=gl")
}

/// Whether the page is embedded (`?embed=1`, or `embed=1` among the fragment's `&`-joined
/// pairs, as in `#d=…&embed=1`): only the 3D view and the joint sliders are shown.
pub fn embed_requested() -> bool {
    has_pair(&query(), "embed=1") || has_pair(&fragment(), "embed=1")
}

/// Reopens this page with `?backend=gl` added (fragment kept), so the loader runs the WebGL2
/// build. Returns false when the address could not be changed.
pub fn reopen_with_webgl2() -> bool {
    let Some(window) = web_sys::window() else {
        return false;
    };
    let l = window.location();
    let search = l.search().unwrap_or_default();
    let query = match search.trim_start_matches('?') {
        "" => "?backend=gl".to_string(),
        q => format!("?{q}&backend=gl"),
    };
    let url = format!(
        "{}{}{query}{}",
        l.origin().unwrap_or_default(),
        l.pathname().unwrap_or_default(),
        l.hash().unwrap_or_default()
    );
    l.replace(&url).is_ok()
}

/// This page's address without its fragment (the query, e.g. `?backend=gl`, is kept).
pub fn page_url() -> String {
    web_sys::window()
        .map(|w| {
            let l = w.location();
            format!(
                "{}{}{}",
                l.origin().unwrap_or_default(),
                l.pathname().unwrap_or_default(),
                l.search().unwrap_or_default()
            )
        })
        .unwrap_or_default()
}

/// A User Timing mark (`performance.mark`) for start-up traces: `linklab-start`, `linklab-mounted`,
/// `linklab-gpu-start`, `linklab-gpu-ready`, `linklab-first-frame`.
pub fn mark(name: &str) {
    if let Some(p) = web_sys::window().and_then(|w| w.performance()) {
        let _ = p.mark(name);
    }
}

/// The element an event was aimed at and its attribute `attr` (`data-action`, `data-field`):
/// how a template's one delegated handler tells its controls apart.
pub fn target_with(ev: &web_sys::Event, attr: &str) -> Option<(web_sys::Element, String)> {
    let el: web_sys::Element = ev.target()?.dyn_into().ok()?;
    let value = el.get_attribute(attr)?;
    Some((el, value))
}

/// The element an event was aimed at and its `data-action`, read by `parse` (an action enum's,
/// [`crate::actions`]): None where it has none; a key `parse` does not know is a bug (markup and
/// enum disagree), logged to the console, and None.
pub fn action<A>(
    ev: &web_sys::Event,
    parse: fn(&str) -> Option<A>,
) -> Option<(web_sys::Element, A)> {
    let (el, key) = target_with(ev, "data-action")?;
    match parse(&key) {
        Some(a) => Some((el, a)),
        None => {
            web_sys::console::error_1(&JsValue::from_str(&format!(
                "LinkLab bug: no action has the data-action key \"{key}\""
            )));
            None
        }
    }
}

/// The element at or around an event's target that carries the index attribute `attr`
/// (`data-link`, `data-wp`: a template row's), and that index.
pub fn indexed_target(ev: &web_sys::Event, attr: &str) -> Option<(web_sys::Element, usize)> {
    let target: web_sys::Element = ev.target()?.dyn_into().ok()?;
    let el = target.closest(&format!("[{attr}]")).ok()??;
    let i = el.get_attribute(attr)?.parse().ok()?;
    Some((el, i))
}

/// An edit in a template's row: the row's index (attribute `attr`), the edited control's
/// `data-field` and its value.
pub fn row_edit(ev: &web_sys::Event, attr: &str) -> Option<(usize, String, String)> {
    let (el, i) = indexed_target(ev, attr)?;
    let field = el.get_attribute("data-field").unwrap_or_default();
    let value = property(&el, "value").as_string().unwrap_or_default();
    Some((i, field, value))
}

/// Marks the rows under `root` (a template's `tr`s) whose index attribute `attr` is `selected`:
/// class `selected` and `aria-selected`.
pub fn mark_selected_rows(root: &web_sys::Element, attr: &str, selected: usize) {
    for tr in select_all(root, "tr") {
        let here = tr.get_attribute(attr).and_then(|v| v.parse::<usize>().ok()) == Some(selected);
        let _ = tr.class_list().toggle_with_force("selected", here);
        let _ = tr.set_attribute("aria-selected", if here { "true" } else { "false" });
    }
}

/// A property of a DOM object (`value`, `checked`); undefined when it has none.
pub fn property(obj: &JsValue, key: &str) -> JsValue {
    js_sys::Reflect::get(obj, &JsValue::from_str(key)).unwrap_or_default()
}

/// The elements under `root` that match the CSS `selector`, in document order.
pub fn select_all(root: &web_sys::Element, selector: &str) -> Vec<web_sys::Element> {
    // Through the property, which needs no web-sys NodeList binding.
    js_sys::Reflect::get(root, &JsValue::from_str("querySelectorAll"))
        .ok()
        .and_then(|f| f.dyn_into::<js_sys::Function>().ok())
        .and_then(|f| f.call1(root, &JsValue::from_str(selector)).ok())
        .map(|list| {
            js_sys::Array::from(&list)
                .iter()
                .filter_map(|e| e.dyn_into().ok())
                .collect()
        })
        .unwrap_or_default()
}

/// A picked or dropped file with its path in what was given: `webkitRelativePath` for a picked
/// folder's files (`SO100/assets/Base.stl`), else its name.
pub fn file_path(file: &web_sys::File) -> String {
    js_sys::Reflect::get(file, &"webkitRelativePath".into())
        .ok()
        .and_then(|p| p.as_string())
        .filter(|p| !p.is_empty())
        .unwrap_or_else(|| file.name())
}

/// The files of a drop, each with its path: a dropped folder is walked (every file under it,
/// its path from the folder's name down); dropped files are themselves. The entries are taken
/// at once (a drop's data is gone after its event), their files read later.
pub fn dropped(
    data: &web_sys::DataTransfer,
) -> impl std::future::Future<Output = Vec<(String, web_sys::File)>> {
    let items = data.items();
    let entries: Vec<web_sys::FileSystemEntry> = (0..items.length())
        .filter_map(|i| items.get(i))
        .filter_map(|item| item.webkit_get_as_entry().ok().flatten())
        .collect();
    let files: Vec<web_sys::File> = data
        .files()
        .map(|list| (0..list.length()).filter_map(|i| list.get(i)).collect())
        .unwrap_or_default();
    async move {
        if !entries.iter().any(|e| e.is_directory()) {
            return files.into_iter().map(|f| (f.name(), f)).collect();
        }
        let mut out = Vec::new();
        let mut stack = entries;
        while let Some(entry) = stack.pop() {
            if entry.is_directory() {
                let reader = entry
                    .unchecked_ref::<web_sys::FileSystemDirectoryEntry>()
                    .create_reader();
                // readEntries gives a batch a call, and an empty one at the end.
                loop {
                    let batch = callback_result(|ok, bad| {
                        reader.read_entries_with_callback_and_callback(ok, bad)
                    })
                    .await;
                    let batch = js_sys::Array::from(&batch.unwrap_or(JsValue::UNDEFINED));
                    if batch.length() == 0 {
                        break;
                    }
                    stack.extend(batch.iter().map(|e| e.unchecked_into()));
                }
            } else if let Ok(file) = callback_result(|ok, bad| {
                entry
                    .unchecked_ref::<web_sys::FileSystemFileEntry>()
                    .file_with_callback_and_callback(ok, bad);
                Ok(())
            })
            .await
            {
                let path = entry.full_path().trim_start_matches('/').to_string();
                out.push((path, file.unchecked_into()));
            }
        }
        out
    }
}

/// The value an old-style callback API passes to its success callback, or its error.
async fn callback_result(
    call: impl FnOnce(&js_sys::Function, &js_sys::Function) -> Result<(), JsValue>,
) -> Result<JsValue, JsValue> {
    let mut call = Some(call);
    let promise = js_sys::Promise::new(&mut |resolve, reject| {
        if let Some(call) = call.take() {
            if let Err(e) = call(&resolve, &reject) {
                let _ = reject.call1(&JsValue::NULL, &e);
            }
        }
    });
    wasm_bindgen_futures::JsFuture::from(promise).await
}

/// A file's bytes.
pub async fn file_bytes(file: &web_sys::File) -> Result<js_sys::Uint8Array, String> {
    let buffer = wasm_bindgen_futures::JsFuture::from(file.array_buffer())
        .await
        .map_err(|_| format!("{}: the file could not be read", file.name()))?;
    Ok(js_sys::Uint8Array::new(&buffer))
}
