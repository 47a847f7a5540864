//! Reference trajectories with analytic derivatives (model §13).

use nalgebra::Vector3;
use parameters::Param;
use serde::{Deserialize, Serialize};

/// A desired position with its first and second time derivatives, and the desired yaw.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference {
    /// p_d, m.
    pub p: Vector3<f64>,
    /// ṗ_d, m/s.
    pub v: Vector3<f64>,
    /// p̈_d, m/s².
    pub a: Vector3<f64>,
    /// ψ_d, rad.
    pub yaw: f64,
}

impl Reference {
    /// A fixed point with a fixed yaw (zero velocity and acceleration).
    pub fn hold(p: Vector3<f64>, yaw: f64) -> Self {
        Reference {
            p,
            v: Vector3::zeros(),
            a: Vector3::zeros(),
            yaw,
        }
    }
}

/// Gains of the reference shaper ([`Shaper`]) [RECON: not in the paper, whose references are
/// smooth closed-form paths; a designer adds it so that steps and far-away points can be given].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ShaperGains {
    /// Whether an external reference is shaped at all (false: used exactly as given).
    pub enabled: bool,
    /// Bandwidth ω of the position correction, 1/s (velocity loop 4ω, acceleration lag 1/(6ω)).
    pub bandwidth: f64,
    /// Largest correction speed underwater and in air, m/s (blended by the submersion λ).
    pub speed_max: [f64; 2],
    /// Largest correction acceleration underwater and in air, m/s² (blended by λ).
    pub accel_max: [f64; 2],
    /// Capture distance, m: a vehicle that starts within it of the reference starts the filter on
    /// the reference (so a guidance path is followed from its first sample, as trajectories 1 and 2
    /// are); one farther away starts it where the vehicle is.
    pub capture: f64,
}

/// A row of a [`ShaperGains`] parameter.
pub type ShaperRow = Param<ShaperGains>;

/// The reference shaper's parameters.
#[rustfmt::skip]
pub const SHAPER: &[ShaperRow] = &[
    ShaperRow::flag("ref_shaping", true, |x| &mut x.enabled).doc("shape the external reference (trajectory = 0): start at the vehicle, approach far points and steps at a bounded speed and acceleration, pass a consistent feed-forward reference through unchanged").source("RECON, not in the paper"),
    ShaperRow::real("ref_bandwidth", "1/s", 0.6, |x| &mut x.bandwidth).min(0.01).max(10.0).doc("bandwidth of the reference shaper's position correction").recon(),
    ShaperRow::real("ref_speed_max_water", "m/s", 0.25, |x| &mut x.speed_max[0]).min(0.001).max(20.0).doc("largest speed of the reference shaper's correction underwater").recon(),
    ShaperRow::real("ref_speed_max_air", "m/s", 1.0, |x| &mut x.speed_max[1]).min(0.001).max(20.0).doc("largest speed of the reference shaper's correction in air").recon(),
    ShaperRow::real("ref_accel_max_water", "m/s2", 0.1, |x| &mut x.accel_max[0]).min(0.001).max(20.0).doc("largest acceleration of the reference shaper's correction underwater").recon(),
    ShaperRow::real("ref_accel_max_air", "m/s2", 1.0, |x| &mut x.accel_max[1]).min(0.001).max(20.0).doc("largest acceleration of the reference shaper's correction in air").recon(),
    ShaperRow::real("ref_capture", "m", 1.0, |x| &mut x.capture).min(0.0).max(1000.0).doc("a vehicle starting within this distance of the external reference starts the shaper on the reference (a guidance path is followed from its first sample), one farther away starts it at the vehicle").recon(),
];

impl Default for ShaperGains {
    /// The shaper of [`SHAPER`].
    fn default() -> Self {
        let nan = f64::NAN;
        let mut g = ShaperGains {
            enabled: false,
            bandwidth: nan,
            speed_max: [nan; 2],
            accel_max: [nan; 2],
            capture: nan,
        };
        parameters::apply_defaults(SHAPER, &mut g);
        g
    }
}

