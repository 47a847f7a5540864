//! Inputs from a table: unconnected inputs (and tunable parameters, as fmpy drives them) set from a
//! signal read from CSV, in the FMI
//! cross-check `_in.csv` format (a time column first, then one column per input, one header line).
//!
//! Values are taken as fmpy takes them, so that a master run and an fmpy run of the same table
//! agree bit for bit:
//! - a continuous Real is interpolated linearly, `w0·v0 + (1 − w0)·v1` with
//!   `w0 = (t1 − t)/(t1 − t0)`; before the first row the first value holds, after the last row the
//!   last; at a time that appears twice (a jump) the value after the jump;
//! - a discrete variable (Integer, Boolean, Enumeration, a Real of variability discrete or tunable)
//!   holds the value of the last row at or before t;
//! - before each step the values at the step's start are set; in initialization mode the values at
//!   the start time, with a jump at that time not yet taken (fmpy's `after_event = false`).
//!
//! Unlike fmpy, the master does not shorten communication steps to land on the table's jumps.

use crate::Error;
use model_description::BaseType;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A table of signals read from CSV.
#[derive(Debug, Clone, PartialEq)]
pub struct InputTable {
    /// The file it came from.
    pub path: PathBuf,
    /// Column names after the time column.
    pub names: Vec<String>,
    /// The time column, non-decreasing.
    pub times: Vec<f64>,
    /// One vector of values per named column.
    pub columns: Vec<Vec<f64>>,
}

/// Split one CSV line into fields (double quotes may enclose a field; `""` is a quote).
fn fields(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(std::mem::take(&mut cur)),
            _ => cur.push(c),
        }
    }
    out.push(cur);
    out.into_iter().map(|f| f.trim().to_owned()).collect()
}

