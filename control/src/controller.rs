//! The cascade: outer position loop (§9 or the baseline PID of §12), the virtual-control
//! decomposition with desired quaternion and rates (§10), the inner attitude loop (§11), the
//! saturations (§6) and the state that integrates (observers, adaptive gains, integral, filters).
//!
//! One call of [`Controller::step`] is one sample: it computes the command from the measurement at
//! `t` and the controller's state, then advances that state by `dt` with explicit Euler using the
//! pre-step values (spec §16, steps 1–8).

use crate::params::{Algorithm, Gains, Nominal};
use crate::trajectory::{Reference, Shaper, Trajectory};
use dynamics::kinematics::{euler2q, q2euler, rquat};
use dynamics::rigid_body::{coriolis, damping, mass_diagonal, restoring, switching};
use nalgebra::{Matrix3, Vector3, Vector4, Vector6};
use serde::{Deserialize, Serialize};

pub use crate::laws::{Decomposition, decompose, learning_rate, quat_conj, quat_mul, sig_gamma};

/// What the controller measures (the plant's outputs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// Position in {E}, m.
    pub p: Vector3<f64>,
    /// Velocity in {E}, m/s.
    pub v: Vector3<f64>,
    /// Attitude quaternion body → inertial, scalar first.
    pub q: Vector4<f64>,
    /// Angular rate in {B}, rad/s.
    pub w: Vector3<f64>,
}

/// The command and every signal the paper plots.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Command {
    /// Saturated thrust, N.
    pub thrust: f64,
    /// Saturated torques, N·m.
    pub torque: Vector3<f64>,
    /// Desired position in use, m.
    pub p_des: Vector3<f64>,
    /// Desired Euler angles (φ_d, θ_d, ψ_d), rad.
    pub euler_des: Vector3<f64>,
    /// Desired quaternion.
    pub q_des: Vector4<f64>,
    /// Position error e = p − p_d, m.
    pub e: Vector3<f64>,
    /// Quaternion error q_e = q_d* ⊗ q (shortest rotation).
    pub q_err: Vector4<f64>,
    /// Position-DO estimate d̂_p, m/s² (inertial).
    pub d_hat_p: Vector3<f64>,
    /// Attitude-DO estimate d̂_ω, rad/s² (body).
    pub d_hat_w: Vector3<f64>,
    /// Adaptive gains ρ̂.
    pub rho_hat: Vector3<f64>,
    /// Position-loop learning rates η.
    pub eta_p: Vector3<f64>,
    /// Attitude-loop learning rates η_q.
    pub eta_q: Vector3<f64>,
    /// Sliding variable s, m/s.
    pub s: Vector3<f64>,
    /// Nominal-model acceleration M̂_η⁻¹(U_app − n̂_η), m/s² (inertial): the plant's acceleration minus
    /// this is the "true" lumped disturbance the position DO estimates.
    pub a_nominal: Vector3<f64>,
    /// Nominal-model angular acceleration Ĵ⁻¹(τ − n̂_ω), rad/s² (body).
    pub dw_nominal: Vector3<f64>,
    /// Whether any of thrust or torques was clamped.
    pub saturated: bool,
    /// Whether the decomposition limited the virtual force (vertical floor or total tilt) or
    /// clamped the thrust (§10); the adaptive gains hold still then.
    pub force_limited: bool,
    /// The virtual force U of the outer loop before the limits of §10, inertial, N.
    pub u_virtual: Vector3<f64>,
}

/// The state that integrates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Controller {
    /// Which law.
    pub algorithm: Algorithm,
    /// Gains and limits.
    pub gains: Gains,
    /// Nominal model.
    pub nominal: Nominal,
    v_hat_p: Vector3<f64>,
    d_hat_p: Vector3<f64>,
    w_hat: Vector3<f64>,
    d_hat_w: Vector3<f64>,
    rho_hat: Vector3<f64>,
    int_e: Vector3<f64>,
    q_d_prev: Option<(Vector4<f64>, f64)>,
    w_d: Vector3<f64>,
    dw_d: Vector3<f64>,
    att: Option<(Vector4<f64>, Vector3<f64>)>,
    shaper: Shaper,
}

impl Controller {
    /// A controller at its initial state (observers at zero, ρ̂ = ρ0, spec §13).
    pub fn new(algorithm: Algorithm, gains: Gains, nominal: Nominal) -> Self {
        let rho0 = gains.rho0;
        Controller {
            algorithm,
            gains,
            nominal,
            v_hat_p: Vector3::zeros(),
            d_hat_p: Vector3::zeros(),
            w_hat: Vector3::zeros(),
            d_hat_w: Vector3::zeros(),
            rho_hat: Vector3::repeat(rho0),
            int_e: Vector3::zeros(),
            q_d_prev: None,
            w_d: Vector3::zeros(),
            dw_d: Vector3::zeros(),
            att: None,
            shaper: Shaper::default(),
        }
    }