/// Shapes an external reference into one the vehicle can follow \[RECON\].
///
/// The shaped reference (p_f, v_f, a_f) starts on the given reference when the vehicle is within
/// the capture distance of it, else where the vehicle is, at its velocity; it follows the given
/// reference (p_r, v_r, a_r) through a third-order filter:
/// ```text
/// v_c  = v_r + sat(ω (p_r − p_f), v_max)
/// ċ    = (sat(4ω (v_c − v_f), a_max) − c) · 6ω       (the correction's acceleration, lagged)
/// a_f  = a_r + c,   v̇_f = a_f,   ṗ_f = v_f
/// ```
/// A reference that is consistent (v_r = ṗ_r, a_r = v̇_r) and that the filter has caught up with is
/// passed through exactly (c = 0), so a guidance model's feed-forward keeps its full effect; a
/// step or a far point becomes a ramp of about v_max (a few percent over it at most) with a smooth acceleration, so the desired
/// tilt changes slowly enough for the attitude loop's torque limit (underwater a small horizontal
/// force already tilts the vehicle far, §10). The limits are blended by the submersion λ, as the
/// vehicle's dynamics are.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Shaper {
    state: Option<(Vector3<f64>, Vector3<f64>, Vector3<f64>)>,
}

fn saturate(x: Vector3<f64>, max: f64) -> Vector3<f64> {
    let n = x.norm();
    if n > max { x * (max / n) } else { x }
}

impl Shaper {
    /// Whether the filter's state is finite.
    pub fn is_finite(&self) -> bool {
        self.state.is_none_or(|(p, v, c)| {
            p.iter()
                .chain(v.iter())
                .chain(c.iter())
                .all(|x| x.is_finite())
        })
    }

    /// The shaped reference at this sample, then the filter advanced by `dt` (nothing advances
    /// with `dt = 0`). `p`, `v` are the measured position and velocity (the start of the filter),
    /// `lambda` the submersion.
    pub fn shape(
        &mut self,
        raw: &Reference,
        p: &Vector3<f64>,
        v: &Vector3<f64>,
        lambda: f64,
        g: &ShaperGains,
        dt: f64,
    ) -> Reference {
        if !g.enabled {
            return *raw;
        }
        let (pf, vf, c) = self.state.unwrap_or(if (raw.p - p).norm() <= g.capture {
            (raw.p, raw.v, Vector3::zeros())
        } else {
            (*p, *v, Vector3::zeros())
        });
        let blend = |x: [f64; 2]| lambda * x[0] + (1.0 - lambda) * x[1];
        let w = g.bandwidth;
        let vc = raw.v + saturate(w * (raw.p - pf), blend(g.speed_max));
        let target = saturate(4.0 * w * (vc - vf), blend(g.accel_max));
        let out = Reference {
            p: pf,
            v: vf,
            a: raw.a + c,
            yaw: raw.yaw,
        };
        if dt > 0.0 {
            let a = (6.0 * w * dt).min(1.0);
            let c_next = c + a * (target - c);
            let vf_next = vf + dt * out.a;
            let pf_next = pf + dt * vf;
            self.state = Some((pf_next, vf_next, c_next));
        }
        out
    }
}

/// Which reference the controller follows (the controller's Integer parameter `trajectory`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Trajectory {
    /// 0: the external inputs x_ref, y_ref, z_ref, yaw_ref with their optional feed-forward
    /// vx_ref .. az_ref (the controller's reference inputs); see [`Shaper`] for what the controller makes of them.
    External,
    /// 1: case 1, spiral climb p_d = [2 cos(πt/20), 2 sin(πt/20), −5 + 0.25 t].
    Spiral,
    /// 2: case 2, vertical climb p_d = [0, 0, −5 + 0.4 t] up to t = 25 s, then [0, 0, 5].
    Vertical,
}

impl Trajectory {
    /// From the FMU's integer code.
    pub fn from_code(n: i32) -> Option<Self> {
        match n {
            0 => Some(Trajectory::External),
            1 => Some(Trajectory::Spiral),
            2 => Some(Trajectory::Vertical),
            _ => None,
        }
    }

