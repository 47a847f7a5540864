//! Controller gains, limits and the nominal model (model §8 "model mismatch", §9–12; all values
//! \[RECON\] stand-ins for the paper's lost Table 1).

use crate::controller::{quat_conj, quat_mul};
use crate::trajectory::ShaperGains;
use dynamics::{Environment, InvalidParameter, VEHICLE_LIMITS, Vehicle};
use nalgebra::{Vector3, Vector4};
use parameters::{Param, apply_defaults, check, default_of};
use serde::{Deserialize, Serialize};

/// Which control law runs (the controller's Integer parameter `algorithm`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Algorithm {
    /// 1: DO-enhanced adaptive terminal SMC + quaternion feedforward PD (the paper's controller).
    Proposed,
    /// 2: the same with the disturbance observers removed from the laws (they still run, for plots).
    NoObserver,
    /// 3: the PID–PD baseline \[16\].
    Baseline,
}

impl Algorithm {
    /// Every algorithm, in the order of their codes (the one list of them).
    pub const ALL: [Algorithm; 3] = [
        Algorithm::Proposed,
        Algorithm::NoObserver,
        Algorithm::Baseline,
    ];

    /// The FMU's integer code (`algorithm` parameter): 1, 2 or 3.
    pub fn code(self) -> i32 {
        match self {
            Algorithm::Proposed => 1,
            Algorithm::NoObserver => 2,
            Algorithm::Baseline => 3,
        }
    }

    /// From the FMU's integer code.
    pub fn from_code(n: i32) -> Option<Self> {
        Self::ALL.into_iter().find(|a| a.code() == n)
    }

    /// The name used in tables, figures and messages.
    pub fn label(self) -> &'static str {
        match self {
            Algorithm::Proposed => "proposed",
            Algorithm::NoObserver => "DO removed",
            Algorithm::Baseline => "PID-PD baseline",
        }
    }

    /// "1 (proposed), 2 (DO removed) or 3 (PID-PD baseline)", for messages.
    pub fn choices() -> String {
        let items: Vec<String> = Self::ALL
            .iter()
            .map(|a| format!("{} ({})", a.code(), a.label()))
            .collect();
        format!(
            "{} or {}",
            items[..items.len() - 1].join(", "),
            items[items.len() - 1]
        )
    }
}

/// Every gain and limit of the cascade (model §12 "Controller defaults").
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
    /// Angle between the filtered and the demanded thrust direction beyond which ρ̂ does not adapt
    /// but only leaks, also while the force is limited, rad (≥ π: never; without the attitude
    /// filter: never).
    pub rho_leak_lag: f64,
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
    /// Limit on the total tilt of the desired thrust direction, rad (§10, revised).
    pub tilt_max: f64,
    /// Limit on the total tilt fully underwater, rad (blended with `tilt_max` by λ) \[RECON\].
    pub tilt_max_water: f64,
    /// Factors on Kp0 and Kd fully underwater (blended with 1 by λ) \[RECON\].
    pub water_attitude_gain: [f64; 2],
    /// Floor U_z,min on the vertical component of the virtual force, N (§10, revised).
    pub uz_min: f64,
    /// Baseline PID: K_P (1/s²), K_D (1/s), K_I (1/s³), diagonal.
    pub pid_kp: [f64; 3],
    /// See `pid_kp`.
    pub pid_kd: [f64; 3],
    /// See `pid_kp`.
    pub pid_ki: [f64; 3],
    /// Shaping of an external reference (trajectory 0).
    pub shaper: ShaperGains,
    /// The attitude command filter (replaces the desired-rate estimate of §10 when enabled).
    pub attitude_filter: AttitudeFilter,
}

/// A row of a [`Gains`] parameter.
pub type GainRow = Param<Gains>;
/// A row of an [`AttitudeFilter`] parameter.
pub type FilterRow = Param<AttitudeFilter>;
/// A row of a [`Mismatch`] parameter.
pub type MismatchRow = Param<Mismatch>;

