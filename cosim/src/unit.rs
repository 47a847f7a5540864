//! [`Unit`]: an instance of a system as the run loop holds it, Co-Simulation (FMI 2.0 or 3.0) or
//! Model Exchange.

use crate::Error;
use crate::fmi3::Instance3;
use crate::fmu::{Counts, Instance};
use crate::me::SolverStats;
use crate::slave::Slave;

/// One instance of a system: an FMU instance that steps itself (Co-Simulation) or one the master
/// integrates (Model Exchange, cargo feature `me`).
// A run holds a few units, so the variants' sizes do not matter; the FMI 3.0 instance, which
// copies its larger function tables, is boxed all the same.
#[allow(clippy::large_enum_variant)]
pub enum Unit {
    /// A Co-Simulation instance.
    Cs(Instance),
    /// A Co-Simulation instance of an FMI 3.0 FMU.
    Cs3(Box<Instance3>),
    /// A Model Exchange instance with its integrator.
    #[cfg(feature = "me")]
    Me(Box<crate::me::MeInstance>),
}

impl Unit {
    /// The instance's FMI call counts.
    pub fn counts(&self) -> Counts {
        match self {
            Unit::Cs(i) => i.counts,
            Unit::Cs3(i) => i.counts,
            #[cfg(feature = "me")]
            Unit::Me(m) => m.instance().counts,
        }
    }
    /// What the integration of a Model Exchange instance cost; `None` for Co-Simulation.
    pub fn solver_stats(&self) -> Option<SolverStats> {
        match self {
            Unit::Cs(_) | Unit::Cs3(_) => None,
            #[cfg(feature = "me")]
            Unit::Me(m) => Some(m.stats()),
        }
    }
}

macro_rules! each {
    ($self:ident, $u:ident => $e:expr) => {
        match $self {
            Unit::Cs($u) => $e,
            Unit::Cs3($u) => $e,
            #[cfg(feature = "me")]
            Unit::Me($u) => $e,
        }
    };
}

impl Slave for Unit {
    fn name(&self) -> &str {
        each!(self, u => Slave::name(u))
    }
    fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), Error> {
        each!(self, u => Slave::setup_experiment(u, tolerance, start, stop))
    }
    fn enter_initialization_mode(&mut self) -> Result<(), Error> {
        each!(self, u => Slave::enter_initialization_mode(u))
    }
    fn exit_initialization_mode(&mut self) -> Result<(), Error> {
        each!(self, u => Slave::exit_initialization_mode(u))
    }
    fn can_vary_step(&self) -> bool {
        each!(self, u => Slave::can_vary_step(u))
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), Error> {
        each!(self, u => Slave::do_step(u, t, h))
    }
    fn terminate(&mut self) -> Result<(), Error> {
        each!(self, u => Slave::terminate(u))
    }
    fn get_real(&mut self, vr: &[u32], out: &mut [f64]) -> Result<(), Error> {
        each!(self, u => Slave::get_real(u, vr, out))
    }
    fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<(), Error> {
        each!(self, u => Slave::set_real(u, vr, values))
    }
    fn get_integer(&mut self, vr: &[u32], out: &mut [i32]) -> Result<(), Error> {
        each!(self, u => Slave::get_integer(u, vr, out))
    }
    fn set_integer(&mut self, vr: &[u32], values: &[i32]) -> Result<(), Error> {
        each!(self, u => Slave::set_integer(u, vr, values))
    }
    fn get_boolean(&mut self, vr: &[u32], out: &mut [i32]) -> Result<(), Error> {
        each!(self, u => Slave::get_boolean(u, vr, out))
    }
    fn set_boolean(&mut self, vr: &[u32], values: &[i32]) -> Result<(), Error> {
        each!(self, u => Slave::set_boolean(u, vr, values))
    }
    fn get_string(&mut self, vr: u32) -> Result<String, Error> {
        each!(self, u => Slave::get_string(u, vr))
    }
    fn set_string(&mut self, vr: u32, value: &str) -> Result<(), Error> {
        each!(self, u => Slave::set_string(u, vr, value))
    }
}
