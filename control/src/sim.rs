//! Closed loop of controller and plant without FMI, in the order of model §16: read the state,
//! compute the command, hold it over one RK4-sub-stepped plant step, advance the controller.

use crate::controller::{Command, Controller, Measurement};
use crate::params::{Algorithm, Gains, Mismatch, Nominal};
use crate::trajectory::{Reference, Trajectory};
use dynamics::{Input, Params, State};
use nalgebra::Vector3;

/// The two cases of the paper (model §13).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Case {
    /// Spiral climb, 50 s, from (2.5, 0.5, −5.5) ([`dynamics::CASE_1`]).
    Spiral,
    /// Vertical climb, 30 s, from (0.2, 0.2, −5.2) ([`dynamics::CASE_2`]).
    Vertical,
}

impl Case {
    /// Trajectory, initial position and duration.
    pub fn setup(self) -> (Trajectory, Vector3<f64>, f64) {
        let (trajectory, flight) = match self {
            Case::Spiral => (Trajectory::Spiral, dynamics::CASE_1),
            Case::Vertical => (Trajectory::Vertical, dynamics::CASE_2),
        };
        (trajectory, Vector3::from(flight.start), flight.duration)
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
    Vector3::from(dynamics::INITIAL_EULER)
}

/// A closed-loop scenario: plant, start, controller, reference and duration.
pub struct Scenario<'a> {
    /// Plant parameters (vehicle, environment, switches).
    pub plant: Params,
    /// Initial position, m.
    pub p0: Vector3<f64>,
    /// Initial Euler angles (roll, pitch, yaw), rad.
    pub euler0: Vector3<f64>,
    /// Which law.
    pub algorithm: Algorithm,
    /// Controller gains.
    pub gains: Gains,
    /// Which reference.
    pub trajectory: Trajectory,
    /// The external reference at time t (used with [`Trajectory::External`]).
    pub external: &'a dyn Fn(f64) -> Reference,
    /// Duration, s.
    pub stop: f64,
}

fn no_reference(_: f64) -> Reference {
    Reference::hold(Vector3::zeros(), 0.0)
}

impl Scenario<'static> {
    /// One of the paper's cases with the spec's defaults.
    pub fn case(case: Case, algorithm: Algorithm) -> Self {
        let (trajectory, p0, stop) = case.setup();
        Scenario {
            plant: Params::default(),
            p0,
            euler0: initial_euler(),
            algorithm,
            gains: Gains::default(),
            trajectory,
            external: &no_reference,
            stop,
        }
    }
}

/// Run a case with an algorithm at communication step `dt` (plant sub-steps of at most `max_step`).
pub fn run(case: Case, algorithm: Algorithm, dt: f64, max_step: f64) -> Vec<Sample> {
    simulate(&Scenario::case(case, algorithm), dt, max_step)
}

/// Run a scenario at communication step `dt` (plant sub-steps of at most `max_step`).
pub fn simulate(sc: &Scenario, dt: f64, max_step: f64) -> Vec<Sample> {
    let prm = &sc.plant;
    let nominal = Nominal::of(&prm.vehicle, &prm.env, Mismatch::spec());
    let mut ctl = Controller::new(sc.algorithm, sc.gains.clone(), nominal);
    let mut s = State::at_rest(sc.p0, sc.euler0);
    let n = (sc.stop / dt).round() as usize;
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
        let ext = (sc.external)(t);
        let cmd = ctl.track(&meas, sc.trajectory, &ext, t, if k < n { h } else { 0.0 });
        out.push(Sample { t, state: s, cmd });
        if k < n {
            let u = Input {
                thrust: cmd.thrust,
                torque: cmd.torque,
                ..Input::default()
            };
            s = dynamics::advance(prm, &s, &u, t, h, max_step);
        }
    }
    out
}
