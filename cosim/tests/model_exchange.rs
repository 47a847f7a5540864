//! The master integrating Model Exchange instances (CVODE): the C test FMUs of `test-fmus` that
//! are Model Exchange only (a bouncing ball with a state event, a time event, a stiff linear
//! system with directional derivatives), each checked against its analytic solution, and the
//! refusals of a system that asks for what an FMU does not offer.
#![cfg(all(target_os = "linux", feature = "me"))]
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

use cosim::me::SolverStats;
use cosim::{Error, Outcome, RunOptions, System, open_fmus, plan};
use std::path::Path;

mod support;

use support::Rows;

fn fmus() -> &'static Path {
    support::fmus("model-exchange-fmus")
}

fn try_run(text: &str) -> Result<(Outcome, Rows), Error> {
    let sys = System::from_toml(text, fmus())?;
    let fmus = open_fmus(&sys)?;
    let mut p = plan(&sys, &fmus)?;
    let mut rows = Rows::default();
    let o = p.run_with(&mut [&mut rows], &RunOptions::default())?;
    Ok((o, rows))
}

fn run(text: &str) -> (Outcome, Rows, SolverStats) {
    let (o, rows) = try_run(text).unwrap();
    assert!(o.error.is_none(), "{:?}", o.error);
    let stats = o.solvers.first().expect("one ME instance").1;
    (o, rows, stats)
}

fn one(fmu: &str, stop: f64, step: f64, solver: &str) -> String {
    format!(
        "stop = {stop}\nstep = {step}\n[[instance]]\nname = \"m\"\nfmu = \"{fmu}.fmu\"\n\
         interface = \"me\"\nsolver = {{ {solver} }}\n"
    )
}

/// The analytic bounce times of a ball dropped from h0 with restitution e under g.
fn bounce_times(h0: f64, g: f64, e: f64, n: usize) -> Vec<f64> {
    let mut t = (2.0 * h0 / g).sqrt();
    let mut v = (2.0 * g * h0).sqrt();
    let mut out = vec![t];
    for _ in 1..n {
        v *= e;
        t += 2.0 * v / g;
        out.push(t);
    }
    out
}

#[test]
fn the_bouncing_ball_bounces_at_the_analytic_times_over_ten_bounces() {
    let expected = bounce_times(1.0, 9.81, 0.7, 10);
    for method in ["bdf", "adams"] {
        // 2.48 s: after the tenth bounce (2.4735 s), before the eleventh (2.499 s).
        let (o, rows, stats) = run(&one(
            "BouncingBall",
            2.48,
            0.01,
            &format!("method = \"{method}\", rtol = 1e-8, atol = 1e-10"),
        ));
        assert_eq!(o.time, 2.48);
        let mut seen: Vec<f64> = rows.column("m.last_bounce");
        seen.dedup();
        let bounces: Vec<f64> = seen.into_iter().filter(|t| *t >= 0.0).collect();
        assert_eq!(bounces.len(), 10, "{method}: {bounces:?}");
        for (k, (got, want)) in bounces.iter().zip(&expected).enumerate() {
            assert!(
                (got - want).abs() < 1e-6,
                "{method}: bounce {} at {got}, analytic {want}",
                k + 1
            );
        }
        assert_eq!(*rows.column("m.bounces").last().unwrap(), 10.0);
        assert_eq!(stats.state_events, 10, "{method}: {stats:?}");
        // The ball never goes below the floor by more than the root finding's tolerance.
        assert!(rows.column("m.h").iter().all(|h| *h > -1e-6));
    }
}

#[test]
fn a_time_event_inside_a_step_is_hit_exactly() {
    // A step of 0.03 s does not divide 0.5 s: the event falls inside the 17th step.
    let (_, rows, stats) = run(&one("Timer", 1.0, 0.03, "rtol = 1e-8"));
    let switched = *rows.column("m.switched_at").last().unwrap();
    assert_eq!(
        switched, 0.5,
        "the switch at the announced time, to the bit"
    );
    assert_eq!(stats.time_events, 1, "{stats:?}");
    // x rises to 0.5 at t = 0.5 and falls back to 0 at t = 1.
    let x = rows.column("m.x");
    assert!(x.last().unwrap().abs() < 1e-12, "{:?}", x.last());
    let peak = x.iter().cloned().fold(f64::MIN, f64::max);
    assert!(peak <= 0.5 + 1e-12 && peak > 0.48, "{peak}");
}

