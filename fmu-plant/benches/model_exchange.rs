//! Benchmarks of HauvPlant as a Model Exchange FMU through the export layer's functions (what a
//! host's solver pays per call): one fmi2GetDerivatives after fmi2SetTime and
//! fmi2SetContinuousStates, and the full Jacobian of the derivatives by fmi2GetDirectionalDerivative
//! (13 states and 16 inputs, one call per known with every derivative as unknown).
#![allow(missing_docs, clippy::expect_used)]

use criterion::{Criterion, criterion_group, criterion_main};

use fmi2::{Model, Variables};
use hauv_plant::{HauvPlant, Var};
use std::hint::black_box;

#[path = "../tests/support/mod.rs"]
mod support;
use support::instance;

fn bench(c: &mut Criterion) {
    let inst = instance();
    let n = HauvPlant::continuous_states().len();
    let mut x = vec![0.0; n];
    // SAFETY: a live instance and arrays of its state count.
    unsafe { fmi2::api::get_continuous_states::<HauvPlant>(inst, x.as_mut_ptr(), n) };
    x[7] = 0.3; // a body velocity and rate, so that the damping and Coriolis terms are active
    x[11] = -0.2;
    let mut dx = vec![0.0; n];
    let mut t = 1.0;
    c.bench_function(
        "ME fmi2GetDerivatives (after SetTime, SetContinuousStates)",
        |b| {
            b.iter(|| {
                t += 1e-6;
                // SAFETY: as above.
                unsafe {
                    fmi2::api::set_time::<HauvPlant>(inst, t);
                    fmi2::api::set_continuous_states::<HauvPlant>(inst, x.as_ptr(), n);
                    fmi2::api::get_derivatives::<HauvPlant>(inst, dx.as_mut_ptr(), n);
                }
                black_box(&dx);
            })
        },
    );
    let ders: Vec<u32> = HauvPlant::continuous_states()
        .iter()
        .map(|p| p.1.vr())
        .collect();
    let knowns: Vec<u32> = HauvPlant::continuous_states()
        .iter()
        .map(|p| p.0.vr())
        .chain(
            Var::ALL
                .iter()
                .filter(|v| v.def().causality == fmi2::Causality::Input)
                .map(|v| v.vr()),
        )
        .collect();
    assert_eq!(knowns.len(), 29);
    let mut column = vec![0.0; n];
    c.bench_function(
        "ME Jacobian of the derivatives, 13 x 29, by fmi2GetDirectionalDerivative",
        |b| {
            b.iter(|| {
                // A new point each time, as for a solver: the Jacobian is computed afresh.
                t += 1e-6;
                // SAFETY: as above.
                unsafe { fmi2::api::set_time::<HauvPlant>(inst, t) };
                for k in &knowns {
                    // SAFETY: as above; one known, every derivative.
                    unsafe {
                        fmi2::api::get_directional_derivative::<HauvPlant>(
                            inst,
                            ders.as_ptr(),
                            n,
                            k,
                            1,
                            [1.0].as_ptr(),
                            column.as_mut_ptr(),
                        );
                    }
                    black_box(&column);
                }
            })
        },
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
