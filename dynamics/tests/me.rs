//! The Model Exchange right-hand side (`dynamics::me`): its exact derivatives against finite
//! differences, the directional derivative against the Jacobian, the dependency pattern against
//! the non-zeros finite differences see, and f against the Co-Simulation derivative.
// Jacobian blocks are compared entry by entry over several arrays at once; the helpers evaluate
// at points with a non-zero quaternion, where the functions cannot fail.
#![allow(clippy::needless_range_loop, clippy::expect_used)]

use dynamics::environment::{elevation, phase, uniform};
use dynamics::kinematics::{q2euler, quat_rate, rquat};
use dynamics::me::{
    self, INPUT_NAMES, INPUTS, Jacobian, OUTPUT_NAMES, OUTPUTS, STATE_NAMES, STATES,
};
use dynamics::{Params, derivative};
use nalgebra::{Vector3, Vector4};

/// A point (t, x, u) of the tests.
type At = (f64, [f64; STATES], [f64; INPUTS]);

/// f and y as one vector of 33.
fn fy(prm: &Params, (t, x, u): &At) -> Vec<f64> {
    let (f, y) = me::rhs_and_outputs(prm, *t, x, u).expect("a non-zero quaternion");
    f.iter().chain(y.iter()).copied().collect()
}

/// Whether a point lies near a kink of the physics, where a difference quotient over a few steps
/// straddles a jump of the second derivative: an argument of a |·|·x term within 0.01 of zero
/// (the body velocities and rates of the damping, the velocities relative to the wind and to the
/// current, the sine and cosine of every wave component's phase in the Morison drag).
fn near_a_kink(prm: &Params, (t, x, u): &At) -> bool {
    let env = &prm.env;
    let q = Vector4::from_column_slice(&x[3..7]);
    let rt = rquat(&(q / q.norm())).transpose();
    let v = Vector3::from_column_slice(&x[7..10]);
    let wind = dynamics::time_loads(prm, *t).wind + Vector3::from_column_slice(&u[4..7]);
    let current = Vector3::from(env.current) + Vector3::from_column_slice(&u[7..10]);
    let mut args: Vec<f64> = x[7..13].to_vec();
    args.extend((rt * wind - v).iter());
    args.extend((rt * current - v).iter());
    for (c, s) in env
        .waves_x
        .iter()
        .map(|c| (c, x[0]))
        .chain(env.waves_y.iter().map(|c| (c, x[1])))
    {
        let (sn, cs) = phase(c, env.gravity, s, *t).sin_cos();
        args.extend([sn, cs]);
    }
    args.iter().any(|a| a.abs() < 0.01)
}

/// The 50 seeded points of the finite-difference test: 17 under water, 17 across the surface
/// (|z| < 0.25), 16 in air, at random attitudes (|q| between 0.9 and 1.1 at every third point),
/// velocities, rates and times. The controls are within their limits but for every fifth point,
/// whose thrust and torques lie beyond them (derivative 0 there). Every point keeps away from the
/// kinks by more than the difference steps: the wetted span's ends (z = ±H/2 = ±0.3), the
/// saturation limits, gimbal lock (|sin θ| < 0.98) and the |·|·x terms ([`near_a_kink`]).
fn fd_points() -> Vec<At> {
    let prm = me::pattern_params();
    let mut k = 0u64;
    let mut r = |a: f64, b: f64| {
        k += 1;
        a + (b - a) * uniform(2024, 3, k)
    };
    let mut points = Vec::new();
    let mut n = 0;
    while points.len() < 50 {
        let z = match n % 3 {
            0 => r(-2.5, -0.35),
            1 => r(-0.25, 0.25),
            _ => r(0.35, 2.5),
        };
        let q = loop {
            let q = Vector4::new(r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0));
            let q = q / q.norm();
            if (2.0 * (q[0] * q[2] - q[3] * q[1])).abs() < 0.98 {
                break q;
            }
        };
        let scale = if n % 3 == 2 { r(0.9, 1.1) } else { 1.0 };
        let mut x = [0.0; STATES];
        x[0] = r(-5.0, 5.0);
        x[1] = r(-5.0, 5.0);
        x[2] = z;
        for i in 0..4 {
            x[3 + i] = scale * q[i];
        }
        for i in 7..10 {
            x[i] = r(-2.0, 2.0);
        }
        for i in 10..13 {
            x[i] = r(-1.5, 1.5);
        }
        let mut u = [0.0; INPUTS];
        let beyond = n % 5 == 4;
        u[0] = if beyond { r(55.0, 80.0) } else { r(2.0, 50.0) };
        for j in 1..3 {
            u[j] = if beyond { r(3.1, 5.0) } else { r(-2.8, 2.8) };
        }
        u[3] = if beyond {
            -r(0.31, 0.6)
        } else {
            r(-0.28, 0.28)
        };
        for j in 4..INPUTS {
            u[j] = r(-1.5, 1.5);
        }
        let at = (r(0.0, 80.0), x, u);
        if !near_a_kink(&prm, &at) {
            points.push(at);
            n += 1;
        }
    }
    points
}

