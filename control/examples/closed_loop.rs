//! The closed loop without FMI (control + dynamics crates called directly), as CSV on stdout:
//! `closed_loop CASE ALGORITHM [STEP]`, CASE 1 (spiral) or 2 (vertical), ALGORITHM 1, 2 or 3.
//! With `--summary` only the RMS errors and the wall time are printed.
#![allow(missing_docs)]

use control::Algorithm;
use control::sim::{Case, run};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let summary = args.iter().any(|a| a == "--summary");
    let pos: Vec<&String> = args.iter().filter(|a| !a.starts_with("--")).collect();
    let fail = |m: &str| -> ! {
        eprintln!(
            "closed_loop: {m}\nusage: closed_loop CASE(1|2) ALGORITHM(1|2|3) [STEP] [--summary]"
        );
        std::process::exit(2)
    };
    let case = match pos.first().map(|s| s.as_str()) {
        Some("1") => Case::Spiral,
        Some("2") => Case::Vertical,
        _ => fail("CASE must be 1 or 2"),
    };
    let algorithm = pos
        .get(1)
        .and_then(|s| s.parse().ok())
        .and_then(Algorithm::from_code)
        .unwrap_or_else(|| fail("ALGORITHM must be 1, 2 or 3"));
    let step: f64 = match pos.get(2) {
        Some(s) => s.parse().unwrap_or_else(|_| fail("STEP must be a number")),
        None => 0.002,
    };
    let t0 = std::time::Instant::now();
    let samples = run(case, algorithm, step, 1e-3);
    let wall = t0.elapsed().as_secs_f64();
    if summary {
        let tail: Vec<_> = samples.iter().filter(|s| s.t > 5.0).collect();
        let rms: Vec<f64> = (0..3)
            .map(|i| {
                (tail.iter().map(|s| s.cmd.e[i].powi(2)).sum::<f64>() / tail.len() as f64).sqrt()
            })
            .collect();
        println!(
            "{case:?} {algorithm:?}: RMS after 5 s {rms:?} m; {} samples in {wall:.4} s",
            samples.len()
        );
        return;
    }
    println!("time,x,y,z,q0,q1,q2,q3,thrust,torque_x,torque_y,torque_z,e_x,e_y,e_z");
    for s in &samples {
        let (p, q, c) = (s.state.p, s.state.q, s.cmd);
        println!(
            "{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e}",
            s.t,
            p.x,
            p.y,
            p.z,
            q[0],
            q[1],
            q[2],
            q[3],
            c.thrust,
            c.torque.x,
            c.torque.y,
            c.torque.z,
            c.e.x,
            c.e.y,
            c.e.z
        );
    }
}