/// The gains and limits of both loops and of the baseline (model §12 "Controller defaults"; the
/// reference shaper's and the attitude filter's are [`crate::trajectory::SHAPER`] and
/// [`ATTITUDE_FILTER`]).
#[rustfmt::skip]
pub const GAINS: &[GainRow] = &[
    GainRow::real("lambda_x", "1/s", 0.8, |x| &mut x.lambda[0]).min(0.0).doc("sliding-surface gain Lambda, x").recon(),
    GainRow::real("lambda_y", "1/s", 0.8, |x| &mut x.lambda[1]).min(0.0).doc("sliding-surface gain Lambda, y").recon(),
    GainRow::real("lambda_z", "1/s", 1.0, |x| &mut x.lambda[2]).min(0.0).doc("sliding-surface gain Lambda, z").recon(),
    GainRow::real("beta0_x", "1", 0.3, |x| &mut x.beta0[0]).min(0.0).doc("base learning-rate gain beta0 of the terminal term, x").recon(),
    GainRow::real("beta0_y", "1", 0.3, |x| &mut x.beta0[1]).min(0.0).doc("base learning-rate gain beta0 of the terminal term, y").recon(),
    GainRow::real("beta0_z", "1", 0.3, |x| &mut x.beta0[2]).min(0.0).doc("base learning-rate gain beta0 of the terminal term, z").recon(),
    GainRow::real("gamma", "1", 0.6, |x| &mut x.gamma).min(1e-06).max(0.999999).doc("terminal exponent gamma, 0 < gamma < 1").recon(),
    GainRow::real("e0", "m", 0.01, |x| &mut x.e0).min(1e-09).doc("singularity guard e0").recon(),
    GainRow::real("k_x", "1/s", 1.5, |x| &mut x.k[0]).min(0.0).doc("reaching gain K, x").recon(),
    GainRow::real("k_y", "1/s", 1.5, |x| &mut x.k[1]).min(0.0).doc("reaching gain K, y").recon(),
    GainRow::real("k_z", "1/s", 2.5, |x| &mut x.k[2]).min(0.0).doc("reaching gain K, z").source("RECON; the spec's 2.0, retuned with L1 and L2"),
    GainRow::real("eps_b", "m/s", 0.05, |x| &mut x.eps_b).min(1e-09).doc("boundary layer of tanh(s/eps_b)").recon(),
    GainRow::real("gamma_rho", "1", 2.0, |x| &mut x.gamma_rho).min(1e-09).doc("adaptation rate gamma_rho").recon(),
    GainRow::real("sigma", "1/s", 0.2, |x| &mut x.sigma).min(0.0).doc("sigma-modification").recon(),
    GainRow::real("rho0", "m/s2", 0.01, |x| &mut x.rho0).min(0.0).doc("initial adaptive gain rho0").recon(),
    GainRow::real("eta_max", "1", 1.0, |x| &mut x.eta_max).min(0.0).doc("largest learning rate").recon(),
    GainRow::real("a_e", "1/m", 2.0, |x| &mut x.a_e).min(1e-09).doc("learning-rate weight of |e|").recon(),
    GainRow::real("a_edot", "s/m", 2.0, |x| &mut x.a_edot).min(1e-09).doc("learning-rate weight of |de/dt|").recon(),
    GainRow::real("L1", "1/s", 20.0, |x| &mut x.l1).min(1e-09).doc("position disturbance-observer gain L1").source("RECON; the spec's 8, retuned for the wave frequencies"),
    GainRow::real("L2", "1/s2", 300.0, |x| &mut x.l2).min(1e-09).doc("position disturbance-observer gain L2").source("RECON; the spec's 40, retuned for the wave frequencies"),
    GainRow::real("Kp0_x", "N.m", 4.0, |x| &mut x.kp0[0]).min(0.0).doc("base attitude P gain, body x").recon(),
    GainRow::real("Kp0_y", "N.m", 4.0, |x| &mut x.kp0[1]).min(0.0).doc("base attitude P gain, body y").recon(),
    GainRow::real("Kp0_z", "N.m", 0.2, |x| &mut x.kp0[2]).min(0.0).doc("base attitude P gain, body z").recon(),
    GainRow::real("Kd_x", "N.m.s", 0.6, |x| &mut x.kd[0]).min(0.0).doc("attitude D gain, body x").recon(),
    GainRow::real("Kd_y", "N.m.s", 0.6, |x| &mut x.kd[1]).min(0.0).doc("attitude D gain, body y").recon(),
    GainRow::real("Kd_z", "N.m.s", 0.03, |x| &mut x.kd[2]).min(0.0).doc("attitude D gain, body z").recon(),
    GainRow::real("b_e", "1", 5.0, |x| &mut x.b_e).min(1e-09).doc("attitude learning-rate weight of |q_ev|").recon(),
    GainRow::real("b_w", "s", 1.0, |x| &mut x.b_w).min(0.0).doc("attitude learning-rate weight of |omega_e|").recon(),
    GainRow::real("L1q", "1/s", 15.0, |x| &mut x.l1q).min(1e-09).doc("attitude disturbance-observer gain L1q").recon(),
    GainRow::real("L2q", "1/s2", 80.0, |x| &mut x.l2q).min(1e-09).doc("attitude disturbance-observer gain L2q").recon(),
    GainRow::real("tau_f", "s", 0.05, |x| &mut x.tau_f).min(1e-09).doc("time constant of the desired-rate filters of model §10, used when attitude_filter is false").recon(),
    GainRow::real("thrust_max", "N", default_of(VEHICLE_LIMITS, "thrust_max"), |x| &mut x.thrust_max).min(1e-09).doc("thrust limit T_max").recon(),
    GainRow::real("torque_max_x", "N.m", default_of(VEHICLE_LIMITS, "torque_max_xy"), |x| &mut x.torque_max[0]).min(0.0).doc("torque limit, body x").recon(),
    GainRow::real("torque_max_y", "N.m", default_of(VEHICLE_LIMITS, "torque_max_xy"), |x| &mut x.torque_max[1]).min(0.0).doc("torque limit, body y").recon(),
    GainRow::real("torque_max_z", "N.m", default_of(VEHICLE_LIMITS, "torque_max_z"), |x| &mut x.torque_max[2]).min(0.0).doc("torque limit, body z").recon(),
    GainRow::real("tilt_max", "rad", std::f64::consts::FRAC_PI_3, |x| &mut x.tilt_max).display("deg").min(1e-06).max(1.4).doc("limit on the total tilt of the desired thrust direction; the horizontal force is scaled down, keeping its direction").source("RECON 60 deg, model §10"),
    GainRow::real("pid_kp_x", "1/s2", 1.2, |x| &mut x.pid_kp[0]).min(0.0).doc("baseline PID proportional gain, x").recon(),
    GainRow::real("pid_kp_y", "1/s2", 1.2, |x| &mut x.pid_kp[1]).min(0.0).doc("baseline PID proportional gain, y").recon(),
    GainRow::real("pid_kp_z", "1/s2", 2.0, |x| &mut x.pid_kp[2]).min(0.0).doc("baseline PID proportional gain, z").recon(),
    GainRow::real("pid_kd_x", "1/s", 2.0, |x| &mut x.pid_kd[0]).min(0.0).doc("baseline PID derivative gain, x").recon(),
    GainRow::real("pid_kd_y", "1/s", 2.0, |x| &mut x.pid_kd[1]).min(0.0).doc("baseline PID derivative gain, y").recon(),
    GainRow::real("pid_kd_z", "1/s", 2.5, |x| &mut x.pid_kd[2]).min(0.0).doc("baseline PID derivative gain, z").recon(),
    GainRow::real("pid_ki_x", "1/s3", 0.1, |x| &mut x.pid_ki[0]).min(0.0).doc("baseline PID integral gain, x").recon(),
    GainRow::real("pid_ki_y", "1/s3", 0.1, |x| &mut x.pid_ki[1]).min(0.0).doc("baseline PID integral gain, y").recon(),
    GainRow::real("pid_ki_z", "1/s3", 0.2, |x| &mut x.pid_ki[2]).min(0.0).doc("baseline PID integral gain, z").recon(),
    GainRow::real("uz_min", "N", 0.2, |x| &mut x.uz_min).min(1e-06).max(10.0).doc("floor on the vertical component of the virtual force: the rotors never push down, so the desired tilt stays below 90 deg").source("RECON, model §10"),
    GainRow::real("tilt_max_water", "rad", std::f64::consts::FRAC_PI_3, |x| &mut x.tilt_max_water).display("deg").min(1e-06).max(1.4).doc("limit on the total desired tilt fully underwater, blended with tilt_max by the submersion").source("RECON 60 deg"),
    GainRow::real("kp_water_factor", "1", 3.0, |x| &mut x.water_attitude_gain[0]).min(0.01).max(100.0).doc("factor on Kp0 fully underwater, blended with 1 by the submersion (the added inertia makes the vehicle 1.7 times as heavy to turn)").recon(),
    GainRow::real("kd_water_factor", "1", 2.0, |x| &mut x.water_attitude_gain[1]).min(0.01).max(100.0).doc("factor on Kd fully underwater, blended with 1 by the submersion").recon(),
    GainRow::real("rho_leak_lag", "rad", std::f64::consts::PI / 9.0, |x| &mut x.rho_leak_lag).display("deg").min(0.0).max(4.0).doc("while the filtered desired thrust direction is more than this from the demanded one, rho_hat does not adapt but only leaks (the sigma term), also while the force is limited; pi or more: never; without attitude_filter: never").source("RECON 20 deg"),
];

