//! The FMI 3.0 C API of the Oscillator test FMU, driven through its shared library as an FMI 3.0
//! host drives it, and checked against the same binary's FMI 2.0 API: the same model must give
//! the same numbers through both.
#![allow(missing_docs, non_snake_case, clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{Fmu, Inst, OK as OK2, guid, library_path};
use fmi2::Variables;
use fmi2::sys3;
use oscillator::Var;
use std::ffi::{CStr, CString, c_char, c_void};
use std::sync::Mutex;

const OK: sys3::fmi3Status = sys3::fmi3Status_fmi3OK;
const ERROR: sys3::fmi3Status = sys3::fmi3Status_fmi3Error;

/// The FMI 3.0 functions of the loaded library.
struct Fmu3 {
    fmu: Fmu,
    f: fmi2_abi::Fmi3Functions,
    cs: fmi2_abi::Fmi3CoSimulationFunctions,
    me: fmi2_abi::Fmi3ModelExchangeFunctions,
}

fn load() -> Fmu3 {
    let fmu = Fmu::load(&library_path());
    let f = fmi2_abi::Fmi3Functions::load(&fmu.lib).expect("every common FMI 3.0 function");
    let cs = fmi2_abi::Fmi3CoSimulationFunctions::load(&fmu.lib).expect("every CS function");
    let me = fmi2_abi::Fmi3ModelExchangeFunctions::load(&fmu.lib).expect("every ME function");
    Fmu3 { fmu, f, cs, me }
}

/// What one instance logged: the environment pointer the FMU hands back is this box.
type Log = Mutex<Vec<(sys3::fmi3Status, String, String)>>;

unsafe extern "C" fn log_message(
    env: *mut c_void,
    status: sys3::fmi3Status,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: `env` is the `Log` box of the instance (see `Inst3::new`), alive until it is dropped
    // after fmi3FreeInstance; the strings are NUL-terminated for the call.
    let (log, cat, msg) = unsafe {
        (
            &*(env as *const Log),
            CStr::from_ptr(category).to_string_lossy().into_owned(),
            CStr::from_ptr(message).to_string_lossy().into_owned(),
        )
    };
    log.lock().unwrap().push((status, cat, msg));
}

/// An FMI 3.0 instance; freed on drop.
struct Inst3<'a> {
    fmu: &'a Fmu3,
    i: sys3::fmi3Instance,
    log: Box<Log>,
}

impl<'a> Inst3<'a> {
    fn new(fmu: &'a Fmu3, me: bool) -> Option<Inst3<'a>> {
        Self::with(fmu, me, &guid(), false)
    }

    fn with(fmu: &'a Fmu3, me: bool, token: &str, event_mode: bool) -> Option<Inst3<'a>> {
        let log: Box<Log> = Box::default();
        let env = &*log as *const Log as *mut c_void;
        let token = CString::new(token).unwrap();
        // SAFETY: valid strings; the callback and its environment outlive the instance.
        let i = unsafe {
            if me {
                (fmu.f.fmi3InstantiateModelExchange.expect("exported"))(
                    c"three".as_ptr(),
                    token.as_ptr(),
                    c"/some/dir/resources/".as_ptr(),
                    false,
                    true,
                    env,
                    Some(log_message),
                )
            } else {
                (fmu.f.fmi3InstantiateCoSimulation.expect("exported"))(
                    c"three".as_ptr(),
                    token.as_ptr(),
                    std::ptr::null(),
                    false,
                    true,
                    event_mode,
                    false,
                    std::ptr::null(),
                    0,
                    env,
                    Some(log_message),
                    None,
                )
            }
        };
        if i.is_null() {
            // Keep what was logged for the caller's assertions.
            let said = log.lock().unwrap().iter().map(|m| m.2.clone()).collect();
            *LAST_REFUSAL.lock().unwrap() = said;
            return None;
        }
        Some(Inst3 { fmu, i, log })
    }

    fn messages(&self) -> Vec<String> {
        self.log
            .lock()
            .unwrap()
            .iter()
            .map(|m| m.2.clone())
            .collect()
    }

    fn init(&self, stop: f64) {
        // SAFETY: a live instance.
        unsafe {
            assert_eq!(
                (self.fmu.f.fmi3EnterInitializationMode)(self.i, false, 0.0, 0.0, true, stop),
                OK
            );
            assert_eq!((self.fmu.f.fmi3ExitInitializationMode)(self.i), OK);
        }
    }

    fn get(&self, vrs: &[u32]) -> (sys3::fmi3Status, Vec<f64>) {
        let mut v = vec![0.0; vrs.len()];
        // SAFETY: arrays of the given lengths.
        let s = unsafe {
            (self.fmu.f.fmi3GetFloat64)(self.i, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), v.len())
        };
        (s, v)
    }

    /// fmi3DoStep and its out-arguments (eventHandlingNeeded, terminate, earlyReturn, last).
    fn step(&self, t: f64, h: f64) -> (sys3::fmi3Status, [bool; 3], f64) {
        let (mut e, mut term, mut early, mut last) = (true, true, true, f64::NAN);
        // SAFETY: writable out-arguments.
        let s = unsafe {
            (self.fmu.cs.fmi3DoStep)(
                self.i, t, h, false, &mut e, &mut term, &mut early, &mut last,
            )
        };
        (s, [e, term, early], last)
    }
}

impl Drop for Inst3<'_> {
    fn drop(&mut self) {
        // SAFETY: a live instance, freed once.
        unsafe { (self.fmu.f.fmi3FreeInstance)(self.i) };
    }
}

