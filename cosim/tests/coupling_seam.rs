//! The coupling seam: an FMU and an in-process Rust model in one run, and a scheme added as one
//! file. Needs the packaged Oscillator and HAUV FMUs in `out/` (made by
//! `cargo run --release -p build-fmu -- --out out fmi2-test-fmu fmu-plant fmu-controller`, which
//! the test command runs first).
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

use cosim::coupling::{Coupling, Transfer};
use cosim::execution::{Recorder, drive};
use cosim::time::Grid;
use cosim::{
    Error, Fmu, InProcess, Instance, Observer, RunOptions, Slave, System, open_fmus, plan,
};
use model_description::BaseType;
use std::cell::RefCell;
use std::path::{Path, PathBuf};
use std::rc::Rc;

fn packaged(id: &str) -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../out/{id}.fmu"));
    assert!(
        p.is_file(),
        "{} is missing: run build-fmu first (scripts/test.sh does)",
        p.display()
    );
    p
}

/// Every row it is given.
#[derive(Default)]
struct Rows(Vec<(f64, Vec<f64>)>);

impl Observer for Rows {
    fn row(&mut self, time: f64, values: &[f64]) -> Result<(), Error> {
        self.0.push((time, values.to_vec()));
        Ok(())
    }
}

const KP: f64 = 3.0;

/// The Oscillator's defaults (mass 1, k 4, no damping, x0 1, v0 0, 10 RK4 sub-steps) over one
/// communication step of `h` with the force `f` held: the test's own integration, written from
/// the equation m·ẍ = F − k·x, not taken from the FMU.
fn oscillator_step(x: f64, v: f64, f: f64, h: f64) -> (f64, f64) {
    let a = |x: f64| f - 4.0 * x;
    let dt = h / 10.0;
    let (mut x, mut v) = (x, v);
    for _ in 0..10 {
        let (k1x, k1v) = (v, a(x));
        let (k2x, k2v) = (v + 0.5 * dt * k1v, a(x + 0.5 * dt * k1x));
        let (k3x, k3v) = (v + 0.5 * dt * k2v, a(x + 0.5 * dt * k2x));
        let (k4x, k4v) = (v + dt * k3v, a(x + dt * k3x));
        x += dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    }
    (x, v)
}

/// The Oscillator FMU (slave 0) under a proportional force computed by a Rust model (slave 1,
/// force = −KP·x, from the x it was given, at its step), with `scheme`. Returns the rows
/// (osc.x, osc.force, pd.force) and the x values the Rust model received, one per step.
fn fmu_and_rust(scheme: &str) -> (Vec<(f64, Vec<f64>)>, Vec<f64>) {
    let fmu = Fmu::open(&packaged("Oscillator")).unwrap();
    let vr = |name: &str| {
        fmu.md
            .model_variables
            .variables
            .iter()
            .find(|v| v.name == name)
            .map(|v| v.value_reference)
            .unwrap()
    };
    let (x_vr, force_vr) = (vr("x"), vr("force"));
    let mut osc = Instance::new(fmu.clone(), "osc", None).unwrap();
    osc.setup_experiment(None, 0.0, Some(1.0)).unwrap();
    let seen = Rc::new(RefCell::new(Vec::new()));
    let log = seen.clone();
    let pd = InProcess::new("pd", &["x"], &["force"], move |_, _, x, force| {
        log.borrow_mut().push(x[0]);
        force[0] = -KP * x[0];
    })
    .with_start(&[0.5]);
    let (pd_x, pd_force) = (pd.vr("x").unwrap(), pd.vr("force").unwrap());
    let mut slaves: Vec<Box<dyn Slave>> = vec![Box::new(osc), Box::new(pd)];
    // The Rust model first in the Gauss–Seidel order.
    let mut c = Coupling::named(scheme, vec![1, 0]).unwrap();
    c.transfers = vec![
        Transfer::new(0, 1, BaseType::Real, vec![x_vr], vec![pd_x]),
        Transfer::new(1, 0, BaseType::Real, vec![pd_force], vec![force_vr]),
    ];
    let mut rec = Recorder::new(&[
        (0, x_vr, BaseType::Real),
        (0, force_vr, BaseType::Real),
        (1, pd_force, BaseType::Real),
    ]);
    let mut rows = Rows::default();
    let d = drive(
        &mut slaves,
        &mut c,
        &mut rec,
        Grid::new(0.0, 0.01, 1.0).unwrap(),
        &[],
        &mut [&mut rows],
        None,
    );
    assert!(d.error.is_none(), "{:?}", d.error);
    let seen = seen.borrow().clone();
    (rows.0, seen)
}

