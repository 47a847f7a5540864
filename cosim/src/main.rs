//! `cosim`: run FMI 2.0 (and FMI 3.0) Co-Simulation systems from a TOML system file, an SSP archive or one FMU.
//!
//! Exit codes: one per kind of failure, [`cosim::EXIT_CODES`] (printed by `cosim --help`).

use clap::{Parser, Subcommand};
use cosim::{Error, Observer, RunOptions, System, open_fmus, plan};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

#[derive(Parser)]
#[command(version, about = "A small FMI 2.0 and 3.0 Co-Simulation master", after_help = after_help())]
struct Cli {
    #[command(subcommand)]
    command: Cmd,
}

#[derive(clap::Args, Clone)]
struct Common {
    /// The system: a .toml system file, a .ssp archive, or one .fmu run on its own with its
    /// DefaultExperiment, recording its outputs to NAME_out.csv.
    system: PathBuf,
    /// Override a parameter or start value: instance.variable=value (repeatable).
    #[arg(long = "set", value_name = "INST.VAR=VALUE")]
    set: Vec<String>,
    /// Apply a named parameter set of the system (an SSP's parameter bindings of that name, a
    /// system file's [parameter_sets.NAME]) before the --set values.
    #[arg(long, value_name = "NAME")]
    parameter_set: Option<String>,
    /// Coupling scheme by name (overrides the file); `cosim algorithms` lists them.
    #[arg(long, value_name = "NAME")]
    algorithm: Option<String>,
    /// Communication step in s (required for an SSP without one; overrides the file). Not
    /// longer than the run.
    #[arg(long, allow_hyphen_values = true)]
    step: Option<f64>,
    /// Stop time in s (overrides the file). After the start.
    #[arg(long, allow_hyphen_values = true)]
    stop: Option<f64>,
    /// Record every output of every instance (instead of the file's `record` list).
    #[arg(long)]
    all_outputs: bool,
    /// Drive unconnected inputs from a CSV table: a time column, then columns named
    /// instance.variable (or variables of the only instance); repeatable. See docs/master.md.
    #[arg(long = "input", value_name = "FILE")]
    inputs: Vec<PathBuf>,
    /// Relative tolerance for every FMU's fmi2SetupExperiment (overrides the file; default: each
    /// FMU's DefaultExperiment tolerance, when it declares one).
    #[arg(long, allow_hyphen_values = true)]
    tolerance: Option<f64>,
    /// Replace an instance's FMU: instance=path.fmu (repeatable). Parameter values and record
    /// entries of the system that name variables the new FMU lacks are dropped, with a note.
    #[arg(long = "fmu", value_name = "INST=PATH")]
    fmus: Vec<String>,
    /// Load a shared library with its symbols global before any FMU, for an FMU that expects its
    /// host to provide them (repeatable; libpython is found by itself).
    #[arg(long = "preload", value_name = "LIB")]
    preload: Vec<PathBuf>,
    /// Run an instance as Model Exchange (integrated here by CVODE) or Co-Simulation:
    /// [instance=]me|cs (repeatable; without an instance, every one).
    #[arg(long = "interface", value_name = "[INST=]me|cs")]
    interfaces: Vec<String>,
    /// A solver option of Model Exchange instances: [instance.]key=value with key method (bdf,
    /// adams), rtol, atol, max_step or jacobian (auto, directional, finite-differences);
    /// repeatable; without an instance, every one.
    #[arg(long = "solver", value_name = "[INST.]KEY=VALUE")]
    solver: Vec<String>,
}

