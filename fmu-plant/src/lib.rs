//! `HauvPlant`: the coaxial HAUV plant of `dynamics` as an FMI 2.0 Co-Simulation FMU.
//!
//! This crate is the variable table (the contract of the README plus every parameter of docs/model.md)
//! and a thin [`fmi2::Model`] over [`dynamics`]. A communication step of any length is split into
//! whole RK4 sub-steps of at most `max_step` with the inputs held; the physics, frames and equations
//! are documented in the `dynamics` crate and in the FMU's `documentation/index.html`.

use dynamics::{External, Input, Params, State, SwitchingForm};
use fmi2::{Logger, Model, ModelInfo, StepError, Values, VarDef, Variables};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

fmi2::variable_table! {
    /// HauvPlant's variables, in value-reference order: the contract's inputs and outputs, the
    /// initial state, and the parameter rows of `dynamics`.
    pub struct Var {
        Thrust = VarDef::real("thrust", 0.0).input().unit("N").doc("total rotor thrust along body +z (clamped to [0, thrust_max])"),
        TorqueX = VarDef::real("torque_x", 0.0).input().unit("N.m").doc("control torque about body x (clamped to +-torque_max_xy)"),
        TorqueY = VarDef::real("torque_y", 0.0).input().unit("N.m").doc("control torque about body y (clamped to +-torque_max_xy)"),
        TorqueZ = VarDef::real("torque_z", 0.0).input().unit("N.m").doc("control torque about body z (clamped to +-torque_max_z)"),
        X = VarDef::real("x", 0.0).output().initial_from_parameters().nominal(1.0).unit("m").doc("centre-of-gravity position x, inertial (z up, 0 at the calm surface)"),
        Y = VarDef::real("y", 0.0).output().initial_from_parameters().nominal(1.0).unit("m").doc("centre-of-gravity position y, inertial (z up, 0 at the calm surface)"),
        Z = VarDef::real("z", 0.0).output().initial_from_parameters().nominal(1.0).unit("m").doc("centre-of-gravity position z, inertial (z up, 0 at the calm surface)"),
        VX = VarDef::real("vx", 0.0).output().initial_from_parameters().unit("m/s").doc("velocity along inertial x"),
        VY = VarDef::real("vy", 0.0).output().initial_from_parameters().unit("m/s").doc("velocity along inertial y"),
        VZ = VarDef::real("vz", 0.0).output().initial_from_parameters().unit("m/s").doc("velocity along inertial z"),
        BodyU = VarDef::real("u", 0.0).output().initial_from_parameters().nominal(1.0).unit("m/s").doc("velocity along body x"),
        BodyV = VarDef::real("v", 0.0).output().initial_from_parameters().nominal(1.0).unit("m/s").doc("velocity along body y"),
        BodyW = VarDef::real("w", 0.0).output().initial_from_parameters().nominal(1.0).unit("m/s").doc("velocity along body z"),
        Q0 = VarDef::real("q0", 0.0).output().initial_from_parameters().nominal(1.0).unit("1").doc("attitude quaternion, scalar part (body to inertial)"),
        Q1 = VarDef::real("q1", 0.0).output().initial_from_parameters().nominal(1.0).unit("1").doc("attitude quaternion, x part"),
        Q2 = VarDef::real("q2", 0.0).output().initial_from_parameters().nominal(1.0).unit("1").doc("attitude quaternion, y part"),
        Q3 = VarDef::real("q3", 0.0).output().initial_from_parameters().nominal(1.0).unit("1").doc("attitude quaternion, z part"),
        WX = VarDef::real("wx", 0.0).output().initial_from_parameters().nominal(1.0).unit("rad/s").display("deg/s").doc("angular rate about body x"),
        WY = VarDef::real("wy", 0.0).output().initial_from_parameters().nominal(1.0).unit("rad/s").display("deg/s").doc("angular rate about body y"),
        WZ = VarDef::real("wz", 0.0).output().initial_from_parameters().nominal(1.0).unit("rad/s").display("deg/s").doc("angular rate about body z"),
        Roll = VarDef::real("roll", 0.0).output().initial_from_parameters().unit("rad").display("deg").doc("roll angle (ZYX Euler) of the same attitude"),
        Pitch = VarDef::real("pitch", 0.0).output().initial_from_parameters().unit("rad").display("deg").doc("pitch angle (ZYX Euler)"),
        Yaw = VarDef::real("yaw", 0.0).output().initial_from_parameters().unit("rad").display("deg").doc("yaw angle (ZYX Euler)"),
        Submersion = VarDef::real("submersion", 0.0).output().initial_from_parameters().unit("1").doc("cross-medium switching coefficient lambda(z): 1 fully underwater, 0 in air"),
        WaveElevation = VarDef::real("wave_elevation", 0.0).output().initial_from_parameters().unit("m").doc("water surface height at the vehicle's horizontal position"),
        FEnvX = VarDef::real("f_env_x", 0.0).output().initial_from_parameters().unit("N").doc("total environmental force (wind, current, waves, uncertainty) along inertial x"),
        FEnvY = VarDef::real("f_env_y", 0.0).output().initial_from_parameters().unit("N").doc("total environmental force (wind, current, waves, uncertainty) along inertial y"),
        FEnvZ = VarDef::real("f_env_z", 0.0).output().initial_from_parameters().unit("N").doc("total environmental force (wind, current, waves, uncertainty) along inertial z"),
        TauEnvX = VarDef::real("tau_env_x", 0.0).output().initial_from_parameters().unit("N.m").doc("total environmental torque about body x"),
        TauEnvY = VarDef::real("tau_env_y", 0.0).output().initial_from_parameters().unit("N.m").doc("total environmental torque about body y"),
        TauEnvZ = VarDef::real("tau_env_z", 0.0).output().initial_from_parameters().unit("N.m").doc("total environmental torque about body z"),
        AX = VarDef::real("ax", 0.0).output().unit("m/s2").doc("acceleration along inertial x (plant derivative at the output time, input of the last step held)"),
        AY = VarDef::real("ay", 0.0).output().unit("m/s2").doc("acceleration along inertial y (plant derivative at the output time, input of the last step held)"),
        AZ = VarDef::real("az", 0.0).output().unit("m/s2").doc("acceleration along inertial z (plant derivative at the output time, input of the last step held)"),
        DWX = VarDef::real("dwx", 0.0).output().unit("rad/s2").doc("angular acceleration about body x (same evaluation)"),
        DWY = VarDef::real("dwy", 0.0).output().unit("rad/s2").doc("angular acceleration about body y (same evaluation)"),
        DWZ = VarDef::real("dwz", 0.0).output().unit("rad/s2").doc("angular acceleration about body z (same evaluation)"),
        X0 = VarDef::real("x0", dynamics::CASE_1.start[0]).parameter().unit("m").min(-1e6).max(1e6).doc("initial position x (case 1)"),
        Y0 = VarDef::real("y0", dynamics::CASE_1.start[1]).parameter().unit("m").min(-1e6).max(1e6).doc("initial position y (case 1)"),
        Z0 = VarDef::real("z0", dynamics::CASE_1.start[2]).parameter().unit("m").min(-1e6).max(1e6).doc("initial position z (case 1; negative is underwater)"),
        Roll0 = VarDef::real("roll0", dynamics::INITIAL_EULER[0]).parameter().unit("rad").display("deg").doc("initial roll angle [RECON 5 deg]"),
        Pitch0 = VarDef::real("pitch0", dynamics::INITIAL_EULER[1]).parameter().unit("rad").display("deg").doc("initial pitch angle [RECON 5 deg]"),
        Yaw0 = VarDef::real("yaw0", dynamics::INITIAL_EULER[2]).parameter().unit("rad").display("deg").doc("initial yaw angle [RECON 10 deg]"),
        params(dynamics::SWITCHES),
        Seed = VarDef::integer("seed", dynamics::DEFAULT_SEED).parameter().min(0.0).doc("seed of the lumped-uncertainty random function"),
        MaxStep = VarDef::real("max_step", DEFAULT_MAX_STEP).parameter().unit("s").min(1e-09).max(1.0).doc("largest internal RK4 step; a communication step may take at most 1,000,000 sub-steps (about 0.6 s of computing), a longer one is refused"),
        SwitchingForm = VarDef::integer("switching_form", 1).parameter().min(1.0).max(3.0).doc("switching function: 1 tanh (paper), 2 step, 3 linear"),
        params(dynamics::VEHICLE_BODY),
        params(dynamics::VEHICLE_LIMITS),
        params(dynamics::SEA),
        params(dynamics::BUILT_IN_LOADS),
        WindXIn = VarDef::real("wind_x", 0.0).input().unit("m/s").min(-1000.0).max(1000.0).doc("external wind velocity at the vehicle along inertial x, added to the built-in wind (enable_wind); turned into a load on the dry part with K_wind and 1 - submersion"),
        WindYIn = VarDef::real("wind_y", 0.0).input().unit("m/s").min(-1000.0).max(1000.0).doc("external wind velocity at the vehicle along inertial y, added to the built-in wind (enable_wind); turned into a load on the dry part with K_wind and 1 - submersion"),
        WindZIn = VarDef::real("wind_z", 0.0).input().unit("m/s").min(-1000.0).max(1000.0).doc("external wind velocity at the vehicle along inertial z, added to the built-in wind (enable_wind); turned into a load on the dry part with K_wind and 1 - submersion"),
        CurrentXIn = VarDef::real("current_x", 0.0).input().unit("m/s").min(-1000.0).max(1000.0).doc("external current velocity at the vehicle along inertial x, added to the built-in current (enable_current); turned into a load on the wetted part with K_current and submersion"),
        CurrentYIn = VarDef::real("current_y", 0.0).input().unit("m/s").min(-1000.0).max(1000.0).doc("external current velocity at the vehicle along inertial y, added to the built-in current (enable_current); turned into a load on the wetted part with K_current and submersion"),
        CurrentZIn = VarDef::real("current_z", 0.0).input().unit("m/s").min(-1000.0).max(1000.0).doc("external current velocity at the vehicle along inertial z, added to the built-in current (enable_current); turned into a load on the wetted part with K_current and submersion"),
        FExtXIn = VarDef::real("f_ext_x", 0.0).input().unit("N").min(-1e6).max(1e6).doc("external force through the centre of gravity along inertial x (wave excitation from a sea-state model, a tether, a contact); added"),
        FExtYIn = VarDef::real("f_ext_y", 0.0).input().unit("N").min(-1e6).max(1e6).doc("external force through the centre of gravity along inertial y (wave excitation from a sea-state model, a tether, a contact); added"),
        FExtZIn = VarDef::real("f_ext_z", 0.0).input().unit("N").min(-1e6).max(1e6).doc("external force through the centre of gravity along inertial z (wave excitation from a sea-state model, a tether, a contact); added"),
        TauExtXIn = VarDef::real("tau_ext_x", 0.0).input().unit("N.m").min(-1e6).max(1e6).doc("external torque about the centre of gravity, body x; added"),
        TauExtYIn = VarDef::real("tau_ext_y", 0.0).input().unit("N.m").min(-1e6).max(1e6).doc("external torque about the centre of gravity, body y; added"),
        TauExtZIn = VarDef::real("tau_ext_z", 0.0).input().unit("N.m").min(-1e6).max(1e6).doc("external torque about the centre of gravity, body z; added"),
        DerX = VarDef::real("der(x)", 0.0).unit("m/s").doc("Model Exchange: time derivative of the position x"),
        DerY = VarDef::real("der(y)", 0.0).unit("m/s").doc("Model Exchange: time derivative of the position y"),
        DerZ = VarDef::real("der(z)", 0.0).unit("m/s").doc("Model Exchange: time derivative of the position z"),
        DerQ0 = VarDef::real("der(q0)", 0.0).unit("1/s").doc("Model Exchange: time derivative of the quaternion q0"),
        DerQ1 = VarDef::real("der(q1)", 0.0).unit("1/s").doc("Model Exchange: time derivative of the quaternion q1"),
        DerQ2 = VarDef::real("der(q2)", 0.0).unit("1/s").doc("Model Exchange: time derivative of the quaternion q2"),
        DerQ3 = VarDef::real("der(q3)", 0.0).unit("1/s").doc("Model Exchange: time derivative of the quaternion q3"),
        DerU = VarDef::real("der(u)", 0.0).unit("m/s2").doc("Model Exchange: time derivative of the body velocity u"),
        DerV = VarDef::real("der(v)", 0.0).unit("m/s2").doc("Model Exchange: time derivative of the body velocity v"),
        DerW = VarDef::real("der(w)", 0.0).unit("m/s2").doc("Model Exchange: time derivative of the body velocity w"),
        DerWX = VarDef::real("der(wx)", 0.0).unit("rad/s2").doc("Model Exchange: time derivative of the body rate wx"),
        DerWY = VarDef::real("der(wy)", 0.0).unit("rad/s2").doc("Model Exchange: time derivative of the body rate wy"),
        DerWZ = VarDef::real("der(wz)", 0.0).unit("rad/s2").doc("Model Exchange: time derivative of the body rate wz"),
    }
}

