//! Mass, Coriolis, damping and restoring terms of the cross-medium rigid body (model §4 and §5),
//! in Fossen's notation: M ν̇ + C(ν) ν + D(ν) ν + g(η) = τ.
//!
//! Generic over the scalar ([`Real`]) of the state-dependent quantities (λ, ν, R), so that the
//! same code gives exact derivatives (model §13.1); the parameters stay `f64`.

use crate::dual::Real;
use crate::kinematics::skew;
use crate::params::{SwitchingForm, Vehicle};
use nalgebra::{Matrix3, Vector3, Vector6};

/// Cross-medium switching coefficient λ(z): 1 fully underwater, 0 in air (model §4).
pub fn switching<T: Real>(veh: &Vehicle, z: T) -> T {
    let h = veh.height;
    match veh.switching {
        SwitchingForm::Tanh => (T::one() - (z * veh.kappa / h).tanh()) * 0.5,
        SwitchingForm::Step => T::cst(if z.re() < 0.0 { 1.0 } else { 0.0 }),
        SwitchingForm::Linear => ((T::cst(0.5 * h) - z) / h).clamp(0.0, 1.0),
    }
}

/// Diagonal of M(z) = M_RB + λ M_A (model §5.1).
pub fn mass_diagonal<T: Real>(veh: &Vehicle, lambda: T) -> Vector6<T> {
    let m = veh.mass;
    let i = veh.inertia;
    let a = veh.added_mass;
    Vector6::new(
        lambda * a[0] + m,
        lambda * a[1] + m,
        lambda * a[2] + m,
        lambda * a[3] + i[0],
        lambda * a[4] + i[1],
        lambda * a[5] + i[2],
    )
}

/// C(ν)ν for a diagonal mass matrix diag(a, b) (MSS `m2c`):
/// m2c = [[0, −S(a⊙v)], [−S(a⊙v), −S(b⊙ω)]], so C ν = [ω × (a⊙v); v × (a⊙v) + ω × (b⊙ω)].
#[inline]
pub fn coriolis_times_nu<T: Real>(
    diag: &Vector6<f64>,
    v: &Vector3<T>,
    w: &Vector3<T>,
) -> Vector6<T> {
    let av = Vector3::new(v.x * diag[0], v.y * diag[1], v.z * diag[2]);
    let bw = Vector3::new(w.x * diag[3], w.y * diag[4], w.z * diag[5]);
    let s_av = skew(&av);
    let f = T::neg_mat_vec(&s_av, w);
    let t = T::neg_mat_vec(&s_av, v) - T::mat_vec(&skew(&bw), w);
    Vector6::new(f.x, f.y, f.z, t.x, t.y, t.z)
}

/// C(ν)ν = m2c(M_RB, ν)ν + λ m2c(M_A, ν)ν (model §5.2).
pub fn coriolis<T: Real>(veh: &Vehicle, lambda: T, v: &Vector3<T>, w: &Vector3<T>) -> Vector6<T> {
    let i = veh.inertia;
    let a = veh.added_mass;
    let rb = Vector6::new(veh.mass, veh.mass, veh.mass, i[0], i[1], i[2]);
    let am = Vector6::from_column_slice(&a);
    coriolis_times_nu(&rb, v, w) + coriolis_times_nu(&am, v, w) * lambda
}

/// D(ν)ν = (λ d_w + (1 − λ) d_a) ⊙ |ν| ⊙ ν (model §5.3).
pub fn damping<T: Real>(veh: &Vehicle, lambda: T, nu: &Vector6<T>) -> Vector6<T> {
    Vector6::from_fn(|k, _| {
        let d = lambda * veh.damping_water[k] + (T::one() - lambda) * veh.damping_air[k];
        d * nu[k].abs() * nu[k]
    })
}

/// Buoyancy-centre height above the CG, z_B(λ) = z_B0 − (1 − λ) L_c/2 [RECON, model §5.4].
#[inline]
pub fn buoyancy_centre<T: Real>(veh: &Vehicle, lambda: T) -> T {
    T::cst(veh.z_b0) - (T::one() - lambda) * 0.5 * veh.chamber_length()
}

