//! The time grid: integer ticks, never an accumulated float.

use crate::Error;

/// The integer time base: start and step in nanoseconds, and the number of steps. Like libcosim, the
/// master counts time in whole nanoseconds, so that masters stepping the same FMUs pass bit-identical
/// communication points.
pub fn ticks(start: f64, step: f64, stop: f64) -> Result<(i64, i64, u64), Error> {
    let whole_ns = |x: f64, what: &str| -> Result<i64, Error> {
        let ns = (x * 1e9).round();
        if (x * 1e9 - ns).abs() > 1e-6 || ns.abs() > 9.0e18 {
            return Err(Error::System(format!(
                "{what} = {x} s is not a whole number of nanoseconds"
            )));
        }
        Ok(ns as i64)
    };
    let (start_ns, step_ns, stop_ns) = (
        whole_ns(start, "start")?,
        whole_ns(step, "step")?,
        whole_ns(stop, "stop")?,
    );
    if step_ns <= 0 {
        return Err(Error::System(format!(
            "step = {step} s must be at least 1 ns"
        )));
    }
    let span = stop_ns - start_ns;
    if span < 0 || span % step_ns != 0 {
        return Err(Error::System(format!(
            "stop - start = {} s is not a whole number of steps of {step} s",
            stop - start
        )));
    }
    Ok((start_ns, step_ns, (span / step_ns) as u64))
}

/// The communication point of tick `n`: (start + n·step) in nanoseconds, as seconds. The step passed
/// to fmi2DoStep is `tick_time(n + 1) - tick_time(n)`.
pub fn tick_time(start_ns: i64, step_ns: i64, n: u64) -> f64 {
    (start_ns + n as i64 * step_ns) as f64 / 1e9
}

/// The communication points of a run.
#[derive(Debug, Clone, Copy)]
pub struct Grid {
    /// Start, ns.
    pub start_ns: i64,
    /// Step, ns.
    pub step_ns: i64,
    /// Number of steps.
    pub steps: u64,
}

impl Grid {
    /// The grid from `start` to `stop` in steps of `step` (seconds).
    pub fn new(start: f64, step: f64, stop: f64) -> Result<Grid, Error> {
        let (start_ns, step_ns, steps) = ticks(start, step, stop)?;
        Ok(Grid {
            start_ns,
            step_ns,
            steps,
        })
    }
    /// The time of tick `n`.
    pub fn time(&self, n: u64) -> f64 {
        tick_time(self.start_ns, self.step_ns, n)
    }
}