static LAST_REFUSAL: Mutex<Vec<String>> = Mutex::new(Vec::new());

fn outputs() -> Vec<u32> {
    [Var::X, Var::V, Var::Energy]
        .iter()
        .map(|v| v.vr())
        .collect()
}

#[test]
fn the_version_is_3_0_and_a_bad_instantiation_is_refused_with_its_reason() {
    let fmu = load();
    // SAFETY: no arguments.
    let v = unsafe { CStr::from_ptr((fmu.f.fmi3GetVersion.expect("exported"))()) };
    assert_eq!(v.to_str().unwrap(), "3.0");
    assert!(Inst3::with(&fmu, false, "{not-the-token}", false).is_none());
    let why = LAST_REFUSAL.lock().unwrap().join("\n");
    assert!(
        why.contains("instantiationToken \"{not-the-token}\" does not match"),
        "{why}"
    );
    assert!(Inst3::with(&fmu, false, &guid(), true).is_none());
    let why = LAST_REFUSAL.lock().unwrap().join("\n");
    assert!(why.contains("eventModeUsed is true"), "{why}");
}

/// The same steps through fmi3DoStep and fmi2DoStep give the same outputs, bit for bit, and
/// fmi3DoStep's out-arguments say: no event, no termination, no early return, the step's end.
#[test]
fn co_simulation_steps_equal_the_fmi2_steps_bit_for_bit() {
    let fmu = load();
    let three = Inst3::new(&fmu, false).expect("instantiated");
    let two = Inst::new(&fmu.fmu, "two");
    three.init(1.0);
    two.init();
    let vrs = outputs();
    let h = 0.1;
    for k in 0..10 {
        let t = k as f64 * h;
        let (s, flags, last) = three.step(t, h);
        assert_eq!(s, OK, "{:?}", three.messages());
        assert_eq!(flags, [false, false, false]);
        assert_eq!(last, t + h);
        assert_eq!(two.step(t, h), OK2);
        let (s, a) = three.get(&vrs);
        assert_eq!(s, OK);
        let (s, b) = two.get_reals(&vrs);
        assert_eq!(s, OK2);
        assert_eq!(
            a.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            b.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
        );
        assert!(a.iter().any(|&x| x != 0.0));
    }
}

