//! **Jacobi**: at t_n every connected output is read first, then every input is set, then every
//! instance steps to t_{n+1}. Every connection carries a one-step delay, whatever the order of the
//! instances and whether an FMU has direct feedthrough (what libcosim's fixed-step algorithm and
//! OMSimulator do). Initialization is the shared one (start values along the Gauss–Seidel order).

use super::Scheme;
use crate::Error;
use crate::coupling::Exchange;

/// The Jacobi scheme (see the module documentation).
#[derive(Debug, Clone, Copy, Default)]
pub struct Jacobi;

impl Scheme for Jacobi {
    fn step(&mut self, x: &mut Exchange<'_>, t: f64, h: f64) -> Result<(), Error> {
        // Every output at t first, then every input (tables included): no value set in this step
        // can reach another instance through a feedthrough output before everyone stepped.
        x.read_outputs()?;
        x.apply_tables(t, true)?;
        x.write_inputs()?;
        for k in 0..x.instances() {
            x.advance(k, t, h)?;
        }
        Ok(())
    }
}
