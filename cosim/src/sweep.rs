//! Parameter and seed sweeps: N variants of one system, run in parallel (rayon), one CSV each.

use crate::Error;
use crate::execution::RunOptions;
use crate::fmu::Fmu;
use crate::observer::quote;
use crate::plan::{open_fmus, plan};
use crate::system::{System, Value};
use rayon::prelude::*;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// The result of one run of a sweep.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// Index of the variant (its CSV is [`csv_name`] of it).
    pub index: usize,
    /// The `--set` assignments of this variant.
    pub assignments: Vec<String>,
    /// Simulated time reached.
    pub time: f64,
    /// Wall time.
    pub wall: Duration,
    /// Final values of the recorded variables (empty when the run could not start).
    pub last_row: Vec<f64>,
    /// The error that stopped the run, if any.
    pub error: Option<String>,
    /// When an instance ended the simulation itself: which, and when (a normal end).
    pub ended: Option<(String, f64)>,
}

/// The file name of run `index`'s CSV in the output folder.
pub fn csv_name(index: usize) -> String {
    format!("run_{index}.csv")
}

/// Parse `inst.var=a:b` (integers a..=b) or `inst.var=v1,v2,...` into one assignment per value.
pub fn expand(spec: &str) -> Result<Vec<String>, Error> {
    let (lhs, rhs) = spec.split_once('=').ok_or_else(|| {
        Error::System(format!(
            "--vary \"{spec}\" is not of the form inst.var=a:b or inst.var=v1,v2"
        ))
    })?;
    if let Some((a, b)) = rhs.split_once(':') {
        let (a, b): (i64, i64) = (
            a.trim()
                .parse()
                .map_err(|_| Error::System(format!("--vary {spec}: \"{a}\" is not an integer")))?,
            b.trim()
                .parse()
                .map_err(|_| Error::System(format!("--vary {spec}: \"{b}\" is not an integer")))?,
        );
        if b < a || b - a > 100_000 {
            return Err(Error::System(format!(
                "--vary {spec}: the range is empty or too long"
            )));
        }
        return Ok((a..=b).map(|k| format!("{lhs}={k}")).collect());
    }
    Ok(rhs
        .split(',')
        .map(|v| format!("{lhs}={}", v.trim()))
        .collect())
}

/// Every combination of the `--vary` specifications (their product; the first one varies
/// slowest), each as its list of assignments. No specification gives one variant, the base.
pub fn variants(vary: &[String]) -> Result<Vec<Vec<String>>, Error> {
    let mut variants: Vec<Vec<String>> = vec![vec![]];
    for v in vary {
        let values = expand(v)?;
        variants = variants
            .into_iter()
            .flat_map(|prefix| {
                values
                    .iter()
                    .map(move |a| [prefix.clone(), vec![a.clone()]].concat())
            })
            .collect();
    }
    if variants.len() > 1_000_000 {
        return Err(Error::System(format!(
            "--vary gives {} runs; at most 1000000",
            variants.len()
        )));
    }
    Ok(variants)
}

/// `base` with a variant's assignments applied.
pub fn apply(base: &System, assignments: &[String]) -> Result<System, Error> {
    let mut s = base.clone();
    for a in assignments {
        s.set(a)?;
    }
    Ok(s)
}

/// Run variant `index` (`system` is `base` with `assignments` applied) on the opened `fmus`,
/// writing its CSV into `out`. An error before the run starts (a bad value, an FMU that does
/// not instantiate) is returned; an error during the run is kept in [`RunResult::error`], with
/// the rows so far written.
pub fn run_one(
    index: usize,
    assignments: &[String],
    system: &System,
    fmus: &HashMap<PathBuf, Arc<Fmu>>,
    out: &mut dyn std::io::Write,
) -> Result<RunResult, Error> {
    let t0 = Instant::now();
    let mut p = plan(system, fmus)?;
    let o = p.run(Some(out), &RunOptions::default())?;
    Ok(RunResult {
        index,
        assignments: assignments.to_vec(),
        time: o.time,
        wall: t0.elapsed(),
        last_row: o.last_row,
        error: o.error.map(|e| e.to_string()),
        ended: o.ended.map(|e| (e.instance, e.time)),
    })
}

/// Run every variant (each a list of assignments applied to `base`) on `jobs` threads, writing
/// `out_dir/run_<k>.csv` and `out_dir/summary.csv`. The FMUs are opened once and shared. Every
/// variant is checked against the FMUs before any runs.
pub fn run(
    base: &System,
    variants: &[Vec<String>],
    out_dir: &Path,
    jobs: usize,
) -> Result<Vec<RunResult>, Error> {
    std::fs::create_dir_all(out_dir).map_err(|source| Error::File {
        context: out_dir.display().to_string(),
        source,
    })?;
    let fmus = open_fmus(base)?;
    for f in fmus.values() {
        if f.md
            .co_simulation
            .as_ref()
            .is_some_and(|c| c.can_be_instantiated_only_once_per_process)
            && jobs > 1
        {
            return Err(Error::System(format!(
                "{} can be instantiated only once per process; run the sweep with --jobs 1",
                f.path.display()
            )));
        }
    }
    // Check every variant before running any.
    let mut systems = Vec::with_capacity(variants.len());
    for v in variants {
        let s = apply(base, v)?;
        plan(&s, &fmus)?;
        systems.push(s);
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| Error::System(format!("cannot start {jobs} threads: {e}")))?;
    let results: Vec<Result<RunResult, Error>> = pool.install(|| {
        systems
            .par_iter()
            .enumerate()
            .map(|(k, s)| {
                let csv = out_dir.join(csv_name(k));
                let f = std::fs::File::create(&csv).map_err(|source| Error::File {
                    context: csv.display().to_string(),
                    source,
                })?;
                let mut w = std::io::BufWriter::new(f);
                run_one(k, &variants[k], s, &fmus, &mut w)
            })
            .collect()
    });
    let results: Vec<RunResult> = results.into_iter().collect::<Result<_, _>>()?;
    let columns = plan(&systems[0], &fmus)?.columns;
    let summary = out_dir.join("summary.csv");
    std::fs::write(&summary, summary_csv(&columns, &results)).map_err(|source| Error::File {
        context: summary.display().to_string(),
        source,
    })?;
    Ok(results)
}

