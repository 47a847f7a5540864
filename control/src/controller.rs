//! The cascade: outer position loop (§9 or the baseline PID of §12), the virtual-control
//! decomposition with desired quaternion and rates (§10), the inner attitude loop (§11), the
//! saturations (§6) and the state that integrates (observers, adaptive gains, integral, filters).
//!
//! One call of [`Controller::step`] is one sample: it computes the command from the measurement at
//! `t` and the controller's state, then advances that state by `dt` with explicit Euler using the
//! pre-step values (model §16, steps 1–8).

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
    /// A controller at its initial state (observers at zero, ρ̂ = ρ0, model §13).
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

    /// The nominal model's terms at the measured state (model §5, §9).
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
        // [RECON] While the filtered thrust direction is more than `rho_leak_lag` from
        // the demanded one, the force asked for is not being delivered either; ρ̂ then only leaks
        // (the σ term), also while the force is limited, so that a gain grown in a transient
        // cannot keep feeding an oscillation through the attitude's rate limit
        // (docs/deviations.md, deviation 9). Without the attitude filter the lag is 0 and this never acts.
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

#[cfg(test)]
mod tests;
