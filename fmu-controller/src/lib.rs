//! `HauvController`: the HAUV cascade controller of `control` as an FMI 2.0 Co-Simulation FMU.
//!
//! The variable table (the contract of the README, every gain and limit, the nominal model) and a
//! thin [`fmi2::Model`] over [`control::Controller`].
//!
//! Timing: `fmi2DoStep(t, h)` reads the inputs (the plant's outputs at t), computes the command at t,
//! and then advances the observers, adaptive gains, integral and filters from t to t + h. The
//! outputs after the step are that command: the control to hold over [t, t + h]. The outputs do not
//! depend on the inputs directly (no feedthrough), so `dependencies=""`; run the controller before the
//! plant in a Gauss–Seidel master to get the paper's sampling with no extra delay (a Jacobi master
//! adds one step).

use control::{
    Algorithm, Command, Controller, Gains, Measurement, Mismatch, Nominal, Reference, Trajectory,
};
use dynamics::{Environment, Vehicle};
use fmi2::{Logger, Model, ModelInfo, StepError, Values, VarDef};
use nalgebra::{Vector3, Vector4};
use serde::{Deserialize, Serialize};

fmi2::variable_table! {
    /// HauvController's variables, in value-reference order: the contract's inputs and outputs,
    /// the choices of law and trajectory, and the parameter rows of `control` and `dynamics`.
    pub struct Var {
        X = VarDef::real("x", 0.0).input().unit("m").min(-1e6).max(1e6).doc("measured position x, inertial (plant output x)"),
        Y = VarDef::real("y", 0.0).input().unit("m").min(-1e6).max(1e6).doc("measured position y, inertial (plant output y)"),
        Z = VarDef::real("z", 0.0).input().unit("m").min(-1e6).max(1e6).doc("measured position z, inertial (plant output z)"),
        VX = VarDef::real("vx", 0.0).input().unit("m/s").min(-1000.0).max(1000.0).doc("measured velocity along inertial x"),
        VY = VarDef::real("vy", 0.0).input().unit("m/s").min(-1000.0).max(1000.0).doc("measured velocity along inertial y"),
        VZ = VarDef::real("vz", 0.0).input().unit("m/s").min(-1000.0).max(1000.0).doc("measured velocity along inertial z"),
        Q0 = VarDef::real("q0", 1.0).input().unit("1").min(-1.5).max(1.5).doc("measured attitude quaternion, scalar part (body to inertial)"),
        Q1 = VarDef::real("q1", 0.0).input().unit("1").min(-1.5).max(1.5).doc("measured attitude quaternion, x part (body to inertial)"),
        Q2 = VarDef::real("q2", 0.0).input().unit("1").min(-1.5).max(1.5).doc("measured attitude quaternion, y part (body to inertial)"),
        Q3 = VarDef::real("q3", 0.0).input().unit("1").min(-1.5).max(1.5).doc("measured attitude quaternion, z part (body to inertial)"),
        WX = VarDef::real("wx", 0.0).input().unit("rad/s").min(-1000.0).max(1000.0).doc("measured angular rate about body x"),
        WY = VarDef::real("wy", 0.0).input().unit("rad/s").min(-1000.0).max(1000.0).doc("measured angular rate about body y"),
        WZ = VarDef::real("wz", 0.0).input().unit("rad/s").min(-1000.0).max(1000.0).doc("measured angular rate about body z"),
        RefX = VarDef::real("x_ref", 0.0).input().unit("m").min(-1e6).max(1e6).doc("external reference x, used when trajectory = 0"),
        RefY = VarDef::real("y_ref", 0.0).input().unit("m").min(-1e6).max(1e6).doc("external reference y, used when trajectory = 0"),
        RefZ = VarDef::real("z_ref", 0.0).input().unit("m").min(-1e6).max(1e6).doc("external reference z, used when trajectory = 0"),
        YawRef = VarDef::real("yaw_ref", 0.0).input().unit("rad").display("deg").min(-1000.0).max(1000.0).doc("external desired yaw, used when trajectory = 0"),
        Thrust = VarDef::real("thrust", 0.0).output().unit("N").doc("total thrust command (saturated), computed at the step's start time"),
        TorqueX = VarDef::real("torque_x", 0.0).output().unit("N.m").doc("torque command about body x (saturated)"),
        TorqueY = VarDef::real("torque_y", 0.0).output().unit("N.m").doc("torque command about body y (saturated)"),
        TorqueZ = VarDef::real("torque_z", 0.0).output().unit("N.m").doc("torque command about body z (saturated)"),
        DesX = VarDef::real("x_des", 0.0).output().unit("m").doc("desired position x in use"),
        DesY = VarDef::real("y_des", 0.0).output().unit("m").doc("desired position y in use"),
        DesZ = VarDef::real("z_des", 0.0).output().unit("m").doc("desired position z in use"),
        RollDes = VarDef::real("roll_des", 0.0).output().unit("rad").display("deg").doc("desired roll angle"),
        PitchDes = VarDef::real("pitch_des", 0.0).output().unit("rad").display("deg").doc("desired pitch angle"),
        YawDes = VarDef::real("yaw_des", 0.0).output().unit("rad").display("deg").doc("desired yaw angle"),
        Q0Des = VarDef::real("q0_des", 0.0).output().unit("1").doc("desired quaternion component 0"),
        Q1Des = VarDef::real("q1_des", 0.0).output().unit("1").doc("desired quaternion component 1"),
        Q2Des = VarDef::real("q2_des", 0.0).output().unit("1").doc("desired quaternion component 2"),
        Q3Des = VarDef::real("q3_des", 0.0).output().unit("1").doc("desired quaternion component 3"),
        EX = VarDef::real("e_x", 0.0).output().unit("m").doc("position error x (measured minus desired)"),
        EY = VarDef::real("e_y", 0.0).output().unit("m").doc("position error y (measured minus desired)"),
        EZ = VarDef::real("e_z", 0.0).output().unit("m").doc("position error z (measured minus desired)"),
        Qe0 = VarDef::real("qe0", 0.0).output().unit("1").doc("quaternion tracking error q_d* x q, component 0"),
        Qe1 = VarDef::real("qe1", 0.0).output().unit("1").doc("quaternion tracking error q_d* x q, component 1"),
        Qe2 = VarDef::real("qe2", 0.0).output().unit("1").doc("quaternion tracking error q_d* x q, component 2"),
        Qe3 = VarDef::real("qe3", 0.0).output().unit("1").doc("quaternion tracking error q_d* x q, component 3"),
        DHatPX = VarDef::real("d_hat_p_x", 0.0).output().unit("m/s2").doc("position-loop disturbance-observer estimate, inertial x"),
        DHatPY = VarDef::real("d_hat_p_y", 0.0).output().unit("m/s2").doc("position-loop disturbance-observer estimate, inertial y"),
        DHatPZ = VarDef::real("d_hat_p_z", 0.0).output().unit("m/s2").doc("position-loop disturbance-observer estimate, inertial z"),
        DHatWX = VarDef::real("d_hat_w_x", 0.0).output().unit("rad/s2").doc("attitude-loop disturbance-observer estimate, body x"),
        DHatWY = VarDef::real("d_hat_w_y", 0.0).output().unit("rad/s2").doc("attitude-loop disturbance-observer estimate, body y"),
        DHatWZ = VarDef::real("d_hat_w_z", 0.0).output().unit("rad/s2").doc("attitude-loop disturbance-observer estimate, body z"),
        RhoHatX = VarDef::real("rho_hat_x", 0.0).output().unit("m/s2").doc("adaptive switching gain rho_hat, x"),
        RhoHatY = VarDef::real("rho_hat_y", 0.0).output().unit("m/s2").doc("adaptive switching gain rho_hat, y"),
        RhoHatZ = VarDef::real("rho_hat_z", 0.0).output().unit("m/s2").doc("adaptive switching gain rho_hat, z"),
        EtaPX = VarDef::real("eta_p_x", 0.0).output().unit("1").doc("position-loop learning rate, x"),
        EtaPY = VarDef::real("eta_p_y", 0.0).output().unit("1").doc("position-loop learning rate, y"),
        EtaPZ = VarDef::real("eta_p_z", 0.0).output().unit("1").doc("position-loop learning rate, z"),
        EtaQX = VarDef::real("eta_q_x", 0.0).output().unit("1").doc("attitude-loop learning rate, body x"),
        EtaQY = VarDef::real("eta_q_y", 0.0).output().unit("1").doc("attitude-loop learning rate, body y"),
        EtaQZ = VarDef::real("eta_q_z", 0.0).output().unit("1").doc("attitude-loop learning rate, body z"),
        SX = VarDef::real("s_x", 0.0).output().unit("m/s").doc("sliding variable, x"),
        SY = VarDef::real("s_y", 0.0).output().unit("m/s").doc("sliding variable, y"),
        SZ = VarDef::real("s_z", 0.0).output().unit("m/s").doc("sliding variable, z"),
        ANomX = VarDef::real("a_nom_x", 0.0).output().unit("m/s2").doc("nominal-model acceleration with the applied thrust, inertial x (plant ax minus this is the true lumped disturbance)"),
        ANomY = VarDef::real("a_nom_y", 0.0).output().unit("m/s2").doc("nominal-model acceleration with the applied thrust, inertial y (plant ax minus this is the true lumped disturbance)"),
        ANomZ = VarDef::real("a_nom_z", 0.0).output().unit("m/s2").doc("nominal-model acceleration with the applied thrust, inertial z (plant ax minus this is the true lumped disturbance)"),
        DwNomX = VarDef::real("dw_nom_x", 0.0).output().unit("rad/s2").doc("nominal-model angular acceleration with the applied torque, body x"),
        DwNomY = VarDef::real("dw_nom_y", 0.0).output().unit("rad/s2").doc("nominal-model angular acceleration with the applied torque, body y"),
        DwNomZ = VarDef::real("dw_nom_z", 0.0).output().unit("rad/s2").doc("nominal-model angular acceleration with the applied torque, body z"),
        Saturated = VarDef::boolean("saturated", false).output().doc("true when the thrust or a torque command was clamped"),
        Algorithm = VarDef::integer("algorithm", 1).parameter().min(1.0).max(3.0).doc("control law: 1 proposed (DO-enhanced adaptive terminal SMC and feed-forward PD), 2 DO removed (the same laws without the disturbance observers), 3 PID-PD baseline"),
        TrajectoryP = VarDef::integer("trajectory", 1).parameter().min(0.0).max(2.0).doc("0 external reference inputs, 1 spiral climb (case 1), 2 vertical climb (case 2)"),
        ModelMismatch = VarDef::boolean("model_mismatch", true).parameter().doc("use the spec's model mismatch in the nominal model (the factors mismatch_added_mass, mismatch_damping and mismatch_volume on the added masses, the damping and the volume)"),
        params(control::GAINS),
        params(control::SHAPER),
        params(control::ATTITUDE_FILTER),
        params(dynamics::VEHICLE_BODY, "(of the nominal model)"),
        params(dynamics::MEDIUM, "(of the nominal model)"),
        params(control::MISMATCH),
        RefVX = VarDef::real("vx_ref", 0.0).input().unit("m/s").min(-1000.0).max(1000.0).doc("feed-forward velocity of the external reference, inertial x (trajectory = 0; 0 for a fixed point)"),
        RefVY = VarDef::real("vy_ref", 0.0).input().unit("m/s").min(-1000.0).max(1000.0).doc("feed-forward velocity of the external reference, inertial y (trajectory = 0)"),
        RefVZ = VarDef::real("vz_ref", 0.0).input().unit("m/s").min(-1000.0).max(1000.0).doc("feed-forward velocity of the external reference, inertial z (trajectory = 0)"),
        RefAX = VarDef::real("ax_ref", 0.0).input().unit("m/s2").min(-1000.0).max(1000.0).doc("feed-forward acceleration of the external reference, inertial x (trajectory = 0)"),
        RefAY = VarDef::real("ay_ref", 0.0).input().unit("m/s2").min(-1000.0).max(1000.0).doc("feed-forward acceleration of the external reference, inertial y (trajectory = 0)"),
        RefAZ = VarDef::real("az_ref", 0.0).input().unit("m/s2").min(-1000.0).max(1000.0).doc("feed-forward acceleration of the external reference, inertial z (trajectory = 0)"),
        ForceLimited = VarDef::boolean("force_limited", false).output().doc("true when the virtual force was limited (vertical floor uz_min or total tilt tilt_max) or the thrust clamped; the adaptive gains hold still then (they leak instead while the attitude lags by more than rho_leak_lag)"),
    }
}

