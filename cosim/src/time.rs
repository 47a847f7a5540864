//! The time grid: communication points computed from a step count, never an accumulated float.
//!
//! - When start and step are whole nanoseconds (every step this project's systems use), time is an
//!   integer tick as in libcosim: t_n = (start_ns + n·step_ns) / 1e9, so that masters stepping the
//!   same FMUs pass bit-identical communication points; the stop time only ends the grid.
//! - Otherwise (a step of 1/30 s, as Simulink exports write it): t_n = start + n·step, one
//!   multiplication and one addition from the exact count n, so no error accumulates.
//! - The step passed to fmi2DoStep is t_{n+1} − t_n. When stop − start is not a whole number of
//!   steps, the last step is shorter and ends exactly at stop (FMUs must then declare
//!   canHandleVariableCommunicationStepSize; the plan checks it); a remainder under 1e-9 of a step
//!   counts as none.

use crate::Error;

/// The communication points of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// Start time, s.
    pub start: f64,
    /// Step, s.
    pub step: f64,
    /// Stop time, s (the time of the last point).
    pub stop: f64,
    /// Number of steps (the last one may be shorter).
    pub steps: u64,
    /// Whether the last step is shorter than `step`.
    pub short_last: bool,
    /// Start and step in nanoseconds, when both are whole nanoseconds.
    ns: Option<(i64, i64)>,
}

/// `x` in whole nanoseconds, if it is one (to 1e-12 relative, or 1e-6 ns) and fits.
fn whole_ns(x: f64) -> Option<i64> {
    let ns = (x * 1e9).round();
    let off = (x * 1e9 - ns).abs();
    (off <= 1e-6_f64.max(1e-12 * ns.abs()) && ns.abs() <= 9.0e18).then_some(ns as i64)
}

/// The largest step count the grid accepts (n·step is exact in a double up to 2^53).
const MAX_STEPS: u64 = 1 << 53;

impl Grid {
    /// The grid from `start` to `stop` in steps of `step` (seconds): any positive, finite step.
    pub fn new(start: f64, step: f64, stop: f64) -> Result<Grid, Error> {
        if !(step.is_finite() && step > 0.0) {
            return Err(Error::System(format!("step = {step} s must be positive")));
        }
        if !(start.is_finite() && stop.is_finite() && stop >= start) {
            return Err(Error::System(format!(
                "stop = {stop} s must be a finite time at or after start = {start} s"
            )));
        }
        let ns = match (whole_ns(start), whole_ns(step)) {
            (Some(s0), Some(h)) if h > 0 => Some((s0, h)),
            _ => None,
        };
        // Full steps: the stop's own ticks when it is whole nanoseconds too, else its ratio.
        let (full, remainder) = match (ns, whole_ns(stop)) {
            (Some((s0, h)), Some(s1)) => {
                let span = s1 - s0;
                ((span / h) as f64, if span % h == 0 { 0.0 } else { 1.0 })
            }
            _ => {
                let r = (stop - start) / step;
                let k = r.round();
                // A remainder below 1e-9 of a step (or the division's round-off) is none.
                if (r - k).abs() <= 1e-9_f64.max(4.0 * f64::EPSILON * k) {
                    (k, 0.0)
                } else {
                    (r.floor(), r - r.floor())
                }
            }
        };
        if full.is_nan() || full + 1.0 > MAX_STEPS as f64 {
            return Err(Error::System(format!(
                "{start} s to {stop} s in steps of {step} s is more than 2^53 steps"
            )));
        }
        let short_last = remainder > 0.0;
        Ok(Grid {
            start,
            step,
            stop,
            steps: full as u64 + u64::from(short_last),
            short_last,
            ns,
        })
    }

    /// The time of point `n` (0 ..= steps): the start, the grid's points, and `stop` last.
    pub fn time(&self, n: u64) -> f64 {
        let on_grid = n < self.steps || (n == self.steps && !self.short_last);
        match self.ns {
            Some((s0, h)) if on_grid => (s0 + n as i64 * h) as f64 / 1e9,
            None if on_grid => self.start + n as f64 * self.step,
            _ => self.stop,
        }
    }

