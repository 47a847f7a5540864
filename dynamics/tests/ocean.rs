//! The ocean model (HauvOcean's physics): the spec's environment reproduced, the JONSWAP sea and the
//! Kaimal gusts against their spectra, the current profile against its formula, and the Morison
//! loads against a quadrature over the wetted span.
// The helpers below build oceans from parameters the tests know to be valid.
#![allow(clippy::unwrap_used)]

use dynamics::environment::{elevation, particle, wave_force, wind_velocity};
use dynamics::kinematics::{euler2q, rquat};
use dynamics::ocean::{
    CurrentProfile, GUST_BAND, GustModel, Ocean, OceanParams, SEA_BAND, WaveModel, jonswap, kaimal,
    kaimal_band_variance,
};
use dynamics::{Params, Vehicle, WaveComponent};
use nalgebra::{Vector3, Vector4};
use std::f64::consts::{PI, TAU};

fn ocean(f: impl FnOnce(&mut OceanParams)) -> Ocean {
    let mut p = OceanParams::default();
    f(&mut p);
    Ocean::new(p).unwrap()
}

fn upright() -> Vector4<f64> {
    Vector4::new(1.0, 0.0, 0.0, 0.0)
}

#[test]
fn the_default_ocean_is_the_plants_built_in_environment() {
    let o = Ocean::new(OceanParams::default()).unwrap();
    let prm = Params::default();
    let veh = Vehicle::default();
    for (k, &(x, y, z)) in [
        (0.3, -1.2, -3.0),
        (2.0, 0.5, -0.2),
        (-1.0, 4.0, 0.25),
        (0.0, 0.0, 5.0),
    ]
    .iter()
    .enumerate()
    {
        let t = 0.7 + 3.3 * k as f64;
        let p = Vector3::new(x, y, z);
        let q = euler2q(0.2, -0.1, 0.4);
        let s = o.sample(&p, &q, t);
        // Wind: the mean [4, 3, 0] from speed and direction, plus the spec's sinusoidal gusts.
        assert!(
            (s.external.wind - wind_velocity(&prm.env, t)).norm() < 1e-14,
            "{:?}",
            s.external.wind
        );
        assert!((s.external.current - Vector3::from(prm.env.current)).norm() < 1e-15);
        let (f, zc) = wave_force(&prm.env, &veh, &p, t);
        assert!(
            (s.external.force - f).norm() <= 1e-12 * (1.0 + f.norm()),
            "{:?} vs {f:?}",
            s.external.force
        );
        let torque = Vector3::new(0.0, 0.0, zc).cross(&(rquat(&q).transpose() * f));
        assert!((s.external.torque - torque).norm() <= 1e-12 * (1.0 + torque.norm()));
        assert_eq!(s.elevation, elevation(&prm.env, x, y, t));
        if z < 0.0 {
            assert!(
                s.external.force.norm() > 0.1,
                "the waves load a wet hull: {:?}",
                s.external.force
            );
        } else if z > 0.3 {
            assert_eq!(s.external.force, Vector3::zeros());
        }
    }
}

#[test]
fn the_placeholder_ocean_is_a_valid_calm_ocean() {
    let calm = Ocean::calm();
    let checked = ocean(|p| {
        p.wave_model = WaveModel::Calm;
        p.gust_model = GustModel::None;
    });
    assert_eq!(calm, checked);
    assert!(dynamics::ocean::validate(calm.params()).is_ok());
}

#[test]
fn calm_water_and_no_gusts_give_a_steady_environment() {
    let o = ocean(|p| {
        p.wave_model = WaveModel::Calm;
        p.gust_model = GustModel::None;
        p.wind_speed = 7.0;
        p.wind_direction = PI / 2.0;
    });
    let s = o.sample(&Vector3::new(1.0, 2.0, -1.0), &upright(), 12.0);
    assert_eq!(s.external.force, Vector3::zeros());
    assert_eq!(s.external.torque, Vector3::zeros());
    assert_eq!(s.elevation, 0.0);
    assert!((s.external.wind - Vector3::new(0.0, 7.0, 0.0)).norm() < 1e-14);
}