use Var as V;

fn r(v: &Values<Var>, x: Var) -> f64 {
    v.real(x)
}

/// Gains, nominal model, algorithm and trajectory from the parameter values.
pub fn configure(v: &Values<Var>) -> Result<(Controller, Trajectory), String> {
    let algorithm = Algorithm::from_code(v.integer(V::Algorithm)).ok_or_else(|| {
        format!(
            "algorithm = {}: use {}",
            v.integer(V::Algorithm),
            Algorithm::choices()
        )
    })?;
    let trajectory = Trajectory::from_code(v.integer(V::TrajectoryP)).ok_or_else(|| {
        format!(
            "trajectory = {}: use 0 (external reference), 1 (spiral climb) or 2 (vertical climb)",
            v.integer(V::TrajectoryP)
        )
    })?;
    let mut gains = Gains::default();
    v.apply(control::GAINS, &mut gains)?;
    v.apply(control::SHAPER, &mut gains.shaper)?;
    v.apply(control::ATTITUDE_FILTER, &mut gains.attitude_filter)?;
    control::validate(&gains).map_err(|e| e.to_string())?;
    // The nominal vehicle: the body of this FMU's rows with the vehicle's actuator limits (the
    // controller's own limits are gains).
    let mut truth = Vehicle::default();
    v.apply(dynamics::VEHICLE_BODY, &mut truth)?;
    let mut env = Environment::default();
    v.apply(dynamics::MEDIUM, &mut env)?;
    let check = dynamics::Params {
        vehicle: truth.clone(),
        env: env.clone(),
        switches: dynamics::Switches::NONE,
    };
    check
        .validate()
        .map_err(|e| format!("nominal model: {e}"))?;
    let mismatch = if v.boolean(V::ModelMismatch) {
        let mut m = Mismatch::NONE;
        v.apply(control::MISMATCH, &mut m)?;
        m.validate().map_err(|e| e.to_string())?;
        m
    } else {
        Mismatch::NONE
    };
    let nominal = Nominal::of(&truth, &env, mismatch);
    Ok((Controller::new(algorithm, gains, nominal), trajectory))
}

