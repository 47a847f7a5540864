//! The FMI 2.0 Co-Simulation functions, generic over a [`Model`].
//!
//! [`export_fmu!`](crate::export_fmu) wraps each of these in an `extern "C"` function with the
//! standard's name. Every function here takes raw pointers from the host, checks them, and runs its
//! body inside `catch_unwind`. The module is split by role:
//! - this file: the instance and snapshot types and the checks an instance makes on its values;
//! - `registry`: live handles (never-reused tokens);
//! - `boundary`: the entry of every call (lookup, state table, `catch_unwind`, logging) and the
//!   only readers of host memory;
//! - `lifecycle`, `values`, `fmu_state` (with its byte layout in `serial`) and `step`: the
//!   functions of the standard, grouped as in its section 2.1 and 4.2.
//!
//! Every function that takes an instance is `unsafe`, also those without pointer arguments: while
//! a call runs, the layer holds the only reference to the instance, which is sound because the host
//! calls an instance from one thread at a time and frees it during no other call on it (FMI 2.0
//! section 2.1.1). A handle that is not a live instance is refused whatever the host passes.

pub(crate) mod boundary;
mod fmu_state;
mod lifecycle;
mod model_exchange;
pub(crate) mod registry;
mod serial;
mod step;
mod values;

pub use fmu_state::*;
pub use lifecycle::*;
pub use model_exchange::*;
pub use step::*;
pub use values::*;

use crate::logger::{Logger, Status};
use crate::state::{Interface, State, Version};
use crate::vars::{SetPhase, Start, Values, Variables};
use crate::{Model, sys};
use serde::{Deserialize, Serialize};
use std::collections::HashSet;
use std::ffi::CString;
use std::path::PathBuf;

pub(crate) const INSTANCE_MAGIC: u64 = 0x4649_324d_494e_5354; // "FI2MINST"
pub(crate) const SNAPSHOT_MAGIC: u64 = 0x4649_324d_5354_4154; // "FI2MSTAT"
pub(crate) const FREED_MAGIC: u64 = 0xdead_dead_dead_dead;

/// Header of a serialized FMU state.
pub(crate) const SERIAL_TAG: &[u8; 8] = b"FMI2RSST";
/// Version of the serialized layout; bump when `Snapshot` changes. Version 2 added the SHA-256 of
/// the payload to the header; version 3 the flag of pending deferred outputs; version 4 the
/// interface of the instance and the Model Exchange evaluation flag.
pub const SERIAL_VERSION: u32 = 4;

/// Largest number of value references accepted in one get/set call. The C API cannot tell us how long
/// the host's arrays are; a count beyond this is taken as a corrupted argument, not read.
pub const MAX_VALUE_REFERENCES: usize = 1 << 20;

/// How far `currentCommunicationPoint` may be from the FMU's own time, relative to max(1, |t|); see
/// [`time_tolerance`].
pub const TIME_TOLERANCE: f64 = 1e-9;

/// Every phase in which variables may be set.
const PHASES: [SetPhase; 4] = [
    SetPhase::Instantiated,
    SetPhase::Initialization,
    SetPhase::Stepping,
    SetPhase::ContinuousTime,
];

/// The bit of `p` in [`Instance`]'s table of settable phases.
fn phase_bit(p: SetPhase) -> u8 {
    match p {
        SetPhase::Instantiated => 1,
        SetPhase::Initialization => 2,
        SetPhase::Stepping => 4,
        SetPhase::ContinuousTime => 8,
    }
}

/// The base types as [`Instance`]'s table of kinds holds them.
pub(crate) const REAL: u8 = 0;
/// See [`REAL`].
pub(crate) const INTEGER: u8 = 1;
/// See [`REAL`].
pub(crate) const BOOLEAN: u8 = 2;
/// See [`REAL`].
pub(crate) const STRING: u8 = 3;

/// The base type of a variable with this start value.
pub(crate) fn kind_of(s: &Start) -> u8 {
    match s {
        Start::Real(_) => REAL,
        Start::Integer(_) => INTEGER,
        Start::Boolean(_) => BOOLEAN,
        Start::String(_) => STRING,
    }
}

