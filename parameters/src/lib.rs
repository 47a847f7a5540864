//! Parameters declared once: one row per parameter, beside the struct whose field it sets.
//!
//! A row says everything a parameter is: its variable name (the same in every FMU that has it), the
//! field it sets, its unit, default, bounds, description and where the number comes from (the
//! spec's tags, such as `RECON`). From a list of rows come the struct's defaults
//! ([`apply_defaults`]), its range checks ([`check`]) and, in the export layer, the FMU variables
//! and the mapping of their values onto the struct. Checks that relate several parameters stay
//! hand-written beside the struct.
//!
//! ```
//! use parameters::Param;
//!
//! #[derive(Clone, Default)]
//! struct Spring {
//!     stiffness: f64,
//!     damped: bool,
//! }
//!
//! type Row = Param<Spring>;
//!
//! const SPRING: &[Row] = &[
//!     Row::real("k", "N/m", 40.0, |s| &mut s.stiffness).min(0.0).doc("stiffness").recon(),
//!     Row::flag("damped", true, |s| &mut s.damped).doc("with damping"),
//! ];
//!
//! let mut s = Spring::default();
//! parameters::apply_defaults(SPRING, &mut s);
//! assert_eq!((s.stiffness, s.damped), (40.0, true));
//! s.stiffness = -1.0;
//! let e = parameters::check(SPRING, &s).unwrap_err();
//! assert_eq!(e.to_string(), "k = -1 must be at least 0");
//! ```

/// The value of a parameter: its type, default and the field of `S` it sets.
pub enum Kind<S: 'static> {
    /// A real number.
    Real {
        /// Default.
        default: f64,
        /// The field it sets.
        field: fn(&mut S) -> &mut f64,
        /// Unit in the FMI/Modelica unit syntax ("N.m", "m/s2", "kg.m2").
        unit: &'static str,
        /// Display unit (for example "deg" for "rad").
        display: Option<&'static str>,
        /// Lower bound (inclusive).
        min: Option<f64>,
        /// Upper bound (inclusive).
        max: Option<f64>,
    },
    /// A switch.
    Flag {
        /// Default.
        default: bool,
        /// The field it sets.
        field: fn(&mut S) -> &mut bool,
    },
}

impl<S> Clone for Kind<S> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<S> Copy for Kind<S> {}

/// One parameter of the struct `S`. Build with [`Param::real`] or [`Param::flag`] and the `const`
/// modifiers, so that a list of rows reads like a table.
pub struct Param<S: 'static> {
    /// Variable name.
    pub name: &'static str,
    /// Type, default and field.
    pub kind: Kind<S>,
    /// What the parameter is (without its source).
    pub doc: &'static str,
    /// Where its value comes from, the text of the spec's tag (`RECON`, `RECON 5 deg`, `FOUND`),
    /// written after the description in brackets; `None` for physical constants and choices.
    pub source: Option<&'static str>,
}

impl<S> Clone for Param<S> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<S> Copy for Param<S> {}

impl<S> std::fmt::Debug for Param<S> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Param({})", self.name)
    }
}

impl<S> Param<S> {
    /// A real parameter `name` in `unit` with its `default`, setting `field`.
    pub const fn real(
        name: &'static str,
        unit: &'static str,
        default: f64,
        field: fn(&mut S) -> &mut f64,
    ) -> Self {
        Param {
            name,
            kind: Kind::Real {
                default,
                field,
                unit,
                display: None,
                min: None,
                max: None,
            },
            doc: "",
            source: None,
        }
    }

    /// A switch `name` with its `default`, setting `field`.
    pub const fn flag(name: &'static str, default: bool, field: fn(&mut S) -> &mut bool) -> Self {
        Param {
            name,
            kind: Kind::Flag { default, field },
            doc: "",
            source: None,
        }
    }

    /// Lower bound of a real parameter.
    pub const fn min(mut self, bound: f64) -> Self {
        if let Kind::Real { min, .. } = &mut self.kind {
            *min = Some(bound);
        }
        self
    }

    /// Upper bound of a real parameter.
    pub const fn max(mut self, bound: f64) -> Self {
        if let Kind::Real { max, .. } = &mut self.kind {
            *max = Some(bound);
        }
        self
    }