/// The model behind the FMU.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct HauvController {
    controller: Option<Controller>,
    trajectory: Trajectory,
    /// Whether a step has been taken since initialization (see [`HauvController::first_step_grace`]).
    stepped: bool,
}

fn measurement(v: &Values<Var>) -> Measurement {
    Measurement {
        p: Vector3::new(r(v, V::X), r(v, V::Y), r(v, V::Z)),
        v: Vector3::new(r(v, V::VX), r(v, V::VY), r(v, V::VZ)),
        q: Vector4::new(r(v, V::Q0), r(v, V::Q1), r(v, V::Q2), r(v, V::Q3)),
        w: Vector3::new(r(v, V::WX), r(v, V::WY), r(v, V::WZ)),
    }
}

fn publish(v: &mut Values<Var>, c: &Command) {
    let set3 = |v: &mut Values<Var>, vars: [Var; 3], x: &Vector3<f64>| {
        for (k, var) in vars.into_iter().enumerate() {
            v.set_real(var, x[k]);
        }
    };
    let set4 = |v: &mut Values<Var>, vars: [Var; 4], x: &Vector4<f64>| {
        for (k, var) in vars.into_iter().enumerate() {
            v.set_real(var, x[k]);
        }
    };
    v.set_real(V::Thrust, c.thrust);
    set3(v, [V::TorqueX, V::TorqueY, V::TorqueZ], &c.torque);
    set3(v, [V::DesX, V::DesY, V::DesZ], &c.p_des);
    set3(v, [V::RollDes, V::PitchDes, V::YawDes], &c.euler_des);
    set4(v, [V::Q0Des, V::Q1Des, V::Q2Des, V::Q3Des], &c.q_des);
    set3(v, [V::EX, V::EY, V::EZ], &c.e);
    set4(v, [V::Qe0, V::Qe1, V::Qe2, V::Qe3], &c.q_err);
    set3(v, [V::DHatPX, V::DHatPY, V::DHatPZ], &c.d_hat_p);
    set3(v, [V::DHatWX, V::DHatWY, V::DHatWZ], &c.d_hat_w);
    set3(v, [V::RhoHatX, V::RhoHatY, V::RhoHatZ], &c.rho_hat);
    set3(v, [V::EtaPX, V::EtaPY, V::EtaPZ], &c.eta_p);
    set3(v, [V::EtaQX, V::EtaQY, V::EtaQZ], &c.eta_q);
    set3(v, [V::SX, V::SY, V::SZ], &c.s);
    set3(v, [V::ANomX, V::ANomY, V::ANomZ], &c.a_nominal);
    set3(v, [V::DwNomX, V::DwNomY, V::DwNomZ], &c.dw_nominal);
    v.set_boolean(V::Saturated, c.saturated);
    v.set_boolean(V::ForceLimited, c.force_limited);
}

