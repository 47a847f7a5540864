//! `Oscillator`: the export layer's test FMU. Not a part of the HAUV system.
//!
//! A forced mass–spring–damper, m·ẍ = F − k·x − c·ẋ, integrated with classic RK4 in `substeps` equal
//! sub-steps per communication step (Co-Simulation), or by the host's solver (Model Exchange: the
//! states x and v, the derivatives `der(x)` and `der(v)`, exact directional derivatives). It has a variable of every type and causality the layer handles,
//! and a tunable `fault` switch that makes the next step panic (1), discard half-way (2), produce a NaN
//! (3) or return an error (4), so that tests can drive every failure path through the C ABI.

use fmi2::{Logger, Model, ModelInfo, StepError, Values, VarDef};
use serde::{Deserialize, Serialize};

fmi2::variable_table! {
    /// The Oscillator's variables; the discriminant is the value reference.
    pub struct Var {
        Force = VarDef::real("force", 0.0).input().unit("N").doc("external force on the mass"),
        X = VarDef::real("x", 0.0).output().initial_from_parameters().unit("m").doc("position"),
        V = VarDef::real("v", 0.0).output().initial_from_parameters().unit("m/s").doc("velocity"),
        Energy = VarDef::real("energy", 0.0).output().initial_from_parameters().unit("J").doc("kinetic plus spring energy"),
        Steps = VarDef::integer("steps", 0).output().initial_from_parameters().doc("number of RK4 sub-steps taken"),
        Mass = VarDef::real("mass", 1.0).parameter().unit("kg").min(1e-9).doc("mass"),
        Stiffness = VarDef::real("k", 4.0).parameter().unit("N/m").min(0.0).doc("spring stiffness"),
        Damping = VarDef::real("c", 0.0).tunable().unit("N.s/m").min(0.0).doc("damping coefficient"),
        X0 = VarDef::real("x0", 1.0).parameter().unit("m").min(-1e6).max(1e6).doc("initial position"),
        V0 = VarDef::real("v0", 0.0).parameter().unit("m/s").min(-1e6).max(1e6).doc("initial velocity"),
        Substeps = VarDef::integer("substeps", 10).parameter().min(1.0).max(100000.0).doc("RK4 sub-steps per communication step"),
        DampingOn = VarDef::boolean("damping_on", true).tunable().doc("apply the damper"),
        Label = VarDef::string("label", "oscillator").tunable().doc("free text, echoed in log messages"),
        Fault = VarDef::integer("fault", 0).tunable().min(0.0).max(4.0).doc("fault injection for tests: 0 none, 1 panic, 2 discard, 3 NaN, 4 error"),
        DerX = VarDef::real("der(x)", 0.0).unit("m/s").doc("Model Exchange: derivative of the position"),
        DerV = VarDef::real("der(v)", 0.0).unit("m/s2").doc("Model Exchange: derivative of the velocity"),
    }
}

/// The continuous states and their derivatives (Model Exchange).
const STATES: &[(Var, Var)] = &[(Var::X, Var::DerX), (Var::V, Var::DerV)];

/// The model state: position and velocity.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Oscillator {
    x: f64,
    v: f64,
    steps: i32,
}

impl Oscillator {
    fn accel(vals: &Values<Var>, x: f64, v: f64) -> f64 {
        let c = if vals.boolean(Var::DampingOn) {
            vals.real(Var::Damping)
        } else {
            0.0
        };
        (vals.real(Var::Force) - vals.real(Var::Stiffness) * x - c * v) / vals.real(Var::Mass)
    }

    fn publish(&self, vals: &mut Values<Var>) {
        vals.set_real(Var::X, self.x);
        vals.set_real(Var::V, self.v);
        vals.set_integer(Var::Steps, self.steps);
    }

    /// The energy, a deferred output: the layer asks for it only when a getter reads it (it
    /// exercises the layer's deferred-output path).
    fn publish_energy(&self, vals: &mut Values<Var>) {
        let e = 0.5 * vals.real(Var::Mass) * self.v * self.v
            + 0.5 * vals.real(Var::Stiffness) * self.x * self.x;
        vals.set_real(Var::Energy, e);
    }
}

