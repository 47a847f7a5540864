//! Frames, quaternions and rotations (model §1 and §3).
//!
//! Conventions, stated once: the inertial frame {E} has z up with its origin on the calm sea surface;
//! the body frame {B} sits at the centre of gravity with z_b along the hull towards the rotors. A
//! quaternion is stored **scalar first**, `q = [q0, q1, q2, q3] = [η, ε]`, and rotates body to inertial.
//! (nalgebra's own quaternion stores `[i, j, k, w]`; this crate never uses it, so no conversion is
//! hidden anywhere.) Euler angles are ZYX: R = Rz(ψ) Ry(θ) Rx(φ).
//!
//! The functions of the dynamics are generic over the scalar ([`Real`]): `f64` for simulation, a
//! dual number for exact derivatives (model §13.1).

use crate::dual::Real;
use nalgebra::{Matrix3, Vector3, Vector4};

/// Skew-symmetric matrix S(a) with S(a) b = a × b (Fossen's `Smtrx`).
#[inline]
pub fn skew<T: Real>(a: &Vector3<T>) -> Matrix3<T> {
    let o = T::zero();
    Matrix3::new(o, -a.z, a.y, a.z, o, -a.x, -a.y, a.x, o)
}

/// Rotation matrix body → inertial of a unit quaternion, R(q) = I + 2η S(ε) + 2 S(ε)² (MSS `Rquat`).
#[inline]
pub fn rquat<T: Real>(q: &Vector4<T>) -> Matrix3<T> {
    let eta = q[0];
    let s = skew(&Vector3::new(q[1], q[2], q[3]));
    // I + (2η) S + (2S) S, each scalar product written with the scalar on the right (see `Real`).
    Matrix3::identity() + s * (eta * 2.0) + T::mat_mat(&s.map(|x| x * 2.0), &s)
}

/// Quaternion rate q̇ = ½ [−εᵀ; η I + S(ε)] ω for a body angular rate ω (MSS `Tquat`).
#[inline]
pub fn quat_rate<T: Real>(q: &Vector4<T>, w: &Vector3<T>) -> Vector4<T> {
    let eta = q[0];
    let e = Vector3::new(q[1], q[2], q[3]);
    let de = (w * eta + e.cross(w)).map(|x| x * 0.5);
    Vector4::new(e.dot(w) * -0.5, de.x, de.y, de.z)
}

/// ZYX Euler angles (roll φ, pitch θ, yaw ψ) → unit quaternion (MSS `euler2q`, half-angle products).
pub fn euler2q(phi: f64, theta: f64, psi: f64) -> Vector4<f64> {
    let (sp, cp) = (0.5 * phi).sin_cos();
    let (st, ct) = (0.5 * theta).sin_cos();
    let (ss, cs) = (0.5 * psi).sin_cos();
    Vector4::new(
        cp * ct * cs + sp * st * ss,
        sp * ct * cs - cp * st * ss,
        cp * st * cs + sp * ct * ss,
        cp * ct * ss - sp * st * cs,
    )
}

/// Unit quaternion → ZYX Euler angles (φ, θ, ψ); θ is clamped at ±90° (MSS `q2euler`).
pub fn q2euler<T: Real>(q: &Vector4<T>) -> Vector3<T> {
    let (q0, q1, q2, q3) = (q[0], q[1], q[2], q[3]);
    let one = T::one();
    let phi = ((q0 * q1 + q2 * q3) * 2.0).atan2(one - (q1 * q1 + q2 * q2) * 2.0);
    let theta = ((q0 * q2 - q3 * q1) * 2.0).clamp(-1.0, 1.0).asin();
    let psi = ((q0 * q3 + q1 * q2) * 2.0).atan2(one - (q2 * q2 + q3 * q3) * 2.0);
    Vector3::new(phi, theta, psi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn v3() -> impl Strategy<Value = Vector3<f64>> {
        (-10.0..10.0f64, -10.0..10.0f64, -10.0..10.0f64).prop_map(|(a, b, c)| Vector3::new(a, b, c))
    }

    fn unit_q() -> impl Strategy<Value = Vector4<f64>> {
        (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)
            .prop_filter("non-zero", |(a, b, c, d)| {
                a * a + b * b + c * c + d * d > 1e-3
            })
            .prop_map(|(a, b, c, d)| Vector4::new(a, b, c, d).normalize())
    }

    proptest! {
        #[test]
        fn skew_is_the_cross_product(a in v3(), b in v3()) {
            prop_assert!((skew(&a) * b - a.cross(&b)).norm() < 1e-12);
        }

        #[test]
        fn rotation_is_orthonormal_with_det_one(q in unit_q()) {
            let r = rquat(&q);
            prop_assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-12);
            prop_assert!((r.determinant() - 1.0).abs() < 1e-12);
        }

        #[test]
        fn euler_round_trip(phi in -3.1..3.1f64, theta in -1.5..1.5f64, psi in -3.1..3.1f64) {
            let q = euler2q(phi, theta, psi);
            prop_assert!((q.norm() - 1.0).abs() < 1e-12);
            let e = q2euler(&q);
            prop_assert!((e - Vector3::new(phi, theta, psi)).norm() < 1e-9, "{:?}", e);
        }

        #[test]
        fn quaternion_rate_keeps_the_norm(q in unit_q(), w in v3()) {
            // d/dt |q|^2 = 2 q . q_dot = 0
            prop_assert!(q.dot(&quat_rate(&q, &w)).abs() < 1e-12);
        }
    }

    #[test]
    fn euler_matches_the_zyx_product() {
        let (phi, theta, psi) = (0.3, -0.2, 1.1);
        let rx = nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), phi);
        let ry = nalgebra::Rotation3::from_axis_angle(&Vector3::y_axis(), theta);
        let rz = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), psi);
        let r = (rz * ry * rx).into_inner();
        assert!((rquat(&euler2q(phi, theta, psi)) - r).norm() < 1e-12);
    }
}