/// Same time, as fmpy's `math.isclose` (relative 1e-9).
fn close(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

impl InputTable {
    /// Read a table; errors name the file, line and column.
    pub fn read(path: &Path) -> Result<InputTable, Error> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::File {
            context: format!("cannot read the input table {}", path.display()),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Parse CSV text (`path` is for messages).
    pub fn parse(text: &str, path: &Path) -> Result<InputTable, Error> {
        let err = |line: usize, what: String| {
            Error::System(format!(
                "input table {}, line {line}: {what}",
                path.display()
            ))
        };
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines
            .next()
            .ok_or_else(|| err(1, "the file is empty".into()))?;
        let header = fields(header);
        if header.len() < 2 {
            return Err(err(
                1,
                "the header needs a time column and at least one input".into(),
            ));
        }
        let names: Vec<String> = header[1..].to_vec();
        let mut times = Vec::new();
        let mut columns = vec![Vec::new(); names.len()];
        for (i, line) in lines {
            let f = fields(line);
            if f.len() != header.len() {
                return Err(err(
                    i + 1,
                    format!("{} fields, the header has {}", f.len(), header.len()),
                ));
            }
            let mut row = Vec::with_capacity(f.len());
            for (k, v) in f.iter().enumerate() {
                let x = match v.as_str() {
                    "true" => 1.0,
                    "false" => 0.0,
                    _ => v.parse::<f64>().map_err(|_| {
                        err(
                            i + 1,
                            format!("\"{v}\" in column {} is not a number", header[k]),
                        )
                    })?,
                };
                if !x.is_finite() {
                    return Err(err(
                        i + 1,
                        format!("{v} in column {} is not finite", header[k]),
                    ));
                }
                row.push(x);
            }
            if times.last().is_some_and(|&t| row[0] < t) {
                return Err(err(i + 1, format!("time {} goes backwards", row[0])));
            }
            times.push(row[0]);
            for (c, x) in columns.iter_mut().zip(&row[1..]) {
                c.push(*x);
            }
        }
        if times.is_empty() {
            return Err(err(2, "the table has no rows".into()));
        }
        Ok(InputTable {
            path: path.to_path_buf(),
            names,
            times,
            columns,
        })
    }

    /// The value of column `col` at `time` (see the module documentation for the rules).
    pub fn value(&self, col: usize, time: f64, discrete: bool, after_event: bool) -> f64 {
        let (t, v) = (&self.times, &self.columns[col]);
        let n = t.len();
        if n < 2 {
            return v[0];
        }
        // The first row at or after `time`.
        let i0 = t.partition_point(|&x| x < time);
        if i0 == 0 {
            return v[0];
        }
        if i0 == n {
            return v[n - 1];
        }
        if discrete {
            let mut i = i0 - 1;
            if after_event {
                while i + 1 < n && (t[i + 1] < time || close(time, t[i + 1])) {
                    i += 1;
                }
            }
            return v[i];
        }
        if close(time, t[i0]) && i0 < n - 1 && close(t[i0], t[i0 + 1]) {
            // A jump at `time`.
            let mut i = i0;
            if after_event {
                while i < n - 1 && close(t[i], t[i + 1]) {
                    i += 1;
                }
            }
            return v[i];
        }
        let (a, b) = (i0 - 1, i0);
        let w0 = (t[b] - time) / (t[b] - t[a]);
        let w1 = 1.0 - w0;
        w0 * v[a] + w1 * v[b]
    }
}

/// The inputs of one instance and type that a table drives, set in one call.
#[derive(Debug, Clone)]
pub struct TableGroup {
    /// Destination instance.
    pub dst: usize,
    /// The type as the FMI functions see it (Real, Integer or Boolean).
    pub ty: BaseType,
    /// Value references of the inputs.
    pub vrs: Vec<u32>,
    /// (table column, discrete) of each input.
    pub cols: Vec<(usize, bool)>,
    reals: Vec<f64>,
    ints: Vec<i32>,
}

/// One table and the inputs it drives.
#[derive(Debug, Clone)]
pub struct TableFeed {
    /// The signals.
    pub table: Arc<InputTable>,
    /// What they drive.
    pub groups: Vec<TableGroup>,
}

impl TableFeed {
    /// A feed of `table` into (instance, type, value reference, column, discrete) targets.
    pub fn new(table: Arc<InputTable>, targets: &[(usize, BaseType, u32, usize, bool)]) -> Self {
        let mut groups: Vec<TableGroup> = Vec::new();
        for &(dst, ty, vr, col, discrete) in targets {
            let k = match groups.iter().position(|g| g.dst == dst && g.ty == ty) {
                Some(k) => k,
                None => {
                    groups.push(TableGroup {
                        dst,
                        ty,
                        vrs: Vec::new(),
                        cols: Vec::new(),
                        reals: Vec::new(),
                        ints: Vec::new(),
                    });
                    groups.len() - 1
                }
            };
            let g = &mut groups[k];
            g.vrs.push(vr);
            g.cols.push((col, discrete));
            g.reals.push(0.0);
            g.ints.push(0);
        }
        TableFeed { table, groups }
    }

    /// Set every driven input to the table's value at `time`.
    pub fn apply(
        &mut self,
        slaves: &mut dyn crate::coupling::Slaves,
        time: f64,
        after_event: bool,
    ) -> Result<(), Error> {
        for g in &mut self.groups {
            for (k, &(col, discrete)) in g.cols.iter().enumerate() {
                let x = self.table.value(col, time, discrete, after_event);
                g.reals[k] = x;
                g.ints[k] = x as i32;
            }
            let s = slaves.at(g.dst);
            match g.ty {
                BaseType::Real => s.set_real(&g.vrs, &g.reals)?,
                BaseType::Boolean => {
                    for v in &mut g.ints {
                        *v = i32::from(*v != 0);
                    }
                    s.set_boolean(&g.vrs, &g.ints)?
                }
                _ => s.set_integer(&g.vrs, &g.ints)?,
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> InputTable {
        InputTable::parse(text, Path::new("in.csv")).unwrap()
    }

    #[test]
    fn continuous_values_interpolate_and_hold_at_the_ends() {
        // The cases of fmpy's own tests of Input.interpolate (0, 0, 3, 3 and -1, 0, 1, 2 at 0..3).
        let t = table("time,u,v\n0,0,-1\n1,0,0\n2,3,1\n3,3,2\n");
        let at = |c, x| t.value(c, x, false, true);
        assert_eq!((at(0, -1.0), at(1, -1.0)), (0.0, -1.0), "hold left");
        assert_eq!((at(0, 1.0), at(1, 1.0)), (0.0, 0.0), "a sample");
        assert_eq!((at(0, 1.5), at(1, 1.5)), (1.5, 0.5), "linear");
        assert_eq!((at(0, 4.0), at(1, 4.0)), (3.0, 2.0), "hold right");
        // The weights as fmpy computes them, bit for bit.
        let x = 1.3;
        let w0 = (2.0 - x) / (2.0 - 1.0);
        assert_eq!(at(0, x), w0 * 0.0 + (1.0 - w0) * 3.0);
    }

    #[test]
    fn a_jump_takes_the_value_after_it_only_after_the_event() {
        let t = table("time,u\n0,0\n1,0\n1,5\n2,5\n");
        assert_eq!(t.value(0, 1.0, false, true), 5.0);
        assert_eq!(t.value(0, 1.0, false, false), 0.0);
        assert_eq!(t.value(0, 0.5, false, true), 0.0);
        assert_eq!(t.value(0, 1.5, false, true), 5.0);
    }

    #[test]
    fn discrete_values_hold_the_last_row_at_or_before_the_time() {
        let t = table("time,k,b\n0,1,false\n1,2,true\n2,3,false\n");
        assert_eq!(t.value(0, 0.99, true, true), 1.0);
        assert_eq!(t.value(0, 1.0, true, true), 2.0);
        assert_eq!(t.value(0, 1.0, true, false), 1.0, "before the event");
        assert_eq!(t.value(1, 1.5, true, true), 1.0);
        assert_eq!(t.value(0, 7.0, true, true), 3.0);
    }

    #[test]
    fn bad_tables_are_refused_with_the_line() {
        for (text, why) in [
            ("", "line 1: the file is empty"),
            ("time\n0\n", "needs a time column and at least one input"),
            ("time,u\n", "the table has no rows"),
            ("time,u\n0,1\n1\n", "line 3: 1 fields, the header has 2"),
            ("time,u\n0,x\n", "line 2: \"x\" in column u is not a number"),
            ("time,u\n0,inf\n", "not finite"),
            ("time,u\n1,0\n0,0\n", "line 3: time 0 goes backwards"),
        ] {
            let e = InputTable::parse(text, Path::new("in.csv"))
                .unwrap_err()
                .to_string();
            assert!(e.contains(why), "{text:?}: {e}");
        }
        let t = table("\"time\",\"plant.u, with comma\"\n0,1\n");
        assert_eq!(t.names, ["plant.u, with comma"]);
        assert_eq!(t.value(0, 5.0, false, true), 1.0);
    }
}