/// Attitude command filter [RECON, a deviation from §10, which estimates ω_d by a low-passed finite
/// difference of q_d]: a second-order filter on the unit sphere whose output q_f follows q_d,
/// ```text
/// φ    = rotation vector of q_f* ⊗ q_d      (shortest way)
/// ω̇_f  = sat(k_w (sat(g(|φ|) φ, ω_max) − ω_f), α_max),   q̇_f = ½ q_f ⊗ [0, ω_f]
/// g(a) = k_q for a ≤ a₁ = 0.8 α_max/k_q², else √(2·0.8 α_max (a − a₁/2)) / a   (square-root law)
/// ```
/// The inner loop tracks (q_f, ω_f, ω̇_f): rates and accelerations that are exactly those of the
/// attitude it is asked to follow, bounded by ω_max and α_max (blended by the submersion λ). A
/// finite difference of q_d instead turns every fast swing of the desired tilt (underwater a small
/// change of the horizontal force tilts the vehicle far) into a feed-forward torque far beyond
/// the ±3 N·m limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AttitudeFilter {
    /// Whether the filter is used (false: the spec's finite difference with τ_f).
    pub enabled: bool,
    /// Gain k_q of the attitude error, 1/s.
    pub k_q: f64,
    /// Gain k_w of the rate error, 1/s.
    pub k_w: f64,
    /// Largest filtered rate ω_max underwater and in air, rad/s.
    pub rate_max: [f64; 2],
    /// Largest filtered angular acceleration α_max underwater and in air, rad/s².
    pub accel_max: [f64; 2],
    /// Whether the rate command follows the square-root law g(|φ|) (brakes in time, no overshoot;
    /// default) or is k_q φ, linear (the filter's first form).
    pub braking: bool,
}

