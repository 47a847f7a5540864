//! Model Exchange: the plant as a right-hand side f(t, x, u) for a foreign integrator, its outputs
//! y(t, x, u), their exact derivatives, their dependency pattern and the time events (model §13.1).
//!
//! The vectors, in the plant FMU's names:
//! - the state x ([`STATES`] = 13, [`STATE_NAMES`]): position p (3), quaternion q (4, scalar
//!   first, body → inertial), body velocity v (3), body rate ω (3);
//! - the input u ([`INPUTS`] = 16, [`INPUT_NAMES`]): thrust, torque x/y/z (saturated inside, as
//!   [`Input::saturated`] does), then the twelve [`EXTERNAL_INPUTS`];
//! - the outputs y ([`OUTPUTS`] = 20, [`OUTPUT_NAMES`]): the plant FMU's outputs that are not
//!   states, defined as its `publish_derived` defines them.
//!
//! **The quaternion.** A variable-step integrator lets |q| drift, so f is defined for any non-zero
//! q: all the physics (rotation, loads, Euler angles) is evaluated at q̂ = q/|q|, and
//! q̇ = T(q) ω − γ (|q|² − 1) q with γ = [`GAMMA`] = 1 s⁻¹. For a unit q this is exactly the
//! Co-Simulation physics' rate; since q·T(q)ω = 0, d|q|²/dt = −2γ (|q|² − 1)|q|², so |q| = 1 is
//! attractive with a time constant of about 1/(2γ) = 0.5 s, far slower than the dynamics, and adds
//! no stiffness. q = 0 (or a non-finite |q|²) has no attitude: every function refuses it with
//! [`MeError::DegenerateQuaternion`] rather than returning NaN.
//!
//! **Derivatives.** Forward-mode automatic differentiation through the very code that simulates
//! the plant ([`crate::plant`]'s dynamics, generic over [`Real`]): [`directional`] is one pass
//! with a one-direction [`Dual`], [`jacobian`] one pass with 29 directions (13 states and 16
//! inputs). Branches follow the value (`lambda < 1`, a zero external input, the clamps of the
//! saturation and of the pitch, |·|, the end of the wetted span), so a saturated input has
//! derivative 0 beyond its limit, and at a point where f itself has a kink (a saturation limit,
//! the end of the wetted span) the derivative of the branch taken is returned. The |x|·x loads
//! are differentiable everywhere, zero included, and come out exact.
//!
//! **Time events.** The loads that depend on time alone are smooth (sines) except the uncertainty
//! noise, which is linear between knots at k / noise_rate: [`next_time_event`] gives the next knot,
//! so that a solver never steps across a kink.

use crate::dual::{Dual, Real};
use crate::environment::{elevation, uniform};
use crate::kinematics::{q2euler, quat_rate};
use crate::params::Params;
use crate::plant::{
    Dynamics, EXTERNAL_INPUTS, External, Input, Point, State, TimeLoads, dynamics, saturate,
    time_loads,
};
use nalgebra::{Vector3, Vector4};

/// Number of continuous states.
pub const STATES: usize = 13;
/// Number of inputs.
pub const INPUTS: usize = 16;
/// Number of outputs ([`OUTPUT_NAMES`]).
pub const OUTPUTS: usize = 20;
/// Number of directions of [`jacobian`]'s dual number: every state, then every input.
const KNOWNS: usize = STATES + INPUTS;

/// The gain γ of the norm-restoring term of q̇, 1/s.
pub const GAMMA: f64 = 1.0;

/// The state vector's names, in order (the plant FMU's variables).
pub const STATE_NAMES: [&str; STATES] = [
    "x", "y", "z", "q0", "q1", "q2", "q3", "u", "v", "w", "wx", "wy", "wz",
];

/// The input vector's names, in order: the controls, then [`EXTERNAL_INPUTS`].
pub const INPUT_NAMES: [&str; INPUTS] = {
    let mut n = [
        "thrust", "torque_x", "torque_y", "torque_z", "", "", "", "", "", "", "", "", "", "", "",
        "",
    ];
    let mut k = 0;
    while k < EXTERNAL_INPUTS.len() {
        n[4 + k] = EXTERNAL_INPUTS[k];
        k += 1;
    }
    n
};