/// 4·std of the elevation at a fixed point over `seconds` sampled every `dt`.
fn elevation_record(o: &Ocean, seconds: f64, dt: f64) -> Vec<f64> {
    let n = (seconds / dt) as usize;
    (0..n)
        .map(|i| o.elevation(3.0, -2.0, i as f64 * dt))
        .collect()
}

fn mean_std(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|a| (a - m).powi(2)).sum::<f64>() / n;
    (m, v.sqrt())
}

#[test]
fn a_jonswap_sea_has_its_significant_height_and_its_spectrum() {
    for (hs, tp, gamma) in [
        (1.0, 6.0, 3.3),
        (0.5, 4.0, 3.3),
        (1.25, 7.5, 1.0),
        (2.0, 9.0, 5.0),
    ] {
        let o = ocean(|p| {
            p.wave_model = WaveModel::Jonswap;
            p.hs = hs;
            p.tp = tp;
            p.gamma = gamma;
        });
        // 30 minutes at 0.1 s, as a wave buoy would record it.
        let (m, sd) = mean_std(&elevation_record(&o, 1800.0, 0.1));
        assert!(m.abs() < 0.02 * hs, "Hs {hs}: mean {m}");
        let h = 4.0 * sd;
        assert!(
            (h / hs - 1.0).abs() < 0.05,
            "Hs {hs}, Tp {tp}, gamma {gamma}: 4 std = {h}"
        );
        // The realisation carries each bin's variance of the spectrum: Σ a²/2 over the band.
        let var: f64 = o
            .sea()
            .iter()
            .map(|c| c.amplitude * c.amplitude / 2.0)
            .sum();
        let wp = TAU / tp;
        let n = 200_000;
        let (lo, hi) = (SEA_BAND.0 * wp, SEA_BAND.1 * wp);
        let dw = (hi - lo) / n as f64;
        let band: f64 = (0..n)
            .map(|i| jonswap(lo + (i as f64 + 0.5) * dw, hs, tp, gamma) * dw)
            .sum();
        assert!((var / band - 1.0).abs() < 1e-6, "{var} vs {band}");
        // And the band holds the spectrum's variance H_s²/16 to within DNV's normaliser A_γ (1 %)
        // and the tail beyond 4 ω_p (under 1 %).
        assert!((band / (hs * hs / 16.0) - 1.0).abs() < 0.02, "band {band}");
        // Every frequency lies in its bin, in order; the wave numbers are deep water's.
        for (i, c) in o.sea().iter().enumerate() {
            let (a, b) = (
                lo + i as f64 * (hi - lo) / 64.0,
                lo + (i + 1) as f64 * (hi - lo) / 64.0,
            );
            assert!(c.omega >= a && c.omega <= b, "component {i}");
            assert!((c.k - c.omega * c.omega / 9.81).abs() < 1e-12);
            assert!((0.0..TAU).contains(&c.phase));
        }
    }
}

#[test]
fn the_jonswap_spectrum_peaks_at_the_peak_period_and_gamma_sharpens_it() {
    let wp = TAU / 6.0;
    let s = |w: f64, g: f64| jonswap(w, 1.0, 6.0, g);
    for g in [1.0, 3.3, 7.0] {
        let peak = (1..4000)
            .map(|i| i as f64 * 1e-3)
            .max_by(|a, b| s(*a, g).total_cmp(&s(*b, g)))
            .unwrap();
        assert!((peak / wp - 1.0).abs() < 0.01, "gamma {g}: peak at {peak}");
    }
    // γ = 1 is Pierson–Moskowitz; γ = 3.3 raises the peak by 3.3 × A_γ.
    assert!((s(wp, 3.3) / s(wp, 1.0) - 3.3 * (1.0 - 0.287 * 3.3f64.ln())).abs() < 1e-12);
    assert_eq!(jonswap(0.0, 1.0, 6.0, 3.3), 0.0);
}

