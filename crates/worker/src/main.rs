//! LinkLab's compute worker. The page's app posts a job to `www/worker.js`, which runs it here,
//! off the main thread, so that a long computation never blocks the page: the trajectory plan of
//! `linklab plan`, the robot program of `linklab program`, the simulation of `linklab simulate`
//! (the same inputs, the same code) and the workspace sampling (and the cloud the viewport draws
//! of it), each reporting its progress as it goes; and what only a button needs, so that the
//! page's own wasm does without it: the share-link encoder (deflate, "Copy link"), the Toolbox
//! and URDF exports, the URDF import (its XML parser) and the conversions between the DH and
//! the general link forms.

#[cfg(any(target_family = "wasm", test))]
mod cloud;

#[cfg(target_family = "wasm")]
mod exports {
    use js_sys::{Array, Float32Array, Float64Array, Function, Object, Reflect, Uint32Array};
    use linklab_kin::sim::{pack, samples_csv, SimJob, SimRequest};
    use linklab_kin::trajectory::plan::PlanJob;
    use linklab_kin::{codec, program, Model, ValidationError};
    use wasm_bindgen::prelude::*;

    /// Samples (simulated, or Cartesian samples planned) between clock reads.
    const CHUNK: usize = 100;
    /// Least time between progress reports (ms).
    const PROGRESS_MS: f64 = 50.0;

    fn set(obj: &Object, key: &str, value: &JsValue) {
        // Setting a property of a plain object cannot fail.
        let _ = Reflect::set(obj, &JsValue::from_str(key), value);
    }

    /// A list of sentences as a JS array of strings.
    fn strings(v: &[String]) -> JsValue {
        v.iter()
            .map(|s| JsValue::from_str(s))
            .collect::<Array>()
            .into()
    }

    /// Every issue as `{path, message}`, for the app to show and mark.
    fn issues(e: ValidationError) -> JsValue {
        let list = Array::new();
        for i in e.issues {
            let o = Object::new();
            set(&o, "path", &i.path.into());
            set(&o, "message", &i.message.into());
            list.push(&o);
        }
        let out = Object::new();
        set(&out, "issues", &list);
        out.into()
    }

