//! The controller's unit tests, beside the code in a file of their own.

use super::*;
use proptest::prelude::*;

#[test]
fn guard_is_continuous_at_e0_in_value_and_slope() {
    let (gamma, e0) = (0.6, 0.01);
    for side in [1.0, -1.0] {
        let (a, da) = sig_gamma(side * e0 * (1.0 - 1e-12), gamma, e0);
        let (b, db) = sig_gamma(side * e0, gamma, e0);
        assert!((a - b).abs() < 1e-12, "value {a} vs {b}");
        assert!((da - db).abs() < 1e-9 * db, "slope {da} vs {db}");
    }
    // Odd, monotone, finite slope everywhere (no singularity at 0).
    let mut prev = f64::NEG_INFINITY;
    for k in -3000..=3000 {
        let e = k as f64 * 1e-5;
        let (v, d) = sig_gamma(e, gamma, e0);
        assert!(v > prev && d.is_finite() && d > 0.0, "e = {e}");
        assert!((sig_gamma(-e, gamma, e0).0 + v).abs() < 1e-15);
        prev = v;
    }
    // g′ is the derivative of sig^γ.
    for e in [0.003, 0.0099, 0.02, -0.5] {
        let h = 1e-7;
        let num = (sig_gamma(e + h, gamma, e0).0 - sig_gamma(e - h, gamma, e0).0) / (2.0 * h);
        assert!((num - sig_gamma(e, gamma, e0).1).abs() < 1e-5, "e = {e}");
    }
}

proptest! {
    #[test]
    fn decomposition_inverts_u(ux in -20.0..20.0f64, uy in -20.0..20.0f64, uz in 0.1..40.0f64, yaw in -3.0..3.0f64) {
        let u = Vector3::new(ux, uy, uz);
        // Within the limits, with the body axis along U, R(q_d)[0, 0, T] reproduces U.
        let d = decompose(&u, yaw, &u.normalize(), 1e9, 1.5, 0.05);
        prop_assert!(!d.limited || uz < 20.0f64.hypot(20.0) / 1.5f64.tan());
        if !d.limited {
            let back = rquat(&euler2q(d.roll, d.pitch, yaw)) * Vector3::new(0.0, 0.0, d.thrust);
            prop_assert!((back - u).norm() < 1e-9 * (1.0 + u.norm()), "{:?} vs {:?}", back, u);
        }
    }

    #[test]
    fn decomposition_never_asks_for_a_push_down_or_too_much_tilt(
        ux in -20.0..20.0f64, uy in -20.0..20.0f64, uz in -30.0..30.0f64, yaw in -3.0..3.0f64,
        bx in -1.0..1.0f64, by in -1.0..1.0f64, bz in -1.0..1.0f64,
    ) {
        let (tilt_max, uz_min) = (std::f64::consts::FRAC_PI_3, 0.2);
        let u = Vector3::new(ux, uy, uz);
        let b = Vector3::new(bx, by, bz + 1e-3).normalize();
        let d = decompose(&u, yaw, &b, 54.0, tilt_max, uz_min);
        // The desired thrust direction points up and within the tilt limit: no pitch beyond
        // 90 degrees, so no sign flip of the clamped angle with U_x or U_y.
        let dir = rquat(&euler2q(d.roll, d.pitch, yaw)) * Vector3::z();
        prop_assert!(dir.z >= tilt_max.cos() - 1e-9, "tilt {}", dir.z.acos());
        prop_assert!(d.force.z >= uz_min && d.force.z >= u.z);
        // The horizontal direction of U is kept.
        let (h, hp) = (Vector3::new(u.x, u.y, 0.0), Vector3::new(d.force.x, d.force.y, 0.0));
        prop_assert!(h.cross(&hp).norm() <= 1e-9 * (1.0 + h.norm() * hp.norm()) && h.dot(&hp) >= 0.0);
        prop_assert!((dir - d.force.normalize()).norm() < 1e-9);
        // The thrust is the limited force on the current body axis, within [0, T_max].
        prop_assert!(d.thrust == d.force.dot(&b).clamp(0.0, 54.0));
        prop_assert!(d.limited == (d.force != u || d.force.dot(&b) < 0.0 || d.force.dot(&b) > 54.0));
    }

    #[test]
    fn quaternion_error_of_q_with_itself_is_identity(a in -1.0..1.0f64, b in -1.0..1.0f64, c in -1.0..1.0f64, d in 0.1..1.0f64) {
        let q = Vector4::new(d, a, b, c).normalize();
        let e = quat_mul(&quat_conj(&q), &q);
        prop_assert!((e - Vector4::new(1.0, 0.0, 0.0, 0.0)).norm() < 1e-12);
    }
}