    /// Whether the points are integer nanosecond ticks (libcosim's convention).
    pub fn is_nanosecond_grid(&self) -> bool {
        self.ns.is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn whole_nanosecond_steps_are_integer_ticks_as_in_libcosim() {
        let g = Grid::new(0.0, 0.002, 50.0).unwrap();
        assert!(g.is_nanosecond_grid());
        assert_eq!(g.steps, 25_000);
        // t_n = n·2e6 ns / 1e9, not n·0.002 (which differ in the last bits for some n).
        for n in [1u64, 3, 7, 12_345, 24_999, 25_000] {
            assert_eq!(g.time(n), (n as i64 * 2_000_000) as f64 / 1e9, "n = {n}");
        }
        assert_eq!(g.time(25_000), 50.0);
    }

    #[test]
    fn a_step_of_a_thirtieth_of_a_second_is_accepted_and_does_not_accumulate() {
        let h = 1.0 / 30.0;
        let g = Grid::new(0.0, h, 1.0).unwrap();
        assert!(!g.is_nanosecond_grid());
        assert_eq!(g.steps, 30);
        for n in 0..30 {
            assert_eq!(g.time(n), n as f64 * h, "n = {n}");
        }
        assert_eq!(g.time(30), 1.0, "the last point is the stop time exactly");
        // 3000 steps: the points are n·h, which an accumulated sum is not.
        let g = Grid::new(0.0, h, 100.0).unwrap();
        assert_eq!(g.steps, 3000);
        let mut acc = 0.0;
        for _ in 0..2999 {
            acc += h;
        }
        assert_eq!(g.time(2999), 2999.0 * h);
        assert_ne!(acc, g.time(2999), "accumulating would drift");
        assert_eq!(g.time(3000), 100.0);
    }

    #[test]
    fn a_stop_between_two_points_ends_with_a_shorter_step() {
        // Whole nanoseconds: ticks, then the stop.
        let g = Grid::new(0.0, 0.1, 0.35).unwrap();
        assert!(g.is_nanosecond_grid());
        assert_eq!(g.steps, 4);
        assert_eq!(g.time(3), 0.3);
        assert_eq!(g.time(4), 0.35);
        // Not whole nanoseconds.
        let g = Grid::new(0.0, 1.0 / 30.0, 0.1001).unwrap();
        assert_eq!(g.steps, 4);
        assert_eq!(g.time(3), 3.0 / 30.0);
        assert_eq!(g.time(4), 0.1001);
        // A remainder of round-off is not an extra step; on the nanosecond grid the last point is
        // the stop's tick.
        let g = Grid::new(0.0, 0.1, 0.1 * 3.0).unwrap();
        assert_eq!((g.steps, g.time(3)), (3, 0.3));
        let g = Grid::new(0.0, 1.0 / 3.0, 1.0 / 3.0 * 3.0).unwrap();
        assert_eq!((g.steps, g.time(3)), (3, 1.0));
    }

    #[test]
    fn bad_grids_are_refused_with_the_reason() {
        for (start, step, stop, why) in [
            (0.0, 0.0, 1.0, "must be positive"),
            (0.0, -0.1, 1.0, "must be positive"),
            (0.0, f64::NAN, 1.0, "must be positive"),
            (1.0, 0.1, 0.5, "at or after start"),
            (0.0, 0.1, f64::INFINITY, "at or after start"),
            (0.0, 1e-300, 1.0, "more than 2^53 steps"),
        ] {
            let e = Grid::new(start, step, stop).unwrap_err().to_string();
            assert!(e.contains(why), "{start} {step} {stop}: {e}");
        }
        let g = Grid::new(2.0, 0.5, 2.0).unwrap();
        assert_eq!((g.steps, g.time(0)), (0, 2.0));
        // A stop just after the start: one short step, the first point is the start; a stop
        // within 1e-9 of a step of the start is no step at all.
        let g = Grid::new(0.0, 0.002, 1e-5).unwrap();
        assert_eq!((g.steps, g.time(0), g.time(1)), (1, 0.0, 1e-5));
        let g = Grid::new(0.0, 0.002, 1e-12).unwrap();
        assert_eq!((g.steps, g.time(0)), (0, 0.0));
    }

    #[test]
    fn a_stop_off_the_nanosecond_grid_keeps_the_ticks_of_every_other_point() {
        // 16.01 · 1e9 is 16010000000.000002: still whole nanoseconds.
        let g = Grid::new(0.0, 0.002, 16.01).unwrap();
        assert!(g.is_nanosecond_grid());
        assert_eq!((g.steps, g.short_last), (8005, false));
        assert_eq!(g.time(9), 0.018);
        assert_eq!(g.time(8005), 16.01);
        // A stop that is not whole nanoseconds moves only the last point.
        let stop = 1.0 / 3.0;
        let g = Grid::new(0.0, 0.1, stop).unwrap();
        assert!(g.is_nanosecond_grid());
        assert_eq!((g.steps, g.short_last), (4, true));
        assert_eq!(g.time(3), 0.3, "a tick, not 3 · 0.1");
        assert_eq!(g.time(4), stop);
    }
}
