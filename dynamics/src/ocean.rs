//! The environment as its own component (HauvOcean): wind, current and wave loads at
//! the vehicle, computed from its position and attitude alone, for a plant whose built-in
//! environment is switched off.
//!
//! - Waves: calm, the spec's regular waves (§7.3, the plant's own closed form), or an irregular
//!   long-crested sea from a JONSWAP spectrum: deep-water Airy components with amplitudes from the
//!   spectrum, frequencies drawn within equal bins (so the record never repeats), seeded phases,
//!   and the Morison load of each component integrated over the wetted span with §7.3's closed form.
//! - Wind: a mean speed and direction plus no gusts, the spec's sinusoids (§7.1), or a seeded
//!   realisation of the Kaimal spectrum (IEC 61400-1 ed. 3, annex B) along and across the wind.
//! - Current: a surface speed and direction, uniform with depth or the power law
//!   v(z) = v_s ((d + z)/d)^α of DNV-RP-C205 (2010) §4.1.4 (α = 1/7 there).
//!
//! Loads: the wave force is given through the centre of gravity in the inertial frame, its moment
//! about the CG (at the centre of the wetted span, §7.3) in the body frame, as the plant's inputs
//! `f_ext_*` and `tau_ext_*` expect. Wind and current are given as velocities: the plant turns them
//! into loads with its own coefficients and submersion.

use crate::environment::{
    Morison, uniform, wave_exp_kh, wave_force_with, wave_number, wetted_span,
};
use crate::kinematics::rquat;
use crate::params::{Environment, GUSTS, InvalidParameter, MEDIUM, MORISON, VEHICLE_BODY, Vehicle};
use crate::plant::External;
use nalgebra::{Vector3, Vector4};
use parameters::{Param, apply_defaults, check, default_of};
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;
use std::sync::LazyLock;

/// Which sea the ocean makes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum WaveModel {
    /// No waves.
    Calm,
    /// The spec's regular x- and y-travelling waves (§7.3, the plant's built-in waves).
    Regular,
    /// An irregular long-crested sea from a JONSWAP spectrum.
    Jonswap,
}

/// Which gusts ride on the mean wind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum GustModel {
    /// A steady wind.
    None,
    /// The spec's three sinusoids along inertial x and y (§7.1, the plant's built-in gusts).
    Sinusoids,
    /// A seeded realisation of the Kaimal spectrum, along and across the mean wind.
    Kaimal,
}

/// How the current varies with depth.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum CurrentProfile {
    /// The surface value at every depth.
    Uniform,
    /// v(z) = v_s ((d + z)/d)^α down to the sea floor at z = −d, zero below it.
    PowerLaw,
}

/// The parameters of the ocean (HauvOcean's parameters, with model §7.5's values).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OceanParams {
    /// Densities, gravity, the regular waves, the sinusoidal gusts and the Morison coefficients
    /// (its wind mean and current are not used: see `wind_*` and `current_*`).
    pub env: Environment,
    /// Hull radius R, m (the wave loads' geometry).
    pub hull_radius: f64,
    /// Hull length H, m (the wetted span).
    pub hull_length: f64,
    /// The sea.
    pub wave_model: WaveModel,
    /// JONSWAP significant wave height H_s, m.
    pub hs: f64,
    /// JONSWAP peak period T_p, s.
    pub tp: f64,
    /// JONSWAP peak-enhancement factor γ.
    pub gamma: f64,
    /// Direction of travel of the irregular sea, rad from inertial x towards y.
    pub wave_direction: f64,
    /// Number of spectral components of the irregular sea.
    pub wave_components: usize,
    /// Seed of the irregular sea's frequencies and phases.
    pub wave_seed: u64,
    /// Mean wind speed, m/s.
    pub wind_speed: f64,
    /// Direction the mean wind blows towards, rad from inertial x towards y.
    pub wind_direction: f64,
    /// The gusts.
    pub gust_model: GustModel,
    /// Seed of the Kaimal realisation.
    pub gust_seed: u64,
    /// Number of components per axis of the Kaimal realisation.
    pub gust_components: usize,
    /// Longitudinal turbulence intensity σ_u / V̄ of the Kaimal gusts.
    pub turbulence_intensity: f64,
    /// Longitudinal integral length L_u of the Kaimal spectrum, m.
    pub turbulence_length: f64,
    /// Surface current speed, m/s.
    pub current_speed: f64,
    /// Direction the current flows towards, rad from inertial x towards y.
    pub current_direction: f64,
    /// The current's depth profile.
    pub current_profile: CurrentProfile,
    /// Water depth d of the power-law profile, m.
    pub water_depth: f64,
    /// Exponent α of the power-law profile.
    pub current_exponent: f64,
}

