//! The variable table: the single place where a variable is declared.
//!
//! An FMU crate lists its variables once with [`variable_table!`](crate::variable_table). From that list
//! come the value references (the position in the table), the start values, the get/set dispatch and
//! the whole `ModelVariables`/`ModelStructure` part of modelDescription.xml.

pub use crate::table::Variables;
use model_description::{Causality, Initial, Variability};
use parameters::{Kind, Param};
use serde::{Deserialize, Serialize};
use std::ffi::CString;
use std::marker::PhantomData;

/// The type of a variable together with its start value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    /// fmi2Real.
    Real(f64),
    /// fmi2Integer.
    Integer(i32),
    /// fmi2Boolean.
    Boolean(bool),
    /// fmi2String.
    String(&'static str),
}

/// One variable's declaration. Build with the `const fn` constructors and modifiers:
/// `VarDef::real("thrust", 0.0).input().unit("N").doc("total rotor thrust")`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VarDef {
    /// Unique name.
    pub name: &'static str,
    /// Type and start value. For calculated outputs the start is the value before initialization and
    /// is not written to the XML.
    pub start: Start,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// Initial, when it differs from the standard's default.
    pub initial: Option<Initial>,
    /// Unit (Real only), in the FMI/Modelica unit syntax ("N.m", "m/s2", "kg.m2").
    pub unit: Option<&'static str>,
    /// Display unit (Real only), e.g. "deg" for "rad".
    pub display_unit: Option<&'static str>,
    /// Minimum (Real and Integer).
    pub min: Option<f64>,
    /// Maximum (Real and Integer).
    pub max: Option<f64>,
    /// Free text shown by tools (without the source tag and the note).
    pub description: &'static str,
    /// Where the value comes from, written after the description in brackets (a parameter row's
    /// source, such as `RECON`).
    pub source: Option<&'static str>,
    /// Text appended to the description (the note of a `params(ROWS, "note")` entry).
    pub note: Option<&'static str>,
    /// Output that depends directly (algebraically) on the inputs.
    pub feedthrough: bool,
    /// Output whose value at initialization depends on parameters only, not on the inputs (the
    /// state outputs of a plant): declared so in `ModelStructure/InitialUnknowns`, which lets a
    /// master see that a loop through such an output is no algebraic loop at initialization.
    pub initial_from_parameters: bool,
    /// Nominal value (Real only): the scale of a continuous state for a solver's error control.
    pub nominal: Option<f64>,
}

impl VarDef {
    const fn base(name: &'static str, start: Start, variability: Variability) -> Self {
        VarDef {
            name,
            start,
            causality: Causality::Local,
            variability,
            initial: None,
            unit: None,
            display_unit: None,
            min: None,
            max: None,
            description: "",
            source: None,
            note: None,
            feedthrough: false,
            initial_from_parameters: false,
            nominal: None,
        }
    }
    /// A filler for a table under construction (never left in a table).
    pub const PLACEHOLDER: VarDef = VarDef::base("", Start::Boolean(false), Variability::Fixed);

    /// The parameter of a row declared beside its struct (see the `parameters` crate), with
    /// `note` appended to its description.
    pub const fn param<S>(row: &Param<S>, note: Option<&'static str>) -> VarDef {
        let mut d = match row.kind {
            Kind::Real {
                default,
                unit,
                display,
                min,
                max,
                ..
            } => {
                let mut d = VarDef::real(row.name, default).parameter().unit(unit);
                d.display_unit = display;
                d.min = min;
                d.max = max;
                d
            }
            Kind::Flag { default, .. } => VarDef::boolean(row.name, default).parameter(),
        };
        d.description = row.doc;
        d.source = row.source;
        d.note = note;
        d
    }

