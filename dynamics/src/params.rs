//! Parameters of the vehicle and its environment, each declared once as a row beside the struct
//! it sets (variable name, field, unit, default, bounds, description, source; see the
//! `parameters` crate). The FMUs take their parameter variables from these rows, and `Default`
//! and the range checks of [`Params::validate`] come from them.
//!
//! Source tags: `FOUND`, the quantity (not the number) appears in the paper's text; `RECON`, the
//! value, and often the form, is the project's reconstruction (`docs/model.md`), because the paper's
//! tables were lost. Every default is model §7.5's and §8's.

pub use parameters::InvalidParameter;
use parameters::{Param, apply_defaults, check};
use serde::{Deserialize, Serialize};

/// A row of a [`Vehicle`] parameter.
pub type VehicleRow = Param<Vehicle>;
/// A row of an [`Environment`] parameter.
pub type EnvRow = Param<Environment>;
/// A row of a [`Switches`] parameter.
pub type SwitchRow = Param<Switches>;

/// The form of the cross-medium switching coefficient λ(z) (model §4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SwitchingForm {
    /// λ = ½[1 − tanh(κ z / H)], the paper's smooth form [FOUND structure, RECON κ].
    Tanh,
    /// λ = 1 below z = 0, else 0 (the older step form, for comparison).
    Step,
    /// λ = clamp((H/2 − z)/H, 0, 1) (the older linear form, for comparison).
    Linear,
}

/// Rigid body, hydrodynamics and actuation of the vehicle (model §5, §6, §8). Units, defaults and
/// sources are those of the rows [`VEHICLE_BODY`] and [`VEHICLE_LIMITS`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Vehicle {
    /// Dry mass m.
    pub mass: f64,
    /// Body height H: the switching length and the hull length.
    pub height: f64,
    /// Hull radius R.
    pub radius: f64,
    /// Watertight-chamber volume V, chosen so that full buoyancy is about 0.95 W.
    pub volume: f64,
    /// Principal moments of inertia Ix, Iy, Iz about the CG.
    pub inertia: [f64; 3],
    /// Added mass X_u̇, Y_v̇, Z_ẇ and added inertia K_ṗ, M_q̇, N_ṙ, positive (the diagonal
    /// structure is \[FOUND\]).
    pub added_mass: [f64; 6],
    /// Quadratic water damping d_w on u, v, w, p, q, r.
    pub damping_water: [f64; 6],
    /// Quadratic air damping d_a on u, v, w, p, q, r.
    pub damping_air: [f64; 6],
    /// Buoyancy-centre height above the CG when fully submerged, z_B0.
    pub z_b0: f64,
    /// Sharpness κ of the tanh switching function.
    pub kappa: f64,
    /// Which switching function to use (the plant's `switching_form`).
    pub switching: SwitchingForm,
    /// Largest thrust the rotors can give (5.4e-5 times 1000² rad²/s²); thrust is clamped to
    /// [0, max].
    pub thrust_max: f64,
    /// Largest |τx|, |τy|.
    pub torque_max_xy: f64,
    /// Largest |τz|.
    pub torque_max_z: f64,
}

