//! Closed loop of controller and plant without FMI, in the order of spec §16: read the state,
//! compute the command, hold it over one RK4-sub-stepped plant step, advance the controller.

use crate::controller::{Command, Controller, Measurement};
use crate::params::{Algorithm, Gains, Mismatch, Nominal};
use crate::trajectory::Trajectory;
use dynamics::{Input, Params, State};
use nalgebra::Vector3;

/// The two cases of the paper (spec §13).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Case {
    /// Spiral climb, 50 s, from (2.5, 0.5, −5.5).
    Spiral,
    /// Vertical climb, 30 s, from (0.2, 0.2, −5.2).
    Vertical,
}

impl Case {
    /// Trajectory, initial position and duration.
    pub fn setup(self) -> (Trajectory, Vector3<f64>, f64) {
        match self {
            Case::Spiral => (Trajectory::Spiral, Vector3::new(2.5, 0.5, -5.5), 50.0),
            Case::Vertical => (Trajectory::Vertical, Vector3::new(0.2, 0.2, -5.2), 30.0),
        }
    }
}

/// One logged sample.
#[derive(Debug, Clone, Copy)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// Plant state at t.
    pub state: State,
    /// Command computed at t (held over [t, t + dt]).
    pub cmd: Command,
}

/// The spec's initial attitude (5°, 5°, 10°).
pub fn initial_euler() -> Vector3<f64> {
    Vector3::new(5f64.to_radians(), 5f64.to_radians(), 10f64.to_radians())
}

/// Run a case with an algorithm at communication step `dt` (plant sub-steps of at most `max_step`).
pub fn run(case: Case, algorithm: Algorithm, dt: f64, max_step: f64) -> Vec<Sample> {
    let prm = Params::default();
    let (traj, p0, stop) = case.setup();
    let nominal = Nominal::of(&prm.vehicle, &prm.env, Mismatch::SPEC);
    let mut ctl = Controller::new(algorithm, Gains::default(), nominal);
    let mut s = State::at_rest(p0, initial_euler());
    let n = (stop / dt).round() as usize;
    // Time in whole nanoseconds, as the master (and libcosim) count it, so that every runner passes
    // bit-identical times to the same code.
    let step_ns = (dt * 1e9).round() as i64;
    let mut out = Vec::with_capacity(n + 1);
    for k in 0..=n {
        let t = (k as i64 * step_ns) as f64 / 1e9;
        // The step is the difference of the tick times, as the master and libcosim pass it.
        let h = ((k as i64 + 1) * step_ns) as f64 / 1e9 - t;
        let meas = Measurement {
            p: s.p,
            v: s.inertial_velocity(),
            q: s.q,
            w: s.w,
        };
        let rf = traj.at(t, (Vector3::zeros(), 0.0));
        let cmd = ctl.step(&meas, &rf, t, if k < n { h } else { 0.0 });
        out.push(Sample { t, state: s, cmd });
        if k < n {
            let u = Input {
                thrust: cmd.thrust,
                torque: cmd.torque,
            };
            s = dynamics::advance(&prm, &s, &u, t, h, max_step);
        }
    }
    out
}
