//! Helpers for the FMU crates' tests of the mapping from variables to their structs (not a part
//! of the FMI interface; they panic on a name the table does not hold).

use crate::vars::{Start, Values, Variables};
use model_description::Causality;

/// For the mapping tests of FMU crates: every Real parameter of a table's values set to a value
/// of its own near its start (start · (1 + 1e-4·k) + 1e-4·k for the k-th parameter, k from 1,
/// clamped to the variable's bounds), every Integer parameter with a range of more than ten
/// values (counts and seeds, not codes) to start + k, and every Boolean parameter flipped, as
/// fmi2SetReal, fmi2SetInteger and fmi2SetBoolean would set them. Each Real and each Integer so
/// set is distinct from the others of its type (checked), so a field that took another
/// parameter's value shows in a comparison; for the Booleans, which two values cannot tell
/// apart, see [`one_flag_flipped`].
pub fn distinct_parameters<V: Variables>() -> Values<V> {
    let mut v = Values::<V>::from_start();
    let mut taken: Vec<f64> = Vec::new();
    let mut taken_int: Vec<i32> = Vec::new();
    let mut k = 0.0;
    for var in V::ALL {
        let d = var.def();
        if d.causality != Causality::Parameter {
            continue;
        }
        let i = var.vr() as usize;
        match d.start {
            Start::Real(x) => {
                k += 1.0;
                let mut y = x * (1.0 + 1e-4 * k) + 1e-4 * k;
                y = y.clamp(d.min.unwrap_or(f64::MIN), d.max.unwrap_or(f64::MAX));
                assert!(!taken.contains(&y), "{}: {y} is not distinct", d.name);
                taken.push(y);
                v.reals[i] = y;
            }
            Start::Integer(n) => {
                k += 1.0;
                let (lo, hi) = (d.min.unwrap_or(f64::MIN), d.max.unwrap_or(f64::MAX));
                if hi - lo > 10.0 {
                    let m = n + k as i32;
                    assert!(f64::from(m) <= hi, "{}: {m} is above its maximum", d.name);
                    assert!(!taken_int.contains(&m), "{}: {m} is not distinct", d.name);
                    taken_int.push(m);
                    v.integers[i] = m;
                }
            }
            Start::Boolean(b) => v.booleans[i] = !b,
            Start::String(_) => {}
        }
    }
    v
}

/// For the mapping tests of FMU crates: for each Boolean parameter, its name and the start values
/// with that one flipped (two switches swapped between their fields show only so).
pub fn one_flag_flipped<V: Variables>() -> Vec<(&'static str, Values<V>)> {
    V::ALL
        .iter()
        .filter_map(|var| {
            let d = var.def();
            let Start::Boolean(b) = d.start else {
                return None;
            };
            (d.causality == Causality::Parameter).then(|| {
                let mut v = Values::<V>::from_start();
                v.booleans[var.vr() as usize] = !b;
                (d.name, v)
            })
        })
        .collect()
}

/// The value of the Real variable `name` of a table's values (for the mapping tests; panics on
/// a name that the table does not hold as a Real).
pub fn real_named<V: Variables>(values: &Values<V>, name: &str) -> f64 {
    match V::ALL.iter().find(|v| v.def().name == name) {
        Some(v) if matches!(v.def().start, Start::Real(_)) => values.reals[v.vr() as usize],
        _ => panic!("no Real variable {name}"),
    }
}

/// The value of the Boolean variable `name` (as [`real_named`]).
pub fn boolean_named<V: Variables>(values: &Values<V>, name: &str) -> bool {
    match V::ALL.iter().find(|v| v.def().name == name) {
        Some(v) if matches!(v.def().start, Start::Boolean(_)) => values.booleans[v.vr() as usize],
        _ => panic!("no Boolean variable {name}"),
    }
}

/// The value of the Integer variable `name` (as [`real_named`]).
pub fn integer_named<V: Variables>(values: &Values<V>, name: &str) -> i32 {
    match V::ALL.iter().find(|v| v.def().name == name) {
        Some(v) if matches!(v.def().start, Start::Integer(_)) => values.integers[v.vr() as usize],
        _ => panic!("no Integer variable {name}"),
    }
}