    /// The description as tools show it: the text, the source tag in brackets and the note.
    pub fn full_description(&self) -> String {
        let mut s = self.description.to_owned();
        for (open, part, close) in [(" [", self.source, "]"), (" ", self.note, "")] {
            if let Some(p) = part {
                s.push_str(open);
                s.push_str(p);
                s.push_str(close);
            }
        }
        s
    }
    /// A Real variable (local, continuous until a modifier says otherwise).
    pub const fn real(name: &'static str, start: f64) -> Self {
        Self::base(name, Start::Real(start), Variability::Continuous)
    }
    /// An Integer variable.
    pub const fn integer(name: &'static str, start: i32) -> Self {
        Self::base(name, Start::Integer(start), Variability::Discrete)
    }
    /// A Boolean variable.
    pub const fn boolean(name: &'static str, start: bool) -> Self {
        Self::base(name, Start::Boolean(start), Variability::Discrete)
    }
    /// A String variable.
    pub const fn string(name: &'static str, start: &'static str) -> Self {
        Self::base(name, Start::String(start), Variability::Discrete)
    }
    const fn is_real(&self) -> bool {
        matches!(self.start, Start::Real(_))
    }
    /// Input (continuous for Real, discrete otherwise).
    pub const fn input(mut self) -> Self {
        self.causality = Causality::Input;
        self.variability = if self.is_real() {
            Variability::Continuous
        } else {
            Variability::Discrete
        };
        self
    }
    /// Output computed by the model (initial = calculated).
    pub const fn output(mut self) -> Self {
        self.causality = Causality::Output;
        self.variability = if self.is_real() {
            Variability::Continuous
        } else {
            Variability::Discrete
        };
        self
    }
    /// Fixed parameter (settable before initialization ends), initial = exact.
    pub const fn parameter(mut self) -> Self {
        self.causality = Causality::Parameter;
        self.variability = Variability::Fixed;
        self
    }
    /// Tunable parameter (also settable between steps).
    pub const fn tunable(mut self) -> Self {
        self.causality = Causality::Parameter;
        self.variability = Variability::Tunable;
        self
    }
    /// Unit of a Real.
    pub const fn unit(mut self, unit: &'static str) -> Self {
        self.unit = Some(unit);
        self
    }
    /// Display unit of a Real (must be one the layer defines for the unit, e.g. "deg" for "rad").
    pub const fn display(mut self, display_unit: &'static str) -> Self {
        self.display_unit = Some(display_unit);
        self
    }
    /// Lower bound.
    pub const fn min(mut self, min: f64) -> Self {
        self.min = Some(min);
        self
    }
    /// Upper bound.
    pub const fn max(mut self, max: f64) -> Self {
        self.max = Some(max);
        self
    }
    /// Description.
    pub const fn doc(mut self, description: &'static str) -> Self {
        self.description = description;
        self
    }
    /// Nominal value of a Real (the scale a solver uses for a continuous state).
    pub const fn nominal(mut self, nominal: f64) -> Self {
        self.nominal = Some(nominal);
        self
    }
    /// Mark an output as depending directly on the inputs.
    pub const fn feedthrough(mut self) -> Self {
        self.feedthrough = true;
        self
    }
    /// Mark an output whose initial value depends on parameters only (see
    /// [`VarDef::initial_from_parameters`]); without it, an output's initial value is declared to
    /// depend on the inputs and parameters.
    pub const fn initial_from_parameters(mut self) -> Self {
        self.initial_from_parameters = true;
        self
    }

    /// Whether the variable may be set in the given phase (FMI 2.0 section 4.2.4, the footnotes of the
    /// call table): before initialization variables with initial exact/approx and inputs; during
    /// initialization those with initial exact and inputs; between steps inputs and tunable parameters.
    pub fn settable_in(&self, phase: SetPhase) -> bool {
        use Causality as C;
        if self.variability == Variability::Constant {
            return false;
        }
        let init = self.effective_initial();
        match phase {
            SetPhase::Instantiated => {
                self.causality == C::Input || matches!(init, Some(Initial::Exact | Initial::Approx))
            }
            SetPhase::Initialization => self.causality == C::Input || init == Some(Initial::Exact),
            SetPhase::Stepping => {
                self.causality == C::Input
                    || (self.causality == C::Parameter && self.variability == Variability::Tunable)
            }
            SetPhase::ContinuousTime => {
                self.causality == C::Input && self.variability == Variability::Continuous
            }
        }
    }

    /// `initial` as declared or as the standard defaults it.
    pub fn effective_initial(&self) -> Option<Initial> {
        if self.initial.is_some() {
            return self.initial;
        }
        match self.causality {
            Causality::Input | Causality::Independent => None,
            Causality::Parameter => Some(Initial::Exact),
            _ if self.variability == Variability::Constant => Some(Initial::Exact),
            _ => Some(Initial::Calculated),
        }
    }
}

/// The phases in which variables may be set, for [`VarDef::settable_in`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SetPhase {
    /// After fmi2Instantiate, before fmi2EnterInitializationMode.
    Instantiated,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    Initialization,
    /// Between steps (Co-Simulation), or in event mode (Model Exchange).
    Stepping,
    /// Model Exchange's continuous-time mode: continuous inputs only (FMI 2.0 section 3.2.3).
    ContinuousTime,
}