/// The vehicle's body: mass, geometry, inertia, added mass, damping, buoyancy and switching
/// sharpness (the plant's parameters, and the controller's nominal model).
#[rustfmt::skip]
pub const VEHICLE_BODY: &[Param<Vehicle>] = &[
    VehicleRow::real("mass", "kg", 2.6, |x| &mut x.mass).min(0.01).max(10000.0).doc("dry mass m").recon(),
    VehicleRow::real("height", "m", 0.60, |x| &mut x.height).min(0.01).max(100.0).doc("body height H (switching length)").recon(),
    VehicleRow::real("radius", "m", 0.04, |x| &mut x.radius).min(0.001).max(10.0).doc("hull radius R").recon(),
    VehicleRow::real("volume", "m3", 2.4e-3, |x| &mut x.volume).min(0.0).doc("watertight-chamber volume V").recon(),
    VehicleRow::real("Ix", "kg.m2", 0.080, |x| &mut x.inertia[0]).min(1e-09).doc("moment of inertia about body x").recon(),
    VehicleRow::real("Iy", "kg.m2", 0.080, |x| &mut x.inertia[1]).min(1e-09).doc("moment of inertia about body y").recon(),
    VehicleRow::real("Iz", "kg.m2", 0.004, |x| &mut x.inertia[2]).min(1e-09).doc("moment of inertia about body z").recon(),
    VehicleRow::real("X_udot", "kg", 2.4, |x| &mut x.added_mass[0]).min(0.0).doc("added mass/inertia X_udot (positive)").recon(),
    VehicleRow::real("Y_vdot", "kg", 2.4, |x| &mut x.added_mass[1]).min(0.0).doc("added mass/inertia Y_vdot (positive)").recon(),
    VehicleRow::real("Z_wdot", "kg", 0.25, |x| &mut x.added_mass[2]).min(0.0).doc("added mass/inertia Z_wdot (positive)").recon(),
    VehicleRow::real("K_pdot", "kg.m2", 0.045, |x| &mut x.added_mass[3]).min(0.0).doc("added mass/inertia K_pdot (positive)").recon(),
    VehicleRow::real("M_qdot", "kg.m2", 0.045, |x| &mut x.added_mass[4]).min(0.0).doc("added mass/inertia M_qdot (positive)").recon(),
    VehicleRow::real("N_rdot", "kg.m2", 0.0005, |x| &mut x.added_mass[5]).min(0.0).doc("added mass/inertia N_rdot (positive)").recon(),
    VehicleRow::real("d_w_u", "N.s2/m2", 16.0, |x| &mut x.damping_water[0]).min(0.0).doc("quadratic water damping on u").recon(),
    VehicleRow::real("d_w_v", "N.s2/m2", 16.0, |x| &mut x.damping_water[1]).min(0.0).doc("quadratic water damping on v").recon(),
    VehicleRow::real("d_w_w", "N.s2/m2", 2.0, |x| &mut x.damping_water[2]).min(0.0).doc("quadratic water damping on w").recon(),
    VehicleRow::real("d_w_p", "N.m.s2", 0.07, |x| &mut x.damping_water[3]).min(0.0).doc("quadratic water damping on p").recon(),
    VehicleRow::real("d_w_q", "N.m.s2", 0.07, |x| &mut x.damping_water[4]).min(0.0).doc("quadratic water damping on q").recon(),
    VehicleRow::real("d_w_r", "N.m.s2", 0.005, |x| &mut x.damping_water[5]).min(0.0).doc("quadratic water damping on r").recon(),
    VehicleRow::real("d_a_u", "N.s2/m2", 0.05, |x| &mut x.damping_air[0]).min(0.0).doc("quadratic air damping on u").recon(),
    VehicleRow::real("d_a_v", "N.s2/m2", 0.05, |x| &mut x.damping_air[1]).min(0.0).doc("quadratic air damping on v").recon(),
    VehicleRow::real("d_a_w", "N.s2/m2", 0.05, |x| &mut x.damping_air[2]).min(0.0).doc("quadratic air damping on w").recon(),
    VehicleRow::real("d_a_p", "N.m.s2", 0.002, |x| &mut x.damping_air[3]).min(0.0).doc("quadratic air damping on p").recon(),
    VehicleRow::real("d_a_q", "N.m.s2", 0.002, |x| &mut x.damping_air[4]).min(0.0).doc("quadratic air damping on q").recon(),
    VehicleRow::real("d_a_r", "N.m.s2", 0.001, |x| &mut x.damping_air[5]).min(0.0).doc("quadratic air damping on r").recon(),
    VehicleRow::real("z_b0", "m", 0.02, |x| &mut x.z_b0).min(-10.0).max(10.0).doc("buoyancy-centre height above the CG when fully submerged").recon(),
    VehicleRow::real("kappa", "1", 4.0, |x| &mut x.kappa).min(1e-06).doc("sharpness of the tanh switching function").recon(),
];

/// The vehicle's actuator limits (the plant clamps its inputs to them).
#[rustfmt::skip]
pub const VEHICLE_LIMITS: &[Param<Vehicle>] = &[
    VehicleRow::real("thrust_max", "N", 54.0, |x| &mut x.thrust_max).min(0.0).doc("largest rotor thrust").recon(),
    VehicleRow::real("torque_max_xy", "N.m", 3.0, |x| &mut x.torque_max_xy).min(0.0).doc("largest |torque_x|, |torque_y|").recon(),
    VehicleRow::real("torque_max_z", "N.m", 0.3, |x| &mut x.torque_max_z).min(0.0).doc("largest |torque_z|").recon(),
];

impl Default for Vehicle {
    /// The spec's vehicle: every number from [`VEHICLE_BODY`] and [`VEHICLE_LIMITS`], with the
    /// paper's tanh switching.
    fn default() -> Self {
        let nan = f64::NAN;
        let mut v = Vehicle {
            mass: nan,
            height: nan,
            radius: nan,
            volume: nan,
            inertia: [nan; 3],
            added_mass: [nan; 6],
            damping_water: [nan; 6],
            damping_air: [nan; 6],
            z_b0: nan,
            kappa: nan,
            switching: SwitchingForm::Tanh,
            thrust_max: nan,
            torque_max_xy: nan,
            torque_max_z: nan,
        };
        apply_defaults(VEHICLE_BODY, &mut v);
        apply_defaults(VEHICLE_LIMITS, &mut v);
        v
    }
}

