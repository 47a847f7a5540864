//! One controller step (compute the command and advance the observers).
#![allow(missing_docs)]

use control::{Algorithm, Controller, Gains, Measurement, Nominal, Trajectory};
use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Vector3, Vector4};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let meas = Measurement {
        p: Vector3::new(1.9, 0.4, -0.2),
        v: Vector3::new(-0.1, 0.3, 0.25),
        q: Vector4::new(0.99, 0.05, -0.04, 0.1).normalize(),
        w: Vector3::new(0.02, -0.03, 0.01),
    };
    for a in [Algorithm::Proposed, Algorithm::Baseline] {
        let mut ctl = Controller::new(a, Gains::default(), Nominal::default());
        let mut t = 0.0;
        c.bench_function(&format!("controller step ({a:?})"), |b| {
            b.iter(|| {
                let rf = Trajectory::Spiral.at(t, &control::Reference::hold(Vector3::zeros(), 0.0));
                let cmd = ctl.step(black_box(&meas), &rf, t, 0.002);
                t += 0.002;
                black_box(cmd)
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
