//! The 6-DOF plant: state, the pure derivative, and the fixed-step RK4 integrator (model §5.5, §13).

use crate::dual::Real;
use crate::environment::{
    Sinusoids, quadratic, uncertainty, wave_exp_kh, wave_force_with, wind_velocity,
};
use crate::kinematics::{quat_rate, rquat};
use crate::params::Params;
use crate::rigid_body::{
    buoyancy_centre, coriolis, damping, mass_diagonal, restoring, switching, wind_centre,
};
use nalgebra::{Matrix3, Vector3, Vector4, Vector6};
use serde::{Deserialize, Serialize};

/// The plant state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// CG position in {E}, m.
    pub p: Vector3<f64>,
    /// Attitude quaternion body → inertial, scalar first.
    pub q: Vector4<f64>,
    /// Linear velocity in {B}, m/s.
    pub v: Vector3<f64>,
    /// Angular velocity in {B}, rad/s.
    pub w: Vector3<f64>,
}

impl State {
    /// At rest at position `p` with Euler angles (φ, θ, ψ).
    pub fn at_rest(p: Vector3<f64>, euler: Vector3<f64>) -> Self {
        State {
            p,
            q: crate::kinematics::euler2q(euler.x, euler.y, euler.z),
            v: Vector3::zeros(),
            w: Vector3::zeros(),
        }
    }

    fn add_scaled(&self, k: f64, d: &Derivative) -> State {
        State {
            p: self.p + k * d.p,
            q: self.q + k * d.q,
            v: self.v + k * d.v,
            w: self.w + k * d.w,
        }
    }

    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        // x·0 is ±0 for a finite x and NaN otherwise, and a NaN survives the sum: no branch per
        // component (the plant FMU asks after every step).
        let zero = |x: f64| x * 0.0;
        self.p.map(zero).sum()
            + self.q.map(zero).sum()
            + self.v.map(zero).sum()
            + self.w.map(zero).sum()
            == 0.0
    }

    /// Inertial velocity ṗ = R(q) v.
    pub fn inertial_velocity(&self) -> Vector3<f64> {
        rquat(&self.q) * self.v
    }
}

/// Time derivative of a [`State`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Derivative {
    /// ṗ, m/s.
    pub p: Vector3<f64>,
    /// q̇, 1/s.
    pub q: Vector4<f64>,
    /// v̇ (body), m/s².
    pub v: Vector3<f64>,
    /// ω̇ (body), rad/s².
    pub w: Vector3<f64>,
}

/// The inputs held over a step: the controls (model §2, §6: total thrust along +z_b and body
/// torques) and the environment given from outside the plant.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Input {
    /// Thrust T, N.
    pub thrust: f64,
    /// Torques τx, τy, τz, N·m.
    pub torque: Vector3<f64>,
    /// The environment from outside (an ocean model, a tether, a contact); zero by default.
    pub external: External,
}

/// Environment inputs from outside the plant (HauvPlant's external inputs, model §2). The
/// medium's motion is added to the built-in wind and current and turned into loads with the plant's
/// own coefficients and submersion λ; the loads are added as they are.
///
/// With every field zero the plant computes exactly what it computes without them, bit for bit:
/// each term is skipped when it is zero. So that holds with the built-in wind (or current) switched
/// off too, the wind load of §7.1 (and the current load of §7.2) is computed when its switch is on
/// **or** the external velocity is not zero; with both off there is no such load, as before. The
/// load therefore jumps at the one point where an external velocity is exactly zero with its
/// built-in counterpart off: to K ⊙ |v| ⊙ v of the vehicle's own velocity, a few mN for the wind
/// (K_wind ≈ 0.03) but about 2.5 N for the current at 0.5 m/s (K_current = 10), for example where
/// an ocean model gives no current (speed 0, or below the sea floor). A model that can give exactly
/// zero should leave the built-in term on with a zero mean instead (`enable_current` true,
/// `current_mean_*` 0), which keeps the relative-velocity drag continuous.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct External {
    /// Wind velocity at the vehicle, inertial, m/s (added to the built-in wind).
    pub wind: Vector3<f64>,
    /// Current velocity at the vehicle, inertial, m/s (added to the built-in current).
    pub current: Vector3<f64>,
    /// Force through the centre of gravity, inertial, N (wave excitation, a tether, a contact).
    pub force: Vector3<f64>,
    /// Torque about the centre of gravity, body frame, N·m.
    pub torque: Vector3<f64>,
}