impl Vehicle {
    /// Equivalent chamber length L_c = V/(πR²), m (model §5.4).
    pub fn chamber_length(&self) -> f64 {
        self.volume / (std::f64::consts::PI * self.radius * self.radius)
    }
}

/// Regular wave components per direction that the FMUs declare (`wave_x_amplitude_1`, `_2`, ...).
pub const WAVE_SLOTS: usize = 2;

/// One regular wave component (model §7.3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WaveComponent {
    /// Amplitude A, m; a component of zero amplitude is off.
    pub amplitude: f64,
    /// Angular frequency ω, rad/s; the wave number follows from deep-water dispersion k = ω²/g.
    pub omega: f64,
    /// Phase ε, rad.
    pub phase: f64,
}

/// The direction a regular wave component travels in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WaveAxis {
    /// Along inertial +x.
    X,
    /// Along inertial +y.
    Y,
}

/// Wind, current, waves and the lumped uncertainty (model §7; stand-ins for the paper's lost
/// Table A1). Units, defaults and sources are those of the rows [`MEDIUM`], [`GUSTS`], [`WAVES`],
/// [`MORISON`] and [`BUILT_IN_LOADS`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Environment {
    /// Water density ρ_w.
    pub rho_water: f64,
    /// Air density ρ_a.
    pub rho_air: f64,
    /// Gravity g.
    pub gravity: f64,
    /// Mean wind V̄_w in {E} (mean plus pulsating wind is \[FOUND\]).
    pub wind_mean: [f64; 3],
    /// Gust amplitudes a_j.
    pub gust_amplitude: [f64; 3],
    /// Gust frequencies Ω_j.
    pub gust_omega: [f64; 3],
    /// Gust phases along x.
    pub gust_phase_x: [f64; 3],
    /// Gust phases along y.
    pub gust_phase_y: [f64; 3],
    /// Wind damping coefficients K_w (body x, y, z), ½ρ_a C_d A (the name is \[FOUND\]).
    pub k_wind: [f64; 3],
    /// Uniform ocean current V_c in {E} \[FOUND\].
    pub current: [f64; 3],
    /// Current load coefficients K_c (body x, y, z).
    pub k_current: [f64; 3],
    /// Wave components travelling along +x (a sum of N components is \[FOUND\]).
    pub waves_x: Vec<WaveComponent>,
    /// Wave components travelling along +y.
    pub waves_y: Vec<WaveComponent>,
    /// Morison inertia coefficient C_M (horizontal) \[FOUND\].
    pub c_m: f64,
    /// Morison drag coefficient C_D (horizontal) \[FOUND\].
    pub c_d: f64,
    /// Reduced vertical inertia coefficient C_Mz.
    pub c_mz: f64,
    /// Reduced vertical drag coefficient C_Dz.
    pub c_dz: f64,
    /// Uncertainty sine amplitudes a_i (3 forces, 3 torques; the random function is \[FOUND\]).
    pub uncertainty_amplitude: [f64; 6],
    /// Uncertainty sine frequencies Ω_i.
    pub uncertainty_omega: [f64; 6],
    /// Uncertainty noise amplitudes b_i.
    pub uncertainty_noise: [f64; 6],
    /// Rate at which the noise n_i(t) is drawn (linear interpolation between draws).
    pub noise_rate: f64,
    /// Seed of the noise (the plant's `seed`).
    pub seed: u64,
}

impl Environment {
    /// Wave component `k` travelling along `axis`, the list grown with silent components (zero
    /// amplitude) to hold it: where the rows of [`WAVES`] write.
    pub fn wave_slot(&mut self, axis: WaveAxis, k: usize) -> &mut WaveComponent {
        let waves = match axis {
            WaveAxis::X => &mut self.waves_x,
            WaveAxis::Y => &mut self.waves_y,
        };
        if waves.len() <= k {
            let silent = WaveComponent {
                amplitude: 0.0,
                omega: 1.0,
                phase: 0.0,
            };
            waves.resize(k + 1, silent);
        }
        &mut waves[k]
    }
}

/// The water and gravity: shared by the plant, the ocean and the controller's nominal model.
#[rustfmt::skip]
pub const MEDIUM: &[Param<Environment>] = &[
    EnvRow::real("rho_water", "kg/m3", 1025.0, |x| &mut x.rho_water).min(1e-06).doc("water density"),
    EnvRow::real("g", "m/s2", 9.81, |x| &mut x.gravity).min(1.0).max(30.0).doc("gravitational acceleration"),
];