#[test]
fn a_wish_to_go_down_underwater_keeps_the_vehicle_upright() {
    // U_z = -0.21 N with a small U_x. The first §10 gave a pitch beyond 90 degrees,
    // clamped to ±60 and flipping sign with U_x; the revision floors U_z and keeps the tilt.
    for ux in [1e-3, -1e-3, 0.05, -0.05] {
        let d = decompose(
            &Vector3::new(ux, 0.0, -0.21),
            0.0,
            &Vector3::z(),
            54.0,
            std::f64::consts::FRAC_PI_3,
            0.2,
        );
        assert!(d.limited);
        assert_eq!(d.force.z, 0.2);
        assert_eq!(
            d.pitch.signum(),
            ux.signum(),
            "pitch {} for U_x {ux}",
            d.pitch
        );
        assert!(d.pitch.abs() < 0.25, "pitch {} for U_x {ux}", d.pitch);
        assert!((d.thrust - 0.2).abs() < 1e-12);
    }
    // With the body axis upside down the rotors give nothing rather than push the wrong way.
    let d = decompose(
        &Vector3::new(0.0, 0.0, 5.0),
        0.0,
        &-Vector3::z(),
        54.0,
        1.0,
        0.2,
    );
    assert_eq!(d.thrust, 0.0);
    assert!(d.limited);
}

fn hover_measurement(z: f64) -> Measurement {
    Measurement {
        p: Vector3::new(0.0, 0.0, z),
        v: Vector3::zeros(),
        q: Vector4::new(1.0, 0.0, 0.0, 0.0),
        w: Vector3::zeros(),
    }
}

#[test]
fn adaptive_gains_hold_still_while_the_force_is_limited() {
    // Underwater, 5 m beside the reference: the horizontal force is far beyond the tilt limit.
    let mut c = Controller::new(Algorithm::Proposed, Gains::default(), Nominal::default());
    let rf = Reference::hold(Vector3::new(5.0, 0.0, -3.0), 0.0);
    let m = hover_measurement(-3.0);
    let before = c.step(&m, &rf, 0.0, 0.002);
    assert!(before.force_limited);
    let after = c.step(&m, &rf, 0.002, 0.002);
    assert_eq!(
        after.rho_hat, before.rho_hat,
        "rho_hat integrated while limited"
    );
    // Right on the reference nothing is limited and rho_hat moves (σ-modification and |s|).
    let mut c = Controller::new(Algorithm::Proposed, Gains::default(), Nominal::default());
    let rf = Reference::hold(Vector3::new(0.02, 0.0, -3.0), 0.0);
    let before = c.step(&m, &rf, 0.0, 0.002);
    assert!(!before.force_limited);
    let after = c.step(&m, &rf, 0.002, 0.002);
    assert_ne!(after.rho_hat, before.rho_hat);
}

