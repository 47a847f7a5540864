//! An independent Rust importer (rust-fmi's `fmi` crate) loads and steps both packaged FMUs in the
//! Gauss–Seidel loop (controller first) and must give exactly what this master gives. Linux only
//! (see the dev-dependency in Cargo.toml).
#![cfg(target_os = "linux")]
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

use cosim::{RunOptions, System, open_fmus, plan};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use std::path::Path;

const MEASURED: [&str; 13] = [
    "x", "y", "z", "vx", "vy", "vz", "q0", "q1", "q2", "q3", "wx", "wy", "wz",
];
const COMMANDS: [&str; 4] = ["thrust", "torque_x", "torque_y", "torque_z"];

fn vrs(fmu: &Path, names: &[&str]) -> Vec<u32> {
    let f = cosim::Fmu::open(fmu).unwrap();
    names
        .iter()
        .map(|n| f.md.variable(n).unwrap().1.value_reference)
        .collect()
}

#[test]
fn rust_fmi_agrees_with_the_master() {
    let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("../out");
    let (pp, cp) = (out.join("HauvPlant.fmu"), out.join("HauvController.fmu"));
    assert!(pp.is_file() && cp.is_file(), "run build-fmu first");
    let steps = 1500; // 3 s at 2 ms: through the initial transient

    // The master.
    let sys = System::from_toml(
        &format!(
            r#"stop = {}
step = 0.002
record = ["plant.x", "plant.y", "plant.z", "plant.q0", "controller.thrust", "controller.torque_y"]
[[instance]]
name = "controller"
fmu = "HauvController.fmu"
[[instance]]
name = "plant"
fmu = "HauvPlant.fmu"
[[connection]]
from = "plant"
to = "controller"
variables = {MEASURED:?}
[[connection]]
from = "controller"
to = "plant"
variables = {COMMANDS:?}
"#,
            steps as f64 * 0.002
        ),
        &out,
    )
    .unwrap();
    let fmus = open_fmus(&sys).unwrap();
    let mut p = plan(&sys, &fmus).unwrap();
    let mut csv = Vec::new();
    let o = p.run(Some(&mut csv), &RunOptions::default()).unwrap();
    assert!(o.error.is_none());
    let ours: Vec<Vec<f64>> = String::from_utf8(csv)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();

    // rust-fmi.
    let plant_imp: Fmi2Import = fmi::import::from_path(&pp).unwrap();
    let ctrl_imp: Fmi2Import = fmi::import::from_path(&cp).unwrap();
    let mut plant = plant_imp.instantiate_cs("plant", false, false).unwrap();
    let mut ctrl = ctrl_imp.instantiate_cs("controller", false, false).unwrap();
    let (mp, mc) = (vrs(&pp, &MEASURED), vrs(&cp, &MEASURED));
    let (cc, cpv) = (vrs(&cp, &COMMANDS), vrs(&pp, &COMMANDS));
    let rec_p = vrs(&pp, &["x", "y", "z", "q0"]);
    let rec_c = vrs(&cp, &["thrust", "torque_y"]);
    let stop = Some(steps as f64 * 0.002);
    plant.setup_experiment(None, 0.0, stop).unwrap();
    ctrl.setup_experiment(None, 0.0, stop).unwrap();
    plant.enter_initialization_mode().unwrap();
    ctrl.enter_initialization_mode().unwrap();
    let mut m = vec![0.0; 13];
    let mut c = vec![0.0; 4];
    plant.get_real(&mp, &mut m).unwrap();
    ctrl.set_real(&mc, &m).unwrap();
    ctrl.get_real(&cc, &mut c).unwrap();
    plant.set_real(&cpv, &c).unwrap();
    plant.exit_initialization_mode().unwrap();
    ctrl.exit_initialization_mode().unwrap();
    let mut worst = 0.0f64;
    let mut row = |plant: &mut fmi::fmi2::instance::InstanceCS,
                   ctrl: &mut fmi::fmi2::instance::InstanceCS,
                   k: usize| {
        let mut a = vec![0.0; 4];
        let mut b = vec![0.0; 2];
        plant.get_real(&rec_p, &mut a).unwrap();
        ctrl.get_real(&rec_c, &mut b).unwrap();
        let theirs: Vec<f64> = a.into_iter().chain(b).collect();
        for (x, y) in theirs.iter().zip(&ours[k][1..]) {
            worst = worst.max((x - y).abs());
        }
    };
    row(&mut plant, &mut ctrl, 0);
    for k in 0..steps {
        let t = (k as i64 * 2_000_000) as f64 / 1e9;
        let h = ((k as i64 + 1) * 2_000_000) as f64 / 1e9 - t;
        plant.get_real(&mp, &mut m).unwrap();
        ctrl.set_real(&mc, &m).unwrap();
        ctrl.do_step(t, h, true).unwrap();
        ctrl.get_real(&cc, &mut c).unwrap();
        plant.set_real(&cpv, &c).unwrap();
        plant.do_step(t, h, true).unwrap();
        row(&mut plant, &mut ctrl, k + 1);
    }
    println!(
        "rust-fmi against cosim over {} rows: max difference {worst:e}",
        steps + 1
    );
    assert_eq!(worst, 0.0);
}