/// The varied variables of a sweep, in the order they first appear in the assignments.
pub fn varied(results: &[RunResult]) -> Vec<String> {
    let mut names: Vec<String> = Vec::new();
    for r in results {
        for a in &r.assignments {
            if let Some((lhs, _)) = a.split_once('=') {
                let lhs = lhs.trim();
                if !names.iter().any(|n| n == lhs) {
                    names.push(lhs.to_owned());
                }
            }
        }
    }
    names
}

/// The summary table as CSV: one row per run, by run index, with its assignments, time reached,
/// wall time, status, the value of each varied variable (a column named `inst.var`), and the
/// final value of each recorded column (`final inst.var`). A run that could not start has empty
/// final values.
pub fn summary_csv(columns: &[String], results: &[RunResult]) -> String {
    let params = varied(results);
    let mut text = String::from("\"run\",\"assignments\",\"time\",\"wall_s\",\"status\"");
    for p in &params {
        text.push(',');
        text.push_str(&quote(p));
    }
    for c in columns {
        text.push(',');
        text.push_str(&quote(&format!("final {c}")));
    }
    text.push('\n');
    let mut sorted: Vec<&RunResult> = results.iter().collect();
    sorted.sort_by_key(|r| r.index);
    for r in sorted {
        let status = match (&r.error, &r.ended) {
            (Some(e), _) => e.clone(),
            (None, Some((i, t))) => format!("ok: ended by {i} at t = {t}"),
            (None, None) => "ok".into(),
        };
        text.push_str(&format!(
            "{},{},{},{},{}",
            r.index,
            quote(&r.assignments.join(" ")),
            r.time,
            r.wall.as_secs_f64(),
            quote(&status)
        ));
        let values: Vec<(&str, &str)> = r
            .assignments
            .iter()
            .filter_map(|a| a.split_once('='))
            .map(|(l, v)| (l.trim(), v.trim()))
            .collect();
        for p in &params {
            let v = values
                .iter()
                .rev()
                .find(|(l, _)| l == p)
                .map_or("", |(_, v)| v);
            text.push(',');
            text.push_str(&quote(v));
        }
        for k in 0..columns.len() {
            text.push(',');
            if let Some(x) = r.last_row.get(k) {
                text.push_str(&x.to_string());
            }
        }
        text.push('\n');
    }
    text
}

/// Values of a variant as (name, value) pairs, for reporting.
pub fn describe(assignments: &[String]) -> Vec<(String, Value)> {
    assignments
        .iter()
        .filter_map(|a| {
            a.split_once('=')
                .map(|(l, r)| (l.to_owned(), Value::parse(r)))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn variants_are_the_product_with_the_first_varying_slowest() {
        let v = variants(&["a.x=1:2".into(), "b.y=u,v,w".into()]).unwrap();
        let want: Vec<Vec<String>> = [
            ["a.x=1", "b.y=u"],
            ["a.x=1", "b.y=v"],
            ["a.x=1", "b.y=w"],
            ["a.x=2", "b.y=u"],
            ["a.x=2", "b.y=v"],
            ["a.x=2", "b.y=w"],
        ]
        .iter()
        .map(|r| r.iter().map(|s| s.to_string()).collect())
        .collect();
        assert_eq!(v, want);
        assert_eq!(variants(&[]).unwrap(), vec![Vec::<String>::new()]);
        let e = variants(&["a.x=3:1".into()]).unwrap_err();
        assert!(e.to_string().contains("empty or too long"), "{e}");
        let e = variants(&["a.x".into()]).unwrap_err();
        assert!(e.to_string().contains("is not of the form"), "{e}");
        let e = variants(&["a.x=0:1000".into(), "b.y=0:1000".into()]).unwrap_err();
        assert!(e.to_string().contains("1002001 runs"), "{e}");
    }

    fn result(index: usize, assignments: &[&str], last: &[f64], error: Option<&str>) -> RunResult {
        RunResult {
            index,
            assignments: assignments.iter().map(|s| s.to_string()).collect(),
            time: 2.0,
            wall: Duration::from_millis(500),
            last_row: last.to_vec(),
            error: error.map(str::to_owned),
            ended: None,
        }
    }

    #[test]
    fn the_summary_has_a_row_per_run_by_index_with_the_varied_values() {
        let columns = vec!["p.z".to_string(), "c.\"u\"".to_string()];
        let results = [
            result(
                1,
                &["p.seed=2", "c.k=0.5"],
                &[],
                Some("setting c.k = 0.5: \"bad\""),
            ),
            result(0, &["p.seed=1", "c.k=0.5"], &[-1.5, 0.25], None),
        ];
        let text = summary_csv(&columns, &results);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(
            lines,
            [
                "\"run\",\"assignments\",\"time\",\"wall_s\",\"status\",\"p.seed\",\"c.k\",\"final p.z\",\"final c.\"\"u\"\"\"",
                "0,\"p.seed=1 c.k=0.5\",2,0.5,\"ok\",\"1\",\"0.5\",-1.5,0.25",
                "1,\"p.seed=2 c.k=0.5\",2,0.5,\"setting c.k = 0.5: \"\"bad\"\"\",\"2\",\"0.5\",,",
            ]
        );
    }
}
