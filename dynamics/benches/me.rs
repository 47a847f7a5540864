//! Benchmarks of the Model Exchange interface: the right-hand side, one directional derivative
//! (a one-direction dual pass) and the full Jacobian (a 29-direction dual pass).
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use dynamics::me::{self, INPUTS, STATES};
use dynamics::{Input, Params, State};
use nalgebra::Vector3;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let prm = Params::default();
    // Half wet and moving, with every external input non-zero, so every load and branch is
    // evaluated (as in the plant benchmark).
    let mut s = State::at_rest(Vector3::new(2.0, 0.5, 0.0), Vector3::new(0.1, 0.1, 0.2));
    s.v = Vector3::new(0.3, -0.2, 0.5);
    s.w = Vector3::new(0.1, 0.05, -0.2);
    let mut u = me::input_vector(&Input {
        thrust: 20.0,
        torque: Vector3::new(0.1, -0.1, 0.01),
        ..Input::default()
    });
    for (j, x) in u.iter_mut().enumerate().skip(4) {
        *x = 0.1 * (j as f64 - 9.0);
    }
    let x = me::state_vector(&s);
    let t = 1.234;
    let dx: [f64; STATES] = std::array::from_fn(|i| 0.1 * i as f64);
    let du: [f64; INPUTS] = std::array::from_fn(|j| 0.05 * j as f64);
    c.bench_function("me rhs", |b| {
        b.iter(|| me::rhs(black_box(&prm), black_box(t), black_box(&x), black_box(&u)))
    });
    c.bench_function("me rhs and outputs", |b| {
        b.iter(|| me::rhs_and_outputs(black_box(&prm), black_box(t), black_box(&x), black_box(&u)))
    });
    c.bench_function("me directional (one seed)", |b| {
        b.iter(|| {
            me::directional(
                black_box(&prm),
                black_box(t),
                black_box(&x),
                black_box(&u),
                black_box(&dx),
                black_box(&du),
            )
        })
    });
    c.bench_function("me jacobian (29 directions)", |b| {
        b.iter(|| me::jacobian(black_box(&prm), black_box(t), black_box(&x), black_box(&u)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
