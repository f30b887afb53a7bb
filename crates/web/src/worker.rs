//! The compute worker from the page's side: one module Web Worker (`www/worker.js` running the
//! `linklab-worker` wasm, whose URLs the page's loader names in `window.LINKLAB_WORKER`), started
//! on first use. [`run`] posts a [`Job`] and awaits its [`JobReply`], hearing its progress;
//! [`cancel`] ends the worker (the next job starts a fresh one, and the cancelled one ends
//! with [`JobError::Cancelled`]).

use std::cell::{Cell, RefCell};

use js_sys::{Array, Float32Array, Float64Array, Function, Object, Promise, Reflect};
use linklab_kin::api::job::{Arrays, Job, JobReply};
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
    /// How many times [`cancel`] has ended a worker: a job that fails after this changed was
    /// cancelled.
    static CANCELS: Cell<u32> = const { Cell::new(0) };
}

/// Why a job has no reply.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum JobError {
    /// [`cancel`] ended it.
    Cancelled,
    /// Another job is running.
    Busy,
    /// The worker could not start, failed, or sent a reply that does not read.
    Failed(String),
}

impl std::fmt::Display for JobError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            JobError::Cancelled => write!(f, "cancelled"),
            JobError::Busy => write!(
                f,
                "the compute worker is busy with another job: wait for it, or cancel it"
            ),
            JobError::Failed(e) => write!(f, "{e}"),
        }
    }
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

/// Runs `job` in the worker (with `files`, a package's bytes), calling `progress(fraction)` as
/// it goes.
pub async fn run(
    job: &Job,
    files: Array,
    progress: impl Fn(f64) + 'static,
) -> Result<JobReply, JobError> {
    run_job(job, files, std::rc::Rc::new(progress)).await
}

/// [`run`], once for every caller's `progress`.
async fn run_job(
    job: &Job,
    files: Array,
    progress: std::rc::Rc<dyn Fn(f64)>,
) -> Result<JobReply, JobError> {
    let urls = urls().map_err(JobError::Failed)?;
    if WORKER.with(|w| w.borrow().as_ref().is_some_and(|r| r.reject.is_some())) {
        return Err(JobError::Busy);
    }
    let cancels = CANCELS.with(Cell::get);
    let worker = WORKER.with(|w| w.borrow().as_ref().map(|r| r.worker.clone()));
    let worker = match worker {
        Some(w) => w,
        None => {
            let options = WorkerOptions::new();
            options.set_type(WorkerType::Module);
            let w =
                Worker::new_with_options(&text(&get(&urls, "script")), &options).map_err(|e| {
                    JobError::Failed(format!("the compute worker could not start: {}", text(&e)))
                })?;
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
    let done = Promise::new(&mut |resolve, reject| {
        let rejected = reject.clone();
        let progress = progress.clone();
        let on_message = Closure::<dyn FnMut(MessageEvent)>::new(move |ev: MessageEvent| {
            let data = ev.data();
            if let Some(f) = get(&data, "progress").as_f64() {
                return progress(f);
            }
            // The job is over: the worker is free for the next one.
            WORKER.with(|w| {
                if let Some(r) = w.borrow_mut().as_mut() {
                    r.reject = None;
                }
            });
            let error = get(&data, "error");
            if error.is_undefined() {
                let _ = resolve.call1(&JsValue::NULL, &data);
            } else {
                let _ = rejected.call1(&JsValue::NULL, &error);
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
        ("job", JsValue::from_str(&job.to_json())),
        ("files", files.into()),
    ] {
        let _ = Reflect::set(&message, &JsValue::from_str(key), &value);
    }
    worker.post_message(&message).map_err(|e| {
        JobError::Failed(format!("the compute worker refused the job: {}", text(&e)))
    })?;
    let data = JsFuture::from(done).await.map_err(|e| {
        if CANCELS.with(Cell::get) != cancels {
            return JobError::Cancelled;
        }
        let message = get(&e, "message");
        JobError::Failed(text(if message.is_undefined() { &e } else { &message }))
    })?;
    let arrays = Arrays {
        f64s: (Array::from(&get(&data, "f64")).iter())
            .map(|a| Float64Array::from(a).to_vec())
            .collect(),
        f32s: (Array::from(&get(&data, "f32")).iter())
            .map(|a| Float32Array::from(a).to_vec())
            .collect(),
    };
    let reply = get(&data, "reply").as_string().unwrap_or_default();
    JobReply::parse(&reply, arrays).map_err(JobError::Failed)
}

/// A job that takes longer than this (ms) shows its progress bar (and "Cancel").
pub const SHOW_PROGRESS_MS: f64 = 100.0;

/// Runs `job`, showing its progress in `progress` once it has taken [`SHOW_PROGRESS_MS`], and
/// clearing it at the end.
pub async fn run_showing(
    job: &Job,
    progress: leptos::prelude::RwSignal<Option<f64>>,
) -> Result<JobReply, JobError> {
    use leptos::prelude::Set;
    let start = crate::browser::now_ms();
    let result = run(job, Array::new(), move |f| {
        if crate::browser::now_ms() - start > SHOW_PROGRESS_MS {
            progress.set(Some(f));
        }
    })
    .await;
    progress.set(None);
    result
}

/// Ends the worker and its job (which fails with [`JobError::Cancelled`]).
pub fn cancel() {
    if let Some(r) = WORKER.with(|w| w.borrow_mut().take()) {
        r.worker.terminate();
        CANCELS.with(|c| c.set(c.get() + 1));
        if let Some(reject) = r.reject {
            let _ = reject.call0(&JsValue::NULL);
        }
    }
}
