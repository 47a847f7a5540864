//! Time of one fmi2DoStep through the C ABI: the layer's test FMU (Oscillator) with one RK4 sub-step
//! per call, so nearly all of the time is the export layer (checks, catch_unwind, state table).
//! `cargo run --release -p cosim --example dostep_timing -- out/Oscillator.fmu`
#![allow(missing_docs)]

use cosim::{Fmu, Instance};
use std::time::Instant;

fn main() -> Result<(), cosim::Error> {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "out/Oscillator.fmu".into());
    let fmu = Fmu::open(std::path::Path::new(&path))?;
    let substeps = fmu
        .md
        .model_variables
        .variables
        .iter()
        .find(|v| v.name == "substeps")
        .map(|v| v.value_reference);
    let mut i = Instance::new(fmu.clone(), "timing", None)?;
    i.setup_experiment(None, 0.0, None)?;
    if let Some(vr) = substeps {
        i.set_integer(&[vr], &[1])?;
    }
    i.enter_initialization_mode()?;
    i.exit_initialization_mode()?;
    let n = 2_000_000u64;
    let h = 1e-3;
    let t0 = Instant::now();
    for k in 0..n {
        i.do_step(k as f64 * h, h)?;
    }
    let per = t0.elapsed().as_secs_f64() / n as f64;
    println!("{path}: {n} fmi2DoStep calls, {:.1} ns per call", per * 1e9);
    Ok(())
}
