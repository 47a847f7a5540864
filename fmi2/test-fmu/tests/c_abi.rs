//! The export layer driven through the real C ABI: the Oscillator's shared library is loaded with
//! dlopen and every FMI function is called in every state and with hostile arguments.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::*;
use fmi2::sys;
use std::ffi::CString;
use std::ptr::{null, null_mut};

fn fmu() -> Fmu {
    Fmu::load(&library_path())
}

#[test]
fn platform_and_version() {
    let f = fmu();
    // SAFETY: functions without arguments.
    unsafe {
        assert_eq!(cstr((f.fmi2GetTypesPlatform)()), "default");
        assert_eq!(cstr((f.fmi2GetVersion)()), "2.0");
    }
}

#[test]
fn undamped_oscillation_matches_cosine() {
    let f = fmu();
    let i = Inst::new(&f, "analytic");
    i.init();
    let h = 0.01;
    for n in 0..100 {
        assert_eq!(i.step(n as f64 * h, h), OK);
    }
    let (s, v) = i.get_reals(&[X, V]);
    assert_eq!(s, OK);
    // x = cos(2t), v = -2 sin(2t) for k = 4, m = 1, x0 = 1; RK4 with dt = 1 ms errs by ~1e-12.
    assert!((v[0] - 2f64.cos()).abs() < 1e-9, "{}", v[0]);
    assert!((v[1] + 2.0 * 2f64.sin()).abs() < 1e-9, "{}", v[1]);
}

#[test]
fn instantiate_refuses_bad_arguments() {
    let f = fmu();
    let inst = f.fmi2Instantiate;
    let cb = callbacks();
    let good = CString::new(guid()).unwrap();
    let cases: [(
        &std::ffi::CStr,
        sys::fmi2Type,
        *const std::ffi::c_char,
        &str,
    ); 5] = [
        (
            c"bad_guid",
            sys::fmi2Type_fmi2CoSimulation,
            c"{00000000-0000-0000-0000-000000000000}".as_ptr(),
            "does not match",
        ),
        (
            c"bad_type",
            7,
            good.as_ptr(),
            "fmuType 7 requested; this FMU supports Model Exchange",
        ),
        (
            c"null_guid",
            sys::fmi2Type_fmi2CoSimulation,
            null(),
            "fmuGUID is a null pointer",
        ),
        (
            c"",
            sys::fmi2Type_fmi2CoSimulation,
            good.as_ptr(),
            "instanceName \"\" is empty or only white space",
        ),
        (
            c" \t ",
            sys::fmi2Type_fmi2CoSimulation,
            good.as_ptr(),
            "instanceName \" \t \" is empty or only white space",
        ),
    ];
    for (name, ty, g, expect) in cases {
        // SAFETY: valid or null pointers, as the API allows.
        let c = unsafe { inst(name.as_ptr(), ty, g, null(), &cb, 0, 0) };
        assert!(c.is_null(), "{name:?}");
        let log = messages(name.to_str().unwrap());
        assert!(log.iter().any(|m| m.contains(expect)), "{name:?}: {log:?}");
    }
    // No callbacks, or no logger: null, and nothing to log with.
    // SAFETY: null pointers are what is being tested.
    assert!(unsafe { inst(c"x".as_ptr(), 1, good.as_ptr(), null(), null(), 0, 0) }.is_null());
    let mut no_logger = callbacks();
    no_logger.logger = None;
    // SAFETY: as above.
    assert!(unsafe { inst(c"x".as_ptr(), 1, good.as_ptr(), null(), &no_logger, 0, 0) }.is_null());
    // A malformed resource URI is only a warning: this FMU reads no resources.
    // SAFETY: valid pointers.
    let c = unsafe {
        inst(
            c"bad_uri".as_ptr(),
            1,
            good.as_ptr(),
            c"http://x/y".as_ptr(),
            &cb,
            0,
            1,
        )
    };
    assert!(!c.is_null());
    assert!(
        messages("bad_uri")
            .iter()
            .any(|m| m.contains("not a file: URI"))
    );
    // SAFETY: live instance freed once.
    unsafe { (f.fmi2FreeInstance)(c) };
}