/// Wind-pressure-centre height above the CG, z_W(λ) = λ H/2 [RECON, model §5.4].
#[inline]
pub fn wind_centre<T: Real>(veh: &Vehicle, lambda: T) -> T {
    lambda * 0.5 * veh.height
}

/// Restoring vector g(η) = −[f_W + f_B; r_B × f_B] with f_W = Rᵀ[0, 0, −W], f_B = Rᵀ[0, 0, B],
/// B = λ ρ_w V g (model §5.4, Fossen's sign: g appears on the left-hand side).
pub fn restoring<T: Real>(
    veh: &Vehicle,
    rho_water: f64,
    gravity: f64,
    lambda: T,
    r: &Matrix3<T>,
) -> Vector6<T> {
    let weight = veh.mass * gravity;
    let buoyancy = lambda * rho_water * veh.volume * gravity;
    let ez_body = r.row(2).transpose(); // Rᵀ e_z
    let f_w = ez_body.map(|e| e * -weight);
    let f_b = ez_body * buoyancy;
    let r_b = Vector3::new(T::zero(), T::zero(), buoyancy_centre(veh, lambda));
    let m = r_b.cross(&f_b);
    let f = f_w + f_b;
    -Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn switching_is_one_deep_zero_high_half_at_the_surface_monotone_and_smooth() {
        let veh = Vehicle::default();
        assert_eq!(switching(&veh, -50.0), 1.0);
        assert_eq!(switching(&veh, 50.0), 0.0);
        assert!((switching(&veh, 0.0) - 0.5).abs() < 1e-15);
        // Matches the linear ramp's end points to within 2 % (κ = 4).
        assert!((switching(&veh, -0.3) - 0.982).abs() < 1e-3);
        assert!((switching(&veh, 0.3) - 0.018).abs() < 1e-3);
        let mut prev = switching(&veh, -3.0);
        let mut prev_slope = None::<f64>;
        for k in 1..=6000 {
            let z = -3.0 + k as f64 * 1e-3;
            let l = switching(&veh, z);
            assert!(l <= prev, "monotone at z = {z}");
            let slope = (l - prev) / 1e-3;
            if let Some(s) = prev_slope {
                assert!((slope - s).abs() < 0.05, "smooth at z = {z}"); // no kinks
            }
            prev_slope = Some(slope);
            prev = l;
        }
        let step = Vehicle {
            switching: SwitchingForm::Step,
            ..Vehicle::default()
        };
        assert_eq!((switching(&step, -1e-9), switching(&step, 0.0)), (1.0, 0.0));
        let lin = Vehicle {
            switching: SwitchingForm::Linear,
            ..Vehicle::default()
        };
        assert_eq!(
            (
                switching(&lin, -0.3),
                switching(&lin, 0.0),
                switching(&lin, 0.3)
            ),
            (1.0, 0.5, 0.0)
        );
    }

    proptest! {
        #[test]
        fn coriolis_does_no_work(v in proptest::array::uniform3(-5.0..5.0f64), w in proptest::array::uniform3(-5.0..5.0f64), lambda in 0.0..1.0f64) {
            let veh = Vehicle::default();
            let (v, w) = (Vector3::from(v), Vector3::from(w));
            let c = coriolis(&veh, lambda, &v, &w);
            let nu = Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);
            prop_assert!(nu.dot(&c).abs() < 1e-10 * (1.0 + nu.norm_squared()));
        }

        #[test]
        fn damping_dissipates(nu in proptest::array::uniform6(-5.0..5.0f64), lambda in 0.0..1.0f64) {
            let veh = Vehicle::default();
            let nu = Vector6::from_column_slice(&nu);
            prop_assert!(nu.dot(&damping(&veh, lambda, &nu)) >= 0.0);
        }
    }

    #[test]
    fn upright_restoring_is_weight_minus_buoyancy() {
        let veh = Vehicle::default();
        let g = restoring(&veh, 1025.0, 9.81, 1.0, &Matrix3::identity());
        let w = veh.mass * 9.81;
        let b = 1025.0 * veh.volume * 9.81;
        assert!((g[2] - (w - b)).abs() < 1e-12);
        assert_eq!((g[0], g[1], g[3], g[4], g[5]), (0.0, 0.0, 0.0, 0.0, 0.0));
    }
}
