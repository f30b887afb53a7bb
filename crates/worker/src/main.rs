//! LinkLab's compute worker. The page's app posts a [`Job`] to `www/worker.js`, which runs it
//! here, off the main thread, so that a long computation never blocks the page: the trajectory
//! plan of `linklab plan`, the robot program of `linklab program`, the simulation of `linklab
//! simulate` (the same inputs, the same code) and the workspace sampling (and the cloud the
//! viewport draws of it), each reporting its progress as it goes; any operation of the API by
//! name (`Job::Call`, answered as `linklab` answers it); and what only a button needs, so that
//! the page's own wasm does without it: the share-link encoder (deflate, "Copy link"), the
//! Toolbox and URDF exports, the URDF import (its XML parser) and the conversions between the
//! DH and the general link forms.
//!
//! [`Job`]: linklab_kin::api::job::Job

mod cloud;
mod jobs;

#[cfg(target_family = "wasm")]
mod exports {
    use js_sys::{Array, Float32Array, Float64Array, Function, Object, Reflect, Uint8Array};
    use linklab_kin::api::job::{Job, JobReply};
    use wasm_bindgen::prelude::*;

    /// Least time between progress reports (ms).
    const PROGRESS_MS: f64 = 50.0;

    fn set(obj: &Object, key: &str, value: &JsValue) {
        // Setting a property of a plain object cannot fail.
        let _ = Reflect::set(obj, &JsValue::from_str(key), value);
    }

    /// Runs the job `job` (its JSON), with `files` (`Uint8Array`s, a package's files) and
    /// `progress(fraction)` called now and then. Returns `{reply (JSON), f64: [Float64Array],
    /// f32: [Float32Array]}`: the [`JobReply`] and the arrays that travel beside it.
    #[wasm_bindgen]
    pub fn run(job: &str, files: Array, progress: &Function) -> JsValue {
        let mut last_ms = js_sys::Date::now();
        let mut report = |fraction: f64| {
            let now = js_sys::Date::now();
            if now - last_ms > PROGRESS_MS {
                last_ms = now;
                let _ = progress.call1(&JsValue::NULL, &fraction.into());
            }
        };
        let mut reply = match Job::parse(job) {
            Ok(job) => {
                let files = files.iter().map(|b| Uint8Array::new(&b).to_vec()).collect();
                crate::jobs::run(job, files, &mut report)
            }
            Err(e) => JobReply::from(e),
        };
        let arrays = reply.take_arrays();
        let out = Object::new();
        set(&out, "reply", &reply.to_json().into());
        let f64s: Array = (arrays.f64s.iter())
            .map(|v| JsValue::from(Float64Array::from(v.as_slice())))
            .collect();
        let f32s: Array = (arrays.f32s.iter())
            .map(|v| JsValue::from(Float32Array::from(v.as_slice())))
            .collect();
        set(&out, "f64", &f64s);
        set(&out, "f32", &f32s);
        out.into()
    }
}

fn main() {
    #[cfg(not(target_family = "wasm"))]
    eprintln!("linklab-worker runs in the browser, in a Web Worker: build it with `trunk build` (see README.md).");
}
