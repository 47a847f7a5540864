//! Parameters of the vehicle and its environment, with units and provenance.
//!
//! `\[FOUND\]`: the quantity (not the number) appears in the paper's text; `\[RECON\]`: the value, and
//! often the form, is the spec's reconstruction (`paper-model.md`), because the paper's tables were
//! lost. Every default is the spec's (§7.5 and §8).

use serde::{Deserialize, Serialize};

/// The form of the cross-medium switching coefficient λ(z) (spec §4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SwitchingForm {
    /// λ = ½[1 − tanh(κ z / H)], the paper's smooth form [FOUND structure, RECON κ].
    Tanh,
    /// λ = 1 below z = 0, else 0 (the older step form, for comparison).
    Step,
    /// λ = clamp((H/2 − z)/H, 0, 1) (the older linear form, for comparison).
    Linear,
}

/// Rigid body, hydrodynamics and actuation of the vehicle (spec §5, §6, §8; all values \[RECON\]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Vehicle {
    /// Dry mass m, kg [FOUND symbol; RECON 2.6].
    pub mass: f64,
    /// Body height H, m (the switching length and the hull length) [FOUND; RECON 0.60].
    pub height: f64,
    /// Hull radius R, m [RECON 0.04].
    pub radius: f64,
    /// Watertight-chamber volume V, m³ [FOUND; RECON 2.4e-3, so B_full ≈ 0.95 W].
    pub volume: f64,
    /// Principal moments of inertia Ix, Iy, Iz about the CG, kg·m² [FOUND; RECON 0.080, 0.080, 0.004].
    pub inertia: [f64; 3],
    /// Added mass X_u̇, Y_v̇, Z_ẇ (kg) and added inertia K_ṗ, M_q̇, N_ṙ (kg·m²), positive
    /// [FOUND diagonal; RECON 2.4, 2.4, 0.25, 0.045, 0.045, 0.0005].
    pub added_mass: [f64; 6],
    /// Quadratic water damping d_w, N·s²/m² (forces) and N·m·s² (moments) [FOUND; RECON].
    pub damping_water: [f64; 6],
    /// Quadratic air damping d_a, same units [FOUND; RECON].
    pub damping_air: [f64; 6],
    /// Buoyancy-centre height above the CG when fully submerged, z_B0, m [RECON +0.02].
    pub z_b0: f64,
    /// Sharpness κ of the tanh switching function, 1 [RECON 4].
    pub kappa: f64,
    /// Which switching function to use.
    pub switching: SwitchingForm,
    /// Largest thrust the rotors can give, N [RECON 54 = 5.4e-5·1000²]; thrust is clamped to [0, max].
    pub thrust_max: f64,
    /// Largest |τx|, |τy|, N·m [RECON 3].
    pub torque_max_xy: f64,
    /// Largest |τz|, N·m [RECON 0.3].
    pub torque_max_z: f64,
}

/// The spec's vehicle \[RECON\]: the one table of its numbers. The plant FMU's start values and the
/// controller's nominal model both come from here (through [`VEHICLE_PARAMS`] for their variables).
pub const VEHICLE: Vehicle = Vehicle {
    mass: 2.6,
    height: 0.60,
    radius: 0.04,
    volume: 2.4e-3,
    inertia: [0.080, 0.080, 0.004],
    added_mass: [2.4, 2.4, 0.25, 0.045, 0.045, 0.0005],
    damping_water: [16.0, 16.0, 2.0, 0.07, 0.07, 0.005],
    damping_air: [0.05, 0.05, 0.05, 0.002, 0.002, 0.001],
    z_b0: 0.02,
    kappa: 4.0,
    switching: SwitchingForm::Tanh,
    thrust_max: 54.0,
    torque_max_xy: 3.0,
    torque_max_z: 0.3,
};

impl Default for Vehicle {
    fn default() -> Self {
        VEHICLE
    }
}

/// One number of [`Vehicle`] as an FMU variable: its name (the same in every FMU that has it),
/// unit, and where it sits in the struct.
#[derive(Clone, Copy)]
pub struct VehicleParam {
    /// Variable name.
    pub name: &'static str,
    /// Unit.
    pub unit: &'static str,
    /// Read it from a vehicle.
    pub get: fn(&Vehicle) -> f64,
    /// Write it into a vehicle.
    pub set: fn(&mut Vehicle, f64),
}

impl std::fmt::Debug for VehicleParam {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "VehicleParam({})", self.name)
    }
}