#[test]
fn null_component_is_refused_by_every_function() {
    let f = fmu();
    let c: sys::fmi2Component = null_mut();
    let mut st: sys::fmi2FMUstate = null_mut();
    let mut r = 0.0;
    let mut i = 0;
    let mut s = 0;
    let mut p: sys::fmi2String = null();
    let mut size = 0usize;
    // SAFETY: a null component is what is being tested; no other pointer is dereferenced first.
    unsafe {
        (f.fmi2FreeInstance)(c);
        let results = [
            (f.fmi2SetDebugLogging)(c, 1, 0, null()),
            (f.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 0, 0.0),
            (f.fmi2EnterInitializationMode)(c),
            (f.fmi2ExitInitializationMode)(c),
            (f.fmi2Terminate)(c),
            (f.fmi2Reset)(c),
            (f.fmi2GetReal)(c, null(), 0, null_mut()),
            (f.fmi2GetInteger)(c, null(), 0, null_mut()),
            (f.fmi2GetBoolean)(c, null(), 0, null_mut()),
            (f.fmi2GetString)(c, null(), 0, null_mut()),
            (f.fmi2SetReal)(c, null(), 0, null()),
            (f.fmi2SetInteger)(c, null(), 0, null()),
            (f.fmi2SetBoolean)(c, null(), 0, null()),
            (f.fmi2SetString)(c, null(), 0, null()),
            (f.fmi2GetFMUstate)(c, &mut st),
            (f.fmi2SetFMUstate)(c, st),
            (f.fmi2FreeFMUstate)(c, &mut st),
            (f.fmi2SerializedFMUstateSize)(c, st, &mut size),
            (f.fmi2SerializeFMUstate)(c, st, null_mut(), 0),
            (f.fmi2DeSerializeFMUstate)(c, null(), 0, &mut st),
            (f.fmi2GetDirectionalDerivative)(c, null(), 0, null(), 0, null(), null_mut()),
            (f.fmi2SetRealInputDerivatives)(c, null(), 0, null(), null()),
            (f.fmi2GetRealOutputDerivatives)(c, null(), 0, null(), null_mut()),
            (f.fmi2DoStep)(c, 0.0, 0.1, 1),
            (f.fmi2CancelStep)(c),
            (f.fmi2GetStatus)(c, 0, &mut s),
            (f.fmi2GetRealStatus)(c, 2, &mut r),
            (f.fmi2GetIntegerStatus)(c, 0, &mut i),
            (f.fmi2GetBooleanStatus)(c, 3, &mut i),
            (f.fmi2GetStringStatus)(c, 1, &mut p),
        ];
        for (k, r) in results.iter().enumerate() {
            assert_eq!(*r, ERROR, "function #{k}");
        }
    }
}

