//! What opening FMUs costs, per FMU given: `Fmu::open` (unpack, read the description, load the
//! binary), the process's first `fmi2Instantiate` of it (which computes the model's GUID once per
//! process to check the one given) and a second one, and `fmi2FreeInstance`. Run it in fresh
//! processes to see the first-instantiation cost each time:
//! `cargo run --release -p cosim --example open_timing -- out/HauvPlant.fmu out/HauvController.fmu`
#![allow(missing_docs)]

use cosim::{Fmu, Instance};
use std::time::Instant;

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

fn main() -> Result<(), cosim::Error> {
    let paths: Vec<String> = std::env::args().skip(1).collect();
    if paths.is_empty() {
        eprintln!("usage: open_timing FMU...");
        std::process::exit(2);
    }
    let all = Instant::now();
    for path in &paths {
        let t = Instant::now();
        let fmu = Fmu::open(std::path::Path::new(path))?;
        let open = ms(t);
        let t = Instant::now();
        let first = Instance::new(fmu.clone(), "first", None)?;
        let inst1 = ms(t);
        let t = Instant::now();
        let second = Instance::new(fmu.clone(), "second", None)?;
        let inst2 = ms(t);
        let t = Instant::now();
        drop((first, second));
        let free = ms(t);
        println!(
            "{path}: open {open:.2} ms, first instantiate {inst1:.3} ms, second {inst2:.3} ms, \
             free both {free:.3} ms"
        );
    }
    println!("all: {:.2} ms", ms(all));
    Ok(())
}
