//! The export layer's state machines through the real C ABI: every FMI function in every state the
//! Oscillator can reach, as a Co-Simulation slave and as a Model Exchange model, against the
//! standard's calling-sequence tables written out here.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::*;
use fmi2::state::{Func, Interface};
use fmi2::sys;
use std::ptr::{null, null_mut};

fn fmu() -> Fmu {
    Fmu::load(&library_path())
}

/// Call `func` with well-formed arguments; return its status.
fn call(f: &Fmu, i: &Inst, func: Func) -> sys::fmi2Status {
    let c = i.c;
    let vr = [FORCE];
    let ivr = [STEPS];
    let bvr = [11u32];
    let svr = [LABEL];
    let mut r = [0.0];
    let mut n = [0i32];
    let mut s: [sys::fmi2String; 1] = [null()];
    let label = [c"x".as_ptr()];
    let mut size = 0usize;
    let mut st: sys::fmi2FMUstate = null_mut();
    let mut status = 0;
    let mut buf = vec![0i8; 16];
    let mut info = sys::fmi2EventInfo {
        newDiscreteStatesNeeded: 0,
        terminateSimulation: 0,
        nominalsOfContinuousStatesChanged: 0,
        valuesOfContinuousStatesChanged: 0,
        nextEventTimeDefined: 0,
        nextEventTime: 0.0,
    };
    let mut x2 = [1.0, 0.0];
    let (mut b1, mut b2) = (0, 0);
    let me = &f.me;
    // SAFETY: every pointer is valid for the lengths given.
    unsafe {
        match func {
            Func::SetDebugLogging => (f.fmi2SetDebugLogging)(c, 1, 0, null()),
            Func::FreeInstance => OK, // exercised by Drop
            Func::SetupExperiment => (f.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 0, 0.0),
            Func::EnterInitializationMode => (f.fmi2EnterInitializationMode)(c),
            Func::ExitInitializationMode => (f.fmi2ExitInitializationMode)(c),
            Func::Terminate => (f.fmi2Terminate)(c),
            Func::Reset => (f.fmi2Reset)(c),
            Func::GetReal => (f.fmi2GetReal)(c, vr.as_ptr(), 1, r.as_mut_ptr()),
            Func::GetInteger => (f.fmi2GetInteger)(c, ivr.as_ptr(), 1, n.as_mut_ptr()),
            Func::GetBoolean => (f.fmi2GetBoolean)(c, bvr.as_ptr(), 1, n.as_mut_ptr()),
            Func::GetString => (f.fmi2GetString)(c, svr.as_ptr(), 1, s.as_mut_ptr()),
            Func::SetReal => (f.fmi2SetReal)(c, vr.as_ptr(), 1, [1.0].as_ptr()),
            Func::SetInteger => (f.fmi2SetInteger)(c, [FAULT].as_ptr(), 1, [0].as_ptr()),
            Func::SetBoolean => (f.fmi2SetBoolean)(c, bvr.as_ptr(), 1, [1].as_ptr()),
            Func::SetString => (f.fmi2SetString)(c, svr.as_ptr(), 1, label.as_ptr()),
            Func::GetFMUstate => {
                let r = (f.fmi2GetFMUstate)(c, &mut st);
                if r == OK {
                    (f.fmi2FreeFMUstate)(c, &mut st);
                }
                r
            }
            Func::SetFMUstate
            | Func::FreeFMUstate
            | Func::SerializedFMUstateSize
            | Func::SerializeFMUstate => {
                // A state of the same instance when it can be had; else a null one.
                let _ = (f.fmi2GetFMUstate)(c, &mut st);

                match func {
                    Func::SetFMUstate => (f.fmi2SetFMUstate)(c, st),
                    Func::FreeFMUstate => (f.fmi2FreeFMUstate)(c, &mut st),
                    Func::SerializedFMUstateSize => {
                        (f.fmi2SerializedFMUstateSize)(c, st, &mut size)
                    }
                    _ => {
                        (f.fmi2SerializedFMUstateSize)(c, st, &mut size);
                        buf.resize(size, 0);
                        (f.fmi2SerializeFMUstate)(c, st, buf.as_mut_ptr(), size)
                    }
                }
            }
            Func::DeSerializeFMUstate => {
                (f.fmi2DeSerializeFMUstate)(c, buf.as_ptr(), buf.len(), &mut st)
            }
            Func::GetDirectionalDerivative => (f.fmi2GetDirectionalDerivative)(
                c,
                vr.as_ptr(),
                1,
                vr.as_ptr(),
                1,
                r.as_ptr(),
                r.as_mut_ptr(),
            ),
            Func::SetRealInputDerivatives => {
                (f.fmi2SetRealInputDerivatives)(c, vr.as_ptr(), 1, [1].as_ptr(), r.as_ptr())
            }
            Func::GetRealOutputDerivatives => {
                (f.fmi2GetRealOutputDerivatives)(c, [X].as_ptr(), 1, [1].as_ptr(), r.as_mut_ptr())
            }
            Func::DoStep => (f.fmi2DoStep)(c, 0.0, 0.01, 1),
            Func::CancelStep => (f.fmi2CancelStep)(c),
            Func::GetStatus => {
                (f.fmi2GetStatus)(c, sys::fmi2StatusKind_fmi2DoStepStatus, &mut status)
            }
            Func::GetRealStatus => (f.fmi2GetRealStatus)(
                c,
                sys::fmi2StatusKind_fmi2LastSuccessfulTime,
                r.as_mut_ptr(),
            ),
            Func::GetIntegerStatus => {
                (f.fmi2GetIntegerStatus)(c, sys::fmi2StatusKind_fmi2DoStepStatus, n.as_mut_ptr())
            }
            Func::GetBooleanStatus => {
                (f.fmi2GetBooleanStatus)(c, sys::fmi2StatusKind_fmi2Terminated, n.as_mut_ptr())
            }
            Func::GetStringStatus => {
                (f.fmi2GetStringStatus)(c, sys::fmi2StatusKind_fmi2PendingStatus, s.as_mut_ptr())
            }
            Func::EnterEventMode => (me.fmi2EnterEventMode)(c),
            Func::NewDiscreteStates => (me.fmi2NewDiscreteStates)(c, &mut info),
            Func::EnterContinuousTimeMode => (me.fmi2EnterContinuousTimeMode)(c),
            Func::CompletedIntegratorStep => {
                (me.fmi2CompletedIntegratorStep)(c, 1, &mut b1, &mut b2)
            }
            Func::SetTime => (me.fmi2SetTime)(c, 0.0),
            Func::SetContinuousStates => (me.fmi2SetContinuousStates)(c, x2.as_ptr(), 2),
            Func::GetDerivatives => (me.fmi2GetDerivatives)(c, x2.as_mut_ptr(), 2),
            Func::GetEventIndicators => (me.fmi2GetEventIndicators)(c, null_mut(), 0),
            Func::GetContinuousStates => (me.fmi2GetContinuousStates)(c, x2.as_mut_ptr(), 2),
            Func::GetNominalsOfContinuousStates => {
                (me.fmi2GetNominalsOfContinuousStates)(c, x2.as_mut_ptr(), 2)
            }
        }
    }
}

