//! The scenarios a user of the controller expects to work beyond the paper's two climbs:
//! hold points at several depths and in air, steps underwater and in air, a dive through the surface,
//! a climb to a hover, and guided circles with and without feed-forward. Each has its external
//! reference as a function of time, and [`Metrics`] measure a run against that reference (the
//! user's, not the controller's shaped one).
//!
//! The same scenarios run through the packaged FMUs in `tests/test_scenarios.py`; the numbers there
//! and here are the same to rounding.

use crate::params::{Algorithm, Gains};
use crate::sim::{Sample, Scenario, initial_euler, simulate};
use crate::trajectory::{Reference, Trajectory};
use dynamics::Params;
use nalgebra::Vector3;

/// What a scenario is: its name, start, reference and duration, and from when its error counts.
#[derive(Debug, Clone, Copy)]
pub struct Spec {
    /// Short name.
    pub name: &'static str,
    /// Start position of the vehicle (at rest, the spec's initial attitude), m.
    pub p0: [f64; 3],
    /// The reference.
    pub reference: Path,
    /// Duration, s.
    pub stop: f64,
    /// Errors count from this time on, s.
    pub settle: f64,
}

/// An external reference as a function of time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Path {
    /// Hold a point.
    Hold([f64; 3]),
    /// Hold `from` until `at`, then `to` (a step of the reference).
    Step {
        /// First point, m.
        from: [f64; 3],
        /// Second point, m.
        to: [f64; 3],
        /// Time of the step, s.
        at: f64,
    },
    /// A horizontal circle of `radius` about `centre`, one turn in `period`; with or without its
    /// velocity and acceleration as feed-forward.
    Circle {
        /// Centre, m.
        centre: [f64; 3],
        /// Radius, m.
        radius: f64,
        /// Period, s.
        period: f64,
        /// Whether v_ref and a_ref are given.
        feed_forward: bool,
    },
    /// The paper's spiral (case 1) given as an external reference with its feed-forward.
    Spiral,
}

impl Path {
    /// The reference at `t`, with feed-forward where the path gives it.
    pub fn at(&self, t: f64) -> Reference {
        match *self {
            Path::Hold(p) => Reference::hold(p.into(), 0.0),
            Path::Step { from, to, at } => {
                Reference::hold(if t < at { from } else { to }.into(), 0.0)
            }
            Path::Circle {
                centre,
                radius,
                period,
                feed_forward,
            } => {
                let w = 2.0 * std::f64::consts::PI / period;
                let (s, c) = (w * t).sin_cos();
                let c0 = Vector3::from(centre);
                let p = c0 + Vector3::new(radius * c, radius * s, 0.0);
                if feed_forward {
                    Reference {
                        p,
                        v: Vector3::new(-radius * w * s, radius * w * c, 0.0),
                        a: Vector3::new(-radius * w * w * c, -radius * w * w * s, 0.0),
                        yaw: 0.0,
                    }
                } else {
                    Reference::hold(p, 0.0)
                }
            }
            Path::Spiral => Trajectory::Spiral.at(t, &Reference::hold(Vector3::zeros(), 0.0)),
        }
    }
}