/// A row of an [`OceanParams`] parameter.
pub type OceanRow = Param<OceanParams>;

/// The ocean's own parameters (beside its sea, [`OceanParams::env`], whose rows are the plant's
/// [`MEDIUM`], [`GUSTS`], [`crate::WAVES`] and [`MORISON`]). The mean wind and current default to
/// the plant's built-in ones, [4, 3, 0] and [0.3, 0.2, 0] m/s, as speed and direction (to the last
/// bit of `hypot` and `atan2` of those, checked in the tests); the hull to the vehicle's.
#[rustfmt::skip]
pub const OCEAN: &[Param<OceanParams>] = &[
    OceanRow::real("hs", "m", 1.0, |x| &mut x.hs).min(0.0).max(30.0).doc("JONSWAP significant wave height H_s = 4 sqrt(m0) (wave_model 2)"),
    OceanRow::real("tp", "s", 6.0, |x| &mut x.tp).min(0.5).max(30.0).doc("JONSWAP peak period (wave_model 2)"),
    OceanRow::real("gamma", "1", 3.3, |x| &mut x.gamma).min(1.0).max(20.0).doc("JONSWAP peak-enhancement factor; 1 is Pierson-Moskowitz, 3.3 the North Sea mean (DNV-RP-C205 3.5.5)"),
    OceanRow::real("wave_direction", "rad", 0.0, |x| &mut x.wave_direction).display("deg").min(-100.0).max(100.0).doc("direction of travel of the irregular sea, from inertial x towards y"),
    OceanRow::real("wind_speed", "m/s", 5.0, |x| &mut x.wind_speed).min(0.0).max(100.0).doc("mean wind speed (default: the spec's [4, 3, 0] m/s)"),
    OceanRow::real("wind_direction", "rad", 0.643_501_108_793_284_4, |x| &mut x.wind_direction).display("deg").min(-100.0).max(100.0).doc("direction the mean wind blows towards, from inertial x towards y (default atan2(3, 4))"),
    OceanRow::real("turbulence_intensity", "1", 0.1, |x| &mut x.turbulence_intensity).min(0.0).max(1.0).doc("longitudinal turbulence intensity sigma_u / wind_speed; across the wind sigma_v = 0.8 sigma_u (IEC 61400-1) (gust_model 2)"),
    OceanRow::real("turbulence_length", "m", KAIMAL_LENGTH_10M, |x| &mut x.turbulence_length).min(0.1).max(10000.0).doc("longitudinal Kaimal integral length L_u = 8.1 Lambda_1, Lambda_1 = 0.7 z at z = 10 m (IEC 61400-1 ed. 3); across the wind L_u / 3 (gust_model 2)"),
    OceanRow::real("current_speed", "m/s", 0.360_555_127_546_398_9, |x| &mut x.current_speed).min(0.0).max(100.0).doc("surface current speed (default: the spec's [0.3, 0.2, 0] m/s)"),
    OceanRow::real("current_direction", "rad", 0.588_002_603_547_567_6, |x| &mut x.current_direction).display("deg").min(-100.0).max(100.0).doc("direction the current flows towards, from inertial x towards y (default atan2(0.2, 0.3))"),
    OceanRow::real("water_depth", "m", 50.0, |x| &mut x.water_depth).min(0.1).max(12000.0).doc("water depth d of the power-law current profile (current_profile 1)"),
    OceanRow::real("current_exponent", "1", 1.0 / 7.0, |x| &mut x.current_exponent).min(0.0).max(2.0).doc("exponent of the power-law current profile (1/7 in DNV-RP-C205)"),
    OceanRow::real("hull_radius", "m", default_of(VEHICLE_BODY, "radius"), |x| &mut x.hull_radius).min(0.001).max(10.0).doc("hull radius R of the upright cylinder the wave loads act on (the plant's radius)"),
    OceanRow::real("hull_length", "m", default_of(VEHICLE_BODY, "height"), |x| &mut x.hull_length).min(0.01).max(100.0).doc("hull length H, the wetted span's extent (the plant's height)"),
];