/// The FMI 2.0 Co-Simulation calling-sequence table (standard, section 4.2.4), written out here
/// independently of `fmi2::state`: one row per function, one column per state, in the order
/// instantiated, initializationMode, stepComplete, stepInProgress, stepFailed, stepCanceled,
/// terminated, error, fatal ('x' = may be called). Transcribed from the standard's table (as the
/// Reference FMUs encode it in their MASK_ constants). Model Exchange's own functions have no
/// place in a Co-Simulation slave's table.
const STANDARD: [(Func, &str); 41] = [
    (Func::SetDebugLogging, "xxxxxxxx."),
    (Func::FreeInstance, "xxx.xxxx."),
    (Func::SetupExperiment, "x........"),
    (Func::EnterInitializationMode, "x........"),
    (Func::ExitInitializationMode, ".x......."),
    (Func::Terminate, "..x.x...."),
    (Func::Reset, "xxx.xxxx."),
    (Func::GetReal, ".xx.xxxx."),
    (Func::GetInteger, ".xx.xxxx."),
    (Func::GetBoolean, ".xx.xxxx."),
    (Func::GetString, ".xx.xxxx."),
    (Func::SetReal, "xxx......"),
    (Func::SetInteger, "xxx......"),
    (Func::SetBoolean, "xxx......"),
    (Func::SetString, "xxx......"),
    (Func::GetFMUstate, "xxx.xxxx."),
    (Func::SetFMUstate, "xxx.xxxx."),
    (Func::FreeFMUstate, "xxx.xxxx."),
    (Func::SerializedFMUstateSize, "xxx.xxxx."),
    (Func::SerializeFMUstate, "xxx.xxxx."),
    (Func::DeSerializeFMUstate, "xxx.xxxx."),
    (Func::GetDirectionalDerivative, ".xx.xxxx."),
    (Func::SetRealInputDerivatives, "xxx......"),
    (Func::GetRealOutputDerivatives, "..x.xxxx."),
    (Func::DoStep, "..x......"),
    (Func::CancelStep, "...x....."),
    (Func::GetStatus, "..xxx.x.."),
    (Func::GetRealStatus, "..xxx.x.."),
    (Func::GetIntegerStatus, "..xxx.x.."),
    (Func::GetBooleanStatus, "..xxx.x.."),
    (Func::GetStringStatus, "..xxx.x.."),
    (Func::EnterEventMode, "........."),
    (Func::NewDiscreteStates, "........."),
    (Func::EnterContinuousTimeMode, "........."),
    (Func::CompletedIntegratorStep, "........."),
    (Func::SetTime, "........."),
    (Func::SetContinuousStates, "........."),
    (Func::GetDerivatives, "........."),
    (Func::GetEventIndicators, "........."),
    (Func::GetContinuousStates, "........."),
    (Func::GetNominalsOfContinuousStates, "........."),
];

