//! Parameter and seed sweeps: N variants of one system, run in parallel (rayon), one CSV each.

use crate::Error;
use crate::execution::RunOptions;
use crate::plan::{open_fmus, plan};
use crate::system::{System, Value};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The result of one run of a sweep.
#[derive(Debug)]
pub struct RunResult {
    /// Index of the variant.
    pub index: usize,
    /// The `--set` assignments of this variant.
    pub assignments: Vec<String>,
    /// The CSV written.
    pub csv: PathBuf,
    /// Simulated time reached.
    pub time: f64,
    /// Wall time.
    pub wall: Duration,
    /// Final values of the recorded variables.
    pub last_row: Vec<f64>,
    /// The error that stopped the run, if any.
    pub error: Option<String>,
    /// When an instance ended the simulation itself: which, and when (a normal end).
    pub ended: Option<(String, f64)>,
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

/// Run every variant (each a list of assignments applied to `base`) on `jobs` threads, writing
/// `out_dir/run_<k>.csv` and `out_dir/summary.csv`. The FMUs are opened once and shared.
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
        let mut s = base.clone();
        for a in v {
            s.set(a)?;
        }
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
                let t0 = Instant::now();
                let mut p = plan(s, &fmus)?;
                let csv = out_dir.join(format!("run_{k}.csv"));
                let f = std::fs::File::create(&csv).map_err(|source| Error::File {
                    context: csv.display().to_string(),
                    source,
                })?;
                let mut w = std::io::BufWriter::new(f);
                let o = p.run(Some(&mut w), &RunOptions::default())?;
                Ok(RunResult {
                    index: k,
                    assignments: variants[k].clone(),
                    csv,
                    time: o.time,
                    wall: t0.elapsed(),
                    last_row: o.last_row,
                    error: o.error.map(|e| e.to_string()),
                    ended: o.ended.map(|e| (e.instance, e.time)),
                })
            })
            .collect()
    });
    let results: Vec<RunResult> = results.into_iter().collect::<Result<_, _>>()?;
    let columns = plan(&systems[0], &fmus)?.columns;
    let summary = out_dir.join("summary.csv");
    let mut text = String::from("\"run\",\"assignments\",\"time\",\"wall_s\",\"status\"");
    for c in &columns {
        text.push_str(&format!(",\"final {c}\""));
    }
    text.push('\n');
    for r in &results {
        text.push_str(&format!(
            "{},\"{}\",{},{},\"{}\"",
            r.index,
            r.assignments.join(" "),
            r.time,
            r.wall.as_secs_f64(),
            match (&r.error, &r.ended) {
                (Some(e), _) => e.replace('"', "'"),
                (None, Some((i, t))) => format!("ok: ended by {} at t = {t}", i.replace('"', "'")),
                (None, None) => "ok".into(),
            }
        ));
        for x in &r.last_row {
            text.push_str(&format!(",{x}"));
        }
        text.push('\n');
    }
    std::fs::write(&summary, text).map_err(|source| Error::File {
        context: summary.display().to_string(),
        source,
    })?;
    Ok(results)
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