/// `time` (the value reference after the table's) reads as the instance's time and cannot be set;
/// a length that is not the number of value references is refused.
#[test]
fn time_reads_as_the_clock_and_lengths_must_match() {
    let fmu = load();
    let three = Inst3::new(&fmu, false).expect("instantiated");
    let time = fmi2::time_value_reference::<oscillator::Oscillator>();
    assert_eq!(time as usize, Var::ALL.len());
    three.init(1.0);
    assert_eq!(three.step(0.0, 0.25).0, OK);
    let (s, v) = three.get(&[Var::X.vr(), time]);
    assert_eq!(s, OK);
    assert_eq!(v[1], 0.25);
    // SAFETY: arrays of the given lengths.
    let s = unsafe { (fmu.f.fmi3SetFloat64)(three.i, &time, 1, &1.0, 1) };
    assert_eq!(s, ERROR);
    assert!(
        three
            .messages()
            .iter()
            .any(|m| m.contains("\"time\", the independent variable"))
    );
    let three = Inst3::new(&fmu, false).expect("instantiated");
    let mut out = [0.0; 2];
    let vr = [Var::X.vr()];
    // SAFETY: `out` holds two values, `vr` one.
    let s = unsafe { (fmu.f.fmi3GetFloat64)(three.i, vr.as_ptr(), 1, out.as_mut_ptr(), 2) };
    assert_eq!(s, ERROR);
    assert!(
        three
            .messages()
            .iter()
            .any(|m| m.contains("fmi3GetFloat64: nValues = 2 for 1 value references")),
        "{:?}",
        three.messages()
    );
}

/// Booleans travel as C `bool`; a type the FMU has none of is refused by name.
#[test]
fn booleans_are_c_bools_and_missing_types_are_named() {
    let fmu = load();
    let three = Inst3::new(&fmu, false).expect("instantiated");
    three.init(1.0);
    let vr = [Var::DampingOn.vr()];
    let mut b = [true];
    // SAFETY: arrays of one.
    unsafe {
        assert_eq!(
            (fmu.f.fmi3SetBoolean)(three.i, vr.as_ptr(), 1, [false].as_ptr(), 1),
            OK
        );
        assert_eq!(
            (fmu.f.fmi3GetBoolean)(three.i, vr.as_ptr(), 1, b.as_mut_ptr(), 1),
            OK
        );
    }
    assert_eq!(b, [false]);
    let mut x = [0i64];
    // SAFETY: arrays of one.
    let s = unsafe { (fmu.f.fmi3GetInt64)(three.i, vr.as_ptr(), 1, x.as_mut_ptr(), 1) };
    assert_eq!(s, ERROR);
    assert!(
        three
            .messages()
            .iter()
            .any(|m| m.contains("(\"damping_on\") is not a Int64")),
        "{:?}",
        three.messages()
    );
}

/// An FMI 2.0 instance is not an FMI 3.0 one, and the reverse: each standard's functions refuse
/// the other's handles.
#[test]
fn each_standard_refuses_the_others_instances() {
    let fmu = load();
    let two = Inst::new(&fmu.fmu, "foreign2");
    two.init();
    let (mut e, mut t, mut r, mut l) = (false, false, false, 0.0);
    // SAFETY: an FMI 2.0 handle passed to an FMI 3.0 function: it must be refused, not used.
    let s = unsafe { (fmu.cs.fmi3DoStep)(two.c, 0.0, 0.1, false, &mut e, &mut t, &mut r, &mut l) };
    assert_eq!(s, ERROR);
    assert!(
        two.log()
            .iter()
            .any(|m| m.contains("instance of the FMI 2.0 interface, not of FMI 3.0")),
        "{:?}",
        two.log()
    );
    let three = Inst3::new(&fmu, false).expect("instantiated");
    three.init(1.0);
    // SAFETY: an FMI 3.0 handle passed to an FMI 2.0 function.
    let s = unsafe { (fmu.fmu.fmi2DoStep)(three.i, 0.0, 0.1, 1) };
    assert_eq!(s, common::ERROR);
    assert!(
        three
            .messages()
            .iter()
            .any(|m| m.contains("instance of the FMI 3.0 interface, not of FMI 2.0"))
    );
}