/// The FMI 2.0 Model Exchange calling-sequence table (standard, section 3.2.3), written out here
/// independently of `fmi2::state`: one row per function, one column per state, in the order
/// instantiated, initializationMode, eventMode, continuousTimeMode, terminated, error, fatal
/// ('x' = may be called). Transcribed from the standard's table (as the Reference FMUs encode it
/// in their MASK_ constants). Co-Simulation's own functions have no place in it.
const STANDARD_ME: [(Func, &str); 41] = [
    (Func::SetDebugLogging, "xxxxxx."),
    (Func::FreeInstance, "xxxxxx."),
    (Func::SetupExperiment, "x......"),
    (Func::EnterInitializationMode, "x......"),
    (Func::ExitInitializationMode, ".x....."),
    (Func::Terminate, "..xx..."),
    (Func::Reset, "xxxxxx."),
    (Func::GetReal, ".xxxxx."),
    (Func::GetInteger, ".xxxxx."),
    (Func::GetBoolean, ".xxxxx."),
    (Func::GetString, ".xxxxx."),
    (Func::SetReal, "xxxx..."),
    (Func::SetInteger, "xxx...."),
    (Func::SetBoolean, "xxx...."),
    (Func::SetString, "xxx...."),
    (Func::GetFMUstate, "xxxxxx."),
    (Func::SetFMUstate, "xxxxxx."),
    (Func::FreeFMUstate, "xxxxxx."),
    (Func::SerializedFMUstateSize, "xxxxxx."),
    (Func::SerializeFMUstate, "xxxxxx."),
    (Func::DeSerializeFMUstate, "xxxxxx."),
    (Func::GetDirectionalDerivative, ".xxxxx."),
    (Func::SetRealInputDerivatives, "......."),
    (Func::GetRealOutputDerivatives, "......."),
    (Func::DoStep, "......."),
    (Func::CancelStep, "......."),
    (Func::GetStatus, "......."),
    (Func::GetRealStatus, "......."),
    (Func::GetIntegerStatus, "......."),
    (Func::GetBooleanStatus, "......."),
    (Func::GetStringStatus, "......."),
    (Func::EnterEventMode, "..xx..."),
    (Func::NewDiscreteStates, "..x...."),
    (Func::EnterContinuousTimeMode, "..x...."),
    (Func::CompletedIntegratorStep, "...x..."),
    (Func::SetTime, "..xx..."),
    (Func::SetContinuousStates, "...x..."),
    (Func::GetDerivatives, "..xxxx."),
    (Func::GetEventIndicators, ".xxxxx."),
    (Func::GetContinuousStates, ".xxxxx."),
    (Func::GetNominalsOfContinuousStates, "x.xxxx."),
];