use Var as V;

fn r(v: &Values<Var>, x: Var) -> f64 {
    v.real(x)
}

/// The plant parameters from the FMU's values: the rows of `dynamics` and the plant's own codes.
pub fn plant_params(v: &Values<Var>) -> Result<Params, String> {
    let switching = match v.integer(V::SwitchingForm) {
        1 => SwitchingForm::Tanh,
        2 => SwitchingForm::Step,
        3 => SwitchingForm::Linear,
        n => {
            return Err(format!(
                "switching_form = {n}: use 1 (tanh), 2 (step) or 3 (linear)"
            ));
        }
    };
    let seed = v.integer(V::Seed);
    let Ok(seed) = u64::try_from(seed) else {
        return Err(format!("seed = {seed} must be non-negative"));
    };
    let mut prm = Params::default();
    prm.vehicle.switching = switching;
    prm.env.seed = seed;
    v.apply(dynamics::VEHICLE_BODY, &mut prm.vehicle)?;
    v.apply(dynamics::VEHICLE_LIMITS, &mut prm.vehicle)?;
    for rows in dynamics::ENVIRONMENT_ROWS {
        v.apply(rows, &mut prm.env)?;
    }
    v.apply(dynamics::SWITCHES, &mut prm.switches)?;
    prm.validate().map_err(|e| e.to_string())?;
    Ok(prm)
}

