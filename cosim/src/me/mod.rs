//! Model Exchange instances as slaves: the master integrates an FMU's continuous states between
//! communication points with SUNDIALS' CVODE, handles its state events (roots of the event
//! indicators), time events and step events, and looks to the coupling algorithms like any
//! Co-Simulation slave.
//!
//! Over a communication step from t to t + h the inputs hold the values set before the step (as a
//! Co-Simulation FMU holds them, FMI 2.0 section 4.1: no input extrapolation). An input or
//! parameter set to a new value is an external event (FMI 2.0 section 3.1): the instance goes into
//! event mode to take it, runs the event iteration at the start of the step and restarts the
//! integrator there; a value set again unchanged is none, and a step without a change continues
//! the integration.
//!
//! Events: at a root of an event indicator (CVODE's root finding on fmi2GetEventIndicators), at
//! the FMU's next time event (a stop time of the integrator, so hit exactly) and when
//! fmi2CompletedIntegratorStep asks for one, the instance enters event mode and calls
//! fmi2NewDiscreteStates until it needs no more, reads the states again when they changed, and
//! restarts the integrator. terminateSimulation ends the run at that time, as a Co-Simulation
//! FMU's fmi2Discard with fmi2Terminated does.
//!
//! The options and statistics are here in every build; the instance and the integrator need the
//! cargo feature `me` (SUNDIALS' CVODE, from Debian's libsundials-dev).

#[cfg(feature = "me")]
mod cvode;
#[cfg(feature = "me")]
mod instance;

#[cfg(feature = "me")]
pub use instance::MeInstance;

use crate::Error;

/// The integration method of a Model Exchange instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// CVODE's BDF (orders 1–5) with Newton iterations and a dense linear solver: for stiff
    /// systems. The Jacobian comes from the FMU's directional derivatives when it provides them.
    Bdf,
    /// CVODE's Adams-Moulton (orders 1–12) with fixed-point iterations: non-stiff, no Jacobian.
    Adams,
}

/// Where BDF's Jacobian comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JacobianSource {
    /// The FMU's directional derivatives when it provides them, else finite differences.
    Auto,
    /// fmi2GetDirectionalDerivative, one column per state (an error if the FMU does not provide it).
    Directional,
    /// CVODE's difference quotients of the right-hand side.
    FiniteDifferences,
}

/// How a Model Exchange instance is integrated (a system file's `[instance.solver]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverOptions {
    /// The method.
    pub method: Method,
    /// Relative tolerance of the local error test.
    pub rtol: f64,
    /// Absolute tolerance, scaled by each state's nominal value.
    pub atol: f64,
    /// The largest internal step, if bounded.
    pub max_step: Option<f64>,
    /// BDF's Jacobian.
    pub jacobian: JacobianSource,
}

impl Default for SolverOptions {
    /// BDF, rtol 1e-6, atol 1e-8 (relative to the nominals), no bound on the step, the
    /// Jacobian from directional derivatives where the FMU provides them.
    fn default() -> Self {
        SolverOptions {
            method: Method::Bdf,
            rtol: 1e-6,
            atol: 1e-8,
            max_step: None,
            jacobian: JacobianSource::Auto,
        }
    }
}

impl SolverOptions {
    /// The options of a system file's solver table, checked.
    pub fn from_spec(spec: &system_description::SolverSpec) -> Result<SolverOptions, Error> {
        let d = SolverOptions::default();
        let method = match spec.method.as_deref() {
            None | Some("bdf") => Method::Bdf,
            Some("adams") => Method::Adams,
            Some(other) => {
                return Err(Error::System(format!(
                    "solver method \"{other}\" is not one of: bdf (CVODE's BDF, for stiff \
                     systems), adams (CVODE's Adams-Moulton)"
                )));
            }
        };
        let jacobian = match spec.jacobian.as_deref() {
            None | Some("auto") => JacobianSource::Auto,
            Some("directional") => JacobianSource::Directional,
            Some("finite-differences") => JacobianSource::FiniteDifferences,
            Some(other) => {
                return Err(Error::System(format!(
                    "solver jacobian \"{other}\" is not one of: auto, directional, \
                     finite-differences"
                )));
            }
        };
        Ok(SolverOptions {
            method,
            rtol: spec.rtol.unwrap_or(d.rtol),
            atol: spec.atol.unwrap_or(d.atol),
            max_step: spec.max_step,
            jacobian,
        })
    }

    /// The method's name in system files.
    pub fn method_name(&self) -> &'static str {
        match self.method {
            Method::Bdf => "bdf",
            Method::Adams => "adams",
        }
    }
}

/// What an integration cost, summed over a run (the run summary prints it).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SolverStats {
    /// Internal steps taken.
    pub steps: u64,
    /// Steps rejected (failed error tests and corrector convergence failures).
    pub rejected: u64,
    /// Right-hand-side evaluations by the method (fmi2GetDerivatives calls of its own).
    pub rhs: u64,
    /// Jacobian evaluations (BDF).
    pub jacobians: u64,
    /// Right-hand-side evaluations for difference-quotient Jacobians.
    pub rhs_for_jacobian: u64,
    /// Evaluations of the event indicators by the root finding.
    pub root_evaluations: u64,
    /// fmi2GetDirectionalDerivative calls.
    pub directional_derivatives: u64,
    /// State events (roots of an event indicator).
    pub state_events: u64,
    /// Time events.
    pub time_events: u64,
    /// Step events (fmi2CompletedIntegratorStep asked for event mode).
    pub step_events: u64,
    /// Starts of the integrator: the first, and one after every event and input change.
    pub starts: u64,
}

impl SolverStats {
    /// One line for the run summary.
    pub fn summary(&self) -> String {
        format!(
            "{} steps ({} rejected), {} RHS, {} Jacobians ({} RHS for them, {} directional \
             derivatives), {} state / {} time / {} step events, {} starts",
            self.steps,
            self.rejected,
            self.rhs,
            self.jacobians,
            self.rhs_for_jacobian,
            self.directional_derivatives,
            self.state_events,
            self.time_events,
            self.step_events,
            self.starts
        )
    }
}

/// The error of a system that asks for a Model Exchange instance of a master built without them.
pub fn unavailable(instance: &str) -> Error {
    Error::System(format!(
        "instance \"{instance}\" is to be a Model Exchange instance, but this build of the master \
         has no Model Exchange (cargo feature `me`, which needs SUNDIALS' CVODE)"
    ))
}