/// The bits of the base type in [`Instance`]'s table of kinds.
const KIND_BITS: u8 = 3;
/// The bit of a deferred variable ([`Model::is_deferred`]) in [`Instance`]'s table of kinds.
pub(crate) const DEFERRED: u8 = 4;

/// Whether the kind bits `k` (of one variable, or several joined with `|`) hold the deferred bit.
fn has_deferred_bit(k: u8) -> bool {
    k & DEFERRED != 0
}

/// The name of a base type of [`kind_of`].
fn kind_name(k: u8) -> &'static str {
    match k {
        REAL => "Real",
        INTEGER => "Integer",
        BOOLEAN => "Boolean",
        _ => "String",
    }
}

/// Whether every number in `xs` is finite (see [`Instance::check_finite`]).
pub(crate) fn all_finite(xs: &[f64]) -> bool {
    let mut sums = [0.0f64; 8];
    let mut chunks = xs.chunks_exact(8);
    for c in &mut chunks {
        for (s, x) in sums.iter_mut().zip(c) {
            *s += x * 0.0;
        }
    }
    let rest: f64 = chunks.remainder().iter().map(|x| x * 0.0).sum();
    sums.iter().sum::<f64>() + rest == 0.0
}

/// The tolerance on a communication point near `t` for a step `h`: 1e-9 relative to max(1, |t|),
/// but never more than a thousandth of the step (at t = 1e9 the relative bound alone would accept a
/// point 450 steps of 2 ms away), and never less than four units in the last place of `t`, which a
/// host that adds up its steps in floating point can always be off by.
pub fn time_tolerance(t: f64, h: f64) -> f64 {
    let ulp = f64::from_bits(t.abs().to_bits() + 1) - t.abs();
    (TIME_TOLERANCE * t.abs().max(1.0))
        .min(1e-3 * h)
        .max(4.0 * ulp)
}

pub(crate) struct Fail(pub(crate) Status, pub(crate) String);

pub(crate) fn err<T>(msg: impl Into<String>) -> Result<T, Fail> {
    Err(Fail(Status::Error, msg.into()))
}

/// Everything that a saved FMU state holds: what is needed to continue bit-identically.
#[derive(Clone, Serialize, Deserialize)]
#[serde(bound = "")]
pub(crate) struct Snapshot<M: Model> {
    /// Co-Simulation or Model Exchange, as instantiated (kept by fmi2Reset).
    pub(crate) interface: Interface,
    pub(crate) state: State,
    pub(crate) time: f64,
    pub(crate) start_time: f64,
    pub(crate) stop_time: Option<f64>,
    pub(crate) tolerance: Option<f64>,
    pub(crate) last_successful_time: f64,
    pub(crate) terminated_by_model: bool,
    pub(crate) dirty: bool,
    /// The deferred outputs are those of an earlier time: complete them before a getter reads one.
    pub(crate) outputs_pending: bool,
    /// Model Exchange: the time, a state or an input changed since the derivatives and outputs
    /// were last evaluated ([`Model::evaluate`]).
    pub(crate) me_dirty: bool,
    pub(crate) values: Values<M::Var>,
    pub(crate) model: M,
}

/// An FMU state handed to the host as `fmi2FMUstate`.
pub(crate) struct SnapshotBox<M: Model> {
    magic: u64,
    snap: Snapshot<M>,
}

/// What the getters and setters check a value reference against, derived once per instance from
/// its declaration (matching the declaration's start value and re-deriving the settable phases
/// took a few dozen instructions per value).
#[derive(Clone, Copy)]
struct Slot {
    /// The base type ([`kind_of`]), plus [`DEFERRED`] when the model computes it only when asked.
    kind: u8,
    /// The phases in which it may be set, one bit per [`SetPhase`].
    settable: u8,
    /// The minimum, -inf where the table declares none.
    lo: f64,
    /// The maximum, +inf where the table declares none.
    hi: f64,
}

