//! The parameters of the vehicle and the sea set from their variable names, written out field by
//! field apart from the rows: the expectation of the FMU crates' mapping tests (a row that reaches
//! the wrong field, or an FMU table that maps a group onto the wrong struct, differs from it).

use crate::params::{Environment, Vehicle};

/// `v` with its body (every number but the actuator limits) from `r`, by variable name.
pub fn vehicle_body(v: &mut Vehicle, r: impl Fn(&str) -> f64) {
    (v.mass, v.height, v.radius, v.volume) = (r("mass"), r("height"), r("radius"), r("volume"));
    v.inertia = [r("Ix"), r("Iy"), r("Iz")];
    let six = |names: [&str; 6]| names.map(&r);
    v.added_mass = six(["X_udot", "Y_vdot", "Z_wdot", "K_pdot", "M_qdot", "N_rdot"]);
    v.damping_water = six(["d_w_u", "d_w_v", "d_w_w", "d_w_p", "d_w_q", "d_w_r"]);
    v.damping_air = six(["d_a_u", "d_a_v", "d_a_w", "d_a_p", "d_a_q", "d_a_r"]);
    (v.z_b0, v.kappa) = (r("z_b0"), r("kappa"));
}

/// `e` with the sea the plant and the ocean share (water, gravity, gusts, regular waves and
/// Morison coefficients) from `r`, by variable name.
pub fn sea(e: &mut Environment, r: impl Fn(&str) -> f64) {
    (e.rho_water, e.gravity) = (r("rho_water"), r("g"));
    for j in 0..3 {
        let n = j + 1;
        e.gust_amplitude[j] = r(&format!("gust_amplitude_{n}"));
        e.gust_omega[j] = r(&format!("gust_omega_{n}"));
        e.gust_phase_x[j] = r(&format!("gust_phase_x_{n}"));
        e.gust_phase_y[j] = r(&format!("gust_phase_y_{n}"));
    }
    for (axis, waves) in [("x", &mut e.waves_x), ("y", &mut e.waves_y)] {
        for (j, c) in waves.iter_mut().enumerate() {
            let n = j + 1;
            c.amplitude = r(&format!("wave_{axis}_amplitude_{n}"));
            c.omega = r(&format!("wave_{axis}_omega_{n}"));
            c.phase = r(&format!("wave_{axis}_phase_{n}"));
        }
    }
    (e.c_m, e.c_d, e.c_mz, e.c_dz) = (r("C_M"), r("C_D"), r("C_Mz"), r("C_Dz"));
}