#[derive(Subcommand)]
enum Cmd {
    /// Check a system against its FMUs without running it.
    Check {
        #[command(flatten)]
        common: Common,
        /// Refuse warnings too (a unitless end against one with a unit).
        #[arg(long)]
        strict: bool,
    },
    /// Run a system and write its CSV (or Parquet).
    Run {
        #[command(flatten)]
        common: Common,
        /// Output file (overrides the file's `output`): CSV, or Parquet when it ends in .parquet.
        #[arg(long, short)]
        output: Option<PathBuf>,
        /// Stop with exit code 3 if the run takes longer than this many seconds of wall time.
        #[arg(long, allow_hyphen_values = true)]
        timeout: Option<f64>,
        /// Print FMU warnings and errors as they are logged.
        #[arg(long)]
        verbose: bool,
        /// Print plain progress lines on stderr (every 10 % of the run) even when stderr is not
        /// a terminal (a terminal gets the progress bar without it).
        #[arg(long)]
        progress: bool,
    },
    /// List the coupling schemes (the names `--algorithm` and a system file's `algorithm` take).
    Algorithms,
    /// Run variants of a system in parallel: one CSV per run and a summary.csv.
    Sweep {
        #[command(flatten)]
        common: Common,
        /// inst.var=a:b (integers a..=b) or inst.var=v1,v2,... ; several --vary give their product.
        #[arg(long, required = true)]
        vary: Vec<String>,
        /// Folder for the CSV files (the default is under out/, which git ignores).
        #[arg(long, default_value = "out/sweep")]
        out_dir: PathBuf,
        /// Worker threads.
        #[arg(long, default_value_t = 2, allow_negative_numbers = true)]
        jobs: usize,
    },
}

impl Common {
    /// The overrides these options give (see [`cosim::load`]).
    fn overrides(&self) -> Result<cosim::load::Overrides, Error> {
        Ok(cosim::load::Overrides {
            set: self.set.clone(),
            algorithm: self.algorithm.clone(),
            step: self.step,
            stop: self.stop,
            all_outputs: self.all_outputs,
            inputs: self.inputs.clone(),
            tolerance: self.tolerance,
            fmus: self.fmus.clone(),
            preload: self.preload.clone(),
            interfaces: self.interfaces.clone(),
            solver: self.solver.clone(),
            parameter_set: self.parameter_set.clone(),
        })
    }
}

/// A system file of any kind read (see [`cosim::single`]), with an SSP's temporary folder kept
/// alive.
fn load(c: &Common) -> Result<(System, Option<cosim::ssp::Ssp>), Error> {
    cosim::single::load(&c.system, &c.overrides()?)
}

/// What `cosim --help` ends with: the time-grid rules and the exit codes.
fn after_help() -> String {
    format!(
        "A communication step longer than the run, and a stop time not after the start, are \
         refused (exit code 2) rather than warned about: either run would be cut short to one \
         partial step or none, and its output would not be what was asked for.\n\n{}",
        cosim::EXIT_CODES
    )
}

/// A progress bar on stderr, shown when the run takes more than a second (and stderr is a
/// terminal), redrawn at most five times a second; or, with `--progress` when stderr is not a
/// terminal, a plain line every 10 % of the run.
struct Progress {
    enabled: bool,
    lines: bool,
    start: f64,
    stop: f64,
    next_tenth: u64,
    started: Instant,
    last: Instant,
    shown: bool,
}

impl Progress {
    fn new(enabled: bool, lines: bool, start: f64, stop: f64) -> Progress {
        Progress {
            enabled,
            lines,
            start,
            stop,
            next_tenth: 1,
            started: Instant::now(),
            last: Instant::now(),
            shown: false,
        }
    }
}

/// The plain progress line of `--progress`.
fn progress_line(percent: u64, time: f64, start: f64, stop: f64) -> String {
    if start == 0.0 {
        format!("progress: {percent} % (t = {time} s of {stop} s)")
    } else {
        format!("progress: {percent} % (t = {time} s of {start} s to {stop} s)")
    }
}

impl Observer for Progress {
    fn wants_rows(&self) -> bool {
        false
    }
    fn row(&mut self, _: f64, _: &[f64]) -> Result<(), Error> {
        Ok(())
    }
    fn progress(&mut self, done: u64, total: u64, time: f64) {
        if self.lines {
            let tenths = done * 10 / total.max(1);
            if tenths >= self.next_tenth {
                self.next_tenth = tenths + 1;
                eprintln!(
                    "{}",
                    progress_line(tenths * 10, time, self.start, self.stop)
                );
            }
            return;
        }
        if !self.enabled
            || self.started.elapsed() < Duration::from_secs(1)
            || self.last.elapsed() < Duration::from_millis(200)
        {
            return;
        }
        self.last = Instant::now();
        self.shown = true;
        let frac = done as f64 / total.max(1) as f64;
        let bar = ((frac * 30.0) as usize).min(30);
        eprint!(
            "\r[{}{}] {:5.1}% t = {time:.3} s",
            "=".repeat(bar),
            " ".repeat(30 - bar),
            100.0 * frac
        );
    }
    fn finish(&mut self) -> Result<(), Error> {
        if self.shown {
            eprintln!();
        }
        Ok(())
    }
}