/// The attitude command filter's parameters.
#[rustfmt::skip]
pub const ATTITUDE_FILTER: &[FilterRow] = &[
    FilterRow::flag("attitude_filter", true, |x| &mut x.enabled).doc("track a second-order filtered desired attitude with bounded rate and angular acceleration (its exact derivatives as feed-forward) instead of the spec's low-passed finite difference of q_d").source("RECON, a deviation: model §10, deviations.md 4"),
    FilterRow::real("att_k_q", "1/s", 40.0, |x| &mut x.k_q).min(0.01).max(200.0).doc("attitude filter gain on the attitude error").recon(),
    FilterRow::real("att_k_w", "1/s", 100.0, |x| &mut x.k_w).min(0.01).max(400.0).doc("attitude filter gain on the rate error (keep att_k_w * step below 1)").recon(),
    FilterRow::real("att_rate_max_water", "rad/s", 3.0, |x| &mut x.rate_max[0]).min(0.01).max(50.0).doc("largest filtered desired rate underwater").recon(),
    FilterRow::real("att_rate_max_air", "rad/s", 4.0, |x| &mut x.rate_max[1]).min(0.01).max(50.0).doc("largest filtered desired rate in air").recon(),
    FilterRow::real("att_accel_max_water", "rad/s2", 20.0, |x| &mut x.accel_max[0]).min(0.01).max(1000.0).doc("largest filtered desired angular acceleration underwater (x inertia = feed-forward torque)").recon(),
    FilterRow::real("att_accel_max_air", "rad/s2", 30.0, |x| &mut x.accel_max[1]).min(0.01).max(1000.0).doc("largest filtered desired angular acceleration in air").recon(),
    FilterRow::flag("att_braking", true, |x| &mut x.braking).doc("attitude filter rate command by the square-root law, which brakes in time at att_accel_max and does not overshoot (false: att_k_q times the attitude error, linear)").recon(),
];

impl Default for AttitudeFilter {
    /// The filter of [`ATTITUDE_FILTER`].
    fn default() -> Self {
        let nan = f64::NAN;
        let mut f = AttitudeFilter {
            enabled: false,
            k_q: nan,
            k_w: nan,
            rate_max: [nan; 2],
            accel_max: [nan; 2],
            braking: false,
        };
        apply_defaults(ATTITUDE_FILTER, &mut f);
        f
    }
}

fn saturate(x: Vector3<f64>, max: f64) -> Vector3<f64> {
    let n = x.norm();
    if n > max { x * (max / n) } else { x }
}

