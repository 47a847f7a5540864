//! Analytic cases of the whole plant (environment and uncertainty off unless stated).

use crate::*;
use nalgebra::Vector3;

fn quiet() -> Params {
    Params {
        switches: Switches::NONE,
        ..Params::default()
    }
}

fn run(prm: &Params, s0: State, u: Input, t_end: f64, h: f64) -> Vec<State> {
    let n = (t_end / h).round() as usize;
    let mut out = vec![s0];
    let mut s = s0;
    for k in 0..n {
        s = rk4_step(prm, &s, &u, k as f64 * h, h);
        out.push(s);
    }
    out
}

#[test]
fn a_spinning_body_keeps_its_inertial_horizontal_velocity() {
    // With no horizontal force, the inertial horizontal velocity of a body spinning about
    // its vertical axis stays constant, while its body-frame velocity turns the other way at the
    // spin rate (v̇_b = −ω × v_b). A flipped Coriolis sign turns the inertial velocity at twice
    // the spin rate instead.
    let mut prm = quiet();
    prm.vehicle.damping_air = [0.0; 6];
    let mut s0 = State::at_rest(Vector3::new(0.0, 0.0, 100.0), Vector3::zeros());
    s0.v = Vector3::new(1.0, 0.0, 0.0);
    s0.w = Vector3::new(0.0, 0.0, 1.0);
    let traj = run(&prm, s0, Input::default(), 1.5, 1e-3);
    for (k, s) in traj.iter().enumerate().step_by(100) {
        let t = k as f64 * 1e-3;
        let v = s.inertial_velocity();
        assert!(
            (v.x - 1.0).abs() < 1e-9 && v.y.abs() < 1e-9,
            "t = {t}: inertial velocity {v:?}"
        );
        // The body has turned by t about z, so its own velocity is [cos t, −sin t, ·].
        assert!(
            (s.v.x - t.cos()).abs() < 1e-6 && (s.v.y + t.sin()).abs() < 1e-6,
            "t = {t}"
        );
        assert!((v.z + 9.81 * t).abs() < 1e-6, "t = {t}: falls at g");
    }
}

#[test]
fn free_fall_in_air_drops_g_over_two() {
    let mut prm = quiet();
    prm.vehicle.damping_air = [0.0; 6];
    let s0 = State::at_rest(Vector3::new(0.0, 0.0, 100.0), Vector3::zeros());
    let end = run(&prm, s0, Input::default(), 1.0, 1e-3).pop().unwrap();
    let drop = 100.0 - end.p.z;
    assert!((drop - 9.81 / 2.0).abs() < 1e-6, "drop {drop}");
    assert!(end.p.x.abs() < 1e-12 && end.p.y.abs() < 1e-12);
}

#[test]
fn deep_underwater_initial_acceleration() {
    let prm = quiet();
    let v = &prm.vehicle;
    let s0 = State::at_rest(Vector3::new(0.0, 0.0, -50.0), Vector3::zeros());
    let (d, loads) = derivative(&prm, &s0, &Input::default(), 0.0);
    assert_eq!(loads.lambda, 1.0);
    let w = v.mass * 9.81;
    let b = 1025.0 * v.volume * 9.81;
    let expect = (b - w) / (v.mass + v.added_mass[2]);
    assert!(expect < 0.0, "default B < W sinks");
    assert!((d.v.z - expect).abs() < 1e-12, "{} vs {expect}", d.v.z);
    assert!(d.v.x.abs() < 1e-15 && d.w.norm() < 1e-15);
}

#[test]
fn hover_underwater_and_in_air() {
    let prm = quiet();
    let v = &prm.vehicle;
    let w = v.mass * 9.81;
    let b = 1025.0 * v.volume * 9.81;
    for (z, thrust) in [(-50.0, w - b), (100.0, w)] {
        let s0 = State::at_rest(Vector3::new(1.0, 2.0, z), Vector3::zeros());
        let u = Input {
            thrust,
            torque: Vector3::zeros(),
            ..Input::default()
        };
        let end = run(&prm, s0, u, 10.0, 1e-3).pop().unwrap();
        assert!(
            (end.p - s0.p).norm() < 1e-9,
            "z = {z}: moved {:?}",
            end.p - s0.p
        );
        assert!(end.v.norm() < 1e-12 && end.w.norm() < 1e-12);
    }
}