macro_rules! vehicle_params {
    ($($name:literal $unit:literal => $field:ident $([$k:literal])?;)*) => {
        /// Every scalar of [`Vehicle`] but the switching form, as FMU variables (the one list of
        /// their names; the FMU crates' tests check their tables against it).
        pub const VEHICLE_PARAMS: &[VehicleParam] = &[$(VehicleParam {
            name: $name,
            unit: $unit,
            get: |v| v.$field$([$k])?,
            set: |v, x| v.$field$([$k])? = x,
        },)*];
    };
}

vehicle_params! {
    "mass" "kg" => mass;
    "height" "m" => height;
    "radius" "m" => radius;
    "volume" "m3" => volume;
    "Ix" "kg.m2" => inertia[0];
    "Iy" "kg.m2" => inertia[1];
    "Iz" "kg.m2" => inertia[2];
    "X_udot" "kg" => added_mass[0];
    "Y_vdot" "kg" => added_mass[1];
    "Z_wdot" "kg" => added_mass[2];
    "K_pdot" "kg.m2" => added_mass[3];
    "M_qdot" "kg.m2" => added_mass[4];
    "N_rdot" "kg.m2" => added_mass[5];
    "d_w_u" "N.s2/m2" => damping_water[0];
    "d_w_v" "N.s2/m2" => damping_water[1];
    "d_w_w" "N.s2/m2" => damping_water[2];
    "d_w_p" "N.m.s2" => damping_water[3];
    "d_w_q" "N.m.s2" => damping_water[4];
    "d_w_r" "N.m.s2" => damping_water[5];
    "d_a_u" "N.s2/m2" => damping_air[0];
    "d_a_v" "N.s2/m2" => damping_air[1];
    "d_a_w" "N.s2/m2" => damping_air[2];
    "d_a_p" "N.m.s2" => damping_air[3];
    "d_a_q" "N.m.s2" => damping_air[4];
    "d_a_r" "N.m.s2" => damping_air[5];
    "z_b0" "m" => z_b0;
    "kappa" "1" => kappa;
    "thrust_max" "N" => thrust_max;
    "torque_max_xy" "N.m" => torque_max_xy;
    "torque_max_z" "N.m" => torque_max_z;
}

/// What is wrong with an FMU's vehicle variables against [`VEHICLE_PARAMS`]: `declared(name)` gives
/// the unit and start value of the FMU's Real variable of that name, if it has one; `optional(name)`
/// says which may be missing. Each must have the table's unit and its value as start. For the FMU
/// crates' tests.
pub fn vehicle_table_problems(
    declared: impl Fn(&str) -> Option<(Option<&'static str>, f64)>,
    optional: impl Fn(&str) -> bool,
) -> Vec<String> {
    let mut problems = Vec::new();
    for p in VEHICLE_PARAMS {
        match declared(p.name) {
            None if optional(p.name) => {}
            None => problems.push(format!("{} is missing", p.name)),
            Some((unit, start)) => {
                if unit != Some(p.unit) {
                    problems.push(format!("{} has the unit {unit:?}, not {}", p.name, p.unit));
                }
                let want = (p.get)(&VEHICLE);
                if start != want {
                    problems.push(format!("{} starts at {start}, not {want}", p.name));
                }
            }
        }
    }
    problems
}

impl Vehicle {
    /// The vehicle whose numbers `lookup` gives by variable name ([`VEHICLE_PARAMS`]); a name it
    /// does not know (`None`) keeps the value of `base`.
    pub fn from_lookup(base: &Vehicle, lookup: impl Fn(&str) -> Option<f64>) -> Vehicle {
        let mut v = base.clone();
        for p in VEHICLE_PARAMS {
            if let Some(x) = lookup(p.name) {
                (p.set)(&mut v, x);
            }
        }
        v
    }
}

/// Regular wave components per direction that the FMUs declare (`wave_x_amplitude_1`, `_2`, ...).
pub const WAVE_SLOTS: usize = 2;

impl Environment {
    /// `base` with the sea shared by the plant and the ocean FMU taken from `lookup` by variable
    /// name (a name it does not know keeps `base`'s value): `rho_water`, `g`, the sinusoidal gusts
    /// `gust_{amplitude,omega,phase_x,phase_y}_{1..3}`, the regular waves
    /// `wave_{x,y}_{amplitude,omega,phase}_{1..WAVE_SLOTS}` (components of zero amplitude left out)
    /// and the Morison coefficients `C_M`, `C_D`, `C_Mz`, `C_Dz`.
    pub fn sea_from_lookup(
        base: &Environment,
        lookup: impl Fn(&str) -> Option<f64>,
    ) -> Environment {
        let mut e = base.clone();
        let set = |x: &mut f64, name: &str| {
            if let Some(v) = lookup(name) {
                *x = v;
            }
        };
        set(&mut e.rho_water, "rho_water");
        set(&mut e.gravity, "g");
        for j in 0..3 {
            let n = j + 1;
            set(&mut e.gust_amplitude[j], &format!("gust_amplitude_{n}"));
            set(&mut e.gust_omega[j], &format!("gust_omega_{n}"));
            set(&mut e.gust_phase_x[j], &format!("gust_phase_x_{n}"));
            set(&mut e.gust_phase_y[j], &format!("gust_phase_y_{n}"));
        }
        for (axis, waves) in [("x", &mut e.waves_x), ("y", &mut e.waves_y)] {
            let declared =
                (1..=WAVE_SLOTS).any(|n| lookup(&format!("wave_{axis}_amplitude_{n}")).is_some());
            if !declared {
                continue;
            }
            *waves = (1..=WAVE_SLOTS)
                .filter_map(|n| {
                    let get =
                        |what: &str| lookup(&format!("wave_{axis}_{what}_{n}")).unwrap_or(0.0);
                    let c = WaveComponent {
                        amplitude: get("amplitude"),
                        omega: get("omega"),
                        phase: get("phase"),
                    };
                    (c.amplitude > 0.0).then_some(c)
                })
                .collect();
        }
        set(&mut e.c_m, "C_M");
        set(&mut e.c_d, "C_D");
        set(&mut e.c_mz, "C_Mz");
        set(&mut e.c_dz, "C_Dz");
        e
    }
}

impl Vehicle {
    /// Equivalent chamber length L_c = V/(πR²), m (spec §5.4).
    pub fn chamber_length(&self) -> f64 {
        self.volume / (std::f64::consts::PI * self.radius * self.radius)
    }
}

/// One regular wave component (spec §7.3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WaveComponent {
    /// Amplitude A, m.
    pub amplitude: f64,
    /// Angular frequency ω, rad/s; the wave number follows from deep-water dispersion k = ω²/g.
    pub omega: f64,
    /// Phase ε, rad.
    pub phase: f64,
}