/// The default number of harmonics of the irregular sea and of the Kaimal gusts per axis.
pub const DEFAULT_COMPONENTS: usize = 64;

/// The default seed of the irregular sea and of the Kaimal gusts.
pub const DEFAULT_REALISATION_SEED: u64 = 1;

impl Default for OceanParams {
    /// Model §7.5's environment: what the plant's built-in wind, current and waves are
    /// ([`OCEAN`] and the sea's rows).
    fn default() -> Self {
        let nan = f64::NAN;
        let mut p = OceanParams {
            env: Environment::default(),
            hull_radius: nan,
            hull_length: nan,
            wave_model: WaveModel::Regular,
            hs: nan,
            tp: nan,
            gamma: nan,
            wave_direction: nan,
            wave_components: DEFAULT_COMPONENTS,
            wave_seed: DEFAULT_REALISATION_SEED,
            wind_speed: nan,
            wind_direction: nan,
            gust_model: GustModel::Sinusoids,
            gust_seed: DEFAULT_REALISATION_SEED,
            gust_components: DEFAULT_COMPONENTS,
            turbulence_intensity: nan,
            turbulence_length: nan,
            current_speed: nan,
            current_direction: nan,
            current_profile: CurrentProfile::Uniform,
            water_depth: nan,
            current_exponent: nan,
        };
        apply_defaults(OCEAN, &mut p);
        p
    }
}

/// The Kaimal integral length at 10 m height: L_u = 8.1 Λ₁ with Λ₁ = 0.7 z (IEC 61400-1 ed. 3,
/// annex B, z < 60 m), m.
pub const KAIMAL_LENGTH_10M: f64 = 8.1 * 0.7 * 10.0;

/// The band of the irregular sea, as multiples of the peak frequency ω_p: below 0.5 ω_p the
/// spectrum holds e^{−20} of its variance, above 4 ω_p about 0.4 % (the ω⁻⁵ tail).
pub const SEA_BAND: (f64, f64) = (0.5, 4.0);

/// The band of the Kaimal gusts, Hz: from a 10-minute period (the averaging time of the mean wind
/// in IEC 61400-1) to 2 Hz.
pub const GUST_BAND: (f64, f64) = (1.0 / 600.0, 2.0);

/// The JONSWAP spectrum S(ω) of DNV-RP-C205 (2010) §3.5.5, m²·s/rad: the Pierson–Moskowitz
/// spectrum (5/16) H_s² ω_p⁴ ω⁻⁵ exp(−(5/4)(ω/ω_p)⁻⁴), times γ^exp(−(ω−ω_p)²/(2σ²ω_p²)) with
/// σ = 0.07 (ω ≤ ω_p) or 0.09, times the normalising factor A_γ = 1 − 0.287 ln γ.
pub fn jonswap(omega: f64, hs: f64, tp: f64, gamma: f64) -> f64 {
    if omega <= 0.0 {
        return 0.0;
    }
    let wp = TAU / tp;
    let pm =
        5.0 / 16.0 * hs * hs * wp.powi(4) * omega.powi(-5) * (-1.25 * (omega / wp).powi(-4)).exp();
    let sigma = if omega <= wp { 0.07 } else { 0.09 };
    let r = (-(omega - wp).powi(2) / (2.0 * sigma * sigma * wp * wp)).exp();
    (1.0 - 0.287 * gamma.ln()) * pm * gamma.powf(r)
}

/// The Kaimal spectrum of one wind component, one-sided in Hz (IEC 61400-1 ed. 3, annex B):
/// S(f) = 4 σ² (L/V) / (1 + 6 f L/V)^{5/3}, m²/s.
pub fn kaimal(f: f64, sigma: f64, length: f64, speed: f64) -> f64 {
    let lv = length / speed;
    4.0 * sigma * sigma * lv / (1.0 + 6.0 * f * lv).powf(5.0 / 3.0)
}

/// The variance of the Kaimal spectrum between `f1` and `f2` Hz, in closed form:
/// σ² [(1 + 6 f₁ L/V)^{−2/3} − (1 + 6 f₂ L/V)^{−2/3}].
pub fn kaimal_band_variance(f1: f64, f2: f64, sigma: f64, length: f64, speed: f64) -> f64 {
    let lv = length / speed;
    let p = |f: f64| (1.0 + 6.0 * f * lv).powf(-2.0 / 3.0);
    sigma * sigma * (p(f1) - p(f2))
}