/// The default of `max_step`, the largest RK4 sub-step, s (1 ms, model §13).
pub const DEFAULT_MAX_STEP: f64 = 1e-3;

/// Most RK4 sub-steps one communication step may take, so that one fmi2DoStep stays well under a
/// second of computing (a sub-step costs under a microsecond, docs/performance.md); a step that
/// would need more is refused rather than stalling the host.
pub const MAX_SUBSTEPS: u64 = 1_000_000;

/// The model behind the FMU: parameters, the integrated state and the input of the last step.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct HauvPlant {
    params: Params,
    state: State,
    max_step: f64,
    last_input: Input,
    /// The full Jacobian at the point (t, x, u) of the last directional derivative, which the
    /// next ones at the same point reuse: a host builds a Jacobian one column (one call) at a
    /// time, and one 29-direction pass costs about six one-direction passes. Keyed by the bits of
    /// the point; the parameters are fixed after initialization, which clears it. Not part of
    /// an FMU state: it is recomputed on demand.
    #[serde(skip)]
    jacobian: Option<Box<(JacobianKey, dynamics::me::Jacobian)>>,
}

/// The point of a cached Jacobian: the bits of t, the states and the inputs.
type JacobianKey = [u64; 1 + dynamics::me::STATES + dynamics::me::INPUTS];