/// Wind, current, waves and the lumped uncertainty (spec §7; all values \[RECON\] stand-ins for
/// the paper's lost Table A1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Environment {
    /// Water density ρ_w, kg/m³.
    pub rho_water: f64,
    /// Air density ρ_a, kg/m³.
    pub rho_air: f64,
    /// Gravity g, m/s².
    pub gravity: f64,
    /// Mean wind V̄_w in {E}, m/s [FOUND mean + pulsating; RECON [4, 3, 0]].
    pub wind_mean: [f64; 3],
    /// Gust amplitudes a_j, m/s \[RECON\].
    pub gust_amplitude: [f64; 3],
    /// Gust frequencies Ω_j, rad/s \[RECON\].
    pub gust_omega: [f64; 3],
    /// Gust phases along x, rad \[RECON\].
    pub gust_phase_x: [f64; 3],
    /// Gust phases along y, rad \[RECON\].
    pub gust_phase_y: [f64; 3],
    /// Wind damping coefficients K_w (body x, y, z), N·s²/m² [FOUND name; RECON ½ρ_a C_d A].
    pub k_wind: [f64; 3],
    /// Uniform ocean current V_c in {E}, m/s [FOUND; RECON [0.3, 0.2, 0]].
    pub current: [f64; 3],
    /// Current load coefficients K_c (body x, y, z), N·s²/m² \[RECON\].
    pub k_current: [f64; 3],
    /// Wave components travelling along +x [FOUND sum of N components; RECON one: 0.15 m, 1.5 rad/s].
    pub waves_x: Vec<WaveComponent>,
    /// Wave components travelling along +y [RECON one: 0.10 m, 1.8 rad/s, π/4].
    pub waves_y: Vec<WaveComponent>,
    /// Morison inertia coefficient C_M (horizontal) [FOUND; RECON 2.0].
    pub c_m: f64,
    /// Morison drag coefficient C_D (horizontal) [FOUND; RECON 1.0].
    pub c_d: f64,
    /// Reduced vertical inertia coefficient C_Mz [RECON 0.2].
    pub c_mz: f64,
    /// Reduced vertical drag coefficient C_Dz [RECON 0.2].
    pub c_dz: f64,
    /// Uncertainty sine amplitudes a_i (3 forces N, 3 torques N·m) [FOUND random function; RECON].
    pub uncertainty_amplitude: [f64; 6],
    /// Uncertainty sine frequencies Ω_i, rad/s \[RECON\].
    pub uncertainty_omega: [f64; 6],
    /// Uncertainty noise amplitudes b_i (N, N·m) \[RECON\].
    pub uncertainty_noise: [f64; 6],
    /// Rate at which the noise n_i(t) is drawn, Hz (linear interpolation between draws) [RECON 10].
    pub noise_rate: f64,
    /// Seed of the noise [RECON 42].
    pub seed: u64,
}