/// The current values of all variables of an instance, indexed by value reference.
///
/// Every array is as long as the table, so an index is always in range; only the entries of the
/// variable's own type are used.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Values<V: Variables> {
    pub(crate) reals: Vec<f64>,
    pub(crate) integers: Vec<i32>,
    pub(crate) booleans: Vec<bool>,
    pub(crate) strings: Vec<CString>,
    /// Whether [`Values::set_real`] wrote a non-finite number since the export layer last looked
    /// ([`Values::take_non_finite_written`]), or the layer has not looked at this table yet (a new
    /// or deserialized one). The model writes its Reals only through `set_real` (the rule of
    /// [`crate::Model::do_step`]), and the layer's own writes are checked where they are made, so
    /// after a step the layer scans the whole table only when this is set. Not part of the values:
    /// equal in every comparison; an FMU state keeps it.
    #[serde(skip, default = "WriteMark::unchecked")]
    non_finite_written: WriteMark,
    #[serde(skip)]
    _vars: PhantomData<V>,
}

/// The mark of [`Values`] that a non-finite Real was written; it takes no part in comparisons of
/// the values.
#[derive(Debug, Clone, Copy)]
pub(crate) struct WriteMark(bool);

impl WriteMark {
    /// The mark of a table the layer has not looked at.
    fn unchecked() -> Self {
        WriteMark(true)
    }
}

impl PartialEq for WriteMark {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl<V: Variables> Values<V> {
    /// All variables at their start values.
    pub fn from_start() -> Self {
        let n = V::ALL.len();
        let mut v = Values {
            reals: vec![0.0; n],
            integers: vec![0; n],
            booleans: vec![false; n],
            strings: vec![CString::default(); n],
            non_finite_written: WriteMark::unchecked(),
            _vars: PhantomData,
        };
        for (i, var) in V::ALL.iter().enumerate() {
            match var.def().start {
                Start::Real(x) => v.reals[i] = x,
                Start::Integer(x) => v.integers[i] = x,
                Start::Boolean(x) => v.booleans[i] = x,
                Start::String(s) => v.strings[i] = to_cstring(s),
            }
        }
        v
    }
    /// Number of variables.
    pub fn len(&self) -> usize {
        self.reals.len()
    }
    /// Whether the table is empty.
    pub fn is_empty(&self) -> bool {
        self.reals.is_empty()
    }
    /// A Real value.
    #[inline]
    pub fn real(&self, v: V) -> f64 {
        debug_assert!(matches!(v.def().start, Start::Real(_)), "{v:?} is not Real");
        self.reals[v.vr() as usize]
    }
    /// Set the fields of `target` that `rows` declare from this table's values of those rows (the
    /// rows a `params(ROWS)` entry of the table put there). An error names a row the table does
    /// not hold where the entry put it.
    pub fn apply<S>(&self, rows: &[Param<S>], target: &mut S) -> Result<(), String> {
        let first = rows.first().map(|r| r.name);
        let at = V::ALL
            .iter()
            .position(|v| Some(v.def().name) == first)
            .unwrap_or(V::ALL.len());
        for (k, row) in rows.iter().enumerate() {
            let i = at + k;
            let held = V::ALL.get(i).map(|v| v.def());
            if held.map(|d| d.name) != Some(row.name) {
                return Err(format!(
                    "the variable table does not hold the parameter rows of {} from {} on",
                    first.unwrap_or(""),
                    row.name
                ));
            }
            match row.kind {
                Kind::Real { field, .. } => *field(target) = self.reals[i],
                Kind::Flag { field, .. } => *field(target) = self.booleans[i],
            }
        }
        Ok(())
    }
    /// Set a Real value.
    #[inline]
    pub fn set_real(&mut self, v: V, x: f64) {
        debug_assert!(matches!(v.def().start, Start::Real(_)), "{v:?} is not Real");
        self.reals[v.vr() as usize] = x;
        self.non_finite_written.0 |= !x.is_finite();
    }
    /// Whether [`Values::set_real`] wrote a non-finite number since the last call; clears the mark.
    pub(crate) fn take_non_finite_written(&mut self) -> bool {
        std::mem::take(&mut self.non_finite_written.0)
    }
    /// An Integer value.
    #[inline]
    pub fn integer(&self, v: V) -> i32 {
        debug_assert!(
            matches!(v.def().start, Start::Integer(_)),
            "{v:?} is not Integer"
        );
        self.integers[v.vr() as usize]
    }
    /// Set an Integer value.
    #[inline]
    pub fn set_integer(&mut self, v: V, x: i32) {
        self.integers[v.vr() as usize] = x;
    }
    /// A Boolean value.
    #[inline]
    pub fn boolean(&self, v: V) -> bool {
        debug_assert!(
            matches!(v.def().start, Start::Boolean(_)),
            "{v:?} is not Boolean"
        );
        self.booleans[v.vr() as usize]
    }
    /// Set a Boolean value.
    #[inline]
    pub fn set_boolean(&mut self, v: V, x: bool) {
        self.booleans[v.vr() as usize] = x;
    }
    /// A String value (lossy if the host set invalid UTF-8).
    pub fn string(&self, v: V) -> String {
        self.strings[v.vr() as usize].to_string_lossy().into_owned()
    }
    /// Set a String value.
    pub fn set_string(&mut self, v: V, s: &str) {
        self.strings[v.vr() as usize] = to_cstring(s);
    }
}

/// A C string of `s`, with any interior NUL replaced so nothing is lost silently.
pub(crate) fn to_cstring(s: &str) -> CString {
    CString::new(s.replace('\0', "\u{fffd}")).unwrap_or_default()
}

/// Check a table for the mistakes the type system cannot catch: duplicate names, start outside
/// [min, max], a unit on a non-Real, feedthrough on a non-output.
pub fn check_table<V: Variables>() -> Vec<String> {
    let mut problems = Vec::new();
    let mut names = std::collections::HashSet::new();
    for (i, v) in V::ALL.iter().enumerate() {
        let d = v.def();
        if v.vr() as usize != i {
            problems.push(format!(
                "{v:?}: value reference {} is not its position {i}",
                v.vr()
            ));
        }
        if !names.insert(d.name) {
            problems.push(format!("\"{}\" is declared twice", d.name));
        }
        if d.description.is_empty() {
            problems.push(format!("\"{}\" has no description", d.name));
        }
        let x = match d.start {
            Start::Real(x) => Some(x),
            Start::Integer(x) => Some(f64::from(x)),
            _ => None,
        };
        if let Some(x) = x
            && (d.min.is_some_and(|m| x < m) || d.max.is_some_and(|m| x > m))
        {
            problems.push(format!(
                "\"{}\": start {x} is outside [{:?}, {:?}]",
                d.name, d.min, d.max
            ));
        }
        if !matches!(d.start, Start::Real(_)) && (d.unit.is_some() || d.display_unit.is_some()) {
            problems.push(format!("\"{}\": only Real variables have units", d.name));
        }
        if d.feedthrough && d.causality != Causality::Output {
            problems.push(format!(
                "\"{}\": feedthrough is only meaningful for outputs",
                d.name
            ));
        }
    }
    problems
}

#[cfg(test)]
mod tests {
    use super::*;