#[test]
fn the_same_seed_gives_the_same_sea_and_another_seed_another() {
    let make = |seed| {
        ocean(|p| {
            p.wave_model = WaveModel::Jonswap;
            p.wave_seed = seed;
        })
    };
    let (a, b, c) = (make(1), make(1), make(2));
    assert_eq!(a.sea(), b.sea());
    assert_ne!(a.sea(), c.sea());
    let p = Vector3::new(0.5, 0.5, -1.0);
    assert_eq!(
        a.sample(&p, &upright(), 10.0),
        b.sample(&p, &upright(), 10.0)
    );
    assert_ne!(a.elevation(0.0, 0.0, 10.0), c.elevation(0.0, 0.0, 10.0));
    // The same spectrum in both: the amplitudes differ only through the frequencies drawn in the bins.
    let va: f64 = a.sea().iter().map(|h| h.amplitude.powi(2)).sum();
    let vc: f64 = c.sea().iter().map(|h| h.amplitude.powi(2)).sum();
    assert!((va / vc - 1.0).abs() < 1e-9);
}

#[test]
fn the_irregular_sea_travels_in_its_direction() {
    // Turned by β, the sea seen at the turned point is the same sea.
    let beta = 0.7;
    let a = ocean(|p| p.wave_model = WaveModel::Jonswap);
    let b = ocean(|p| {
        p.wave_model = WaveModel::Jonswap;
        p.wave_direction = beta;
    });
    let (s, c) = f64::sin_cos(beta);
    for &(x, y, z, t) in &[
        (3.0, 0.0, -1.0, 4.0),
        (-2.0, 1.0, -0.3, 11.0),
        (7.0, -3.0, -2.5, 0.5),
    ] {
        let pa = Vector3::new(x, y, z);
        let pb = Vector3::new(c * x - s * y, s * x + c * y, z);
        assert!((a.elevation(pa.x, pa.y, t) - b.elevation(pb.x, pb.y, t)).abs() < 1e-12);
        let (fa, _) = a.wave_force(&pa, t);
        let (fb, _) = b.wave_force(&pb, t);
        let turned = Vector3::new(c * fa.x - s * fa.y, s * fa.x + c * fa.y, fa.z);
        assert!(
            (turned - fb).norm() < 1e-9 * (1.0 + fb.norm()),
            "{turned:?} vs {fb:?}"
        );
        // Long-crested: no force across the direction of travel.
        assert!(fa.y.abs() < 1e-12 * (1.0 + fa.x.abs()));
    }
}

/// The Morison force of the components `(c, s, direction)` on the wetted span by the midpoint
/// rule: ∫ ρ C_M πR² u̇ + ρ C_D R |u| u dz along the direction of travel, and the vertical
/// counterpart with the reduced coefficients (model §7.3).
fn quadrature(
    p: &Vector3<f64>,
    t: f64,
    parts: &[(WaveComponent, f64, Vector3<f64>)],
) -> Vector3<f64> {
    quadrature_on(&Vehicle::default(), p, t, parts)
}

/// [`quadrature`] on the hull of `veh` (its radius and height).
fn quadrature_on(
    veh: &Vehicle,
    p: &Vector3<f64>,
    t: f64,
    parts: &[(WaveComponent, f64, Vector3<f64>)],
) -> Vector3<f64> {
    let env = dynamics::Environment::default();
    let Some((bot, top)) = dynamics::environment::wetted_span(veh.height, p.z) else {
        return Vector3::zeros();
    };
    let n = 20_000;
    let dz = (top - bot) / n as f64;
    let area = PI * veh.radius * veh.radius;
    let rho = env.rho_water;
    let mut f = Vector3::zeros();
    for i in 0..n {
        let z = bot + (i as f64 + 0.5) * dz;
        for (c, s, dir) in parts {
            let k = particle(c, env.gravity, *s, z, t);
            let h = rho * env.c_m * area * k.du + rho * env.c_d * veh.radius * k.u.abs() * k.u;
            let v = rho * env.c_mz * area * k.dw + rho * env.c_dz * veh.radius * k.w.abs() * k.w;
            f += (h * dir + Vector3::new(0.0, 0.0, v)) * dz;
        }
    }
    f
}

/// The harmonics of an irregular sea as Airy components travelling along `dir`, seen at the
/// coordinate `s` along it (phase θ = k s − ω t + ε), for [`quadrature`].
fn sea_parts(o: &Ocean, s: f64, dir: Vector3<f64>) -> Vec<(WaveComponent, f64, Vector3<f64>)> {
    o.sea()
        .iter()
        .map(|h| {
            let c = WaveComponent {
                amplitude: h.amplitude,
                omega: h.omega,
                phase: h.phase,
            };
            (c, s, dir)
        })
        .collect()
}