/// The sinusoidal gusts of the wind (model §7.1), shared by the plant and the ocean.
#[rustfmt::skip]
pub const GUSTS: &[Param<Environment>] = &[
    EnvRow::real("gust_amplitude_1", "m/s", 0.8, |x| &mut x.gust_amplitude[0]).min(0.0).doc("gust component 1 amplitude").recon(),
    EnvRow::real("gust_omega_1", "rad/s", 0.3, |x| &mut x.gust_omega[0]).doc("gust component 1 frequency").recon(),
    EnvRow::real("gust_phase_x_1", "rad", 0.0, |x| &mut x.gust_phase_x[0]).doc("gust component 1 phase along x").recon(),
    EnvRow::real("gust_phase_y_1", "rad", 0.5, |x| &mut x.gust_phase_y[0]).doc("gust component 1 phase along y").recon(),
    EnvRow::real("gust_amplitude_2", "m/s", 0.5, |x| &mut x.gust_amplitude[1]).min(0.0).doc("gust component 2 amplitude").recon(),
    EnvRow::real("gust_omega_2", "rad/s", 0.9, |x| &mut x.gust_omega[1]).doc("gust component 2 frequency").recon(),
    EnvRow::real("gust_phase_x_2", "rad", 1.1, |x| &mut x.gust_phase_x[1]).doc("gust component 2 phase along x").recon(),
    EnvRow::real("gust_phase_y_2", "rad", 1.7, |x| &mut x.gust_phase_y[1]).doc("gust component 2 phase along y").recon(),
    EnvRow::real("gust_amplitude_3", "m/s", 0.3, |x| &mut x.gust_amplitude[2]).min(0.0).doc("gust component 3 amplitude").recon(),
    EnvRow::real("gust_omega_3", "rad/s", 2.1, |x| &mut x.gust_omega[2]).doc("gust component 3 frequency").recon(),
    EnvRow::real("gust_phase_x_3", "rad", 2.3, |x| &mut x.gust_phase_x[2]).doc("gust component 3 phase along x").recon(),
    EnvRow::real("gust_phase_y_3", "rad", 2.9, |x| &mut x.gust_phase_y[2]).doc("gust component 3 phase along y").recon(),
];

/// The regular waves, [`WAVE_SLOTS`] components per direction (model §7.3), shared by the plant
/// and the ocean; a component of zero amplitude is off.
#[rustfmt::skip]
pub const WAVES: &[Param<Environment>] = &[
    EnvRow::real("wave_x_amplitude_1", "m", 0.15, |x| &mut x.wave_slot(WaveAxis::X, 0).amplitude).min(0.0).max(100.0).doc("amplitude of wave component 1 travelling along x").recon(),
    EnvRow::real("wave_x_omega_1", "rad/s", 1.5, |x| &mut x.wave_slot(WaveAxis::X, 0).omega).min(1e-06).max(100.0).doc("frequency of wave component 1 along x (k = omega^2/g)").recon(),
    EnvRow::real("wave_x_phase_1", "rad", 0.0, |x| &mut x.wave_slot(WaveAxis::X, 0).phase).doc("phase of wave component 1 along x").recon(),
    EnvRow::real("wave_x_amplitude_2", "m", 0.0, |x| &mut x.wave_slot(WaveAxis::X, 1).amplitude).min(0.0).max(100.0).doc("amplitude of wave component 2 travelling along x").recon(),
    EnvRow::real("wave_x_omega_2", "rad/s", 2.0, |x| &mut x.wave_slot(WaveAxis::X, 1).omega).min(1e-06).max(100.0).doc("frequency of wave component 2 along x (k = omega^2/g)").recon(),
    EnvRow::real("wave_x_phase_2", "rad", 0.0, |x| &mut x.wave_slot(WaveAxis::X, 1).phase).doc("phase of wave component 2 along x").recon(),
    EnvRow::real("wave_y_amplitude_1", "m", 0.1, |x| &mut x.wave_slot(WaveAxis::Y, 0).amplitude).min(0.0).max(100.0).doc("amplitude of wave component 1 travelling along y").recon(),
    EnvRow::real("wave_y_omega_1", "rad/s", 1.8, |x| &mut x.wave_slot(WaveAxis::Y, 0).omega).min(1e-06).max(100.0).doc("frequency of wave component 1 along y (k = omega^2/g)").recon(),
    EnvRow::real("wave_y_phase_1", "rad", std::f64::consts::FRAC_PI_4, |x| &mut x.wave_slot(WaveAxis::Y, 0).phase).doc("phase of wave component 1 along y").recon(),
    EnvRow::real("wave_y_amplitude_2", "m", 0.0, |x| &mut x.wave_slot(WaveAxis::Y, 1).amplitude).min(0.0).max(100.0).doc("amplitude of wave component 2 travelling along y").recon(),
    EnvRow::real("wave_y_omega_2", "rad/s", 2.2, |x| &mut x.wave_slot(WaveAxis::Y, 1).omega).min(1e-06).max(100.0).doc("frequency of wave component 2 along y (k = omega^2/g)").recon(),
    EnvRow::real("wave_y_phase_2", "rad", 0.0, |x| &mut x.wave_slot(WaveAxis::Y, 1).phase).doc("phase of wave component 2 along y").recon(),
];

