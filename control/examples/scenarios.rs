//! The scenarios of `control::scenarios`, FMI-free:
//!
//! - `scenarios [NAME ...]`: run them with the three algorithms and print what each shows;
//! - `scenarios --paper`: the RMS errors of the paper's two cases (trajectories 1 and 2);
//! - `scenarios --list`: the scenarios as JSON lines (the FMU tests build the same references);
//! - `scenarios --csv NAME ...`: write the proposed controller's run of NAME to `NAME.csv`.
//!
//! Tuning aids: `HAUV_GAINS="att_kq=40,kp_w=3,..."` overrides gains (names below) and
//! `HAUV_OFF="waves,current,uncertainty,wind"` switches environment terms of the plant off.

use control::scenarios::{SCENARIOS, metrics, run_in};
use control::{Algorithm, Gains};

fn fail(message: &str) -> ! {
    eprintln!("scenarios: {message}");
    std::process::exit(2)
}

fn main() {
    let mut names: Vec<String> = std::env::args().skip(1).collect();
    let mut gains = Gains::default();
    // Tuning aids: HAUV_GAINS="att_kq=10,att_kw=25,..." overrides the defaults.
    if let Ok(list) = std::env::var("HAUV_GAINS") {
        for kv in list.split(',').filter(|s| !s.is_empty()) {
            let (k, v) = kv
                .split_once('=')
                .unwrap_or_else(|| fail(&format!("HAUV_GAINS: `{kv}` is not NAME=VALUE")));
            let x: f64 = v
                .parse()
                .unwrap_or_else(|_| fail(&format!("HAUV_GAINS: `{v}` is not a number")));
            let g = &mut gains;
            match k {
                "att_kq" => g.attitude_filter.k_q = x,
                "att_kw" => g.attitude_filter.k_w = x,
                "att_rate_w" => g.attitude_filter.rate_max[0] = x,
                "att_acc_w" => g.attitude_filter.accel_max[0] = x,
                "att_rate_a" => g.attitude_filter.rate_max[1] = x,
                "att_acc_a" => g.attitude_filter.accel_max[1] = x,
                "att_on" => g.attitude_filter.enabled = x != 0.0,
                "att_braking" => g.attitude_filter.braking = x != 0.0,
                "tilt" => g.tilt_max = x.to_radians(),
                "tilt_w" => g.tilt_max_water = x.to_radians(),
                "kp_w" => g.water_attitude_gain[0] = x,
                "kd_w" => g.water_attitude_gain[1] = x,
                "l1q" => g.l1q = x,
                "capture" => g.shaper.capture = x,
                "kz" => g.k[2] = x,
                "lamz" => g.lambda[2] = x,
                "beta0_z" => g.beta0[2] = x,
                "l2q" => g.l2q = x,
                "uz_min" => g.uz_min = x,
                "ref_bw" => g.shaper.bandwidth = x,
                "ref_v_w" => g.shaper.speed_max[0] = x,
                "ref_a_w" => g.shaper.accel_max[0] = x,
                "l1" => g.l1 = x,
                "eta_max" => g.eta_max = x,
                "rho0" => g.rho0 = x,
                "leak_lag" => g.rho_leak_lag = x.to_radians(),
                "sigma" => g.sigma = x,
                "gamma_rho" => g.gamma_rho = x,
                "eps_b" => g.eps_b = x,
                "k" => g.k = [x, x, g.k[2]],
                "lam" => g.lambda = [x, x, g.lambda[2]],
                "beta0" => g.beta0 = [x; 3],
                "e0" => g.e0 = x,
                "l2" => g.l2 = x,
                "kpx" => {
                    g.kp0[0] = x;
                    g.kp0[1] = x
                }
                "kdx" => {
                    g.kd[0] = x;
                    g.kd[1] = x
                }
                "tau_f" => g.tau_f = x,
                _ => fail(&format!("HAUV_GAINS: unknown gain `{k}`")),
            }
        }
    }
    // HAUV_OFF="waves,current,uncertainty,wind" switches environment terms of the plant off.
    let mut plant = dynamics::Params::default();
    for off in std::env::var("HAUV_OFF").unwrap_or_default().split(',') {
        match off {
            "waves" => plant.switches.waves = false,
            "current" => plant.switches.current = false,
            "uncertainty" => plant.switches.uncertainty = false,
            "wind" => plant.switches.wind = false,
            "" => {}
            _ => fail(&format!("HAUV_OFF: unknown environment term `{off}`")),
        }
    }
    // `--list`: the scenarios as JSON, one per line (the FMU tests build the same references).
    if names.first().map(String::as_str) == Some("--list") {
        use control::scenarios::Path;
        for sc in SCENARIOS {
            let reference = match sc.reference {
                Path::Hold(p) => format!(r#"{{"kind": "hold", "p": {p:?}}}"#),
                Path::Step { from, to, at } => {
                    format!(r#"{{"kind": "step", "from": {from:?}, "to": {to:?}, "at": {at:?}}}"#)
                }
                Path::Circle {
                    centre,
                    radius,
                    period,
                    feed_forward,
                } => format!(
                    r#"{{"kind": "circle", "centre": {centre:?}, "radius": {radius:?}, "period": {period:?}, "feed_forward": {feed_forward}}}"#
                ),
                Path::Spiral => r#"{"kind": "spiral"}"#.to_string(),
            };
            println!(
                r#"{{"name": "{}", "p0": {:?}, "stop": {:?}, "settle": {:?}, "reference": {reference}}}"#,
                sc.name, sc.p0, sc.stop, sc.settle
            );
        }
        return;
    }
    // `--paper`: RMS error after 5 s of the paper's two cases (trajectories 1 and 2).
    if names.first().map(String::as_str) == Some("--paper") {
        use control::sim::{Case, Scenario, simulate};
        for case in [Case::Spiral, Case::Vertical] {
            for alg in Algorithm::ALL {
                let mut sc = Scenario::case(case, alg);
                sc.gains = gains.clone();
                let s = simulate(&sc, 0.002, 0.001);
                let tail: Vec<_> = s.iter().filter(|x| x.t > 5.0).collect();
                let rms = |i: usize| {
                    (tail.iter().map(|x| x.cmd.e[i].powi(2)).sum::<f64>() / tail.len() as f64)
                        .sqrt()
                };
                let sat = s.iter().filter(|x| x.t >= 1.0 && x.cmd.saturated).count() as f64 * 0.002;
                let tilt = s
                    .iter()
                    .map(|x| {
                        let q = x.state.q;
                        (1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]))
                            .clamp(-1.0, 1.0)
                            .acos()
                            .to_degrees()
                    })
                    .fold(0.0, f64::max);
                println!(
                    "{case:?} {alg:?}: RMS after 5 s {:.2} {:.2} {:.2} mm, saturated after 1 s {sat:.3} s, tilt max {tilt:.1} deg",
                    1e3 * rms(0),
                    1e3 * rms(1),
                    1e3 * rms(2)
                );
            }
        }
        return;
    }
    // `--csv NAME`: write the proposed controller's run of NAME to NAME.csv (for plots).
    if names.first().map(String::as_str) == Some("--csv") {
        for name in names.split_off(1) {
            let spec = control::scenarios::find(&name)
                .unwrap_or_else(|| fail(&format!("no scenario named `{name}`")));
            let mut out = String::from(
                "t,x,y,z,xr,yr,zr,xd,yd,zd,tilt,thrust,tx,ty,tz,roll_d,pitch_d,sat,lim,wx,wy,ux,uy,uz,dpx,dpy,dpz,rx,ry,rz\n",
            );
            for s in run_in(spec, Algorithm::Proposed, &gains, plant.clone()) {
                let r = spec.reference.at(s.t).p;
                let q = s.state.q;
                let ct = 1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]);
                out += &format!(
                    "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                    s.t,
                    s.state.p.x,
                    s.state.p.y,
                    s.state.p.z,
                    r.x,
                    r.y,
                    r.z,
                    s.cmd.p_des.x,
                    s.cmd.p_des.y,
                    s.cmd.p_des.z,
                    ct.clamp(-1.0, 1.0).acos().to_degrees(),
                    s.cmd.thrust,
                    s.cmd.torque.x,
                    s.cmd.torque.y,
                    s.cmd.torque.z,
                    s.cmd.euler_des.x.to_degrees(),
                    s.cmd.euler_des.y.to_degrees(),
                    s.cmd.saturated as u8,
                    s.cmd.force_limited as u8,
                    s.state.w.x,
                    s.state.w.y,
                    s.cmd.u_virtual.x,
                    s.cmd.u_virtual.y,
                    s.cmd.u_virtual.z,
                    s.cmd.d_hat_p.x,
                    s.cmd.d_hat_p.y,
                    s.cmd.d_hat_p.z,
                    s.cmd.rho_hat.x,
                    s.cmd.rho_hat.y,
                    s.cmd.rho_hat.z
                );
            }
            if let Err(e) = std::fs::write(format!("{name}.csv"), out) {
                fail(&format!("cannot write {name}.csv: {e}"));
            }
        }
        return;
    }
    if let Some(n) = names.iter().find(|n| control::scenarios::find(n).is_none()) {
        fail(&format!("no scenario named `{n}` (see --list)"));
    }
    println!(
        "{:<24} {:<10} {:>9} {:>9} {:>9} {:>8} {:>8} {:>8} {:>8}",
        "scenario",
        "algorithm",
        "rms [m]",
        "max [m]",
        "end [m]",
        "tilt[deg]",
        "sat [s]",
        "lim [s]",
        "sat1 [s]"
    );
    for spec in SCENARIOS
        .iter()
        .filter(|s| names.is_empty() || names.iter().any(|n| n == s.name))
    {
        for alg in Algorithm::ALL {
            let m = metrics(spec, &run_in(spec, alg, &gains, plant.clone()));
            println!(
                "{:<24} {:<10} {:>9.4} {:>9.4} {:>9.4} {:>8.1} {:>8.3} {:>8.3} {:>8.3}{}",
                spec.name,
                alg.code(),
                m.rms,
                m.max,
                m.end,
                m.tilt_max.to_degrees(),
                m.saturated_after_1s,
                m.force_limited_after_1s,
                m.longest_saturation,
                if m.finite { "" } else { "  NOT FINITE" }
            );
        }
    }
}
