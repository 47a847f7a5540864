//! The scalar laws of the cascade and the decomposition of the virtual force: the quaternion
//! product and conjugate, the terminal sliding-mode function sig^γ (§9), the learning rate η (§9,
//! §11) and the revised §10 decomposition into thrust, desired roll and pitch.

use nalgebra::{Vector3, Vector4};

/// Hamilton product of scalar-first quaternions.
#[inline]
pub fn quat_mul(a: &Vector4<f64>, b: &Vector4<f64>) -> Vector4<f64> {
    let (a0, av) = (a[0], Vector3::new(a[1], a[2], a[3]));
    let (b0, bv) = (b[0], Vector3::new(b[1], b[2], b[3]));
    let v = a0 * bv + b0 * av + av.cross(&bv);
    Vector4::new(a0 * b0 - av.dot(&bv), v.x, v.y, v.z)
}

/// Conjugate of a scalar-first quaternion.
#[inline]
pub fn quat_conj(q: &Vector4<f64>) -> Vector4<f64> {
    Vector4::new(q[0], -q[1], -q[2], -q[3])
}

/// Guarded sig^γ(e) = |e|^γ sign(e) and its derivative factor g′(e) (model §9).
///
/// **Deviation from the spec, on purpose.** The spec's guard replaces sig^γ by the line e0^{γ−1} e
/// for |e| < e0. That is continuous, but its slope e0^{γ−1} differs from the outer slope γ e0^{γ−1}
/// by the factor 1/γ, so the term β g′(e) ė of the control law jumps whenever an error crosses e0
/// (every few seconds at the errors of the proposed controller). Underwater, where the vertical
/// thrust is small, such a jump tilts the desired attitude by about 0.13 rad in one sample, and the
/// desired-rate estimate turns that into a torque spike at the ±3 N·m limit. Here the inner part is
/// the cubic a e + b e³ that matches value *and* slope at e0 (a = e0^{γ−1}(3 − γ)/2,
/// b = (γ − 1) e0^{γ−3}/2): same guard, no singularity, g′ continuous.
#[inline]
pub fn sig_gamma(e: f64, gamma: f64, e0: f64) -> (f64, f64) {
    let x = e.abs();
    if x >= e0 {
        (x.powf(gamma) * e.signum(), gamma * x.powf(gamma - 1.0))
    } else {
        let k = e0.powf(gamma - 1.0);
        let a = 0.5 * k * (3.0 - gamma);
        let b = 0.5 * (gamma - 1.0) * k / (e0 * e0);
        (a * e + b * e * e * e, a + 3.0 * b * e * e)
    }
}

/// Learning rate η = η_max (1 − exp(−(a|x| + b|y|))) (model §9, §11).
#[inline]
pub fn learning_rate(eta_max: f64, a: f64, x: f64, b: f64, y: f64) -> f64 {
    eta_max * (1.0 - (-(a * x.abs() + b * y.abs())).exp())
}

/// What the decomposition of §10 makes of the virtual control U.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decomposition {
    /// Thrust T = U′ · R(q)e₃, clamped to [0, T_max], N.
    pub thrust: f64,
    /// Desired roll φ_d, rad.
    pub roll: f64,
    /// Desired pitch θ_d, rad.
    pub pitch: f64,
    /// The limited force U′ (vertical floor, total-tilt limit), inertial, N.
    pub force: Vector3<f64>,
    /// Whether U′ ≠ U or T was clamped (the adaptive gains do not integrate then).
    pub limited: bool,
}

/// Virtual control U → (T, φ_d, θ_d) for the desired yaw ψ_d (model §10).
///
/// The vertical component is floored at `uz_min` > 0 (never ask for a downward push: the rotors
/// cannot give one, and a pitch beyond 90° would follow); the horizontal part is scaled down, keeping
/// its direction, so that the total tilt stays within `tilt_max`; the thrust is the limited force
/// projected on the current body axis `body_z` = R(q)e₃, so that while the attitude lags the
/// desired one the rotors withhold thrust instead of pushing the wrong way.
pub fn decompose(
    u: &Vector3<f64>,
    yaw: f64,
    body_z: &Vector3<f64>,
    thrust_max: f64,
    tilt_max: f64,
    uz_min: f64,
) -> Decomposition {
    let uz = u.z.max(uz_min);
    let uh = (u.x * u.x + u.y * u.y).sqrt();
    let uh_max = uz * tilt_max.tan();
    let scale = if uh > uh_max { uh_max / uh } else { 1.0 };
    let f = Vector3::new(u.x * scale, u.y * scale, uz);
    let norm = f.norm();
    let (sy, cy) = yaw.sin_cos();
    let roll = ((f.x * sy - f.y * cy) / norm).clamp(-1.0, 1.0).asin();
    let pitch = (f.x * cy + f.y * sy).atan2(f.z);
    let projected = f.dot(body_z);
    let thrust = projected.clamp(0.0, thrust_max);
    Decomposition {
        thrust,
        roll,
        pitch,
        force: f,
        limited: f != *u || thrust != projected,
    }
}