/// The expected run: x_n and the force the Oscillator stepped with from t_n, for 100 steps of
/// 0.01 s. `delayed`: the force of step n is the Rust model's output of step n − 1 (its start
/// value 0.5 in step 0), as Jacobi passes it; otherwise that of step n, from x_n (Gauss–Seidel
/// with the Rust model first).
fn expected(delayed: bool) -> (Vec<f64>, Vec<f64>) {
    let grid = Grid::new(0.0, 0.01, 1.0).unwrap();
    let (mut x, mut v) = (1.0, 0.0);
    let mut xs = vec![x];
    let mut forces = Vec::new();
    let mut pending = 0.5;
    for n in 0..100 {
        let f = if delayed { pending } else { -KP * x };
        pending = -KP * x;
        forces.push(f);
        (x, v) = oscillator_step(x, v, f, grid.time(n + 1) - grid.time(n));
        xs.push(x);
    }
    (xs, forces)
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12
}

#[test]
fn an_fmu_and_an_in_process_rust_model_exchange_values_in_one_run() {
    for (scheme, delayed) in [("gauss-seidel", false), ("jacobi", true)] {
        let (rows, seen) = fmu_and_rust(scheme);
        let (xs, forces) = expected(delayed);
        assert_eq!(rows.len(), 101, "{scheme}: a row per point");
        assert_eq!(
            seen.len(),
            100,
            "{scheme}: the Rust model stepped once a step"
        );
        // Row 0 after initialization: x0 and the Rust model's start value passed on.
        assert_eq!(rows[0].1, [1.0, 0.5, 0.5], "{scheme}");
        for n in 0..100 {
            let (t, r) = &rows[n + 1];
            assert!(close(*t, 0.01 * (n + 1) as f64), "{scheme}: t = {t}");
            // FMU -> Rust: the model was given the Oscillator's x at the step's start.
            assert!(
                close(seen[n], xs[n]),
                "{scheme} step {n}: {} vs {}",
                seen[n],
                xs[n]
            );
            // Rust -> FMU: the Oscillator stepped with the expected force and reached x_{n+1}.
            assert!(
                close(r[1], forces[n]),
                "{scheme} step {n}: force {} vs {}",
                r[1],
                forces[n]
            );
            assert!(
                close(r[0], xs[n + 1]),
                "{scheme} step {n}: x {} vs {}",
                r[0],
                xs[n + 1]
            );
            assert!(
                close(r[2], -KP * xs[n]),
                "{scheme} step {n}: the model's output"
            );
        }
    }
    // The two schemes differ here (the test would not tell them apart otherwise).
    assert_ne!(fmu_and_rust("jacobi").0, fmu_and_rust("gauss-seidel").0);
}

/// The HAUV controller and plant of case 1 for 2 s, instances in the order given, with `head`
/// (the algorithm and order lines) on top; the CSV a run writes.
fn hauv_csv(head: &str, plant_first: bool) -> Vec<u8> {
    let controller = format!(
        "[[instance]]\nname = \"controller\"\nfmu = {:?}\nparameters = {{ algorithm = 1, trajectory = 1 }}\n",
        packaged("HauvController")
    );
    let plant = format!(
        "[[instance]]\nname = \"plant\"\nfmu = {:?}\nparameters = {{ x0 = 2.5, y0 = 0.5, z0 = -5.5 }}\n",
        packaged("HauvPlant")
    );
    let (a, b) = if plant_first {
        (plant, controller)
    } else {
        (controller, plant)
    };
    let text = format!(
        "stop = 2.0\nstep = 0.002\n{head}\nrecord = [\"plant.x\", \"plant.z\", \"plant.q1\", \
         \"controller.thrust\", \"controller.torque_y\"]\n{a}{b}\
         [[connection]]\nfrom = \"plant\"\nto = \"controller\"\nvariables = [\"x\", \"y\", \"z\", \
         \"vx\", \"vy\", \"vz\", \"q0\", \"q1\", \"q2\", \"q3\", \"wx\", \"wy\", \"wz\"]\n\
         [[connection]]\nfrom = \"controller\"\nto = \"plant\"\nvariables = [\"thrust\", \
         \"torque_x\", \"torque_y\", \"torque_z\"]\n"
    );
    let sys = System::from_toml(&text, Path::new(".")).unwrap();
    let fmus = open_fmus(&sys).unwrap();
    let mut p = plan(&sys, &fmus).unwrap();
    let mut csv = Vec::new();
    let o = p.run(Some(&mut csv), &RunOptions::default()).unwrap();
    assert!(o.error.is_none(), "{:?}", o.error);
    csv
}

#[test]
fn gauss_seidel_reverse_is_gauss_seidel_with_the_instances_listed_in_reverse() {
    // Declared controller, plant: the reversed scheme steps the plant first, whatever `order`
    // says.
    let reversed = hauv_csv(
        "algorithm = \"gauss-seidel-reverse\"\norder = [\"controller\", \"plant\"]",
        false,
    );
    let listed_in_reverse = hauv_csv(
        "algorithm = \"gauss-seidel\"\norder = [\"plant\", \"controller\"]",
        true,
    );
    assert!(reversed == listed_in_reverse, "the two runs differ");
    // In the declared order the loop gives other numbers: the comparison can fail.
    let forward = hauv_csv(
        "algorithm = \"gauss-seidel\"\norder = [\"controller\", \"plant\"]",
        false,
    );
    assert!(forward != reversed, "the order of the loop does not show");
}