impl Default for Environment {
    fn default() -> Self {
        Environment {
            rho_water: 1025.0,
            rho_air: 1.225,
            gravity: 9.81,
            wind_mean: [4.0, 3.0, 0.0],
            gust_amplitude: [0.8, 0.5, 0.3],
            gust_omega: [0.3, 0.9, 2.1],
            gust_phase_x: [0.0, 1.1, 2.3],
            gust_phase_y: [0.5, 1.7, 2.9],
            k_wind: [0.0294, 0.0294, 0.0025],
            current: [0.3, 0.2, 0.0],
            k_current: [10.0, 10.0, 1.0],
            waves_x: vec![WaveComponent {
                amplitude: 0.15,
                omega: 1.5,
                phase: 0.0,
            }],
            waves_y: vec![WaveComponent {
                amplitude: 0.10,
                omega: 1.8,
                phase: std::f64::consts::FRAC_PI_4,
            }],
            c_m: 2.0,
            c_d: 1.0,
            c_mz: 0.2,
            c_dz: 0.2,
            uncertainty_amplitude: [0.3, 0.3, 0.3, 0.02, 0.02, 0.005],
            uncertainty_omega: [0.5, 0.4, 0.6, 0.8, 0.7, 0.5],
            uncertainty_noise: [0.1, 0.1, 0.1, 0.005, 0.005, 0.001],
            noise_rate: 10.0,
            seed: 42,
        }
    }
}

/// Which environmental loads act (each can be isolated, spec §16).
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

impl Default for Switches {
    fn default() -> Self {
        Switches {
            wind: true,
            current: true,
            waves: true,
            uncertainty: true,
        }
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
    /// Check that every value is physically meaningful; the error names the first that is not.
    pub fn validate(&self) -> Result<(), InvalidParameter> {
        let v = &self.vehicle;
        let e = &self.env;
        let positive = [
            ("mass", v.mass),
            ("height", v.height),
            ("radius", v.radius),
            ("Ix", v.inertia[0]),
            ("Iy", v.inertia[1]),
            ("Iz", v.inertia[2]),
            ("kappa", v.kappa),
            ("rho_water", e.rho_water),
            ("rho_air", e.rho_air),
            ("g", e.gravity),
            ("noise_rate", e.noise_rate),
        ];
        for (name, x) in positive {
            if !(x.is_finite() && x > 0.0) {
                return Err(InvalidParameter::new(
                    name,
                    x,
                    "must be a positive finite number",
                ));
            }
        }
        let non_negative = [
            ("volume", v.volume),
            ("thrust_max", v.thrust_max),
            ("torque_max_xy", v.torque_max_xy),
            ("torque_max_z", v.torque_max_z),
            ("C_M", e.c_m),
            ("C_D", e.c_d),
            ("C_Mz", e.c_mz),
            ("C_Dz", e.c_dz),
        ];
        for (name, x) in non_negative {
            if !(x.is_finite() && x >= 0.0) {
                return Err(InvalidParameter::new(
                    name,
                    x,
                    "must be a non-negative finite number",
                ));
            }
        }
        let arrays: [(&str, &[f64]); 5] = [
            ("added mass", &v.added_mass),
            ("water damping", &v.damping_water),
            ("air damping", &v.damping_air),
            ("K_wind", &e.k_wind),
            ("K_current", &e.k_current),
        ];
        for (name, xs) in arrays {
            if let Some(x) = xs.iter().find(|x| !(x.is_finite() && **x >= 0.0)) {
                return Err(InvalidParameter::new(
                    format!("an entry of {name}"),
                    *x,
                    "must be a non-negative finite number",
                ));
            }
        }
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
                "z_B0",
                v.z_b0,
                format!("must lie within the hull (|z_B0| <= H = {})", v.height),
            ));
        }
        Ok(())
    }
}

