//! Controller gains, limits and the nominal model (spec §8 "model mismatch", §9–12; all values
//! [RECON] stand-ins for the paper's lost Table 1).

use dynamics::{Environment, Vehicle};
use serde::{Deserialize, Serialize};

/// Which control law runs (interface.md: Integer `algorithm`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Algorithm {
    /// 1: DO-enhanced adaptive terminal SMC + quaternion feedforward PD (the paper's controller).
    Proposed,
    /// 2: the same with the disturbance observers removed from the laws (they still run, for plots).
    NoObserver,
    /// 3: the PID–PD baseline [16].
    Baseline,
}

impl Algorithm {
    /// From the FMU's integer code.
    pub fn from_code(n: i32) -> Option<Self> {
        match n {
            1 => Some(Algorithm::Proposed),
            2 => Some(Algorithm::NoObserver),
            3 => Some(Algorithm::Baseline),
            _ => None,
        }
    }
}

/// Every gain and limit of the cascade (spec §12 "Controller defaults").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Gains {
    /// Sliding-surface linear gain Λ (diagonal), 1/s.
    pub lambda: [f64; 3],
    /// Base learning-rate gain β0 of the terminal term.
    pub beta0: [f64; 3],
    /// Terminal exponent γ, 0 < γ < 1.
    pub gamma: f64,
    /// Singularity guard e0, m.
    pub e0: f64,
    /// Reaching gain K (diagonal), 1/s.
    pub k: [f64; 3],
    /// Boundary layer ε_b of tanh(s/ε_b), m/s.
    pub eps_b: f64,
    /// Adaptation rate γ_ρ.
    pub gamma_rho: f64,
    /// σ-modification σ, 1/s.
    pub sigma: f64,
    /// Initial adaptive gain ρ0, m/s².
    pub rho0: f64,
    /// Largest learning rate η_max.
    pub eta_max: f64,
    /// Learning-rate weight of |e|, 1/m.
    pub a_e: f64,
    /// Learning-rate weight of |ė|, s/m.
    pub a_edot: f64,
    /// Position-DO gains L1 (1/s), L2 (1/s²).
    pub l1: f64,
    /// See `l1`.
    pub l2: f64,
    /// Base attitude P gain Kp0, N·m.
    pub kp0: [f64; 3],
    /// Attitude D gain Kd, N·m·s.
    pub kd: [f64; 3],
    /// Attitude learning-rate weight of |q_ev|.
    pub b_e: f64,
    /// Attitude learning-rate weight of |ω_e|, s.
    pub b_w: f64,
    /// Attitude-DO gains L1q (1/s), L2q (1/s²).
    pub l1q: f64,
    /// See `l1q`.
    pub l2q: f64,
    /// Time constant of the desired-rate filters τ_f, s.
    pub tau_f: f64,
    /// Largest thrust T_max, N.
    pub thrust_max: f64,
    /// Torque limits |τx|, |τy|, |τz|, N·m.
    pub torque_max: [f64; 3],
    /// Clamp on the desired roll and pitch, rad.
    pub tilt_max: f64,
    /// Baseline PID: K_P (1/s²), K_D (1/s), K_I (1/s³), diagonal.
    pub pid_kp: [f64; 3],
    /// See `pid_kp`.
    pub pid_kd: [f64; 3],
    /// See `pid_kp`.
    pub pid_ki: [f64; 3],
}

impl Default for Gains {
    fn default() -> Self {
        Gains {
            lambda: [0.8, 0.8, 1.0],
            beta0: [0.3, 0.3, 0.3],
            gamma: 0.6,
            e0: 0.01,
            k: [1.5, 1.5, 2.0],
            eps_b: 0.05,
            gamma_rho: 2.0,
            sigma: 0.2,
            rho0: 0.01,
            eta_max: 1.0,
            a_e: 2.0,
            a_edot: 2.0,
            l1: 8.0,
            l2: 40.0,
            kp0: [4.0, 4.0, 0.2],
            kd: [0.6, 0.6, 0.03],
            b_e: 5.0,
            b_w: 1.0,
            l1q: 15.0,
            l2q: 80.0,
            tau_f: 0.05,
            thrust_max: 54.0,
            torque_max: [3.0, 3.0, 0.3],
            tilt_max: std::f64::consts::FRAC_PI_3,
            pid_kp: [1.2, 1.2, 2.0],
            pid_kd: [2.0, 2.0, 2.5],
            pid_ki: [0.1, 0.1, 0.2],
        }
    }
}