fn jacobian_key(t: f64, x: &[f64], u: &[f64]) -> JacobianKey {
    let mut key = [0; 1 + dynamics::me::STATES + dynamics::me::INPUTS];
    for (k, v) in key.iter_mut().zip(std::iter::once(&t).chain(x).chain(u)) {
        *k = v.to_bits();
    }
    key
}

impl HauvPlant {
    /// The plant state (for tests and the direct, FMI-free runs).
    pub fn state(&self) -> &State {
        &self.state
    }

    fn input(&self, v: &Values<Var>) -> Input {
        let v3 = |vars: [Var; 3]| Vector3::new(r(v, vars[0]), r(v, vars[1]), r(v, vars[2]));
        Input {
            thrust: r(v, V::Thrust),
            torque: v3([V::TorqueX, V::TorqueY, V::TorqueZ]),
            external: External {
                wind: v3([V::WindXIn, V::WindYIn, V::WindZIn]),
                current: v3([V::CurrentXIn, V::CurrentYIn, V::CurrentZIn]),
                force: v3([V::FExtXIn, V::FExtYIn, V::FExtZIn]),
                torque: v3([V::TauExtXIn, V::TauExtYIn, V::TauExtZIn]),
            },
        }
        .saturated(&self.params)
    }

    /// The state outputs, written after every step (the controller reads them every step).
    fn publish_state(&self, v: &mut Values<Var>) {
        let s = &self.state;
        let vel = dynamics::kinematics::rquat(&s.q) * s.v;
        set3(v, [V::X, V::Y, V::Z], s.p);
        set3(v, [V::VX, V::VY, V::VZ], vel);
        set3(v, [V::BodyU, V::BodyV, V::BodyW], s.v);
        for (k, var) in [V::Q0, V::Q1, V::Q2, V::Q3].into_iter().enumerate() {
            v.set_real(var, s.q[k]);
        }
        set3(v, [V::WX, V::WY, V::WZ], s.w);
    }