/// A state serialized by an FMI 3.0 instance and restored in another continues bit for bit.
#[test]
fn a_serialized_state_continues_in_another_instance() {
    let fmu = load();
    let a = Inst3::new(&fmu, false).expect("instantiated");
    a.init(2.0);
    for k in 0..4 {
        assert_eq!(a.step(k as f64 * 0.1, 0.1).0, OK);
    }
    let mut state: sys3::fmi3FMUState = std::ptr::null_mut();
    let mut size = 0;
    // SAFETY: writable out-arguments; the buffer has the size the FMU asked for.
    let bytes = unsafe {
        assert_eq!((fmu.f.fmi3GetFMUState)(a.i, &mut state), OK);
        assert_eq!(
            (fmu.f.fmi3SerializedFMUStateSize)(a.i, state, &mut size),
            OK
        );
        let mut bytes = vec![0u8; size];
        assert_eq!(
            (fmu.f.fmi3SerializeFMUState)(a.i, state, bytes.as_mut_ptr(), size),
            OK
        );
        assert_eq!((fmu.f.fmi3FreeFMUState)(a.i, &mut state), OK);
        bytes
    };
    let b = Inst3::new(&fmu, false).expect("instantiated");
    let mut restored: sys3::fmi3FMUState = std::ptr::null_mut();
    // SAFETY: the bytes and a writable handle.
    unsafe {
        assert_eq!(
            (fmu.f.fmi3DeserializeFMUState)(b.i, bytes.as_ptr(), bytes.len(), &mut restored),
            OK
        );
        assert_eq!((fmu.f.fmi3SetFMUState)(b.i, restored), OK);
        assert_eq!((fmu.f.fmi3FreeFMUState)(b.i, &mut restored), OK);
    }
    for k in 4..8 {
        let t = k as f64 * 0.1;
        assert_eq!(a.step(t, 0.1).0, OK);
        assert_eq!(b.step(t, 0.1).0, OK, "{:?}", b.messages());
        assert_eq!(a.get(&outputs()).1, b.get(&outputs()).1);
    }
}

/// Model Exchange: the event-mode handshake with its out-arguments, the state count, and the
/// derivatives and directional derivatives equal to the FMI 2.0 instance's.
#[test]
fn model_exchange_agrees_with_fmi2() {
    let fmu = load();
    let three = Inst3::new(&fmu, true).expect("instantiated");
    three.init(1.0);
    let mut flags = [true; 5];
    let mut next = f64::NAN;
    let mut n = 0;
    // SAFETY: writable out-arguments, arrays of the FMU's state count.
    unsafe {
        let [a, b, c, d, e] = &mut flags;
        assert_eq!(
            (fmu.f.fmi3UpdateDiscreteStates)(three.i, a, b, c, d, e, &mut next),
            OK
        );
        assert_eq!(
            (fmu.me.fmi3GetNumberOfContinuousStates)(three.i, &mut n),
            OK
        );
        assert_eq!((fmu.me.fmi3EnterContinuousTimeMode)(three.i), OK);
        assert_eq!((fmu.me.fmi3SetTime)(three.i, 0.5), OK);
        assert_eq!(
            (fmu.me.fmi3SetContinuousStates)(three.i, [0.3, -0.2].as_ptr(), 2),
            OK
        );
    }
    assert_eq!(flags, [false; 5]);
    assert_eq!(n, 2);
    let mut dx3 = [0.0; 2];
    // SAFETY: an array of two.
    assert_eq!(
        unsafe { (fmu.me.fmi3GetContinuousStateDerivatives)(three.i, dx3.as_mut_ptr(), 2) },
        OK
    );
    let two = Inst::model_exchange(&fmu.fmu, "me2");
    let mut dx2 = [0.0; 2];
    // SAFETY: a live FMI 2.0 Model Exchange instance and arrays of two.
    unsafe {
        assert_eq!(
            (two.fmu.fmi2SetupExperiment)(two.c, 0, 0.0, 0.0, 0, 0.0),
            OK2
        );
        assert_eq!(two.enter(), OK2);
        assert_eq!(two.exit(), OK2);
        assert_eq!((two.fmu.me.fmi2EnterContinuousTimeMode)(two.c), OK2);
        assert_eq!((two.fmu.me.fmi2SetTime)(two.c, 0.5), OK2);
        assert_eq!(
            (two.fmu.me.fmi2SetContinuousStates)(two.c, [0.3, -0.2].as_ptr(), 2),
            OK2
        );
        assert_eq!(
            (two.fmu.me.fmi2GetDerivatives)(two.c, dx2.as_mut_ptr(), 2),
            OK2
        );
    }
    assert_eq!(dx3, dx2);
    assert!(dx3.iter().any(|&d| d != 0.0));
    // ∂der(v)/∂x at these states through fmi3GetDirectionalDerivative, with lengths checked.
    let (unknown, known) = ([Var::DerV.vr()], [Var::X.vr()]);
    let mut sens = [0.0];
    // SAFETY: arrays of one.
    let s = unsafe {
        (fmu.f.fmi3GetDirectionalDerivative)(
            three.i,
            unknown.as_ptr(),
            1,
            known.as_ptr(),
            1,
            [1.0].as_ptr(),
            1,
            sens.as_mut_ptr(),
            1,
        )
    };
    assert_eq!(s, OK, "{:?}", three.messages());
    assert_eq!(sens[0], -4.0, "-k/m with the defaults k = 4, m = 1");
    // SAFETY: the seed array has one element; nSeed = 2 is refused before it is read.
    let s = unsafe {
        (fmu.f.fmi3GetDirectionalDerivative)(
            three.i,
            unknown.as_ptr(),
            1,
            known.as_ptr(),
            1,
            [1.0].as_ptr(),
            2,
            sens.as_mut_ptr(),
            1,
        )
    };
    assert_eq!(s, ERROR);
    // SetTime only in Continuous-Time Mode: Event Mode refuses it.
    let other = Inst3::new(&fmu, true).expect("instantiated");
    other.init(1.0);
    // SAFETY: a live instance.
    assert_eq!(unsafe { (fmu.me.fmi3SetTime)(other.i, 0.1) }, ERROR);
}