/// One harmonic of a realisation: a cos(ω t − k s + ε)-type term.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Harmonic {
    /// Amplitude (m for waves, m/s for gusts).
    pub amplitude: f64,
    /// Angular frequency, rad/s.
    pub omega: f64,
    /// Wave number k = ω²/g (waves only; 0 for gusts), rad/m.
    pub k: f64,
    /// Phase, rad.
    pub phase: f64,
}

/// sin x and cos x for the irregular sea and the gusts, whose dozens of harmonics per sample make
/// the library's `sin` and `cos` (two calls of about 7 ns each) most of the ocean's cost: π/2
/// reduction in two parts (Cody–Waite; the first part has 31 significant bits, so n·P1 is exact for
/// |n| < 2^22, beyond |x| = 1e6 where the library takes over) and Taylor polynomials on
/// [−π/4, π/4] to x^15 and x^16, whose truncation errors (below 5e-17) are under half an ulp.
/// Within 2.3e-16 (absolute) of the library's values (tested).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() < REDUCIBLE {
        sin_cos_reduced(x)
    } else {
        x.sin_cos()
    }
}

/// The largest |x| [`sin_cos`] reduces itself.
const REDUCIBLE: f64 = 1.0e6;

/// [`sin_cos`] without the fallback, for |x| < [`REDUCIBLE`]: branch-free, so loops over
/// harmonics vectorise.
#[inline(always)]
fn sin_cos_reduced(x: f64) -> (f64, f64) {
    // π/2 = P1 + P2 + 3.5e-27.
    const P1: f64 = 1.570_796_326_734_125_6;
    const P2: f64 = 6.077_100_506_506_192e-11;
    // n = x·2/π rounded to the nearest integer by adding and taking away 1.5·2^52 (whose unit in
    // the last place is 1): `round` is a library call on baseline x86-64. The integer's low bits
    // are the mantissa's (2^51 + n ≡ n mod 4).
    const SHIFT: f64 = 6_755_399_441_055_744.0;
    let shifted = x * std::f64::consts::FRAC_2_PI + SHIFT;
    let n = shifted - SHIFT;
    let r = (x - n * P1) - n * P2;
    let r2 = r * r;
    let r4 = r2 * r2;
    // 1/k! for the odd and even terms, evaluated in pairs (Estrin) to shorten the dependency chain.
    let s = r + r
        * r2
        * ((-1.0 / 6.0 + r2 * (1.0 / 120.0))
            + r4 * ((-1.0 / 5040.0 + r2 * (1.0 / 362_880.0))
                + r4 * ((-1.0 / 39_916_800.0 + r2 * (1.0 / 6_227_020_800.0))
                    + r4 * (-1.0 / 1_307_674_368_000.0))));
    let c = 1.0
        + r2 * ((-0.5 + r2 * (1.0 / 24.0))
            + r4 * ((-1.0 / 720.0 + r2 * (1.0 / 40_320.0))
                + r4 * ((-1.0 / 3_628_800.0 + r2 * (1.0 / 479_001_600.0))
                    + r4 * (-1.0 / 87_178_291_200.0 + r2 * (1.0 / 20_922_789_888_000.0)))));
    // The quadrant q = n mod 4 picks (s, c), (c, −s), (−s, −c) or (−c, s), without branches (the
    // quadrants of random phases are random, and mispredicted branches cost more than the rest).
    let q = shifted.to_bits() & 3;
    let swap = (q & 1).wrapping_neg();
    let (sb, cb) = (s.to_bits(), c.to_bits());
    let a = (sb & !swap) | (cb & swap);
    let b = (cb & !swap) | (sb & swap);
    (
        f64::from_bits(a ^ ((q & 2) << 62)),
        f64::from_bits(b ^ (((q + 1) & 2) << 62)),
    )
}

/// Σ a cos(ω t + φ) over `harmonics`, eight at a time (the reduced kernel when every phase of the
/// eight is reducible, so the compiler can vectorise it).
fn cos_sum(harmonics: &[Harmonic], t: f64) -> f64 {
    let mut total = 0.0;
    for chunk in harmonics.chunks(8) {
        let mut x = [0.0; 8];
        for (xi, h) in x.iter_mut().zip(chunk) {
            *xi = h.omega * t + h.phase;
        }
        let mut acc = [0.0; 8];
        if x.iter().all(|v| v.abs() < REDUCIBLE) {
            for ((a, &xi), h) in acc.iter_mut().zip(&x).zip(chunk) {
                *a = h.amplitude * sin_cos_reduced(xi).1;
            }
        } else {
            for ((a, &xi), h) in acc.iter_mut().zip(&x).zip(chunk) {
                *a = h.amplitude * xi.cos();
            }
        }
        total += acc.iter().sum::<f64>();
    }
    total
}