    /// The derived outputs ([`DEFERRED`]): Euler angles, submersion, wave elevation, loads and
    /// accelerations, from the state, the held input and `t`. They need a full evaluation of the
    /// right-hand side, so the export layer asks for them only when a getter reads one.
    fn publish_derived(&self, v: &mut Values<Var>, t: f64) {
        let s = &self.state;
        let (d, loads) = dynamics::derivative(&self.params, s, &self.last_input, t);
        let rot = dynamics::kinematics::rquat(&s.q);
        let acc = rot * (d.v + s.w.cross(&s.v));
        set3(
            v,
            [V::Roll, V::Pitch, V::Yaw],
            dynamics::kinematics::q2euler(&s.q),
        );
        v.set_real(V::Submersion, loads.lambda);
        v.set_real(
            V::WaveElevation,
            dynamics::environment::elevation(&self.params.env, s.p.x, s.p.y, t),
        );
        set3(
            v,
            [V::FEnvX, V::FEnvY, V::FEnvZ],
            rot * loads.env_force_body,
        );
        set3(
            v,
            [V::TauEnvX, V::TauEnvY, V::TauEnvZ],
            loads.env_torque_body,
        );
        set3(v, [V::AX, V::AY, V::AZ], acc);
        set3(v, [V::DWX, V::DWY, V::DWZ], d.w);
    }
}

/// The outputs computed only when read ([`HauvPlant::publish_derived`]).
const DEFERRED: [Var; 17] = [
    V::Roll,
    V::Pitch,
    V::Yaw,
    V::Submersion,
    V::WaveElevation,
    V::FEnvX,
    V::FEnvY,
    V::FEnvZ,
    V::TauEnvX,
    V::TauEnvY,
    V::TauEnvZ,
    V::AX,
    V::AY,
    V::AZ,
    V::DWX,
    V::DWY,
    V::DWZ,
];

/// The continuous states with their derivatives, in the order of `dynamics::me`'s state vector
/// (position, quaternion, body velocity, body rate).
const STATES: &[(Var, Var)] = &[
    (V::X, V::DerX),
    (V::Y, V::DerY),
    (V::Z, V::DerZ),
    (V::Q0, V::DerQ0),
    (V::Q1, V::DerQ1),
    (V::Q2, V::DerQ2),
    (V::Q3, V::DerQ3),
    (V::BodyU, V::DerU),
    (V::BodyV, V::DerV),
    (V::BodyW, V::DerW),
    (V::WX, V::DerWX),
    (V::WY, V::DerWY),
    (V::WZ, V::DerWZ),
];

/// The inputs in the order of `dynamics::me`'s input vector (controls, then the external inputs).
const INPUTS: [Var; dynamics::me::INPUTS] = [
    V::Thrust,
    V::TorqueX,
    V::TorqueY,
    V::TorqueZ,
    V::WindXIn,
    V::WindYIn,
    V::WindZIn,
    V::CurrentXIn,
    V::CurrentYIn,
    V::CurrentZIn,
    V::FExtXIn,
    V::FExtYIn,
    V::FExtZIn,
    V::TauExtXIn,
    V::TauExtYIn,
    V::TauExtZIn,
];

/// The outputs that are not states, in the order of `dynamics::me`'s output vector.
const OUTPUTS: [Var; dynamics::me::OUTPUTS] = [
    V::VX,
    V::VY,
    V::VZ,
    V::Roll,
    V::Pitch,
    V::Yaw,
    V::Submersion,
    V::WaveElevation,
    V::FEnvX,
    V::FEnvY,
    V::FEnvZ,
    V::TauEnvX,
    V::TauEnvY,
    V::TauEnvZ,
    V::AX,
    V::AY,
    V::AZ,
    V::DWX,
    V::DWY,
    V::DWZ,
];

/// The state and input vectors of the values (Model Exchange keeps the states in the table).
fn me_vectors(v: &Values<Var>) -> ([f64; dynamics::me::STATES], [f64; dynamics::me::INPUTS]) {
    (
        std::array::from_fn(|k| v.real(STATES[k].0)),
        std::array::from_fn(|k| v.real(INPUTS[k])),
    )
}

/// Where a variable sits among the knowns of the Jacobian: a state or an input.
#[derive(Clone, Copy)]
enum Known {
    State(usize),
    Input(usize),
}

fn known_of(var: Var) -> Option<Known> {
    if let Some(k) = STATES.iter().position(|p| p.0 == var) {
        return Some(Known::State(k));
    }
    INPUTS.iter().position(|&u| u == var).map(Known::Input)
}

fn set3(v: &mut Values<Var>, vars: [Var; 3], x: Vector3<f64>) {
    for (k, var) in vars.into_iter().enumerate() {
        v.set_real(var, x[k]);
    }
}