#[test]
fn the_morison_loads_match_a_quadrature_over_the_wetted_span() {
    let regular = Ocean::new(OceanParams::default()).unwrap();
    let beta = 2.2;
    let irregular = ocean(|p| {
        p.wave_model = WaveModel::Jonswap;
        p.hs = 1.25;
        p.tp = 5.0;
        p.wave_direction = beta;
        p.wave_components = 24;
    });
    let env = dynamics::Environment::default();
    let dir = Vector3::new(beta.cos(), beta.sin(), 0.0);
    for &z in &[-4.0, -1.0, -0.3, 0.0, 0.2] {
        for (k, &euler) in [[0.0, 0.0, 0.0], [0.5, -0.3, 1.0], [-1.1, 0.8, -2.5]]
            .iter()
            .enumerate()
        {
            let t = 2.0 + 1.7 * k as f64;
            let p = Vector3::new(1.5, -0.7, z);
            let q = euler2q(euler[0], euler[1], euler[2]);
            // Regular: the spec's x- and y-waves.
            let mut parts: Vec<_> = env
                .waves_x
                .iter()
                .map(|c| (*c, p.x, Vector3::x()))
                .chain(env.waves_y.iter().map(|c| (*c, p.y, Vector3::y())))
                .collect();
            // Irregular: each harmonic as an Airy component along β (phase θ = k s − ω t + ε).
            let s_along = p.x * dir.x + p.y * dir.y;
            let irr: Vec<_> = sea_parts(&irregular, s_along, dir);
            for (o, parts) in [(&regular, std::mem::take(&mut parts)), (&irregular, irr)] {
                let s = o.sample(&p, &q, t);
                let want = quadrature(&p, t, &parts);
                assert!(
                    (s.external.force - want).norm() <= 1e-6 * (1.0 + want.norm()),
                    "z {z}, tilt {euler:?}: {:?} vs {want:?}",
                    s.external.force
                );
                // The moment: the force, turned into the body frame, at the span's centre (§7.3).
                let (bot, top) = dynamics::environment::wetted_span(0.6, z).unwrap();
                let zc = 0.5 * (bot + top) - z;
                let torque = Vector3::new(0.0, 0.0, zc).cross(&(rquat(&q).transpose() * want));
                assert!((s.external.torque - torque).norm() <= 1e-6 * (1.0 + torque.norm()));
                assert!(
                    s.external.force.norm() > 1e-3,
                    "z {z}: a load on the wet part"
                );
                if euler != [0.0, 0.0, 0.0] && zc != 0.0 {
                    assert!(s.external.torque.norm() > 0.0);
                }
            }
        }
    }
    // Above the water: nothing.
    let dry = irregular.sample(&Vector3::new(0.0, 0.0, 0.31), &upright(), 1.0);
    assert_eq!(
        (dry.external.force, dry.external.torque),
        (Vector3::zeros(), Vector3::zeros())
    );
}

