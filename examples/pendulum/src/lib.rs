//! `Pendulum`: the worked example of `docs/export-your-own.md`. A point mass on a massless rod,
//! damped at the pivot and driven by a torque there:
//!
//! m L² θ̈ = τ − c θ̇ − m g L sin θ
//!
//! with θ the angle from the downward vertical. The physics is the function [`derivative`], which
//! knows nothing of FMI; the FMU is the variable table, the state and the `impl fmi2::Model` that
//! integrates the derivative with classic RK4 in whole sub-steps of at most `max_step`
//! (Co-Simulation) and hands the same derivative to the host's solver (Model Exchange: the states
//! θ and ω, their derivatives `der(theta)` and `der(omega)`).

use fmi2::{Logger, Model, ModelInfo, StepError, Values, VarDef};
use serde::{Deserialize, Serialize};

fmi2::variable_table! {
    /// Pendulum's variables, in value-reference order.
    pub struct Var {
        Torque = VarDef::real("torque", 0.0).input().unit("N.m").min(-1e3).max(1e3)
            .doc("torque applied at the pivot"),
        Theta = VarDef::real("theta", 0.0).output().unit("rad").initial_from_parameters()
            .nominal(1.0).doc("angle from the downward vertical"),
        Omega = VarDef::real("omega", 0.0).output().unit("rad/s").initial_from_parameters()
            .nominal(1.0).doc("angular rate"),
        X = VarDef::real("x", 0.0).output().unit("m").initial_from_parameters()
            .doc("horizontal position of the mass, from the pivot"),
        Y = VarDef::real("y", 0.0).output().unit("m").initial_from_parameters()
            .doc("vertical position of the mass, from the pivot (up positive)"),
        Length = VarDef::real("length", 1.0).parameter().unit("m").min(1e-3).max(1e3)
            .doc("rod length L"),
        Mass = VarDef::real("mass", 1.0).parameter().unit("kg").min(1e-6).max(1e6)
            .doc("point mass m"),
        Damping = VarDef::real("damping", 0.1).parameter().unit("N.m.s").min(0.0).max(1e6)
            .doc("damping c at the pivot"),
        Gravity = VarDef::real("g", 9.81).parameter().unit("m/s2").min(0.0).max(100.0)
            .doc("gravitational acceleration"),
        Theta0 = VarDef::real("theta0", 1.0).parameter().unit("rad").min(-10.0).max(10.0)
            .doc("initial angle"),
        Omega0 = VarDef::real("omega0", 0.0).parameter().unit("rad/s").min(-1e3).max(1e3)
            .doc("initial angular rate"),
        MaxStep = VarDef::real("max_step", 1e-3).parameter().unit("s").min(1e-6).max(1.0)
            .doc("longest RK4 sub-step"),
        DerTheta = VarDef::real("der(theta)", 0.0).unit("rad/s")
            .doc("Model Exchange: time derivative of the angle"),
        DerOmega = VarDef::real("der(omega)", 0.0).unit("rad/s2")
            .doc("Model Exchange: time derivative of the angular rate"),
    }
}

/// The continuous states and their derivative variables, in the order of the state vector.
const STATES: &[(Var, Var)] = &[(Var::Theta, Var::DerTheta), (Var::Omega, Var::DerOmega)];

/// The pendulum's constants.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    /// Rod length L, m.
    pub length: f64,
    /// Point mass m, kg.
    pub mass: f64,
    /// Damping c at the pivot, N·m·s.
    pub damping: f64,
    /// Gravitational acceleration g, m/s².
    pub g: f64,
}

/// (θ̇, ω̇) of the state (θ, ω) under the torque τ: m L² ω̇ = τ − c ω − m g L sin θ.
pub fn derivative(p: &Params, theta: f64, omega: f64, torque: f64) -> (f64, f64) {
    let inertia = p.mass * p.length * p.length;
    let accel = (torque - p.damping * omega - p.mass * p.g * p.length * theta.sin()) / inertia;
    (omega, accel)
}

/// One classic RK4 step of length `h` with the torque held.
pub fn rk4(p: &Params, (theta, omega): (f64, f64), torque: f64, h: f64) -> (f64, f64) {
    let k1 = derivative(p, theta, omega, torque);
    let k2 = derivative(p, theta + h / 2.0 * k1.0, omega + h / 2.0 * k1.1, torque);
    let k3 = derivative(p, theta + h / 2.0 * k2.0, omega + h / 2.0 * k2.1, torque);
    let k4 = derivative(p, theta + h * k3.0, omega + h * k3.1, torque);
    (
        theta + h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0),
        omega + h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1),
    )
}

/// The FMU's model: the parameters fixed at initialization and the state.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Pendulum {
    params: Params,
    max_step: f64,
    theta: f64,
    omega: f64,
}

impl Pendulum {
    fn publish(&self, vals: &mut Values<Var>) {
        vals.set_real(Var::Theta, self.theta);
        vals.set_real(Var::Omega, self.omega);
        self.publish_position(vals, self.theta);
    }

    fn publish_position(&self, vals: &mut Values<Var>, theta: f64) {
        vals.set_real(Var::X, self.params.length * theta.sin());
        vals.set_real(Var::Y, -self.params.length * theta.cos());
    }
}

