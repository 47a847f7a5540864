//! **Gauss–Seidel**: instances step one after another in a fixed order (the system's `order`, or
//! the master's topological order of the connections, see [`crate::plan::gauss_seidel_order`]);
//! before its step an instance takes the latest outputs of the others. A connection from an
//! instance earlier in the order carries no delay; one from a later instance carries one step.
//! Initialization is the shared one, along the same order.

use super::Scheme;
use crate::Error;
use crate::coupling::Exchange;

/// The Gauss–Seidel scheme (see the module documentation).
#[derive(Debug, Clone, Copy, Default)]
pub struct GaussSeidel;

impl Scheme for GaussSeidel {
    fn step(&mut self, x: &mut Exchange<'_>, t: f64, h: f64) -> Result<(), Error> {
        x.apply_tables(t, true)?;
        for &k in x.order() {
            x.feed(k)?;
            x.advance(k, t, h)?;
        }
        Ok(())
    }
}