    crate::variable_table! {
        /// One mistake of every kind `check_table` knows, and a clean variable between them.
        struct Bad {
            AboveMax = VarDef::real("above", 1.5).parameter().min(0.0).max(1.0).doc("start above max"),
            BelowMin = VarDef::real("below", -0.5).parameter().min(0.0).max(1.0).doc("start below min"),
            Twice = VarDef::real("above", 0.0).input().doc("a name declared twice"),
            IntOut = VarDef::integer("n", 7).parameter().min(0.0).max(5.0).doc("Integer start above max"),
            IntUnit = VarDef::integer("k", 0).parameter().unit("m").doc("unit on an Integer"),
            BoolDisplay = VarDef::boolean("b", false).output().display("deg").doc("display unit on a Boolean"),
            Undocumented = VarDef::real("u", 0.0).input(),
            InputFeed = VarDef::real("i", 0.0).input().feedthrough().doc("feedthrough on an input"),
            Clean = VarDef::real("y", 0.0).output().feedthrough().unit("m").doc("a feedthrough output"),
        }
    }

    crate::variable_table! {
        /// Starts on the bounds, and every type once: nothing to complain about.
        struct Good {
            AtMin = VarDef::real("at_min", 0.0).parameter().min(0.0).max(1.0).doc("start on min"),
            AtMax = VarDef::real("at_max", 1.0).parameter().min(0.0).max(1.0).doc("start on max"),
            IntAtMax = VarDef::integer("n", 5).parameter().min(0.0).max(5.0).doc("Integer on max"),
            Flag = VarDef::boolean("flag", true).parameter().doc("a Boolean"),
            Label = VarDef::string("label", "a\0b").parameter().doc("a String with a NUL"),
            Speed = VarDef::real("speed", 2.5).input().unit("m/s").doc("a Real input"),
        }
    }