#[test]
fn attitude_filter_follows_with_bounded_rate_and_its_own_derivatives() {
    let f = crate::params::AttitudeFilter::default();
    let target = euler2q(0.9, -0.4, 0.3);
    let (mut q, mut w) = (Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::zeros());
    let dt = 0.002;
    let mut peak_rate = 0.0f64;
    let mut peak_acc = 0.0f64;
    for k in 0..2000 {
        let lambda = if k < 1000 { 1.0 } else { 0.0 };
        let (dw, (q1, w1)) = f.advance(&q, &w, &target, lambda, dt);
        peak_rate = peak_rate.max(w.norm());
        peak_acc = peak_acc.max(dw.norm());
        // ω_f integrates to q_f: the step of q is exactly the rotation by ω_f dt.
        let dq = quat_mul(&quat_conj(&q), &q1);
        let v = Vector3::new(dq[1], dq[2], dq[3]);
        let rot = if v.norm() > 0.0 {
            v * (2.0 * v.norm().atan2(dq[0]) / v.norm())
        } else {
            v
        };
        assert!((rot - w * dt).norm() < 1e-12, "step {k}");
        assert!((w1 - (w + dt * dw)).norm() < 1e-15);
        q = q1;
        w = w1;
    }
    assert!(peak_rate <= f.rate_max[0] + 1e-9, "rate {peak_rate}");
    assert!(peak_acc <= f.accel_max[1] + 1e-9 && peak_acc > 0.9 * f.accel_max[0]);
    let e = quat_mul(&quat_conj(&q), &target);
    assert!(e[0].abs() > 1.0 - 1e-9, "not converged: {e:?}");
    assert!(w.norm() < 1e-6);
    // A slow controller (20 Hz) stays stable: the gains are capped by the step.
    let (mut q, mut w) = (Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::zeros());
    for _ in 0..400 {
        let (_, (q1, w1)) = f.advance(&q, &w, &target, 1.0, 0.05);
        q = q1;
        w = w1;
        assert!(w.norm() <= f.rate_max[0] + 1e-9);
    }
    assert!(quat_mul(&quat_conj(&q), &target)[0].abs() > 1.0 - 1e-6);
}

#[test]
fn adaptive_gains_only_leak_while_the_attitude_lags_the_demand() {
    // Two samples whose velocities differ, so that the demanded attitude moves and the filtered
    // one is behind it at the second: with a zero lag allowance ρ̂ only leaks there; with the
    // default (20°) it adapts as usual.
    let rf = Reference::hold(Vector3::new(0.02, 0.0, -3.0), 0.0);
    let m0 = hover_measurement(-3.0);
    let m1 = Measurement {
        v: Vector3::new(0.004, -0.002, 0.0),
        ..m0
    };
    let run = |lag: f64| {
        let g = Gains {
            rho_leak_lag: lag,
            ..Gains::default()
        };
        let mut c = Controller::new(Algorithm::Proposed, g, Nominal::default());
        c.step(&m0, &rf, 0.0, 0.002);
        let before = c.step(&m1, &rf, 0.002, 0.002);
        assert!(!before.force_limited);
        let after = c.step(&m1, &rf, 0.004, 0.002);
        assert!(!after.force_limited);
        (before.rho_hat, after.rho_hat, before.s)
    };
    let g = Gains::default();
    let (before, after, _) = run(0.0);
    let leak = before * (1.0 - 0.002 * g.gamma_rho * g.sigma);
    assert!((after - leak).norm() < 1e-15, "{after:?} vs {leak:?}");
    let (before, after, s) = run(g.rho_leak_lag);
    let adapt = before + 0.002 * g.gamma_rho * (s.abs() - g.sigma * before);
    assert!((after - adapt).norm() < 1e-15, "{after:?} vs {adapt:?}");
    assert!((adapt - leak).norm() > 1e-6);
    // On the very first sample the filter starts on the demand (lag exactly 0): even a zero
    // allowance adapts there.
    let mut c = Controller::new(
        Algorithm::Proposed,
        Gains {
            rho_leak_lag: 0.0,
            ..Gains::default()
        },
        Nominal::default(),
    );
    let first = c.step(&m0, &rf, 0.0, 0.002);
    let second = c.step(&m0, &rf, 0.002, 0.002);
    let adapt = first.rho_hat + 0.002 * g.gamma_rho * (first.s.abs() - g.sigma * first.rho_hat);
    assert!((second.rho_hat - adapt).norm() < 1e-15);
}

