//! Reference trajectories with analytic derivatives (spec §13).

use nalgebra::Vector3;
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

/// Which reference the controller follows (interface.md: Integer `trajectory`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Trajectory {
    /// 0: the external inputs x_ref, y_ref, z_ref, yaw_ref (held; zero velocity and acceleration).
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
    pub fn at(self, t: f64, external: (Vector3<f64>, f64)) -> Reference {
        match self {
            Trajectory::External => Reference {
                p: external.0,
                v: Vector3::zeros(),
                a: Vector3::zeros(),
                yaw: external.1,
            },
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
    fn derivatives_are_those_of_the_positions() {
        let dt = 1e-6;
        for traj in [Trajectory::Spiral, Trajectory::Vertical] {
            for t in [0.3, 7.0, 19.9, 24.0, 31.0] {
                let ext = (Vector3::zeros(), 0.0);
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
        let s = Trajectory::Spiral.at(20.0, (Vector3::zeros(), 0.0));
        assert!(
            s.p.z.abs() < 1e-12,
            "the spiral crosses the surface at t = 20 s"
        );
        let v = Trajectory::Vertical.at(12.5, (Vector3::zeros(), 0.0));
        assert!(
            v.p.z.abs() < 1e-12,
            "the vertical climb crosses at t = 12.5 s"
        );
    }
}