    /// Calls `progress(fraction)` when it is time to report.
    struct Reporter<'a> {
        progress: &'a Function,
        last_ms: f64,
    }

    impl Reporter<'_> {
        fn report(&mut self, fraction: f64) {
            let now = js_sys::Date::now();
            if now - self.last_ms > PROGRESS_MS {
                self.last_ms = now;
                let _ = self.progress.call1(&JsValue::NULL, &fraction.into());
            }
        }
    }

    /// Plans the design's trajectory (as `linklab plan` does) from the joint values `seed_json`
    /// (a JSON array), calling `progress(fraction)` now and then. Returns `{packed:
    /// Float64Array (PlannedTrajectory::pack), problems: [[string]]}`, or `{issues}`.
    #[wasm_bindgen]
    pub fn plan(design_json: &str, seed_json: &str, progress: &Function) -> JsValue {
        let model = match codec::parse_robot(design_json).and_then(Model::new) {
            Ok(m) => m,
            Err(e) => return issues(e),
        };
        let seed: Vec<f64> =
            serde_json::from_str(seed_json).unwrap_or_else(|_| model.robot().q_home());
        let spec = model.robot().trajectory.clone().unwrap_or_else(|| {
            linklab_kin::robot::TrajectorySpec {
                rate_hz: linklab_kin::robot::DEFAULT_RATE_HZ,
                waypoints: Vec::new(),
            }
        });
        let mut job = PlanJob::new(&model, spec, &seed);
        let mut reporter = Reporter {
            progress,
            last_ms: js_sys::Date::now(),
        };
        while !job.step(CHUNK) {
            reporter.report(job.progress());
        }
        planned(&job.finish()).into()
    }

    /// Samples the design's workspace (`linklab_kin::workspace`; `options_json` is
    /// `{"samples", "seed", "max_vertices"}`, the last only for a view that draws fewer) and
    /// builds its cloud for the viewport ([`crate::cloud`]). Returns `{whole, section:
    /// Float32Array (the renderer's line vertices), legend (HTML), samples, total (vertices
    /// before thinning)}`, or `{issues}`.
    #[wasm_bindgen]
    pub fn workspace(design_json: &str, options_json: &str, progress: &Function) -> JsValue {
        let model = match codec::parse_robot(design_json).and_then(Model::new) {
            Ok(m) => m,
            Err(e) => return issues(e),
        };
        let options: serde_json::Value = serde_json::from_str(options_json).unwrap_or_default();
        let samples = options["samples"]
            .as_u64()
            .map_or(linklab_kin::workspace::DEFAULT_SAMPLES, |n| n as usize);
        let seed = options["seed"].as_u64().unwrap_or(1);
        let mut job = linklab_kin::workspace::WorkspaceJob::new(&model, samples, seed);
        let mut reporter = Reporter {
            progress,
            last_ms: js_sys::Date::now(),
        };
        while !job.step(10 * CHUNK) {
            reporter.report(job.progress());
        }
        let packed = job.finish();
        let cloud = crate::cloud::cloud(
            &packed,
            model.t_world_base().translation.y as f32,
            linklab_kin::scene::arm_reach(&model) as f32,
            options["max_vertices"].as_u64().map(|n| n as usize),
        );
        let out = Object::new();
        for (key, vertices) in [("whole", &cloud.whole), ("section", &cloud.section)] {
            set(
                &out,
                key,
                &js_sys::Float32Array::from(vertices.as_slice()).into(),
            );
        }
        set(
            &out,
            "legend",
            &crate::cloud::legend_html(cloud.w_max).into(),
        );
        set(&out, "samples", &(cloud.samples as f64).into());
        // The vertices of the whole cloud before any thinning.
        set(&out, "total", &((2 * cloud.samples) as f64).into());
        out.into()
    }

    /// Runs the design's robot program (`linklab program`) from the joint values `q_json` (a JSON
    /// array), planning in slices and calling `progress(fraction)` now and then. Returns
    /// `{packed, problems}` as [`plan`] does, with `lines: Float64Array` (each way-point's
    /// program line, 0 for the start), `messages: [string]` (what went wrong, by line) and
    /// `carries: Float64Array` (`program::pack_carries`); or `{error: {line, column, message}}`
    /// for a program that cannot run, or `{issues}`.
    #[wasm_bindgen]
    pub fn program(design_json: &str, q_json: &str, progress: &Function) -> JsValue {
        let model = match codec::parse_robot(design_json).and_then(Model::new) {
            Ok(m) => m,
            Err(e) => return issues(e),
        };
        let text = model.robot().program.clone().unwrap_or_default();
        let q: Vec<f64> = serde_json::from_str(q_json)
            .ok()
            .filter(|q: &Vec<f64>| q.len() == model.dof())
            .unwrap_or_else(|| model.robot().q_home());
        let failed = |e: linklab_kin::program::ProgramError| {
            let o = Object::new();
            set(&o, "line", &(e.line as f64).into());
            set(&o, "column", &(e.column as f64).into());
            set(&o, "message", &e.message.into());
            let out = Object::new();
            set(&out, "error", &o);
            out.into()
        };
        let compiled = match program::prepare(&model, &text, &q) {
            Ok(c) => c,
            Err(e) => return failed(e),
        };
        let mut job = PlanJob::new(&model, compiled.spec.clone(), &q);
        let mut reporter = Reporter {
            progress,
            last_ms: js_sys::Date::now(),
        };
        while !job.step(CHUNK) {
            reporter.report(job.progress());
        }
        let run = match program::finish(&model, compiled, job.finish()) {
            Ok(r) => r,
            Err(e) => return failed(e),
        };
        let out = planned(&run.plan);
        let lines: Vec<f64> = run
            .compiled
            .lines
            .iter()
            .map(|l| l.map_or(0.0, |l| l as f64))
            .collect();
        set(&out, "lines", &Float64Array::from(lines.as_slice()).into());
        let messages: Array = run
            .compiled
            .problems(&run.plan)
            .into_iter()
            .map(JsValue::from)
            .collect();
        set(&out, "messages", &messages);
        set(
            &out,
            "carries",
            &Float64Array::from(program::pack_carries(&run.carries).as_slice()).into(),
        );
        out.into()
    }

    /// A plan as `{packed: Float64Array (PlannedTrajectory::pack), problems: [[string]]}`.
    fn planned(p: &linklab_kin::trajectory::plan::PlannedTrajectory) -> Object {
        let (packed, problems) = p.pack();
        let list = Array::new();
        for segment in problems {
            list.push(&segment.into_iter().map(JsValue::from).collect::<Array>());
        }
        let out = Object::new();
        set(
            &out,
            "packed",
            &Float64Array::from(packed.as_slice()).into(),
        );
        set(&out, "problems", &list);
        out
    }

    /// The share-link fragment (`linklab share encode`) of a design file (JSON) at the joint
    /// values `q_json` (a JSON array): `{fragment}`, or `{issues}`.
    #[wasm_bindgen]
    pub fn share(design_json: &str, q_json: &str, _progress: &Function) -> JsValue {
        let robot = match codec::parse_robot(design_json) {
            Ok(r) => r,
            Err(e) => return issues(e),
        };
        let q: Option<Vec<f64>> = serde_json::from_str(q_json).ok();
        let out = Object::new();
        set(
            &out,
            "fragment",
            &linklab_kin::share::encode(&robot, q.as_deref()).into(),
        );
        out.into()
    }

    /// The design file (JSON) as `kind`: `"py"` (`linklab export rtb`) or `"urdf"` (`linklab
    /// urdf export`). Returns `{text, omitted: [sentences: what the format leaves out]}`, or
    /// `{issues}`.
    #[wasm_bindgen]
    pub fn export_file(design_json: &str, kind: &str, _progress: &Function) -> JsValue {
        let model = match codec::parse_robot(design_json).and_then(Model::new) {
            Ok(m) => m,
            Err(e) => return issues(e),
        };
        let exported = match kind {
            "py" => linklab_kin::toolbox::script(&model),
            _ => linklab_kin::urdf::export(&model),
        };
        let out = Object::new();
        set(&out, "text", &exported.text.into());
        set(&out, "omitted", &strings(&exported.omitted));
        out.into()
    }

    /// An import's `design` (JSON), `chain` and `warnings` into `out`.
    fn set_imported(out: &Object, imported: &linklab_kin::urdf::Imported) {
        set(out, "design", &codec::robot_to_json(&imported.robot).into());
        set(out, "chain", &strings(&imported.chain));
        set(out, "warnings", &strings(&imported.warnings));
    }

    /// `linklab urdf import` of a URDF file's text, ending the chain at link `tip` (empty: the
    /// default). Returns `{design (JSON), chain: [link names], warnings: [sentences]}`, or
    /// `{error}`.
    #[wasm_bindgen]
    pub fn urdf_import(text: &str, tip: &str, _progress: &Function) -> JsValue {
        let out = Object::new();
        match linklab_kin::urdf::import(text, (!tip.is_empty()).then_some(tip)) {
            Ok(imported) => set_imported(&out, &imported),
            Err(e) => set(&out, "error", &e.into()),
        }
        out.into()
    }

    /// "Import URDF" of a folder's files or a `.zip` ([`linklab_package::read`]): `names` the
    /// files' paths, `blobs` their bytes (`Uint8Array`s), `tip` the chain's last link (empty: the
    /// default). Returns `{urdf (its path), design (JSON), chain, warnings, missing: [sentences],
    /// mesh_names, mesh_bounds (Float32Array, lo then hi a mesh), mesh_floats (Uint32Array, the
    /// length of each mesh's part of mesh_vertices), mesh_vertices (Float32Array)}`, or
    /// `{error}`.
    #[wasm_bindgen]
    pub fn urdf_package(names: Array, blobs: Array, tip: &str, _progress: &Function) -> JsValue {
        let out = Object::new();
        let files = names
            .iter()
            .zip(blobs.iter())
            .map(|(n, b)| {
                let bytes = js_sys::Uint8Array::new(&b).to_vec();
                (n.as_string().unwrap_or_default(), bytes)
            })
            .collect();
        let package = match linklab_package::read(files, (!tip.is_empty()).then_some(tip)) {
            Ok(p) => p,
            Err(e) => {
                set(&out, "error", &e.into());
                return out.into();
            }
        };
        set_imported(&out, &package.imported);
        set(&out, "urdf", &package.urdf.as_str().into());
        set(&out, "missing", &strings(&package.missing));
        let meshes = &package.meshes;
        let names: Vec<String> = meshes.iter().map(|(n, _)| n.clone()).collect();
        let bounds: Vec<f32> = meshes
            .iter()
            .flat_map(|(_, m)| m.lo.into_iter().chain(m.hi))
            .collect();
        let sizes: Vec<u32> = meshes
            .iter()
            .map(|(_, m)| m.vertices.len() as u32)
            .collect();
        let all: Vec<f32> = meshes
            .iter()
            .flat_map(|(_, m)| m.vertices.clone())
            .collect();
        set(&out, "mesh_names", &strings(&names));
        set(&out, "mesh_bounds", &Float32Array::from(&bounds[..]));
        set(&out, "mesh_floats", &Uint32Array::from(&sizes[..]));
        set(&out, "mesh_vertices", &Float32Array::from(&all[..]));
        out.into()
    }

    /// The design file (JSON) converted `to` `"dh"` (standard DH, `linklab convert dh`) or
    /// `"general"`. Returns `{design (JSON)}`, or `{error}` (saying which joints cannot be).
    #[wasm_bindgen]
    pub fn convert(design_json: &str, to: &str, _progress: &Function) -> JsValue {
        let out = Object::new();
        let converted = codec::parse_robot(design_json)
            .map_err(|e| e.to_string())
            .and_then(|robot| match to {
                "dh" => linklab_kin::general::to_dh(&robot),
                _ => Ok(linklab_kin::general::from_dh(&robot)),
            });
        match converted {
            Ok(robot) => set(&out, "design", &codec::robot_to_json(&robot).into()),
            Err(e) => set(&out, "error", &e.into()),
        }
        out.into()
    }

    /// Runs a `linklab simulate` request (JSON) on a design file (JSON), calling
    /// `progress(fraction)` now and then. Returns `{packed: Float64Array (sim::pack), csv,
    /// stop: {t, joint, message} | null}`, or `{issues: [{path, message}]}` when the design or the
    /// request is refused.
    #[wasm_bindgen]
    pub fn simulate(design_json: &str, request_json: &str, progress: &Function) -> JsValue {
        let resolved = codec::parse_robot(design_json)
            .and_then(|design| SimRequest::parse(request_json)?.resolve(&design));
        let (model, spec, reference) = match resolved {
            Ok(r) => r,
            Err(e) => return issues(e),
        };
        let mut job = match SimJob::new(&model, &spec, reference) {
            Ok(job) => job,
            Err(e) => return issues(e),
        };
        let mut reporter = Reporter {
            progress,
            last_ms: js_sys::Date::now(),
        };
        while !job.step(CHUNK) {
            reporter.report(job.progress());
        }
        let run = job.finish();
        let out = Object::new();
        set(
            &out,
            "packed",
            &Float64Array::from(pack(&run).as_slice()).into(),
        );
        set(&out, "csv", &samples_csv(&run).into());
        let stop = match &run.stop {
            Some(s) => {
                let o = Object::new();
                set(&o, "t", &s.t_s.into());
                set(
                    &o,
                    "joint",
                    &s.joint.map_or(JsValue::NULL, |j| (j as f64).into()),
                );
                set(&o, "message", &s.to_string().into());
                o.into()
            }
            None => JsValue::NULL,
        };
        set(&out, "stop", &stop);
        out.into()
    }
}

fn main() {
    #[cfg(not(target_family = "wasm"))]
    eprintln!("linklab-worker runs in the browser, in a Web Worker: build it with `trunk build` (see README.md).");
}