/// The share of α_max that the rate command plans to brake with (the rest covers the lag of the
/// rate loop k_w, 10 ms at the defaults) \[RECON\].
const SQRT_MARGIN: f64 = 0.8;

/// The factor g(a) of the rate command g(a)·φ: k_q for small angles a, and beyond a = α/k_q²
/// the magnitude √(2α(a − α/(2k_q²))) of a rate from which a deceleration α stops at the target
/// (value and slope continuous at the switch).
///
/// **Deviation, on purpose** (a refinement of the filter, itself a deviation from §10): the first
/// filter commanded the rate sat(k_q φ, ω_max), linear in the angle. With k_q = 40 1/s it asks for
/// the full 3 rad/s until 4° from the target, but braking from 3 rad/s at 20 rad/s² takes 13°: every
/// large swing of the desired tilt overshot by about 10° (to 71° against the 60° limit, holding a
/// point at 3 m depth), and the overshoot excited the position loop. The square-root law is the
/// classic time-optimal approach with bounded deceleration: it brakes in time, so the tilt stays
/// near its limit (the figures of that hold: CHANGELOG.md).
fn sqrt_gain(a: f64, k_q: f64, alpha: f64) -> f64 {
    let a_lin = alpha / (k_q * k_q);
    if a <= a_lin {
        k_q
    } else {
        (2.0 * alpha * (a - 0.5 * a_lin)).sqrt() / a
    }
}

impl AttitudeFilter {
    /// From the filter state (q_f, ω_f) at this sample and the new target q_d: the filtered
    /// angular acceleration ω̇_f now, and the state after `dt`.
    pub fn advance(
        &self,
        qf: &Vector4<f64>,
        wf: &Vector3<f64>,
        q_d: &Vector4<f64>,
        lambda: f64,
        dt: f64,
    ) -> (Vector3<f64>, (Vector4<f64>, Vector3<f64>)) {
        let blend = |x: [f64; 2]| lambda * x[0] + (1.0 - lambda) * x[1];
        let mut e = quat_mul(&quat_conj(qf), q_d);
        if e[0] < 0.0 {
            e = -e;
        }
        let ev = Vector3::new(e[1], e[2], e[3]);
        let s = ev.norm();
        // Rotation vector: angle 2 atan2(|ε|, η) about ε/|ε| (→ 2ε for small angles).
        let phi = if s > 1e-12 {
            ev * (2.0 * s.atan2(e[0]) / s)
        } else {
            2.0 * ev
        };
        // Gains capped at what one explicit step of dt can take without overshooting, so a
        // controller sampled slowly stays stable (at the spec's 2 ms the caps never act).
        let (k_q, k_w) = if dt > 0.0 {
            (self.k_q.min(0.5 / dt), self.k_w.min(1.0 / dt))
        } else {
            (self.k_q, self.k_w)
        };
        let gain = if self.braking {
            sqrt_gain(phi.norm(), k_q, SQRT_MARGIN * blend(self.accel_max))
        } else {
            k_q
        };
        let w_cmd = saturate(gain * phi, blend(self.rate_max));
        let dw = saturate(k_w * (w_cmd - wf), blend(self.accel_max));
        let half = 0.5 * dt * wf;
        let a = half.norm();
        let dq = if a > 1e-12 {
            let k = a.sin() / a;
            Vector4::new(a.cos(), k * half.x, k * half.y, k * half.z)
        } else {
            Vector4::new(1.0, half.x, half.y, half.z)
        };
        let q_next = quat_mul(qf, &dq).normalize();
        (dw, (q_next, wf + dt * dw))
    }
}

impl Default for Gains {
    /// The gains of [`GAINS`], with the default shaper and attitude filter.
    fn default() -> Self {
        let nan = f64::NAN;
        let mut g = Gains {
            lambda: [nan; 3],
            beta0: [nan; 3],
            gamma: nan,
            e0: nan,
            k: [nan; 3],
            eps_b: nan,
            gamma_rho: nan,
            sigma: nan,
            rho0: nan,
            rho_leak_lag: nan,
            eta_max: nan,
            a_e: nan,
            a_edot: nan,
            l1: nan,
            l2: nan,
            kp0: [nan; 3],
            kd: [nan; 3],
            b_e: nan,
            b_w: nan,
            l1q: nan,
            l2q: nan,
            tau_f: nan,
            thrust_max: nan,
            torque_max: [nan; 3],
            tilt_max: nan,
            tilt_max_water: nan,
            water_attitude_gain: [nan; 2],
            uz_min: nan,
            pid_kp: [nan; 3],
            pid_kd: [nan; 3],
            pid_ki: [nan; 3],
            shaper: ShaperGains::default(),
            attitude_filter: AttitudeFilter::default(),
        };
        apply_defaults(GAINS, &mut g);
        g
    }
}