/// Where the Model Exchange table departs from the standard's on purpose (column as above).
const DEVIATIONS_ME: [(Func, usize, bool, &str); 2] = [
    (
        Func::FreeInstance,
        6,
        true,
        "a host can always release the memory of a fatal instance",
    ),
    (
        Func::GetDerivatives,
        1,
        true,
        "FMI 2.0.1 allows the initial derivatives in initialization mode (fmi-standard#288)",
    ),
];

fn standard_me_allows(func: Func, state: usize) -> bool {
    if let Some(d) = DEVIATIONS_ME.iter().find(|d| d.0 == func && d.1 == state) {
        return d.2;
    }
    let row = STANDARD_ME
        .iter()
        .find(|r| r.0 == func)
        .expect("every function has a row");
    row.1.as_bytes()[state] == b'x'
}

/// The column of a state in [`STANDARD_ME`].
fn me_column(s: fmi2::state::State) -> Option<usize> {
    use fmi2::state::State as S;
    Some(match s {
        S::Instantiated => 0,
        S::InitializationMode => 1,
        S::EventMode => 2,
        S::ContinuousTimeMode => 3,
        S::Terminated => 4,
        S::Error => 5,
        S::Fatal => 6,
        _ => return None,
    })
}

/// Where this FMU departs from the standard's table on purpose, with the reason. States this FMU
/// can never enter (stepInProgress, stepCanceled: canRunAsynchronuously = false) are listed too.
const DEVIATIONS: [(Func, usize, bool, &str); 7] = [
    (
        Func::FreeInstance,
        8,
        true,
        "a host can always release the memory of a fatal instance",
    ),
    (
        Func::FreeInstance,
        3,
        true,
        "stepInProgress is never entered",
    ),
    (Func::GetStatus, 5, true, "stepCanceled is never entered"),
    (
        Func::GetRealStatus,
        5,
        true,
        "stepCanceled is never entered",
    ),
    (
        Func::GetIntegerStatus,
        5,
        true,
        "stepCanceled is never entered",
    ),
    (
        Func::GetBooleanStatus,
        5,
        true,
        "stepCanceled is never entered",
    ),
    (
        Func::GetStringStatus,
        5,
        true,
        "stepCanceled is never entered",
    ),
];

fn standard_allows(func: Func, state: usize) -> bool {
    if let Some(d) = DEVIATIONS.iter().find(|d| d.0 == func && d.1 == state) {
        return d.2;
    }
    let row = STANDARD
        .iter()
        .find(|r| r.0 == func)
        .expect("every function has a row");
    row.1.as_bytes()[state] == b'x'
}

fn column(r: Reach) -> usize {
    match r {
        Reach::Instantiated => 0,
        Reach::Init => 1,
        Reach::StepComplete => 2,
        Reach::StepFailed => 4,
        Reach::Terminated => 6,
        Reach::Error => 7,
        Reach::Fatal => 8,
        other => panic!("{other:?} is a Model Exchange state"),
    }
}