#[test]
fn the_lag_is_the_angle_between_thrust_directions_and_the_leak_beats_the_freeze() {
    let mut c = Controller::new(Algorithm::Proposed, Gains::default(), Nominal::default());
    let dec = |roll: f64, pitch: f64| Decomposition {
        thrust: 1.0,
        roll,
        pitch,
        force: Vector3::z(),
        limited: true,
    };
    // The filter upright, the demand 30° (25° + 5° about the other axis: 25.5°) or 10° away.
    c.att = Some((Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::zeros()));
    for (roll, pitch) in [(0.0f64, 30f64), (10.0, 0.0), (5.0, 25.0)] {
        let (r, p) = (roll.to_radians(), pitch.to_radians());
        let des = c.desired_attitude(&dec(r, p), 0.7, 1.0, 0.0, 0.002, false);
        let want = (r.cos() * p.cos()).acos();
        assert!((des.lag - want).abs() < 1e-9, "{} vs {}", des.lag, want);
    }
    // A yaw of the demand alone moves no thrust direction.
    let des = c.desired_attitude(&dec(0.0, 0.0), 1.2, 1.0, 0.0, 0.002, false);
    assert!(des.lag < 1e-9, "{}", des.lag);
    // 30° behind while the force is limited: ρ̂ leaks (a freeze would keep it); 10° behind
    // and limited: it holds still (model §10).
    let g = Gains::default();
    let m = hover_measurement(-3.0);
    c.rho_hat = Vector3::new(0.3, 0.2, 0.1);
    let cmd = Command {
        force_limited: true,
        s: Vector3::new(0.5, -0.5, 0.5),
        ..Command::default()
    };
    for (pitch, leaks) in [(30f64, true), (10.0, false)] {
        let mut k = c.clone();
        let des = k.desired_attitude(&dec(0.0, pitch.to_radians()), 0.0, 1.0, 0.0, 0.002, false);
        let before = k.rho_hat;
        k.advance(&m, &cmd, &des, 0.0, 0.002);
        let want = if leaks {
            before * (1.0 - 0.002 * g.gamma_rho * g.sigma)
        } else {
            before
        };
        assert_eq!(k.rho_hat, want, "pitch {pitch}");
    }
}

#[test]
fn attitude_filter_brakes_in_time_and_does_not_overshoot_a_large_swing() {
    // A 60° swing of the desired tilt, underwater and in air: the filtered attitude arrives
    // without passing the target (the linear rate command overshot such a swing by about 10°)
    // and at full rate for most of the way (it is not merely slow).
    let f = crate::params::AttitudeFilter::default();
    let target_angle = 60f64.to_radians();
    let target = euler2q(0.0, target_angle, 0.0);
    for (lambda, m) in [(1.0, 0), (0.0, 1)] {
        let (mut q, mut w) = (Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::zeros());
        let (mut peak, mut arrived) = (0.0f64, None);
        for k in 0..1500 {
            let (_, (q1, w1)) = f.advance(&q, &w, &target, lambda, 0.002);
            (q, w) = (q1, w1);
            let pitch = 2.0 * q[2].atan2(q[0]);
            peak = peak.max(pitch);
            if arrived.is_none() && (target_angle - pitch).abs() < 0.5f64.to_radians() {
                arrived = Some(k as f64 * 0.002);
            }
        }
        let overshoot = (peak - target_angle).to_degrees();
        assert!(overshoot < 0.2, "λ {lambda}: overshoot {overshoot:.2}°");
        // The fastest arrival with rate ω_max and acceleration α_max, plus a third.
        let (rate, acc) = (f.rate_max[m], f.accel_max[m]);
        let fastest = target_angle / rate + rate / acc;
        let t = arrived.expect("never arrived");
        assert!(
            t < 1.35 * fastest,
            "λ {lambda}: arrived at {t:.3} s, fastest {fastest:.3} s"
        );
    }
}

