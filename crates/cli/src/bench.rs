//! `linklab bench`: times the library in-process on a seeded pool of configurations.

use std::hint::black_box;
use std::io::Write;
use std::time::Instant;

use linklab_kin::dynamics::{inertia_matrix, rne, RneTerms};
use linklab_kin::rng::benchmark_pool;
use linklab_kin::sim::{benchmark_case, simulate};
use linklab_kin::trajectory::plan::{benchmark_start, plan};
use linklab_kin::{fk, ik, jacobian, Data, Model};
use nalgebra::DMatrix;

/// Configurations in the pool (cycled so no result can be hoisted out of the loop).
const POOL: usize = 256;
/// Timed batches per operation; each batch runs enough calls to last ≥ 1 ms.
const BATCHES: usize = 41;
/// IK targets for the success-rate run.
pub const IK_SAMPLES: usize = 10_000;

fn time_op(mut f: impl FnMut(usize)) -> (f64, f64) {
    // Calibrate the batch length to about a millisecond.
    let mut calls = 1usize;
    loop {
        let t = Instant::now();
        for k in 0..calls {
            f(k);
        }
        if t.elapsed().as_secs_f64() > 1e-3 || calls > 1 << 24 {
            break;
        }
        calls *= 2;
    }
    let mut per_call: Vec<f64> = (0..BATCHES)
        .map(|b| {
            let t = Instant::now();
            for k in 0..calls {
                f(b * calls + k);
            }
            t.elapsed().as_nanos() as f64 / calls as f64
        })
        .collect();
    per_call.sort_by(f64::total_cmp);
    (per_call[BATCHES / 2], per_call[0])
}

/// Samples in the planned Cartesian line.
const PLAN_SAMPLES: usize = 1000;

pub fn run(model: &Model, json: bool) {
    let n = model.dof();
    let (pool, qd) = benchmark_pool(model, POOL);
    let mut data = Data::new(model);
    let mut tau = vec![0.0; n];
    let mut m = DMatrix::zeros(n, n);
    let terms = RneTerms::full(model);
    let name = &model.robot().name;
    let report = |op: &str, (median, min): (f64, f64), extra: String| {
        let line = if json {
            let robot = serde_json::to_string(name).unwrap_or_default();
            format!("{{\"robot\":{robot},\"op\":\"{op}\",\"ns_median\":{median:.1},\"ns_min\":{min:.1}{extra}}}")
        } else {
            format!("{name:<24} {op:<12} median {median:>10.1} ns   min {min:>10.1} ns{extra}")
        };
        // A closed pipe (`| head`) just ends the report.
        let mut out = std::io::stdout().lock();
        if writeln!(out, "{line}").and_then(|_| out.flush()).is_err() {
            std::process::exit(0);
        }
    };
    report(
        "fk",
        time_op(|k| {
            black_box(fk::end_effector(model, black_box(&pool[k % POOL])));
        }),
        String::new(),
    );
    report(
        "fk_jacobian",
        time_op(|k| {
            black_box(jacobian::jacob0(
                model,
                &mut data,
                black_box(&pool[k % POOL]),
            ));
            black_box(&data.jacob0);
        }),
        String::new(),
    );
    report(
        "rne",
        time_op(|k| {
            let q = &pool[k % POOL];
            rne(
                model,
                &mut data,
                black_box(q),
                &qd[k % POOL],
                &qd[(k + 1) % POOL],
                terms,
                &mut tau,
            );
            black_box(&tau);
        }),
        String::new(),
    );
    report(
        "inertia",
        time_op(|k| {
            inertia_matrix(model, &mut data, black_box(&pool[k % POOL]), &mut m);
            black_box(&m);
        }),
        String::new(),
    );
    let (spec, seed) = benchmark_start(model, &pool, PLAN_SAMPLES);
    let mut computed = false;
    let timing = time_op(|_| {
        let p = plan(model, &spec, &seed);
        computed = p.segments.iter().all(|s| s.computed) && p.samples.t.len() == PLAN_SAMPLES;
        black_box(&p);
    });
    let extra = if json {
        format!(",\"samples\":{PLAN_SAMPLES},\"computed\":{computed}")
    } else {
        format!("   {PLAN_SAMPLES} samples, computed: {computed}")
    };
    report("plan_cartesian", timing, extra);
    let (spec, reference) = benchmark_case(model);
    let (mut samples, mut stop) = (0, None);
    let timing = time_op(|_| {
        let run = simulate(model, &spec, reference.clone()).expect("the benchmark case is valid");
        (samples, stop) = match &run.stop {
            None => (run.samples.len(), None),
            Some(s) => (
                0,
                Some(format!("stopped at t = {} s: {}", s.t_s, s.message)),
            ),
        };
        black_box(&run);
    });
    let realtime = spec.duration_s * 1e9 / timing.0;
    let extra = match (json, stop) {
        (true, None) => format!(",\"samples\":{samples},\"x_realtime\":{realtime:.0}"),
        (true, Some(stop)) => format!(
            ",\"samples\":0,\"stopped\":{}",
            serde_json::to_string(&stop).unwrap_or_default()
        ),
        (false, None) => format!(
            "   1 s at 1 ms RK4, computed torque: {samples} samples, {realtime:.0}× real time"
        ),
        (false, Some(stop)) => format!("   1 s at 1 ms RK4, computed torque: {stop}"),
    };
    report("simulate", timing, extra);
    let stats = ik::trac_ik_protocol(model, IK_SAMPLES, 7);
    let extra = if json {
        format!(
            ",\"success_rate\":{:.5},\"ns_mean\":{:.1},\"samples\":{}",
            stats.success_rate, stats.ns_mean, stats.samples
        )
    } else {
        format!(
            "   mean {:.1} ns   success {:.2} % of {}",
            stats.ns_mean,
            100.0 * stats.success_rate,
            stats.samples
        )
    };
    report("ik", (stats.ns_median, stats.ns_min), extra);
}