    /// Display unit of a real parameter.
    pub const fn display(mut self, unit: &'static str) -> Self {
        if let Kind::Real { display, .. } = &mut self.kind {
            *display = Some(unit);
        }
        self
    }

    /// Description.
    pub const fn doc(mut self, doc: &'static str) -> Self {
        self.doc = doc;
        self
    }

    /// Source tag, as written in the brackets after the description.
    pub const fn source(mut self, tag: &'static str) -> Self {
        self.source = Some(tag);
        self
    }

    /// The spec's reconstruction (`RECON`): the paper's number was lost.
    pub const fn recon(self) -> Self {
        self.source("RECON")
    }

    /// The default of a real parameter (`NaN` for a switch).
    pub const fn real_default(&self) -> f64 {
        match self.kind {
            Kind::Real { default, .. } => default,
            Kind::Flag { .. } => f64::NAN,
        }
    }

    /// Its description with the source tag: `"doc [source]"`.
    pub fn description(&self) -> String {
        match self.source {
            Some(s) => format!("{} [{s}]", self.doc),
            None => self.doc.to_owned(),
        }
    }
}

/// The default of the real row `name` of `rows`, at compile time: for a default that is another
/// parameter's (the ocean's hull radius is the vehicle's radius). A name that is not in `rows`
/// stops the build.
pub const fn default_of<S>(rows: &[Param<S>], name: &str) -> f64 {
    let mut i = 0;
    while i < rows.len() {
        if str_eq(rows[i].name, name) {
            return rows[i].real_default();
        }
        i += 1;
    }
    panic!("no parameter row of that name")
}

/// The rows of `parts` one after another, as one list, at compile time (`N` must be their
/// number, or the build stops): for rows that several FMUs take together.
pub const fn concat<S, const N: usize>(parts: &[&[Param<S>]]) -> [Param<S>; N] {
    assert!(!parts.is_empty() && !parts[0].is_empty(), "no rows to join");
    let mut out = [parts[0][0]; N];
    let (mut i, mut p) = (0, 0);
    while p < parts.len() {
        let mut k = 0;
        while k < parts[p].len() {
            out[i] = parts[p][k];
            i += 1;
            k += 1;
        }
        p += 1;
    }
    assert!(i == N, "N is not the number of rows");
    out
}

