//! Criterion benches of the hot paths on seeded configurations: FK, FK + Jacobian, RNE, CRBA for
//! UR5 and Panda, and FK / RNE at 6, 60 and 600 links to show linear cost.
//! Run: `cargo bench -p linklab-kin --bench kin`.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use linklab_kin::dynamics::{inertia_matrix, rne, RneTerms};
use linklab_kin::rng::SplitMix64;
use linklab_kin::robot::{JointType, Link, Robot};
use linklab_kin::{fk, jacobian, presets, Convention, Data, Model};
use nalgebra::DMatrix;

const POOL: usize = 64;

fn pool(model: &Model, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = SplitMix64::new(seed);
    (0..POOL)
        .map(|_| {
            let mut q = vec![0.0; model.dof()];
            rng.config_within_limits(model, &mut q);
            q
        })
        .collect()
}

fn chain(n: usize) -> Model {
    let links = (0..n)
        .map(|i| {
            let mut l = Link::new(
                format!("L{i}"),
                JointType::Revolute,
                0.05,
                if i % 2 == 0 {
                    std::f64::consts::FRAC_PI_2
                } else {
                    -std::f64::consts::FRAC_PI_2
                },
                0.02,
                0.0,
            );
            l.mass = 1.0;
            l.com = [0.01, 0.0, 0.02];
            l.inertia = [[0.01, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.01]];
            l
        })
        .collect();
    Model::new(Robot::new(format!("chain{n}"), Convention::Standard, links)).expect("valid chain")
}

fn hot_paths(c: &mut Criterion) {
    for key in ["ur5", "panda"] {
        let model = Model::new(presets::robot(key).unwrap()).unwrap();
        let n = model.dof();
        let qs = pool(&model, 1);
        let mut data = Data::new(&model);
        let mut tau = vec![0.0; n];
        let mut m = DMatrix::zeros(n, n);
        let terms = RneTerms::full(&model);
        let mut k = 0usize;
        let mut next = || {
            k = (k + 1) % POOL;
            k
        };
        c.bench_function(&format!("{key}/fk"), |b| {
            b.iter(|| black_box(fk::end_effector(&model, black_box(&qs[next()]))))
        });
        c.bench_function(&format!("{key}/fk_jacobian"), |b| {
            b.iter(|| {
                black_box(jacobian::jacob0(&model, &mut data, black_box(&qs[next()])));
                black_box(&data.jacob0);
            })
        });
        c.bench_function(&format!("{key}/rne"), |b| {
            b.iter(|| {
                let i = next();
                rne(
                    &model,
                    &mut data,
                    black_box(&qs[i]),
                    &qs[(i + 1) % POOL],
                    &qs[(i + 2) % POOL],
                    terms,
                    &mut tau,
                );
                black_box(&tau);
            })
        });
        c.bench_function(&format!("{key}/inertia"), |b| {
            b.iter(|| {
                inertia_matrix(&model, &mut data, black_box(&qs[next()]), &mut m);
                black_box(&m);
            })
        });
    }
}

fn scaling(c: &mut Criterion) {
    let mut group = c.benchmark_group("scaling");
    for n in [6usize, 60, 600] {
        let model = chain(n);
        let qs = pool(&model, 2);
        let mut data = Data::new(&model);
        let mut tau = vec![0.0; n];
        let terms = RneTerms::full(&model);
        group.bench_with_input(BenchmarkId::new("fk", n), &n, |b, _| {
            b.iter(|| black_box(fk::end_effector(&model, black_box(&qs[3]))))
        });
        group.bench_with_input(BenchmarkId::new("rne", n), &n, |b, _| {
            b.iter(|| {
                rne(
                    &model,
                    &mut data,
                    black_box(&qs[4]),
                    &qs[5],
                    &qs[6],
                    terms,
                    &mut tau,
                );
                black_box(&tau);
            })
        });
    }
    group.finish();
}

criterion_group!(benches, hot_paths, scaling);
criterion_main!(benches);