impl HauvController {
    /// Some masters step every FMU once before they pass any output on (fmpy's SSP runner sets
    /// every connected input to 0 and steps): the controller then sees the quaternion (0, 0, 0, 0).
    /// On the first step after initialization only, such a measurement (norm below 1e-12: the
    /// zeros such a master sets, not a measurement that is merely poor) gives a
    /// zero command (thrust and torques 0, the controller's state not advanced) and a logged
    /// warning; from the second step on it is an error, as a disconnected input must be.
    fn first_step_grace(v: &mut Values<Var>, t: f64, log: &Logger) -> bool {
        let qn = measurement(v).q.norm();
        if qn >= 1e-12 {
            return false;
        }
        log.warning(&format!(
            "fmi2DoStep at t = {t}: the measured quaternion has norm {qn}: its inputs are not set \
             yet (a master that steps before it passes outputs on); zero thrust and torques for \
             this first step; from the next step on this is an error"
        ));
        for var in [V::Thrust, V::TorqueX, V::TorqueY, V::TorqueZ] {
            v.set_real(var, 0.0);
        }
        true
    }

    fn command(&mut self, v: &Values<Var>, t: f64, dt: f64) -> Result<Command, String> {
        let m = measurement(v);
        let qn = m.q.norm();
        if !(0.5..=1.5).contains(&qn) {
            return Err(format!(
                "the measured quaternion (q0..q3 = {:?}) has norm {qn}, not 1: are the inputs connected?",
                m.q.as_slice()
            ));
        }
        let ext = Reference {
            p: Vector3::new(r(v, V::RefX), r(v, V::RefY), r(v, V::RefZ)),
            v: Vector3::new(r(v, V::RefVX), r(v, V::RefVY), r(v, V::RefVZ)),
            a: Vector3::new(r(v, V::RefAX), r(v, V::RefAY), r(v, V::RefAZ)),
            yaw: r(v, V::YawRef),
        };
        let ctl = self
            .controller
            .as_mut()
            .ok_or_else(|| "the controller was not initialized".to_string())?;
        Ok(ctl.track(&m, self.trajectory, &ext, t, dt))
    }
}