/// The outputs' names, in order: inertial velocity R(q̂)v; ZYX Euler angles of q̂; submersion λ;
/// the wave elevation at (x, y); the environmental force in the inertial frame, R(q̂) f_env; the
/// environmental torque in the body frame; the inertial acceleration R(q̂)(v̇ + ω × v); ω̇.
pub const OUTPUT_NAMES: [&str; OUTPUTS] = [
    "vx",
    "vy",
    "vz",
    "roll",
    "pitch",
    "yaw",
    "submersion",
    "wave_elevation",
    "f_env_x",
    "f_env_y",
    "f_env_z",
    "tau_env_x",
    "tau_env_y",
    "tau_env_z",
    "ax",
    "ay",
    "az",
    "dwx",
    "dwy",
    "dwz",
];

/// Why the right-hand side cannot be evaluated.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum MeError {
    /// The quaternion has no direction: |q|² is zero (or underflows to zero) or not finite.
    #[error("the attitude quaternion (q0..q3) has no direction: |q|^2 = {norm_squared}")]
    DegenerateQuaternion {
        /// |q|² as computed.
        norm_squared: f64,
    },
}

/// The state vector of a [`State`], in the order of [`STATE_NAMES`].
pub fn state_vector(s: &State) -> [f64; STATES] {
    let mut x = [0.0; STATES];
    x[0..3].copy_from_slice(s.p.as_slice());
    x[3..7].copy_from_slice(s.q.as_slice());
    x[7..10].copy_from_slice(s.v.as_slice());
    x[10..13].copy_from_slice(s.w.as_slice());
    x
}

/// The [`State`] of a state vector (the quaternion as it is, not normalised).
pub fn state_of(x: &[f64; STATES]) -> State {
    State {
        p: Vector3::from_column_slice(&x[0..3]),
        q: Vector4::from_column_slice(&x[3..7]),
        v: Vector3::from_column_slice(&x[7..10]),
        w: Vector3::from_column_slice(&x[10..13]),
    }
}

/// The input vector of an [`Input`], in the order of [`INPUT_NAMES`].
pub fn input_vector(u: &Input) -> [f64; INPUTS] {
    let e = &u.external;
    let mut v = [0.0; INPUTS];
    v[0] = u.thrust;
    v[1..4].copy_from_slice(u.torque.as_slice());
    for (k, part) in [e.wind, e.current, e.force, e.torque].iter().enumerate() {
        v[4 + 3 * k..7 + 3 * k].copy_from_slice(part.as_slice());
    }
    v
}

/// The [`Input`] of an input vector (not saturated).
pub fn input_of(u: &[f64; INPUTS]) -> Input {
    let v3 = |k: usize| Vector3::from_column_slice(&u[k..k + 3]);
    Input {
        thrust: u[0],
        torque: v3(1),
        external: External {
            wind: v3(4),
            current: v3(7),
            force: v3(10),
            torque: v3(13),
        },
    }
}

/// One evaluation at (t, x, u) in the scalar `T`: the raw quaternion and its |q|², the point the
/// physics sees (position, q̂, velocities, saturated controls, external inputs) and what the
/// dynamics gave.
struct Evaluation<T: Real> {
    q: Vector4<T>,
    norm_squared: T,
    p: Vector3<T>,
    q_hat: Vector4<T>,
    v: Vector3<T>,
    w: Vector3<T>,
    dynamics: Dynamics<T>,
}

fn v3<T: Real>(x: &[T], k: usize) -> Vector3<T> {
    Vector3::new(x[k], x[k + 1], x[k + 2])
}

/// The plant's dynamics, kept out of line: inlined into [`evaluate`], the dual numbers' moves make
/// a full Jacobian slower (the copies of the large values are no longer elided).
#[inline(never)]
fn physics<T: Real>(prm: &Params, s: &Point<T>, t: f64, tl: &TimeLoads) -> Dynamics<T> {
    dynamics(prm, s, t, tl)
}