/// Simpson's rule with `n` (even) intervals.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for i in 1..n {
        s += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

/// A realisation of a spectrum over `edges` (the bins): in bin i a harmonic whose frequency is
/// drawn uniformly within the bin and whose amplitude is √(2 × the bin's variance), so the
/// realisation's variance is the band's exactly and its record does not repeat; its phase is
/// uniform on [0, 2π). `variance(a, b)` gives the variance between two angular frequencies.
fn realise(
    edges: &[f64],
    variance: impl Fn(f64, f64) -> f64,
    seed: u64,
    stream: u64,
    g: Option<f64>,
) -> Vec<Harmonic> {
    edges
        .windows(2)
        .enumerate()
        .map(|(i, w)| {
            let omega = w[0] + (w[1] - w[0]) * uniform(seed, stream, i as u64);
            Harmonic {
                amplitude: (2.0 * variance(w[0], w[1])).max(0.0).sqrt(),
                omega,
                k: g.map_or(0.0, |g| wave_number(omega, g)),
                phase: TAU * uniform(seed, stream + 1, i as u64),
            }
        })
        .collect()
}

/// The irregular sea of `p`: `wave_components` harmonics over [`SEA_BAND`] of the JONSWAP spectrum
/// in equal bins (each bin's variance by Simpson's rule on 16 intervals).
pub fn jonswap_sea(p: &OceanParams) -> Vec<Harmonic> {
    let wp = TAU / p.tp;
    let (lo, hi) = (SEA_BAND.0 * wp, SEA_BAND.1 * wp);
    let n = p.wave_components;
    let edges: Vec<f64> = (0..=n)
        .map(|i| lo + (hi - lo) * i as f64 / n as f64)
        .collect();
    let s = |w: f64| jonswap(w, p.hs, p.tp, p.gamma);
    realise(
        &edges,
        |a, b| simpson(s, a, b, 16),
        p.wave_seed,
        0,
        Some(p.env.gravity),
    )
}

/// The Kaimal gusts of `p` along (index 0) and across (index 1) the mean wind: `gust_components`
/// harmonics each over [`GUST_BAND`] in logarithmically equal bins. Along the wind σ_u = I V̄ and
/// L_u = `turbulence_length`; across it σ_v = 0.8 σ_u and L_v = L_u / 3 (IEC 61400-1 ed. 3,
/// table B.1: 2.7 Λ₁ against 8.1 Λ₁). The vertical component is left out, as in the spec (§7.1).
pub fn kaimal_gusts(p: &OceanParams) -> [Vec<Harmonic>; 2] {
    let n = p.gust_components;
    let (lo, hi) = GUST_BAND;
    let edges: Vec<f64> = (0..=n)
        .map(|i| TAU * lo * (hi / lo).powf(i as f64 / n as f64))
        .collect();
    let sigma_u = p.turbulence_intensity * p.wind_speed;
    let axes = [
        (sigma_u, p.turbulence_length),
        (0.8 * sigma_u, p.turbulence_length / 3.0),
    ];
    let speed = p.wind_speed.max(1e-9);
    let mut out = [Vec::new(), Vec::new()];
    for (j, (sigma, length)) in axes.into_iter().enumerate() {
        out[j] = realise(
            &edges,
            |a, b| kaimal_band_variance(a / TAU, b / TAU, sigma, length, speed),
            p.gust_seed,
            2 + 2 * j as u64,
            None,
        );
    }
    out
}

/// What the ocean gives the plant at one instant (HauvOcean's outputs): the plant's
/// external inputs themselves, and the surface elevation at the vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct OceanSample {
    /// Wind and current at the vehicle (inertial, m/s), the wave force through the CG (inertial,
    /// N) and its moment about the CG (body frame, N·m): what `Input::external` of the plant takes.
    pub external: External,
    /// Water surface height at the vehicle's horizontal position, m.
    pub elevation: f64,
}