    /// Whether every number of the controller's state is finite and its gains valid (a restored
    /// FMU state is checked with this).
    pub fn check(&self) -> Result<(), StateError> {
        crate::params::validate(&self.gains)?;
        let vectors = [
            self.v_hat_p,
            self.d_hat_p,
            self.w_hat,
            self.d_hat_w,
            self.rho_hat,
            self.int_e,
            self.w_d,
            self.dw_d,
        ];
        let finite = vectors.iter().all(|v| v.iter().all(|x| x.is_finite()))
            && self
                .q_d_prev
                .is_none_or(|(q, t)| t.is_finite() && q.iter().all(|x| x.is_finite()))
            && self
                .att
                .is_none_or(|(q, w)| q.iter().chain(w.iter()).all(|x| x.is_finite()))
            && self.shaper.is_finite();
        if finite {
            Ok(())
        } else {
            Err(StateError::NonFinite)
        }
    }

    /// One sample along `trajectory`: the reference at `t` (for [`Trajectory::External`] the
    /// given `external` one, shaped by [`Shaper`] when `gains.shaper.enabled`), then [`Self::step`].
    pub fn track(
        &mut self,
        m: &Measurement,
        trajectory: Trajectory,
        external: &Reference,
        t: f64,
        dt: f64,
    ) -> Command {
        let raw = trajectory.at(t, external);
        let rf = if trajectory == Trajectory::External {
            let lambda = switching(&self.nominal.vehicle, m.p.z);
            let g = self.gains.shaper;
            self.shaper.shape(&raw, &m.p, &m.v, lambda, &g, dt)
        } else {
            raw
        };
        self.step(m, &rf, t, dt)
    }

    /// Nominal n̂ = Ĉν + D̂ν + ĝ split into translation (body) and rotation, and the mass diagonal.
    fn nominal_terms(
        &self,
        lambda: f64,
        r: &Matrix3<f64>,
        v_body: &Vector3<f64>,
        w: &Vector3<f64>,
    ) -> (Vector6<f64>, Vector6<f64>) {
        let veh = &self.nominal.vehicle;
        let nu = Vector6::new(v_body.x, v_body.y, v_body.z, w.x, w.y, w.z);
        let n = coriolis(veh, lambda, v_body, w)
            + damping(veh, lambda, &nu)
            + restoring(
                veh,
                self.nominal.env.rho_water,
                self.nominal.env.gravity,
                lambda,
                r,
            );
        (n, mass_diagonal(veh, lambda))
    }