/// The FMI names of the [`External`] inputs in the plant, and of the outputs of an environment
/// model that feeds them (HauvPlant's external inputs, HauvOcean's outputs).
pub const EXTERNAL_INPUTS: [&str; 12] = [
    "wind_x",
    "wind_y",
    "wind_z",
    "current_x",
    "current_y",
    "current_z",
    "f_ext_x",
    "f_ext_y",
    "f_ext_z",
    "tau_ext_x",
    "tau_ext_y",
    "tau_ext_z",
];

impl External {
    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        [self.wind, self.current, self.force, self.torque]
            .iter()
            .all(|v| v.iter().all(|x| x.is_finite()))
    }
}

impl Input {
    /// The input with the actuator limits of model §6 applied: T ∈ [0, T_max], |τ| within limits.
    pub fn saturated(&self, p: &Params) -> Input {
        let (thrust, torque) = saturate(p, self.thrust, &self.torque);
        Input {
            thrust,
            torque,
            external: self.external,
        }
    }
}

/// The actuator limits of model §6 on thrust and torques, in any scalar (a clamped input's
/// derivative is 0 beyond its limit).
pub(crate) fn saturate<T: Real>(p: &Params, thrust: T, torque: &Vector3<T>) -> (T, Vector3<T>) {
    let v = &p.vehicle;
    (
        thrust.clamp(0.0, v.thrust_max),
        Vector3::new(
            torque.x.clamp(-v.torque_max_xy, v.torque_max_xy),
            torque.y.clamp(-v.torque_max_xy, v.torque_max_xy),
            torque.z.clamp(-v.torque_max_z, v.torque_max_z),
        ),
    )
}

/// What the derivative computes on the way, for outputs and diagnostics.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Loads {
    /// Switching coefficient λ(z).
    pub lambda: f64,
    /// Environmental force (wind + current + waves + uncertainty), body frame, N.
    pub env_force_body: Vector3<f64>,
    /// Environmental torque, body frame, N·m.
    pub env_torque_body: Vector3<f64>,
}

/// The loads that depend on time only (inertial wind velocity, lumped uncertainty), evaluated once
/// per distinct time of an RK4 step instead of once per stage, and constants of the wave components.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeLoads {
    /// Inertial wind velocity V̄_w + V_g(t), m/s (zero when wind is off).
    pub wind: Vector3<f64>,
    /// Lumped uncertainty Δ(t), body frame (zero when off).
    pub delta: Vector6<f64>,
    /// e^{k_i H} of the first [`WAVE_CACHE`] wave components (0 where not computed).
    pub wave_exp_kh: [f64; WAVE_CACHE],
    /// How many entries of `wave_exp_kh` are valid.
    pub wave_cached: usize,
}

/// Number of wave components whose e^{kH} a [`TimeLoads`] carries.
pub const WAVE_CACHE: usize = 8;

fn wave_cache(prm: &Params) -> ([f64; WAVE_CACHE], usize) {
    let mut out = [0.0; WAVE_CACHE];
    let mut n = 0;
    if prm.switches.waves {
        for (slot, e) in out.iter_mut().zip(wave_exp_kh(&prm.env, &prm.vehicle)) {
            *slot = e;
            n += 1;
        }
    }
    (out, n)
}

/// [`TimeLoads`] at time `t`, honouring the switches.
pub fn time_loads(prm: &Params, t: f64) -> TimeLoads {
    let (wave_exp_kh, wave_cached) = wave_cache(prm);
    TimeLoads {
        wind: if prm.switches.wind {
            wind_velocity(&prm.env, t)
        } else {
            Vector3::zeros()
        },
        delta: if prm.switches.uncertainty {
            uncertainty(&prm.env, t)
        } else {
            Vector6::zeros()
        },
        wave_exp_kh,
        wave_cached,
    }
}