/// Every scenario (the FMU tests use the same list, written out in Python).
pub const SCENARIOS: &[Spec] = &[
    Spec {
        name: "hold_underwater",
        p0: [0.5, -0.5, -3.5],
        reference: Path::Hold([1.0, -1.0, -3.0]),
        stop: 60.0,
        settle: 10.0,
    },
    Spec {
        name: "hold_below_waves",
        p0: [0.3, 0.3, -1.0],
        reference: Path::Hold([0.0, 0.0, -0.7]),
        stop: 40.0,
        settle: 10.0,
    },
    Spec {
        name: "hold_shallow",
        p0: [0.3, -0.3, -2.0],
        reference: Path::Hold([0.0, 0.0, -1.5]),
        stop: 40.0,
        settle: 10.0,
    },
    Spec {
        name: "hold_deep",
        p0: [0.5, 0.5, -20.5],
        reference: Path::Hold([0.0, 0.0, -20.0]),
        stop: 40.0,
        settle: 10.0,
    },
    Spec {
        name: "hold_air",
        p0: [0.5, -0.5, 2.5],
        reference: Path::Hold([1.0, -1.0, 3.0]),
        stop: 40.0,
        settle: 10.0,
    },
    Spec {
        name: "step_underwater",
        p0: [0.0, 0.0, -4.0],
        reference: Path::Step {
            from: [0.0, 0.0, -4.0],
            to: [2.0, -2.0, -6.0],
            at: 5.0,
        },
        stop: 60.0,
        settle: 40.0,
    },
    Spec {
        name: "step_air",
        p0: [0.0, 0.0, 3.0],
        reference: Path::Step {
            from: [0.0, 0.0, 3.0],
            to: [3.0, -2.0, 5.0],
            at: 5.0,
        },
        stop: 30.0,
        settle: 15.0,
    },
    Spec {
        name: "dive",
        p0: [0.0, 0.0, 2.0],
        reference: Path::Step {
            from: [0.0, 0.0, 2.0],
            to: [0.0, 0.0, -3.0],
            at: 5.0,
        },
        stop: 45.0,
        settle: 30.0,
    },
    Spec {
        name: "climb_to_hover",
        p0: [0.0, 0.0, -3.0],
        reference: Path::Step {
            from: [0.0, 0.0, -3.0],
            to: [0.0, 0.0, 3.0],
            at: 5.0,
        },
        stop: 40.0,
        settle: 25.0,
    },
    Spec {
        name: "circle_feed_forward",
        p0: [2.0, 0.0, -4.0],
        reference: Path::Circle {
            centre: [0.0, 0.0, -4.0],
            radius: 2.0,
            period: 60.0,
            feed_forward: true,
        },
        stop: 60.0,
        settle: 10.0,
    },
    Spec {
        name: "circle_no_feed_forward",
        p0: [2.0, 0.0, -4.0],
        reference: Path::Circle {
            centre: [0.0, 0.0, -4.0],
            radius: 2.0,
            period: 60.0,
            feed_forward: false,
        },
        stop: 60.0,
        settle: 10.0,
    },
    Spec {
        name: "spiral_external",
        p0: dynamics::CASE_1.start,
        reference: Path::Spiral,
        stop: 50.0,
        settle: 5.0,
    },
];

/// The scenario of that name.
pub fn find(name: &str) -> Option<&'static Spec> {
    SCENARIOS.iter().find(|s| s.name == name)
}

/// What a run of a scenario shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Metrics {
    /// RMS of |p − p_ref| from `settle` on, m (the user's reference, not the shaped one).
    pub rms: f64,
    /// Largest |p − p_ref| from `settle` on, m.
    pub max: f64,
    /// |p − p_ref| at the end, m.
    pub end: f64,
    /// Largest tilt of the body axis from the vertical over the whole run, rad.
    pub tilt_max: f64,
    /// Time with the thrust or a torque clamped after the first second, s (all of it).
    pub saturated_after_1s: f64,
    /// Longest unbroken stretch of such clamping after the first second, s.
    pub longest_saturation: f64,
    /// Time with the virtual force limited (floor or total tilt) after the first second, s.
    pub force_limited_after_1s: f64,
    /// Whether every state stayed finite.
    pub finite: bool,
}

/// Run a scenario with an algorithm at the spec's 2 ms step (1 ms plant sub-steps).
pub fn run(spec: &Spec, algorithm: Algorithm, gains: &Gains) -> Vec<Sample> {
    run_in(spec, algorithm, gains, Params::default())
}

/// Run a scenario with an algorithm in a plant of one's own (for example with some environment
/// terms switched off).
pub fn run_in(spec: &Spec, algorithm: Algorithm, gains: &Gains, plant: Params) -> Vec<Sample> {
    let path = spec.reference;
    let f = move |t: f64| path.at(t);
    let sc = Scenario {
        plant,
        p0: spec.p0.into(),
        euler0: initial_euler(),
        algorithm,
        gains: gains.clone(),
        trajectory: Trajectory::External,
        external: &f,
        stop: spec.stop,
    };
    simulate(&sc, 0.002, 0.001)
}