#[test]
fn a_discrete_input_is_set_in_event_mode_and_takes_effect_from_its_step() {
    // sign jumps from 1 to -1 at t = 0.2; with steps of 0.03 s it is set at the start of the step
    // at 0.21 s. The Timer refuses a discrete input in continuous-time mode and continuous states
    // outside it, so the run passing is the master keeping to the modes.
    let dir = tempfile::tempdir().unwrap();
    let table = dir.path().join("sign.csv");
    std::fs::write(&table, "time,m.sign\n0,1\n0.2,-1\n").unwrap();
    let text = format!(
        "{}[[input]]\nfile = \"{}\"\n",
        one("Timer", 1.0, 0.03, "rtol = 1e-10, atol = 1e-12"),
        table.display()
    );
    let (_, rows, stats) = run(&text);
    let x = rows.column("m.x");
    // x = t up to 0.21, then falls at -1 to 0.5 (to -0.08), then rises at +1 (sign -1 times -1).
    let want = 0.21 - (0.5 - 0.21) + 0.5;
    assert!(
        (x.last().unwrap() - want).abs() < 1e-9,
        "{:?} against {want}",
        x.last()
    );
    assert_eq!(*rows.column("m.switched_at").last().unwrap(), 0.5);
    assert_eq!(stats.time_events, 1, "{stats:?}");
}

#[test]
fn the_stiff_system_takes_bounded_steps_with_bdf_and_about_k_per_second_with_adams() {
    let (_, rows, bdf) = run(&one("Stiff", 1.0, 0.01, "method = \"bdf\""));
    let (_, _, adams) = run(&one("Stiff", 1.0, 0.01, "method = \"adams\""));
    // Eigenvalues -1 and -1e5: an explicit-type method is held to steps of about 1e-5 s.
    assert!(bdf.steps < 1_000, "{bdf:?}");
    assert!(adams.steps > 50_000, "{adams:?}");
    // The analytic solution from x1 = x2 = 1: x1 = e^-t, x2 = k/(k-1) e^-t - 1/(k-1) e^-kt.
    let k: f64 = 1e5;
    let t: f64 = 1.0;
    let x1 = (-t).exp();
    let x2 = k / (k - 1.0) * (-t).exp() - 1.0 / (k - 1.0) * (-k * t).exp();
    let got = (
        *rows.column("m.x1").last().unwrap(),
        *rows.column("m.x2").last().unwrap(),
    );
    assert!(
        (got.0 - x1).abs() < 1e-5 && (got.1 - x2).abs() < 1e-5,
        "{got:?} against {x1}, {x2}"
    );
}

#[test]
fn bdfs_jacobian_comes_from_directional_derivatives_or_difference_quotients() {
    let (_, dd_rows, dd) = run(&one("Stiff", 1.0, 0.01, "jacobian = \"directional\""));
    let (_, fd_rows, fd) = run(&one(
        "Stiff",
        1.0,
        0.01,
        "jacobian = \"finite-differences\"",
    ));
    let (_, _, auto) = run(&one("Stiff", 1.0, 0.01, ""));
    assert!(
        dd.jacobians > 0 && dd.directional_derivatives == 2 * dd.jacobians,
        "{dd:?}"
    );
    assert_eq!(dd.rhs_for_jacobian, 0, "{dd:?}");
    assert!(
        fd.jacobians > 0 && fd.directional_derivatives == 0,
        "{fd:?}"
    );
    assert!(fd.rhs_for_jacobian >= fd.jacobians, "{fd:?}");
    // The FMU provides them, so the default takes the directional derivatives.
    assert_eq!(auto, dd);
    // The linear system's Jacobian is exact either way to round-off: the same runs.
    for name in ["m.x1", "m.x2"] {
        let a = dd_rows.column(name);
        let b = fd_rows.column(name);
        let worst = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-9, "{name}: {worst}");
    }
}