    /// Compute the command at time `t` and advance the controller's state to `t + dt`.
    /// With `dt = 0` nothing advances (used to give initial outputs).
    pub fn step(&mut self, m: &Measurement, rf: &Reference, t: f64, dt: f64) -> Command {
        // A measured quaternion is renormalised here, in one place, whoever calls (the FMU or the
        // FMI-free loop), so that both compute bit for bit the same.
        let qn = m.q.norm();
        let m = &Measurement {
            q: if qn > 0.0 { m.q / qn } else { m.q },
            ..*m
        };
        let g = &self.gains;
        let k = self.model_terms(m);
        let baseline = self.algorithm == Algorithm::Baseline;
        let use_do = self.algorithm == Algorithm::Proposed;

        // ---- Outer loop (§9, or the baseline PID of §12) -----------------------------------
        let e = m.p - rf.p;
        let ed = m.v - rf.v;
        let outer = if baseline {
            self.outer_pid(rf, &e, &ed, k.lambda)
        } else {
            self.outer_sliding_mode(rf, &e, &ed, &k, use_do)
        };

        // ---- Decomposition and desired attitude (§10) ----------------------------------------
        let body_z = Vector3::new(k.r[(0, 2)], k.r[(1, 2)], k.r[(2, 2)]);
        let dec = decompose(
            &outer.u_virtual,
            rf.yaw,
            &body_z,
            g.thrust_max,
            k.lambda * g.tilt_max_water + (1.0 - k.lambda) * g.tilt_max,
            g.uz_min,
        );
        let des = self.desired_attitude(&dec, rf.yaw, k.lambda, t, dt, baseline);

        // ---- Inner loop (§11) -------------------------------------------------------------
        let mut q_e = quat_mul(&quat_conj(&des.q), &m.q);
        if q_e[0] < 0.0 {
            q_e = -q_e;
        }
        let inner = self.inner_loop(m, &q_e, &des, &k, baseline, use_do);

        // ---- Saturation (§6) ----------------------------------------------------------------
        // The thrust is clamped to [0, T_max] by the decomposition.
        let thrust = dec.thrust;
        let tc = inner.torque_cmd;
        let torque = Vector3::new(
            tc.x.clamp(-g.torque_max[0], g.torque_max[0]),
            tc.y.clamp(-g.torque_max[1], g.torque_max[1]),
            tc.z.clamp(-g.torque_max[2], g.torque_max[2]),
        );
        let saturated = thrust != dec.force.dot(&body_z) || torque != tc;

        // Nominal predictions with what is actually applied.
        let u_app = k.r * Vector3::new(0.0, 0.0, thrust);
        let a_nominal = k.m_eta.try_inverse().unwrap_or_else(Matrix3::zeros) * (u_app - k.n_eta);
        let dw_nominal = (torque - k.n_w).component_div(&k.j);

        let cmd = Command {
            thrust,
            torque,
            p_des: rf.p,
            euler_des: q2euler(&des.q),
            q_des: des.q,
            e,
            q_err: q_e,
            d_hat_p: self.d_hat_p,
            d_hat_w: self.d_hat_w,
            rho_hat: self.rho_hat,
            eta_p: outer.eta,
            eta_q: inner.eta,
            s: outer.s,
            a_nominal,
            dw_nominal,
            saturated,
            force_limited: dec.limited,
            u_virtual: outer.u_virtual,
        };
        if dt > 0.0 {
            self.advance(m, &cmd, &des, t, dt);
        }
        cmd
    }

    /// The nominal model's terms at the measured state (spec §5, §9).
    fn model_terms(&self, m: &Measurement) -> ModelTerms {
        let r = rquat(&m.q);
        let v_body = r.transpose() * m.v;
        let lambda = switching(&self.nominal.vehicle, m.p.z);
        let (n, mdiag) = self.nominal_terms(lambda, &r, &v_body, &m.w);
        let n_v = Vector3::new(n[0], n[1], n[2]);
        let n_w = Vector3::new(n[3], n[4], n[5]);
        let m11 = Matrix3::from_diagonal(&Vector3::new(mdiag[0], mdiag[1], mdiag[2]));
        let j = Vector3::new(mdiag[3], mdiag[4], mdiag[5]);
        let m_eta = r * m11 * r.transpose();
        let n_eta = r * (n_v - m11 * m.w.cross(&v_body));
        ModelTerms {
            r,
            lambda,
            n_w,
            j,
            m_eta,
            n_eta,
        }
    }

    /// The baseline's outer loop (§12): PID on the position error with the nominal mass and a
    /// hover feed-forward.
    fn outer_pid(&self, rf: &Reference, e: &Vector3<f64>, ed: &Vector3<f64>, lambda: f64) -> Outer {
        let g = &self.gains;
        let veh = &self.nominal.vehicle;
        let mean_added = (veh.added_mass[0] + veh.added_mass[1] + veh.added_mass[2]) / 3.0;
        let m_bar = veh.mass + lambda * mean_added;
        let a = rf.a
            - Vector3::from(g.pid_kp).component_mul(e)
            - Vector3::from(g.pid_kd).component_mul(ed)
            - Vector3::from(g.pid_ki).component_mul(&self.int_e);
        let gz = self.nominal.env.gravity;
        let hover = veh.mass * gz - lambda * self.nominal.env.rho_water * veh.volume * gz;
        Outer {
            u_virtual: m_bar * a + Vector3::new(0.0, 0.0, hover),
            eta: Vector3::zeros(),
            s: Vector3::zeros(),
        }
    }

    /// The proposed outer loop (§9): adaptive terminal sliding mode with learning-rate gains, and
    /// (with `use_do`) the disturbance observer's estimate removed.
    fn outer_sliding_mode(
        &self,
        rf: &Reference,
        e: &Vector3<f64>,
        ed: &Vector3<f64>,
        k: &ModelTerms,
        use_do: bool,
    ) -> Outer {
        let g = &self.gains;
        let mut eta = Vector3::zeros();
        let mut s = Vector3::zeros();
        let mut a_cmd = rf.a;
        for i in 0..3 {
            eta[i] = learning_rate(g.eta_max, g.a_e, e[i], g.a_edot, ed[i]);
            let beta = g.beta0[i] * (1.0 + eta[i]);
            let (sg, dsg) = sig_gamma(e[i], g.gamma, g.e0);
            s[i] = ed[i] + g.lambda[i] * e[i] + beta * sg;
            a_cmd[i] += -g.lambda[i] * ed[i]
                - beta * dsg * ed[i]
                - g.k[i] * s[i]
                - self.rho_hat[i] * (s[i] / g.eps_b).tanh();
        }
        if use_do {
            a_cmd -= self.d_hat_p;
        }
        Outer {
            u_virtual: k.m_eta * a_cmd + k.n_eta,
            eta,
            s,
        }
    }