#[test]
fn the_kaimal_gusts_have_the_spectrums_mean_and_deviation() {
    for (speed, intensity, dir) in [(5.0, 0.1, 0.6435), (12.0, 0.15, -2.0)] {
        let o = ocean(|p| {
            p.gust_model = GustModel::Kaimal;
            p.wind_speed = speed;
            p.turbulence_intensity = intensity;
            p.wind_direction = dir;
        });
        let along = Vector3::new(f64::cos(dir), f64::sin(dir), 0.0);
        let across = Vector3::new(-along.y, along.x, 0.0);
        // Three hours at 0.2 s: eighteen times the longest period of the band.
        let rec: Vec<Vector3<f64>> = (0..54_000).map(|i| o.wind(i as f64 * 0.2)).collect();
        let (mu, su) = mean_std(&rec.iter().map(|w| w.dot(&along)).collect::<Vec<_>>());
        let (mv, sv) = mean_std(&rec.iter().map(|w| w.dot(&across)).collect::<Vec<_>>());
        let sigma = intensity * speed;
        let (lo, hi) = GUST_BAND;
        let l = dynamics::ocean::KAIMAL_LENGTH_10M;
        let want_u = kaimal_band_variance(lo, hi, sigma, l, speed).sqrt();
        let want_v = kaimal_band_variance(lo, hi, 0.8 * sigma, l / 3.0, speed).sqrt();
        assert!((mu - speed).abs() < 0.05 * sigma, "mean {mu}");
        assert!(mv.abs() < 0.05 * sigma, "mean across {mv}");
        assert!(
            (su / want_u - 1.0).abs() < 0.05,
            "std along {su} vs {want_u}"
        );
        assert!(
            (sv / want_v - 1.0).abs() < 0.05,
            "std across {sv} vs {want_v}"
        );
        // The band holds most of the spectrum's σ² (the rest is slower than 10 min or faster than 2 Hz).
        assert!(want_u > 0.9 * sigma && want_u < sigma);
        assert!(rec.iter().all(|w| w.z == 0.0));
        // Each component carries the spectrum's variance in its bin (64 logarithmically equal bins
        // over the band, the frequency inside it): the spectrum's shape, not only its total.
        for (axis, (sig, len)) in [(sigma, l), (0.8 * sigma, l / 3.0)].into_iter().enumerate() {
            let h = &o.gusts()[axis];
            assert_eq!(h.len(), 64);
            for (i, c) in h.iter().enumerate() {
                let f1 = lo * (hi / lo).powf(i as f64 / 64.0);
                let f2 = lo * (hi / lo).powf((i + 1) as f64 / 64.0);
                let f = c.omega / TAU;
                assert!(
                    f >= f1 * (1.0 - 1e-12) && f <= f2 * (1.0 + 1e-12),
                    "axis {axis}, bin {i}"
                );
                let want = kaimal_band_variance(f1, f2, sig, len, speed);
                assert!(
                    (c.amplitude * c.amplitude / 2.0 / want - 1.0).abs() < 1e-9,
                    "axis {axis}, bin {i}"
                );
            }
        }
    }
    // The closed-form band variance is the integral of the spectrum.
    let (s, l, v) = (0.6, 56.7, 6.0);
    let n = 400_000;
    let (a, b) = (0.01, 3.0);
    let df = (b - a) / n as f64;
    let num: f64 = (0..n)
        .map(|i| kaimal(a + (i as f64 + 0.5) * df, s, l, v) * df)
        .sum();
    assert!((num / kaimal_band_variance(a, b, s, l, v) - 1.0).abs() < 1e-6);
    assert!((kaimal_band_variance(0.0, 1e12, s, l, v) / (s * s) - 1.0).abs() < 1e-6);
}

#[test]
fn the_current_profile_follows_its_formula() {
    let uniform = Ocean::new(OceanParams::default()).unwrap();
    let d = 40.0;
    let law = ocean(|p| {
        p.current_profile = CurrentProfile::PowerLaw;
        p.water_depth = d;
        p.current_speed = 1.2;
        p.current_direction = -0.4;
    });
    let dir = Vector3::new(f64::cos(-0.4), f64::sin(-0.4), 0.0);
    for z in [0.0, -0.5, -3.0, -10.0, -25.0, -39.9] {
        assert_eq!(uniform.current(z), uniform.current(0.0));
        let want = 1.2 * ((d + z) / d).powf(1.0 / 7.0);
        assert!((law.current(z) - want * dir).norm() < 1e-14, "z = {z}");
    }
    // At the surface the surface speed, above it too; at and below the sea floor none.
    assert!((law.current(0.0) - 1.2 * dir).norm() < 1e-14);
    assert_eq!(law.current(2.0), law.current(0.0));
    assert_eq!(law.current(-d).norm(), 0.0);
    assert_eq!(law.current(-d - 5.0).norm(), 0.0);
    // A tenth of the depth down, 1.5 % slower (the 1/7 law).
    assert!((law.current(-4.0).norm() / 1.2 - 0.9f64.powf(1.0 / 7.0)).abs() < 1e-14);
}