#[test]
fn energy_never_increases_without_input_fully_wet_or_dry() {
    for z in [-50.0, 2000.0] {
        let prm = quiet();
        let mut s0 = State::at_rest(Vector3::new(0.0, 0.0, z), Vector3::new(0.3, -0.2, 0.5));
        s0.v = Vector3::new(0.5, -0.3, 0.8);
        s0.w = Vector3::new(0.7, 0.4, -1.5);
        let traj = run(&prm, s0, Input::default(), 20.0, 1e-3);
        let lambda0 = rigid_body::switching(&prm.vehicle, z);
        let mut prev = energy(&prm, &traj[0]);
        for (k, s) in traj.iter().enumerate().skip(1) {
            assert_eq!(
                rigid_body::switching(&prm.vehicle, s.p.z),
                lambda0,
                "stays in one medium"
            );
            let e = energy(&prm, s);
            assert!(
                e <= prev + 1e-9 * (1.0 + prev.abs()),
                "z0 = {z}, step {k}: {e} > {prev}"
            );
            prev = e;
        }
        assert!(prev < energy(&prm, &traj[0]), "damping removed energy");
    }
}

#[test]
fn quaternion_norm_stays_one_over_a_50_second_run() {
    let prm = Params::default(); // environment and uncertainty on
    let s0 = State::at_rest(
        Vector3::new(2.5, 0.5, -0.5),
        Vector3::new(0.0873, 0.0873, 0.1745),
    );
    let u = Input {
        thrust: 20.0,
        torque: Vector3::new(0.01, -0.02, 0.005),
        ..Input::default()
    };
    let mut s = s0;
    let mut worst: f64 = 0.0;
    for k in 0..50_000 {
        s = rk4_step(&prm, &s, &u, k as f64 * 1e-3, 1e-3);
        worst = worst.max((s.q.norm() - 1.0).abs());
    }
    assert!(s.is_finite());
    assert!(worst < 1e-12, "max | |q| - 1 | = {worst:e}");
}

#[test]
fn substeps_split_a_step_into_whole_parts() {
    use plant::substeps;
    assert_eq!(substeps(0.002, 0.001), 2);
    assert_eq!(substeps(0.0005, 0.001), 1);
    assert_eq!(substeps(0.01, 0.001), 10);
    assert_eq!(substeps(0.0105, 0.001), 11);
    assert_eq!(substeps(0.3, 0.1), 3);
}

#[test]
fn advance_does_not_depend_on_how_the_step_is_split() {
    let prm = Params::default();
    let s0 = State::at_rest(Vector3::new(0.0, 0.0, -0.2), Vector3::new(0.05, 0.0, 0.0));
    let u = Input {
        thrust: 10.0,
        torque: Vector3::new(0.0, 0.01, 0.0),
        ..Input::default()
    };
    // 10 ms at once with max_step 1 ms equals ten 1 ms steps.
    let a = advance(&prm, &s0, &u, 0.0, 0.01, 0.001);
    let mut b = s0;
    for k in 0..10 {
        b = advance(&prm, &b, &u, k as f64 * 0.001, 0.001, 0.001);
    }
    assert!(
        (a.p - b.p).norm() < 1e-15 && (a.q - b.q).norm() < 1e-15,
        "{:?} vs {:?}",
        a.p,
        b.p
    );
}

/// A state is finite unless one of its 13 numbers is NaN or infinite, whichever it is; huge finite
/// numbers (whose sum would overflow) are finite.
#[test]
fn a_state_is_finite_unless_one_of_its_numbers_is_not() {
    let s = State::at_rest(Vector3::new(1.0, -2.0, -3.0), Vector3::new(0.1, 0.2, 0.3));
    assert!(s.is_finite());
    let mut huge = s;
    huge.p = Vector3::new(f64::MAX, f64::MAX, -f64::MAX);
    huge.v = Vector3::new(f64::MAX, f64::MAX, f64::MAX);
    assert!(huge.is_finite());
    for k in 0..13 {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut t = s;
            match k {
                0..3 => t.p[k] = bad,
                3..7 => t.q[k - 3] = bad,
                7..10 => t.v[k - 7] = bad,
                _ => t.w[k - 10] = bad,
            }
            assert!(!t.is_finite(), "{bad} at {k}");
        }
    }
}