/// The Morison coefficients of the wave loads (model §7.3), shared by the plant and the ocean.
#[rustfmt::skip]
pub const MORISON: &[Param<Environment>] = &[
    EnvRow::real("C_M", "1", 2.0, |x| &mut x.c_m).min(0.0).doc("Morison inertia coefficient, horizontal").recon(),
    EnvRow::real("C_D", "1", 1.0, |x| &mut x.c_d).min(0.0).doc("Morison drag coefficient, horizontal").recon(),
    EnvRow::real("C_Mz", "1", 0.2, |x| &mut x.c_mz).min(0.0).doc("reduced Morison inertia coefficient, vertical").recon(),
    EnvRow::real("C_Dz", "1", 0.2, |x| &mut x.c_dz).min(0.0).doc("reduced Morison drag coefficient, vertical").recon(),
];

/// The plant's built-in wind and current loads and its lumped uncertainty (model §7.1, §7.2, §7.4).
#[rustfmt::skip]
pub const BUILT_IN_LOADS: &[Param<Environment>] = &[
    EnvRow::real("rho_air", "kg/m3", 1.225, |x| &mut x.rho_air).min(1e-09).doc("air density"),
    EnvRow::real("wind_mean_x", "m/s", 4.0, |x| &mut x.wind_mean[0]).doc("mean wind along inertial x").recon(),
    EnvRow::real("wind_mean_y", "m/s", 3.0, |x| &mut x.wind_mean[1]).doc("mean wind along inertial y").recon(),
    EnvRow::real("wind_mean_z", "m/s", 0.0, |x| &mut x.wind_mean[2]).doc("mean wind along inertial z").recon(),
    EnvRow::real("K_wind_x", "N.s2/m2", 0.0294, |x| &mut x.k_wind[0]).min(0.0).doc("wind damping coefficient along body x").recon(),
    EnvRow::real("K_wind_y", "N.s2/m2", 0.0294, |x| &mut x.k_wind[1]).min(0.0).doc("wind damping coefficient along body y").recon(),
    EnvRow::real("K_wind_z", "N.s2/m2", 0.0025, |x| &mut x.k_wind[2]).min(0.0).doc("wind damping coefficient along body z").recon(),
    EnvRow::real("current_mean_x", "m/s", 0.3, |x| &mut x.current[0]).min(-100.0).max(100.0).doc("built-in ocean current along inertial x").recon(),
    EnvRow::real("current_mean_y", "m/s", 0.2, |x| &mut x.current[1]).min(-100.0).max(100.0).doc("built-in ocean current along inertial y").recon(),
    EnvRow::real("current_mean_z", "m/s", 0.0, |x| &mut x.current[2]).min(-100.0).max(100.0).doc("built-in ocean current along inertial z").recon(),
    EnvRow::real("K_current_x", "N.s2/m2", 10.0, |x| &mut x.k_current[0]).min(0.0).doc("current load coefficient along body x").recon(),
    EnvRow::real("K_current_y", "N.s2/m2", 10.0, |x| &mut x.k_current[1]).min(0.0).doc("current load coefficient along body y").recon(),
    EnvRow::real("K_current_z", "N.s2/m2", 1.0, |x| &mut x.k_current[2]).min(0.0).doc("current load coefficient along body z").recon(),
    EnvRow::real("uncertainty_amplitude_1", "N", 0.3, |x| &mut x.uncertainty_amplitude[0]).min(0.0).doc("lumped uncertainty sine amplitude, body force x").recon(),
    EnvRow::real("uncertainty_omega_1", "rad/s", 0.5, |x| &mut x.uncertainty_omega[0]).doc("lumped uncertainty sine frequency, body force x").recon(),
    EnvRow::real("uncertainty_noise_1", "N", 0.1, |x| &mut x.uncertainty_noise[0]).min(0.0).doc("lumped uncertainty noise amplitude, body force x").recon(),
    EnvRow::real("uncertainty_amplitude_2", "N", 0.3, |x| &mut x.uncertainty_amplitude[1]).min(0.0).doc("lumped uncertainty sine amplitude, body force y").recon(),
    EnvRow::real("uncertainty_omega_2", "rad/s", 0.4, |x| &mut x.uncertainty_omega[1]).doc("lumped uncertainty sine frequency, body force y").recon(),
    EnvRow::real("uncertainty_noise_2", "N", 0.1, |x| &mut x.uncertainty_noise[1]).min(0.0).doc("lumped uncertainty noise amplitude, body force y").recon(),
    EnvRow::real("uncertainty_amplitude_3", "N", 0.3, |x| &mut x.uncertainty_amplitude[2]).min(0.0).doc("lumped uncertainty sine amplitude, body force z").recon(),
    EnvRow::real("uncertainty_omega_3", "rad/s", 0.6, |x| &mut x.uncertainty_omega[2]).doc("lumped uncertainty sine frequency, body force z").recon(),
    EnvRow::real("uncertainty_noise_3", "N", 0.1, |x| &mut x.uncertainty_noise[2]).min(0.0).doc("lumped uncertainty noise amplitude, body force z").recon(),
    EnvRow::real("uncertainty_amplitude_4", "N.m", 0.02, |x| &mut x.uncertainty_amplitude[3]).min(0.0).doc("lumped uncertainty sine amplitude, body torque x").recon(),
    EnvRow::real("uncertainty_omega_4", "rad/s", 0.8, |x| &mut x.uncertainty_omega[3]).doc("lumped uncertainty sine frequency, body torque x").recon(),
    EnvRow::real("uncertainty_noise_4", "N.m", 0.005, |x| &mut x.uncertainty_noise[3]).min(0.0).doc("lumped uncertainty noise amplitude, body torque x").recon(),
    EnvRow::real("uncertainty_amplitude_5", "N.m", 0.02, |x| &mut x.uncertainty_amplitude[4]).min(0.0).doc("lumped uncertainty sine amplitude, body torque y").recon(),
    EnvRow::real("uncertainty_omega_5", "rad/s", 0.7, |x| &mut x.uncertainty_omega[4]).doc("lumped uncertainty sine frequency, body torque y").recon(),
    EnvRow::real("uncertainty_noise_5", "N.m", 0.005, |x| &mut x.uncertainty_noise[4]).min(0.0).doc("lumped uncertainty noise amplitude, body torque y").recon(),
    EnvRow::real("uncertainty_amplitude_6", "N.m", 0.005, |x| &mut x.uncertainty_amplitude[5]).min(0.0).doc("lumped uncertainty sine amplitude, body torque z").recon(),
    EnvRow::real("uncertainty_omega_6", "rad/s", 0.5, |x| &mut x.uncertainty_omega[5]).doc("lumped uncertainty sine frequency, body torque z").recon(),
    EnvRow::real("uncertainty_noise_6", "N.m", 0.001, |x| &mut x.uncertainty_noise[5]).min(0.0).doc("lumped uncertainty noise amplitude, body torque z").recon(),
    EnvRow::real("noise_rate", "Hz", 10.0, |x| &mut x.noise_rate).min(1e-06).doc("rate of the uncertainty noise draws (linearly interpolated)").recon(),
];