fn evaluate<T: Real>(
    prm: &Params,
    t: f64,
    x: &[T; STATES],
    u: &[T; INPUTS],
    tl: &TimeLoads,
) -> Result<Evaluation<T>, MeError> {
    let q = Vector4::new(x[3], x[4], x[5], x[6]);
    let norm_squared = q.dot(&q);
    let n2 = norm_squared.re();
    if !(n2 > 0.0 && n2.is_finite()) {
        return Err(MeError::DegenerateQuaternion { norm_squared: n2 });
    }
    let norm = norm_squared.sqrt();
    let q_hat = q.map(|c| c / norm);
    let (p, v, w) = (v3(x, 0), v3(x, 7), v3(x, 10));
    let (thrust, torque) = saturate(prm, u[0], &v3(u, 1));
    let ext = [v3(u, 4), v3(u, 7), v3(u, 10), v3(u, 13)];
    let point = Point {
        p: &p,
        q: &q_hat,
        v: &v,
        w: &w,
        thrust,
        torque: &torque,
        ext: [&ext[0], &ext[1], &ext[2], &ext[3]],
    };
    let dynamics = physics(prm, &point, t, tl);
    Ok(Evaluation {
        q,
        norm_squared,
        p,
        q_hat,
        v,
        w,
        dynamics,
    })
}

/// f of an evaluation: ṗ = R(q̂)v, q̇ = T(q)ω − γ(|q|² − 1)q, v̇, ω̇.
fn derivatives_of<T: Real>(e: &Evaluation<T>) -> [T; STATES] {
    let d = &e.dynamics;
    let p_dot = T::mat_vec(&d.r, &e.v);
    let q_dot = quat_rate(&e.q, &e.w) - e.q * ((e.norm_squared - 1.0) * GAMMA);
    let mut f = [T::zero(); STATES];
    f[0..3].copy_from_slice(p_dot.as_slice());
    f[3..7].copy_from_slice(q_dot.as_slice());
    f[7..10].copy_from_slice(d.v_dot.as_slice());
    f[10..13].copy_from_slice(d.w_dot.as_slice());
    f
}

/// y of an evaluation, in the order of [`OUTPUT_NAMES`].
fn outputs_of<T: Real>(prm: &Params, t: f64, e: &Evaluation<T>) -> [T; OUTPUTS] {
    let d = &e.dynamics;
    let parts = [
        T::mat_vec(&d.r, &e.v),
        q2euler(&e.q_hat),
        Vector3::new(d.lambda, elevation(&prm.env, e.p.x, e.p.y, t), T::zero()),
        T::mat_vec(&d.r, &d.env_force_body),
        d.env_torque_body,
        T::mat_vec(&d.r, &(d.v_dot + e.w.cross(&e.v))),
        d.w_dot,
    ];
    let mut y = [T::zero(); OUTPUTS];
    let mut k = 0;
    for (i, part) in parts.iter().enumerate() {
        // The third part holds two outputs (λ and the elevation), the others three.
        let n = if i == 2 { 2 } else { 3 };
        y[k..k + n].copy_from_slice(&part.as_slice()[..n]);
        k += n;
    }
    y
}

/// The right-hand side ẋ = f(t, x, u) (inputs saturated inside). At a unit q it is the
/// Co-Simulation's [`crate::derivative`] of the saturated input, to round-off.
pub fn rhs(
    prm: &Params,
    t: f64,
    x: &[f64; STATES],
    u: &[f64; INPUTS],
) -> Result<[f64; STATES], MeError> {
    let e = evaluate(prm, t, x, u, &time_loads(prm, t))?;
    Ok(derivatives_of(&e))
}

/// The outputs y(t, x, u), in the order of [`OUTPUT_NAMES`].
pub fn outputs(
    prm: &Params,
    t: f64,
    x: &[f64; STATES],
    u: &[f64; INPUTS],
) -> Result<[f64; OUTPUTS], MeError> {
    let e = evaluate(prm, t, x, u, &time_loads(prm, t))?;
    Ok(outputs_of(prm, t, &e))
}

/// f and y of one evaluation (cheaper than [`rhs`] and [`outputs`] apart).
pub fn rhs_and_outputs(
    prm: &Params,
    t: f64,
    x: &[f64; STATES],
    u: &[f64; INPUTS],
) -> Result<([f64; STATES], [f64; OUTPUTS]), MeError> {
    let e = evaluate(prm, t, x, u, &time_loads(prm, t))?;
    Ok((derivatives_of(&e), outputs_of(prm, t, &e)))
}

