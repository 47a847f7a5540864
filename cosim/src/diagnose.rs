//! `cosim check`'s report: every problem of a system against its FMUs at once (parameter values,
//! record entries, connections, their types and units, unconnected inputs), each with where it
//! comes from (the file and line of a TOML system file, or "record list", "connection N") and a
//! "did you mean" for a near miss. [`crate::plan()`] stops at the first error; this walks them all.

use crate::fmu::Fmu;
use crate::plan::{assignment, check_connection, unit_warning, var_at};
use crate::system::{Port, System};
use model_description::{Causality, Initial, ScalarVariable};
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// How bad a problem is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Severity {
    /// The system cannot run.
    Error,
    /// It runs, but probably not as meant (an end without a unit against one with a unit); an error with `check --strict`.
    Warning,
}

/// One problem and where it comes from.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Error or warning.
    pub severity: Severity,
    /// Where: `file:line (what)`, or what alone when there is no line.
    pub place: String,
    /// What is wrong.
    pub message: String,
}

impl std::fmt::Display for Problem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let s = match self.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        write!(f, "{s}: {}: {}", self.place, self.message)
    }
}

/// The Levenshtein distance of two names, by characters.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// The candidate nearest `name`: within an edit distance of 2, or one of the two a prefix of the
/// other; the smallest distance wins, the first in order on a tie.
pub fn suggest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    candidates
        .into_iter()
        .filter(|c| *c != name)
        .map(|c| (edit_distance(name, c), c))
        .filter(|(d, c)| *d <= 2 || c.starts_with(name) || name.starts_with(*c))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

/// A TOML system file's text, to find the line of each entry.
pub struct Source {
    file: String,
    lines: Vec<String>,
    /// For each connection of the system (as flattened), the index of its `[[connection]]` table.
    tables: Vec<usize>,
}

impl Source {
    /// Read a `.toml` system file (`None` for an SSP or a file that cannot be read).
    pub fn read(path: &Path) -> Option<Source> {
        if !path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("toml"))
        {
            return None;
        }
        let text = std::fs::read_to_string(path).ok()?;
        let doc: toml::Table = toml::from_str(&text).ok()?;
        let mut tables = Vec::new();
        if let Some(toml::Value::Array(cs)) = doc.get("connection") {
            for (t, c) in cs.iter().enumerate() {
                let n = match c.get("variables") {
                    Some(toml::Value::Array(v)) => v.len(),
                    _ => 1,
                };
                tables.extend(std::iter::repeat_n(t, n));
            }
        }
        Some(Source {
            file: path.display().to_string(),
            lines: text.lines().map(str::to_owned).collect(),
            tables,
        })
    }

    /// The lines of the headers `[[kind]]`.
    fn headers(&self, kind: &str) -> Vec<usize> {
        let h = format!("[[{kind}]]");
        (0..self.lines.len())
            .filter(|&i| self.lines[i].trim_start().starts_with(&h))
            .collect()
    }

    /// The lines from `start` to the next `[[` header.
    fn section(&self, start: usize) -> std::ops::Range<usize> {
        let end = (start + 1..self.lines.len())
            .find(|&i| self.lines[i].trim_start().starts_with("[["))
            .unwrap_or(self.lines.len());
        start..end
    }

    /// The first line in `range` holding `needle` not preceded by a name character.
    fn find(&self, range: std::ops::Range<usize>, needle: &str) -> Option<usize> {
        range.into_iter().find(|&i| {
            let l = &self.lines[i];
            l.match_indices(needle).any(|(k, _)| {
                !l[..k]
                    .chars()
                    .next_back()
                    .is_some_and(|c| c.is_alphanumeric() || c == '_')
            })
        })
    }

    fn at(&self, line: usize, what: &str) -> String {
        format!("{}:{} ({what})", self.file, line + 1)
    }

    /// The line of an instance's parameter value.
    fn parameter(&self, instance: &str, name: &str) -> Option<usize> {
        let head = self.headers("instance").into_iter().find(|&h| {
            self.section(h).any(|i| {
                self.lines[i]
                    .replace(' ', "")
                    .starts_with(&format!("name=\"{instance}\""))
            })
        })?;
        let r = self.section(head);
        [
            format!("{name} ="),
            format!("{name}="),
            format!("\"{name}\""),
        ]
        .iter()
        .find_map(|n| self.find(r.clone(), n))
    }

    /// The line of connection `k` (of the flattened list), at the variable `port` if it shows.
    fn connection(&self, k: usize, port: Option<&Port>) -> Option<usize> {
        let head = *self.headers("connection").get(*self.tables.get(k)?)?;
        let r = self.section(head);
        port.and_then(|p| {
            self.find(r.clone(), &format!("\"{p}\""))
                .or_else(|| self.find(r.clone(), &format!("\"{}\"", p.variable)))
        })
        .or(Some(head))
    }
}