/// The sea the plant and the ocean share, as one list: [`MEDIUM`], [`GUSTS`], [`WAVES`] and
/// [`MORISON`].
pub const SEA: &[EnvRow] = &parameters::concat::<
    Environment,
    { MEDIUM.len() + GUSTS.len() + WAVES.len() + MORISON.len() },
>(&[MEDIUM, GUSTS, WAVES, MORISON]);

/// Every row of [`Environment`].
pub const ENVIRONMENT_ROWS: [&[Param<Environment>]; 2] = [SEA, BUILT_IN_LOADS];

/// The default seed of the lumped uncertainty's noise (the plant's `seed`) \[RECON\].
pub const DEFAULT_SEED: i32 = 42;

impl Default for Environment {
    /// The spec's environment: every number from the rows ([`ENVIRONMENT_ROWS`]), the noise's
    /// seed [`DEFAULT_SEED`].
    fn default() -> Self {
        let nan = f64::NAN;
        let mut e = Environment {
            rho_water: nan,
            rho_air: nan,
            gravity: nan,
            wind_mean: [nan; 3],
            gust_amplitude: [nan; 3],
            gust_omega: [nan; 3],
            gust_phase_x: [nan; 3],
            gust_phase_y: [nan; 3],
            k_wind: [nan; 3],
            current: [nan; 3],
            k_current: [nan; 3],
            waves_x: Vec::new(),
            waves_y: Vec::new(),
            c_m: nan,
            c_d: nan,
            c_mz: nan,
            c_dz: nan,
            uncertainty_amplitude: [nan; 6],
            uncertainty_omega: [nan; 6],
            uncertainty_noise: [nan; 6],
            noise_rate: nan,
            seed: DEFAULT_SEED as u64,
        };
        for rows in ENVIRONMENT_ROWS {
            apply_defaults(rows, &mut e);
        }
        e
    }
}