/// The controller's nominal model of the vehicle: the plant's structure with mismatched
/// hydrodynamics (spec §8: M̂_A = 1.2 M_A, d̂ = 0.8 d, V̂ = 0.98 V; m and I exact).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Nominal {
    /// Nominal vehicle.
    pub vehicle: Vehicle,
    /// Densities and gravity (wind, current, waves are unknown to the controller).
    pub env: Environment,
}

/// Factors of the spec's model mismatch.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Mismatch {
    /// Factor on the added masses.
    pub added_mass: f64,
    /// Factor on the water and air damping.
    pub damping: f64,
    /// Factor on the volume.
    pub volume: f64,
}

impl Mismatch {
    /// The spec's mismatch.
    pub const SPEC: Mismatch = Mismatch {
        added_mass: 1.2,
        damping: 0.8,
        volume: 0.98,
    };
    /// No mismatch: the controller knows the plant exactly.
    pub const NONE: Mismatch = Mismatch {
        added_mass: 1.0,
        damping: 1.0,
        volume: 1.0,
    };
}

impl Nominal {
    /// The nominal model of `truth` with the given mismatch.
    pub fn of(truth: &Vehicle, env: &Environment, m: Mismatch) -> Self {
        let mut v = truth.clone();
        for a in &mut v.added_mass {
            *a *= m.added_mass;
        }
        for d in v.damping_water.iter_mut().chain(v.damping_air.iter_mut()) {
            *d *= m.damping;
        }
        v.volume *= m.volume;
        Nominal {
            vehicle: v,
            env: env.clone(),
        }
    }
}

impl Default for Nominal {
    fn default() -> Self {
        Nominal::of(&Vehicle::default(), &Environment::default(), Mismatch::SPEC)
    }
}

/// Check the gains; the error names the first bad one.
pub fn validate(g: &Gains) -> Result<(), String> {
    let positive: [(&str, f64); 14] = [
        ("gamma", g.gamma),
        ("e0", g.e0),
        ("eps_b", g.eps_b),
        ("gamma_rho", g.gamma_rho),
        ("l1", g.l1),
        ("l2", g.l2),
        ("l1q", g.l1q),
        ("l2q", g.l2q),
        ("tau_f", g.tau_f),
        ("thrust_max", g.thrust_max),
        ("tilt_max", g.tilt_max),
        ("a_e", g.a_e),
        ("a_edot", g.a_edot),
        ("b_e", g.b_e),
    ];
    for (n, x) in positive {
        if !(x.is_finite() && x > 0.0) {
            return Err(format!("{n} = {x} must be positive"));
        }
    }
    if g.gamma >= 1.0 {
        return Err(format!("gamma = {} must lie in (0, 1)", g.gamma));
    }
    if g.tilt_max >= std::f64::consts::FRAC_PI_2 {
        return Err(format!("tilt_max = {} must be below pi/2", g.tilt_max));
    }
    let non_negative: [(&str, f64); 5] = [
        ("sigma", g.sigma),
        ("rho0", g.rho0),
        ("eta_max", g.eta_max),
        ("b_w", g.b_w),
        ("eta_max", g.eta_max),
    ];
    for (n, x) in non_negative {
        if !(x.is_finite() && x >= 0.0) {
            return Err(format!("{n} = {x} must be non-negative"));
        }
    }
    let arrays: [(&str, &[f64; 3]); 9] = [
        ("lambda", &g.lambda),
        ("beta0", &g.beta0),
        ("k", &g.k),
        ("kp0", &g.kp0),
        ("kd", &g.kd),
        ("torque_max", &g.torque_max),
        ("pid_kp", &g.pid_kp),
        ("pid_kd", &g.pid_kd),
        ("pid_ki", &g.pid_ki),
    ];
    for (n, xs) in arrays {
        if let Some(x) = xs.iter().find(|x| !(x.is_finite() && **x >= 0.0)) {
            return Err(format!("{n} has the entry {x}; gains must be non-negative"));
        }
    }
    Ok(())
}