/// The vehicle whose radius and height the ocean replaces by its hull's (the wave loads use only
/// those two).
static HULL_BASE: LazyLock<Vehicle> = LazyLock::new(Vehicle::default);

/// The ocean: its parameters and the realisation they make (fixed at construction).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Ocean {
    params: OceanParams,
    sea: Vec<Harmonic>,
    /// e^{k H} of each harmonic of the sea: with the hull fully wet e^{k z_top} = e^{k z_bot} e^{kH},
    /// which saves one `exp` per harmonic and sample.
    sea_exp_kh: Vec<f64>,
    /// e^{k H} of the regular waves' components, the plant's cache ([`wave_exp_kh`]).
    regular_exp_kh: Vec<f64>,
    gusts: [Vec<Harmonic>; 2],
}

impl Ocean {
    /// The ocean of `params`, after checking them.
    pub fn new(params: OceanParams) -> Result<Self, InvalidParameter> {
        validate(&params)?;
        let sea = match params.wave_model {
            WaveModel::Jonswap => jonswap_sea(&params),
            _ => Vec::new(),
        };
        let gusts = match params.gust_model {
            GustModel::Kaimal => kaimal_gusts(&params),
            _ => [Vec::new(), Vec::new()],
        };
        let sea_exp_kh = sea
            .iter()
            .map(|h| (h.k * params.hull_length).exp())
            .collect();
        let hull = Vehicle {
            radius: params.hull_radius,
            height: params.hull_length,
            ..HULL_BASE.clone()
        };
        let regular_exp_kh = match params.wave_model {
            WaveModel::Regular => wave_exp_kh(&params.env, &hull).collect(),
            _ => Vec::new(),
        };
        Ok(Ocean {
            params,
            sea,
            sea_exp_kh,
            regular_exp_kh,
            gusts,
        })
    }

    /// Calm water, a steady wind and the spec's current: an ocean that needs no realisation and no
    /// check (a placeholder before initialization, built without a fallible call).
    pub fn calm() -> Self {
        Ocean {
            params: OceanParams {
                wave_model: WaveModel::Calm,
                gust_model: GustModel::None,
                ..OceanParams::default()
            },
            sea: Vec::new(),
            sea_exp_kh: Vec::new(),
            regular_exp_kh: Vec::new(),
            gusts: [Vec::new(), Vec::new()],
        }
    }

    /// The parameters.
    pub fn params(&self) -> &OceanParams {
        &self.params
    }

    /// The irregular sea's harmonics (empty unless JONSWAP).
    pub fn sea(&self) -> &[Harmonic] {
        &self.sea
    }

    /// The Kaimal gusts' harmonics along and across the wind (empty unless Kaimal).
    pub fn gusts(&self) -> &[Vec<Harmonic>; 2] {
        &self.gusts
    }

    /// Whether the realisation holds only finite numbers (for a restored FMU state).
    pub fn is_finite(&self) -> bool {
        self.sea
            .iter()
            .chain(&self.gusts[0])
            .chain(&self.gusts[1])
            .all(|h| {
                [h.amplitude, h.omega, h.k, h.phase]
                    .iter()
                    .all(|x| x.is_finite())
            })
    }

    fn hull(&self) -> Vehicle {
        Vehicle {
            radius: self.params.hull_radius,
            height: self.params.hull_length,
            ..HULL_BASE.clone()
        }
    }

    /// Unit vector of a direction in the horizontal plane.
    fn heading(angle: f64) -> Vector3<f64> {
        let (s, c) = angle.sin_cos();
        Vector3::new(c, s, 0.0)
    }

    /// The wind velocity at time `t`, inertial, m/s.
    pub fn wind(&self, t: f64) -> Vector3<f64> {
        let p = &self.params;
        let along = Self::heading(p.wind_direction);
        let mean = p.wind_speed * along;
        match p.gust_model {
            GustModel::None => mean,
            GustModel::Sinusoids => {
                let env = &p.env;
                let mut g = Vector3::zeros();
                for j in 0..3 {
                    let a = env.gust_amplitude[j];
                    g.x += a * (env.gust_omega[j] * t + env.gust_phase_x[j]).sin();
                    g.y += a * (env.gust_omega[j] * t + env.gust_phase_y[j]).sin();
                }
                mean + g
            }
            GustModel::Kaimal => {
                let across = Vector3::new(-along.y, along.x, 0.0);
                mean + cos_sum(&self.gusts[0], t) * along + cos_sum(&self.gusts[1], t) * across
            }
        }
    }