/// Where an entry comes from: the file's line when `line` finds it, else `what` alone.
fn place(src: Option<&Source>, line: impl FnOnce(&Source) -> Option<usize>, what: &str) -> String {
    match src.and_then(|s| line(s).map(|l| s.at(l, what))) {
        Some(p) => p,
        None => what.to_owned(),
    }
}

/// The message for a variable an FMU lacks, with a suggestion among `candidates` (the variables
/// that would fit there), or among all when none of those is near.
fn missing(fmu: &Fmu, port: &Port, fits: impl Fn(&ScalarVariable) -> bool) -> String {
    let vars = &fmu.md.model_variables.variables;
    let near = suggest(
        &port.variable,
        vars.iter().filter(|v| fits(v)).map(|v| v.name.as_str()),
    )
    .or_else(|| suggest(&port.variable, vars.iter().map(|v| v.name.as_str())));
    let mut m = format!(
        "{} ({}) has no variable \"{}\"",
        port.instance,
        fmu.path.display(),
        port.variable
    );
    if let Some(n) = near {
        m.push_str(&format!("; did you mean \"{n}\"?"));
    }
    m
}

/// Open every FMU of a system, each once; the instances whose FMU cannot be opened are problems.
pub fn open_all(sys: &System) -> (HashMap<PathBuf, Arc<Fmu>>, Vec<Problem>) {
    let mut out = HashMap::new();
    let mut problems = Vec::new();
    let mut tried = HashSet::new();
    for i in &sys.instances {
        if !tried.insert(i.fmu.clone()) {
            continue;
        }
        let r = if i.fmu.is_file() {
            Fmu::open(&i.fmu).map_err(|e| e.to_string())
        } else {
            Err(format!("the FMU {} does not exist", i.fmu.display()))
        };
        match r {
            Ok(f) => {
                out.insert(i.fmu.clone(), f);
            }
            Err(message) => problems.push(Problem {
                severity: Severity::Error,
                place: format!("instance \"{}\"", i.name),
                message,
            }),
        }
    }
    (out, problems)
}

/// Every problem of `sys` against the FMUs opened (instances whose FMU is not among them are
/// skipped: [`open_all`] reported them).
pub fn diagnose(
    sys: &System,
    fmus: &HashMap<PathBuf, Arc<Fmu>>,
    src: Option<&Source>,
) -> Vec<Problem> {
    let mut out = Vec::new();
    let fmu_of: Vec<Option<&Arc<Fmu>>> = sys.instances.iter().map(|i| fmus.get(&i.fmu)).collect();
    let error = |place: String, message: String| Problem {
        severity: Severity::Error,
        place,
        message,
    };
    // Parameter and start values.
    for (inst, fmu) in sys.instances.iter().zip(&fmu_of) {
        let Some(fmu) = fmu else { continue };
        for (name, val) in &inst.parameters {
            let port = Port {
                instance: inst.name.clone(),
                variable: name.clone(),
            };
            let what = format!("parameter {port}");
            let at = place(src, |s| s.parameter(&inst.name, name), &what);
            if var_at(fmu, &port).is_err() {
                let settable = |v: &ScalarVariable| {
                    matches!(v.causality, Causality::Parameter | Causality::Input)
                        || matches!(
                            v.effective_initial(),
                            Some(Initial::Exact | Initial::Approx)
                        )
                };
                out.push(error(at, missing(fmu, &port, settable)));
            } else if let Err(e) = assignment(fmu, &inst.name, name, val) {
                out.push(error(at, e.to_string()));
            }
        }
    }
    // Record entries.
    let idx = sys.instance_index();
    for p in &sys.record {
        let Some(fmu) = fmu_of[idx[p.instance.as_str()]] else {
            continue;
        };
        let what = format!("record list, {p}");
        let at = || {
            place(
                src,
                |s| s.find(0..s.lines.len(), &format!("\"{p}\"")),
                &what,
            )
        };
        match var_at(fmu, p) {
            Err(_) => out.push(error(at(), missing(fmu, p, |_| true))),
            Ok((_, v)) if v.base_type() == model_description::BaseType::String => out.push(error(
                at(),
                "a String variable cannot be recorded (the CSV holds numbers)".into(),
            )),
            Ok(_) => {}
        }
    }
    // Connections: both ends, causality, type, unit, one source per input.
    let mut connected: HashMap<(usize, usize), String> = HashMap::new();
    for (k, c) in sys.connections.iter().enumerate() {
        let what = format!("connection {}, {} -> {}", k + 1, c.from, c.to);
        let (a, b) = (idx[c.from.instance.as_str()], idx[c.to.instance.as_str()]);
        let (Some(fa), Some(fb)) = (fmu_of[a], fmu_of[b]) else {
            continue;
        };
        let ends = [
            (fa, &c.from, Causality::Output),
            (fb, &c.to, Causality::Input),
        ];
        let mut found = Vec::new();
        for (fmu, port, causality) in ends {
            match var_at(fmu, port) {
                Ok(v) => found.push(v),
                Err(_) => out.push(error(
                    place(src, |s| s.connection(k, Some(port)), &what),
                    missing(fmu, port, |v| v.causality == causality),
                )),
            }
        }
        let [(_, vf), (pt, vt)] = found[..] else {
            continue;
        };
        let at = || place(src, |s| s.connection(k, None), &what);
        if let Err(e) = check_connection(c, vf, vt) {
            out.push(error(at(), e.to_string()));
        }
        if let Some(w) = unit_warning(c, vf, vt) {
            out.push(Problem {
                severity: Severity::Warning,
                place: at(),
                message: w,
            });
        }
        if let Some(prev) = connected.insert((b, pt), c.from.to_string()) {
            out.push(error(
                at(),
                format!("{} is already connected to {prev}", c.to),
            ));
        }
    }
    // Inputs neither connected nor given a value (a table may still drive them: the plan checks).
    if sys.inputs.is_empty() {
        for (k, (inst, fmu)) in sys.instances.iter().zip(&fmu_of).enumerate() {
            let Some(fmu) = fmu else { continue };
            for (i, v) in fmu.md.model_variables.variables.iter().enumerate() {
                if v.causality == Causality::Input
                    && !v.has_start()
                    && !connected.contains_key(&(k, i))
                    && !inst.parameters.contains_key(&v.name)
                {
                    out.push(error(
                        format!("instance \"{}\"", inst.name),
                        format!(
                            "the input {} is not connected and has no start value",
                            v.name
                        ),
                    ));
                }
            }
        }
    }
    out
}

