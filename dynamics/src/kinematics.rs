//! Frames, quaternions and rotations (model §1 and §3).
//!
//! Conventions, stated once: the inertial frame {E} has z up with its origin on the calm sea surface;
//! the body frame {B} sits at the centre of gravity with z_b along the hull towards the rotors. A
//! quaternion is stored **scalar first**, `q = [q0, q1, q2, q3] = [η, ε]`, and rotates body to inertial.
//! (nalgebra's own quaternion stores `[i, j, k, w]`; this crate never uses it, so no conversion is
//! hidden anywhere.) Euler angles are ZYX: R = Rz(ψ) Ry(θ) Rx(φ).

use nalgebra::{Matrix3, Vector3, Vector4};

/// Skew-symmetric matrix S(a) with S(a) b = a × b (Fossen's `Smtrx`).
#[inline]
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// Rotation matrix body → inertial of a unit quaternion, R(q) = I + 2η S(ε) + 2 S(ε)² (MSS `Rquat`).
#[inline]
pub fn rquat(q: &Vector4<f64>) -> Matrix3<f64> {
    let eta = q[0];
    let s = skew(&Vector3::new(q[1], q[2], q[3]));
    Matrix3::identity() + 2.0 * eta * s + 2.0 * s * s
}

/// Quaternion rate q̇ = ½ [−εᵀ; η I + S(ε)] ω for a body angular rate ω (MSS `Tquat`).
#[inline]
pub fn quat_rate(q: &Vector4<f64>, w: &Vector3<f64>) -> Vector4<f64> {
    let eta = q[0];
    let e = Vector3::new(q[1], q[2], q[3]);
    let de = 0.5 * (eta * w + e.cross(w));
    Vector4::new(-0.5 * e.dot(w), de.x, de.y, de.z)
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
pub fn q2euler(q: &Vector4<f64>) -> Vector3<f64> {
    let (q0, q1, q2, q3) = (q[0], q[1], q[2], q[3]);
    let phi = (2.0 * (q0 * q1 + q2 * q3)).atan2(1.0 - 2.0 * (q1 * q1 + q2 * q2));
    let theta = (2.0 * (q0 * q2 - q3 * q1)).clamp(-1.0, 1.0).asin();
    let psi = (2.0 * (q0 * q3 + q1 * q2)).atan2(1.0 - 2.0 * (q2 * q2 + q3 * q3));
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