/// The values and derivatives of f and y in a dual number of `N` directions, the knowns seeded
/// by `seed(k)` (k over the states, then the inputs).
fn dual_pass<const N: usize>(
    prm: &Params,
    t: f64,
    x: &[f64; STATES],
    u: &[f64; INPUTS],
    seed: impl Fn(usize) -> [f64; N],
) -> Result<([Dual<N>; STATES], [Dual<N>; OUTPUTS]), MeError> {
    let xd: [Dual<N>; STATES] = std::array::from_fn(|i| Dual {
        re: x[i],
        eps: seed(i),
    });
    let ud: [Dual<N>; INPUTS] = std::array::from_fn(|j| Dual {
        re: u[j],
        eps: seed(STATES + j),
    });
    let e = evaluate(prm, t, &xd, &ud, &time_loads(prm, t))?;
    Ok((derivatives_of(&e), outputs_of(prm, t, &e)))
}

/// The directional derivatives (∂f/∂x·dx + ∂f/∂u·du, ∂y/∂x·dx + ∂y/∂u·du) at (t, x, u): one
/// forward pass with a one-direction dual number, for any subset of unknowns and knowns at once
/// (a known left out has seed 0).
pub fn directional(
    prm: &Params,
    t: f64,
    x: &[f64; STATES],
    u: &[f64; INPUTS],
    dx: &[f64; STATES],
    du: &[f64; INPUTS],
) -> Result<([f64; STATES], [f64; OUTPUTS]), MeError> {
    let (f, y) = dual_pass::<1>(prm, t, x, u, |k| {
        [if k < STATES { dx[k] } else { du[k - STATES] }]
    })?;
    Ok((f.map(|d| d.eps[0]), y.map(|d| d.eps[0])))
}

/// The four dense blocks of the Jacobian at one point, row-major: `dfdx[i][j]` = ∂fᵢ/∂xⱼ,
/// `dfdu[i][j]` = ∂fᵢ/∂uⱼ, `dydx[i][j]` = ∂yᵢ/∂xⱼ, `dydu[i][j]` = ∂yᵢ/∂uⱼ; with f and y.
#[derive(Debug, Clone, PartialEq)]
pub struct Jacobian {
    /// f(t, x, u).
    pub f: [f64; STATES],
    /// y(t, x, u).
    pub y: [f64; OUTPUTS],
    /// ∂f/∂x, 13 × 13.
    pub dfdx: [[f64; STATES]; STATES],
    /// ∂f/∂u, 13 × 16.
    pub dfdu: [[f64; INPUTS]; STATES],
    /// ∂y/∂x, 20 × 13.
    pub dydx: [[f64; STATES]; OUTPUTS],
    /// ∂y/∂u, 20 × 16.
    pub dydu: [[f64; INPUTS]; OUTPUTS],
}

/// The full Jacobian at (t, x, u): one forward pass with a 29-direction dual number.
pub fn jacobian(
    prm: &Params,
    t: f64,
    x: &[f64; STATES],
    u: &[f64; INPUTS],
) -> Result<Jacobian, MeError> {
    let (f, y) = dual_pass::<KNOWNS>(prm, t, x, u, |k| {
        let mut e = [0.0; KNOWNS];
        e[k] = 1.0;
        e
    })?;
    let mut j = Jacobian {
        f: [0.0; STATES],
        y: [0.0; OUTPUTS],
        dfdx: [[0.0; STATES]; STATES],
        dfdu: [[0.0; INPUTS]; STATES],
        dydx: [[0.0; STATES]; OUTPUTS],
        dydu: [[0.0; INPUTS]; OUTPUTS],
    };
    // Each dual's derivatives are a row: the state columns, then the input columns.
    for (i, d) in f.iter().enumerate() {
        j.f[i] = d.re;
        j.dfdx[i].copy_from_slice(&d.eps[..STATES]);
        j.dfdu[i].copy_from_slice(&d.eps[STATES..]);
    }
    for (i, d) in y.iter().enumerate() {
        j.y[i] = d.re;
        j.dydx[i].copy_from_slice(&d.eps[..STATES]);
        j.dydu[i].copy_from_slice(&d.eps[STATES..]);
    }
    Ok(j)
}