#[test]
fn bad_arguments_are_refused_and_change_nothing() {
    let f = fmu();
    type Case = (
        &'static str,
        Box<dyn Fn(&Inst) -> sys::fmi2Status>,
        &'static str,
    );
    let cases: Vec<Case> = vec![
        (
            "null_vr",
            Box::new(|i: &Inst| unsafe { (i.fmu.fmi2SetReal)(i.c, null(), 1, [1.0].as_ptr()) }),
            "null array pointer",
        ),
        (
            "null_value",
            Box::new(|i: &Inst| unsafe { (i.fmu.fmi2SetReal)(i.c, [FORCE].as_ptr(), 1, null()) }),
            "null array pointer",
        ),
        (
            "null_out",
            Box::new(|i: &Inst| unsafe { (i.fmu.fmi2GetReal)(i.c, [X].as_ptr(), 1, null_mut()) }),
            "null output pointer",
        ),
        (
            "huge_n",
            Box::new(|i: &Inst| unsafe {
                (i.fmu.fmi2SetReal)(i.c, [FORCE].as_ptr(), usize::MAX, [1.0].as_ptr())
            }),
            "exceeds the limit",
        ),
        (
            "unknown_vr",
            Box::new(|i: &Inst| i.set_reals(&[FORCE, 999], &[1.0, 2.0])),
            "unknown value reference 999",
        ),
        (
            "wrong_type",
            Box::new(|i: &Inst| i.set_reals(&[STEPS], &[1.0])),
            "is not of type Real",
        ),
        (
            "nan",
            Box::new(|i: &Inst| i.set_reals(&[FORCE, C], &[1.0, f64::NAN])),
            "non-finite",
        ),
        (
            "inf",
            Box::new(|i: &Inst| i.set_reals(&[FORCE], &[f64::INFINITY])),
            "non-finite",
        ),
        (
            "below_min",
            Box::new(|i: &Inst| i.set_reals(&[C], &[-1.0])),
            "below its minimum",
        ),
        (
            "above_max",
            Box::new(|i: &Inst| i.set_ints(&[FAULT], &[7])),
            "above its maximum",
        ),
        (
            "set_output",
            Box::new(|i: &Inst| i.set_reals(&[X], &[1.0])),
            "cannot be set in state StepComplete",
        ),
        (
            "set_fixed_param",
            Box::new(|i: &Inst| i.set_reals(&[MASS], &[2.0])),
            "cannot be set in state StepComplete",
        ),
        (
            "null_string",
            Box::new(|i: &Inst| unsafe {
                (i.fmu.fmi2SetString)(i.c, [LABEL].as_ptr(), 1, [null()].as_ptr())
            }),
            "value[0] is a null pointer",
        ),
        (
            "unknown_category",
            Box::new(|i: &Inst| unsafe {
                (i.fmu.fmi2SetDebugLogging)(i.c, 1, 1, [c"logNothing".as_ptr()].as_ptr())
            }),
            "unknown log category",
        ),
        (
            "null_category",
            Box::new(|i: &Inst| unsafe { (i.fmu.fmi2SetDebugLogging)(i.c, 1, 2, null()) }),
            "null array pointer",
        ),
        (
            "zero_step",
            Box::new(|i: &Inst| i.step(0.0, 0.0)),
            "must be a positive number",
        ),
        (
            "nan_step",
            Box::new(|i: &Inst| i.step(0.0, f64::NAN)),
            "must be a positive number",
        ),
        (
            "wrong_time",
            Box::new(|i: &Inst| i.step(0.5, 0.1)),
            "does not match the FMU's time 0",
        ),
        (
            "directional",
            Box::new(|i: &Inst| unsafe {
                let (mut out, seed) = ([0.0], [1.0]);
                (i.fmu.fmi2GetDirectionalDerivative)(
                    i.c,
                    [FORCE].as_ptr(),
                    1,
                    [FORCE].as_ptr(),
                    1,
                    seed.as_ptr(),
                    out.as_mut_ptr(),
                )
            }),
            "is not an output, as an unknown must be",
        ),
        (
            "input_derivatives",
            Box::new(|i: &Inst| unsafe {
                (i.fmu.fmi2SetRealInputDerivatives)(i.c, null(), 0, null(), null())
            }),
            "canInterpolateInputs",
        ),
        (
            "output_derivatives",
            Box::new(|i: &Inst| unsafe {
                (i.fmu.fmi2GetRealOutputDerivatives)(i.c, null(), 0, null(), null_mut())
            }),
            "maxOutputDerivativeOrder",
        ),
        (
            "foreign_state",
            Box::new(|i: &Inst| unsafe {
                (i.fmu.fmi2SetFMUstate)(i.c, 0x1000 as sys::fmi2FMUstate)
            }),
            "not created by this instance",
        ),
    ];
    for (name, case, expect) in cases {
        let i = Inst::new(&f, name);
        i.init();
        assert_eq!(i.set_reals(&[FORCE, C], &[0.25, 0.5]), OK);
        let status = case(&i);
        assert_eq!(status, ERROR, "{name}");
        assert!(i.last_log().contains(expect), "{name}: {:?}", i.log());
        // Nothing was changed by the refused call (getters still work in the error state).
        let (s, v) = i.get_reals(&[FORCE, C, X]);
        assert_eq!(s, OK, "{name}");
        assert_eq!(v, vec![0.25, 0.5, 1.0], "{name}");
    }
}