impl Model for HauvController {
    type Var = Var;

    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "HauvController",
            model_name: "HauvController",
            description: "Cascade controller of the coaxial HAUV: disturbance-observer-enhanced adaptive \
                          terminal sliding-mode position loop and quaternion feedforward PD attitude \
                          loop with learning-rate gains; also the observer-free variant and the PID-PD \
                          baseline (after Lu et al., Appl. Sci. 2025, 15(2), 703)",
            author: "HAUV FMU project",
            version: env!("CARGO_PKG_VERSION"),
            default_experiment: (0.0, 50.0, 0.002),
        }
    }

    fn new() -> Self {
        HauvController {
            controller: None,
            trajectory: Trajectory::Spiral,
            stepped: false,
        }
    }

    fn initialize(&mut self, v: &mut Values<Var>, t0: f64, _log: &Logger) -> Result<(), String> {
        let (ctl, traj) = configure(v)?;
        self.controller = Some(ctl);
        self.trajectory = traj;
        self.stepped = false;
        // The initial outputs are the command for the initial inputs; nothing advances.
        let c = self.command(v, t0, 0.0)?;
        publish(v, &c);
        Ok(())
    }

    fn do_step(
        &mut self,
        v: &mut Values<Var>,
        t: f64,
        h: f64,
        log: &Logger,
    ) -> Result<(), StepError> {
        let first = !self.stepped;
        self.stepped = true;
        if first && Self::first_step_grace(v, t, log) {
            return Ok(());
        }
        let c = self.command(v, t, h).map_err(StepError::Error)?;
        publish(v, &c);
        Ok(())
    }

    fn check_state(&self) -> Result<(), String> {
        match &self.controller {
            Some(c) => c.check().map_err(|e| e.to_string()),
            None => Ok(()),
        }
    }

    fn documentation() -> &'static str {
        include_str!("documentation.html")
    }
}