/// Whether two strings are equal, in a `const` context.
pub const fn str_eq(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// Set every field of `rows` in `target` to its default.
pub fn apply_defaults<S>(rows: &[Param<S>], target: &mut S) {
    for row in rows {
        match row.kind {
            Kind::Real { default, field, .. } => *field(target) = default,
            Kind::Flag { default, field } => *field(target) = default,
        }
    }
}

/// The value of the real row `row` in `target` (`None` for a switch).
pub fn real_value<S>(row: &Param<S>, target: &mut S) -> Option<f64> {
    match row.kind {
        Kind::Real { field, .. } => Some(*field(target)),
        Kind::Flag { .. } => None,
    }
}

/// Check every real field of `rows` in `target` against its row: finite and within the row's
/// bounds. The error names the first that is not.
pub fn check<S: Clone>(rows: &[Param<S>], target: &S) -> Result<(), InvalidParameter> {
    // The rows reach their fields through `&mut S` (one accessor serves reading and writing).
    let mut probe = target.clone();
    for row in rows {
        if let Kind::Real {
            field, min, max, ..
        } = row.kind
        {
            let x = *field(&mut probe);
            let rule = match (min, max) {
                (Some(lo), Some(hi)) => format!("must lie in [{lo}, {hi}]"),
                (Some(lo), None) => format!("must be at least {lo}"),
                (None, Some(hi)) => format!("must be at most {hi}"),
                (None, None) => "must be a finite number".to_owned(),
            };
            let inside =
                x.is_finite() && min.is_none_or(|lo| x >= lo) && max.is_none_or(|hi| x <= hi);
            if !inside {
                return Err(InvalidParameter::new(row.name, x, rule));
            }
        }
    }
    Ok(())
}

/// A parameter outside its domain: which one, its value and the rule it breaks. Displayed as
/// "name = value rule", for example "mass = -1 must lie in [0.01, 10000]".
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{name} = {value} {rule}")]
pub struct InvalidParameter {
    /// The parameter (its variable name).
    pub name: String,
    /// The value given.
    pub value: f64,
    /// What the value must satisfy.
    pub rule: String,
}

impl InvalidParameter {
    /// `name` = `value` breaks `rule`.
    pub fn new(name: impl Into<String>, value: f64, rule: impl Into<String>) -> Self {
        InvalidParameter {
            name: name.into(),
            value,
            rule: rule.into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Clone, Default, PartialEq)]
    struct Probe {
        a: f64,
        b: [f64; 2],
        on: bool,
    }

    type Row = Param<Probe>;

    const ROWS: &[Row] = &[
        Row::real("a", "m", 1.5, |p| &mut p.a)
            .min(0.0)
            .max(2.0)
            .doc("the a")
            .recon(),
        Row::real("b_1", "s", -3.0, |p| &mut p.b[0])
            .max(0.0)
            .doc("first b"),
        Row::real("b_2", "s", 7.0, |p| &mut p.b[1])
            .min(1.0)
            .display("h")
            .doc("second b"),
        Row::flag("on", true, |p| &mut p.on)
            .doc("a switch")
            .source("FOUND"),
    ];

    #[test]
    fn defaults_land_in_their_own_fields() {
        let mut p = Probe::default();
        apply_defaults(ROWS, &mut p);
        assert_eq!(
            p,
            Probe {
                a: 1.5,
                b: [-3.0, 7.0],
                on: true
            }
        );
        assert_eq!(check(ROWS, &p), Ok(()));
    }

    #[test]
    fn check_names_the_first_value_outside_its_row_with_the_rule() {
        let good = {
            let mut p = Probe::default();
            apply_defaults(ROWS, &mut p);
            p
        };
        let refused = |f: fn(&mut Probe)| {
            let mut p = good.clone();
            f(&mut p);
            check(ROWS, &p).expect_err("refused").to_string()
        };
        assert_eq!(refused(|p| p.a = 2.5), "a = 2.5 must lie in [0, 2]");
        assert_eq!(refused(|p| p.a = -0.1), "a = -0.1 must lie in [0, 2]");
        assert_eq!(refused(|p| p.a = f64::NAN), "a = NaN must lie in [0, 2]");
        assert_eq!(refused(|p| p.b[0] = 0.5), "b_1 = 0.5 must be at most 0");
        assert_eq!(refused(|p| p.b[1] = 0.5), "b_2 = 0.5 must be at least 1");
        // Both bounds are inclusive.
        let mut p = good.clone();
        (p.a, p.b) = (2.0, [0.0, 1.0]);
        assert_eq!(check(ROWS, &p), Ok(()));
        let only_finite: &[Row] = &[Row::real("x", "1", 0.0, |p| &mut p.a)];
        let mut p = good;
        p.a = f64::INFINITY;
        assert_eq!(
            check(only_finite, &p).expect_err("infinite").to_string(),
            "x = inf must be a finite number"
        );
        p.a = -1e300;
        assert_eq!(check(only_finite, &p), Ok(()));
    }

    #[test]
    fn modifiers_and_descriptions() {
        assert_eq!(ROWS[0].description(), "the a [RECON]");
        assert_eq!(ROWS[1].description(), "first b");
        assert_eq!(ROWS[3].description(), "a switch [FOUND]");
        match ROWS[2].kind {
            Kind::Real {
                unit,
                display,
                min,
                max,
                ..
            } => assert_eq!((unit, display, min, max), ("s", Some("h"), Some(1.0), None)),
            Kind::Flag { .. } => panic!("a real row"),
        }
        // Bounds and display units mean nothing for a switch and are ignored.
        let f = Row::flag("f", false, |p| &mut p.on).min(1.0).display("deg");
        assert!(matches!(f.kind, Kind::Flag { default: false, .. }));
        assert!(f.real_default().is_nan());
        const JOINED: [Row; 5] = concat(&[ROWS, ROWS.split_at(1).0]);
        let names: Vec<&str> = JOINED.iter().map(|r| r.name).collect();
        assert_eq!(names, ["a", "b_1", "b_2", "on", "a"]);
        const B2: f64 = default_of(ROWS, "b_2");
        assert_eq!(B2, 7.0);
        assert!(str_eq("abc", "abc") && !str_eq("abc", "abd") && !str_eq("ab", "abc"));
        let mut p = Probe::default();
        assert_eq!(real_value(&ROWS[1], &mut p), Some(0.0));
        assert_eq!(real_value(&ROWS[3], &mut p), None);
    }
}