/// The structural non-zeros of the four Jacobian blocks (`true` where the entry can be non-zero),
/// laid out as in [`Jacobian`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Pattern {
    /// ∂f/∂x.
    pub dfdx: [[bool; STATES]; STATES],
    /// ∂f/∂u.
    pub dfdu: [[bool; INPUTS]; STATES],
    /// ∂y/∂x.
    pub dydx: [[bool; STATES]; OUTPUTS],
    /// ∂y/∂u.
    pub dydu: [[bool; INPUTS]; OUTPUTS],
}

impl Pattern {
    /// No dependency at all.
    pub fn empty() -> Self {
        Pattern {
            dfdx: [[false; STATES]; STATES],
            dfdu: [[false; INPUTS]; STATES],
            dydx: [[false; STATES]; OUTPUTS],
            dydu: [[false; INPUTS]; OUTPUTS],
        }
    }

    /// Add the non-zeros of a Jacobian: the entries above [`PATTERN_THRESHOLD`] times the largest
    /// magnitude of their row (over x and u together).
    pub fn add(&mut self, j: &Jacobian) {
        fn or<const C: usize>(p: &mut [bool; C], m: &[f64; C], floor: f64) {
            for (b, x) in p.iter_mut().zip(m) {
                *b |= x.abs() > floor;
            }
        }
        let row_max = |a: &[f64], b: &[f64]| a.iter().chain(b).fold(0.0f64, |m, x| m.max(x.abs()));
        for i in 0..STATES {
            let floor = PATTERN_THRESHOLD * row_max(&j.dfdx[i], &j.dfdu[i]);
            or(&mut self.dfdx[i], &j.dfdx[i], floor);
            or(&mut self.dfdu[i], &j.dfdu[i], floor);
        }
        for i in 0..OUTPUTS {
            let floor = PATTERN_THRESHOLD * row_max(&j.dydx[i], &j.dydu[i]);
            or(&mut self.dydx[i], &j.dydx[i], floor);
            or(&mut self.dydu[i], &j.dydu[i], floor);
        }
    }

    /// The number of non-zeros of each block: ∂f/∂x, ∂f/∂u, ∂y/∂x, ∂y/∂u.
    pub fn counts(&self) -> [usize; 4] {
        fn n<const C: usize>(p: &[[bool; C]]) -> usize {
            p.iter().flatten().filter(|b| **b).count()
        }
        [n(&self.dfdx), n(&self.dfdu), n(&self.dydx), n(&self.dydu)]
    }

    /// The states and the inputs (indices into [`STATE_NAMES`] and [`INPUT_NAMES`]) that the
    /// derivative of state `i` depends on, ascending: its ModelStructure dependencies.
    pub fn derivative_dependencies(&self, i: usize) -> (Vec<usize>, Vec<usize>) {
        (ones(&self.dfdx[i]), ones(&self.dfdu[i]))
    }

    /// The states and the inputs that output `i` ([`OUTPUT_NAMES`]) depends on, ascending.
    pub fn output_dependencies(&self, i: usize) -> (Vec<usize>, Vec<usize>) {
        (ones(&self.dydx[i]), ones(&self.dydu[i]))
    }
}

fn ones(row: &[bool]) -> Vec<usize> {
    row.iter()
        .enumerate()
        .filter_map(|(k, b)| b.then_some(k))
        .collect()
}

/// An entry of a Jacobian counts as non-zero in a [`Pattern`] where its magnitude exceeds this
/// fraction of its row's largest. Exact zeros can come out of the arithmetic as round-off: the
/// inertial environmental force is R (Rᵀ f_ext + …), and R Rᵀ = I only to 1e-16, so ∂f_env_x/∂f_ext_y
/// is some 1e-17 instead of 0.
pub const PATTERN_THRESHOLD: f64 = 1e-10;