impl Model for HauvPlant {
    type Var = Var;

    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "HauvPlant",
            model_name: "HauvPlant",
            description: "Coaxial hybrid aerial-underwater vehicle: 6-DOF quaternion rigid body with \
                          added mass, damping and buoyancy switched smoothly across the water surface, \
                          loaded by sea wind, ocean current, Airy waves (Morison) and a seeded lumped \
                          uncertainty (after Lu et al., Appl. Sci. 2025, 15(2), 703)",
            author: "HAUV FMU project",
            version: env!("CARGO_PKG_VERSION"),
            default_experiment: (0.0, 50.0, 0.002),
        }
    }

    fn new() -> Self {
        HauvPlant {
            params: Params::default(),
            state: State::at_rest(Vector3::zeros(), Vector3::zeros()),
            max_step: DEFAULT_MAX_STEP,
            last_input: Input::default(),
            jacobian: None,
        }
    }

    fn initialize(&mut self, v: &mut Values<Var>, t0: f64, _log: &Logger) -> Result<(), String> {
        self.params = plant_params(v)?;
        self.jacobian = None;
        self.max_step = r(v, V::MaxStep);
        if !(self.max_step.is_finite() && self.max_step > 0.0) {
            return Err(format!("max_step = {} must be positive", self.max_step));
        }
        let p0 = Vector3::new(r(v, V::X0), r(v, V::Y0), r(v, V::Z0));
        let e0 = Vector3::new(r(v, V::Roll0), r(v, V::Pitch0), r(v, V::Yaw0));
        self.state = State::at_rest(p0, e0);
        self.last_input = self.input(v);
        self.publish_state(v);
        self.publish_derived(v, t0);
        Ok(())
    }

    fn do_step(
        &mut self,
        v: &mut Values<Var>,
        t: f64,
        h: f64,
        _log: &Logger,
    ) -> Result<(), StepError> {
        let u = self.input(v);
        let n = dynamics::plant::substeps(h, self.max_step);
        if n > MAX_SUBSTEPS {
            return Err(StepError::Error(format!(
                "a step of {h} s needs {n} RK4 sub-steps of at most max_step = {} s, more than the \
                 limit of {MAX_SUBSTEPS}; use shorter communication steps or a larger max_step",
                self.max_step
            )));
        }
        let next = dynamics::advance(&self.params, &self.state, &u, t, h, self.max_step);
        if !next.is_finite() {
            return Err(StepError::Error(format!(
                "the state became non-finite between t = {t} and {} (position {:?}); inputs were \
                 thrust {}, torques {:?}",
                t + h,
                next.p.as_slice(),
                u.thrust,
                u.torque.as_slice()
            )));
        }
        self.state = next;
        self.last_input = u;
        self.publish_state(v);
        Ok(())
    }

    fn is_deferred(var: Var) -> bool {
        DEFERRED.contains(&var)
    }

    fn complete_outputs(&mut self, v: &mut Values<Var>, t: f64) {
        self.publish_derived(v, t);
    }

    fn check_state(&self) -> Result<(), String> {
        if !self.state.is_finite() {
            return Err("the vehicle's state holds a non-finite number".into());
        }
        let qn = self.state.q.norm();
        if (qn - 1.0).abs() > 1e-6 {
            return Err(format!("the attitude quaternion has norm {qn}, not 1"));
        }
        if !(self.max_step.is_finite() && self.max_step > 0.0) {
            return Err(format!(
                "max_step = {} is not a positive number",
                self.max_step
            ));
        }
        let u = &self.last_input;
        if !(u.thrust.is_finite()
            && u.torque.iter().all(|x| x.is_finite())
            && u.external.is_finite())
        {
            return Err("the held input holds a non-finite number".into());
        }
        self.params.validate().map_err(|e| e.to_string())
    }

    fn documentation() -> &'static str {
        include_str!("documentation.html")
    }

    fn continuous_states() -> &'static [(Var, Var)] {
        STATES
    }

    /// The right-hand side and the outputs of `dynamics::me` at the states and inputs of the
    /// table: a function of them, the parameters and `t` alone (the integrated state and the held
    /// input of Co-Simulation are not used).
    fn evaluate(&mut self, v: &mut Values<Var>, t: f64) -> Result<(), String> {
        let (x, u) = me_vectors(v);
        let (dx, y) =
            dynamics::me::rhs_and_outputs(&self.params, t, &x, &u).map_err(|e| e.to_string())?;
        for ((_, der), d) in STATES.iter().zip(dx) {
            v.set_real(*der, d);
        }
        for (var, y) in OUTPUTS.iter().zip(y) {
            v.set_real(*var, y);
        }
        Ok(())
    }

    fn next_time_event(&self, _v: &Values<Var>, t: f64) -> Option<f64> {
        dynamics::me::next_time_event(&self.params, t)
    }

    fn provides_directional_derivative() -> bool {
        true
    }

    /// Model Exchange: the full Jacobian of `dynamics::me` (automatic differentiation, one
    /// 29-direction pass per point, cached for the calls at the same point) times the seed on
    /// the knowns; a state output's derivative by its own state is 1. Co-Simulation: no
    /// output depends directly on an input (the derived outputs use the input held over the last
    /// step, and the states change only in a step), so every entry is 0.
    fn directional_derivative(
        &mut self,
        v: &Values<Var>,
        t: f64,
        interface: fmi2::state::Interface,
        unknowns: &[Var],
        knowns: &[Var],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), String> {
        if interface == fmi2::state::Interface::CoSimulation {
            out.fill(0.0);
            return Ok(());
        }
        let (x, u) = me_vectors(v);
        let key = jacobian_key(t, &x, &u);
        let cached = match self.jacobian.take() {
            Some(c) if c.0 == key => c,
            _ => {
                let jac =
                    dynamics::me::jacobian(&self.params, t, &x, &u).map_err(|e| e.to_string())?;
                Box::new((key, jac))
            }
        };
        let jac = &self.jacobian.insert(cached).1;
        // The knowns with a non-zero seed: a column of the Jacobian each, for a host building it
        // column by column just one.
        let mut seeded = [(Known::State(0), 0.0); dynamics::me::STATES + dynamics::me::INPUTS];
        let mut n = 0;
        for (&k, &s) in knowns.iter().zip(seed) {
            let known = known_of(k)
                .ok_or_else(|| format!("\"{}\" is not a state or an input", k.def().name))?;
            if s != 0.0 {
                seeded[n] = (known, s);
                n += 1;
            }
        }
        let seeded = &seeded[..n];
        // One row of the Jacobian times the seed.
        let product = |rx: &[f64], ru: &[f64]| -> f64 {
            seeded
                .iter()
                .map(|&(k, s)| match k {
                    Known::State(i) => rx[i] * s,
                    Known::Input(i) => ru[i] * s,
                })
                .sum()
        };
        for (o, &w) in out.iter_mut().zip(unknowns) {
            *o = if let Some(k) = STATES.iter().position(|p| p.1 == w) {
                product(&jac.dfdx[k], &jac.dfdu[k])
            } else if let Some(k) = STATES.iter().position(|p| p.0 == w) {
                // A state's own derivative by the knowns: the seed on it.
                seeded
                    .iter()
                    .filter(|(known, _)| matches!(known, Known::State(i) if *i == k))
                    .map(|&(_, s)| s)
                    .sum()
            } else if let Some(k) = OUTPUTS.iter().position(|&y| y == w) {
                product(&jac.dydx[k], &jac.dydu[k])
            } else {
                return Err(format!(
                    "\"{}\" is not an output or a derivative",
                    w.def().name
                ));
            };
        }
        Ok(())
    }

    /// The structural pattern of `dynamics::me` (the non-zeros of its Jacobian over a fixed set
    /// of sample states and inputs with every load switched on; see there), and each state output
    /// on its own state.
    fn dependencies() -> Vec<(Var, Vec<Var>)> {
        let p = dynamics::me::dependency_pattern();
        let knowns = |row_x: &[bool], row_u: &[bool]| -> Vec<Var> {
            let xs = row_x
                .iter()
                .zip(STATES)
                .filter(|(on, _)| **on)
                .map(|(_, s)| s.0);
            let us = row_u
                .iter()
                .zip(INPUTS)
                .filter(|(on, _)| **on)
                .map(|(_, u)| u);
            xs.chain(us).collect()
        };
        let mut deps = Vec::new();
        for (k, (state, der)) in STATES.iter().enumerate() {
            deps.push((*der, knowns(&p.dfdx[k], &p.dfdu[k])));
            deps.push((*state, vec![*state]));
        }
        for (k, y) in OUTPUTS.iter().enumerate() {
            deps.push((*y, knowns(&p.dydx[k], &p.dydu[k])));
        }
        deps
    }
}