    /// The current velocity at height `z` (≤ 0 underwater), inertial, m/s. Above the surface the
    /// surface value (the plant weighs it with its submersion).
    pub fn current(&self, z: f64) -> Vector3<f64> {
        let p = &self.params;
        let factor = match p.current_profile {
            CurrentProfile::Uniform => 1.0,
            CurrentProfile::PowerLaw => {
                let d = p.water_depth;
                if z <= -d {
                    // At and below the sea floor, whatever the exponent (0^0 would be 1).
                    0.0
                } else {
                    ((d + z.min(0.0)) / d).powf(p.current_exponent)
                }
            }
        };
        p.current_speed * factor * Self::heading(p.current_direction)
    }

    /// The phase θ = k s − ω t + ε of an irregular-sea harmonic at horizontal coordinate `s` along
    /// the direction of travel.
    #[inline]
    fn sea_phase(h: &Harmonic, s: f64, t: f64) -> f64 {
        h.k * s - h.omega * t + h.phase
    }

    /// The coordinate along the irregular sea's direction of travel.
    fn along_sea(&self, x: f64, y: f64) -> f64 {
        let (s, c) = self.params.wave_direction.sin_cos();
        x * c + y * s
    }

    /// The surface elevation at (x, y) and time `t`, m.
    pub fn elevation(&self, x: f64, y: f64, t: f64) -> f64 {
        match self.params.wave_model {
            WaveModel::Calm => 0.0,
            WaveModel::Regular => crate::environment::elevation(&self.params.env, x, y, t),
            WaveModel::Jonswap => {
                let s = self.along_sea(x, y);
                self.sea
                    .iter()
                    .map(|h| h.amplitude * sin_cos(Self::sea_phase(h, s, t)).1)
                    .sum()
            }
        }
    }

    /// The wave force on the upright hull centred at `p`, inertial, and its application height
    /// relative to the CG (model §7.3: the wetted span's centre).
    pub fn wave_force(&self, p: &Vector3<f64>, t: f64) -> (Vector3<f64>, f64) {
        let prm = &self.params;
        let hull = self.hull();
        match prm.wave_model {
            WaveModel::Calm => (Vector3::zeros(), 0.0),
            WaveModel::Regular => {
                wave_force_with(&prm.env, &hull, p, t, Some(&self.regular_exp_kh))
            }
            WaveModel::Jonswap => {
                let (f, zc, _) = self.irregular(p, t);
                (f, zc)
            }
        }
    }

    /// The irregular sea at `p` and `t` in one pass over its harmonics: the Morison force on the
    /// wetted span (inertial), its height relative to the CG, and the surface elevation.
    fn irregular(&self, p: &Vector3<f64>, t: f64) -> (Vector3<f64>, f64, f64) {
        let prm = &self.params;
        let s = self.along_sea(p.x, p.y);
        let span = wetted_span(prm.hull_length, p.z);
        let coef = Morison::new(&prm.env, prm.hull_radius);
        let (mut fh, mut fz, mut zeta) = (0.0, 0.0, 0.0);
        for (h, ekh) in self.sea.iter().zip(&self.sea_exp_kh) {
            let (sn, cs) = sin_cos(Self::sea_phase(h, s, t));
            zeta += h.amplitude * cs;
            if let Some((bot, top)) = span {
                let e_bot = (h.k * bot).exp();
                // e^{kH} overflows for kH > 709 (short waves on a long hull) while e^{k z_bot}
                // underflows to 0, and 0·∞ is NaN: then the exponential itself.
                let e_top = if top >= 0.0 {
                    1.0
                } else if ekh.is_finite() {
                    e_bot * ekh
                } else {
                    (h.k * top).exp()
                };
                let (a, b) = coef.span_load(h.amplitude, h.omega, h.k, sn, cs, e_bot, e_top);
                fh += a;
                fz += b;
            }
        }
        let Some((bot, top)) = span else {
            return (Vector3::zeros(), 0.0, zeta);
        };
        let dir = Self::heading(prm.wave_direction);
        (
            Vector3::new(fh * dir.x, fh * dir.y, fz),
            0.5 * (bot + top) - p.z,
            zeta,
        )
    }

