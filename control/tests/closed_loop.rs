//! The controllers closing the loop on the plant (no FMI): the paper's two cases, all three laws.
#![allow(missing_docs)]

use control::Algorithm;
use control::sim::{Case, Sample, run};

fn rms_after(s: &[Sample], t0: f64) -> [f64; 3] {
    let tail: Vec<&Sample> = s.iter().filter(|x| x.t > t0).collect();
    let mut out = [0.0; 3];
    for (i, o) in out.iter_mut().enumerate() {
        *o = (tail.iter().map(|x| x.cmd.e[i].powi(2)).sum::<f64>() / tail.len() as f64).sqrt();
    }
    out
}

fn mean_thrust(s: &[Sample], a: f64, b: f64) -> f64 {
    let w: Vec<f64> = s
        .iter()
        .filter(|x| x.t >= a && x.t <= b)
        .map(|x| x.cmd.thrust)
        .collect();
    w.iter().sum::<f64>() / w.len() as f64
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

#[test]
fn ranking_thrust_and_saturation_in_both_cases() {
    for case in [Case::Spiral, Case::Vertical] {
        let runs: Vec<(Algorithm, Vec<Sample>)> = [
            Algorithm::Proposed,
            Algorithm::NoObserver,
            Algorithm::Baseline,
        ]
        .into_iter()
        .map(|a| (a, run(case, a, 0.002, 0.001)))
        .collect();
        let rms: Vec<[f64; 3]> = runs.iter().map(|(_, s)| rms_after(s, 5.0)).collect();
        println!(
            "{case:?}: RMS after 5 s (x, y, z) proposed {:?}, no DO {:?}, baseline {:?}",
            rms[0], rms[1], rms[2]
        );
        assert!(
            norm(rms[0]) < norm(rms[1]),
            "{case:?}: proposed not better than DO-removed"
        );
        assert!(
            norm(rms[1]) < norm(rms[2]),
            "{case:?}: DO-removed not better than baseline"
        );
        for (a, s) in &runs {
            assert!(s.iter().all(|x| x.state.is_finite()));
            // Saturation is confined to the initial transient, apart from clamps of a few samples
            // when the desired tilt swings fast underwater (the attitude filter lets the feed-forward
            // use most of the ±3 N·m): in all less than a second, and after 1.5 s no
            // unbroken stretch longer than 50 ms. (The spiral's transient reaches 1.3 s: at t ≈ 1 s
            // the vertical thrust underwater falls to ≈ 0.6 N, so the direction of U, and with it
            // the desired attitude, swings fast.)
            let sat: Vec<f64> = s.iter().filter(|x| x.cmd.saturated).map(|x| x.t).collect();
            let duration = sat.len() as f64 * 0.002;
            let mut longest_late = 0.0f64;
            let mut stretch = 0.0;
            for x in s.iter().filter(|x| x.t >= 1.5) {
                stretch = if x.cmd.saturated {
                    stretch + 0.002
                } else {
                    0.0
                };
                longest_late = longest_late.max(stretch);
            }
            println!(
                "{case:?} {a:?}: saturated {duration:.3} s in all, longest after 1.5 s {longest_late:.3} s"
            );
            assert!(duration < 1.0, "{case:?} {a:?} saturates for {duration} s");
            assert!(
                longest_late <= 0.05,
                "{case:?} {a:?} saturates for {longest_late} s at a stretch after the transient"
            );
        }
        if case == Case::Spiral {
            let (under, air) = (
                mean_thrust(&runs[0].1, 2.0, 15.0),
                mean_thrust(&runs[0].1, 25.0, 45.0),
            );
            println!(
                "spiral, proposed: mean thrust {under:.2} N underwater (2-15 s), {air:.2} N in air (25-45 s)"
            );
            assert!(
                under < 0.25 * air,
                "thrust underwater {under} is not well below {air}"
            );
        }
    }
}

/// The learning rates change the control. With η_max = 0 (β = β0, Kp = Kp0) the initial
/// transient of both cases is slower: the paper's reason for the learning-rate gains.
#[test]
fn the_learning_rates_speed_up_the_initial_transient() {
    use control::sim::{Scenario, simulate};
    for case in [Case::Spiral, Case::Vertical] {
        let run_with = |eta_max: f64| {
            let mut sc = Scenario::case(case, Algorithm::Proposed);
            sc.gains.eta_max = eta_max;
            simulate(&sc, 0.002, 0.001)
        };
        let (with, without) = (run_with(1.0), run_with(0.0));
        let iae = |s: &[Sample]| {
            s.iter()
                .filter(|x| x.t < 5.0)
                .map(|x| x.cmd.e.norm() * 0.002)
                .sum::<f64>()
        };
        let settle = |s: &[Sample]| {
            s.iter()
                .rev()
                .find(|x| x.t < 10.0 && x.cmd.e.norm() > 0.05)
                .map_or(0.0, |x| x.t)
        };
        let (a, b) = (iae(&with), iae(&without));
        let (ta, tb) = (settle(&with), settle(&without));
        let peak = with.iter().map(|x| x.cmd.eta_p.max()).fold(0.0, f64::max);
        println!(
            "{case:?}: integral of |e| over 0-5 s {a:.4} m s with learning rates, {b:.4} without; \
             last |e| > 5 cm at {ta:.2} s and {tb:.2} s; peak eta_p {peak:.2}"
        );
        assert!(peak > 0.3, "{case:?}: the learning rate never rose");
        assert!(without.iter().all(|x| x.cmd.eta_p.max() == 0.0));
        assert!(a < 0.95 * b, "{case:?}: {a} vs {b}");
        assert!(ta < tb, "{case:?}: settles at {ta} s with, {tb} s without");
    }
}