fmi2::export_fmu!(HauvController);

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
        let (ctl, traj) = configure(&v).unwrap();
        assert_eq!(traj, Trajectory::Spiral);
        assert_eq!(ctl.algorithm, Algorithm::Proposed);
        assert_eq!(ctl.gains, Gains::default());
        assert_eq!(ctl.nominal, Nominal::default());
        let md = fmi2::model_description::<HauvController>(None).unwrap();
        assert!(md.validate().is_empty(), "{:?}", md.validate());
    }

    #[test]
    fn the_algorithm_variable_lists_every_algorithm() {
        let d = fmi2::Variables::def(V::Algorithm);
        let codes: Vec<i32> = Algorithm::ALL.iter().map(|a| a.code()).collect();
        assert_eq!(codes, [1, 2, 3]);
        assert_eq!((d.min, d.max), (Some(1.0), Some(3.0)));
        for a in Algorithm::ALL {
            assert_eq!(Algorithm::from_code(a.code()), Some(a));
            let item = format!("{} {}", a.code(), a.label());
            assert!(
                d.description.contains(&item),
                "{item} is not in the description"
            );
        }
        assert_eq!(Algorithm::from_code(0), None);
        assert_eq!(
            Algorithm::choices(),
            "1 (proposed), 2 (DO removed) or 3 (PID-PD baseline)"
        );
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
            .copied()
            .chain([
                "x_ref",
                "y_ref",
                "z_ref",
                "yaw_ref",
                "vx_ref",
                "vy_ref",
                "vz_ref",
                "ax_ref",
                "ay_ref",
                "az_ref",
                "x_des",
                "y_des",
                "z_des",
                "roll_des",
                "pitch_des",
                "yaw_des",
                "q0_des",
                "q1_des",
                "q2_des",
                "q3_des",
                "e_x",
                "e_y",
                "e_z",
                "algorithm",
                "trajectory",
            ])
        {
            assert!(names.contains(&n), "{n} is missing");
        }
    }

    /// Every parameter set to a value of its own (as fmi2SetReal and fmi2SetBoolean set them)
    /// lands in its own field: the expectation is written out here from the variable names, apart
    /// from the rows, so a row that reaches the wrong field fails it.
    #[test]
    fn every_parameter_lands_in_its_own_field() {
        let mut v = fmi2::distinct_parameters::<Var>();
        v.set_boolean(V::ModelMismatch, true);
        let r = |n: &str| fmi2::real_named(&v, n);
        let b = |n: &str| fmi2::boolean_named(&v, n);
        let xyz = |p: &str| {
            [
                r(&format!("{p}_x")),
                r(&format!("{p}_y")),
                r(&format!("{p}_z")),
            ]
        };
        let mut g = Gains::default();
        (g.lambda, g.beta0, g.k) = (xyz("lambda"), xyz("beta0"), xyz("k"));
        (g.gamma, g.e0, g.eps_b, g.gamma_rho) = (r("gamma"), r("e0"), r("eps_b"), r("gamma_rho"));
        (g.sigma, g.rho0, g.rho_leak_lag, g.eta_max) =
            (r("sigma"), r("rho0"), r("rho_leak_lag"), r("eta_max"));
        (g.a_e, g.a_edot, g.l1, g.l2) = (r("a_e"), r("a_edot"), r("L1"), r("L2"));
        (g.kp0, g.kd) = (xyz("Kp0"), xyz("Kd"));
        (g.b_e, g.b_w, g.l1q, g.l2q, g.tau_f) =
            (r("b_e"), r("b_w"), r("L1q"), r("L2q"), r("tau_f"));
        (g.thrust_max, g.torque_max) = (r("thrust_max"), xyz("torque_max"));
        (g.tilt_max, g.tilt_max_water, g.uz_min) =
            (r("tilt_max"), r("tilt_max_water"), r("uz_min"));
        g.water_attitude_gain = [r("kp_water_factor"), r("kd_water_factor")];
        (g.pid_kp, g.pid_kd, g.pid_ki) = (xyz("pid_kp"), xyz("pid_kd"), xyz("pid_ki"));
        let sh = &mut g.shaper;
        (sh.enabled, sh.bandwidth, sh.capture) =
            (b("ref_shaping"), r("ref_bandwidth"), r("ref_capture"));
        sh.speed_max = [r("ref_speed_max_water"), r("ref_speed_max_air")];
        sh.accel_max = [r("ref_accel_max_water"), r("ref_accel_max_air")];
        let f = &mut g.attitude_filter;
        (f.enabled, f.k_q, f.k_w, f.braking) = (
            b("attitude_filter"),
            r("att_k_q"),
            r("att_k_w"),
            b("att_braking"),
        );
        f.rate_max = [r("att_rate_max_water"), r("att_rate_max_air")];
        f.accel_max = [r("att_accel_max_water"), r("att_accel_max_air")];
        let mut truth = Vehicle::default();
        dynamics::by_name::vehicle_body(&mut truth, r);
        let mut env = Environment::default();
        (env.rho_water, env.gravity) = (r("rho_water"), r("g"));
        let mismatch = Mismatch {
            added_mass: r("mismatch_added_mass"),
            damping: r("mismatch_damping"),
            volume: r("mismatch_volume"),
        };
        let (ctl, _) = configure(&v).unwrap();
        assert_eq!(ctl.gains, g);
        assert_eq!(ctl.nominal, Nominal::of(&truth, &env, mismatch));
        // The switches one at a time: each changes its own field only.
        for (name, v) in fmi2::one_flag_flipped::<Var>() {
            let (ctl, _) = configure(&v).unwrap();
            let (mut g, mut nominal) = (Gains::default(), Nominal::default());
            match name {
                "ref_shaping" => g.shaper.enabled = false,
                "attitude_filter" => g.attitude_filter.enabled = false,
                "att_braking" => g.attitude_filter.braking = false,
                "model_mismatch" => {
                    nominal =
                        Nominal::of(&Vehicle::default(), &Environment::default(), Mismatch::NONE)
                }
                other => panic!("a switch the test does not know: {other}"),
            }
            assert_eq!((ctl.gains, ctl.nominal), (g, nominal), "{name}");
        }
    }
}