#[test]
fn a_discarded_derivative_makes_cvode_retry_with_a_smaller_step() {
    // Steps of 0.5 s let BDF grow its steps; with reach = 0.01 the FMU discards any derivative more
    // than 0.01 s past the last completed step, so CVODE must retry shorter ones (recoverable).
    let free = one("Stiff", 1.0, 0.5, "rtol = 1e-8");
    let held = format!("{free}parameters = {{ reach = 0.01 }}\n");
    let (_, _, loose) = run(&free);
    let (o, rows, tight) = run(&held);
    assert!(o.error.is_none(), "{:?}", o.error);
    let x1 = *rows.column("m.x1").last().unwrap();
    assert!((x1 - (-1.0f64).exp()).abs() < 1e-6, "{x1}");
    assert!(
        tight.rejected > loose.rejected,
        "{tight:?} against {loose:?}"
    );
    // At most reach per step after the start: at least 100 steps over 1 s.
    assert!(
        tight.steps >= 100 && tight.steps > loose.steps,
        "{tight:?} against {loose:?}"
    );
}

#[test]
fn an_me_only_fmu_runs_as_model_exchange_without_being_asked() {
    let text = "stop = 1.0\nstep = 0.1\n[[instance]]\nname = \"m\"\nfmu = \"Timer.fmu\"\n";
    let (o, _) = try_run(text).unwrap();
    assert!(o.error.is_none(), "{:?}", o.error);
    assert_eq!(o.solvers.len(), 1);
}

#[test]
fn what_an_fmu_does_not_offer_is_refused_with_the_reason() {
    let cs = "stop = 1.0\nstep = 0.1\n[[instance]]\nname = \"m\"\nfmu = \"Timer.fmu\"\n\
              interface = \"cs\"\n";
    let e = try_run(cs).err().expect("refused").to_string();
    assert!(
        e.contains("declares no CoSimulation") && e.contains("ModelExchange"),
        "{e}"
    );
    let me = "stop = 1.0\nstep = 0.1\n[[instance]]\nname = \"m\"\nfmu = \"Counter.fmu\"\n\
              interface = \"me\"\n";
    let e = try_run(me).err().expect("refused").to_string();
    assert!(e.contains("declares no ModelExchange"), "{e}");
    let method = one("Timer", 1.0, 0.1, "method = \"rk4\"");
    let e = try_run(&method).err().expect("refused").to_string();
    assert!(
        e.contains("\"rk4\"") && e.contains("bdf") && e.contains("adams"),
        "{e}"
    );
    let dd = one("Timer", 1.0, 0.1, "jacobian = \"directional\"");
    let e = try_run(&dd).err().expect("refused").to_string();
    assert!(
        e.contains("does not provide directional derivatives"),
        "{e}"
    );
    let tol = one("Timer", 1.0, 0.1, "rtol = -1");
    let e = try_run(&tol).err().expect("refused").to_string();
    assert!(e.contains("rtol"), "{e}");
    let kind = "stop = 1.0\nstep = 0.1\n[[instance]]\nname = \"m\"\nfmu = \"Timer.fmu\"\n\
                interface = \"model-exchange\"\n";
    let e = try_run(kind).err().expect("refused").to_string();
    assert!(e.contains("not one of: cs"), "{e}");
}

#[test]
fn a_model_exchange_instance_counts_its_solver_work_in_the_outcome() {
    let (o, _, stats) = run(&one("BouncingBall", 1.0, 0.1, "rtol = 1e-6"));
    assert_eq!(o.solvers[0].0, "m");
    assert!(stats.steps > 0 && stats.rhs >= stats.steps, "{stats:?}");
    assert!(stats.summary().contains("state"), "{}", stats.summary());
    // The bouncing ball asks for fmi2CompletedIntegratorStep (its flag is not set); it never
    // asks for an event there.
    assert_eq!(stats.step_events, 0);
}
