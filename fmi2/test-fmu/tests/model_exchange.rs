//! The export layer's Model Exchange interface through the real C ABI, on the Oscillator: a whole
//! run with an integrator of the test's own against the closed-form solution, the vectors' lengths
//! and values, refusals that change nothing, directional derivatives against finite differences,
//! and FMU states that keep to their interface.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::*;
use fmi2::sys;
use std::ptr::{null, null_mut};

fn fmu() -> Fmu {
    Fmu::load(&library_path())
}

const DER_X: u32 = 14;
const DER_V: u32 = 15;

impl Inst<'_> {
    fn set_time(&self, t: f64) -> sys::fmi2Status {
        // SAFETY: live instance.
        unsafe { (self.fmu.me.fmi2SetTime)(self.c, t) }
    }
    fn set_states(&self, x: &[f64]) -> sys::fmi2Status {
        // SAFETY: an array of the length given.
        unsafe { (self.fmu.me.fmi2SetContinuousStates)(self.c, x.as_ptr(), x.len()) }
    }
    fn states(&self) -> (sys::fmi2Status, Vec<f64>) {
        let mut x = vec![0.0; 2];
        // SAFETY: an array of the length given.
        let s = unsafe { (self.fmu.me.fmi2GetContinuousStates)(self.c, x.as_mut_ptr(), 2) };
        (s, x)
    }
    fn derivatives(&self) -> (sys::fmi2Status, Vec<f64>) {
        let mut dx = vec![0.0; 2];
        // SAFETY: an array of the length given.
        let s = unsafe { (self.fmu.me.fmi2GetDerivatives)(self.c, dx.as_mut_ptr(), 2) };
        (s, dx)
    }
    fn to_continuous_time(&self) {
        let mut info = event_info();
        // SAFETY: live instance, writable event info.
        unsafe {
            assert_eq!((self.fmu.me.fmi2NewDiscreteStates)(self.c, &mut info), OK);
            assert_eq!(info.newDiscreteStatesNeeded, 0);
            assert_eq!(
                info.nextEventTimeDefined, 0,
                "the Oscillator has no time events"
            );
            assert_eq!((self.fmu.me.fmi2EnterContinuousTimeMode)(self.c), OK);
        }
    }
    fn directional(
        &self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
    ) -> (sys::fmi2Status, Vec<f64>) {
        let mut out = vec![0.0; unknowns.len()];
        // SAFETY: arrays of the lengths given.
        let s = unsafe {
            (self.fmu.fmi2GetDirectionalDerivative)(
                self.c,
                unknowns.as_ptr(),
                unknowns.len(),
                knowns.as_ptr(),
                knowns.len(),
                seed.as_ptr(),
                out.as_mut_ptr(),
            )
        };
        (s, out)
    }
}

fn event_info() -> sys::fmi2EventInfo {
    sys::fmi2EventInfo {
        newDiscreteStatesNeeded: 7,
        terminateSimulation: 7,
        nominalsOfContinuousStatesChanged: 7,
        valuesOfContinuousStatesChanged: 7,
        nextEventTimeDefined: 7,
        nextEventTime: -1.0,
    }
}