/// Which environmental loads act (each can be isolated, model §16).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Switches {
    /// Sea wind on the dry part.
    pub wind: bool,
    /// Ocean current on the wetted part.
    pub current: bool,
    /// Airy waves with Morison loads on the wetted part.
    pub waves: bool,
    /// The lumped uncertainty Δ(t).
    pub uncertainty: bool,
}

/// The plant's switches of its built-in loads.
#[rustfmt::skip]
pub const SWITCHES: &[Param<Switches>] = &[
    SwitchRow::flag("enable_wind", true, |s| &mut s.wind).doc("apply sea wind on the dry part"),
    SwitchRow::flag("enable_current", true, |s| &mut s.current).doc("apply the ocean current on the wetted part"),
    SwitchRow::flag("enable_waves", true, |s| &mut s.waves).doc("apply Airy waves (Morison loads) on the wetted part"),
    SwitchRow::flag("enable_uncertainty", true, |s| &mut s.uncertainty).doc("apply the lumped uncertainty Delta(t)"),
];

impl Default for Switches {
    /// Every load on ([`SWITCHES`]).
    fn default() -> Self {
        let mut s = Switches::NONE;
        apply_defaults(SWITCHES, &mut s);
        s
    }
}

impl Switches {
    /// Everything off (for the analytic tests).
    pub const NONE: Switches = Switches {
        wind: false,
        current: false,
        waves: false,
        uncertainty: false,
    };
}

/// Everything the plant needs.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Params {
    /// The vehicle.
    pub vehicle: Vehicle,
    /// The environment.
    pub env: Environment,
    /// Which loads act.
    pub switches: Switches,
}

impl Params {
    /// Check that every value is physically meaningful; the error names the first that is not:
    /// each number within the bounds of its row, then the rules that relate several numbers.
    pub fn validate(&self) -> Result<(), InvalidParameter> {
        let (v, e) = (&self.vehicle, &self.env);
        check(VEHICLE_BODY, v)?;
        check(VEHICLE_LIMITS, v)?;
        for rows in [MEDIUM, GUSTS, MORISON, BUILT_IN_LOADS] {
            check(rows, e)?;
        }
        // The waves by hand: a list may hold more components than the rows' slots, and one
        // switched off by a zero amplitude may have any frequency.
        for w in e.waves_x.iter().chain(&e.waves_y) {
            if !(w.amplitude.is_finite() && w.amplitude >= 0.0) {
                return Err(InvalidParameter::new(
                    "wave amplitude",
                    w.amplitude,
                    "must be non-negative",
                ));
            }
            if w.amplitude > 0.0 && !(w.omega.is_finite() && w.omega > 0.0) {
                return Err(InvalidParameter::new(
                    "wave frequency",
                    w.omega,
                    "must be positive",
                ));
            }
        }
        if !v.z_b0.is_finite() || v.z_b0.abs() > v.height {
            return Err(InvalidParameter::new(
                "z_b0",
                v.z_b0,
                format!("must lie within the hull (|z_b0| <= height = {})", v.height),
            ));
        }
        Ok(())
    }
}

/// One of the paper's two flights (model §13): where the vehicle starts and how long it flies. The
/// one source of these numbers in Rust; the system files `examples/systems/case1.toml` and
/// `case2.toml` (which the master, fmpy scripts and Python tests read) are checked against them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flight {
    /// Start position (x, y, z), m; z < 0 is underwater.
    pub start: [f64; 3],
    /// Duration, s.
    pub duration: f64,
}

/// Case 1: the spiral climb.
pub const CASE_1: Flight = Flight {
    start: [2.5, 0.5, -5.5],
    duration: 50.0,
};

/// Case 2: the vertical climb.
pub const CASE_2: Flight = Flight {
    start: [0.2, 0.2, -5.2],
    duration: 30.0,
};

/// The initial attitude of both flights (roll, pitch, yaw), rad: 5°, 5°, 10° \[RECON\].
pub const INITIAL_EULER: [f64; 3] = [
    5.0 * std::f64::consts::PI / 180.0,
    5.0 * std::f64::consts::PI / 180.0,
    10.0 * std::f64::consts::PI / 180.0,
];

#[cfg(test)]
mod tests {
    use super::*;

    fn refused(f: impl FnOnce(&mut Params)) -> InvalidParameter {
        let mut p = Params::default();
        f(&mut p);
        p.validate().expect_err("refused")
    }

