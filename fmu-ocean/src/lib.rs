//! `HauvOcean`: the HAUV's environment as its own FMI 2.0 Co-Simulation FMU.
//!
//! Inputs are the plant's position and attitude; outputs are named as the plant's external inputs
//! (`wind_*`, `current_*`, `f_ext_*`, `tau_ext_*`) so a master wires them by name, plus the wave
//! elevation at the vehicle. The physics is `dynamics::ocean`: the spec's regular waves or a JONSWAP
//! sea with Morison loads over the wetted span, mean wind with the spec's gusts or a Kaimal
//! realisation, and a uniform or power-law current. The outputs depend directly on the inputs and
//! the time (direct feedthrough, no state): after fmi2DoStep(t, h) and after any setter they are
//! those of the current inputs at t + h, computed when a getter first asks for one.

use dynamics::ocean::{CurrentProfile, GustModel, Ocean, OceanParams, WaveModel};
use fmi2::{Logger, Model, ModelInfo, StepError, Values, VarDef};
use nalgebra::{Vector3, Vector4};
use serde::{Deserialize, Serialize};

fmi2::variable_table! {
    /// HauvOcean's variables, in value-reference order: the vehicle's pose in, the plant's
    /// environment inputs out, the choices of sea, gusts and current, and the parameter rows of
    /// `dynamics`.
    pub struct Var {
        X = VarDef::real("x", 0.0).input().unit("m").min(-1e6).max(1e6).doc("vehicle centre-of-gravity position x, inertial (the plant's output)"),
        Y = VarDef::real("y", 0.0).input().unit("m").min(-1e6).max(1e6).doc("vehicle centre-of-gravity position y, inertial"),
        Z = VarDef::real("z", 0.0).input().unit("m").min(-1e6).max(1e6).doc("vehicle centre-of-gravity position z, inertial (z up, 0 at the calm surface)"),
        Q0 = VarDef::real("q0", 1.0).input().unit("1").min(-1.5).max(1.5).doc("attitude quaternion, scalar part (body to inertial; normalised here, a zero quaternion is taken as upright)"),
        Q1 = VarDef::real("q1", 0.0).input().unit("1").min(-1.5).max(1.5).doc("attitude quaternion, x part"),
        Q2 = VarDef::real("q2", 0.0).input().unit("1").min(-1.5).max(1.5).doc("attitude quaternion, y part"),
        Q3 = VarDef::real("q3", 0.0).input().unit("1").min(-1.5).max(1.5).doc("attitude quaternion, z part"),
        WindX = VarDef::real("wind_x", 0.0).output().feedthrough().unit("m/s").doc("wind velocity at the vehicle along inertial x (mean plus gusts)"),
        WindY = VarDef::real("wind_y", 0.0).output().feedthrough().unit("m/s").doc("wind velocity at the vehicle along inertial y"),
        WindZ = VarDef::real("wind_z", 0.0).output().feedthrough().unit("m/s").doc("wind velocity at the vehicle along inertial z (0: no vertical gusts, model §7.1)"),
        CurrentX = VarDef::real("current_x", 0.0).output().feedthrough().unit("m/s").doc("current velocity at the vehicle's depth along inertial x"),
        CurrentY = VarDef::real("current_y", 0.0).output().feedthrough().unit("m/s").doc("current velocity at the vehicle's depth along inertial y"),
        CurrentZ = VarDef::real("current_z", 0.0).output().feedthrough().unit("m/s").doc("current velocity along inertial z (0)"),
        FExtX = VarDef::real("f_ext_x", 0.0).output().feedthrough().unit("N").doc("wave (Morison) force on the wetted span through the centre of gravity, inertial x"),
        FExtY = VarDef::real("f_ext_y", 0.0).output().feedthrough().unit("N").doc("wave force, inertial y"),
        FExtZ = VarDef::real("f_ext_z", 0.0).output().feedthrough().unit("N").doc("wave force, inertial z"),
        TauExtX = VarDef::real("tau_ext_x", 0.0).output().feedthrough().unit("N.m").doc("moment of the wave force about the centre of gravity (applied at the wetted span's centre), body x"),
        TauExtY = VarDef::real("tau_ext_y", 0.0).output().feedthrough().unit("N.m").doc("moment of the wave force, body y"),
        TauExtZ = VarDef::real("tau_ext_z", 0.0).output().feedthrough().unit("N.m").doc("moment of the wave force, body z"),
        WaveElevation = VarDef::real("wave_elevation", 0.0).output().feedthrough().unit("m").doc("water surface height at the vehicle's horizontal position"),
        WaveModelP = VarDef::integer("wave_model", 1).parameter().min(0.0).max(2.0).doc("0 calm, 1 the spec's regular waves (model §7.3, the parameters wave_x_*, wave_y_*), 2 an irregular long-crested sea from a JONSWAP spectrum (hs, tp, gamma, wave_direction, wave_components, wave_seed)"),
        WaveComponents = VarDef::integer("wave_components", dynamics::ocean::DEFAULT_COMPONENTS as i32).parameter().min(1.0).max(4096.0).doc("spectral components of the irregular sea: equal bins over [0.5, 4] times the peak frequency, one harmonic per bin at a frequency drawn within it"),
        WaveSeed = VarDef::integer("wave_seed", dynamics::ocean::DEFAULT_REALISATION_SEED as i32).parameter().min(0.0).doc("seed of the irregular sea's frequencies and random phases"),
        GustModelP = VarDef::integer("gust_model", 1).parameter().min(0.0).max(2.0).doc("0 steady wind, 1 the spec's sinusoidal gusts along inertial x and y (model §7.1, gust_*_1..3), 2 a seeded realisation of the Kaimal spectrum along and across the mean wind (IEC 61400-1 ed. 3, annex B)"),
        GustSeed = VarDef::integer("gust_seed", dynamics::ocean::DEFAULT_REALISATION_SEED as i32).parameter().min(0.0).doc("seed of the Kaimal realisation's frequencies and phases (gust_model 2)"),
        GustComponents = VarDef::integer("gust_components", dynamics::ocean::DEFAULT_COMPONENTS as i32).parameter().min(1.0).max(4096.0).doc("harmonics per axis of the Kaimal realisation: logarithmically equal bins from 1/600 Hz to 2 Hz (gust_model 2)"),
        CurrentProfileP = VarDef::integer("current_profile", 0).parameter().min(0.0).max(1.0).doc("0 uniform with depth, 1 the power law v(z) = current_speed ((d + z)/d)^current_exponent of DNV-RP-C205 (2010) 4.1.4, zero below the sea floor z = -d"),
        params(dynamics::ocean::OCEAN),
        params(dynamics::SEA),
    }
}