/// One FMU instance; `fmi2Component` points to it.
pub struct Instance<M: Model> {
    pub(crate) magic: u64,
    /// The table's declarations, evaluated once per instance (the hot paths look them up by vr).
    pub(crate) defs: Vec<crate::VarDef>,
    /// Per value reference: what the getters and setters check each value against.
    slots: Vec<Slot>,
    /// Whether the model has any deferred variable.
    pub(crate) any_deferred: bool,
    /// Whether a deferred output depends directly on the inputs ([`crate::VarDef::feedthrough`]):
    /// then setting a variable makes the deferred outputs pending again, so a getter after a setter
    /// sees the outputs of the values just set. FMI 2.0 allows fmi2Get* after fmi2Set* between
    /// steps without saying what a feedthrough output then holds; recomputing it from the new
    /// inputs is what the Reference FMUs do (their getters recompute after a setter) and what a
    /// master iterating over a feedthrough loop needs.
    pub(crate) deferred_feedthrough: bool,
    pub(crate) log: Logger,
    /// The standard it was instantiated through; it answers that standard's functions only.
    pub(crate) version: Version,
    pub(crate) guid: String,
    pub(crate) resource_dir: Option<PathBuf>,
    pub(crate) cur: Snapshot<M>,
    pub(crate) live_snapshots: HashSet<usize>,
    pub(crate) pending_status: CString,
}

impl<M: Model> Instance<M> {
    /// A new FMI 2.0 instance.
    #[cfg(test)]
    pub(crate) fn fresh(
        log: Logger,
        guid: String,
        resource_dir: Option<PathBuf>,
        interface: Interface,
    ) -> Self {
        Self::fresh_as(log, guid, resource_dir, interface, Version::Fmi2)
    }

    /// A new instance of either standard.
    pub(crate) fn fresh_as(
        log: Logger,
        guid: String,
        resource_dir: Option<PathBuf>,
        interface: Interface,
        version: Version,
    ) -> Self {
        Instance {
            magic: INSTANCE_MAGIC,
            version,
            defs: M::Var::ALL.iter().map(|v| v.def()).collect(),
            slots: M::Var::ALL
                .iter()
                .map(|v| {
                    let d = v.def();
                    Slot {
                        kind: kind_of(&d.start) | if M::is_deferred(*v) { DEFERRED } else { 0 },
                        settable: PHASES
                            .iter()
                            .filter(|&&p| d.settable_in(p))
                            .fold(0, |bits, &p| bits | phase_bit(p)),
                        lo: d.min.unwrap_or(f64::NEG_INFINITY),
                        hi: d.max.unwrap_or(f64::INFINITY),
                    }
                })
                .collect(),
            any_deferred: M::Var::ALL.iter().any(|v| M::is_deferred(*v)),
            deferred_feedthrough: M::Var::ALL
                .iter()
                .any(|v| M::is_deferred(*v) && v.def().feedthrough),
            log,
            guid,
            resource_dir,
            cur: Self::initial_snapshot(interface),
            live_snapshots: HashSet::new(),
            pending_status: CString::default(),
        }
    }

    fn initial_snapshot(interface: Interface) -> Snapshot<M> {
        Snapshot {
            interface,
            state: State::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            tolerance: None,
            last_successful_time: 0.0,
            terminated_by_model: false,
            dirty: true,
            outputs_pending: false,
            me_dirty: true,
            values: Values::from_start(),
            model: M::new(),
        }
    }

    /// The directory of the FMU's resources, when the host gave a usable location.
    pub fn resource_dir(&self) -> Option<&std::path::Path> {
        self.resource_dir.as_deref()
    }

    fn phase(&self) -> Option<SetPhase> {
        match self.cur.state {
            State::Instantiated => Some(SetPhase::Instantiated),
            State::InitializationMode => Some(SetPhase::Initialization),
            State::StepComplete | State::EventMode => Some(SetPhase::Stepping),
            State::ContinuousTimeMode => Some(SetPhase::ContinuousTime),
            _ => None,
        }
    }

    /// Recompute the initial values when something changed during initialization mode.
    #[inline]
    fn refresh_initial(&mut self) -> Result<(), Fail> {
        if self.cur.state == State::InitializationMode && self.cur.dirty {
            let start = self.cur.start_time;
            self.cur
                .model
                .initialize(&mut self.cur.values, start, &self.log)
                .or_else(|e| err(format!("initialization failed: {e}")))?;
            if self.cur.interface == Interface::ModelExchange {
                self.cur
                    .model
                    .evaluate(&mut self.cur.values, start)
                    .or_else(|e| err(format!("the initial derivatives: {e}")))?;
                self.cur.me_dirty = false;
            }
            // No state whose outputs are not finite is accepted: the host gets the reason now,
            // not a NaN with fmi2OK or a failure at the first step.
            self.check_finite(|| "initialization".into())?;
            self.cur.dirty = false;
        }
        Ok(())
    }