/// The parameters [`dependency_pattern`] samples with: the defaults with every load switched on,
/// every coefficient that could hide a dependency made non-zero (the vertical mean wind and
/// current, the second wave component of each direction), and the vehicle's symmetries broken.
/// The default hull is axisymmetric (equal x and y inertia, added mass, damping and load
/// coefficients), and then the inertial acceleration R(v̇ + ω × v) happens not to depend on ω_z:
/// the Coriolis term cancels ω × v exactly; with tunable parameters that is no structural zero.
pub fn pattern_params() -> Params {
    let mut p = Params::default();
    let v = &mut p.vehicle;
    v.inertia[1] *= 1.1;
    for k in 0..6 {
        let f = 1.0 + 0.05 * k as f64;
        v.added_mass[k] *= f;
        v.damping_water[k] *= f;
        v.damping_air[k] *= 1.0 + 0.07 * k as f64;
    }
    p.env.k_wind[1] *= 1.1;
    p.env.k_current[1] *= 1.1;
    p.switches = crate::Switches {
        wind: true,
        current: true,
        waves: true,
        uncertainty: true,
    };
    p.env.wind_mean[2] = 0.5;
    p.env.current[2] = 0.1;
    for (waves, a) in [(&mut p.env.waves_x, 0.05), (&mut p.env.waves_y, 0.04)] {
        for c in waves.iter_mut().filter(|c| c.amplitude == 0.0) {
            c.amplitude = a;
        }
    }
    p
}

/// The deterministic points (t, x, u) [`dependency_pattern`] is the union over: 16 each under
/// water (z ∈ [−2, −0.35]), across the surface (|z| < 0.28, the hull cut by the water line) and
/// in air (z ∈ [0.35, 2]), at random attitudes, velocities, rates and times, with controls within
/// their limits and every external input non-zero.
pub fn pattern_points() -> Vec<(f64, [f64; STATES], [f64; INPUTS])> {
    let mut k = 0u64;
    let mut r = |a: f64, b: f64| {
        k += 1;
        a + (b - a) * uniform(0x5EED, 17, k)
    };
    let mut points = Vec::new();
    for (z0, z1) in [(-2.0, -0.35), (-0.28, 0.28), (0.35, 2.0)] {
        for _ in 0..16 {
            let mut x = [0.0; STATES];
            let q = Vector4::new(r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0), r(-1.0, 1.0));
            let q = q / q.norm();
            for (i, xi) in x.iter_mut().enumerate() {
                *xi = match i {
                    0 | 1 => r(-5.0, 5.0),
                    2 => r(z0, z1),
                    3..=6 => q[i - 3],
                    7..=9 => r(-2.0, 2.0),
                    _ => r(-1.5, 1.5),
                };
            }
            let mut u = [0.0; INPUTS];
            for (j, uj) in u.iter_mut().enumerate() {
                *uj = match j {
                    0 => r(5.0, 45.0),
                    1 | 2 => r(-2.5, 2.5),
                    3 => r(-0.25, 0.25),
                    _ => r(-1.5, 1.5),
                };
            }
            points.push((r(0.0, 60.0), x, u));
        }
    }
    points
}

/// The dependency pattern of f and y on x and u, for the FMU's ModelStructure: the union of the
/// exact (AD) non-zeros of [`jacobian`] at [`pattern_points`] with [`pattern_params`].
///
/// It does not depend on the parameters the FMU is given (they are tunable before
/// initialisation); an entry zero at every sample point is taken as structurally zero. The
/// pattern is an upper bound for any parameters: a parameter set to zero, a switch off or the
/// step form of λ only removes dependencies. Some entries it lists vanish at special points: an
/// input's derivative beyond its saturation limit, the wind's where λ = 1 exactly (deep water)
/// and the current's where λ = 0 exactly (high in the air), the waves' out of the water, and an
/// external wind or current that is exactly zero with its built-in counterpart off.
pub fn dependency_pattern() -> Pattern {
    let prm = pattern_params();
    let mut p = Pattern::empty();
    for (t, x, u) in pattern_points() {
        // The sample points have unit quaternions, so the evaluation cannot fail.
        if let Ok(j) = jacobian(&prm, t, &x, &u) {
            p.add(&j);
        }
    }
    p
}