use Var as V;

fn code<T: Copy>(v: &Values<Var>, var: Var, choices: &[T]) -> Result<T, String> {
    let n = v.integer(var);
    usize::try_from(n)
        .ok()
        .and_then(|i| choices.get(i).copied())
        .ok_or_else(|| {
            format!(
                "{} = {n}: use 0 to {}",
                fmi2::Variables::def(var).name,
                choices.len() - 1
            )
        })
}

fn count(v: &Values<Var>, var: Var) -> Result<u64, String> {
    let n = v.integer(var);
    u64::try_from(n).map_err(|_| {
        format!(
            "{} = {n} must not be negative",
            fmi2::Variables::def(var).name
        )
    })
}

/// The ocean's parameters from the FMU's values: the rows of `dynamics` and the ocean's own codes
/// and counts.
pub fn ocean_params(v: &Values<Var>) -> Result<OceanParams, String> {
    let mut p = OceanParams {
        wave_model: code(
            v,
            V::WaveModelP,
            &[WaveModel::Calm, WaveModel::Regular, WaveModel::Jonswap],
        )?,
        wave_components: count(v, V::WaveComponents)? as usize,
        wave_seed: count(v, V::WaveSeed)?,
        gust_model: code(
            v,
            V::GustModelP,
            &[GustModel::None, GustModel::Sinusoids, GustModel::Kaimal],
        )?,
        gust_seed: count(v, V::GustSeed)?,
        gust_components: count(v, V::GustComponents)? as usize,
        current_profile: code(
            v,
            V::CurrentProfileP,
            &[CurrentProfile::Uniform, CurrentProfile::PowerLaw],
        )?,
        ..OceanParams::default()
    };
    v.apply(dynamics::ocean::OCEAN, &mut p)?;
    v.apply(dynamics::SEA, &mut p.env)?;
    Ok(p)
}

/// The model behind the FMU: the ocean its parameters made (the realisation of the sea and the
/// gusts is fixed at initialization; the outputs are a function of the inputs and the time).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct HauvOcean {
    ocean: Ocean,
    /// Whether `ocean` is the one the parameters made (false before a successful initialization:
    /// a getter in the error state after a failed one then leaves the outputs as they were instead
    /// of computing those of the placeholder).
    ready: bool,
}

impl HauvOcean {
    /// The ocean (for tests and FMI-free runs).
    pub fn ocean(&self) -> &Ocean {
        &self.ocean
    }

    fn publish(&self, v: &mut Values<Var>, t: f64) {
        let p = Vector3::new(v.real(V::X), v.real(V::Y), v.real(V::Z));
        let q = Vector4::new(v.real(V::Q0), v.real(V::Q1), v.real(V::Q2), v.real(V::Q3));
        let s = self.ocean.sample(&p, &q, t);
        for (vars, x) in [
            ([V::WindX, V::WindY, V::WindZ], s.external.wind),
            ([V::CurrentX, V::CurrentY, V::CurrentZ], s.external.current),
            ([V::FExtX, V::FExtY, V::FExtZ], s.external.force),
            ([V::TauExtX, V::TauExtY, V::TauExtZ], s.external.torque),
        ] {
            for (k, var) in vars.into_iter().enumerate() {
                v.set_real(var, x[k]);
            }
        }
        v.set_real(V::WaveElevation, s.elevation);
    }
}