impl Model for Pendulum {
    type Var = Var;

    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "Pendulum",
            model_name: "Pendulum",
            description: "Damped pendulum driven by a torque at its pivot, the worked example of the export layer",
            author: "HAUV FMU project",
            version: "1.0",
            default_experiment: (0.0, 10.0, 0.01),
        }
    }

    fn new() -> Self {
        Self {
            params: Params {
                length: 1.0,
                mass: 1.0,
                damping: 0.1,
                g: 9.81,
            },
            max_step: 1e-3,
            theta: 0.0,
            omega: 0.0,
        }
    }

    fn initialize(
        &mut self,
        vals: &mut Values<Var>,
        _t0: f64,
        _log: &Logger,
    ) -> Result<(), String> {
        self.params = Params {
            length: vals.real(Var::Length),
            mass: vals.real(Var::Mass),
            damping: vals.real(Var::Damping),
            g: vals.real(Var::Gravity),
        };
        self.max_step = vals.real(Var::MaxStep);
        self.theta = vals.real(Var::Theta0);
        self.omega = vals.real(Var::Omega0);
        self.publish(vals);
        Ok(())
    }

    fn do_step(
        &mut self,
        vals: &mut Values<Var>,
        _t: f64,
        h: f64,
        _log: &Logger,
    ) -> Result<(), StepError> {
        // Whole sub-steps of at most max_step; the count is bounded by the layer's checks of h and
        // max_step (at most 100 s / 1 µs).
        let n = (h / self.max_step).ceil().max(1.0) as u64;
        let dt = h / n as f64;
        let torque = vals.real(Var::Torque);
        let mut state = (self.theta, self.omega);
        for _ in 0..n {
            state = rk4(&self.params, state, torque, dt);
        }
        (self.theta, self.omega) = state;
        self.publish(vals);
        Ok(())
    }

    fn continuous_states() -> &'static [(Var, Var)] {
        STATES
    }

    /// Model Exchange: the host's solver owns θ and ω (they are in the table); the derivatives
    /// and the position follow from them and the torque.
    fn evaluate(&mut self, vals: &mut Values<Var>, _t: f64) -> Result<(), String> {
        let (theta, omega) = (vals.real(Var::Theta), vals.real(Var::Omega));
        let (d_theta, d_omega) = derivative(&self.params, theta, omega, vals.real(Var::Torque));
        vals.set_real(Var::DerTheta, d_theta);
        vals.set_real(Var::DerOmega, d_omega);
        self.publish_position(vals, theta);
        Ok(())
    }

    /// What each derivative and output is a function of (ModelStructure's dependencies): without
    /// them an importer must assume every state and input.
    fn dependencies() -> Vec<(Var, Vec<Var>)> {
        vec![
            (Var::DerTheta, vec![Var::Omega]),
            (Var::DerOmega, vec![Var::Theta, Var::Omega, Var::Torque]),
            (Var::Theta, vec![Var::Theta]),
            (Var::Omega, vec![Var::Omega]),
            (Var::X, vec![Var::Theta]),
            (Var::Y, vec![Var::Theta]),
        ]
    }
}

fmi2::export_fmu!(Pendulum);

#[cfg(test)]
mod tests {
    use super::*;

    const P: Params = Params {
        length: 2.0,
        mass: 0.5,
        damping: 0.0,
        g: 9.81,
    };

    #[test]
    fn small_swings_have_the_period_of_the_linear_pendulum() {
        // θ(t) = θ0 cos(√(g/L) t) for small θ0: after one period it is back at θ0.
        let period = 2.0 * std::f64::consts::PI * (P.length / P.g).sqrt();
        let n = 100_000;
        let mut s = (1e-3, 0.0);
        for _ in 0..n {
            s = rk4(&P, s, 0.0, period / n as f64);
        }
        assert!((s.0 - 1e-3).abs() < 1e-9, "{s:?}");
    }

    #[test]
    fn without_damping_the_energy_is_kept_and_with_it_it_falls() {
        let energy = |p: &Params, (th, om): (f64, f64)| {
            0.5 * p.mass * (p.length * om).powi(2) - p.mass * p.g * p.length * th.cos()
        };
        let mut s = (1.0, 0.0);
        let e0 = energy(&P, s);
        for _ in 0..10_000 {
            s = rk4(&P, s, 0.0, 1e-3);
        }
        assert!((energy(&P, s) - e0).abs() < 1e-9 * e0.abs());
        let damped = Params { damping: 0.5, ..P };
        let mut s = (1.0, 0.0);
        for _ in 0..10_000 {
            s = rk4(&damped, s, 0.0, 1e-3);
        }
        assert!(energy(&damped, s) < e0 - 0.1);
    }

    #[test]
    fn a_torque_holds_it_where_gravity_balances_it() {
        // τ = m g L sin θ holds the pendulum at θ.
        let th = 0.3;
        let (_, accel) = derivative(&P, th, 0.0, P.mass * P.g * P.length * th.sin());
        assert!(accel.abs() < 1e-12);
    }
}