fmi2::export_fmu!(HauvPlant);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_sound_and_defaults_are_the_spec() {
        assert!(
            fmi2::check_table::<Var>().is_empty(),
            "{:?}",
            fmi2::check_table::<Var>()
        );
        let v = Values::<Var>::from_start();
        let p = plant_params(&v).unwrap();
        assert_eq!(p, Params::default());
        let md = fmi2::model_description::<HauvPlant>(None).unwrap();
        assert!(md.validate().is_empty(), "{:?}", md.validate());
    }

    /// The Model Exchange vectors of the FMU name the variables `dynamics::me` orders its state,
    /// input and output vectors by, and every derivative is a local Real of its state's unit per
    /// second.
    #[test]
    fn the_model_exchange_vectors_are_dynamics_own() {
        let names = |vars: &[Var]| -> Vec<&str> { vars.iter().map(|v| v.def().name).collect() };
        let states: Vec<Var> = STATES.iter().map(|p| p.0).collect();
        assert_eq!(names(&states), dynamics::me::STATE_NAMES);
        assert_eq!(names(&INPUTS), dynamics::me::INPUT_NAMES);
        assert_eq!(names(&OUTPUTS), dynamics::me::OUTPUT_NAMES);
        for (x, dx) in STATES {
            let (x, dx) = (x.def(), dx.def());
            assert_eq!(dx.name, format!("der({})", x.name));
            assert_eq!(dx.causality, fmi2::Causality::Local);
            let per_second = match x.unit.expect("a unit") {
                "m" => "m/s",
                "m/s" => "m/s2",
                "1" => "1/s",
                "rad/s" => "rad/s2",
                other => panic!("a state in {other}"),
            };
            assert_eq!(dx.unit, Some(per_second), "{}", dx.name);
            assert_eq!(x.nominal, Some(1.0), "{}", x.name);
        }
    }

    #[test]
    fn the_contract_names_exist() {
        let names: Vec<&str> = <Var as fmi2::Variables>::ALL
            .iter()
            .map(|v| fmi2::Variables::def(*v).name)
            .collect();
        for n in control::interface::MEASURED
            .iter()
            .chain(&control::interface::COMMANDS)
            .chain(&dynamics::EXTERNAL_INPUTS)
            .copied()
            .chain([
                "u",
                "v",
                "w",
                "roll",
                "pitch",
                "yaw",
                "submersion",
                "wave_elevation",
                "f_env_x",
                "f_env_y",
                "f_env_z",
                "x0",
                "y0",
                "z0",
                "roll0",
                "pitch0",
                "yaw0",
                "enable_wind",
                "enable_current",
                "enable_waves",
                "enable_uncertainty",
                "seed",
                "mass",
                "max_step",
            ])
        {
            assert!(names.contains(&n), "{n} is missing");
        }
    }

    /// Every parameter set to a value of its own (as fmi2SetReal and fmi2SetBoolean set them)
    /// lands in its own field: the expectation is written out here from the variable names, apart
    /// from the rows, so a row that reaches the wrong field (K_wind_x and K_wind_y swapped, say)
    /// fails it.
    #[test]
    fn every_parameter_lands_in_its_own_field() {
        let v = fmi2::distinct_parameters::<Var>();
        let r = |n: &str| fmi2::real_named(&v, n);
        let b = |n: &str| fmi2::boolean_named(&v, n);
        let mut want = Params::default();
        dynamics::by_name::vehicle_body(&mut want.vehicle, r);
        let w = &mut want.vehicle;
        (w.thrust_max, w.torque_max_xy, w.torque_max_z) =
            (r("thrust_max"), r("torque_max_xy"), r("torque_max_z"));
        let e = &mut want.env;
        dynamics::by_name::sea(e, r);
        e.rho_air = r("rho_air");
        e.wind_mean = [r("wind_mean_x"), r("wind_mean_y"), r("wind_mean_z")];
        e.k_wind = [r("K_wind_x"), r("K_wind_y"), r("K_wind_z")];
        e.current = [
            r("current_mean_x"),
            r("current_mean_y"),
            r("current_mean_z"),
        ];
        e.k_current = [r("K_current_x"), r("K_current_y"), r("K_current_z")];
        for i in 0..6 {
            let n = i + 1;
            e.uncertainty_amplitude[i] = r(&format!("uncertainty_amplitude_{n}"));
            e.uncertainty_omega[i] = r(&format!("uncertainty_omega_{n}"));
            e.uncertainty_noise[i] = r(&format!("uncertainty_noise_{n}"));
        }
        e.noise_rate = r("noise_rate");
        e.seed = fmi2::integer_named(&v, "seed") as u64;
        let s = &mut want.switches;
        (s.wind, s.current, s.waves, s.uncertainty) = (
            b("enable_wind"),
            b("enable_current"),
            b("enable_waves"),
            b("enable_uncertainty"),
        );
        assert_eq!(plant_params(&v), Ok(want));
        // The switches one at a time: each turns off its own load only.
        for (name, v) in fmi2::one_flag_flipped::<Var>() {
            let mut want = Params::default();
            let s = &mut want.switches;
            match name {
                "enable_wind" => s.wind = false,
                "enable_current" => s.current = false,
                "enable_waves" => s.waves = false,
                "enable_uncertainty" => s.uncertainty = false,
                other => panic!("a switch the test does not know: {other}"),
            }
            assert_eq!(plant_params(&v), Ok(want), "{name}");
        }
    }
}
