//! **Gauss–Seidel, reversed**: Gauss–Seidel in the reverse of the order the instances are
//! declared in (the last instance first), whatever the system's `order`; initialization
//! propagates start values along the same reversed order. A run equals a Gauss–Seidel run of the
//! system with its instances listed in reverse (and that listing as its order).

use super::Scheme;
use crate::Error;
use crate::coupling::Exchange;

/// The reversed Gauss–Seidel scheme (see the module documentation).
#[derive(Debug, Clone, Default)]
pub struct GaussSeidelReverse {
    order: Vec<usize>,
}

impl GaussSeidelReverse {
    fn reversed(&mut self, n: usize) -> &[usize] {
        if self.order.len() != n {
            self.order = (0..n).rev().collect();
        }
        &self.order
    }
}

impl Scheme for GaussSeidelReverse {
    fn initialize(&mut self, x: &mut Exchange<'_>, start: f64) -> Result<(), Error> {
        let order = self.reversed(x.instances());
        x.initialize_along(order, start)
    }

    fn step(&mut self, x: &mut Exchange<'_>, t: f64, h: f64) -> Result<(), Error> {
        x.apply_tables(t, true)?;
        for &k in self.reversed(x.instances()) {
            x.feed(k)?;
            x.advance(k, t, h)?;
        }
        Ok(())
    }
}