#[test]
fn fault_outcomes_have_the_right_status() {
    let f = fmu();
    // Panic: fmi2Fatal with a log line; the host survives and can still free the instance.
    let i = reach(&f, Reach::Fatal, "fault_panic");
    assert!(
        i.log()
            .iter()
            .any(|m| m.contains("fault injection: panic requested at t = ")
                && m.contains("fmi2DoStep")),
        "{:?}",
        i.log()
    );
    assert_eq!(i.get_reals(&[X]).0, ERROR);
    drop(i);

    // NaN: never fmi2OK with a non-finite output.
    let i = Inst::new(&f, "fault_nan");
    i.init();
    assert_eq!(i.set_ints(&[FAULT], &[3]), OK);
    assert_eq!(i.step(0.0, 0.1), ERROR);
    assert!(i.last_log().contains("\"x\" = NaN"), "{:?}", i.log());

    // Discard: step failed, last successful time and terminated are reported.
    let i = Inst::new(&f, "fault_discard");
    i.init();
    assert_eq!(i.step(0.0, 0.1), OK);
    assert_eq!(i.set_ints(&[FAULT], &[2]), OK);
    assert_eq!(i.step(0.1, 0.1), DISCARD);
    let mut t = -1.0;
    let mut term = 0;
    // SAFETY: valid out pointers.
    unsafe {
        assert_eq!(
            (f.fmi2GetRealStatus)(i.c, sys::fmi2StatusKind_fmi2LastSuccessfulTime, &mut t),
            OK
        );
        assert_eq!(
            (f.fmi2GetBooleanStatus)(i.c, sys::fmi2StatusKind_fmi2Terminated, &mut term),
            OK
        );
    }
    assert_eq!(t, 0.1);
    assert_eq!(term, 1);
    assert_eq!(i.step(0.1, 0.1), ERROR, "no step after a discard");

    // Error from the model.
    let i = Inst::new(&f, "fault_error");
    i.init();
    assert_eq!(i.set_ints(&[FAULT], &[4]), OK);
    assert_eq!(i.step(0.0, 0.1), ERROR);
    assert!(i.last_log().contains("fault injection: error"));
    // Reset brings the instance back from the error state with start values.
    // SAFETY: live instance.
    assert_eq!(unsafe { (f.fmi2Reset)(i.c) }, OK);
    i.init();
    assert_eq!(i.step(0.0, 0.1), OK);
}

#[test]
fn step_sizes_and_stop_time() {
    let f = fmu();
    let i = Inst::new(&f, "steps");
    assert_eq!(i.setup(0.0, Some(1.0)), OK);
    assert_eq!(i.enter(), OK);
    assert_eq!(i.exit(), OK);
    let mut t = 0.0;
    for h in [1e-9, 0.3, 0.01, 0.2] {
        assert_eq!(i.step(t, h), OK, "h = {h}");
        t += h;
    }
    // The master's own time may differ from ours by rounding.
    assert_eq!(i.step(t + 1e-13, 0.1), OK);
    t += 0.1;
    assert_eq!(i.step(t, 1.0), ERROR);
    assert!(
        i.last_log().contains("passes the stop time 1"),
        "{:?}",
        i.log()
    );
    // setupExperiment rejects a stop before the start.
    let j = Inst::new(&f, "steps_bad_setup");
    assert_eq!(j.setup(2.0, Some(1.0)), ERROR);
    assert!(j.last_log().contains("stopTime 1"));
}

fn snapshot_bytes(i: &Inst, st: sys::fmi2FMUstate) -> Vec<u8> {
    let f = i.fmu;
    let mut size = 0;
    // SAFETY: valid state and buffer of the reported size.
    unsafe {
        assert_eq!((f.fmi2SerializedFMUstateSize)(i.c, st, &mut size), OK);
        let mut buf = vec![0u8; size];
        assert_eq!(
            (f.fmi2SerializeFMUstate)(i.c, st, buf.as_mut_ptr().cast(), size),
            OK
        );
        buf
    }
}

fn run_to(i: &Inst, from: f64, to: f64, h: f64) -> Vec<u64> {
    let mut t = from;
    let mut bits = vec![];
    let n = ((to - from) / h).round() as usize;
    for k in 0..n {
        assert_eq!(i.set_reals(&[FORCE], &[(3.0 * t).sin()]), OK);
        assert_eq!(i.step(t, h), OK);
        t = from + (k + 1) as f64 * h;
        let (_, v) = i.get_reals(&[X, V]);
        bits.extend(v.iter().map(|x| x.to_bits()));
    }
    bits
}