    #[test]
    fn check_table_finds_each_mistake_and_nothing_else() {
        let mut got = check_table::<Bad>();
        got.sort();
        let mut want = vec![
            "\"above\": start 1.5 is outside [Some(0.0), Some(1.0)]".to_string(),
            "\"below\": start -0.5 is outside [Some(0.0), Some(1.0)]".to_string(),
            "\"above\" is declared twice".to_string(),
            "\"n\": start 7 is outside [Some(0.0), Some(5.0)]".to_string(),
            "\"k\": only Real variables have units".to_string(),
            "\"b\": only Real variables have units".to_string(),
            "\"u\" has no description".to_string(),
            "\"i\": feedthrough is only meaningful for outputs".to_string(),
        ];
        want.sort();
        assert_eq!(got, want);
        assert_eq!(check_table::<Good>(), Vec::<String>::new());
    }

    /// The standard's rules (FMI 2.0 section 4.2.4 and the table of `initial` defaults in 2.2.7),
    /// written out per kind of variable: (variable, effective initial, settable after
    /// instantiation, during initialization, between steps).
    #[test]
    fn settable_phases_and_default_initial_follow_the_standard() {
        let constant = VarDef {
            variability: Variability::Constant,
            ..VarDef::real("c", 1.0).output()
        };
        let approx_local = VarDef {
            initial: Some(Initial::Approx),
            ..VarDef::real("guess", 1.0)
        };
        let exact_output = VarDef {
            initial: Some(Initial::Exact),
            ..VarDef::real("o", 1.0).output()
        };
        let independent = VarDef {
            causality: Causality::Independent,
            ..VarDef::real("time", 0.0)
        };
        let cases = [
            (VarDef::real("u", 0.0).input(), None, true, true, true),
            (VarDef::integer("m", 0).input(), None, true, true, true),
            (
                VarDef::real("p", 0.0).parameter(),
                Some(Initial::Exact),
                true,
                true,
                false,
            ),
            (
                VarDef::real("t", 0.0).tunable(),
                Some(Initial::Exact),
                true,
                true,
                true,
            ),
            (
                VarDef::real("y", 0.0).output(),
                Some(Initial::Calculated),
                false,
                false,
                false,
            ),
            (
                VarDef::real("l", 0.0),
                Some(Initial::Calculated),
                false,
                false,
                false,
            ),
            (constant, Some(Initial::Exact), false, false, false),
            (approx_local, Some(Initial::Approx), true, false, false),
            (exact_output, Some(Initial::Exact), true, true, false),
            (independent, None, false, false, false),
        ];
        for (d, initial, inst, init, step) in cases {
            assert_eq!(d.effective_initial(), initial, "{}", d.name);
            assert_eq!(
                d.settable_in(SetPhase::Instantiated),
                inst,
                "{} after instantiation",
                d.name
            );
            assert_eq!(
                d.settable_in(SetPhase::Initialization),
                init,
                "{} in initialization",
                d.name
            );
            assert_eq!(
                d.settable_in(SetPhase::Stepping),
                step,
                "{} between steps",
                d.name
            );
        }
    }

    #[test]
    fn values_start_from_the_table_and_keep_each_type_apart() {
        let mut v = Values::<Good>::from_start();
        assert_eq!((v.len(), v.is_empty()), (6, false));
        assert_eq!(v.real(Good::AtMax), 1.0);
        assert_eq!(v.real(Good::Speed), 2.5);
        assert_eq!(v.integer(Good::IntAtMax), 5);
        assert!(v.boolean(Good::Flag));
        // The interior NUL is replaced, not a truncation point.
        assert_eq!(v.string(Good::Label), "a\u{fffd}b");
        v.set_real(Good::Speed, -3.0);
        v.set_integer(Good::IntAtMax, -4);
        v.set_boolean(Good::Flag, false);
        v.set_string(Good::Label, "x");
        assert_eq!(v.real(Good::Speed), -3.0);
        assert_eq!(v.real(Good::AtMax), 1.0, "setting one Real left the others");
        assert_eq!(v.integer(Good::IntAtMax), -4);
        assert!(!v.boolean(Good::Flag));
        assert_eq!(v.string(Good::Label), "x");
    }