    /// Every number of the defaults comes from a row: the structs start from NaN, so a field
    /// that no row sets would show up here.
    #[test]
    fn every_field_of_the_defaults_comes_from_a_row() {
        let p = Params::default();
        let text = format!("{p:?}");
        assert!(!text.contains("NaN"), "a field without a row: {text}");
        assert_eq!(p.validate(), Ok(()));
        assert_eq!(
            p.switches,
            Switches {
                wind: true,
                current: true,
                waves: true,
                uncertainty: true,
            }
        );
        // The rows' slots of the regular waves, the second of each direction silent.
        assert_eq!(p.env.waves_x.len(), WAVE_SLOTS);
        assert_eq!(p.env.waves_y.len(), WAVE_SLOTS);
        assert_eq!(p.env.waves_x[1].amplitude, 0.0);
        // Names are unique across the rows a plant declares.
        let mut names: Vec<&str> = [VEHICLE_BODY, VEHICLE_LIMITS]
            .iter()
            .flat_map(|r| r.iter().map(|p| p.name))
            .chain(
                ENVIRONMENT_ROWS
                    .iter()
                    .flat_map(|r| r.iter().map(|p| p.name)),
            )
            .chain(SWITCHES.iter().map(|p| p.name))
            .collect();
        let n = names.len();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), n, "a name declared twice");
    }

    /// A wave slot beyond the list grows it with silent components.
    #[test]
    fn a_wave_slot_beyond_the_list_grows_it_with_silent_components() {
        let mut e = Environment::default();
        e.waves_y.clear();
        e.wave_slot(WaveAxis::Y, 1).amplitude = 0.25;
        assert_eq!(e.waves_y.len(), 2);
        assert_eq!(e.waves_y[0].amplitude, 0.0);
        assert_eq!(e.waves_y[1].amplitude, 0.25);
        assert_eq!(
            e.waves_x,
            Environment::default().waves_x,
            "the other axis untouched"
        );
    }

    /// Each rule of `validate` refuses what it is about, by name: the rows' bounds (both ends,
    /// NaN), the waves, the centre of buoyancy within the hull.
    #[test]
    fn validate_refuses_each_kind_of_bad_value_by_name() {
        assert_eq!(Params::default().validate(), Ok(()));
        let e = refused(|p| p.vehicle.mass = 0.0);
        assert_eq!(
            (e.name.as_str(), e.rule.as_str()),
            ("mass", "must lie in [0.01, 10000]")
        );
        assert_eq!(refused(|p| p.vehicle.mass = 1e5).name, "mass");
        assert_eq!(refused(|p| p.env.noise_rate = f64::NAN).name, "noise_rate");
        let e = refused(|p| p.env.c_d = -0.1);
        assert_eq!(
            (e.name.as_str(), e.rule.as_str()),
            ("C_D", "must be at least 0")
        );
        let mut p = Params::default();
        (p.env.c_d, p.vehicle.volume) = (0.0, 0.0);
        assert_eq!(p.validate(), Ok(()), "a bound is inclusive");
        assert_eq!(refused(|p| p.vehicle.damping_water[3] = -1.0).name, "d_w_p");
        assert_eq!(
            refused(|p| p.env.k_current[0] = f64::INFINITY).name,
            "K_current_x"
        );
        assert_eq!(
            refused(|p| p.env.gust_omega[2] = f64::NAN).name,
            "gust_omega_3"
        );
        assert_eq!(
            refused(|p| p.vehicle.torque_max_z = -1.0).name,
            "torque_max_z"
        );
        // Waves: a negative amplitude; a positive amplitude needs a positive frequency; a
        // component switched off by a zero amplitude may have any frequency.
        let e = refused(|p| p.env.waves_x[0].amplitude = -0.1);
        assert_eq!(
            (e.name.as_str(), e.rule.as_str()),
            ("wave amplitude", "must be non-negative")
        );
        let e = refused(|p| p.env.waves_y[0].omega = 0.0);
        assert_eq!(
            (e.name.as_str(), e.rule.as_str()),
            ("wave frequency", "must be positive")
        );
        let mut p = Params::default();
        p.env.waves_x[0] = WaveComponent {
            amplitude: 0.0,
            omega: 0.0,
            phase: 0.0,
        };
        assert_eq!(p.validate(), Ok(()), "a switched-off component");
        // The centre of buoyancy within the hull, the bound included.
        let mut p = Params::default();
        p.vehicle.z_b0 = -p.vehicle.height;
        assert_eq!(p.validate(), Ok(()));
        let e = refused(|p| p.vehicle.z_b0 = 1.0001 * p.vehicle.height);
        assert_eq!(e.name, "z_b0");
    }
}