#[test]
fn invalid_parameters_are_refused_by_name() {
    type Edit = fn(&mut OceanParams);
    let cases: [(&str, Edit); 6] = [
        ("tp", |p| p.tp = 0.0),
        ("hs", |p| p.hs = -1.0),
        ("gamma", |p| p.gamma = 0.5),
        ("water_depth", |p| p.water_depth = f64::NAN),
        ("wave_components", |p| {
            p.wave_model = WaveModel::Jonswap;
            p.wave_components = 0;
        }),
        ("wind_speed", |p| {
            p.gust_model = GustModel::Kaimal;
            p.wind_speed = 0.0;
        }),
    ];
    for (name, f) in cases {
        let mut p = OceanParams::default();
        f(&mut p);
        let e = Ocean::new(p).unwrap_err();
        assert_eq!(e.name, name, "{e}");
    }
}

#[test]
fn a_zero_quaternion_is_taken_as_upright() {
    let o = Ocean::new(OceanParams::default()).unwrap();
    let p = Vector3::new(0.0, 0.0, -1.0);
    assert_eq!(
        o.sample(&p, &Vector4::zeros(), 3.0),
        o.sample(&p, &upright(), 3.0)
    );
    // A quaternion of norm 2 is the rotation of its unit quaternion.
    let q = euler2q(0.3, 0.2, 0.1);
    let a = o.sample(&p, &(2.0 * q), 3.0);
    let b = o.sample(&p, &q, 3.0);
    assert!((a.external.torque - b.external.torque).norm() < 1e-12);
}

#[test]
fn short_waves_on_a_long_hull_give_finite_loads() {
    // e^{kH} overflows (kH > 709) while e^{k z_bot} underflows: the loads are tiny, not NaN.
    let o = ocean(|p| {
        p.wave_model = WaveModel::Jonswap;
        p.tp = 0.5;
        p.hull_length = 3.0;
    });
    assert!(
        o.sea().iter().any(|h| h.k * 3.0 > 709.8),
        "the case reaches the overflow"
    );
    let hull = Vehicle {
        height: 3.0,
        ..Vehicle::default()
    };
    // −1.501: the hull's top a millimetre under the surface, where the overflowing harmonics'
    // e^{k z_top} still counts.
    for z in [-5.0, -2.0, -1.6, -1.501, -0.5] {
        let p = Vector3::new(0.3, 0.2, z);
        let s = o.sample(&p, &upright(), 7.0);
        assert!(
            s.external
                .force
                .iter()
                .chain(s.external.torque.iter())
                .all(|x| x.is_finite()),
            "z = {z}: {s:?}"
        );
        // And the right loads: the quadrature on the 3 m hull.
        let parts: Vec<_> = sea_parts(&o, p.x, Vector3::x());
        let want = quadrature_on(&hull, &p, 7.0, &parts);
        // The midpoint rule's error for the shortest waves (k ≈ 258 /m, e-folding in 4 mm) is
        // (k dz)²/24 ≈ 3e-5 of their part near the surface.
        assert!(
            (s.external.force - want).norm() <= 3e-5 * (1.0 + want.norm()),
            "z = {z}: {:?} vs {want:?}",
            s.external.force
        );
    }
    // The regular waves of the ocean and of the plant, with a 100 rad/s component on a 1 m hull.
    let regular = ocean(|p| {
        p.env.waves_x[0].omega = 100.0;
        p.hull_length = 1.0;
    });
    let p = Vector3::new(0.3, 0.2, -3.0);
    assert!(
        regular
            .sample(&p, &upright(), 7.0)
            .external
            .force
            .iter()
            .all(|x| x.is_finite())
    );
    let mut prm = Params::default();
    prm.env.waves_x[0].omega = 100.0;
    prm.vehicle.height = 1.0;
    let s = dynamics::State::at_rest(p, Vector3::zeros());
    let (d, loads) = dynamics::derivative(&prm, &s, &dynamics::Input::default(), 7.0);
    assert!(d.v.iter().all(|x| x.is_finite()), "{d:?}");
    assert!(loads.env_force_body.iter().all(|x| x.is_finite()));
}

#[test]
fn no_current_at_the_sea_floor_whatever_the_exponent() {
    for alpha in [0.0, 1.0 / 7.0, 1.0] {
        let o = ocean(|p| {
            p.current_profile = CurrentProfile::PowerLaw;
            p.water_depth = 10.0;
            p.current_exponent = alpha;
        });
        assert_eq!(o.current(-10.0).norm(), 0.0, "alpha {alpha}");
        assert_eq!(o.current(-12.0).norm(), 0.0, "alpha {alpha}");
        assert!(o.current(-9.0).norm() > 0.0);
    }
}