    /// The mark of a non-finite write: set in a new table and by a non-finite Real only (finite
    /// ones, however many, leave it clear, so that a step scans nothing), kept until it is taken,
    /// and not a part of the values in comparisons.
    #[test]
    fn only_a_non_finite_real_marks_the_values_until_the_mark_is_taken() {
        let mut v = Values::<Good>::from_start();
        assert!(
            v.take_non_finite_written(),
            "a new table is not checked yet"
        );
        for x in [0.0, -3.0, f64::MAX, f64::MIN_POSITIVE] {
            v.set_real(Good::Speed, x);
        }
        assert!(!v.take_non_finite_written(), "finite values");
        let clean = v.clone();
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            v.set_real(Good::Speed, bad);
            v.set_real(Good::Speed, 1.0);
            let mut want = clean.clone();
            want.set_real(Good::Speed, 1.0);
            assert_eq!(v, want, "the mark is not a part of the values");
            assert!(v.take_non_finite_written(), "{bad}, then a finite value");
            assert!(!v.take_non_finite_written(), "taken");
        }
    }

    #[derive(Debug, Clone, Default, PartialEq)]
    struct Spring {
        k: f64,
        c: [f64; 2],
        damped: bool,
    }

    type Row = Param<Spring>;

    const SPRING: &[Row] = &[
        Row::real("k", "N/m", 40.0, |s| &mut s.k)
            .min(0.0)
            .doc("stiffness")
            .recon(),
        Row::real("c_1", "N.s/m", 0.5, |s| &mut s.c[0])
            .max(9.0)
            .display("deg")
            .doc("damping 1"),
        Row::real("c_2", "N.s/m", 0.7, |s| &mut s.c[1])
            .doc("damping 2")
            .source("RECON 0.7"),
        Row::flag("damped", true, |s| &mut s.damped).doc("with damping"),
    ];

    const OTHER: &[Row] = &[Row::real("absent", "1", 1.0, |s| &mut s.k).doc("not in a table")];

    crate::variable_table! {
        /// Own variables around a group of parameter rows.
        struct Mixed {
            U = VarDef::real("u", 0.0).input().doc("input"),
            params(SPRING, "(of the spring)"),
            Y = VarDef::real("y", 0.0).output().doc("output"),
            params(SPRING),
        }
    }

    /// The rows of a `params` entry become parameters at their place in the table, the own
    /// variables after them are numbered on, and the values of the rows land in their fields.
    #[test]
    fn parameter_rows_take_their_place_in_the_table_and_map_onto_their_fields() {
        assert_eq!((Mixed::U.vr(), Mixed::Y.vr()), (0, 5));
        assert_eq!(Mixed::ALL.len(), 10);
        let defs: Vec<VarDef> = Mixed::ALL.iter().map(|v| v.def()).collect();
        let k = defs[1];
        assert_eq!(
            (k.name, k.start, k.causality),
            ("k", Start::Real(40.0), Causality::Parameter)
        );
        assert_eq!((k.unit, k.min, k.max), (Some("N/m"), Some(0.0), None));
        assert_eq!(k.full_description(), "stiffness [RECON] (of the spring)");
        assert_eq!(
            (defs[2].max, defs[2].display_unit),
            (Some(9.0), Some("deg"))
        );
        assert_eq!(
            defs[3].full_description(),
            "damping 2 [RECON 0.7] (of the spring)"
        );
        assert_eq!(
            (defs[4].name, defs[4].start),
            ("damped", Start::Boolean(true))
        );
        assert_eq!(
            defs[7].full_description(),
            "damping 1",
            "no source, no note"
        );
        assert_eq!(format!("{:?}", Mixed::Y), "y");
        // The first group (the search finds the first row of the name), set from the values.
        let mut v = Values::<Mixed>::from_start();
        v.reals[1] = 3.0;
        v.reals[3] = -2.0;
        v.booleans[4] = false;
        let mut s = Spring::default();
        v.apply(SPRING, &mut s).expect("rows in the table");
        assert_eq!(
            s,
            Spring {
                k: 3.0,
                c: [0.5, -2.0],
                damped: false
            }
        );
        let e = v.apply(OTHER, &mut s).expect_err("not in the table");
        assert!(e.contains("absent"), "{e}");
        // Rows that are not where a table put them.
        let e = Values::<Good>::from_start()
            .apply(SPRING, &mut s)
            .expect_err("missing");
        assert!(e.contains("from k on"), "{e}");
    }
}
