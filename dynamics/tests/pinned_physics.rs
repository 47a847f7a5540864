//! The plant's geometry pinned against values worked out by hand in this file: the order of the
//! quaternion product in the attitude kinematics, the point where buoyancy acts and the point
//! where the wind pressure acts. Each is otherwise noticed only far away, by the closed loop and
//! the bit-identity tests of the controller; here a mistake in one of them fails a test of the
//! plant itself, whatever the parameters are read from.
//!
//! Nothing below calls the crate's own rotation or quaternion helpers: rotations are written out
//! from the quaternion's components (scalar first, body to inertial, as `kinematics` states).
// Components are compared by index across several vectors and hand-computed arrays at once.
#![allow(clippy::needless_range_loop)]

use dynamics::{Input, Params, State, Switches, SwitchingForm, derivative, rk4_step};
use nalgebra::{Vector3, Vector4};

/// Everything off, as the analytic tests of the crate use it.
fn quiet() -> Params {
    Params {
        switches: Switches::NONE,
        ..Params::default()
    }
}

/// At rest at height `z` with attitude `q`.
fn at_rest(z: f64, q: Vector4<f64>) -> State {
    State {
        p: Vector3::new(0.3, -0.2, z),
        q,
        v: Vector3::zeros(),
        w: Vector3::zeros(),
    }
}

/// The Hamilton product a ⊗ b of scalar-first quaternions, component by component.
fn hamilton(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    let [a0, a1, a2, a3] = a;
    let [b0, b1, b2, b3] = b;
    [
        a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3,
        a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2,
        a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1,
        a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0,
    ]
}

/// The rotation by `angle` about the unit axis `n`: [cos(angle/2), sin(angle/2) n].
fn about(n: [f64; 3], angle: f64) -> Vector4<f64> {
    let (s, c) = (0.5 * angle).sin_cos();
    Vector4::new(c, s * n[0], s * n[1], s * n[2])
}

/// The body x and z axes in the inertial frame (first and third columns of R(q)), written out.
fn body_axes(q: &Vector4<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let (q0, q1, q2, q3) = (q[0], q[1], q[2], q[3]);
    let x = Vector3::new(
        q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3,
        2.0 * (q1 * q2 + q0 * q3),
        2.0 * (q1 * q3 - q0 * q2),
    );
    let z = Vector3::new(
        2.0 * (q1 * q3 + q0 * q2),
        2.0 * (q2 * q3 - q0 * q1),
        q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3,
    );
    (x, z)
}

/// The inertial up direction e_z seen in the body frame (third row of R(q)), written out.
fn up_in_body(q: &Vector4<f64>) -> Vector3<f64> {
    let (q0, q1, q2, q3) = (q[0], q[1], q[2], q[3]);
    Vector3::new(
        2.0 * (q1 * q3 - q0 * q2),
        2.0 * (q2 * q3 + q0 * q1),
        q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3,
    )
}

/// a × b, component by component.
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * (1.0 + a.abs().max(b.abs()))
}

/// q̇ = ½ q ⊗ (0, ω) with ω the body rate (q body → inertial): the plant's derivative against the
/// product written out, at an attitude and rate for which ½ (0, ω) ⊗ q is far from it.
#[test]
fn the_attitude_rate_is_half_q_times_the_body_rate() {
    let prm = quiet();
    let q = Vector4::new(0.8, 0.3, -0.4, 0.5).normalize();
    let w = Vector3::new(0.7, -1.3, 2.1);
    let mut s = at_rest(-3.0, q);
    s.w = w;
    let (d, _) = derivative(&prm, &s, &Input::default(), 0.0);
    let qa = [q[0], q[1], q[2], q[3]];
    let wq = [0.0, w.x, w.y, w.z];
    let want = hamilton(qa, wq).map(|x| 0.5 * x);
    let swapped = hamilton(wq, qa).map(|x| 0.5 * x);
    for k in 0..4 {
        assert!(
            close(d.q[k], want[k], 1e-14),
            "q̇[{k}] = {} against ½ q⊗ω = {}",
            d.q[k],
            want[k]
        );
    }
    // The two orders differ by ε × ω here, so the check above tells them apart.
    let apart: f64 = (0..4).map(|k| (want[k] - swapped[k]).abs()).sum();
    assert!(apart > 0.5, "the orders differ by {apart}");
}