    /// Everything the plant needs at time `t` for a vehicle at `p` with attitude `q` (scalar first;
    /// normalised here, and taken as upright when its norm is below 1e-12, as before a master has
    /// connected it).
    pub fn sample(&self, p: &Vector3<f64>, q: &Vector4<f64>, t: f64) -> OceanSample {
        let n = q.norm();
        let q = if n > 1e-12 {
            q / n
        } else {
            Vector4::new(1.0, 0.0, 0.0, 0.0)
        };
        let (force, zc, elevation) = match self.params.wave_model {
            WaveModel::Jonswap => self.irregular(p, t),
            _ => {
                let (f, zc) = self.wave_force(p, t);
                (f, zc, self.elevation(p.x, p.y, t))
            }
        };
        let torque = if force == Vector3::zeros() {
            Vector3::zeros()
        } else {
            Vector3::new(0.0, 0.0, zc).cross(&(rquat(&q).transpose() * force))
        };
        OceanSample {
            external: External {
                wind: self.wind(t),
                current: self.current(p.z),
                force,
                torque,
            },
            elevation,
        }
    }
}

/// Check the parameters: each number within the bounds of its row ([`OCEAN`] and the sea's), then
/// what would make the sea or its loads meaningless: the harmonics of a realisation that is used,
/// and a mean wind for Kaimal gusts.
pub fn validate(p: &OceanParams) -> Result<(), InvalidParameter> {
    check(OCEAN, p)?;
    for rows in [MEDIUM, GUSTS, MORISON] {
        check(rows, &p.env)?;
    }
    let bad = |name: &str, value: f64, rule: &str| Err(InvalidParameter::new(name, value, rule));
    if p.wave_model == WaveModel::Jonswap && !(1..=4096).contains(&p.wave_components) {
        return bad(
            "wave_components",
            p.wave_components as f64,
            "must lie in [1, 4096]",
        );
    }
    if p.gust_model == GustModel::Kaimal {
        if !(1..=4096).contains(&p.gust_components) {
            return bad(
                "gust_components",
                p.gust_components as f64,
                "must lie in [1, 4096]",
            );
        }
        if p.wind_speed <= 0.0 {
            return bad(
                "wind_speed",
                p.wind_speed,
                "must be positive for Kaimal gusts (gust_model 2)",
            );
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fast_sin_cos_is_within_2_3e_16_of_the_librarys() {
        // Spread over every quadrant and magnitude up to the fallback, and just beyond it.
        let mut worst: f64 = 0.0;
        for i in 0..400_000u64 {
            let u = uniform(7, 0, i);
            let mag = 10f64.powf(-3.0 + 9.5 * uniform(7, 1, i));
            let x = if u < 0.5 { -mag } else { mag };
            let (s, c) = sin_cos(x);
            let (ls, lc) = x.sin_cos();
            worst = worst.max((s - ls).abs()).max((c - lc).abs());
        }
        assert!(worst < 2.3e-16, "worst difference {worst:e}");
        for x in [
            0.0,
            -0.0,
            1e-300,
            std::f64::consts::FRAC_PI_4,
            1e6,
            -1e6,
            1e12,
            f64::NAN,
        ] {
            let (s, c) = sin_cos(x);
            let (ls, lc) = x.sin_cos();
            assert!(
                (s - ls).abs() < 2.3e-16 || (s.is_nan() && ls.is_nan()),
                "{x}: {s} vs {ls}"
            );
            assert!(
                (c - lc).abs() < 2.3e-16 || (c.is_nan() && lc.is_nan()),
                "{x}"
            );
        }
    }

    /// The ocean's wind and current default to the plant's built-in ones, as speed and direction,
    /// to the last bit; the hull to the vehicle's.
    #[test]
    fn the_default_wind_current_and_hull_are_the_plants() {
        let (p, env, veh) = (
            OceanParams::default(),
            Environment::default(),
            Vehicle::default(),
        );
        let [wx, wy, _] = env.wind_mean;
        let [cx, cy, _] = env.current;
        assert_eq!(p.wind_speed, wx.hypot(wy));
        assert_eq!(p.wind_direction, wy.atan2(wx));
        assert_eq!(p.current_speed, cx.hypot(cy));
        assert_eq!(p.current_direction, cy.atan2(cx));
        assert_eq!((p.hull_radius, p.hull_length), (veh.radius, veh.height));
        assert!(!format!("{p:?}").contains("NaN"), "a field without a row");
        assert_eq!(validate(&p), Ok(()));
    }
}