    /// Model Exchange: evaluate the derivatives and outputs when the time, a state or an input
    /// changed since the last evaluation (initialization mode has its own, [`Self::refresh_initial`]).
    #[inline]
    fn refresh_model_exchange(&mut self) -> Result<(), Fail> {
        if self.cur.interface == Interface::ModelExchange
            && self.cur.me_dirty
            && self.cur.state != State::InitializationMode
        {
            let t = self.cur.time;
            self.cur
                .model
                .evaluate(&mut self.cur.values, t)
                .or_else(|e| err(format!("the model cannot be evaluated at t = {t}: {e}")))?;
            self.check_finite(|| format!("the evaluation at t = {t}"))?;
            self.cur.me_dirty = false;
        }
        Ok(())
    }

    /// Refuse a state in which any Real is not finite, naming the first such variable and, through
    /// `when` (only called then, so the hot path formats nothing), what produced it.
    fn check_finite(&self, when: impl FnOnce() -> String) -> Result<(), Fail> {
        // Entries of non-Real variables stay 0.0 in `reals`, so one pass over it checks every Real.
        // x·0 is ±0 for a finite x and NaN for an infinite or NaN one, and a NaN survives every
        // sum: eight running sums of x·0, which the compiler keeps in vector registers (SSE2 has
        // no 64-bit integer compare, so a test of the exponent bits is slower),
        // are all zero exactly when every Real is finite. The position is only searched then.
        if all_finite(&self.cur.values.reals) {
            return Ok(());
        }
        match self.cur.values.reals.iter().position(|x| !x.is_finite()) {
            Some(i) => err(format!(
                "{} gives \"{}\" = {}: the parameters and inputs lead to a non-finite value",
                when(),
                self.defs[i].name,
                self.cur.values.reals[i]
            )),
            None => Ok(()),
        }
    }

    /// Check value references for a get/set of the base type `kind` ([`kind_of`]); whether any of
    /// them is deferred.
    #[inline]
    fn check_vrs(&self, vrs: &[sys::fmi2ValueReference], kind: u8) -> Result<bool, Fail> {
        let mut deferred = 0;
        for &vr in vrs {
            let Some(&Slot { kind: k, .. }) = self.slots.get(vr as usize) else {
                return err(format!(
                    "unknown value reference {vr} (this FMU has 0..{})",
                    self.defs.len()
                ));
            };
            deferred |= k;
            if k & KIND_BITS != kind {
                return err(format!(
                    "value reference {vr} (\"{}\") is not of type {}",
                    self.defs[vr as usize].name,
                    kind_name(kind)
                ));
            }
        }
        Ok(has_deferred_bit(deferred))
    }

    /// Whether the Reals `vals` may be set into `vrs` now: every check of fmi2SetReal (value
    /// reference, type, settable in this state, finite, within its range) in one pass, without
    /// saying which failed.
    #[inline]
    fn reals_settable(&self, vrs: &[sys::fmi2ValueReference], vals: &[f64]) -> bool {
        let Some(phase) = self.phase() else {
            return false;
        };
        let bit = phase_bit(phase);
        let mut ok = true;
        for (&vr, &x) in vrs.iter().zip(vals) {
            let Some(s) = self.slots.get(vr as usize) else {
                return false;
            };
            ok &= (s.kind & KIND_BITS == REAL)
                & (s.settable & bit != 0)
                & x.is_finite()
                & (x >= s.lo)
                & (x <= s.hi);
        }
        ok
    }

    #[inline]
    fn check_settable(&self, vrs: &[sys::fmi2ValueReference]) -> Result<(), Fail> {
        let Some(phase) = self.phase() else {
            return err(format!(
                "variables cannot be set in state {:?}",
                self.cur.state
            ));
        };
        let bit = phase_bit(phase);
        for &vr in vrs {
            if self.slots[vr as usize].settable & bit == 0 {
                let d = &self.defs[vr as usize];
                return err(format!(
                    "\"{}\" (causality {:?}, variability {:?}) cannot be set in state {:?}",
                    d.name, d.causality, d.variability, self.cur.state
                ));
            }
        }
        Ok(())
    }