/// Measure a run of `spec`.
pub fn metrics(spec: &Spec, samples: &[Sample]) -> Metrics {
    let mut m = Metrics {
        rms: 0.0,
        max: 0.0,
        end: 0.0,
        tilt_max: 0.0,
        saturated_after_1s: 0.0,
        longest_saturation: 0.0,
        force_limited_after_1s: 0.0,
        finite: true,
    };
    let (mut sum, mut n) = (0.0, 0usize);
    let mut stretch = 0.0;
    for (k, s) in samples.iter().enumerate() {
        let dt = samples.get(k + 1).map_or(0.0, |x| x.t - s.t);
        let e = (s.state.p - spec.reference.at(s.t).p).norm();
        m.finite &= s.state.is_finite();
        // cos(tilt) = e₃ · R(q)e₃ = 1 − 2(q1² + q2²).
        let q = &s.state.q;
        let ct = 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]) / q.norm_squared();
        m.tilt_max = m.tilt_max.max(ct.clamp(-1.0, 1.0).acos());
        if s.t >= 1.0 {
            if s.cmd.saturated {
                m.saturated_after_1s += dt;
                stretch += dt;
                m.longest_saturation = m.longest_saturation.max(stretch);
            } else {
                stretch = 0.0;
            }
            if s.cmd.force_limited {
                m.force_limited_after_1s += dt;
            }
        }
        if s.t >= spec.settle {
            sum += e * e;
            n += 1;
            m.max = m.max.max(e);
        }
        m.end = e;
    }
    m.rms = (sum / n.max(1) as f64).sqrt();
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::Command;
    use dynamics::State;

    /// The metrics of a hand-made record, worked out by hand: samples every 0.5 s, the reference
    /// a hold at the origin, errors counted from 2 s.
    #[test]
    fn metrics_add_up_durations_stretches_and_errors_as_written() {
        let spec = Spec {
            name: "hand-made",
            p0: [0.0; 3],
            reference: Path::Hold([0.0; 3]),
            stop: 3.0,
            settle: 2.0,
        };
        // (t, error along x, saturated, force limited, roll)
        let rows = [
            (0.0, 2.0, true, true, 0.0),
            (0.5, 1.0, false, true, 0.0),
            (1.0, 0.5, true, false, 0.0),
            (1.5, 0.5, true, false, 30f64.to_radians()),
            (2.0, 0.3, false, true, 0.0),
            (2.5, 0.4, true, false, 0.0),
            (3.0, 0.0, false, true, 0.0),
        ];
        let samples: Vec<Sample> = rows
            .iter()
            .map(|&(t, ex, saturated, force_limited, roll)| Sample {
                t,
                state: State::at_rest(Vector3::new(ex, 0.0, 0.0), Vector3::new(roll, 0.0, 0.0)),
                cmd: Command {
                    saturated,
                    force_limited,
                    ..Command::default()
                },
            })
            .collect();
        let m = metrics(&spec, &samples);
        // After 1 s: saturated over [1, 2) and [2.5, 3): 1.5 s in all, 1.0 s the longest stretch.
        assert_eq!(m.saturated_after_1s, 1.5);
        assert_eq!(m.longest_saturation, 1.0);
        // Force limited after 1 s: [2, 2.5) only (the last sample holds for no time).
        assert_eq!(m.force_limited_after_1s, 0.5);
        // Errors from 2 s: 0.3, 0.4, 0.0.
        assert!(
            (m.rms - ((0.09 + 0.16) / 3.0f64).sqrt()).abs() < 1e-15,
            "{}",
            m.rms
        );
        assert_eq!((m.max, m.end), (0.4, 0.0));
        assert!(
            (m.tilt_max - 30f64.to_radians()).abs() < 1e-12,
            "{}",
            m.tilt_max
        );
        assert!(m.finite);
    }

    #[test]
    fn a_step_holds_its_first_point_until_its_time_and_the_second_from_it() {
        let step = Path::Step {
            from: [1.0, 2.0, 3.0],
            to: [4.0, 5.0, 6.0],
            at: 10.0,
        };
        assert_eq!(step.at(9.999).p, Vector3::new(1.0, 2.0, 3.0));
        assert_eq!(step.at(10.0).p, Vector3::new(4.0, 5.0, 6.0));
    }

    /// A hold starts near its point and on the same side of the surface, so that it measures
    /// station keeping, not a crossing.
    #[test]
    fn every_hold_starts_within_a_metre_of_its_point_on_the_same_side_of_the_surface() {
        for s in SCENARIOS {
            if let Path::Hold(p) = s.reference {
                let d = (Vector3::from(s.p0) - Vector3::from(p)).norm();
                assert!(d < 1.0, "{}: {d} m from its point", s.name);
                assert_eq!(
                    s.p0[2] > 0.0,
                    p[2] > 0.0,
                    "{} starts across the surface",
                    s.name
                );
            }
        }
    }
}