#[test]
fn fmu_state_rollback_and_serialization_are_bit_identical() {
    let f = fmu();
    let i = Inst::new(&f, "rollback");
    i.init();
    assert_eq!(i.set_reals(&[C], &[0.3]), OK);
    run_to(&i, 0.0, 0.5, 0.01);
    let mut st: sys::fmi2FMUstate = null_mut();
    // SAFETY: valid out pointer.
    assert_eq!(unsafe { (f.fmi2GetFMUstate)(i.c, &mut st) }, OK);
    let reference = run_to(&i, 0.5, 1.0, 0.01);
    // SAFETY: state of this instance.
    assert_eq!(unsafe { (f.fmi2SetFMUstate)(i.c, st) }, OK);
    assert_eq!(run_to(&i, 0.5, 1.0, 0.01), reference);

    // Serialize, deserialize into a new state, restore, continue.
    let bytes = snapshot_bytes(&i, st);
    let mut st2: sys::fmi2FMUstate = null_mut();
    // SAFETY: valid bytes and out pointer.
    unsafe {
        assert_eq!(
            (f.fmi2DeSerializeFMUstate)(i.c, bytes.as_ptr().cast(), bytes.len(), &mut st2),
            OK
        );
        assert_eq!((f.fmi2SetFMUstate)(i.c, st2), OK);
    }
    assert_eq!(run_to(&i, 0.5, 1.0, 0.01), reference);

    // Corrupted bytes are refused with a reason.
    let mut corrupt: Vec<(&str, Vec<u8>)> = vec![];
    let mut b = bytes.clone();
    b[0] = b'X';
    corrupt.push(("tag", b));
    let mut b = bytes.clone();
    b[8] = 99;
    corrupt.push(("layout version", b));
    let mut b = bytes.clone();
    b[20] ^= 1;
    corrupt.push(("GUID", b));
    corrupt.push(("ends inside", bytes[..bytes.len() - 3].to_vec()));
    // Trailing bytes are accepted (a host may pass back its larger buffer): see adversarial.rs.
    for (expect, b) in corrupt {
        let j = Inst::new(&f, &format!("corrupt_{expect}"));
        j.init();
        let mut s3: sys::fmi2FMUstate = null_mut();
        // SAFETY: valid buffer.
        let r = unsafe { (f.fmi2DeSerializeFMUstate)(j.c, b.as_ptr().cast(), b.len(), &mut s3) };
        assert_eq!(r, ERROR, "{expect}");
        assert!(s3.is_null());
        assert!(j.last_log().contains(expect), "{expect}: {:?}", j.log());
    }
    // SAFETY: states of this instance, freed once.
    unsafe {
        assert_eq!((f.fmi2FreeFMUstate)(i.c, &mut st), OK);
        assert!(st.is_null());
        // st2 is left for FreeInstance to free.
    }
}

/// The energy of the Oscillator (mass 1 kg, k = 4 N/m by default) from its position and velocity,
/// written out here independently of the FMU.
fn energy_of(x: f64, v: f64) -> f64 {
    0.5 * 1.0 * v * v + 0.5 * 4.0 * x * x
}

#[test]
fn a_deferred_output_is_computed_for_the_current_state_when_read() {
    // The Oscillator's energy is deferred (Model::is_deferred): a step leaves it as it was, and the
    // first read after the step computes it for the state at the end of the step.
    let f = fmu();
    let i = Inst::new(&f, "deferred");
    i.init();
    let (s, e0) = i.get_reals(&[ENERGY]);
    assert_eq!(s, OK);
    assert_eq!(
        e0[0],
        energy_of(1.0, 0.0),
        "initialization computes every output"
    );
    for n in 0..3 {
        assert_eq!(i.step(n as f64 * 0.1, 0.1), OK);
        // A read of non-deferred outputs only does not need the energy; a read that includes it
        // gets the value of this state, also when read twice.
        let (_, xv) = i.get_reals(&[X, V]);
        let (s, e) = i.get_reals(&[X, ENERGY, V]);
        assert_eq!(s, OK);
        assert_eq!(e[0], xv[0]);
        assert_eq!(
            e[1].to_bits(),
            energy_of(xv[0], xv[1]).to_bits(),
            "step {n}"
        );
        assert_eq!(i.get_reals(&[ENERGY]).1[0].to_bits(), e[1].to_bits());
    }
    // A state saved while the energy is pending restores to the same pending energy.
    assert_eq!(i.step(0.3, 0.1), OK);
    let mut st: sys::fmi2FMUstate = null_mut();
    // SAFETY: valid out pointer.
    assert_eq!(unsafe { (f.fmi2GetFMUstate)(i.c, &mut st) }, OK);
    let (_, xv) = i.get_reals(&[X, V]);
    let expected = energy_of(xv[0], xv[1]);
    assert_eq!(i.step(0.4, 0.1), OK);
    assert_eq!(i.get_reals(&[ENERGY]).0, OK);
    // SAFETY: a state of this instance.
    assert_eq!(unsafe { (f.fmi2SetFMUstate)(i.c, st) }, OK);
    assert_eq!(i.get_reals(&[ENERGY]).1[0].to_bits(), expected.to_bits());
    // Through serialization too.
    let bytes = snapshot_bytes(&i, st);
    let j = Inst::new(&f, "deferred_copy");
    j.init();
    let mut st2: sys::fmi2FMUstate = null_mut();
    // SAFETY: valid bytes and out pointer; states of their instances.
    unsafe {
        assert_eq!(
            (f.fmi2DeSerializeFMUstate)(j.c, bytes.as_ptr().cast(), bytes.len(), &mut st2),
            OK
        );
        assert_eq!((f.fmi2SetFMUstate)(j.c, st2), OK);
    }
    assert_eq!(j.get_reals(&[ENERGY]).1[0].to_bits(), expected.to_bits());
}