/// The JONSWAP spectrum of DNV-RP-C205 (2010) eq. 3.5.5, written out here from the standard.
fn dnv_jonswap(w: f64, hs: f64, tp: f64, gamma: f64) -> f64 {
    let wp = 2.0 * PI / tp;
    let sigma = if w > wp { 0.09 } else { 0.07 };
    let a_gamma = 1.0 - 0.287 * gamma.ln();
    let pm =
        5.0 / 16.0 * hs.powi(2) * wp.powi(4) / w.powi(5) * (-5.0 / 4.0 * (wp / w).powi(4)).exp();
    a_gamma * pm * gamma.powf((-0.5 * ((w - wp) / (sigma * wp)).powi(2)).exp())
}

#[test]
fn the_spectra_are_the_standards_formulas() {
    let wp = 2.0 * PI / 7.0;
    for x in [0.6, 0.9, 0.97, 1.0, 1.03, 1.1, 1.5, 3.0] {
        let (a, b) = (
            jonswap(x * wp, 1.3, 7.0, 3.3),
            dnv_jonswap(x * wp, 1.3, 7.0, 3.3),
        );
        assert!(
            (a / b - 1.0).abs() < 1e-12,
            "omega = {x} omega_p: {a} vs {b}"
        );
    }
    // IEC 61400-1 ed. 3: L_u = 8.1 Λ1, Λ1 = 0.7 z at z = 10 m.
    assert!((dynamics::ocean::KAIMAL_LENGTH_10M - 56.7).abs() < 1e-12);
    let (sigma, l, v): (f64, f64, f64) = (0.7, 56.7, 9.0);
    for f in [0.001f64, 0.05, 0.3, 1.7] {
        let want = 4.0 * sigma * sigma * l / v / (1.0 + 6.0 * f * l / v).powf(5.0 / 3.0);
        assert!((kaimal(f, sigma, l, v) / want - 1.0).abs() < 1e-12);
    }
}