/// The finite-difference step of each known: 1e-4 in its own unit, times its size where larger.
fn step(v: f64) -> f64 {
    1e-4 * v.abs().max(1.0)
}

/// ∂(f, y)/∂(known k) by a fourth-order central difference (Richardson extrapolation of two
/// central differences, h and 2h): truncation O(h⁴), rounding about 2ε|f|/h.
fn fd_column(prm: &Params, at: &At, k: usize) -> Vec<f64> {
    let shifted = |d: f64| {
        let (t, mut x, mut u) = *at;
        if k < STATES {
            x[k] += d;
        } else {
            u[k - STATES] += d;
        }
        fy(prm, &(t, x, u))
    };
    let v = if k < STATES {
        at.1[k]
    } else {
        at.2[k - STATES]
    };
    let h = step(v);
    let (p1, m1, p2, m2) = (shifted(h), shifted(-h), shifted(2.0 * h), shifted(-2.0 * h));
    (0..p1.len())
        .map(|i| (8.0 * (p1[i] - m1[i]) - (p2[i] - m2[i])) / (12.0 * h))
        .collect()
}

/// The Jacobian entry (row of f then y, column of x then u).
fn entry(j: &Jacobian, row: usize, col: usize) -> f64 {
    match (row < STATES, col < STATES) {
        (true, true) => j.dfdx[row][col],
        (true, false) => j.dfdu[row][col - STATES],
        (false, true) => j.dydx[row - STATES][col],
        (false, false) => j.dydu[row - STATES][col - STATES],
    }
}

fn unknown_name(i: usize) -> &'static str {
    if i < STATES {
        STATE_NAMES[i]
    } else {
        OUTPUT_NAMES[i - STATES]
    }
}

fn known_name(k: usize) -> &'static str {
    if k < STATES {
        STATE_NAMES[k]
    } else {
        INPUT_NAMES[k - STATES]
    }
}

/// Relative tolerance of the AD–FD comparison, and its absolute floor: the difference quotient's
/// rounding error is about 2ε|f|/h ≈ 4e-12 |f| for h = 1e-4, so the floor is 1e-8 (1 + |f|),
/// far above it and far below any derivative that matters.
const REL: f64 = 1e-6;
const FLOOR: f64 = 1e-8;

#[test]
fn the_exact_derivatives_match_finite_differences_at_50_points() {
    let prm = me::pattern_params();
    let mut worst = (0.0f64, String::new());
    let mut worst_rel = 0.0f64;
    let mut compared = 0;
    for (n, at) in fd_points().iter().enumerate() {
        let j = me::jacobian(&prm, at.0, &at.1, &at.2).expect("a non-zero quaternion");
        let values = fy(&prm, at);
        for k in 0..STATES + INPUTS {
            let fd = fd_column(&prm, at, k);
            for i in 0..STATES + OUTPUTS {
                let ad = entry(&j, i, k);
                let tol = REL * ad.abs().max(fd[i].abs()) + FLOOR * (1.0 + values[i].abs());
                let err = (ad - fd[i]).abs();
                let what = format!(
                    "point {n}: d {} / d {}: AD {ad:e}, FD {:e}",
                    unknown_name(i),
                    known_name(k),
                    fd[i]
                );
                assert!(err <= tol, "{what}");
                if err / tol > worst.0 {
                    worst = (err / tol, what);
                }
                if ad.abs() > 1e-3 {
                    worst_rel = worst_rel.max(err / ad.abs());
                }
                compared += 1;
            }
        }
    }
    assert_eq!(compared, 50 * 29 * 33);
    println!("worst error / tolerance: {:.3} at {}", worst.0, worst.1);
    println!("worst relative error where |AD| > 1e-3: {worst_rel:.1e}");
}

