//! The coupling schemes: one [`Scheme`] per file in this folder, chosen by name from
//! [`REGISTRY`].
//!
//! A scheme decides what is stepped in which order and when values move; the bookkeeping every
//! scheme shares (the value transfers, the table-driven inputs, the end of the simulation by an
//! instance) is in [`crate::coupling::Exchange`], through which a scheme does all of it.
//!
//! The registry is the only list of schemes: the system files (`algorithm = "..."` in TOML, a
//! `CouplingScheme` annotation in an SSP, see [`crate::ssp::ANNOTATION_TYPE`]), the CLI (`cosim run --algorithm NAME`, `cosim algorithms`) and the
//! Python package (`algorithm="..."`, `hauv_cosim.algorithms()`) all look names up here, so a new
//! scheme is one file here, its `mod` line and one entry in [`REGISTRY`]; nothing else lists them
//! (the tests read the registry).

mod gauss_seidel;
mod gauss_seidel_reverse;
mod jacobi;

pub use jacobi::Jacobi;

use crate::Error;
use crate::coupling::Exchange;

/// A coupling scheme: how the instances of a system are initialized and stepped together.
///
/// The contract: [`Scheme::step`] brings every instance from `t` to `t + h` (through
/// [`Exchange::advance`], which shortens the step when an instance ended the simulation), and sets
/// the table-driven inputs before the instances step ([`Exchange::apply_tables`]). The default
/// [`Scheme::initialize`] propagates start values along the system's Gauss–Seidel order.
pub trait Scheme: std::fmt::Debug {
    /// Initialization at `start` (see [`Exchange::initialize_along`]).
    fn initialize(&mut self, x: &mut Exchange<'_>, start: f64) -> Result<(), Error> {
        let order = x.order();
        x.initialize_along(order, start)
    }

    /// One communication step of every instance from `t` to `t + h`.
    fn step(&mut self, x: &mut Exchange<'_>, t: f64, h: f64) -> Result<(), Error>;
}

/// A registered scheme: its name (as the system files, the CLI and Python spell it), what it
/// does in one line, and how to make one for a run.
#[derive(Debug)]
pub struct Entry {
    /// The name, e.g. `gauss-seidel`.
    pub name: &'static str,
    /// One line for listings (`cosim algorithms`).
    pub description: &'static str,
    /// A fresh scheme for one run.
    pub new: fn() -> Box<dyn Scheme>,
}

/// Every coupling scheme, by name. The first is the default of a system that names none.
pub static REGISTRY: &[Entry] = &[
    Entry {
        name: "gauss-seidel",
        description: "instances step one after another in the Gauss-Seidel order, each from the latest outputs",
        new: || Box::new(gauss_seidel::GaussSeidel),
    },
    Entry {
        name: "jacobi",
        description: "every output is read, then every input set, then every instance steps (one step of delay)",
        new: || Box::new(Jacobi),
    },
    Entry {
        name: "gauss-seidel-reverse",
        description: "Gauss-Seidel in the reverse of the order the instances are declared in",
        new: || Box::new(gauss_seidel_reverse::GaussSeidelReverse::default()),
    },
];

/// The names of the registered schemes, in the registry's order.
pub fn names() -> impl Iterator<Item = &'static str> {
    REGISTRY.iter().map(|e| e.name)
}

/// The registered scheme called `name`; an unknown name is an error that lists the registered
/// ones.
pub fn lookup(name: &str) -> Result<&'static Entry, Error> {
    REGISTRY.iter().find(|e| e.name == name).ok_or_else(|| {
        Error::System(format!(
            "unknown coupling scheme \"{name}\"; the registered schemes are {}",
            names().collect::<Vec<_>>().join(", ")
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_is_registered_once_and_the_default_is_first() {
        let mut seen: Vec<&str> = names().collect();
        let n = seen.len();
        seen.sort_unstable();
        seen.dedup();
        assert_eq!(seen.len(), n, "a name registered twice");
        assert_eq!(
            REGISTRY[0].name,
            system_description::system::DEFAULT_ALGORITHM
        );
        for e in REGISTRY {
            assert!(std::ptr::eq(lookup(e.name).unwrap(), e));
            assert!(!e.description.is_empty() && !e.description.contains('\n'));
        }
    }

    #[test]
    fn an_unknown_name_is_an_error_that_lists_the_registered_ones() {
        let e = lookup("sequential").unwrap_err();
        let listed = names().collect::<Vec<_>>().join(", ");
        assert_eq!(
            e.to_string(),
            format!("unknown coupling scheme \"sequential\"; the registered schemes are {listed}")
        );
        assert!(listed.starts_with("gauss-seidel, jacobi"), "{listed}");
        assert_eq!(e.exit_code(), 2);
    }
}