fn summary_line(name: &str, counts: &cosim::fmu::Counts) -> String {
    format!(
        "  {name}: {} doStep, {} get, {} set",
        counts.do_step, counts.get, counts.set
    )
}

fn run(cli: Cli) -> Result<(), Error> {
    match cli.command {
        Cmd::Check { common, strict } => check(&common, strict),
        Cmd::Algorithms => {
            print!("{}", algorithms());
            Ok(())
        }
        Cmd::Run {
            common,
            output,
            timeout,
            verbose,
            progress,
        } => run_system(&common, output, timeout, verbose, progress),
        Cmd::Sweep {
            common,
            vary,
            out_dir,
            jobs,
        } => sweep(&common, &vary, &out_dir, jobs),
    }
}

/// `cosim algorithms`: every registered scheme, its name and what it does, one a line.
fn algorithms() -> String {
    let width = cosim::algorithm::names().map(str::len).max().unwrap_or(0);
    cosim::algorithm::REGISTRY
        .iter()
        .map(|e| format!("{:width$}  {}\n", e.name, e.description))
        .collect()
}

/// `cosim check`: the system against its FMUs, nothing run.
fn check(common: &Common, strict: bool) -> Result<(), Error> {
    let (sys, _keep) = load(common)?;
    let (fmus, shown) = cosim::diagnose::report(&sys, &common.system, strict)?;
    let p = plan(&sys, &fmus)?;
    for w in p.warnings.iter().filter(|w| !shown.contains(w)) {
        eprintln!("warning: {w}");
    }
    println!(
        "{}: {} instances, {} connections, {} steps of {} s; Gauss-Seidel order {:?}: OK",
        common.system.display(),
        sys.instances.len(),
        sys.connections.len(),
        p.steps(),
        sys.step,
        p.order
            .iter()
            .map(|&k| sys.instances[k].name.as_str())
            .collect::<Vec<_>>()
    );
    Ok(())
}