#[test]
fn a_state_larger_than_a_mebibyte_serializes_and_comes_back() {
    // The per-call limit of 2^20 values is for value arrays, not for the bytes of a state.
    let f = fmu();
    let i = Inst::new(&f, "big_state");
    i.init();
    let text = CString::new("x".repeat(2 << 20)).unwrap();
    // SAFETY: one valid string for one value reference.
    let s = unsafe { (f.fmi2SetString)(i.c, [LABEL].as_ptr(), 1, [text.as_ptr()].as_ptr()) };
    assert_eq!(s, OK);
    let mut st: sys::fmi2FMUstate = null_mut();
    // SAFETY: valid out pointer.
    assert_eq!(unsafe { (f.fmi2GetFMUstate)(i.c, &mut st) }, OK);
    let bytes = snapshot_bytes(&i, st);
    assert!(bytes.len() > 2 << 20, "{} bytes", bytes.len());
    let mut st2: sys::fmi2FMUstate = null_mut();
    // SAFETY: valid bytes and out pointer.
    let s =
        unsafe { (f.fmi2DeSerializeFMUstate)(i.c, bytes.as_ptr().cast(), bytes.len(), &mut st2) };
    assert_eq!(s, OK, "{:?}", i.log());
    // SAFETY: a state of this instance.
    assert_eq!(unsafe { (f.fmi2SetFMUstate)(i.c, st2) }, OK);
}

const CHILD_ENV: &str = "FMI2_TEST_CHILD_STATE";