impl Model for Oscillator {
    type Var = Var;

    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "Oscillator",
            model_name: "Oscillator",
            description: "Forced mass-spring-damper, the fmi2 export layer's test FMU",
            author: "HAUV FMU project",
            version: "1.0",
            default_experiment: (0.0, 10.0, 0.01),
        }
    }

    fn new() -> Self {
        Self::default()
    }

    fn is_deferred(var: Var) -> bool {
        var == Var::Energy
    }

    fn complete_outputs(&mut self, vals: &mut Values<Var>, _time: f64) {
        self.publish_energy(vals);
    }

    fn continuous_states() -> &'static [(Var, Var)] {
        STATES
    }

    fn evaluate(&mut self, vals: &mut Values<Var>, t: f64) -> Result<(), String> {
        let (x, v) = (vals.real(Var::X), vals.real(Var::V));
        let a = match vals.integer(Var::Fault) {
            1 => panic!("fault injection: panic requested in the evaluation at t = {t}"),
            3 => f64::NAN,
            4 => return Err(format!("fault injection: error at t = {t}")),
            _ => Self::accel(vals, x, v),
        };
        vals.set_real(Var::DerX, v);
        vals.set_real(Var::DerV, a);
        let e = 0.5 * vals.real(Var::Mass) * v * v + 0.5 * vals.real(Var::Stiffness) * x * x;
        vals.set_real(Var::Energy, e);
        Ok(())
    }

    fn provides_directional_derivative() -> bool {
        true
    }

    /// The Jacobian of a linear model, written out: ∂ẋ/∂v = 1; ∂v̇/∂x = −k/m, ∂v̇/∂v = −c/m,
    /// ∂v̇/∂F = 1/m; ∂E/∂x = k x, ∂E/∂v = m v; a state output's derivative by its own state is 1.
    /// In Co-Simulation no output depends directly on the input.
    fn directional_derivative(
        &mut self,
        vals: &Values<Var>,
        _time: f64,
        interface: fmi2::state::Interface,
        unknowns: &[Var],
        knowns: &[Var],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), String> {
        let (m, k) = (vals.real(Var::Mass), vals.real(Var::Stiffness));
        let c = if vals.boolean(Var::DampingOn) {
            vals.real(Var::Damping)
        } else {
            0.0
        };
        let (x, v) = (vals.real(Var::X), vals.real(Var::V));
        let me = interface == fmi2::state::Interface::ModelExchange;
        let partial = |u: Var, w: Var| -> f64 {
            match (u, w) {
                _ if !me => 0.0,
                (Var::DerX, Var::V) | (Var::X, Var::X) | (Var::V, Var::V) => 1.0,
                (Var::DerV, Var::X) => -k / m,
                (Var::DerV, Var::V) => -c / m,
                (Var::DerV, Var::Force) => 1.0 / m,
                (Var::Energy, Var::X) => k * x,
                (Var::Energy, Var::V) => m * v,
                _ => 0.0,
            }
        };
        for (o, &u) in out.iter_mut().zip(unknowns) {
            *o = knowns
                .iter()
                .zip(seed)
                .map(|(&w, s)| partial(u, w) * s)
                .sum();
        }
        Ok(())
    }

    fn dependencies() -> Vec<(Var, Vec<Var>)> {
        vec![
            (Var::DerX, vec![Var::V]),
            (Var::DerV, vec![Var::X, Var::V, Var::Force]),
            (Var::X, vec![Var::X]),
            (Var::V, vec![Var::V]),
            (Var::Energy, vec![Var::X, Var::V]),
        ]
    }

    fn check_state(&self) -> Result<(), String> {
        if self.x.is_finite() && self.v.is_finite() && self.steps >= 0 {
            Ok(())
        } else {
            Err(format!(
                "x = {}, v = {}, steps = {}",
                self.x, self.v, self.steps
            ))
        }
    }

    fn initialize(
        &mut self,
        vals: &mut Values<Var>,
        _t0: f64,
        _log: &Logger,
    ) -> Result<(), String> {
        self.x = vals.real(Var::X0);
        self.v = vals.real(Var::V0);
        self.steps = 0;
        self.publish(vals);
        self.publish_energy(vals);
        Ok(())
    }

    fn do_step(
        &mut self,
        vals: &mut Values<Var>,
        t: f64,
        h: f64,
        log: &Logger,
    ) -> Result<(), StepError> {
        match vals.integer(Var::Fault) {
            1 => panic!("fault injection: panic requested at t = {t}"),
            2 => {
                return Err(StepError::Discard {
                    reason: format!("fault injection: discard requested at t = {t}"),
                    last_successful_time: t,
                });
            }
            3 => {
                self.x = f64::NAN;
                self.publish(vals);
                return Ok(());
            }
            4 => {
                return Err(StepError::Error(format!(
                    "fault injection: error at t = {t}"
                )));
            }
            _ => {}
        }
        let n = vals.integer(Var::Substeps).max(1);
        let dt = h / f64::from(n);
        for _ in 0..n {
            let (x, v) = (self.x, self.v);
            let a1 = Self::accel(vals, x, v);
            let (x2, v2) = (x + 0.5 * dt * v, v + 0.5 * dt * a1);
            let a2 = Self::accel(vals, x2, v2);
            let (x3, v3) = (x + 0.5 * dt * v2, v + 0.5 * dt * a2);
            let a3 = Self::accel(vals, x3, v3);
            let (x4, v4) = (x + dt * v3, v + dt * a3);
            let a4 = Self::accel(vals, x4, v4);
            self.x = x + dt / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4);
            self.v = v + dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
            self.steps = self.steps.wrapping_add(1);
        }
        if log.is_enabled(fmi2::Category::Calls) {
            log.info(&format!(
                "{}: x = {} at t = {}",
                vals.string(Var::Label),
                self.x,
                t + h
            ));
        }
        self.publish(vals);
        Ok(())
    }
}

fmi2::export_fmu!(Oscillator);