#[test]
fn the_directional_derivative_is_the_jacobian_times_the_seed() {
    let prm = me::pattern_params();
    for (n, (t, x, u)) in fd_points().iter().enumerate().step_by(7) {
        let j = me::jacobian(&prm, *t, x, u).unwrap();
        let dx: [f64; STATES] = std::array::from_fn(|i| uniform(5, n as u64, i as u64) - 0.5);
        let du: [f64; INPUTS] = std::array::from_fn(|i| uniform(6, n as u64, i as u64) - 0.5);
        let (df, dy) = me::directional(&prm, *t, x, u, &dx, &du).unwrap();
        for i in 0..STATES + OUTPUTS {
            let expect: f64 = (0..STATES)
                .map(|k| entry(&j, i, k) * dx[k])
                .chain((0..INPUTS).map(|k| entry(&j, i, STATES + k) * du[k]))
                .sum();
            let got = if i < STATES { df[i] } else { dy[i - STATES] };
            let scale: f64 = (0..STATES + INPUTS).map(|k| entry(&j, i, k).abs()).sum();
            assert!(
                (got - expect).abs() <= 1e-13 * (1.0 + scale),
                "point {n}, {}: {got} vs {expect}",
                unknown_name(i)
            );
        }
        // One known at a time: the Jacobian's column.
        let mut e = [0.0; STATES];
        e[2] = 1.0;
        let (df, dy) = me::directional(&prm, *t, x, u, &e, &[0.0; INPUTS]).unwrap();
        for i in 0..STATES {
            assert_eq!(df[i], j.dfdx[i][2]);
        }
        for i in 0..OUTPUTS {
            assert_eq!(dy[i], j.dydx[i][2]);
        }
        // The values of the Jacobian's pass are f and y.
        let (f, y) = me::rhs_and_outputs(&prm, *t, x, u).unwrap();
        assert_eq!((j.f, j.y), (f, y));
    }
}

#[test]
fn the_dependency_pattern_is_what_finite_differences_see_at_the_sample_points() {
    let prm = me::pattern_params();
    let pattern = me::dependency_pattern();
    // The non-zeros finite differences see: an entry counts where it stands out of the
    // difference quotient's rounding noise.
    let mut seen = me::Pattern::empty();
    for at in me::pattern_points() {
        let values = fy(&prm, &at);
        for k in 0..STATES + INPUTS {
            let fd = fd_column(&prm, &at, k);
            for i in 0..STATES + OUTPUTS {
                if fd[i].abs() > 1e-9 * (1.0 + values[i].abs()) {
                    let cell = match (i < STATES, k < STATES) {
                        (true, true) => &mut seen.dfdx[i][k],
                        (true, false) => &mut seen.dfdu[i][k - STATES],
                        (false, true) => &mut seen.dydx[i - STATES][k],
                        (false, false) => &mut seen.dydu[i - STATES][k - STATES],
                    };
                    *cell = true;
                }
            }
        }
    }
    let list = |p: &me::Pattern| {
        let mut v = Vec::new();
        for i in 0..STATES + OUTPUTS {
            for k in 0..STATES + INPUTS {
                let b = match (i < STATES, k < STATES) {
                    (true, true) => p.dfdx[i][k],
                    (true, false) => p.dfdu[i][k - STATES],
                    (false, true) => p.dydx[i - STATES][k],
                    (false, false) => p.dydu[i - STATES][k - STATES],
                };
                if b {
                    v.push(format!("d {} / d {}", unknown_name(i), known_name(k)));
                }
            }
        }
        v
    };
    let (ad, fd) = (list(&pattern), list(&seen));
    let missing: Vec<_> = fd.iter().filter(|e| !ad.contains(e)).collect();
    let extra: Vec<_> = ad.iter().filter(|e| !fd.contains(e)).collect();
    assert!(missing.is_empty(), "missing from the pattern: {missing:?}");
    assert!(extra.is_empty(), "in the pattern, never seen: {extra:?}");
    println!(
        "non-zeros per block (df/dx, df/du, dy/dx, dy/du): {:?}",
        pattern.counts()
    );
}

/// A state and input of the tests' sample, the input within its limits.
fn sample(n: usize) -> At {
    fd_points()[n]
}

#[test]
fn at_a_unit_quaternion_f_is_the_co_simulation_derivative() {
    let prm = me::pattern_params();
    for (n, at) in fd_points().iter().enumerate() {
        let (t, mut x, u) = *at;
        // A unit quaternion to round-off.
        let q = Vector4::from_column_slice(&x[3..7]).normalize();
        x[3..7].copy_from_slice(q.as_slice());
        let f = me::rhs(&prm, t, &x, &u).unwrap();
        let s = me::state_of(&x);
        let input = me::input_of(&u).saturated(&prm);
        let (d, loads) = derivative(&prm, &s, &input, t);
        let cs: Vec<f64> =
            d.p.iter()
                .chain(&d.q)
                .chain(&d.v)
                .chain(&d.w)
                .copied()
                .collect();
        for i in 0..STATES {
            assert!(
                (f[i] - cs[i]).abs() <= 1e-12 * (1.0 + cs[i].abs()),
                "point {n}, {}: {} vs {}",
                STATE_NAMES[i],
                f[i],
                cs[i]
            );
        }
        // The outputs as the plant FMU's publish_derived defines them.
        let y = me::outputs(&prm, t, &x, &u).unwrap();
        let r = rquat(&s.q);
        let mut expect = Vec::new();
        expect.extend((r * s.v).iter());
        expect.extend(q2euler(&s.q).iter());
        expect.push(loads.lambda);
        expect.push(elevation(&prm.env, s.p.x, s.p.y, t));
        expect.extend((r * loads.env_force_body).iter());
        expect.extend(loads.env_torque_body.iter());
        expect.extend((r * (d.v + s.w.cross(&s.v))).iter());
        expect.extend(d.w.iter());
        for i in 0..OUTPUTS {
            assert!(
                (y[i] - expect[i]).abs() <= 1e-12 * (1.0 + expect[i].abs()),
                "point {n}, {}: {} vs {}",
                OUTPUT_NAMES[i],
                y[i],
                expect[i]
            );
        }
    }
    // At an exactly unit quaternion (|q|² = 1 in f64) the same bits.
    let (t, mut x, u) = sample(0);
    x[3..7].copy_from_slice(&[1.0, 0.0, 0.0, 0.0]);
    let f = me::rhs(&prm, t, &x, &u).unwrap();
    let (d, _) = derivative(
        &prm,
        &me::state_of(&x),
        &me::input_of(&u).saturated(&prm),
        t,
    );
    assert_eq!(f[7..10], *d.v.as_slice());
    assert_eq!(f[10..13], *d.w.as_slice());
}