    /// The reference at time `t`; `external` is used by [`Trajectory::External`].
    pub fn at(self, t: f64, external: &Reference) -> Reference {
        match self {
            Trajectory::External => *external,
            Trajectory::Spiral => {
                let w = std::f64::consts::PI / 20.0;
                let (s, c) = (w * t).sin_cos();
                Reference {
                    p: Vector3::new(2.0 * c, 2.0 * s, -5.0 + 0.25 * t),
                    v: Vector3::new(-2.0 * w * s, 2.0 * w * c, 0.25),
                    a: Vector3::new(-2.0 * w * w * c, -2.0 * w * w * s, 0.0),
                    yaw: 0.0,
                }
            }
            Trajectory::Vertical => {
                let climbing = t <= 25.0;
                Reference {
                    p: Vector3::new(0.0, 0.0, if climbing { -5.0 + 0.4 * t } else { 5.0 }),
                    v: Vector3::new(0.0, 0.0, if climbing { 0.4 } else { 0.0 }),
                    a: Vector3::zeros(),
                    yaw: 0.0,
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shaper_passes_a_consistent_reference_and_ramps_a_step() {
        let g = ShaperGains::default();
        let dt = 0.002;
        // A circle with its feed-forward, the vehicle on it at the start: followed exactly.
        let circle = |t: f64| {
            let w = 0.1;
            Reference {
                p: Vector3::new(2.0 * (w * t).cos(), 2.0 * (w * t).sin(), -4.0),
                v: Vector3::new(-0.2 * (w * t).sin(), 0.2 * (w * t).cos(), 0.0),
                a: Vector3::new(-0.02 * (w * t).cos(), -0.02 * (w * t).sin(), 0.0),
                yaw: 0.3,
            }
        };
        let mut sh = Shaper::default();
        let start = circle(0.0);
        for k in 0..20_000 {
            let t = k as f64 * dt;
            let raw = circle(t);
            let out = sh.shape(&raw, &start.p, &Vector3::zeros(), 1.0, &g, dt);
            assert!(
                (out.p - raw.p).norm() < 1e-4,
                "t = {t}: {}",
                (out.p - raw.p).norm()
            );
            assert!((out.a - raw.a).norm() < 1e-3, "t = {t}");
            assert_eq!(out.yaw, 0.3);
        }
        // A step of 3 m underwater: a ramp at no more than the speed limit, arriving without
        // overshoot of more than a centimetre, with a bounded acceleration.
        let mut sh = Shaper::default();
        let target = Reference::hold(Vector3::new(3.0, 0.0, -5.0), 0.0);
        let p0 = Vector3::new(0.0, 0.0, -5.0);
        let mut last = Reference::hold(p0, 0.0);
        let mut overshoot = 0.0f64;
        for k in 0..30_000 {
            let out = sh.shape(&target, &p0, &Vector3::zeros(), 1.0, &g, dt);
            // The acceleration lag lets the speed pass the limit by a fraction of a percent.
            assert!(
                out.v.norm() <= 1.05 * g.speed_max[0],
                "k = {k}: {}",
                out.v.norm()
            );
            assert!(out.a.norm() <= g.accel_max[0] + 1e-9);
            overshoot = overshoot.max(out.p.x - 3.0);
            last = out;
        }
        assert!(
            (last.p - target.p).norm() < 1e-3 && overshoot < 0.01,
            "{last:?}, {overshoot}"
        );
        // Disabled, the reference is used as given.
        let off = ShaperGains {
            enabled: false,
            ..g
        };
        let out = Shaper::default().shape(&target, &p0, &Vector3::zeros(), 1.0, &off, dt);
        assert_eq!(out, target);
    }

    #[test]
    fn derivatives_are_those_of_the_positions() {
        let dt = 1e-6;
        for traj in [Trajectory::Spiral, Trajectory::Vertical] {
            for t in [0.3, 7.0, 19.9, 24.0, 31.0] {
                let ext = &Reference::hold(Vector3::zeros(), 0.0);
                let r = traj.at(t, ext);
                let (rp, rm) = (traj.at(t + dt, ext), traj.at(t - dt, ext));
                assert!(
                    ((rp.p - rm.p) / (2.0 * dt) - r.v).norm() < 1e-6,
                    "{traj:?} t={t}"
                );
                assert!(
                    ((rp.v - rm.v) / (2.0 * dt) - r.a).norm() < 1e-6,
                    "{traj:?} t={t}"
                );
            }
        }
        let s = Trajectory::Spiral.at(20.0, &Reference::hold(Vector3::zeros(), 0.0));
        assert!(
            s.p.z.abs() < 1e-12,
            "the spiral crosses the surface at t = 20 s"
        );
        let v = Trajectory::Vertical.at(12.5, &Reference::hold(Vector3::zeros(), 0.0));
        assert!(
            v.p.z.abs() < 1e-12,
            "the vertical climb crosses at t = 12.5 s"
        );
    }
}