/// The state and input of [`dynamics`] in any scalar, by reference (the simulation calls it 200 000
/// times a simulated minute, and a copy of the 29 numbers was 3 % of its time): the [`State`] and
/// [`Input`] of the simulation (`f64`), or seeded dual numbers for exact derivatives (model §13.1).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Point<'a, T: Real> {
    /// CG position in {E}.
    pub p: &'a Vector3<T>,
    /// Attitude quaternion, scalar first; unit (the dynamics do not normalise it).
    pub q: &'a Vector4<T>,
    /// Body linear velocity.
    pub v: &'a Vector3<T>,
    /// Body angular velocity.
    pub w: &'a Vector3<T>,
    /// Thrust, applied as given.
    pub thrust: T,
    /// Control torques, applied as given.
    pub torque: &'a Vector3<T>,
    /// External wind, current, force and torque (as in [`External`]).
    pub ext: [&'a Vector3<T>; 4],
}

impl<'a> Point<'a, f64> {
    fn new(s: &'a State, u: &'a Input) -> Self {
        let e = &u.external;
        Point {
            p: &s.p,
            q: &s.q,
            v: &s.v,
            w: &s.w,
            thrust: u.thrust,
            torque: &u.torque,
            ext: [&e.wind, &e.current, &e.force, &e.torque],
        }
    }
}

/// What [`dynamics`] gives: the accelerations, the rotation and the loads on the way.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Dynamics<T: Real> {
    /// R(q), body → inertial.
    pub r: Matrix3<T>,
    /// v̇ (body).
    pub v_dot: Vector3<T>,
    /// ω̇ (body).
    pub w_dot: Vector3<T>,
    /// λ(z).
    pub lambda: T,
    /// Environmental force, body frame.
    pub env_force_body: Vector3<T>,
    /// Environmental torque, body frame.
    pub env_torque_body: Vector3<T>,
}

/// The 6-DOF dynamics (model §5.5):
/// `M(z) ν̇ = τ_c + τ_env + Δ(t) − C(ν)ν − D(ν)ν − g(η)`, with ṗ = R v and q̇ = T(q) ω.
/// The input is applied as given (saturate it first with [`Input::saturated`]).
pub fn derivative(prm: &Params, s: &State, u: &Input, t: f64) -> (Derivative, Loads) {
    derivative_with(prm, s, u, t, &time_loads(prm, t))
}

/// [`derivative`] with the time-only loads already evaluated at `t`.
pub fn derivative_with(
    prm: &Params,
    s: &State,
    u: &Input,
    t: f64,
    tl: &TimeLoads,
) -> (Derivative, Loads) {
    let d = dynamics(prm, &Point::new(s, u), t, tl);
    (
        Derivative {
            p: d.r * s.v,
            q: quat_rate(&s.q, &s.w),
            v: d.v_dot,
            w: d.w_dot,
        },
        Loads {
            lambda: d.lambda,
            env_force_body: d.env_force_body,
            env_torque_body: d.env_torque_body,
        },
    )
}