/// A parameter outside its domain: which one, its value and the rule it breaks. Displayed as
/// "name = value rule", for example "mass = -1 must be a positive finite number".
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{name} = {value} {rule}")]
pub struct InvalidParameter {
    /// The parameter (its name in the spec and the FMU's variable table).
    pub name: String,
    /// The value given.
    pub value: f64,
    /// What the value must satisfy.
    pub rule: String,
}

impl InvalidParameter {
    /// `name` = `value` breaks `rule`.
    pub fn new(name: impl Into<String>, value: f64, rule: impl Into<String>) -> Self {
        InvalidParameter {
            name: name.into(),
            value,
            rule: rule.into(),
        }
    }
}

/// One of the paper's two flights (spec §13): where the vehicle starts and how long it flies. The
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

    /// The FMU crates check their vehicle rows with this: a missing row is a problem unless it
    /// is optional, and a present row needs the table's unit and start.
    #[test]
    fn vehicle_table_problems_name_missing_rows_and_wrong_units_and_starts() {
        let (first, second) = (&VEHICLE_PARAMS[0], &VEHICLE_PARAMS[1]);
        let exact = |n: &str| {
            let p = VEHICLE_PARAMS.iter().find(|p| p.name == n)?;
            Some((Some(p.unit), (p.get)(&VEHICLE)))
        };
        assert!(vehicle_table_problems(exact, |_| false).is_empty());
        // The first row missing: optional or not.
        let without_first = |n: &str| if n == first.name { None } else { exact(n) };
        assert!(vehicle_table_problems(without_first, |n| n == first.name).is_empty());
        assert_eq!(
            vehicle_table_problems(without_first, |n| n == second.name),
            vec![format!("{} is missing", first.name)]
        );
        // The second row with another unit and start.
        let wrong = |n: &str| {
            if n == second.name {
                Some((Some("furlong"), -7.0))
            } else {
                exact(n)
            }
        };
        assert_eq!(
            vehicle_table_problems(wrong, |_| false),
            vec![
                format!(
                    "{} has the unit Some(\"furlong\"), not {}",
                    second.name, second.unit
                ),
                format!(
                    "{} starts at -7, not {}",
                    second.name,
                    (second.get)(&VEHICLE)
                ),
            ]
        );
    }

    /// Regular waves from an FMU's variables: the slots with a positive amplitude, in order.
    #[test]
    fn the_sea_from_a_lookup_keeps_the_components_of_positive_amplitude() {
        let lookup = |n: &str| match n {
            "wave_x_amplitude_1" => Some(0.0),
            "wave_x_omega_1" => Some(1.0),
            "wave_x_amplitude_2" => Some(0.25),
            "wave_x_omega_2" => Some(2.0),
            "wave_x_phase_2" => Some(0.5),
            "C_D" => Some(1.4),
            _ => None,
        };
        let e = Environment::sea_from_lookup(&Environment::default(), lookup);
        assert_eq!(
            e.waves_x,
            vec![WaveComponent {
                amplitude: 0.25,
                omega: 2.0,
                phase: 0.5
            }]
        );
        assert_eq!(
            e.waves_y,
            Environment::default().waves_y,
            "no y slot declared: kept"
        );
        assert_eq!(e.c_d, 1.4);
    }

    /// The defaults are valid, and each rule of `validate` refuses what it is about, by name, on
    /// both sides of its bound.
    #[test]
    fn validate_refuses_each_kind_of_bad_value_by_name() {
        assert_eq!(Params::default().validate(), Ok(()));
        let e = refused(|p| p.vehicle.mass = 0.0);
        assert_eq!(
            (e.name.as_str(), e.rule.as_str()),
            ("mass", "must be a positive finite number")
        );
        assert_eq!(refused(|p| p.env.noise_rate = f64::NAN).name, "noise_rate");
        let e = refused(|p| p.env.c_d = -0.1);
        assert_eq!(
            (e.name.as_str(), e.rule.as_str()),
            ("C_D", "must be a non-negative finite number")
        );
        let mut p = Params::default();
        (p.env.c_d, p.vehicle.volume) = (0.0, 0.0);
        assert_eq!(p.validate(), Ok(()), "zero is non-negative");
        let e = refused(|p| p.vehicle.damping_water[3] = -1.0);
        assert_eq!(e.name, "an entry of water damping");
        assert_eq!(
            refused(|p| p.env.k_current[0] = f64::INFINITY).name,
            "an entry of K_current"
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
        assert_eq!(e.name, "z_B0");
    }
}