    /// Refuse `x` outside the minimum and maximum of `vr` (a NaN is refused before this).
    #[inline]
    fn check_range(&self, vr: u32, x: f64) -> Result<(), Fail> {
        let Slot { lo, hi, .. } = self.slots[vr as usize];
        if x < lo {
            let d = &self.defs[vr as usize];
            return err(format!("\"{}\" = {x} is below its minimum {lo}", d.name));
        }
        if x > hi {
            let d = &self.defs[vr as usize];
            return err(format!("\"{}\" = {x} is above its maximum {hi}", d.name));
        }
        Ok(())
    }

    /// Before a getter reads a deferred output: complete the deferred outputs if they are not yet
    /// computed for the current time.
    #[inline]
    fn complete_deferred(&mut self) {
        if self.cur.outputs_pending {
            let t = self.cur.time;
            self.cur.model.complete_outputs(&mut self.cur.values, t);
            self.cur.outputs_pending = false;
        }
    }

    #[inline]
    fn after_set(&mut self) {
        self.cur.dirty = true;
        self.cur.me_dirty = true;
        if self.deferred_feedthrough && self.cur.interface == Interface::CoSimulation {
            self.cur.outputs_pending = true;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::description::tests::{UVar, Unitless};

    #[test]
    fn an_instance_keeps_the_resource_folder_it_was_given() {
        let log = || Logger::new(None, std::ptr::null_mut(), "resources", false);
        let dir = std::path::PathBuf::from("/some/fmu/resources");
        let inst = Instance::<Unitless>::fresh(
            log(),
            String::new(),
            Some(dir.clone()),
            Interface::CoSimulation,
        );
        assert_eq!(inst.resource_dir(), Some(dir.as_path()));
        assert_eq!(
            Instance::<Unitless>::fresh(log(), String::new(), None, Interface::CoSimulation)
                .resource_dir(),
            None
        );
    }

    /// fmi2SetReal's one-pass check accepts exactly what its checks one after another accept: in
    /// every state, for every value reference (and one past the table), for values inside, on and
    /// outside the bounds and non-finite; and a pair of values only when it accepts each.
    #[test]
    fn set_reals_one_pass_check_agrees_with_the_checks_one_by_one() {
        use crate::description::tests::{PVar, Probe};
        let log = Logger::new(None, std::ptr::null_mut(), "set", false);
        let mut inst = Instance::<Probe>::fresh(log, String::new(), None, Interface::CoSimulation);
        let n = inst.defs.len() as u32;
        let values = [
            f64::NEG_INFINITY,
            -0.5,
            0.0,
            4.0,
            10.0,
            10.5,
            1e300,
            f64::INFINITY,
            f64::NAN,
        ];
        let one_by_one = |inst: &Instance<Probe>, vr: u32, x: f64| {
            inst.check_vrs(&[vr], REAL).is_ok()
                && inst.check_settable(&[vr]).is_ok()
                && x.is_finite()
                && inst.check_range(vr, x).is_ok()
        };
        let (mut accepted, mut refused) = (0, 0);
        for state in [
            State::Instantiated,
            State::InitializationMode,
            State::StepComplete,
            State::StepFailed,
            State::Terminated,
            State::Error,
        ] {
            inst.cur.state = state;
            for vr in 0..=n {
                for &x in &values {
                    let want = one_by_one(&inst, vr, x);
                    assert_eq!(
                        inst.reals_settable(&[vr], &[x]),
                        want,
                        "{state:?}, value reference {vr}, {x}"
                    );
                    if want { accepted += 1 } else { refused += 1 }
                }
            }
            let (k, u) = (PVar::K.vr(), PVar::U.vr());
            for &x in &values {
                for &y in &values {
                    assert_eq!(
                        inst.reals_settable(&[k, u], &[x, y]),
                        one_by_one(&inst, k, x) && one_by_one(&inst, u, y),
                        "{state:?}, k = {x}, u = {y}"
                    );
                }
            }
        }
        assert!(
            accepted > 20 && refused > 20,
            "{accepted} accepted, {refused} refused"
        );
    }

    /// The deferred bit is found alone and among the other kind bits, and not in any base type.
    #[test]
    fn the_deferred_bit_is_told_apart_from_the_base_types() {
        for k in [REAL, INTEGER, BOOLEAN, STRING] {
            assert!(!has_deferred_bit(k), "{k}");
            assert!(has_deferred_bit(k | DEFERRED), "{k}");
        }
        assert!(has_deferred_bit(DEFERRED));
        assert!(!has_deferred_bit(REAL | INTEGER | BOOLEAN | STRING));
    }

    /// The finiteness check on a table of Reals only (no 0.0 slots of other types to lean on):
    /// every count of non-finite values, including an even one, is found and named.
    #[test]
    fn check_finite_finds_any_number_of_non_finite_reals() {
        let log = Logger::new(None, std::ptr::null_mut(), "finite", false);
        let mut inst =
            Instance::<Unitless>::fresh(log, String::new(), None, Interface::CoSimulation);
        let (x, y) = (UVar::X.vr() as usize, UVar::Y.vr() as usize);
        let check = |inst: &Instance<Unitless>| {
            inst.check_finite(|| "the test".into())
                .map_err(|Fail(_, m)| m)
        };
        inst.cur.values.reals[x] = 1.5;
        inst.cur.values.reals[y] = -2.0;
        assert_eq!(check(&inst), Ok(()));
        for (bad_x, bad_y, named) in [
            (1.5, f64::NAN, "\"y\" = NaN"),
            (f64::INFINITY, -2.0, "\"x\" = inf"),
            (f64::NAN, f64::NAN, "\"x\" = NaN"),
            (f64::NEG_INFINITY, f64::INFINITY, "\"x\" = -inf"),
        ] {
            inst.cur.values.reals[x] = bad_x;
            inst.cur.values.reals[y] = bad_y;
            let e = check(&inst).expect_err("not finite");
            assert!(e.starts_with(&format!("the test gives {named}")), "{e}");
        }
    }

    /// Every position of a non-finite value, in the eight-wide part and in the remainder, for
    /// lengths around the chunk size; and a table whose sum overflows is still finite.
    #[test]
    fn all_finite_finds_a_non_finite_value_wherever_it_is() {
        assert!(all_finite(&[]));
        assert!(all_finite(&[
            f64::MAX,
            f64::MAX,
            -f64::MIN_POSITIVE,
            0.0,
            -0.0
        ]));
        for n in [1, 7, 8, 9, 16, 17, 170] {
            let finite: Vec<f64> = (0..n).map(|i| (i as f64 - 3.5) * 1e300).collect();
            assert!(all_finite(&finite), "{n}");
            for at in 0..n {
                for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                    let mut v = finite.clone();
                    v[at] = bad;
                    assert!(!all_finite(&v), "{bad} at {at} of {n}");
                }
            }
        }
        // An infinity of each sign in the same running sum.
        let mut v = vec![1.0; 16];
        v[0] = f64::INFINITY;
        v[8] = f64::NEG_INFINITY;
        assert!(!all_finite(&v));
    }

    /// The three bounds of the tolerance, each where it is the one that holds; the expected values
    /// are worked out by hand from the rule (ulp(1e9) = 2^-23, ulp(5) = 2^-50).
    #[test]
    fn the_time_tolerance_is_relative_capped_by_the_step_and_floored_by_the_ulp() {
        // Relative: 1e-9 of max(1, |t|).
        assert_eq!(time_tolerance(0.0, 0.002), 1e-9);
        assert_eq!(time_tolerance(0.5, 1.0), 1e-9);
        assert_eq!(time_tolerance(-5.0, 1.0), 5e-9);
        assert_eq!(time_tolerance(2.0, 10.0), 2e-9);
        // Capped at a thousandth of the step: at t = 1e9 the relative bound alone would be 1 s.
        assert_eq!(time_tolerance(1e9, 0.002), 2e-6);
        assert_eq!(time_tolerance(-1e9, 0.002), 2e-6);
        // Floored at four ulps of t: with a 1 µs step at t = 1e9 the cap would be 1e-9 s, below
        // what a host adding up its steps in floating point can hit.
        assert_eq!(time_tolerance(1e9, 1e-6), 4.0 * 2f64.powi(-23));
        assert_eq!(time_tolerance(5.0, 1e-12), 4.0 * 2f64.powi(-50));
    }
}