/// The dynamics of [`derivative_with`] in any scalar: M(z) ν̇ = τ_c + τ_env + Δ(t) − C(ν)ν − D(ν)ν
/// − g(η) at a point whose quaternion is taken as given (unit). The one implementation of the
/// plant's loads and equation of motion; `f64` for the simulation, dual numbers for the Model
/// Exchange derivatives (`crate::me`, model §13.1). Branches follow the value.
// Inlined into `derivative_with`, so that the simulation builds no `Point` and copies no result
// (the Model Exchange code calls it through a function of its own that is not inlined).
#[inline(always)]
pub(crate) fn dynamics<T: Real>(prm: &Params, s: &Point<T>, t: f64, tl: &TimeLoads) -> Dynamics<T> {
    let veh = &prm.vehicle;
    let env = &prm.env;
    let sw = prm.switches;
    let r = rquat(s.q);
    let rt = r.transpose();
    let lambda = switching(veh, s.p.z);
    let nu = Vector6::new(s.v.x, s.v.y, s.v.z, s.w.x, s.w.y, s.w.z);

    let [ext_wind, ext_current, ext_force, ext_torque] = s.ext;
    let cst3 = |x: f64, y: f64, z: f64| Vector3::new(T::cst(x), T::cst(y), T::cst(z));
    // A zero input: exactly zero, derivatives included (`Real::is_exact_zero`), or zero in value.
    let exact_zero = |x: &Vector3<T>| x.iter().all(|c| c.is_exact_zero());
    let value_zero = |x: &Vector3<T>| x.iter().all(|c| c.re() == 0.0);
    let mut f_env = Vector3::zeros();
    let mut t_env = Vector3::zeros();
    // The medium's velocity: built-in (when switched on) plus external (when not zero), each term
    // left out when it is off or zero so that zero external inputs change nothing (see [`External`]).
    // With the built-in term on, the external one is added unless it is exactly zero, so its
    // derivative is kept at a zero value; with it off, a zero value has no load (the jump that
    // [`External`] describes) and so no derivative.
    let medium = |on: bool, own: Vector3<T>, given: Vector3<T>| match on {
        true if exact_zero(&given) => Some(own),
        true => Some(own + given),
        false if value_zero(&given) => None,
        false => Some(given),
    };
    let wind_own = cst3(tl.wind.x, tl.wind.y, tl.wind.z);
    if lambda.re() < 1.0
        && let Some(wind) = medium(sw.wind, wind_own, *ext_wind)
    {
        let v_rw = T::mat_vec(&rt, &wind) - s.v;
        let f = quadratic(&env.k_wind, &v_rw) * (T::one() - lambda);
        f_env += f;
        t_env += Vector3::new(T::zero(), T::zero(), wind_centre(veh, lambda)).cross(&f);
    }
    let current_own = cst3(env.current[0], env.current[1], env.current[2]);
    if lambda.re() > 0.0
        && let Some(current) = medium(sw.current, current_own, *ext_current)
    {
        let v_rc = T::mat_vec(&rt, &current) - s.v;
        let f = quadratic(&env.k_current, &v_rc) * lambda;
        f_env += f;
        t_env += Vector3::new(T::zero(), T::zero(), buoyancy_centre(veh, lambda)).cross(&f);
    }
    if sw.waves {
        let (f_e, zc) = wave_force_with(env, veh, s.p, t, Some(&tl.wave_exp_kh[..tl.wave_cached]));
        if !exact_zero(&f_e) {
            let f = T::mat_vec(&rt, &f_e);
            f_env += f;
            t_env += Vector3::new(T::zero(), T::zero(), zc).cross(&f);
        }
    }
    if sw.uncertainty {
        let d = &tl.delta;
        f_env += cst3(d[0], d[1], d[2]);
        t_env += cst3(d[3], d[4], d[5]);
    }
    if !exact_zero(ext_force) {
        f_env += T::mat_vec(&rt, ext_force);
    }
    if !exact_zero(ext_torque) {
        t_env += ext_torque;
    }

    let tau = Vector6::new(
        f_env.x,
        f_env.y,
        s.thrust + f_env.z,
        s.torque.x + t_env.x,
        s.torque.y + t_env.y,
        s.torque.z + t_env.z,
    );
    let n = coriolis(veh, lambda, s.v, s.w)
        + damping(veh, lambda, &nu)
        + restoring(veh, env.rho_water, env.gravity, lambda, &r);
    let m = mass_diagonal(veh, lambda);
    let nu_dot = (tau - n).component_div(&m);

    Dynamics {
        r,
        v_dot: Vector3::new(nu_dot[0], nu_dot[1], nu_dot[2]),
        w_dot: Vector3::new(nu_dot[3], nu_dot[4], nu_dot[5]),
        lambda,
        env_force_body: f_env,
        env_torque_body: t_env,
    }
}

/// One classic RK4 step of length `h` with the input held (zero-order hold), then renormalisation
/// of the quaternion (model §3, §13).
pub fn rk4_step(prm: &Params, s: &State, u: &Input, t: f64, h: f64) -> State {
    let t1 = t + h;
    let tm = t + 0.5 * h;
    let tl = [time_loads(prm, t), time_loads(prm, tm), time_loads(prm, t1)];
    rk4_step_with(prm, s, u, [t, tm, t1], h, &tl)
}

