//! The plant's fmi2GetDirectionalDerivative through the export layer against `dynamics::me`'s
//! one-direction pass at the same point: column by column, with a seed over several knowns, and
//! after the point moves (the state, the time, an input), so that a Jacobian reused between calls
//! is never one of another point.
#![allow(missing_docs, clippy::expect_used)]

mod support;

use dynamics::Params;
use dynamics::me::{self, INPUTS, STATES};
use fmi2::{Causality, Model, Variables};
use hauv_plant::{HauvPlant, Var};

struct Point {
    vr_x: Vec<u32>,
    vr_dx: Vec<u32>,
    vr_u: Vec<u32>,
    c: fmi2::sys::fmi2Component,
}

impl Point {
    fn new() -> Self {
        let states = HauvPlant::continuous_states();
        Point {
            vr_x: states.iter().map(|p| p.0.vr()).collect(),
            vr_dx: states.iter().map(|p| p.1.vr()).collect(),
            // In the order of dynamics' input vector.
            vr_u: me::INPUT_NAMES
                .iter()
                .map(|n| {
                    let v = Var::ALL
                        .iter()
                        .find(|v| v.def().name == *n)
                        .expect("an input");
                    assert_eq!(v.def().causality, Causality::Input);
                    v.vr()
                })
                .collect(),
            c: support::instance(),
        }
    }

    /// x and u as the instance holds them.
    fn now(&self) -> ([f64; STATES], [f64; INPUTS]) {
        let mut x = [0.0; STATES];
        let mut u = [0.0; INPUTS];
        // SAFETY: a live instance; arrays of the lengths passed.
        unsafe {
            assert_eq!(
                fmi2::api::get_continuous_states::<HauvPlant>(self.c, x.as_mut_ptr(), STATES),
                0
            );
            let n = self.vr_u.len();
            assert_eq!(
                fmi2::api::get_real::<HauvPlant>(self.c, self.vr_u.as_ptr(), n, u.as_mut_ptr()),
                0
            );
        }
        (x, u)
    }

    /// Every derivative by the knowns `vr` with the seed `seed`.
    fn dd(&self, vr: &[u32], seed: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; STATES];
        // SAFETY: as above.
        let status = unsafe {
            fmi2::api::get_directional_derivative::<HauvPlant>(
                self.c,
                self.vr_dx.as_ptr(),
                STATES,
                vr.as_ptr(),
                vr.len(),
                seed.as_ptr(),
                out.as_mut_ptr(),
            )
        };
        assert_eq!(status, 0);
        out
    }

    /// Every column of ∂f/∂x and ∂f/∂u from the FMU, each against the one-direction pass.
    fn check_columns(&self, t: f64) {
        let (x, u) = self.now();
        for j in 0..STATES + INPUTS {
            let (mut dx, mut du) = ([0.0; STATES], [0.0; INPUTS]);
            let vr = if j < STATES {
                dx[j] = 1.0;
                self.vr_x[j]
            } else {
                du[j - STATES] = 1.0;
                self.vr_u[j - STATES]
            };
            let (want, _) =
                me::directional(&Params::default(), t, &x, &u, &dx, &du).expect("a point");
            let got = self.dd(&[vr], &[1.0]);
            for (i, (g, w)) in got.iter().zip(want).enumerate() {
                assert!(
                    (g - w).abs() <= 1e-12 * w.abs().max(1.0),
                    "t = {t}, column {j}, row {i}: {g} against {w}"
                );
            }
        }
    }
}

#[test]
fn every_column_is_the_one_direction_pass_and_follows_the_point() {
    let p = Point::new();
    let mut t = 0.0;
    p.check_columns(t);
    // A new state: the columns follow it.
    let (mut x, _) = p.now();
    x[7] = 0.4;
    x[11] = -0.3;
    x[2] -= 0.05;
    // SAFETY: a live instance; the array of its state count.
    unsafe {
        assert_eq!(
            fmi2::api::set_continuous_states::<HauvPlant>(p.c, x.as_ptr(), STATES),
            0
        )
    };
    p.check_columns(t);
    // A new time.
    t = 0.75;
    // SAFETY: as above.
    unsafe { assert_eq!(fmi2::api::set_time::<HauvPlant>(p.c, t), 0) };
    p.check_columns(t);
    // A new input: the thrust and a torque.
    let vr = [p.vr_u[0], p.vr_u[2]];
    // SAFETY: as above.
    unsafe {
        assert_eq!(
            fmi2::api::set_real::<HauvPlant>(p.c, vr.as_ptr(), 2, [23.0, 0.04].as_ptr()),
            0
        )
    };
    p.check_columns(t);
}

#[test]
fn a_seed_over_several_knowns_is_the_sum_of_the_columns() {
    let p = Point::new();
    let knowns = [p.vr_x[5], p.vr_x[9], p.vr_u[0], p.vr_u[3]];
    let seed = [0.5, -2.0, 3.0, 0.25];
    let mixed = p.dd(&knowns, &seed);
    let mut sum = vec![0.0; STATES];
    for (k, s) in knowns.iter().zip(seed) {
        for (a, b) in sum.iter_mut().zip(p.dd(&[*k], &[1.0])) {
            *a += s * b;
        }
    }
    for (i, (m, s)) in mixed.iter().zip(&sum).enumerate() {
        assert!(
            (m - s).abs() <= 1e-12 * s.abs().max(1.0),
            "row {i}: {m} against {s}"
        );
    }
}