/// A constant body rate about body z, from a tilted attitude: the body z axis stays where it is in
/// the inertial frame while the body x axis turns about it at the rate. With the product the other
/// way round the rate would be taken about the inertial z axis, and the tilted body z axis would
/// circle it instead.
#[test]
fn a_spin_about_body_z_keeps_the_body_z_axis_fixed_and_turns_the_heading() {
    let mut prm = quiet();
    prm.vehicle.damping_air = [0.0; 6];
    let r = 2.0;
    let q0 = about([0.6, 0.8, 0.0], 0.5);
    let mut s = at_rest(1000.0, q0); // in air: λ = 0, the mass is the same along every axis
    s.w = Vector3::new(0.0, 0.0, r);
    let (x0, k) = body_axes(&q0);
    assert!(k.z < 0.9, "tilted: body z {k:?}");
    let h = 1e-3;
    for step in 1..=1500 {
        s = rk4_step(&prm, &s, &Input::default(), (step - 1) as f64 * h, h);
        if step % 100 != 0 {
            continue;
        }
        let t = step as f64 * h;
        assert!(
            (s.w - Vector3::new(0.0, 0.0, r)).norm() < 1e-9,
            "t = {t}: a spin about a principal axis stays constant, {:?}",
            s.w
        );
        let (x, z) = body_axes(&s.q);
        assert!(
            (z - k).norm() < 1e-9,
            "t = {t}: body z {z:?} moved from {k:?}"
        );
        // Rodrigues about the fixed axis k (x0 ⊥ k): x0 cos(rt) + (k × x0) sin(rt).
        let (sn, cs) = (r * t).sin_cos();
        let kx = cross([k.x, k.y, k.z], [x0.x, x0.y, x0.z]);
        let want = Vector3::new(
            x0.x * cs + kx[0] * sn,
            x0.y * cs + kx[1] * sn,
            x0.z * cs + kx[2] * sn,
        );
        assert!(
            (x - want).norm() < 1e-9,
            "t = {t}: body x {x:?}, want {want:?}"
        );
    }
}

/// Fully submerged, tilted by α about a horizontal axis n, at rest with everything else off: the
/// buoyancy B = ρ V g acts at r_B = [0, 0, z_B0] (above the CG along body z), so the moment about
/// the CG is r_B × f_B with f_B = B Rᵀ e_z = B [−sin α n_y, sin α n_x, cos α], that is
/// −z_B0 B sin α n: it turns the vehicle back upright. The weight acts at the CG and adds no
/// moment. A buoyancy at the CG gives no moment, one at −z_B0 the opposite one.
#[test]
fn fully_submerged_buoyancy_acts_above_the_cg_and_rights_the_vehicle() {
    let prm = quiet();
    let v = &prm.vehicle;
    let (rho, g) = (prm.env.rho_water, prm.env.gravity);
    let (n, alpha) = ([0.6, 0.8, 0.0], 0.3);
    let s = at_rest(-50.0, about(n, alpha));
    let (d, loads) = derivative(&prm, &s, &Input::default(), 0.0);
    assert_eq!(loads.lambda, 1.0, "fully submerged");
    let b = rho * v.volume * g;
    let w = v.mass * g;
    let (sa, ca) = alpha.sin_cos();
    let up = [-sa * n[1], sa * n[0], ca]; // Rᵀ e_z for this attitude
    assert!((up_in_body(&s.q) - Vector3::from(up)).norm() < 1e-15);
    let f_b = up.map(|u| b * u);
    let m = cross([0.0, 0.0, v.z_b0], f_b);
    assert!(
        close(m[0], -v.z_b0 * b * sa * n[0], 1e-12) && close(m[1], -v.z_b0 * b * sa * n[1], 1e-12),
        "r_B × f_B = {m:?}"
    );
    assert!(
        v.z_b0 > 0.0,
        "the spec's centre of buoyancy is above the CG"
    );
    assert!(
        m[0] * n[0] + m[1] * n[1] < 0.0 && m[2] == 0.0,
        "the moment opposes the tilt: {m:?}"
    );
    let a = v.added_mass;
    let want_w = [
        m[0] / (v.inertia[0] + a[3]),
        m[1] / (v.inertia[1] + a[4]),
        m[2] / (v.inertia[2] + a[5]),
    ];
    for k in 0..3 {
        assert!(
            close(d.w[k], want_w[k], 1e-12),
            "ω̇[{k}] = {} against {} (r_B × f_B over the inertia)",
            d.w[k],
            want_w[k]
        );
    }
    // The net force (B − W) along the inertial vertical, over the mass with its added mass.
    for k in 0..3 {
        let want = (b - w) * up[k] / (v.mass + a[k]);
        assert!(
            close(d.v[k], want, 1e-12),
            "v̇[{k}] = {} against {want}",
            d.v[k]
        );
    }
    // The sign that rights: the rate builds up against the tilt.
    assert!(d.w.x * n[0] + d.w.y * n[1] < 0.0, "ω̇ = {:?}", d.w);
}

