//! The controller as a general component, FMI-free. Every scenario of
//! `control::scenarios` with all three algorithms: never tumble, no lasting saturation, and the
//! accuracy each scenario asks for. The same scenarios run through the packaged FMUs in
//! `tests/test_scenarios.py`.
#![allow(missing_docs)]

use control::scenarios::{Metrics, SCENARIOS, Spec, find, metrics, run, run_in};
use control::sim::{Case, run as run_case};
use control::{Algorithm, Gains};
use std::collections::HashMap;

const ALGORITHMS: [Algorithm; 3] = [
    Algorithm::Proposed,
    Algorithm::NoObserver,
    Algorithm::Baseline,
];

/// Every scenario with every algorithm, on two threads.
fn all_metrics() -> HashMap<(&'static str, Algorithm), Metrics> {
    let jobs: Vec<(&'static Spec, Algorithm)> = SCENARIOS
        .iter()
        .flat_map(|s| ALGORITHMS.map(|a| (s, a)))
        .collect();
    let gains = Gains::default();
    let (a, b) = jobs.split_at(jobs.len() / 2);
    std::thread::scope(|sc| {
        let work = |part: &[(&'static Spec, Algorithm)]| {
            part.iter()
                .map(|&(s, alg)| ((s.name, alg), metrics(s, &run(s, alg, &gains))))
                .collect::<Vec<_>>()
        };
        let h = sc.spawn(move || work(a));
        let mut out: HashMap<_, _> = work(b).into_iter().collect();
        match h.join() {
            Ok(v) => out.extend(v),
            Err(e) => std::panic::resume_unwind(e),
        }
        out
    })
}

#[test]
fn scenarios_never_tumble_and_meet_their_tolerances() {
    let m = all_metrics();
    let get = |name: &str, alg: Algorithm| m[&(name, alg)];
    for spec in SCENARIOS {
        for alg in ALGORITHMS {
            let x = get(spec.name, alg);
            println!(
                "{:<24} {:<10} rms {:.4} m, max {:.4} m, end {:.4} m, tilt {:.1} deg, saturated {:.3} s \
                 (longest {:.3} s), force limited {:.1} s",
                spec.name,
                format!("{alg:?}"),
                x.rms,
                x.max,
                x.end,
                x.tilt_max.to_degrees(),
                x.saturated_after_1s,
                x.longest_saturation,
                x.force_limited_after_1s
            );
            assert!(x.finite, "{} {alg:?}: not finite", spec.name);
            assert!(
                x.tilt_max < 75f64.to_radians(),
                "{} {alg:?}: tilted {:.1} deg",
                spec.name,
                x.tilt_max.to_degrees()
            );
            // Nothing saturates for longer than a second after the first second: the longest
            // unbroken clamping is far shorter, and all of it together stays near a second.
            assert!(
                x.longest_saturation <= 0.5 && x.saturated_after_1s <= 1.5,
                "{} {alg:?}: saturated {:.3} s (longest {:.3} s)",
                spec.name,
                x.saturated_after_1s,
                x.longest_saturation
            );
        }
    }
    let p = |name: &str| get(name, Algorithm::Proposed);
    // (scenario, RMS bound, max bound) for the proposed controller, from `settle` on. The hold at
    // 3 m depth has the bounds asked of the controller as a component (1 cm RMS, 3 cm max after 10 s); the others about 1.5–2 times
    // what the defaults give (docs/scenarios.md, the scenario table).
    for (name, rms, max) in [
        ("hold_underwater", 0.010, 0.030),
        ("hold_below_waves", 0.15, 0.40),
        ("hold_shallow", 0.045, 0.17),
        ("hold_deep", 0.008, 0.020),
        ("hold_air", 0.004, 0.008),
        ("step_underwater", 0.010, 0.030),
        ("step_air", 0.005, 0.010),
        ("dive", 0.010, 0.045),
        ("climb_to_hover", 0.010, 0.040),
        ("circle_feed_forward", 0.06, 0.2),
    ] {
        let x = p(name);
        assert!(
            x.rms <= rms && x.max <= max,
            "{name}: rms {:.4} (bound {rms}), max {:.4} (bound {max})",
            x.rms,
            x.max
        );
    }
    // Steps, the dive and the climb arrive.
    for name in ["step_underwater", "step_air", "dive", "climb_to_hover"] {
        assert!(p(name).end < 0.05, "{name} ends {:.3} m off", p(name).end);
    }
    // The ranking of the paper holds for every scenario but the hold just below the wave troughs
    // (where the wave loads exceed what 60° of tilt can give and the vehicle rides the orbits).
    for name in SCENARIOS
        .iter()
        .map(|s| s.name)
        .filter(|&n| n != "hold_below_waves")
    {
        let [a, b, c] = ALGORITHMS.map(|alg| get(name, alg).rms);
        assert!(a < b && b < c, "{name}: ranking {a:.4} {b:.4} {c:.4}");
    }
    // Feed-forward of a guided path: the error is far smaller with it.
    let (ff, no_ff) = (p("circle_feed_forward"), p("circle_no_feed_forward"));
    assert!(ff.rms < 0.2 * no_ff.rms, "{} vs {}", ff.rms, no_ff.rms);
}

#[test]
fn an_external_spiral_with_feed_forward_tracks_as_trajectory_1_does() {
    let spec = find("spiral_external").expect("scenario");
    let external = metrics(spec, &run(spec, Algorithm::Proposed, &Gains::default()));
    let internal = run_case(Case::Spiral, Algorithm::Proposed, 0.002, 0.001);
    let tail: Vec<_> = internal.iter().filter(|s| s.t >= spec.settle).collect();
    let rms = (tail.iter().map(|s| s.cmd.e.norm_squared()).sum::<f64>() / tail.len() as f64).sqrt();
    println!(
        "spiral: external {:.5} m, trajectory 1 {rms:.5} m",
        external.rms
    );
    assert!(external.rms <= 1.05 * rms, "{} vs {rms}", external.rms);
}

/// In calm water (no current, waves, uncertainty or wind) the proposed controller comes to rest on
/// the points underwater and after the step: the transient from the start must not leave a limit
/// cycle behind (before the adaptive gain's leak it left one of 1.4 cm RMS at 3 and
/// 20 m depth and after the step).
#[test]
fn in_calm_water_the_holds_come_to_rest() {
    let mut calm = dynamics::Params::default();
    calm.switches.current = false;
    calm.switches.waves = false;
    calm.switches.uncertainty = false;
    calm.switches.wind = false;
    for name in [
        "hold_underwater",
        "hold_shallow",
        "hold_deep",
        "step_underwater",
    ] {
        let spec = find(name).expect("scenario");
        let samples = run_in(spec, Algorithm::Proposed, &Gains::default(), calm.clone());
        let x = metrics(spec, &samples);
        println!(
            "calm {name}: rms {:.5} m, max {:.5} m, end {:.5} m",
            x.rms, x.max, x.end
        );
        assert!(
            x.rms < 0.001 && x.max < 0.005 && x.end < 0.001,
            "{name}: {x:?}"
        );
    }
}

/// The guided circles start on their path, at rest, so that the comparison of feed-forward
/// against none is not one of two start-up transients; both circles are the same path.
#[test]
fn the_circles_start_on_their_path() {
    let circles: Vec<&Spec> = SCENARIOS
        .iter()
        .filter(|s| matches!(s.reference, control::scenarios::Path::Circle { .. }))
        .collect();
    assert_eq!(circles.len(), 2);
    for s in &circles {
        let start = s.reference.at(0.0).p;
        assert_eq!([start.x, start.y, start.z], s.p0, "{}", s.name);
        assert!(s.p0[2] < -1.0, "{} is a path underwater", s.name);
    }
    let [a, b] = [circles[0], circles[1]];
    assert_eq!((a.p0, a.stop, a.settle), (b.p0, b.stop, b.settle));
}
