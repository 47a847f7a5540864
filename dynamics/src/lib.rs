//! Physics of the coaxial hybrid aerial–underwater vehicle (HAUV), after Lu et al., Applied Sciences
//! 2025, 15(2), 703, as reconstructed by the project (its account: `docs/model.md`).
//!
//! The equations this crate implements, its parameters with their defaults and sources, and its
//! deviations from the reconstruction are written out in [`docs/model.md`](../../docs/model.md)
//! (the path is relative to this file; the document is `docs/model.md` at the repository's root).
//! A comment that cites "model §n" means section n of that document.
//!
//! Pure Rust, no FMI: a 6-DOF rigid body in quaternions whose added mass, damping and buoyancy switch
//! smoothly across the water surface with λ(z) (§4), loaded by thrust and torques (§6), sea wind on
//! the dry part, current and Airy waves (Morison) on the wetted part, and a seeded lumped uncertainty
//! (§7). [`plant::derivative`] is the pure right-hand side; [`plant::advance`] integrates it with
//! fixed-step RK4 sub-steps (§13).
//!
//! Conventions ([`kinematics`]): {E} z up, origin on the calm surface; {B} at the CG, z_b towards the
//! rotors; quaternion scalar first, body → inertial; ZYX Euler angles. SI units throughout.
#![forbid(unsafe_code)]

#[doc(hidden)]
pub mod by_name;
pub mod dual;
pub mod environment;
pub mod kinematics;
pub mod me;
pub mod ocean;
pub mod params;
pub mod plant;
pub mod rigid_body;

pub use params::{
    BUILT_IN_LOADS, CASE_1, CASE_2, DEFAULT_SEED, ENVIRONMENT_ROWS, Environment, Flight, GUSTS,
    INITIAL_EULER, InvalidParameter, MEDIUM, MORISON, Params, SEA, SWITCHES, Switches,
    SwitchingForm, VEHICLE_BODY, VEHICLE_LIMITS, Vehicle, WAVE_SLOTS, WAVES, WaveAxis,
    WaveComponent,
};
pub use plant::{
    Derivative, EXTERNAL_INPUTS, External, Input, Loads, State, TimeLoads, advance, derivative,
    derivative_with, energy, rk4_step, time_loads,
};

#[cfg(test)]
mod tests;