    /// The desired attitude and its rate and angular acceleration (§10): through the command
    /// filter, or (the baseline, or the filter off) by the spec's filtered differences.
    fn desired_attitude(
        &self,
        dec: &Decomposition,
        yaw: f64,
        lambda: f64,
        t: f64,
        dt: f64,
        baseline: bool,
    ) -> Desired {
        let g = &self.gains;
        let mut q_d = euler2q(dec.roll, dec.pitch, yaw);
        let mut w_d = self.w_d;
        let mut dw_d = self.dw_d;
        let mut att_next = None;
        let mut lag = 0.0;
        // The baseline keeps the spec's desired rates and its constant attitude gains (§12); it
        // shares only the decomposition and the saturations.
        if g.attitude_filter.enabled && !baseline {
            // Command filter [RECON, deviation from §10]: the inner loop tracks a filtered attitude
            // whose rate and angular acceleration are bounded, and exactly its own derivatives.
            let (qf, wf) = self.att.unwrap_or((q_d, Vector3::zeros()));
            let (dwf, next) = g.attitude_filter.advance(&qf, &wf, &q_d, lambda, dt);
            att_next = Some(next);
            let axis = |q: &Vector4<f64>| rquat(q).column(2).into_owned();
            lag = axis(&qf).dot(&axis(&q_d)).clamp(-1.0, 1.0).acos();
            q_d = qf;
            w_d = wf;
            dw_d = dwf;
        } else if let Some((prev, t_prev)) = self.q_d_prev {
            if q_d.dot(&prev) < 0.0 {
                q_d = -q_d;
            }
            let h = t - t_prev;
            if h > 0.0 {
                let dq = (q_d - prev) / h;
                let raw = 2.0 * quat_mul(&quat_conj(&q_d), &dq);
                let raw = Vector3::new(raw[1], raw[2], raw[3]);
                let a = (h / g.tau_f).min(1.0);
                w_d = self.w_d + a * (raw - self.w_d);
                let dw_raw = (w_d - self.w_d) / h;
                dw_d = self.dw_d + a * (dw_raw - self.dw_d);
            }
        }
        Desired {
            q: q_d,
            w: w_d,
            dw: dw_d,
            att_next,
            lag,
        }
    }

    /// The attitude loop (§11): the baseline's PD with gyroscopic compensation, or the proposed
    /// feed-forward PD with the learning-rate P gain, gains scheduled by the submersion and (with
    /// `use_do`) the attitude observer's estimate removed.
    fn inner_loop(
        &self,
        m: &Measurement,
        q_e: &Vector4<f64>,
        des: &Desired,
        k: &ModelTerms,
        baseline: bool,
        use_do: bool,
    ) -> Inner {
        let g = &self.gains;
        let q_ev = Vector3::new(q_e[1], q_e[2], q_e[3]);
        let r_e = rquat(q_e);
        let w_d_body = r_e.transpose() * des.w;
        let w_e = m.w - w_d_body;
        let mut eta = Vector3::zeros();
        // Attitude gains scheduled by the submersion [RECON]: underwater the inertia is 1.7 times
        // that in air (added inertia) and the desired tilt moves with every horizontal load.
        let (kp_sched, kd_sched) = if baseline {
            (1.0, 1.0)
        } else {
            (
                1.0 + k.lambda * (g.water_attitude_gain[0] - 1.0),
                1.0 + k.lambda * (g.water_attitude_gain[1] - 1.0),
            )
        };
        let kd = Vector3::from(g.kd) * kd_sched;
        let torque_cmd = if baseline {
            -Vector3::from(g.kp0).component_mul(&q_ev) - kd.component_mul(&w_e)
                + m.w.cross(&k.j.component_mul(&m.w))
        } else {
            let mut kp = Vector3::zeros();
            for i in 0..3 {
                eta[i] = learning_rate(g.eta_max, g.b_e, q_ev[i], g.b_w, w_e[i]);
                kp[i] = g.kp0[i] * kp_sched * (1.0 + eta[i]);
            }
            let ff =
                k.j.component_mul(&(r_e.transpose() * des.dw - w_e.cross(&w_d_body)));
            let mut tau = k.n_w - kp.component_mul(&q_ev) - kd.component_mul(&w_e) + ff;
            if use_do {
                tau -= k.j.component_mul(&self.d_hat_w);
            }
            tau
        };
        Inner { torque_cmd, eta }
    }

