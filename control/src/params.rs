//! Controller gains, limits and the nominal model (spec §8 "model mismatch", §9–12; all values
//! \[RECON\] stand-ins for the paper's lost Table 1).

use crate::controller::{quat_conj, quat_mul};
use crate::trajectory::ShaperGains;
use dynamics::InvalidParameter;
use dynamics::{Environment, Vehicle};
use nalgebra::{Vector3, Vector4};
use serde::{Deserialize, Serialize};

/// Which control law runs (interface.md: Integer `algorithm`).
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
    /// Angle between the filtered and the demanded thrust direction beyond which ρ̂ does not adapt
    /// but only leaks, also while the force is limited, rad (≥ π: never; without the attitude
    /// filter: never) \[RECON, issue 11\].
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
    /// default) or is k_q φ, linear (the filter as it was before issue 11's retuning).
    pub braking: bool,
}

impl Default for AttitudeFilter {
    fn default() -> Self {
        AttitudeFilter {
            enabled: true,
            k_q: 40.0,
            k_w: 100.0,
            rate_max: [3.0, 4.0],
            accel_max: [20.0, 30.0],
            braking: true,
        }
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
/// classic time-optimal approach with bounded deceleration; measured on that hold: RMS error
/// 28.6 → 17.7 mm, peak tilt 71.1° → 64.7°, the paper's cases within 0.06 mm.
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
    fn default() -> Self {
        Gains {
            lambda: [0.8, 0.8, 1.0],
            beta0: [0.3, 0.3, 0.3],
            gamma: 0.6,
            e0: 0.01,
            // K_z 2.5, not the spec's 2.0 (deviation, issue 11): with the faster observer below the
            // overshoot where case 2's reference stops dead at 5 m grew (z RMS 9.7 → 9.9 mm); a
            // stiffer vertical reaching gain takes it to 8.7 mm (DO removed: 12.8 → 11.4 mm).
            k: [1.5, 1.5, 2.5],
            eps_b: 0.05,
            gamma_rho: 2.0,
            sigma: 0.2,
            rho0: 0.01,
            // 20°: holding a point in calm water, a transient grew ρ̂ to 0.6 m/s² and the loop then
            // kept a 1.4 cm oscillation (tilt swinging 0–60°, the filter at its rate limit, |s|
            // sustaining ρ̂ ≈ 0.2); with the leak the hold is exact (README, deviation 9).
            rho_leak_lag: std::f64::consts::PI / 9.0,
            eta_max: 1.0,
            a_e: 2.0,
            a_edot: 2.0,
            // L1, L2 = 20, 300 (ω_n 17 rad/s, ζ 0.58), not the spec's 8, 40 (ω_n 6.3 rad/s)
            // (deviation, issue 11): the waves load the vehicle at 1.5 and 1.8 rad/s, where the
            // spec's observer lags by 18° and leaves about 31 % of the load (|1 − L2/(L2 − ω² +
            // jωL1)|); with 20, 300 it leaves 10 %. Holding (1, −1, −3), with K_z = 2.5 (above):
            // 17.7 → 5.3 mm RMS and 63 → 17 mm max (with the spec's K_z: 8.3 and 38 mm); the
            // paper's case 1 from 3.5/3.3/2.0 to 2.1/2.2/0.7 mm.
            l1: 20.0,
            l2: 300.0,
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
            uz_min: 0.2,
            tilt_max_water: std::f64::consts::FRAC_PI_3,
            water_attitude_gain: [3.0, 2.0],
            pid_kp: [1.2, 1.2, 2.0],
            pid_kd: [2.0, 2.0, 2.5],
            pid_ki: [0.1, 0.1, 0.2],
            shaper: ShaperGains::default(),
            attitude_filter: AttitudeFilter::default(),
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
pub fn validate(g: &Gains) -> Result<(), InvalidParameter> {
    let (sh, af) = (&g.shaper, &g.attitude_filter);
    let positive = [
        ("uz_min", g.uz_min),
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
        ("a_e", g.a_e),
        ("a_edot", g.a_edot),
        ("b_e", g.b_e),
        ("kp_water_factor", g.water_attitude_gain[0]),
        ("kd_water_factor", g.water_attitude_gain[1]),
        ("ref_bandwidth", sh.bandwidth),
        ("ref_speed_max_water", sh.speed_max[0]),
        ("ref_speed_max_air", sh.speed_max[1]),
        ("ref_accel_max_water", sh.accel_max[0]),
        ("ref_accel_max_air", sh.accel_max[1]),
        ("att_k_q", af.k_q),
        ("att_k_w", af.k_w),
        ("att_rate_max_water", af.rate_max[0]),
        ("att_rate_max_air", af.rate_max[1]),
        ("att_accel_max_water", af.accel_max[0]),
        ("att_accel_max_air", af.accel_max[1]),
    ];
    for (n, x) in positive {
        if !(x.is_finite() && x > 0.0) {
            return Err(InvalidParameter::new(n, x, "must be positive"));
        }
    }
    if g.gamma >= 1.0 {
        return Err(InvalidParameter::new(
            "gamma",
            g.gamma,
            "must lie in (0, 1)",
        ));
    }
    for (n, x) in [
        ("tilt_max", g.tilt_max),
        ("tilt_max_water", g.tilt_max_water),
    ] {
        if !(x.is_finite() && x > 0.0 && x < 1.5) {
            return Err(InvalidParameter::new(n, x, "must lie in (0, 1.5) rad"));
        }
    }
    let non_negative = [
        ("sigma", g.sigma),
        ("rho0", g.rho0),
        ("rho_leak_lag", g.rho_leak_lag),
        ("eta_max", g.eta_max),
        ("b_w", g.b_w),
        ("ref_capture", sh.capture),
    ];
    for (n, x) in non_negative {
        if !(x.is_finite() && x >= 0.0) {
            return Err(InvalidParameter::new(n, x, "must be non-negative"));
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
            return Err(InvalidParameter::new(
                format!("an entry of {n}"),
                *x,
                "must be non-negative (gains are)",
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A positive gain must be above zero: zero, a negative value and NaN are refused by name.
    #[test]
    fn a_positive_gain_of_zero_is_refused_by_name() {
        assert_eq!(validate(&Gains::default()), Ok(()));
        for bad in [0.0, -1e-12, f64::NAN, f64::INFINITY] {
            let g = Gains {
                l1: bad,
                ..Gains::default()
            };
            let e = validate(&g).expect_err("refused");
            assert_eq!(
                (e.name.as_str(), e.rule.as_str()),
                ("l1", "must be positive"),
                "{bad}"
            );
        }
        let g = Gains {
            tau_f: 1e-300,
            ..Gains::default()
        };
        assert_eq!(validate(&g), Ok(()), "any positive value is accepted");
        // Tilt limits lie in (0, 1.5) rad, both ends open.
        for (bad, ok) in [(1.5, 1.499), (0.0, 1e-9)] {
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
    }
}