/// The outputs, all computed only when read.
const OUTPUTS: [Var; 13] = [
    V::WindX,
    V::WindY,
    V::WindZ,
    V::CurrentX,
    V::CurrentY,
    V::CurrentZ,
    V::FExtX,
    V::FExtY,
    V::FExtZ,
    V::TauExtX,
    V::TauExtY,
    V::TauExtZ,
    V::WaveElevation,
];

impl Model for HauvOcean {
    type Var = Var;

    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "HauvOcean",
            model_name: "HauvOcean",
            description: "Sea environment of the coaxial HAUV as its own component: wind (mean with \
                          sinusoidal or Kaimal gusts), current (uniform or power-law profile) and \
                          wave loads (regular Airy waves or a JONSWAP sea, Morison force and moment \
                          on the wetted hull) at the vehicle's position and attitude",
            author: "HAUV FMU project",
            version: env!("CARGO_PKG_VERSION"),
            default_experiment: (0.0, 50.0, 0.002),
        }
    }

    fn new() -> Self {
        HauvOcean {
            ocean: Ocean::calm(),
            ready: false,
        }
    }

    fn initialize(&mut self, v: &mut Values<Var>, t0: f64, _log: &Logger) -> Result<(), String> {
        self.ready = false;
        self.ocean = Ocean::new(ocean_params(v)?).map_err(|e| e.to_string())?;
        self.ready = true;
        self.publish(v, t0);
        Ok(())
    }

    fn do_step(
        &mut self,
        _v: &mut Values<Var>,
        _t: f64,
        _h: f64,
        _log: &Logger,
    ) -> Result<(), StepError> {
        // Nothing to integrate: the outputs at the step's end are computed when read.
        Ok(())
    }

    fn is_deferred(var: Var) -> bool {
        OUTPUTS.contains(&var)
    }

    fn complete_outputs(&mut self, v: &mut Values<Var>, t: f64) {
        if self.ready {
            self.publish(v, t);
        }
    }

    fn check_state(&self) -> Result<(), String> {
        if !self.ocean.is_finite() {
            return Err("the realisation of the sea or the gusts holds a non-finite number".into());
        }
        dynamics::ocean::validate(self.ocean.params()).map_err(|e| e.to_string())
    }

    fn documentation() -> &'static str {
        include_str!("documentation.html")
    }
}

fmi2::export_fmu!(HauvOcean);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_sound_and_the_defaults_are_the_spec() {
        assert!(
            fmi2::check_table::<Var>().is_empty(),
            "{:?}",
            fmi2::check_table::<Var>()
        );
        let v = Values::<Var>::from_start();
        assert_eq!(ocean_params(&v).unwrap(), OceanParams::default());
        let md = fmi2::model_description::<HauvOcean>(None).unwrap();
        assert!(md.validate().is_empty(), "{:?}", md.validate());
    }

    #[test]
    fn the_outputs_are_named_as_the_plants_external_inputs() {
        let names: Vec<&str> = <Var as fmi2::Variables>::ALL
            .iter()
            .filter(|v| fmi2::Variables::def(**v).causality == fmi2::Causality::Output)
            .map(|v| fmi2::Variables::def(*v).name)
            .collect();
        let mut want: Vec<&str> = dynamics::EXTERNAL_INPUTS.to_vec();
        want.push("wave_elevation");
        assert_eq!(names, want);
    }

    #[test]
    fn an_invalid_code_is_refused_by_name() {
        let mut v = Values::<Var>::from_start();
        v.set_integer(V::WaveModelP, 3);
        assert_eq!(ocean_params(&v).unwrap_err(), "wave_model = 3: use 0 to 2");
        let mut v = Values::<Var>::from_start();
        v.set_integer(V::CurrentProfileP, -1);
        assert_eq!(
            ocean_params(&v).unwrap_err(),
            "current_profile = -1: use 0 to 1"
        );
    }

    /// Every parameter set to a value of its own (as fmi2SetReal sets them) lands in its own
    /// field: the expectation is written out here from the variable names, apart from the rows.
    #[test]
    fn every_parameter_lands_in_its_own_field() {
        let v = fmi2::distinct_parameters::<Var>();
        let r = |n: &str| fmi2::real_named(&v, n);
        let mut want = OceanParams::default();
        (want.hs, want.tp, want.gamma, want.wave_direction) =
            (r("hs"), r("tp"), r("gamma"), r("wave_direction"));
        (want.wind_speed, want.wind_direction) = (r("wind_speed"), r("wind_direction"));
        (want.turbulence_intensity, want.turbulence_length) =
            (r("turbulence_intensity"), r("turbulence_length"));
        (want.current_speed, want.current_direction) = (r("current_speed"), r("current_direction"));
        (want.water_depth, want.current_exponent) = (r("water_depth"), r("current_exponent"));
        (want.hull_radius, want.hull_length) = (r("hull_radius"), r("hull_length"));
        dynamics::by_name::sea(&mut want.env, r);
        let n = |name: &str| fmi2::integer_named(&v, name);
        (want.wave_components, want.gust_components) =
            (n("wave_components") as usize, n("gust_components") as usize);
        (want.wave_seed, want.gust_seed) = (n("wave_seed") as u64, n("gust_seed") as u64);
        assert_eq!(ocean_params(&v), Ok(want));
    }
}