/// The controller's nominal model of the vehicle: the plant's structure with mismatched
/// hydrodynamics (model §8: M̂_A = 1.2 M_A, d̂ = 0.8 d, V̂ = 0.98 V; m and I exact).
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

/// The factors of the spec's model mismatch (§8).
#[rustfmt::skip]
pub const MISMATCH: &[MismatchRow] = &[
    MismatchRow::real("mismatch_added_mass", "1", 1.2, |x| &mut x.added_mass).min(0.0).max(100.0).doc("factor on the added masses when model_mismatch is true").recon(),
    MismatchRow::real("mismatch_damping", "1", 0.8, |x| &mut x.damping).min(0.0).max(100.0).doc("factor on the damping when model_mismatch is true").recon(),
    MismatchRow::real("mismatch_volume", "1", 0.98, |x| &mut x.volume).min(0.0).max(100.0).doc("factor on the volume when model_mismatch is true").recon(),
];

impl Mismatch {
    /// Check the factors against the bounds of their rows ([`MISMATCH`]).
    pub fn validate(&self) -> Result<(), InvalidParameter> {
        check(MISMATCH, self)
    }

    /// The spec's mismatch ([`MISMATCH`]).
    pub fn spec() -> Mismatch {
        let mut m = Mismatch::NONE;
        apply_defaults(MISMATCH, &mut m);
        m
    }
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
        Nominal::of(
            &Vehicle::default(),
            &Environment::default(),
            Mismatch::spec(),
        )
    }
}

/// Check the gains; the error names the first that lies outside the bounds of its row.
pub fn validate(g: &Gains) -> Result<(), InvalidParameter> {
    check(GAINS, g)?;
    check(crate::trajectory::SHAPER, &g.shaper)?;
    check(ATTITUDE_FILTER, &g.attitude_filter)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every number of the defaults comes from a row (the structs start from NaN).
    #[test]
    fn every_gain_of_the_defaults_comes_from_a_row() {
        let text = format!("{:?} {:?}", Gains::default(), Mismatch::spec());
        assert!(!text.contains("NaN"), "a field without a row: {text}");
        assert_eq!(validate(&Gains::default()), Ok(()));
        // The actuator limits default to the vehicle's.
        let (g, v) = (Gains::default(), Vehicle::default());
        assert_eq!(g.thrust_max, v.thrust_max);
        assert_eq!(
            g.torque_max,
            [v.torque_max_xy, v.torque_max_xy, v.torque_max_z]
        );
    }

    /// A gain outside its row's bounds is refused by name: zero and below, NaN and infinity
    /// under a lower bound, and both ends of a closed interval.
    #[test]
    fn a_gain_outside_its_bounds_is_refused_by_name() {
        for bad in [0.0, -1e-12, f64::NAN, f64::INFINITY] {
            let g = Gains {
                l1: bad,
                ..Gains::default()
            };
            let e = validate(&g).expect_err("refused");
            assert_eq!(
                (e.name.as_str(), e.rule.as_str()),
                ("L1", "must be at least 0.000000001"),
                "{bad}"
            );
        }
        let g = Gains {
            tau_f: 1e-9,
            ..Gains::default()
        };
        assert_eq!(validate(&g), Ok(()), "the bound itself is accepted");
        for (bad, ok) in [(1.41, 1.4), (0.0, 1e-6)] {
            let g = Gains {
                tilt_max_water: bad,
                ..Gains::default()
            };
            assert_eq!(
                validate(&g).map_err(|e| e.name),
                Err("tilt_max_water".to_owned())
            );
            let g = Gains {
                tilt_max_water: ok,
                ..Gains::default()
            };
            assert_eq!(validate(&g), Ok(()), "{ok}");
        }
        let mut g = Gains::default();
        g.shaper.capture = -1.0;
        assert_eq!(
            validate(&g).map_err(|e| e.name),
            Err("ref_capture".to_owned())
        );
        let mut g = Gains::default();
        g.attitude_filter.k_w = 401.0;
        assert_eq!(validate(&g).map_err(|e| e.name), Err("att_k_w".to_owned()));
    }
}