/// `cosim check`'s report: every problem of `sys` (read from `path`) printed on stderr, an error
/// when any is an error (or a warning, with `strict`). Returns the FMUs and the messages shown.
#[allow(clippy::type_complexity)]
pub fn report(
    sys: &System,
    path: &Path,
    strict: bool,
) -> Result<(HashMap<PathBuf, Arc<Fmu>>, Vec<String>), crate::Error> {
    let (fmus, mut problems) = open_all(sys);
    problems.extend(diagnose(sys, &fmus, Source::read(path).as_ref()));
    for p in &problems {
        eprintln!("{p}");
    }
    let (errors, warnings) = problems.iter().fold((0, 0), |(e, w), p| match p.severity {
        Severity::Error => (e + 1, w),
        Severity::Warning => (e, w + 1),
    });
    if errors > 0 || (strict && warnings > 0) {
        return Err(crate::Error::System(format!(
            "{}: {errors} error(s), {warnings} warning(s){}",
            path.display(),
            if strict && warnings > 0 {
                " (--strict refuses warnings)"
            } else {
                ""
            }
        )));
    }
    Ok((fmus, problems.into_iter().map(|p| p.message).collect()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_and_suggestions() {
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("thrust", "thrust"), 0);
        assert_eq!(edit_distance("thrsut", "thrust"), 2);
        let names = ["x", "z0", "roll0", "torque_x", "torque_y"];
        assert_eq!(suggest("z00", names), Some("z0"));
        assert_eq!(suggest("rol0", names), Some("roll0"));
        assert_eq!(suggest("torque", names), Some("torque_x"), "a prefix");
        assert_eq!(suggest("altitude", names), None);
    }

    #[test]
    fn lines_of_entries_are_found() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("s.toml");
        std::fs::write(
            &p,
            "stop = 1.0\nstep = 0.1\nrecord = [\"a.y\",\n  \"b.zz\"]\n[[instance]]\nname = \"a\"\n\
             fmu = \"a.fmu\"\nparameters = { k = 1, kk = 2 }\n[[instance]]\nname = \"b\"\n\
             fmu = \"b.fmu\"\n[instance.parameters]\nk = 3\n[[connection]]\nfrom = \"a\"\n\
             to = \"b\"\nvariables = [\"y\",\n \"w\"]\n[[connection]]\nfrom = \"a.q\"\nto = \"b.r\"\n",
        )
        .unwrap();
        let s = Source::read(&p).unwrap();
        assert_eq!(s.parameter("a", "kk"), Some(7));
        assert_eq!(s.parameter("b", "k"), Some(12));
        assert_eq!(s.find(0..s.lines.len(), "\"b.zz\""), Some(3));
        let port = |t: &str| Port::parse(t).unwrap();
        assert_eq!(s.connection(1, Some(&port("b.w"))), Some(17));
        assert_eq!(s.connection(2, Some(&port("b.r"))), Some(20));
        assert_eq!(s.connection(2, None), Some(18));
        assert_eq!(s.connection(3, None), None);
    }
}