#[test]
fn the_realised_sea_and_gusts_are_their_sums_of_harmonics() {
    // Elevation, wind and the harmonics' draws written out from their definitions (ocean.rs
    // docs): ζ = Σ a cos(k s − ω t + ε) along the direction of travel, wind = mean + Σ a cos(ω t + φ)
    // along and across it.
    let beta = 0.4;
    let dir = -2.3;
    let o = ocean(|p| {
        p.wave_model = WaveModel::Jonswap;
        p.wave_direction = beta;
        p.gust_model = GustModel::Kaimal;
        p.wind_speed = 6.0;
        p.wind_direction = dir;
    });
    // The last two times put the phases beyond the fast sin/cos's reduction (|x| ≥ 1e6 for the
    // faster harmonics), where the library's takes over.
    for &(x, y, t) in &[
        (0.0, 0.0, 0.0),
        (3.0, -7.0, 12.5),
        (-40.0, 9.0, 333.3),
        (5.0, 1.0, 2.0e5),
        (0.0, 0.0, 3.0e6),
    ] {
        let s = x * f64::cos(beta) + y * f64::sin(beta);
        let zeta: f64 = o
            .sea()
            .iter()
            .map(|h| h.amplitude * (h.k * s - h.omega * t + h.phase).cos())
            .sum();
        assert!((o.elevation(x, y, t) - zeta).abs() < 1e-9, "t = {t}");
        // The sample computes the elevation in the same pass as the loads: the same number.
        let sample = o.sample(&Vector3::new(x, y, -1.0), &upright(), t);
        assert!((sample.elevation - zeta).abs() < 1e-9, "t = {t}");
        let g = |hs: &[dynamics::ocean::Harmonic]| -> f64 {
            hs.iter()
                .map(|h| h.amplitude * (h.omega * t + h.phase).cos())
                .sum()
        };
        let along = Vector3::new(f64::cos(dir), f64::sin(dir), 0.0);
        let across = Vector3::new(-along.y, along.x, 0.0);
        let want = 6.0 * along + g(&o.gusts()[0]) * along + g(&o.gusts()[1]) * across;
        assert!(
            (o.wind(t) - want).norm() < 1e-12,
            "t = {t}: {:?} vs {want:?}",
            o.wind(t)
        );
    }
    // The phases are drawn apart from the frequencies: their positions in [0, 1) are not the same
    // draws.
    let wp = TAU / 6.0;
    let width = (SEA_BAND.1 - SEA_BAND.0) * wp / 64.0;
    let same = o
        .sea()
        .iter()
        .enumerate()
        .filter(|(i, h)| {
            let pos = (h.omega - SEA_BAND.0 * wp - *i as f64 * width) / width;
            (pos - h.phase / TAU).abs() < 1e-9
        })
        .count();
    assert_eq!(same, 0);
    // With one seed for the sea and the gusts (both 1 by default), the six draw sequences (the sea's
    // frequencies and phases, and those of the gusts along and across the wind) are all different.
    let positions = |hs: &[dynamics::ocean::Harmonic], edge: &dyn Fn(usize) -> (f64, f64)| {
        hs.iter()
            .enumerate()
            .map(|(i, h)| {
                let (a, b) = edge(i);
                (h.omega - a) / (b - a)
            })
            .collect::<Vec<f64>>()
    };
    let sea_edge = |i: usize| {
        let lo = SEA_BAND.0 * wp;
        (lo + i as f64 * width, lo + (i + 1) as f64 * width)
    };
    let gust_edge = |i: usize| {
        let (lo, hi) = GUST_BAND;
        (
            TAU * lo * (hi / lo).powf(i as f64 / 64.0),
            TAU * lo * (hi / lo).powf((i + 1) as f64 / 64.0),
        )
    };
    let phases =
        |hs: &[dynamics::ocean::Harmonic]| hs.iter().map(|h| h.phase / TAU).collect::<Vec<f64>>();
    let draws = [
        positions(o.sea(), &sea_edge),
        phases(o.sea()),
        positions(&o.gusts()[0], &gust_edge),
        phases(&o.gusts()[0]),
        positions(&o.gusts()[1], &gust_edge),
        phases(&o.gusts()[1]),
    ];
    for i in 0..draws.len() {
        for j in 0..i {
            let close = draws[i]
                .iter()
                .zip(&draws[j])
                .filter(|(a, b)| (*a - *b).abs() < 1e-9)
                .count();
            assert_eq!(close, 0, "draw sequences {i} and {j} share values");
        }
    }
    assert!(o.is_finite());
    assert_eq!(o.params().wave_direction, beta);
    assert_eq!(o.params().wind_direction, dir);
}

#[test]
fn the_loads_follow_the_hull_geometry() {
    // A hull twice as thick and twice as long as the default, in both seas, against the quadrature
    // on that hull.
    let hull = Vehicle {
        radius: 0.08,
        height: 1.2,
        ..Vehicle::default()
    };
    for model in [WaveModel::Regular, WaveModel::Jonswap] {
        let o = ocean(|p| {
            p.wave_model = model;
            p.hull_radius = 0.08;
            p.hull_length = 1.2;
            p.wave_components = 16;
        });
        let env = dynamics::Environment::default();
        // Fully wet (the cached e^{kH} of the hull is used) and half out of the water.
        for p in [Vector3::new(0.7, -0.4, -1.0), Vector3::new(0.7, -0.4, -0.3)] {
            let parts: Vec<_> = match model {
                WaveModel::Regular => env
                    .waves_x
                    .iter()
                    .map(|c| (*c, p.x, Vector3::x()))
                    .chain(env.waves_y.iter().map(|c| (*c, p.y, Vector3::y())))
                    .collect(),
                _ => sea_parts(&o, p.x, Vector3::x()),
            };
            let want = quadrature_on(&hull, &p, 4.4, &parts);
            let got = o.sample(&p, &upright(), 4.4).external.force;
            assert!(
                (got - want).norm() <= 1e-6 * (1.0 + want.norm()),
                "{model:?}: {got:?} vs {want:?}"
            );
            // The default hull gives another load.
            assert!((quadrature(&p, 4.4, &parts) - want).norm() > 1e-3);
        }
    }
}