/// Across the surface the buoyancy λ ρ V g acts at z_B(λ) = z_B0 − (1 − λ) L_c/2 above the CG, L_c =
/// V/(πR²) the chamber's equivalent length (the centre sinks with the water line, model §5.4), with
/// λ worked out here from each switching form's formula.
#[test]
fn partly_submerged_buoyancy_acts_at_the_centre_that_sinks_with_the_water_line() {
    let alpha = 0.25;
    let n = [1.0, 0.0, 0.0];
    for (form, z) in [
        (SwitchingForm::Linear, 0.1),
        (SwitchingForm::Linear, -0.2),
        (SwitchingForm::Tanh, 0.05),
        (SwitchingForm::Tanh, -0.12),
    ] {
        let mut prm = quiet();
        prm.vehicle.switching = form;
        let v = &prm.vehicle;
        let h = v.height;
        let lambda = match form {
            SwitchingForm::Linear => (0.5 * h - z) / h,
            _ => 0.5 * (1.0 - (v.kappa * z / h).tanh()),
        };
        assert!(
            lambda > 0.1 && lambda < 0.9,
            "{form:?} at {z}: λ = {lambda}"
        );
        let s = at_rest(z, about(n, alpha));
        let (d, loads) = derivative(&prm, &s, &Input::default(), 0.0);
        assert!(close(loads.lambda, lambda, 1e-14), "{form:?} at {z}");
        let b = lambda * prm.env.rho_water * v.volume * prm.env.gravity;
        let chamber = v.volume / (std::f64::consts::PI * v.radius * v.radius);
        let z_b = v.z_b0 - (1.0 - lambda) * 0.5 * chamber;
        let (sa, ca) = alpha.sin_cos();
        assert!((up_in_body(&s.q) - Vector3::new(0.0, sa, ca)).norm() < 1e-15);
        let m = cross([0.0, 0.0, z_b], [0.0, b * sa, b * ca]);
        let want = m[0] / (v.inertia[0] + lambda * v.added_mass[3]);
        assert!(
            close(d.w.x, want, 1e-12) && d.w.y.abs() < 1e-15 && d.w.z.abs() < 1e-15,
            "{form:?} at z = {z}: ω̇ = {:?}, want [{want}, 0, 0]",
            d.w
        );
    }
}

/// The wind alone (gusts off), at rest with a heading ψ: the wind seen in the body is
/// [c w_x + s w_y, −s w_x + c w_y, w_z], the force (1 − λ) K ⊙ |v| ⊙ v on the dry part.
fn wind_case(form: SwitchingForm, z: f64) -> (Params, State, [f64; 3]) {
    let mut prm = Params {
        switches: Switches {
            wind: true,
            ..Switches::NONE
        },
        ..Params::default()
    };
    prm.vehicle.switching = form;
    prm.env.gust_amplitude = [0.0; 3];
    prm.env.wind_mean = [4.0, 3.0, 1.5];
    let psi = 1.2;
    let s = at_rest(z, about([0.0, 0.0, 1.0], psi));
    let (sp, cp) = psi.sin_cos();
    let [wx, wy, wz] = prm.env.wind_mean;
    (prm, s, [cp * wx + sp * wy, -sp * wx + cp * wy, wz])
}