/// Calls the state table refuses, values the layer refuses, and handles that are no instance
/// (freed, or never made) are refused through the C API with fmi3Error and a logged reason.
#[test]
fn illegal_calls_bad_values_and_stale_handles_are_refused() {
    let fmu = load();
    let three = Inst3::new(&fmu, false).expect("instantiated");
    // fmi3DoStep before initialization, fmi3EnterEventMode in Co-Simulation.
    assert_eq!(three.step(0.0, 0.1).0, ERROR);
    assert!(
        three
            .messages()
            .iter()
            .any(|m| m == "fmi3DoStep: illegal call in state Instantiated"),
        "{:?}",
        three.messages()
    );
    let three = Inst3::new(&fmu, false).expect("instantiated");
    three.init(1.0);
    // SAFETY: a live instance.
    assert_eq!(unsafe { (fmu.f.fmi3EnterEventMode)(three.i) }, ERROR);
    assert!(
        three
            .messages()
            .iter()
            .any(|m| m.contains("a ModelExchange function, and this is a CoSimulation instance")),
        "{:?}",
        three.messages()
    );
    // A non-finite input, and `time` with a null output array (no crash: refused).
    let three = Inst3::new(&fmu, false).expect("instantiated");
    three.init(1.0);
    let force = [Var::Force.vr()];
    // SAFETY: arrays of one.
    assert_eq!(
        unsafe { (fmu.f.fmi3SetFloat64)(three.i, force.as_ptr(), 1, [f64::NAN].as_ptr(), 1) },
        ERROR
    );
    assert!(
        three
            .messages()
            .iter()
            .any(|m| m.contains("\"force\" = NaN: non-finite values are refused")),
        "{:?}",
        three.messages()
    );
    let three = Inst3::new(&fmu, false).expect("instantiated");
    three.init(1.0);
    let time = [fmi2::time_value_reference::<oscillator::Oscillator>()];
    // SAFETY: a null output array with one value reference: refused before anything is written.
    assert_eq!(
        unsafe { (fmu.f.fmi3GetFloat64)(three.i, time.as_ptr(), 1, std::ptr::null_mut(), 1) },
        ERROR
    );
    assert!(
        three
            .messages()
            .iter()
            .any(|m| m.contains("null output pointer with length 1")),
        "{:?}",
        three.messages()
    );
    // A freed handle and one that never was an instance.
    let gone = Inst3::new(&fmu, false).expect("instantiated");
    let handle = gone.i;
    drop(gone);
    let mut x = 0.0;
    for h in [handle, std::ptr::dangling_mut::<c_void>()] {
        // SAFETY: the layer looks a handle up before it reads anything behind it.
        assert_eq!(
            unsafe { (fmu.f.fmi3GetFloat64)(h, &0, 1, &mut x, 1) },
            ERROR
        );
        // SAFETY: as above.
        assert_eq!(unsafe { (fmu.f.fmi3Terminate)(h) }, ERROR);
    }
}