#[test]
fn quaternion_product_is_hamiltons_and_composes_rotations() {
    // 90° about z after 90° about x: Hamilton's product gives [½, ½, ½, ½] (JPL's would give
    // [½, ½, −½, ½]); and R(a ⊗ b) = R(a) R(b) for body-to-inertial rotations.
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let a = Vector4::new(h, 0.0, 0.0, h);
    let b = Vector4::new(h, h, 0.0, 0.0);
    let ab = quat_mul(&a, &b);
    assert!(
        (ab - Vector4::new(0.5, 0.5, 0.5, 0.5)).norm() < 1e-15,
        "{ab:?}"
    );
    assert!((rquat(&ab) - rquat(&a) * rquat(&b)).norm() < 1e-14);
    // x goes to y under a (z rotation) and stays x under b: the composition maps x to y.
    assert!((rquat(&ab) * Vector3::x() - Vector3::y()).norm() < 1e-14);
}

/// The closed loop of the real controller and plant holding a point at 20 m depth, with the
/// environment off and the spec's model mismatch (nominal volume 0.98 V): what is left for
/// the position observer to find is the mismatch itself.
fn deep_hover(algorithm: Algorithm) -> Vec<crate::sim::Sample> {
    let p = Vector3::new(0.0, 0.0, -20.0);
    let plant = dynamics::Params {
        switches: dynamics::Switches::NONE,
        ..dynamics::Params::default()
    };
    let reference = move |_: f64| Reference::hold(p, 0.0);
    let sc = crate::sim::Scenario {
        plant,
        p0: p,
        euler0: Vector3::zeros(),
        algorithm,
        gains: Gains::default(),
        trajectory: Trajectory::External,
        external: &reference,
        stop: 20.0,
    };
    crate::sim::simulate(&sc, 0.002, 0.001)
}

#[test]
fn the_position_observer_of_the_real_controller_finds_the_model_mismatch() {
    let s = deep_hover(Algorithm::Proposed);
    let last = s.last().expect("samples");
    // At rest the true lumped disturbance is minus the nominal model's acceleration: the
    // nominal volume is 2 % short, so the model expects the vehicle to sink.
    let d_true = -last.cmd.a_nominal;
    println!("d_hat_p {:?}, true {:?}", last.cmd.d_hat_p, d_true);
    assert!(
        d_true.z > 0.1,
        "the mismatch leaves a disturbance: {d_true:?}"
    );
    assert!((last.cmd.d_hat_p - d_true).norm() < 1e-3 * d_true.norm());
    assert!(last.cmd.e.norm() < 1e-4, "error {:?}", last.cmd.e);
    // Without the observer in the law the mismatch shows up as an error instead.
    let n = deep_hover(Algorithm::NoObserver);
    assert!(n.last().expect("samples").cmd.e.norm() > 10.0 * last.cmd.e.norm());
}

#[test]
fn the_adaptive_gain_of_the_real_controller_follows_its_law() {
    // A constant measurement 2 cm off the reference in air: s is constant, so ρ̂ follows the
    // discrete law ρ_{k+1} = ρ_k + dt γ_ρ (|s| − σ ρ_k), whose closed form is
    // ρ_k = S + (ρ0 − S)(1 − dt γ_ρ σ)^k with S = |s|/σ.
    let g = Gains::default();
    let mut c = Controller::new(Algorithm::Proposed, g.clone(), Nominal::default());
    let m = hover_measurement(5.0);
    let rf = Reference::hold(Vector3::new(0.02, -0.01, 5.0), 0.0);
    let dt = 0.002;
    let first = c.step(&m, &rf, 0.0, dt);
    let s_abs = first.s.abs();
    assert!(s_abs.x > 0.0 && s_abs.y > 0.0 && !first.force_limited);
    let r = 1.0 - dt * g.gamma_rho * g.sigma;
    for k in 1..=2000u32 {
        let cmd = c.step(&m, &rf, f64::from(k) * dt, dt);
        assert_eq!(cmd.s, first.s);
        assert!(!cmd.force_limited);
        for i in 0..3 {
            let big_s = s_abs[i] / g.sigma;
            let expected = big_s + (g.rho0 - big_s) * r.powi(k as i32);
            assert!(
                (cmd.rho_hat[i] - expected).abs() < 1e-12 * (1.0 + expected),
                "k = {k}, axis {i}: {} vs {expected}",
                cmd.rho_hat[i]
            );
        }
    }
}