/// `cosim run`: one run, its CSV and a summary.
fn run_system(
    common: &Common,
    output: Option<PathBuf>,
    timeout: Option<f64>,
    verbose: bool,
    progress: bool,
) -> Result<(), Error> {
    let t_open = Instant::now();
    let (sys, _keep) = load(common)?;
    let fmus = open_fmus(&sys)?;
    let open_s = t_open.elapsed().as_secs_f64();
    let mut p = plan(&sys, &fmus)?;
    for w in &p.warnings {
        eprintln!("warning: {w}");
    }
    let out = output.or(sys.output.clone());
    // The limit first: a bad one must not truncate an existing output file.
    let deadline = cosim::execution::deadline_after(timeout)?;
    let mut recording = out
        .as_deref()
        .map(cosim::observer::file_recorder)
        .transpose()?;
    let opts = RunOptions {
        deadline,
        log_sink: verbose.then(|| {
            cosim::fmu::LogSink(std::sync::Arc::new(|inst: &str, cat: &str, msg: &str| {
                eprintln!("[{inst}] {cat}: {msg}")
            }))
        }),
    };
    let terminal = std::io::stderr().is_terminal();
    let mut bar = Progress::new(terminal, progress && !terminal, sys.start, sys.stop);
    let mut observers: Vec<&mut dyn Observer> = vec![&mut bar];
    if let Some(w) = recording.as_mut() {
        observers.push(w.as_mut());
    }
    let o = p.run_with(&mut observers, &opts)?;
    let sim = o.time - sys.start;
    println!(
        "{}: t = {} s in {:.4} s wall ({:.4} s of it stepping; {:.0}x real time; opening the FMUs \
         took {:.3} s more), {}",
        common.system.display(),
        o.time,
        o.wall.as_secs_f64(),
        o.stepping.as_secs_f64(),
        sim / o.wall.as_secs_f64().max(1e-12),
        open_s,
        match &out {
            Some(p) => format!("{} rows -> {}", o.rows, p.display()),
            None => "nothing recorded (no --output)".to_owned(),
        }
    );
    for (n, c) in &o.counts {
        println!("{}", summary_line(n, c));
        if let Some((_, st)) = o.solvers.iter().find(|(m, _)| m == n) {
            println!("    Model Exchange, CVODE: {}", st.summary());
        }
    }
    if let Some(e) = &o.ended {
        println!("{}", ended_note(e));
    }
    match o.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

/// The note for a run that an instance ended (fmi2Discard with fmi2Terminated, or FMI 3.0's
/// terminateSimulation).
fn ended_note(e: &cosim::coupling::Ended) -> String {
    let mut note = format!(
        "note: instance \"{}\" ended the simulation at t = {} s (fmi2Discard with fmi2Terminated, or \
         fmi3DoStep's terminateSimulation{}); \
         the run ends there, every instance terminated",
        e.instance,
        e.time,
        if e.message.is_empty() {
            String::new()
        } else {
            format!(": {}", e.message)
        }
    );
    if !e.ahead.is_empty() {
        let ahead: Vec<String> = e
            .ahead
            .iter()
            .map(|(n, t)| format!("{n} (to t = {t} s)"))
            .collect();
        note.push_str(&format!(
            "; {} had stepped past it in that communication step, {}",
            ahead.join(", "),
            if e.last_row_mixed {
                "so the last row holds their values at those times"
            } else {
                "after the last row was recorded"
            }
        ));
    }
    if !e.behind.is_empty() {
        note.push_str(&format!(
            "; {} cannot take a shorter step (canHandleVariableCommunicationStepSize = false) and \
             stayed at the step's start",
            e.behind.join(", ")
        ));
    }
    note
}

/// `cosim sweep`: every combination of the `--vary` values, on `jobs` threads.
fn sweep(common: &Common, vary: &[String], out_dir: &Path, jobs: usize) -> Result<(), Error> {
    let (sys, _keep) = load(common)?;
    let variants = cosim::sweep::variants(vary)?;
    let t0 = Instant::now();
    let res = cosim::sweep::run(&sys, &variants, out_dir, jobs)?;
    let failed = res.iter().filter(|r| r.error.is_some()).count();
    println!(
        "{} runs on {jobs} threads in {:.3} s wall; {failed} failed; summary: {}",
        res.len(),
        t0.elapsed().as_secs_f64(),
        Path::new(&out_dir).join("summary.csv").display()
    );
    if failed > 0 {
        return Err(Error::System(format!(
            "{failed} of {} runs failed (see summary.csv)",
            res.len()
        )));
    }
    Ok(())
}

fn main() {
    let cli = Cli::parse();
    // A panic is a bug of the master: exit code 1 (the hook has printed its message).
    match std::panic::catch_unwind(|| run(cli)) {
        Ok(Ok(())) => {}
        Ok(Err(e)) => {
            eprintln!("cosim: error: {e}");
            std::process::exit(e.exit_code());
        }
        Err(_) => std::process::exit(1),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn progress_lines_name_the_percentage_and_the_times() {
        assert_eq!(
            progress_line(25, 12.5, 0.0, 50.0),
            "progress: 25 % (t = 12.5 s of 50 s)"
        );
        assert_eq!(
            progress_line(50, 2.0, 1.0, 3.0),
            "progress: 50 % (t = 2 s of 1 s to 3 s)"
        );
    }

    #[test]
    fn negative_values_parse_and_the_help_lists_the_exit_codes() {
        let cli = Cli::try_parse_from(["cosim", "run", "a.toml", "--step", "-0.01"]).unwrap();
        let Cmd::Run { common, .. } = cli.command else {
            panic!("not run")
        };
        assert_eq!(common.step, Some(-0.01));
        // clap's own test of a negative number does not take an exponent: hyphen values do.
        let cli = Cli::try_parse_from(["cosim", "run", "a.toml", "--tolerance", "-1e-6"]).unwrap();
        let Cmd::Run { common, .. } = cli.command else {
            panic!("not run")
        };
        assert_eq!(common.tolerance, Some(-1e-6));
        assert!(after_help().contains(cosim::EXIT_CODES));
    }
}