#[test]
fn a_scaled_quaternion_changes_only_the_norm_restoring_rate() {
    let prm = me::pattern_params();
    for n in [0, 1, 5, 10] {
        let (t, mut x, u) = sample(n);
        let q = Vector4::from_column_slice(&x[3..7]).normalize();
        x[3..7].copy_from_slice(q.as_slice());
        let unit = me::rhs(&prm, t, &x, &u).unwrap();
        let y_unit = me::outputs(&prm, t, &x, &u).unwrap();
        let scaled_q = q * 1.01;
        x[3..7].copy_from_slice(scaled_q.as_slice());
        let f = me::rhs(&prm, t, &x, &u).unwrap();
        let y = me::outputs(&prm, t, &x, &u).unwrap();
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * (1.0 + b.abs());
        for i in (0..3).chain(7..STATES) {
            assert!(
                close(f[i], unit[i]),
                "{}: {} vs {}",
                STATE_NAMES[i],
                f[i],
                unit[i]
            );
        }
        for i in 0..OUTPUTS {
            assert!(close(y[i], y_unit[i]), "{}", OUTPUT_NAMES[i]);
        }
        // q̇ = T(q)ω − γ(|q|² − 1)q, and the norm decays: q·q̇ = −γ(|q|² − 1)|q|² < 0.
        let w = Vector3::from_column_slice(&x[10..13]);
        let n2 = scaled_q.norm_squared();
        let expect = quat_rate(&scaled_q, &w) - scaled_q * (me::GAMMA * (n2 - 1.0));
        for i in 0..4 {
            assert!(close(f[3 + i], expect[i]), "q{i}");
        }
        let q_dot = Vector4::from_column_slice(&f[3..7]);
        let decay = scaled_q.dot(&q_dot);
        assert!(close(decay, -me::GAMMA * (n2 - 1.0) * n2), "{decay}");
    }
}

/// The time-only loads (gusts, uncertainty) are smooth but at the noise knots that
/// `next_time_event` announces: their second difference over 1 ms stays at the size of the sines'
/// curvature between knots and is many times that where a knot falls inside (1.3 against 277
/// and more here).
#[test]
fn the_time_only_loads_kink_only_at_the_announced_events() {
    let prm = me::pattern_params();
    let h = 1e-3;
    let loads = |t: f64| {
        let tl = dynamics::time_loads(&prm, t);
        let mut v = tl.wind.as_slice().to_vec();
        v.extend(tl.delta.iter());
        v
    };
    let mut events = Vec::new();
    let mut e = 0.0;
    while e < 3.0 {
        e = me::next_time_event(&prm, e).expect("the uncertainty noise is on");
        events.push(e);
    }
    assert_eq!(events.len(), 30);
    let (mut smooth, mut kinked) = (0.0f64, f64::INFINITY);
    for k in 1..3000 {
        let t = k as f64 * h + 0.25e-3;
        let (a, b, c) = (loads(t - h), loads(t), loads(t + h));
        let d2 = (0..a.len())
            .map(|i| ((a[i] - 2.0 * b[i] + c[i]) / (h * h)).abs())
            .fold(0.0, f64::max);
        if events.iter().any(|&e| (t - h..t + h).contains(&e)) {
            kinked = kinked.min(d2);
        } else {
            smooth = smooth.max(d2);
        }
    }
    println!(
        "second difference: between knots at most {smooth:.3}, across one at least {kinked:.1}"
    );
    assert!(smooth < 5.0, "curvature between knots: {smooth}");
    assert!(
        kinked > 100.0 * smooth,
        "at the knots: {kinked} vs {smooth}"
    );
}