/// Serialize a state at t = 0.4 here, let `child` (a command running this test binary's
/// `child_continues_from_serialized_state`, given the state file's path as the child sees it)
/// continue from it to 0.8, and compare with this process's own continuation, bit for bit.
fn continues_elsewhere(child: impl FnOnce(&std::path::Path) -> std::process::Command) {
    let f = fmu();
    let i = Inst::new(&f, "cross_process");
    i.init();
    assert_eq!(i.set_reals(&[C], &[0.2]), OK);
    run_to(&i, 0.0, 0.4, 0.01);
    let mut st: sys::fmi2FMUstate = null_mut();
    // SAFETY: valid out pointer.
    assert_eq!(unsafe { (f.fmi2GetFMUstate)(i.c, &mut st) }, OK);
    let bytes = snapshot_bytes(&i, st);
    let reference = run_to(&i, 0.4, 0.8, 0.01);

    let dir = std::env::temp_dir().join(format!("fmi2-xproc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let state_file = dir.join("state.bin");
    std::fs::write(&state_file, &bytes).unwrap();
    let out = child(&state_file)
        .args([
            "--exact",
            "child_continues_from_serialized_state",
            "--ignored",
            "--nocapture",
            "--test-threads=1",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let got: Vec<u64> = std::fs::read_to_string(state_file.with_extension("out"))
        .unwrap()
        .split_whitespace()
        .map(|w| w.parse().unwrap())
        .collect();
    assert_eq!(got, reference);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn serialized_state_continues_in_another_process() {
    continues_elsewhere(|state| {
        let mut c = std::process::Command::new(std::env::current_exe().unwrap());
        c.env(CHILD_ENV, state);
        c
    });
}

/// A state serialized by the linux64 binary is accepted by the win64 binary of the same FMU and
/// continues bit for bit (the layout is little-endian on both, the GUID is the FMU's, one for both
/// platforms; the Oscillator's arithmetic uses no libm function). Needs the Windows build of this
/// test binary and wine: scripts/test.sh runs it with FMI2_WINE_CHILD (that executable) and
/// FMI2_WINE (the wine binary, with its prefix in WINEPREFIX).
#[test]
#[cfg(unix)]
#[ignore = "run by scripts/test.sh with FMI2_WINE_CHILD and FMI2_WINE (the Windows build of this test, under wine)"]
fn a_state_serialized_on_linux_continues_in_the_windows_binary() {
    let exe = std::env::var("FMI2_WINE_CHILD").expect("FMI2_WINE_CHILD: the Windows c_abi test");
    let wine = std::env::var("FMI2_WINE").expect("FMI2_WINE: the wine binary");
    continues_elsewhere(|state| {
        let mut c = std::process::Command::new(wine);
        // Wine maps the Linux root to drive Z:.
        c.arg(exe).env(CHILD_ENV, format!("Z:{}", state.display()));
        c
    });
}

/// Runs only as the child of `serialized_state_continues_in_another_process` (ignored otherwise,
/// so it is not counted as a passed test that checked nothing).
#[test]
#[ignore = "the child process of serialized_state_continues_in_another_process"]
fn child_continues_from_serialized_state() {
    let path =
        std::env::var(CHILD_ENV).expect("run by serialized_state_continues_in_another_process");
    let bytes = std::fs::read(&path).unwrap();
    let f = fmu();
    let i = Inst::new(&f, "child");
    let mut st: sys::fmi2FMUstate = null_mut();
    // SAFETY: valid buffer and out pointer; restoring into a freshly instantiated instance.
    unsafe {
        assert_eq!(
            (f.fmi2DeSerializeFMUstate)(i.c, bytes.as_ptr().cast(), bytes.len(), &mut st),
            OK
        );
        assert_eq!((f.fmi2SetFMUstate)(i.c, st), OK);
    }
    let bits = run_to(&i, 0.4, 0.8, 0.01);
    let text: Vec<String> = bits.iter().map(u64::to_string).collect();
    std::fs::write(
        std::path::Path::new(&path).with_extension("out"),
        text.join(" "),
    )
    .unwrap();
}

fn trajectory(f: &Fmu, name: &str, mass: f64) -> Vec<u64> {
    let i = Inst::new(f, name);
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.set_reals(&[MASS, X0], &[mass, 0.5]), OK);
    assert_eq!(i.set_ints(&[SUBSTEPS], &[4]), OK);
    assert_eq!(i.enter(), OK);
    assert_eq!(i.exit(), OK);
    run_to(&i, 0.0, 5.0, 0.005)
}

#[test]
fn eight_threads_match_one_thread() {
    let f = fmu();
    let masses: Vec<f64> = (0..8).map(|k| 0.5 + 0.25 * k as f64).collect();
    let sequential: Vec<Vec<u64>> = masses
        .iter()
        .enumerate()
        .map(|(k, m)| trajectory(&f, &format!("seq{k}"), *m))
        .collect();
    let parallel: Vec<Vec<u64>> = std::thread::scope(|s| {
        let hs: Vec<_> = masses
            .iter()
            .enumerate()
            .map(|(k, m)| {
                let f = &f;
                s.spawn(move || trajectory(f, &format!("par{k}"), *m))
            })
            .collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(sequential, parallel);
    assert_ne!(
        sequential[0], sequential[1],
        "different masses give different runs"
    );
}

#[test]
fn logging_honours_loggingon_and_categories() {
    let f = fmu();
    let i = Inst::new(&f, "logging"); // instantiated with loggingOn = true
    i.init();
    i.step(0.0, 0.1);
    assert!(
        i.log().iter().any(|m| m.contains("fmi2DoStep: t = 0")),
        "{:?}",
        i.log()
    );
    // SAFETY: valid arguments.
    assert_eq!(unsafe { (f.fmi2SetDebugLogging)(i.c, 0, 0, null()) }, OK);
    let n = i.log().len();
    i.step(0.1, 0.1);
    assert_eq!(i.log().len(), n, "no call messages once logging is off");
    // Errors are still reported.
    i.step(5.0, 0.1);
    assert!(i.last_log().contains("does not match"));
    // Switching one category back on.
    let j = Inst::new(&f, "logging2");
    j.init();
    // SAFETY: valid arguments.
    unsafe {
        assert_eq!((f.fmi2SetDebugLogging)(j.c, 0, 0, null()), OK);
        assert_eq!(
            (f.fmi2SetDebugLogging)(j.c, 1, 1, [c"logCalls".as_ptr()].as_ptr()),
            OK
        );
    }
    let n = j.log().len();
    j.step(0.0, 0.1);
    assert!(j.log().len() > n);
    // Logging on with another category only: the calls are not logged.
    let k = Inst::new(&f, "logging3");
    k.init();
    // SAFETY: valid arguments.
    unsafe {
        assert_eq!((f.fmi2SetDebugLogging)(k.c, 0, 0, null()), OK);
        assert_eq!(
            (f.fmi2SetDebugLogging)(k.c, 1, 1, [c"logStatusWarning".as_ptr()].as_ptr()),
            OK
        );
    }
    let n = k.log().len();
    k.step(0.0, 0.1);
    assert_eq!(k.log().len(), n, "logCalls is off: {:?}", k.log());
}

#[test]
fn strings_are_copied_and_reset_restores_start_values() {
    let f = fmu();
    let i = Inst::new(&f, "strings");
    let text = CString::new("a label with spaces").unwrap();
    // SAFETY: valid arrays; the FMU copies the string, so dropping ours is fine.
    unsafe {
        assert_eq!(
            (f.fmi2SetString)(i.c, [LABEL].as_ptr(), 1, [text.as_ptr()].as_ptr()),
            OK
        );
    }
    drop(text);
    assert_eq!(i.setup(0.0, None), OK);
    assert_eq!(i.enter(), OK);
    let mut out: [sys::fmi2String; 1] = [null()];
    // SAFETY: valid arrays.
    unsafe {
        assert_eq!(
            (f.fmi2GetString)(i.c, [LABEL].as_ptr(), 1, out.as_mut_ptr()),
            OK
        );
    }
    assert_eq!(cstr(out[0]), "a label with spaces");
    // Initial outputs are available during initialization mode.
    assert_eq!(i.set_reals(&[X0], &[0.75]), OK);
    assert_eq!(i.get_reals(&[X]).1, vec![0.75]);
    assert_eq!(i.exit(), OK);
    i.step(0.0, 0.5);
    // SAFETY: live instance.
    assert_eq!(unsafe { (f.fmi2Reset)(i.c) }, OK);
    i.init();
    assert_eq!(i.get_reals(&[X]).1, vec![1.0]);
}

/// A bound is inclusive: a value on its minimum or maximum is accepted, one just beyond is not.
#[test]
fn values_on_their_bounds_are_accepted() {
    let f = fmu();
    let i = Inst::new(&f, "bounds");
    assert_eq!(
        i.set_reals(&[MASS, C, X0], &[1e-9, 0.0, 1e6]),
        OK,
        "{:?}",
        i.log()
    );
    assert_eq!(i.set_ints(&[SUBSTEPS], &[100_000]), OK, "{:?}", i.log());
    assert_eq!(i.set_ints(&[SUBSTEPS], &[1]), OK, "{:?}", i.log());
    let j = Inst::new(&f, "beyond");
    assert_eq!(j.set_reals(&[X0], &[1e6 * (1.0 + f64::EPSILON)]), ERROR);
    assert!(
        j.last_log().contains("is above its maximum"),
        "{:?}",
        j.log()
    );
}

/// fmi2GetFMUstate into a state the host got before from the same instance overwrites it
/// (FMI 2.0 section 2.1.8); a pointer that is not one of its states is refused.
#[test]
fn a_state_can_be_taken_again_into_the_same_pointer() {
    let f = fmu();
    let i = Inst::new(&f, "reuse");
    i.init();
    let mut st: sys::fmi2FMUstate = null_mut();
    // SAFETY: valid out pointer.
    assert_eq!(unsafe { (f.fmi2GetFMUstate)(i.c, &mut st) }, OK);
    let first = st;
    let later = run_to(&i, 0.0, 0.5, 0.1);
    // SAFETY: `st` is a state of this instance, handed back to be overwritten.
    assert_eq!(unsafe { (f.fmi2GetFMUstate)(i.c, &mut st) }, OK);
    assert_eq!(st, first, "the same state, overwritten");
    run_to(&i, 0.5, 1.0, 0.1);
    // SAFETY: state of this instance.
    assert_eq!(unsafe { (f.fmi2SetFMUstate)(i.c, st) }, OK);
    let (_, x) = i.get_reals(&[X]);
    assert_eq!(
        x[0].to_bits(),
        later[later.len() - 2],
        "back at t = 0.5 (x of the last step)"
    );
    let mut foreign: sys::fmi2FMUstate = (&mut 0u64 as *mut u64).cast();
    // SAFETY: a pointer that is not a state of this instance, refused before it is read.
    assert_eq!(unsafe { (f.fmi2GetFMUstate)(i.c, &mut foreign) }, ERROR);
    assert!(
        i.last_log()
            .contains("neither null nor a state of this instance"),
        "{:?}",
        i.log()
    );
    // SAFETY: state of this instance, freed once.
    assert_eq!(unsafe { (f.fmi2FreeFMUstate)(i.c, &mut st) }, OK);
}
