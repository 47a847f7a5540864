//! The plant's external environment inputs (model §2): each non-zero input acts like the
//! built-in term or the load it stands for. (That zero inputs change nothing, bit for bit, is
//! `control/tests/bit_identity.rs`: both cases and every switch combination against the code
//! before the inputs.)

use dynamics::{External, Input, Params, State, Switches, derivative};
use nalgebra::Vector3;

fn at(p: [f64; 3], euler: [f64; 3]) -> State {
    let mut s = State::at_rest(Vector3::from(p), Vector3::from(euler));
    s.v = Vector3::new(0.3, -0.2, 0.5);
    s.w = Vector3::new(0.1, 0.05, -0.2);
    s
}

fn close(a: &dynamics::Derivative, b: &dynamics::Derivative, tol: f64) -> bool {
    (a.v - b.v).norm() <= tol && (a.w - b.w).norm() <= tol && a.p == b.p && a.q == b.q
}

#[test]
fn an_external_wind_or_current_acts_like_the_built_in_one() {
    // A steady built-in wind (gusts off) and current against the same velocities given from outside
    // with the built-in ones off, in air, across the surface and underwater.
    let mut on = Params {
        switches: Switches {
            wind: true,
            current: true,
            ..Switches::NONE
        },
        ..Params::default()
    };
    on.env.gust_amplitude = [0.0; 3];
    let off = Params {
        switches: Switches::NONE,
        ..on.clone()
    };
    let external = External {
        wind: Vector3::from(on.env.wind_mean),
        current: Vector3::from(on.env.current),
        ..External::default()
    };
    for z in [2.0, 0.1, -0.1, -3.0] {
        let s = at([0.4, -0.2, z], [0.2, -0.1, 0.5]);
        let u = Input {
            thrust: 20.0,
            ..Input::default()
        };
        let (a, la) = derivative(&on, &s, &u, 1.3);
        let (b, lb) = derivative(&off, &s, &Input { external, ..u }, 1.3);
        assert!(close(&a, &b, 1e-12), "z = {z}: {a:?} vs {b:?}");
        assert!((la.env_force_body - lb.env_force_body).norm() < 1e-12);
        // Given on top of the built-in one, the external velocity doubles the medium's.
        let doubled = Params {
            env: dynamics::Environment {
                wind_mean: on.env.wind_mean.map(|w| 2.0 * w),
                current: on.env.current.map(|c| 2.0 * c),
                ..on.env.clone()
            },
            ..on.clone()
        };
        let (c, _) = derivative(&on, &s, &Input { external, ..u }, 1.3);
        let (d, _) = derivative(&doubled, &s, &u, 1.3);
        assert!(close(&c, &d, 1e-12), "z = {z}: {c:?} vs {d:?}");
        // And it does load the vehicle.
        assert!(
            (a.v - derivative(&off, &s, &u, 1.3).0.v).norm() > 1e-3,
            "z = {z}"
        );
    }
}

#[test]
fn an_external_force_and_torque_act_like_thrust_and_control_torque() {
    // The thrust along body z given instead as an inertial force R·[0, 0, T] through the CG, and the
    // control torque given as an external body torque: the same accelerations.
    let prm = Params::default();
    for (z, euler) in [
        (-2.0, [0.3, -0.2, 1.0]),
        (0.05, [-0.4, 0.6, -2.0]),
        (3.0, [1.2, 0.1, 0.3]),
    ] {
        let s = at([0.4, -0.2, z], euler);
        let r = dynamics::kinematics::rquat(&s.q);
        let torque = Vector3::new(0.4, -0.3, 0.05);
        let controls = Input {
            thrust: 17.0,
            torque,
            ..Input::default()
        };
        let external = Input {
            external: External {
                force: r * Vector3::new(0.0, 0.0, 17.0),
                torque,
                ..External::default()
            },
            ..Input::default()
        };
        let (a, la) = derivative(&prm, &s, &controls, 2.1);
        let (b, lb) = derivative(&prm, &s, &external, 2.1);
        assert!(close(&a, &b, 1e-12), "z = {z}: {a:?} vs {b:?}");
        // The external load is part of the environmental load the plant reports.
        let (_, l0) = derivative(&prm, &s, &Input::default(), 2.1);
        assert!(
            (lb.env_force_body - l0.env_force_body - Vector3::new(0.0, 0.0, 17.0)).norm() < 1e-9
        );
        assert!((lb.env_torque_body - l0.env_torque_body - torque).norm() < 1e-12);
        assert_eq!(la.env_force_body, l0.env_force_body);
    }
}

#[test]
fn saturation_keeps_the_external_inputs() {
    let prm = Params::default();
    let external = External {
        wind: Vector3::new(1e3, 0.0, 0.0),
        current: Vector3::new(0.0, -50.0, 0.0),
        force: Vector3::new(1e4, 0.0, 0.0),
        torque: Vector3::new(0.0, 0.0, 1e3),
    };
    let u = Input {
        thrust: 1e6,
        external,
        ..Input::default()
    };
    let s = u.saturated(&prm);
    assert_eq!(s.external, external);
    assert_eq!(s.thrust, prm.vehicle.thrust_max);
    assert!(external.is_finite());
    assert!(
        !External {
            force: Vector3::new(f64::NAN, 0.0, 0.0),
            ..external
        }
        .is_finite()
    );
}

#[test]
fn saturation_clamps_both_ways() {
    let prm = Params::default();
    let v = &prm.vehicle;
    for sign in [1.0, -1.0] {
        let u = Input {
            thrust: sign * 1e6,
            torque: Vector3::new(sign * 1e3, sign * 1e3, sign * 1e3),
            ..Input::default()
        }
        .saturated(&prm);
        let want = Vector3::new(v.torque_max_xy, v.torque_max_xy, v.torque_max_z) * sign;
        assert_eq!(u.torque, want, "sign {sign}");
        assert_eq!(u.thrust, if sign > 0.0 { v.thrust_max } else { 0.0 });
    }
}