#[test]
fn the_attitude_observer_estimate_enters_the_torque_as_minus_j_times_it() {
    // A measured rate the nominal model cannot explain: the attitude observer's estimate grows.
    // The position observer is made inert (tiny gains), so the observer-free copy differs only
    // in the attitude observer term of the torque law.
    let g = Gains {
        l1: 1e-12,
        l2: 1e-12,
        ..Gains::default()
    };
    let nominal = Nominal::default();
    let mut c = Controller::new(Algorithm::Proposed, g, nominal.clone());
    let mut m = hover_measurement(5.0);
    m.w = Vector3::new(0.05, -0.03, 0.01);
    let rf = Reference::hold(Vector3::new(0.0, 0.0, 5.0), 0.0);
    let mut checked = 0;
    for k in 0..400u32 {
        let t = f64::from(k) * 0.002;
        let mut without = c.clone();
        without.algorithm = Algorithm::NoObserver;
        let a = c.step(&m, &rf, t, 0.002);
        let b = without.step(&m, &rf, t, 0.002);
        let j = mass_diagonal(&nominal.vehicle, 0.0);
        let expected = b.torque - Vector3::new(j[3], j[4], j[5]).component_mul(&a.d_hat_w);
        if !a.saturated && !b.saturated && a.d_hat_w.norm() > 1e-3 {
            assert!(
                (a.torque - expected).norm() < 1e-9,
                "k = {k}: {:?} vs {expected:?}",
                a.torque
            );
            checked += 1;
        }
    }
    assert!(
        checked > 100,
        "only {checked} samples with a sizeable estimate"
    );
}

/// The check of a restored state: a reachable state passes, one non-finite number or one
/// gain out of its domain does not.
#[test]
fn check_refuses_a_non_finite_number_and_a_gain_out_of_its_domain() {
    let fresh = || Controller::new(Algorithm::Proposed, Gains::default(), Nominal::default());
    assert_eq!(fresh().check(), Ok(()));
    let mut c = fresh();
    c.d_hat_p.y = f64::NAN;
    assert_eq!(c.check(), Err(StateError::NonFinite));
    let mut c = fresh();
    c.w_hat.z = f64::INFINITY;
    assert_eq!(c.check(), Err(StateError::NonFinite));
    let mut c = fresh();
    c.gains.gamma = 1.5;
    assert!(
        matches!(c.check(), Err(StateError::Gains(_))),
        "{:?}",
        c.check()
    );
}

/// The baseline differentiates the desired quaternion: a yaw reference through ±π flips the
/// quaternion's sign in one step. The commands must be those of the same turn anywhere else
/// (the problem is symmetric about the vertical: body-frame torques are equal).
#[test]
fn a_desired_quaternion_that_changes_sign_commands_what_the_same_turn_does_elsewhere() {
    let p = Vector3::new(0.0, 0.0, 5.0);
    let turn = |before: f64, after: f64| {
        let mut c = Controller::new(Algorithm::Baseline, Gains::default(), Nominal::default());
        let m = |yaw: f64| Measurement {
            p,
            v: Vector3::zeros(),
            q: euler2q(0.0, 0.0, yaw),
            w: Vector3::zeros(),
        };
        c.step(&m(before), &Reference::hold(p, before), 0.0, 0.002);
        c.step(&m(after), &Reference::hold(p, after), 0.002, 0.002)
            .torque
    };
    let pi = std::f64::consts::PI;
    assert!(
        euler2q(0.0, 0.0, pi - 0.001).dot(&euler2q(0.0, 0.0, -pi + 0.001)) < 0.0,
        "the test crosses the sign"
    );
    let across = turn(pi - 0.001, -pi + 0.001);
    let elsewhere = turn(1.0 - 0.001, 1.0 + 0.001);
    assert!(
        elsewhere.z.abs() > 1e-6,
        "the turn commands a yaw torque: {elsewhere:?}"
    );
    assert!(
        (across - elsewhere).norm() < 1e-6 * elsewhere.norm(),
        "{across:?} vs {elsewhere:?}"
    );
}
