//! The time grid: communication points computed from a step count, never an accumulated float.
//!
//! - When start, step and stop are whole nanoseconds (every step this project's systems use), time
//!   is an integer tick as in libcosim: t_n = (start_ns + n·step_ns) / 1e9, so that masters
//!   stepping the same FMUs pass bit-identical communication points.
//! - Otherwise (a step of 1/30 s, as Simulink exports write it): t_n = start + n·step, one
//!   multiplication and one addition from the exact count n, so no error accumulates.
//! - The step passed to fmi2DoStep is t_{n+1} − t_n. When stop − start is not a whole number of
//!   steps, the last step is shorter and ends exactly at stop (as fmpy and OMSimulator do); a
//!   remainder under 1e-9 of a step counts as none.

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
    /// Start, step and stop in nanoseconds, when all three are whole nanoseconds.
    ns: Option<(i64, i64, i64)>,
}

/// `x` in whole nanoseconds, if it is one (to 1e-6 ns) and fits.
fn whole_ns(x: f64) -> Option<i64> {
    let ns = (x * 1e9).round();
    ((x * 1e9 - ns).abs() <= 1e-6 && ns.abs() <= 9.0e18).then_some(ns as i64)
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
        let too_many = || {
            Error::System(format!(
                "{start} s to {stop} s in steps of {step} s is more than 2^53 steps"
            ))
        };
        if let (Some(s0), Some(h), Some(s1)) = (whole_ns(start), whole_ns(step), whole_ns(stop))
            && h > 0
        {
            let span = s1 - s0;
            let steps = (span / h) as u64 + u64::from(span % h != 0);
            if steps > MAX_STEPS {
                return Err(too_many());
            }
            return Ok(Grid {
                start,
                step,
                stop,
                steps,
                ns: Some((s0, h, s1)),
            });
        }
        let r = (stop - start) / step;
        if r.is_nan() || r > MAX_STEPS as f64 {
            return Err(too_many());
        }
        let k = r.round();
        let steps = if (r - k).abs() <= 1e-9 * k.max(1.0) {
            k
        } else {
            r.ceil()
        } as u64;
        Ok(Grid {
            start,
            step,
            stop,
            steps,
            ns: None,
        })
    }

    /// The time of point `n` (0 ..= steps); point `steps` is `stop`.
    pub fn time(&self, n: u64) -> f64 {
        match self.ns {
            Some((s0, h, _)) if n < self.steps => (s0 + n as i64 * h) as f64 / 1e9,
            Some((_, _, s1)) => s1 as f64 / 1e9,
            None if n < self.steps => self.start + n as f64 * self.step,
            None => self.stop,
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
    }
}
