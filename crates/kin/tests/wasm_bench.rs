//! The hot paths timed inside headless Chromium (wasm32), printed as medians so the browser
//! figures sit next to the native criterion ones. Runs with the browser tests; asserts only that
//! the timings are sane (finite, positive) — the figures are for the issue notes.
#![cfg(target_family = "wasm")]

use linklab_kin::dynamics::{inertia_matrix, rne, RneTerms};
use linklab_kin::ik::{IkOptions, IkSolver, IkTarget, LevenbergMarquardt};
use linklab_kin::trajectory::plan::{benchmark_start, plan};
use linklab_kin::{fk, jacobian, presets, Data, Model, Pose};
use nalgebra::DMatrix;
use wasm_bindgen::prelude::*;
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

#[wasm_bindgen]
extern "C" {
    #[wasm_bindgen(js_namespace = performance, js_name = now)]
    fn now_ms() -> f64;
    #[wasm_bindgen(js_namespace = console, js_name = log)]
    fn log(s: &str);
}

/// Median ns per call over 21 batches, each of enough calls to last at least 5 ms
/// (performance.now() is coarsened to 0.1 ms on a page that is not cross-origin isolated).
/// Finding that count runs the call for about as long again first, which lets the engine tier
/// the code up to its optimising compiler.
fn median_ns(mut f: impl FnMut(usize)) -> f64 {
    let mut calls = 1usize;
    loop {
        let t0 = now_ms();
        for k in 0..calls {
            f(k);
        }
        if now_ms() - t0 >= 5.0 {
            break;
        }
        calls *= 2;
    }
    let mut v: Vec<f64> = (0..21)
        .map(|b| {
            let t0 = now_ms();
            for k in 0..calls {
                f(b * calls + k);
            }
            (now_ms() - t0) * 1e6 / calls as f64
        })
        .collect();
    v.sort_by(f64::total_cmp);
    v[10]
}

/// Configurations cycled through, as `linklab bench`'s (same count and seed).
const POOL: usize = 256;

/// Every preset's hot paths, timed as `linklab bench` times them (the same pool of
/// configurations and velocities): a line per preset, and a JSON line per operation
/// (`{"wasm":true,"robot","op","ns_median"}`, the ops named as in `linklab bench --json`) for
/// `scripts/bench/wasm-vs-native.sh`. Every preset runs once to warm the engine up, then once
/// to be reported.
///
/// Ignored in the regular run (debug wasm is slow and its timings meaningless); run it with
/// `cargo test --release --target wasm32-unknown-unknown -p linklab-kin --test wasm_bench -- --include-ignored --nocapture`.
#[wasm_bindgen_test]
#[ignore]
fn wasm_hot_path_medians() {
    for report in [false, true] {
        for preset in presets::PRESETS {
            hot_paths(&Model::new(preset.robot()).unwrap(), preset.key, report);
        }
    }
}

fn hot_paths(model: &Model, key: &str, report: bool) {
    let n = model.dof();
    let (pool, qd) = linklab_kin::rng::benchmark_pool(model, POOL);
    let mut data = Data::new(model);
    let mut tau = vec![0.0; n];
    let mut m = DMatrix::zeros(n, n);
    let terms = RneTerms::full(model);
    let mut sink = 0.0;
    let fk_ns = median_ns(|k| sink += fk::end_effector(model, &pool[k % POOL]).translation.x);
    let fkj_ns = median_ns(|k| {
        sink += jacobian::jacob0(model, &mut data, &pool[k % POOL])
            .translation
            .y
            + data.jacob0[(0, 0)]
    });
    let rne_ns = median_ns(|k| {
        let (q, qd_k, qdd_k) = (&pool[k % POOL], &qd[k % POOL], &qd[(k + 1) % POOL]);
        rne(model, &mut data, q, qd_k, qdd_k, terms, &mut tau);
        sink += tau[0];
    });
    let crba_ns = median_ns(|k| {
        inertia_matrix(model, &mut data, &pool[k % POOL], &mut m);
        sink += m[(0, 0)];
    });
    let mut solver = LevenbergMarquardt::new(model);
    let targets: Vec<Pose> = pool.iter().map(|q| fk::end_effector(model, q)).collect();
    let mid = model.q_mid();
    let ik_ns = median_ns(|k| {
        sink += solver
            .solve(
                &IkTarget::pose(targets[k % POOL]),
                &mid,
                &IkOptions::default(),
            )
            .pos_err_m
    });
    // The planning benchmark: a 1000-sample Cartesian line with torques (as `linklab bench`).
    let (line_spec, start) = benchmark_start(model, &pool, 1000);
    let plan_ns = median_ns(|_| sink += plan(model, &line_spec, &start).tau.len() as f64);
    let line = format!(
        "wasm bench {key}: fk {fk_ns:.0} ns, fk+jacobian {fkj_ns:.0} ns, rne {rne_ns:.0} ns, inertia {crba_ns:.0} ns, ik {:.1} µs, plan 1000-sample Cartesian line {:.2} ms (medians)",
        ik_ns / 1000.0,
        plan_ns / 1e6
    );
    assert!(sink.is_finite());
    for v in [fk_ns, fkj_ns, rne_ns, crba_ns, ik_ns, plan_ns] {
        assert!(v.is_finite() && v > 0.0, "{line}");
    }
    if report {
        log(&line);
        let robot = &model.robot().name;
        for (op, ns) in [
            ("fk", fk_ns),
            ("fk_jacobian", fkj_ns),
            ("rne", rne_ns),
            ("inertia", crba_ns),
            ("plan_cartesian", plan_ns),
        ] {
            log(&format!(
                "{{\"wasm\":true,\"robot\":\"{robot}\",\"op\":\"{op}\",\"ns_median\":{ns:.1}}}"
            ));
        }
    }
}

/// `linklab bench`'s `simulate` case in the browser: 1 s of the Puma 560 at 1 ms RK4 under
/// computed torque. Ignored like the one above; the same command runs it.
#[wasm_bindgen_test]
#[ignore]
fn wasm_simulate_median() {
    let model = Model::new(presets::robot("puma560").unwrap()).unwrap();
    let (spec, reference) = linklab_kin::sim::benchmark_case(&model);
    let mut samples = 0;
    let ns = median_ns(|_| {
        let run = linklab_kin::sim::simulate(&model, &spec, reference.clone()).unwrap();
        samples = run.samples.len();
    });
    let line = format!(
        "wasm bench puma560: simulate 1 s at 1 ms RK4, computed torque {:.2} ms ({samples} samples, {:.0}× real time; median)",
        ns / 1e6,
        spec.duration_s * 1e9 / ns
    );
    log(&line);
    assert!(ns.is_finite() && ns > 0.0 && samples == 1001, "{line}");
}

/// 100,000 workspace samples of the Puma 560 (what the app's "Workspace" takes, in its worker).
/// Ignored like the ones above; the same command runs it.
#[wasm_bindgen_test]
#[ignore]
fn wasm_workspace_100k() {
    let model = Model::new(presets::robot("puma560").unwrap()).unwrap();
    let mut points = 0;
    let ns = median_ns(|k| {
        points = linklab_kin::workspace::sample(&model, 100_000, k as u64).len();
    });
    let line = format!(
        "wasm bench puma560: workspace 100,000 samples {:.0} ms (median)",
        ns / 1e6
    );
    log(&line);
    assert!(ns.is_finite() && points == 400_000, "{line}");
}
