//! Controllers of the coaxial HAUV (model §9–12), pure Rust, no FMI.
//!
//! The control laws, their gains with defaults and sources, and their deviations from the
//! reconstructed spec are written out in [`docs/model.md`](../../docs/model.md) (the path is
//! relative to this file; the document is `docs/model.md` at the repository's root). A comment that
//! cites "model §n" means section n of that document.
//!
//! - [`Algorithm::Proposed`]: disturbance-observer-enhanced adaptive terminal sliding-mode position
//!   loop with learning-rate gains, and a quaternion feedforward PD attitude loop with its own
//!   disturbance observer and learning-rate P gain;
//! - [`Algorithm::NoObserver`]: the same laws with the observer estimates removed;
//! - [`Algorithm::Baseline`]: the PID–PD comparison controller.
//!
//! Each works on the controller's nominal model ([`Nominal`]: the plant's structure with the spec's
//! mismatch of added mass, damping and volume). [`sim`] closes the loop with the `dynamics` plant.
#![forbid(unsafe_code)]

pub mod controller;
pub mod interface;
pub mod laws;
pub mod params;
pub mod scenarios;
pub mod sim;
pub mod trajectory;

pub use controller::{
    Command, Controller, Decomposition, Measurement, decompose, learning_rate, quat_conj, quat_mul,
    sig_gamma,
};
pub use params::{
    ATTITUDE_FILTER, Algorithm, AttitudeFilter, GAINS, Gains, MISMATCH, Mismatch, Nominal, validate,
};
pub use trajectory::{Reference, SHAPER, Shaper, ShaperGains, Trajectory};
