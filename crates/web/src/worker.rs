//! The compute worker from the page's side: one module Web Worker (`www/worker.js` running the
//! `linklab-worker` wasm, whose URLs the page's loader names in `window.LINKLAB_WORKER`), started
//! on first use. [`run`] posts a job and awaits its result, hearing its progress; [`cancel`]
//! ends the worker (the next job starts a fresh one).

use std::cell::RefCell;

use js_sys::{Array, Function, Object, Promise, Reflect};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use wasm_bindgen_futures::JsFuture;
use web_sys::{MessageEvent, Worker, WorkerOptions, WorkerType};

/// The worker, the handler of its current job and that job's `reject`.
struct Running {
    worker: Worker,
    _on_message: Option<Closure<dyn FnMut(MessageEvent)>>,
    reject: Option<Function>,
}

thread_local! {
    static WORKER: RefCell<Option<Running>> = const { RefCell::new(None) };
}

fn get(obj: &JsValue, key: &str) -> JsValue {
    Reflect::get(obj, &JsValue::from_str(key)).unwrap_or(JsValue::UNDEFINED)
}

fn text(v: &JsValue) -> String {
    v.as_string()
        .unwrap_or_else(|| String::from(js_sys::Object::from(v.clone()).to_string()))
}

/// The worker's file URLs, as the page's loader named them.
fn urls() -> Result<JsValue, String> {
    let window = web_sys::window().ok_or("no window")?;
    let urls = get(&window, "LINKLAB_WORKER");
    if urls.is_undefined() {
        return Err("this page does not name the compute worker (LINKLAB_WORKER)".into());
    }
    Ok(urls)
}

/// Runs `op` of the worker with `args` (then a progress callback, which calls `progress`).
/// Errors: the worker could not start, failed, or was cancelled.
pub async fn run(
    op: &str,
    args: Array,
    progress: impl Fn(f64) + 'static,
) -> Result<JsValue, String> {
    let urls = urls()?;
    if WORKER.with(|w| w.borrow().as_ref().is_some_and(|r| r.reject.is_some())) {
        return Err(BUSY.into());
    }
    let worker = WORKER.with(|w| w.borrow().as_ref().map(|r| r.worker.clone()));
    let worker = match worker {
        Some(w) => w,
        None => {
            let options = WorkerOptions::new();
            options.set_type(WorkerType::Module);
            let w = Worker::new_with_options(&text(&get(&urls, "script")), &options)
                .map_err(|e| format!("the compute worker could not start: {}", text(&e)))?;
            WORKER.with(|slot| {
                *slot.borrow_mut() = Some(Running {
                    worker: w.clone(),
                    _on_message: None,
                    reject: None,
                })
            });
            w
        }
    };
    let progress = std::rc::Rc::new(progress);
    let done = Promise::new(&mut |resolve, reject| {
        let rejected = reject.clone();
        let progress = progress.clone();
        let on_message = Closure::<dyn FnMut(MessageEvent)>::new(move |ev: MessageEvent| {
            let data = ev.data();
            let p = get(&data, "progress");
            if let Some(f) = p.as_f64() {
                progress(f);
            } else {
                // The job is over: the worker is free for the next one.
                WORKER.with(|w| {
                    if let Some(r) = w.borrow_mut().as_mut() {
                        r.reject = None;
                    }
                });
                let result = get(&data, "result");
                if result.is_undefined() {
                    let _ = rejected.call1(&JsValue::NULL, &get(&data, "error"));
                } else {
                    let _ = resolve.call1(&JsValue::NULL, &result);
                }
            }
        });
        worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
        let on_error = reject.clone();
        worker.set_onerror(Some(&on_error));
        WORKER.with(|slot| {
            if let Some(r) = slot.borrow_mut().as_mut() {
                r._on_message = Some(on_message);
                r.reject = Some(reject);
            }
        });
    });
    let message = Object::new();
    for (key, value) in [
        ("urls", urls),
        ("op", JsValue::from_str(op)),
        ("args", args.into()),
    ] {
        let _ = Reflect::set(&message, &JsValue::from_str(key), &value);
    }
    worker
        .post_message(&message)
        .map_err(|e| format!("the compute worker refused the job: {}", text(&e)))?;
    JsFuture::from(done).await.map_err(|e| {
        let message = get(&e, "message");
        text(if message.is_undefined() { &e } else { &message })
    })
}

/// A job that takes longer than this (ms) shows its progress bar (and "Cancel").
pub const SHOW_PROGRESS_MS: f64 = 100.0;

/// Runs `op` with two text arguments, showing its progress in `progress` once it has taken
/// [`SHOW_PROGRESS_MS`], and clearing it at the end.
pub async fn run_showing(
    op: &str,
    (a, b): (String, String),
    progress: leptos::prelude::RwSignal<Option<f64>>,
) -> Result<JsValue, String> {
    use leptos::prelude::Set;
    let start = crate::browser::now_ms();
    let result = run(op, Array::of2(&a.into(), &b.into()), move |f| {
        if crate::browser::now_ms() - start > SHOW_PROGRESS_MS {
            progress.set(Some(f));
        }
    })
    .await;
    progress.set(None);
    result
}

/// The error of a job that [`cancel`] ended.
pub const CANCELLED: &str = "cancelled";
/// The error of a job posted while another runs.
pub const BUSY: &str = "the compute worker is busy with another job: wait for it, or cancel it";

/// The issues of a result that is `{issues: [{path, message}]}` (a refused design or request).
pub fn issues(result: &JsValue) -> Option<Vec<linklab_kin::Issue>> {
    let list = get(result, "issues");
    if !list.is_object() {
        return None;
    }
    Some(
        Array::from(&list)
            .iter()
            .map(|i| linklab_kin::Issue {
                path: text(&get(&i, "path")),
                message: text(&get(&i, "message")),
            })
            .collect(),
    )
}

/// The numbers of the Float64Array at `key` of a result.
pub fn numbers(result: &JsValue, key: &str) -> Vec<f64> {
    js_sys::Float64Array::from(get(result, key)).to_vec()
}

/// The string at `key` of a result (empty when there is none).
pub fn string(result: &JsValue, key: &str) -> String {
    text_at(result, key).unwrap_or_default()
}

/// The string at `key` of a result, when there is one.
pub fn text_at(result: &JsValue, key: &str) -> Option<String> {
    get(result, key).as_string()
}

/// The array of strings at `key` of a result.
pub fn strings(result: &JsValue, key: &str) -> Vec<String> {
    Array::from(&get(result, key))
        .iter()
        .map(|s| text(&s))
        .collect()
}

/// The array of arrays of strings at `key` of a result.
pub fn string_lists(result: &JsValue, key: &str) -> Vec<Vec<String>> {
    Array::from(&get(result, key))
        .iter()
        .map(|row| Array::from(&row).iter().map(|s| text(&s)).collect())
        .collect()
}

/// The message at `key.message` of a result, when there is one.
pub fn message_of(result: &JsValue, key: &str) -> Option<String> {
    get(&get(result, key), "message").as_string()
}

/// Ends the worker and its job (which fails with [`CANCELLED`]).
pub fn cancel() {
    if let Some(r) = WORKER.with(|w| w.borrow_mut().take()) {
        r.worker.terminate();
        if let Some(reject) = r.reject {
            let _ = reject.call1(&JsValue::NULL, &JsValue::from_str(CANCELLED));
        }
    }
}