/// Fully in air the wind pressure acts at the centre of the dry part, which is the whole hull,
/// centred on the CG: the wind pushes without turning. A point at either end of the hull would
/// turn the vehicle by (±H/2 e_z) × F.
#[test]
fn in_air_the_wind_acts_at_the_middle_of_the_hull() {
    let (prm, s, rel) = wind_case(SwitchingForm::Tanh, 1000.0);
    let (d, loads) = derivative(&prm, &s, &Input::default(), 0.0);
    assert_eq!(loads.lambda, 0.0, "fully dry");
    let k = prm.env.k_wind;
    let f = [0, 1, 2].map(|i| k[i] * rel[i].abs() * rel[i]);
    assert!(
        f[0].abs() > 0.1 && f[1].abs() > 0.01,
        "a real wind load: {f:?}"
    );
    for i in 0..3 {
        assert!(
            close(loads.env_force_body[i], f[i], 1e-12),
            "wind force [{i}] = {} against {}",
            loads.env_force_body[i],
            f[i]
        );
    }
    assert!(
        loads.env_torque_body.norm() == 0.0 && d.w.norm() == 0.0,
        "no wind moment about the CG when fully dry: τ = {:?}, ω̇ = {:?}",
        loads.env_torque_body,
        d.w
    );
    // The same force, with the weight, accelerates the vehicle (no added mass in air).
    let m = prm.vehicle.mass;
    let g = prm.env.gravity;
    let want = [f[0] / m, f[1] / m, (f[2] - m * g) / m];
    for i in 0..3 {
        assert!(close(d.v[i], want[i], 1e-12), "v̇[{i}] = {}", d.v[i]);
    }
}

/// Partly in the water the wind pressure acts at the centre of the dry part. Upright at height z
/// the water line is at −z along body z and the hull ends at H/2, so the dry part is centred at
/// (H/2 − z)/2 above the CG, which is λ H/2 with λ the wetted fraction (the linear form is that
/// fraction; the tanh form is checked against λ H/2 with λ from its formula). The moment about the
/// CG is that arm × the force (1 − λ) K ⊙ |v| ⊙ v. A point at the CG gives no moment, one below it
/// the opposite one.
#[test]
fn across_the_surface_the_wind_acts_at_the_centre_of_the_dry_part() {
    for (form, z) in [
        (SwitchingForm::Linear, 0.1),
        (SwitchingForm::Linear, -0.15),
        (SwitchingForm::Tanh, 0.08),
    ] {
        let (prm, s, rel) = wind_case(form, z);
        let v = &prm.vehicle;
        let h = v.height;
        let (lambda, arm) = match form {
            SwitchingForm::Linear => ((0.5 * h - z) / h, 0.5 * (0.5 * h - z)),
            _ => {
                let l = 0.5 * (1.0 - (v.kappa * z / h).tanh());
                (l, 0.5 * l * h)
            }
        };
        assert!(lambda > 0.1 && lambda < 0.9 && arm > 0.0, "{form:?} at {z}");
        let (d, loads) = derivative(&prm, &s, &Input::default(), 0.0);
        assert!(close(loads.lambda, lambda, 1e-14), "{form:?} at {z}");
        let k = prm.env.k_wind;
        let f = [0, 1, 2].map(|i| (1.0 - lambda) * k[i] * rel[i].abs() * rel[i]);
        let m = cross([0.0, 0.0, arm], f);
        assert!(
            m[0].abs() > 1e-3 && m[1].abs() > 1e-3,
            "a real moment: {m:?}"
        );
        for i in 0..3 {
            assert!(
                close(loads.env_force_body[i], f[i], 1e-12),
                "{form:?} at {z}: wind force [{i}] = {} against {}",
                loads.env_force_body[i],
                f[i]
            );
            assert!(
                close(loads.env_torque_body[i], m[i], 1e-12),
                "{form:?} at {z}: wind moment [{i}] = {} against arm × F = {}",
                loads.env_torque_body[i],
                m[i]
            );
        }
        // Upright, the buoyancy adds no moment: the wind's turns the vehicle.
        let a = v.added_mass;
        for i in 0..3 {
            let want = m[i] / (v.inertia[i] + lambda * a[3 + i]);
            assert!(
                close(d.w[i], want, 1e-12),
                "{form:?} at {z}: ω̇[{i}] = {} against {want}",
                d.w[i]
            );
        }
    }
}