/// RK4 over [t\[0\], t\[2\]] (midpoint t\[1\]; passed in so a caller can keep times on its own grid) with
/// the time-only loads at the three times given.
fn rk4_step_with(
    prm: &Params,
    s: &State,
    u: &Input,
    t: [f64; 3],
    h: f64,
    tl: &[TimeLoads; 3],
) -> State {
    let (k1, _) = derivative_with(prm, s, u, t[0], &tl[0]);
    let (k2, _) = derivative_with(prm, &s.add_scaled(0.5 * h, &k1), u, t[1], &tl[1]);
    let (k3, _) = derivative_with(prm, &s.add_scaled(0.5 * h, &k2), u, t[1], &tl[1]);
    let (k4, _) = derivative_with(prm, &s.add_scaled(h, &k3), u, t[2], &tl[2]);
    let mut next = State {
        p: s.p + h / 6.0 * (k1.p + 2.0 * k2.p + 2.0 * k3.p + k4.p),
        q: s.q + h / 6.0 * (k1.q + 2.0 * k2.q + 2.0 * k3.q + k4.q),
        v: s.v + h / 6.0 * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v),
        w: s.w + h / 6.0 * (k1.w + 2.0 * k2.w + 2.0 * k3.w + k4.w),
    };
    let norm = next.q.norm();
    if norm > 0.0 {
        next.q /= norm;
    }
    next
}

/// Number of equal sub-steps no longer than `max_step` that make up a step of length `h`.
pub fn substeps(h: f64, max_step: f64) -> u64 {
    // The small allowance keeps h = n·max_step (up to rounding) at exactly n sub-steps.
    ((h / max_step) * (1.0 - 1e-12)).ceil().max(1.0) as u64
}

/// Advance from `t` by `h` in whole RK4 sub-steps of at most `max_step`, input held. Sub-step k
/// spans [t + k·dt, t + (k+1)·dt]; the time-only loads at each shared end point are evaluated once.
pub fn advance(prm: &Params, s: &State, u: &Input, t: f64, h: f64, max_step: f64) -> State {
    let n = substeps(h, max_step);
    let dt = h / n as f64;
    let sw = prm.switches;
    let env = &prm.env;
    // The time-only loads at the 2n + 1 stage times t + j·dt/2, from rotated sinusoids.
    let mut osc = Sinusoids::new(env, t, 0.5 * dt);
    let (wave_exp_kh, wave_cached) = wave_cache(prm);
    let loads = |osc: &Sinusoids, time: f64| TimeLoads {
        wind: if sw.wind {
            osc.wind(env)
        } else {
            Vector3::zeros()
        },
        delta: if sw.uncertainty {
            osc.uncertainty(env, time)
        } else {
            Vector6::zeros()
        },
        wave_exp_kh,
        wave_cached,
    };
    let mut x = *s;
    let mut t0 = t;
    let mut tl0 = loads(&osc, t0);
    for k in 0..n {
        let t1 = if k + 1 == n {
            t + h
        } else {
            t + (k + 1) as f64 * dt
        };
        let tm = t + (k as f64 + 0.5) * dt;
        osc.rotate();
        let tlm = loads(&osc, tm);
        osc.rotate();
        let tl1 = loads(&osc, t1);
        x = rk4_step_with(prm, &x, u, [t0, tm, t1], t1 - t0, &[tl0, tlm, tl1]);
        t0 = t1;
        tl0 = tl1;
    }
    x
}

/// Mechanical energy with the medium frozen at the current λ: kinetic ½ νᵀ M(λ) ν plus the potential
/// of the weight (at the CG) and of the buoyancy (at the buoyancy centre). Without input and
/// environment it never increases in a fully wet or fully dry run.
pub fn energy(prm: &Params, s: &State) -> f64 {
    let veh = &prm.vehicle;
    let g = prm.env.gravity;
    let lambda = switching(veh, s.p.z);
    let m = mass_diagonal(veh, lambda);
    let nu = Vector6::new(s.v.x, s.v.y, s.v.z, s.w.x, s.w.y, s.w.z);
    let kinetic = 0.5 * nu.component_mul(&nu).dot(&m);
    let r = rquat(&s.q);
    let r_b = r * Vector3::new(0.0, 0.0, buoyancy_centre(veh, lambda));
    let buoyancy = lambda * prm.env.rho_water * veh.volume * g;
    kinetic + veh.mass * g * s.p.z - buoyancy * (s.p.z + r_b.z)
}