/// The next time event strictly after `t`: the next knot of the uncertainty noise, at
/// k / noise_rate, when the uncertainty is switched on with a non-zero noise amplitude; `None`
/// otherwise (nothing else in the time-only loads has a kink: the gusts and the uncertainty's
/// sines are smooth). The time returned is the first `f64` at which the noise uses the next
/// segment, so that a solver stopped there never integrates across the kink. Also `None` past
/// 2⁵³ / noise_rate, where the knots are no longer apart in `f64`.
pub fn next_time_event(prm: &Params, t: f64) -> Option<f64> {
    let env = &prm.env;
    let rate = env.noise_rate;
    let noisy = env.uncertainty_noise.iter().any(|&b| b != 0.0);
    if !(prm.switches.uncertainty && noisy && rate > 0.0 && rate.is_finite() && t.is_finite()) {
        return None;
    }
    // The segment of t, as `uncertainty_noise` finds it.
    let k = (t * rate).floor();
    let knot = k + 1.0;
    if knot == k {
        return None;
    }
    // knot / rate is within an ulp or two of the first f64 c with floor(c·rate) = knot (the noise's
    // own test): move down while the one below still passes, up while c does not.
    let past = |c: f64| c > t && (c * rate).floor() >= knot;
    let mut c = knot / rate;
    for _ in 0..8 {
        let below = step(c, false);
        if !past(below) {
            break;
        }
        c = below;
    }
    for _ in 0..8 {
        if past(c) {
            return Some(c);
        }
        c = step(c, true);
    }
    None
}

/// The neighbouring `f64` of a finite `x`, above (`up`) or below.
fn step(x: f64, up: bool) -> f64 {
    if x == 0.0 {
        let tiny = f64::from_bits(1);
        return if up { tiny } else { -tiny };
    }
    // Away from zero is one more in the bits, for either sign.
    let away = (x > 0.0) == up;
    f64::from_bits(if away {
        x.to_bits() + 1
    } else {
        x.to_bits() - 1
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_names_follow_the_plant_fmu() {
        assert_eq!(INPUT_NAMES[3], "torque_z");
        assert_eq!(INPUT_NAMES[4], "wind_x");
        assert_eq!(INPUT_NAMES[15], "tau_ext_z");
        let s = State::at_rest(Vector3::new(1.0, 2.0, 3.0), Vector3::new(0.1, 0.2, 0.3));
        assert_eq!(state_of(&state_vector(&s)), s);
        let u: [f64; INPUTS] = std::array::from_fn(|j| j as f64);
        assert_eq!(input_vector(&input_of(&u)), u);
        assert_eq!(input_of(&u).external.current, Vector3::new(7.0, 8.0, 9.0));
    }

    #[test]
    fn a_zero_quaternion_is_refused() {
        let prm = Params::default();
        let mut x = [0.0; STATES];
        x[2] = -1.0;
        let err = rhs(&prm, 0.0, &x, &[0.0; INPUTS]).unwrap_err();
        assert_eq!(err, MeError::DegenerateQuaternion { norm_squared: 0.0 });
        x[3] = f64::NAN;
        assert!(jacobian(&prm, 0.0, &x, &[0.0; INPUTS]).is_err());
        x[3] = 1e-200; // |q|² underflows
        assert!(directional(&prm, 0.0, &x, &[0.0; INPUTS], &x, &[0.0; INPUTS]).is_err());
    }

    #[test]
    fn the_time_events_are_the_noise_knots() {
        let mut prm = Params::default();
        assert_eq!(next_time_event(&prm, 0.0), Some(0.1));
        assert_eq!(next_time_event(&prm, 0.1), Some(0.2));
        assert_eq!(next_time_event(&prm, -0.05), Some(0.0));
        // Every knot found is past t, uses the next segment, and the one before it does not.
        let mut t = 0.0;
        for _ in 0..2000 {
            let c = next_time_event(&prm, t).unwrap();
            let (k0, k1) = ((t * 10.0).floor(), (c * 10.0).floor());
            assert!(c > t && k1 == k0 + 1.0, "{t} -> {c}");
            let before = f64::from_bits(c.to_bits() - 1);
            assert!((before * 10.0).floor() == k0, "{c}");
            t = c;
        }
        prm.env.uncertainty_noise = [0.0; 6];
        assert_eq!(next_time_event(&prm, 0.0), None);
        prm = Params::default();
        prm.switches.uncertainty = false;
        assert_eq!(next_time_event(&prm, 0.0), None);
    }
}