/// An undamped, unforced oscillator (m = 1, k = 4, x0 = 1) integrated by the test's own RK4
/// through SetTime/SetContinuousStates/GetDerivatives follows x = cos 2t, v = −2 sin 2t; the outputs
/// read with fmi2GetReal are the states set, and the energy is k/2 throughout.
#[test]
fn a_host_integrator_follows_the_closed_form_solution() {
    let f = fmu();
    let i = Inst::model_exchange(&f, "me_run");
    i.init();
    i.to_continuous_time();
    let (s, mut x) = i.states();
    assert_eq!((s, x.clone()), (OK, vec![1.0, 0.0]));
    let rhs = |t: f64, x: &[f64]| {
        assert_eq!(i.set_time(t), OK);
        assert_eq!(i.set_states(x), OK);
        let (s, dx) = i.derivatives();
        assert_eq!(s, OK);
        dx
    };
    let h = 1e-3;
    let mut t = 0.0;
    for _ in 0..2000 {
        let k1 = rhs(t, &x);
        let x2: Vec<f64> = x.iter().zip(&k1).map(|(a, k)| a + 0.5 * h * k).collect();
        let k2 = rhs(t + 0.5 * h, &x2);
        let x3: Vec<f64> = x.iter().zip(&k2).map(|(a, k)| a + 0.5 * h * k).collect();
        let k3 = rhs(t + 0.5 * h, &x3);
        let x4: Vec<f64> = x.iter().zip(&k3).map(|(a, k)| a + h * k).collect();
        let k4 = rhs(t + h, &x4);
        for j in 0..2 {
            x[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
        t += h;
        assert_eq!(i.set_time(t), OK);
        assert_eq!(i.set_states(&x), OK);
        let (mut enter, mut stop) = (7, 7);
        // SAFETY: live instance, writable flags.
        let s = unsafe { (f.me.fmi2CompletedIntegratorStep)(i.c, 1, &mut enter, &mut stop) };
        assert_eq!((s, enter, stop), (OK, 0, 0));
    }
    assert!((x[0] - (2.0 * t).cos()).abs() < 1e-9, "{x:?} at {t}");
    assert!((x[1] + 2.0 * (2.0 * t).sin()).abs() < 1e-9, "{x:?} at {t}");
    let (s, out) = i.get_reals(&[X, V, ENERGY, DER_X, DER_V]);
    assert_eq!(s, OK);
    assert_eq!(&out[..2], &x[..]);
    assert!((out[2] - 2.0).abs() < 1e-8, "energy {}", out[2]);
    assert_eq!(out[3], x[1]);
    assert_eq!(out[4], -4.0 * x[0]);
    // SAFETY: live instance.
    assert_eq!(unsafe { (f.fmi2Terminate)(i.c) }, OK);
}

/// The derivatives follow the inputs and parameters set in continuous-time and event mode; a
/// variable that cannot be set there is refused.
#[test]
fn derivatives_follow_the_states_inputs_and_parameters() {
    let f = fmu();
    let i = Inst::model_exchange(&f, "me_inputs");
    assert_eq!(i.set_reals(&[MASS], &[2.0]), OK);
    i.init();
    let (s, dx) = i.derivatives();
    assert_eq!((s, dx), (OK, vec![0.0, -2.0]), "-k x0 / m");
    assert_eq!(i.set_reals(&[C], &[0.5]), OK, "tunable: event mode");
    i.to_continuous_time();
    assert_eq!(i.set_states(&[0.5, 1.0]), OK);
    assert_eq!(i.set_reals(&[FORCE], &[3.0]), OK, "a continuous input");
    let (s, dx) = i.derivatives();
    assert_eq!((s, dx), (OK, vec![1.0, (3.0 - 4.0 * 0.5 - 0.5) / 2.0]));
    assert_eq!(
        i.set_reals(&[C], &[0.1]),
        ERROR,
        "a parameter in continuous-time mode"
    );
    assert!(
        i.last_log()
            .contains("cannot be set in state ContinuousTimeMode"),
        "{:?}",
        i.log()
    );
}

/// Wrong lengths, null arrays and non-finite states are refused with a reason, and the states are
/// what they were.
#[test]
fn bad_vectors_are_refused_and_change_nothing() {
    let f = fmu();
    type Case = (
        &'static str,
        Box<dyn Fn(&Inst) -> sys::fmi2Status>,
        &'static str,
    );
    let cases: Vec<Case> = vec![
        (
            "short_states",
            Box::new(|i: &Inst| i.set_states(&[1.0])),
            "x has 1 elements; this FMU has 2 continuous states",
        ),
        (
            "nan_state",
            Box::new(|i: &Inst| i.set_states(&[0.3, f64::NAN])),
            "x[1] (\"v\") = NaN",
        ),
        (
            "inf_time",
            Box::new(|i: &Inst| i.set_time(f64::INFINITY)),
            "time inf is not finite",
        ),
        (
            "null_derivatives",
            // SAFETY: a null array is what is tested.
            Box::new(|i: &Inst| unsafe { (i.fmu.me.fmi2GetDerivatives)(i.c, null_mut(), 2) }),
            "null",
        ),
        (
            "long_nominals",
            Box::new(|i: &Inst| {
                let mut n = [0.0; 3];
                // SAFETY: an array of the length given.
                unsafe { (i.fmu.me.fmi2GetNominalsOfContinuousStates)(i.c, n.as_mut_ptr(), 3) }
            }),
            "x_nominal has 3 elements",
        ),
        (
            "indicators",
            Box::new(|i: &Inst| {
                let mut z = [0.0; 1];
                // SAFETY: an array of the length given.
                unsafe { (i.fmu.me.fmi2GetEventIndicators)(i.c, z.as_mut_ptr(), 1) }
            }),
            "this FMU has 0 event indicators",
        ),
        (
            "null_flags",
            // SAFETY: null flags are what is tested.
            Box::new(|i: &Inst| unsafe {
                (i.fmu.me.fmi2CompletedIntegratorStep)(i.c, 1, null_mut(), null_mut())
            }),
            "null",
        ),
        (
            "derivative_as_known",
            Box::new(|i: &Inst| i.directional(&[DER_V], &[DER_X], &[1.0]).0),
            "is not an input or a continuous state",
        ),
        (
            "nan_seed",
            Box::new(|i: &Inst| i.directional(&[DER_V], &[X], &[f64::NAN]).0),
            "dvKnown holds a non-finite value",
        ),
    ];
    for (name, case, expect) in cases {
        let i = Inst::model_exchange(&f, name);
        i.init();
        i.to_continuous_time();
        assert_eq!(i.set_states(&[0.25, -0.5]), OK);
        assert_eq!(case(&i), ERROR, "{name}");
        assert!(i.last_log().contains(expect), "{name}: {:?}", i.log());
        let (s, x) = i.states();
        assert_eq!((s, x), (OK, vec![0.25, -0.5]), "{name}");
    }
    // The nominals of a good call.
    let i = Inst::model_exchange(&f, "nominals");
    let mut n = [0.0; 2];
    // SAFETY: an array of the length given.
    let s = unsafe { (f.me.fmi2GetNominalsOfContinuousStates)(i.c, n.as_mut_ptr(), 2) };
    assert_eq!((s, n), (OK, [1.0, 1.0]));
    // No event indicators: a null array of length 0 is fine.
    i.init();
    // SAFETY: zero elements.
    assert_eq!(
        unsafe { (f.me.fmi2GetEventIndicators)(i.c, null_mut(), 0) },
        OK
    );
}

/// A NaN from the model is never returned with fmi2OK, and an error in the model is fmi2Error.
#[test]
fn a_failing_evaluation_is_an_error_not_a_value() {
    let f = fmu();
    for (fault, expect) in [(3, "not finite\\|NaN"), (4, "fault injection: error")] {
        let i = Inst::model_exchange(&f, &format!("me_fault_{fault}"));
        i.init();
        assert_eq!(i.set_ints(&[FAULT], &[fault]), OK);
        let (s, _) = i.derivatives();
        assert_eq!(s, ERROR, "fault {fault}");
        let log = i.last_log();
        assert!(
            expect.split("\\|").any(|e| log.contains(e)),
            "fault {fault}: {log}"
        );
    }
}

/// Every entry of the Jacobian against central differences of fmi2GetDerivatives and the energy
/// output, at a state away from the origin; a sum of two seeds is the sum of the two columns.
#[test]
fn directional_derivatives_are_the_finite_differences() {
    let f = fmu();
    let i = Inst::model_exchange(&f, "me_dd");
    assert_eq!(i.set_reals(&[MASS, C], &[1.5, 0.3]), OK);
    i.init();
    i.to_continuous_time();
    let x0 = [0.7, -1.1];
    let force = 0.4;
    let eval = |x: &[f64], u: f64| -> Vec<f64> {
        assert_eq!(i.set_states(x), OK);
        assert_eq!(i.set_reals(&[FORCE], &[u]), OK);
        let (s, dx) = i.derivatives();
        assert_eq!(s, OK);
        let (s, e) = i.get_reals(&[ENERGY]);
        assert_eq!(s, OK);
        vec![dx[0], dx[1], e[0]]
    };
    let unknowns = [DER_X, DER_V, ENERGY];
    let eps = 1e-6;
    for (k, known) in [X, V, FORCE].into_iter().enumerate() {
        let mut plus = (x0.to_vec(), force);
        let mut minus = (x0.to_vec(), force);
        if k < 2 {
            plus.0[k] += eps;
            minus.0[k] -= eps;
        } else {
            plus.1 += eps;
            minus.1 -= eps;
        }
        let (p, m) = (eval(&plus.0, plus.1), eval(&minus.0, minus.1));
        eval(&x0, force);
        let (s, dd) = i.directional(&unknowns, &[known], &[1.0]);
        assert_eq!(s, OK);
        for j in 0..3 {
            let fd = (p[j] - m[j]) / (2.0 * eps);
            assert!(
                (dd[j] - fd).abs() < 1e-7 * (1.0 + fd.abs()),
                "∂{j}/∂{known}: {} vs {fd}",
                dd[j]
            );
        }
    }
    let (_, a) = i.directional(&unknowns, &[X], &[2.0]);
    let (_, b) = i.directional(&unknowns, &[V], &[-3.0]);
    let (_, ab) = i.directional(&unknowns, &[X, V], &[2.0, -3.0]);
    for j in 0..3 {
        assert!(
            (ab[j] - a[j] - b[j]).abs() < 1e-12,
            "{ab:?} vs {a:?} + {b:?}"
        );
    }
    // In Co-Simulation the knowns are the inputs only, and no output depends on one directly.
    let cs = Inst::new(&f, "cs_dd");
    cs.init();
    let (s, out) = cs.directional(&[X, ENERGY], &[FORCE], &[1.0]);
    assert_eq!((s, out), (OK, vec![0.0, 0.0]));
    assert_eq!(cs.directional(&[X], &[X], &[1.0]).0, ERROR);
    assert!(cs.last_log().contains("is not an input"), "{:?}", cs.log());
}

/// An FMU state of a Model Exchange instance comes back whole, also serialized; it is refused by
/// a Co-Simulation instance of the same FMU.
#[test]
fn fmu_states_keep_to_their_interface() {
    let f = fmu();
    let me = Inst::model_exchange(&f, "me_state");
    me.init();
    me.to_continuous_time();
    assert_eq!(me.set_time(0.25), OK);
    assert_eq!(me.set_states(&[0.1, 0.2]), OK);
    let mut st: sys::fmi2FMUstate = null_mut();
    let mut size = 0usize;
    // SAFETY: live instance, writable state and size.
    unsafe {
        assert_eq!((f.fmi2GetFMUstate)(me.c, &mut st), OK);
        assert_eq!((f.fmi2SerializedFMUstateSize)(me.c, st, &mut size), OK);
    }
    let mut bytes = vec![0i8; size];
    // SAFETY: a buffer of the size asked for.
    assert_eq!(
        unsafe { (f.fmi2SerializeFMUstate)(me.c, st, bytes.as_mut_ptr(), size) },
        OK
    );
    assert_eq!(me.set_states(&[9.0, 9.0]), OK);
    // SAFETY: the state of this instance.
    assert_eq!(unsafe { (f.fmi2SetFMUstate)(me.c, st) }, OK);
    assert_eq!(me.states(), (OK, vec![0.1, 0.2]));
    let (s, dx) = me.derivatives();
    assert_eq!((s, dx), (OK, vec![0.2, -0.4]));

    let cs = Inst::new(&f, "cs_state");
    let mut other: sys::fmi2FMUstate = null_mut();
    // SAFETY: the bytes serialized above.
    unsafe {
        assert_eq!(
            (f.fmi2DeSerializeFMUstate)(cs.c, bytes.as_ptr(), size, &mut other),
            OK
        );
        assert_eq!((f.fmi2SetFMUstate)(cs.c, other), ERROR);
    }
    assert!(
        cs.last_log()
            .contains("taken from a ModelExchange instance"),
        "{:?}",
        cs.log()
    );
    let me2 = Inst::model_exchange(&f, "me_state_2");
    let mut again: sys::fmi2FMUstate = null_mut();
    // SAFETY: as above.
    unsafe {
        assert_eq!(
            (f.fmi2DeSerializeFMUstate)(me2.c, bytes.as_ptr(), size, &mut again),
            OK
        );
        assert_eq!((f.fmi2SetFMUstate)(me2.c, again), OK);
    }
    assert_eq!(me2.states(), (OK, vec![0.1, 0.2]));
    let _ = null::<u8>();
}