fn allowed(f: Func, s: fmi2::state::State) -> bool {
    fmi2::state::allowed(f, s, Interface::CoSimulation)
}

#[test]
fn the_state_table_is_the_standards_in_every_cell() {
    // The column order of STANDARD is the order of `State::ALL` (checked: the standard's order).
    let all = fmi2::state::State::ALL;
    use fmi2::state::State as S;
    let states = &all[..9];
    assert_eq!(
        states,
        [
            S::Instantiated,
            S::InitializationMode,
            S::StepComplete,
            S::StepInProgress,
            S::StepFailed,
            S::StepCanceled,
            S::Terminated,
            S::Error,
            S::Fatal
        ]
    );
    assert_eq!(STANDARD.len(), Func::ALL.len());
    assert_eq!(STANDARD_ME.len(), Func::ALL.len());
    for func in Func::ALL {
        for s in all {
            if let Some(k) = me_column(s) {
                assert_eq!(
                    fmi2::state::allowed(func, s, Interface::ModelExchange),
                    standard_me_allows(func, k),
                    "Model Exchange: {func:?} in {s:?}: the table differs from the standard's"
                );
            }
        }
        for (k, s) in states.iter().enumerate() {
            assert_eq!(
                allowed(func, *s),
                standard_allows(func, k),
                "{func:?} in {s:?}: the table differs from the standard's"
            );
        }
    }
}

#[test]
fn every_function_in_every_state_follows_the_table() {
    let f = fmu();
    let reaches = [
        Reach::Instantiated,
        Reach::Init,
        Reach::StepComplete,
        Reach::StepFailed,
        Reach::Terminated,
        Reach::Error,
        Reach::Fatal,
    ];
    let mut checked = 0;
    for r in reaches {
        for func in Func::ALL {
            if func == Func::FreeInstance {
                continue;
            }
            let name = format!("table_{r:?}_{func:?}");
            let i = reach(&f, r, &name);
            let before = i.log().len();
            let status = call(&f, &i, func);
            let log = i.log()[before..].join(" | ");
            assert!(allowed(func, state_of(r)) == standard_allows(func, column(r)));
            if standard_allows(func, column(r)) {
                assert!(
                    !log.contains("illegal call"),
                    "{name}: allowed but refused: {log}"
                );
            } else {
                assert_eq!(status, ERROR, "{name}: not allowed but returned {status}");
                assert!(
                    log.contains(&format!("{}: illegal call in state", func.c_name())),
                    "{name}: {log}"
                );
            }
            checked += 1;
        }
    }
    assert_eq!(checked, 7 * 40);
}

/// The same through the C ABI for a Model Exchange instance, in each of its seven states.
#[test]
fn every_function_in_every_model_exchange_state_follows_the_table() {
    let f = fmu();
    let reaches = [
        Reach::MeInstantiated,
        Reach::MeInit,
        Reach::EventMode,
        Reach::ContinuousTime,
        Reach::MeTerminated,
        Reach::MeError,
        Reach::MeFatal,
    ];
    let mut checked = 0;
    for r in reaches {
        for func in Func::ALL {
            if func == Func::FreeInstance {
                continue;
            }
            let name = format!("me_table_{r:?}_{func:?}");
            let i = reach(&f, r, &name);
            let before = i.log().len();
            let status = call(&f, &i, func);
            let log = i.log()[before..].join(" | ");
            let k = me_column(state_of(r)).expect("a Model Exchange state");
            let want = standard_me_allows(func, k);
            assert_eq!(
                fmi2::state::allowed(func, state_of(r), Interface::ModelExchange),
                want
            );
            if want {
                assert!(
                    !log.contains("illegal call"),
                    "{name}: allowed but refused: {log}"
                );
            } else {
                assert_eq!(status, ERROR, "{name}: not allowed but returned {status}");
                assert!(
                    log.contains(&format!("{}: illegal call in state", func.c_name())),
                    "{name}: {log}"
                );
            }
            checked += 1;
        }
    }
    assert_eq!(checked, 7 * 40);
}