    /// Advance the observers, the adaptive gain, the integral and the desired-attitude memory by
    /// `dt` with the pre-step values (§16 step 8).
    fn advance(&mut self, m: &Measurement, cmd: &Command, des: &Desired, t: f64, dt: f64) {
        let g = &self.gains;
        let ep = m.v - self.v_hat_p;
        self.v_hat_p += dt * (cmd.a_nominal + self.d_hat_p + g.l1 * ep);
        self.d_hat_p += dt * g.l2 * ep;
        let ew = m.w - self.w_hat;
        self.w_hat += dt * (cmd.dw_nominal + self.d_hat_w + g.l1q * ew);
        self.d_hat_w += dt * g.l2q * ew;
        // Anti-windup (§10): ρ̂ does not integrate while the force is limited or T clamped.
        // [RECON, issue 11] While the filtered thrust direction is more than `rho_leak_lag` from
        // the demanded one, the force asked for is not being delivered either; ρ̂ then only leaks
        // (the σ term), also while the force is limited, so that a gain grown in a transient
        // cannot keep feeding an oscillation through the attitude's rate limit (README,
        // deviation 9). Without the attitude filter the lag is 0 and this never acts.
        if self.algorithm != Algorithm::Baseline {
            if des.lag > g.rho_leak_lag {
                for i in 0..3 {
                    self.rho_hat[i] -= dt * g.gamma_rho * g.sigma * self.rho_hat[i];
                }
            } else if !cmd.force_limited {
                for i in 0..3 {
                    self.rho_hat[i] +=
                        dt * g.gamma_rho * (cmd.s[i].abs() - g.sigma * self.rho_hat[i]);
                }
            }
        }
        self.int_e += dt * cmd.e;
        self.q_d_prev = Some((des.q, t));
        self.w_d = des.w;
        self.dw_d = des.dw;
        if des.att_next.is_some() {
            self.att = des.att_next;
        }
    }
}

/// The nominal model's terms at one measured state.
struct ModelTerms {
    /// Body-to-inertial rotation.
    r: Matrix3<f64>,
    /// Submersion λ.
    lambda: f64,
    /// Nominal rotational terms (body).
    n_w: Vector3<f64>,
    /// Nominal inertia diagonal (with added inertia).
    j: Vector3<f64>,
    /// Nominal translational mass matrix, inertial.
    m_eta: Matrix3<f64>,
    /// Nominal translational terms, inertial.
    n_eta: Vector3<f64>,
}

/// What an outer loop gives: the virtual force and its learning rates and sliding variables.
struct Outer {
    u_virtual: Vector3<f64>,
    eta: Vector3<f64>,
    s: Vector3<f64>,
}

/// The desired attitude, its rate and angular acceleration, and the command filter's next state.
struct Desired {
    q: Vector4<f64>,
    w: Vector3<f64>,
    dw: Vector3<f64>,
    att_next: Option<(Vector4<f64>, Vector3<f64>)>,
    /// Angle between the body axes e₃ of the filtered attitude and of the demanded one (the
    /// thrust directions; yaw does not count), rad; 0 without the filter.
    lag: f64,
}

/// What the attitude loop gives: the torque before saturation and its learning rates.
struct Inner {
    torque_cmd: Vector3<f64>,
    eta: Vector3<f64>,
}

#[cfg(test)]
mod tests {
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
            // 90 degrees, so no sign flip of the clamped angle with U_x or U_y (issue 11).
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
        // Issue 11: U_z = -0.21 N with a small U_x. The first §10 gave a pitch beyond 90 degrees,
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
        // and limited: it holds still (spec §10).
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
            let des =
                k.desired_attitude(&dec(0.0, pitch.to_radians()), 0.0, 1.0, 0.0, 0.002, false);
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
}

/// Why a controller state (a restored FMU state) is not one the controller could have reached.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StateError {
    /// A gain is outside its domain.
    #[error(transparent)]
    Gains(#[from] dynamics::InvalidParameter),
    /// A number of the state is not finite.
    #[error("the controller's state holds a non-finite number")]
    NonFinite,
}
