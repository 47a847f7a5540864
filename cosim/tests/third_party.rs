//! The master against FMUs that behave like other tools' exports (the C FMUs of the `test-fmus`
//! crate, built here with the system's C compiler): discard and terminate, memory callbacks, libm,
//! the tolerance, a step that is not whole nanoseconds, feedthrough of every type under Jacobi in
//! both instance orders, limits and enumerations, String outputs. On Linux: the FMUs are
//! linux64 binaries built by the system's C compiler while the test runs.
#![cfg(target_os = "linux")]
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

use cosim::{Outcome, RunOptions, System, open_fmus, plan};
use std::path::{Path, PathBuf};

mod support;

use support::Rows;

fn fmus() -> &'static Path {
    support::fmus("third-party-fmus")
}

fn system(text: &str) -> System {
    System::from_toml(text, fmus()).unwrap()
}

fn run(sys: &System) -> (Outcome, Rows, Vec<String>) {
    let fmus = open_fmus(sys).unwrap();
    let mut p = plan(sys, &fmus).unwrap();
    let mut rows = Rows::default();
    let o = p
        .run_with(&mut [&mut rows], &RunOptions::default())
        .unwrap();
    (o, rows, p.warnings.clone())
}

const COUNTER: &str = "[[instance]]\nname = \"counter\"\nfmu = \"Counter.fmu\"\n";

#[test]
fn an_fmu_that_ends_the_simulation_ends_the_run_normally_at_its_time() {
    let (o, rows, _) = run(&system(&format!("stop = 1.0\nstep = 0.1\n{COUNTER}")));
    assert!(o.error.is_none(), "{:?}", o.error);
    let e = o.ended.expect("the counter ended the run");
    assert_eq!((e.instance.as_str(), e.time), ("counter", 0.35));
    assert!(e.message.contains("end_time 0.35 reached"), "{}", e.message);
    assert!(e.ahead.is_empty());
    // Rows at 0, 0.1, 0.2, 0.3 and the last one at 0.35, as fmpy records it.
    assert_eq!(rows.times(), [0.0, 0.1, 0.2, 0.3, 0.35]);
    assert_eq!(rows.column("counter.clock"), [0.0, 0.1, 0.2, 0.3, 0.35]);
    assert_eq!(rows.column("counter.count"), [0.0, 1.0, 2.0, 3.0, 3.0]);
    assert_eq!(o.time, 0.35);
    assert_eq!(o.last_row, rows.rows.last().unwrap().1);
}

#[test]
fn a_discard_without_terminated_is_a_failure_with_the_rows_kept() {
    let mut sys = system(&format!("stop = 1.0\nstep = 0.1\n{COUNTER}"));
    sys.set("counter.terminate=false").unwrap();
    let (o, rows, _) = run(&sys);
    let e = o.error.expect("a failure");
    assert_eq!(e.exit_code(), 6);
    let msg = e.to_string();
    assert!(
        msg.contains("fmi2DoStep at t = 0.3 returned fmi2Discard")
            && msg.contains("did not end the simulation"),
        "{msg}"
    );
    assert!(o.ended.is_none());
    assert_eq!(rows.times(), [0.0, 0.1, 0.2, 0.3]);
}

/// Counter and a Feedthrough reading its clock, in either instance order.
fn counter_and_feedthrough(feedthrough_first: bool, algorithm: &str) -> String {
    let f = "[[instance]]\nname = \"f\"\nfmu = \"Feedthrough.fmu\"\n";
    let (a, b) = if feedthrough_first {
        (f, COUNTER)
    } else {
        (COUNTER, f)
    };
    format!(
        "stop = 1.0\nstep = 0.1\nalgorithm = \"{algorithm}\"\nrecord = [\"counter.clock\", \"f.r_out\"]\n{a}{b}\
         [[connection]]\nfrom = \"counter.clock\"\nto = \"f.r_in\"\n"
    )
}

#[test]
fn instances_after_the_ending_one_stop_at_its_time_and_those_before_are_named() {
    let (o, rows, _) = run(&system(&counter_and_feedthrough(false, "jacobi")));
    let e = o.ended.unwrap();
    assert!(e.ahead.is_empty(), "f steps after the counter: to 0.35");
    assert_eq!(rows.times().last(), Some(&0.35));
    // Jacobi: f.r_out shows the counter's clock one step late; at the end it reads the clock at
    // 0.3, set before the last (short) step.
    assert_eq!(rows.column("f.r_out"), [0.0, 0.0, 0.1, 0.2, 0.3]);
    let (o, rows, _) = run(&system(&counter_and_feedthrough(true, "jacobi")));
    let e = o.ended.unwrap();
    assert_eq!(
        e.ahead,
        [("f".to_string(), 0.4)],
        "f had stepped to 0.4 before the counter ended"
    );
    assert!(e.last_row_mixed);
    assert_eq!(rows.times().last(), Some(&0.35));
    assert!(o.error.is_none());
    // Gauss–Seidel: f (after the counter in the order) takes the clock at 0.35.
    let (o, rows, _) = run(&system(&counter_and_feedthrough(false, "gauss-seidel")));
    assert!(o.ended.unwrap().ahead.is_empty());
    assert_eq!(rows.column("f.r_out"), [0.0, 0.1, 0.2, 0.3, 0.35]);
}

const ALLOC: &str = "[[instance]]\nname = \"a\"\nfmu = \"Alloc.fmu\"\n";

#[test]
fn an_fmu_that_needs_memory_callbacks_and_libm_runs_with_its_tolerance() {
    // Alloc refuses to instantiate without allocateMemory/freeMemory, checks calloc semantics,
    // and calls fmax without linking libm; it reports the tolerance it was given.
    let sys = system(&format!(
        "stop = 1.0\nstep = 0.03333333333333333\n{ALLOC}[instance.parameters]\nu = 2.0\n"
    ));
    let (o, rows, _) = run(&sys);
    assert!(o.error.is_none(), "{:?}", o.error);
    assert_eq!(rows.rows.len(), 31);
    assert!(
        rows.column("a.tolerance").iter().all(|&t| t == 1e-5),
        "the DefaultExperiment tolerance is passed"
    );
    // x integrates u = 2; y = fmax(x, floor = 0.1) came from libm.
    let (x, y) = (rows.column("a.x"), rows.column("a.y"));
    assert!((x[30] - 2.0).abs() < 1e-12, "{}", x[30]);
    assert_eq!(y[0], 0.1);
    assert_eq!(y[30], x[30]);
    let mut sys = sys;
    sys.tolerance = Some(1e-3);
    let (_, rows, _) = run(&sys);
    assert_eq!(rows.column("a.tolerance")[0], 1e-3, "an override wins");
}

#[test]
fn a_step_of_a_thirtieth_of_a_second_gives_exact_points_and_a_short_last_step() {
    let (o, rows, _) = run(&system(&format!(
        "stop = 0.5\nstep = 0.03333333333333333\n{ALLOC}"
    )));
    assert!(o.error.is_none(), "{:?}", o.error);
    let t = rows.times();
    // 15 full steps and the point at 0.5 (15 · 0.0333… is 0.49999999999999994, within round-off).
    assert_eq!(t.len(), 16);
    for (n, &tn) in t.iter().enumerate().take(15) {
        assert_eq!(tn, n as f64 * 0.03333333333333333, "n = {n}");
    }
    assert_eq!(t[15], 0.5);
    // A stop between two points: the last step is shorter and ends on it.
    let (o, rows, _) = run(&system(&format!(
        "stop = 0.05\nstep = 0.03333333333333333\n{ALLOC}"
    )));
    assert!(o.error.is_none(), "{:?}", o.error);
    assert_eq!(rows.times(), [0.0, 0.03333333333333333, 0.05]);
}

/// source (Counter, ends past the stop) -> f1 -> f2, two Feedthroughs of every type, with the
/// instances declared in the given order.
fn chain(order: [usize; 3]) -> System {
    let blocks = [
        "[[instance]]\nname = \"src\"\nfmu = \"Counter.fmu\"\n[instance.parameters]\nend_time = 10.0\n",
        "[[instance]]\nname = \"f1\"\nfmu = \"Feedthrough.fmu\"\n[instance.parameters]\ngain = 2.0\ns_in = \"x\"\n",
        "[[instance]]\nname = \"f2\"\nfmu = \"Feedthrough.fmu\"\n[instance.parameters]\nmode = 2\n",
    ];
    let mut text = String::from("stop = 1.0\nstep = 0.1\nalgorithm = \"jacobi\"\n");
    for k in order {
        text.push_str(blocks[k]);
    }
    text.push_str(
        "[[connection]]\nfrom = \"src.clock\"\nto = \"f1.r_in\"\n\
         [[connection]]\nfrom = \"src.count\"\nto = \"f1.i_in\"\n\
         [[connection]]\nfrom = \"f1\"\nto = \"f2\"\nvariables = []\n\
         [[connection]]\nfrom = \"f1.r_out\"\nto = \"f2.r_in\"\n\
         [[connection]]\nfrom = \"f1.i_out\"\nto = \"f2.i_in\"\n\
         [[connection]]\nfrom = \"f1.b_out\"\nto = \"f2.b_in\"\n\
         [[connection]]\nfrom = \"f1.s_out\"\nto = \"f2.s_in\"\n",
    );
    system(&text)
}

#[test]
fn jacobi_through_a_feedthrough_chain_does_not_depend_on_the_order_of_instances() {
    let by_name = |rows: &Rows| {
        let mut cols: Vec<(String, Vec<f64>)> = rows
            .columns
            .iter()
            .map(|c| (c.clone(), rows.column(c)))
            .collect();
        cols.sort_by(|a, b| a.0.cmp(&b.0));
        cols
    };
    let (o, reference, warnings) = run(&chain([0, 1, 2]));
    assert!(o.error.is_none(), "{:?}", o.error);
    // Every connection carries one step: f2.r_out = −2·clock two steps late.
    let r2 = reference.column("f2.r_out");
    assert_eq!(r2[..4], [0.0, 0.0, 0.0, -0.2]);
    assert_eq!(reference.column("f2.i_out")[..4], [0.0, 0.0, 0.0, 1.0]);
    // String outputs are left out of the default record, with a note.
    assert!(
        warnings
            .iter()
            .any(|w| w.contains("not recorded: f1.s_out, f2.s_out")),
        "{warnings:?}"
    );
    for order in [[2, 1, 0], [1, 0, 2], [2, 0, 1]] {
        let (_, rows, _) = run(&chain(order));
        assert_eq!(by_name(&rows), by_name(&reference), "order {order:?}");
    }
}

#[test]
fn values_outside_the_declared_limits_or_items_are_refused_before_anything_runs() {
    let base =
        system("stop = 1.0\nstep = 0.1\n[[instance]]\nname = \"f\"\nfmu = \"Feedthrough.fmu\"\n");
    let fmus = open_fmus(&base).unwrap();
    let check = |set: &str| {
        let mut sys = base.clone();
        sys.set(set).unwrap();
        plan(&sys, &fmus).err().map(|e| e.to_string())
    };
    assert_eq!(
        check("f.gain=-1").as_deref(),
        Some("f.gain = -1: -1 is below the declared min 0")
    );
    assert_eq!(
        check("f.gain=10.5").as_deref(),
        Some("f.gain = 10.5: 10.5 is above the declared max 10")
    );
    assert_eq!(
        check("f.mode=4").as_deref(),
        Some("f.mode = 4: 4 is not an item of the enumeration: 1 (plain), 2 (negate), 3 (spare)")
    );
    assert_eq!(
        check("f.gain=nan").as_deref(),
        Some("f.gain = NaN: NaN is not a finite number")
    );
    assert_eq!(check("f.gain=10"), None);
    assert_eq!(check("f.mode=3"), None);
    // A String variable named in `record` is refused with the reason.
    let mut sys = base.clone();
    sys.record = vec![cosim::Port::parse("f.s_out").unwrap()];
    let e = plan(&sys, &fmus).unwrap_err().to_string();
    assert!(e.contains("a String variable cannot be recorded"), "{e}");
}

#[test]
fn the_cli_ends_a_terminated_run_with_exit_code_0_and_a_note() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("counter.toml");
    std::fs::write(
        &file,
        format!(
            "stop = 1.0\nstep = 0.1\noutput = \"counter.csv\"\n[[instance]]\nname = \"counter\"\nfmu = \"{}\"\n",
            fmus().join("Counter.fmu").display()
        ),
    )
    .unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_cosim"))
        .arg("run")
        .arg(&file)
        .current_dir(std::env::temp_dir())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{stdout}");
    assert!(
        stdout.contains("note: instance \"counter\" ended the simulation at t = 0.35 s"),
        "{stdout}"
    );
    // The output path is relative to the system file, like its FMU paths.
    let csv = std::fs::read_to_string(dir.path().join("counter.csv")).unwrap();
    assert_eq!(csv.lines().last(), Some("0.35,0.35,3.0"));
}

#[test]
fn the_cli_loads_an_fmu_that_relies_on_the_hosts_libm() {
    // The test harness links libm itself; the cosim binary does not, so only it shows whether the
    // master makes libm visible to the FMUs it loads.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("alloc.toml");
    std::fs::write(
        &file,
        format!(
            "stop = 1.0\nstep = 0.03333333333333333\n[[instance]]\nname = \"a\"\nfmu = \"{}\"\n",
            fmus().join("Alloc.fmu").display()
        ),
    )
    .unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_cosim"))
        .arg("run")
        .arg(&file)
        .arg("--output")
        .arg(dir.path().join("alloc.csv"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(!stderr.contains("undefined symbol"), "{stderr}");
}

#[test]
fn a_table_drives_unconnected_inputs_interpolating_reals_and_holding_the_rest() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("in.csv"),
        "time,r_in,i_in,b_in\n0,0,1,false\n0.25,1,2,true\n0.25,3,2,true\n1,0,5,false\n",
    )
    .unwrap();
    let text = format!(
        "stop = 0.5\nstep = 0.1\n[[instance]]\nname = \"f\"\nfmu = \"{}\"\n\
         [[input]]\nfile = \"in.csv\"\ninstance = \"f\"\n",
        fmus().join("Feedthrough.fmu").display()
    );
    let sys = System::from_toml(&text, dir.path()).unwrap();
    let (o, rows, _) = run(&sys);
    assert!(o.error.is_none(), "{:?}", o.error);
    // Rows at 0 (initialization: the table at 0) and after each step, which set the values at the
    // step's start: the row at t shows the input set at t − 0.1 (the feedthrough output is read
    // after the step, before the next input is set).
    let r = rows.column("f.r_out");
    assert_eq!(r[0], 0.0);
    let w0 = |t: f64, t0: f64, t1: f64| (t1 - t) / (t1 - t0);
    let lin = |t: f64, t0: f64, t1: f64, v0: f64, v1: f64| {
        w0(t, t0, t1) * v0 + (1.0 - w0(t, t0, t1)) * v1
    };
    assert_eq!(r[1], lin(0.0, 0.0, 0.25, 0.0, 1.0));
    assert_eq!(r[2], lin(0.1, 0.0, 0.25, 0.0, 1.0));
    assert_eq!(r[3], lin(0.2, 0.0, 0.25, 0.0, 1.0));
    assert_eq!(r[4], lin(0.3, 0.25, 1.0, 3.0, 0.0), "after the jump");
    assert_eq!(rows.column("f.i_out"), [1.0, 1.0, 1.0, 1.0, 2.0, 2.0]);
    assert_eq!(rows.column("f.b_out"), [0.0, 0.0, 0.0, 0.0, 1.0, 1.0]);
    // A column that names a connected or unknown variable is refused.
    let fmus_ = open_fmus(&sys).unwrap();
    std::fs::write(dir.path().join("bad.csv"), "time,nope\n0,1\n").unwrap();
    let mut bad = sys.clone();
    bad.inputs[0].file = dir.path().join("bad.csv");
    let e = plan(&bad, &fmus_).unwrap_err().to_string();
    assert!(e.contains("has no variable \"nope\""), "{e}");
    std::fs::write(dir.path().join("out.csv"), "time,r_out\n0,1\n").unwrap();
    bad.inputs[0].file = dir.path().join("out.csv");
    let e = plan(&bad, &fmus_).unwrap_err().to_string();
    assert!(
        e.contains("f.r_out is not a Real, Integer, Boolean or Enumeration input"),
        "{e}"
    );
    std::fs::write(
        dir.path().join("bool.csv"),
        "time,b_in,i_in\n0,0,1\n1,2,1\n",
    )
    .unwrap();
    bad.inputs[0].file = dir.path().join("bool.csv");
    let e = plan(&bad, &fmus_).unwrap_err().to_string();
    assert!(
        e.contains("row 2 (t = 1): f.b_in: 2 is not a Boolean"),
        "{e}"
    );
    std::fs::write(dir.path().join("int.csv"), "time,i_in\n0,1.5\n").unwrap();
    bad.inputs[0].file = dir.path().join("int.csv");
    let e = plan(&bad, &fmus_).unwrap_err().to_string();
    assert!(e.contains("f.i_in: 1.5 is not a 32-bit Integer"), "{e}");
    let mut twice = sys.clone();
    twice.inputs.push(twice.inputs[0].clone());
    let e = plan(&twice, &fmus_).unwrap_err().to_string();
    assert!(e.contains("f.r_in is already driven by the table"), "{e}");
}

#[test]
fn value_slices_shorter_than_the_references_are_refused_before_the_fmu_is_called() {
    // The C Feedthrough FMU trusts the lengths it is given, as C exports do: a master that passed
    // two references with one value would make it read or write past the slice.
    let fmu = cosim::Fmu::open(&fmus().join("Feedthrough.fmu")).unwrap();
    let mut i = cosim::Instance::new(fmu, "f", None).unwrap();
    let (vr, mut one_r, mut one_i) = ([0u32, 1], [0.0f64], [0i32]);
    let errors = [
        i.get_real(&vr, &mut one_r).unwrap_err(),
        i.set_real(&vr, &one_r).unwrap_err(),
        i.get_integer(&vr, &mut one_i).unwrap_err(),
        i.set_integer(&vr, &one_i).unwrap_err(),
        i.get_boolean(&vr, &mut one_i).unwrap_err(),
        i.set_boolean(&vr, &one_i).unwrap_err(),
    ];
    for e in errors {
        assert!(
            e.to_string()
                .contains("with 2 value references and 1 values"),
            "{e}"
        );
    }
    assert_eq!(i.counts.get + i.counts.set, 0, "the FMU was never called");
}

/// A copy of one of the C FMUs under another name with its modelDescription.xml edited.
fn edited(name: &str, copy: &str, edit: impl Fn(&str) -> String) -> PathBuf {
    use std::io::{Read, Write};
    let dir = fmus().join("edited");
    std::fs::create_dir_all(&dir).unwrap();
    let dst = dir.join(copy);
    let mut zin = zip::ZipArchive::new(std::fs::File::open(fmus().join(name)).unwrap()).unwrap();
    let mut zout = zip::ZipWriter::new(std::fs::File::create(&dst).unwrap());
    for i in 0..zin.len() {
        let mut e = zin.by_index(i).unwrap();
        let entry = e.name().unwrap().into_owned();
        let mut data = Vec::new();
        e.read_to_end(&mut data).unwrap();
        if entry == "modelDescription.xml" {
            data = edit(&String::from_utf8(data).unwrap()).into_bytes();
        }
        zout.start_file(entry.as_str(), zip::write::SimpleFileOptions::default())
            .unwrap();
        zout.write_all(&data).unwrap();
    }
    zout.finish().unwrap();
    dst
}

#[test]
fn two_fmus_ending_in_one_step_end_the_run_at_the_earlier_time_with_the_others_named() {
    // f steps first (to 0.4), c1 ends at 0.35, c2 (stepped only to 0.35) ends earlier, at 0.32.
    let text = "stop = 1.0\nstep = 0.1\nalgorithm = \"jacobi\"\n\
        [[instance]]\nname = \"f\"\nfmu = \"Feedthrough.fmu\"\n\
        [[instance]]\nname = \"c1\"\nfmu = \"Counter.fmu\"\n\
        [[instance]]\nname = \"c2\"\nfmu = \"Counter.fmu\"\n[instance.parameters]\nend_time = 0.32\n";
    let (o, rows, _) = run(&system(text));
    assert!(o.error.is_none(), "{:?}", o.error);
    let e = o.ended.unwrap();
    assert_eq!((e.instance.as_str(), e.time), ("c2", 0.32));
    assert_eq!(
        e.ahead,
        [("f".to_string(), 0.4), ("c1".to_string(), 0.35)],
        "both past 0.32"
    );
    assert!(e.last_row_mixed);
    assert_eq!(rows.times().last(), Some(&0.32));
    assert_eq!(rows.column("c1.clock").last(), Some(&0.35));
}

#[test]
fn an_fmu_ending_at_the_start_of_a_step_adds_no_row_and_the_last_row_is_not_mixed() {
    // Counter ends at 0.3 = the start of the step from 0.3; f (before it) has stepped to 0.4.
    let text = "stop = 1.0\nstep = 0.1\nalgorithm = \"jacobi\"\n\
        [[instance]]\nname = \"f\"\nfmu = \"Feedthrough.fmu\"\n\
        [[instance]]\nname = \"c\"\nfmu = \"Counter.fmu\"\n[instance.parameters]\nend_time = 0.3\n";
    let (o, rows, _) = run(&system(text));
    let e = o.ended.unwrap();
    assert_eq!(e.time, 0.3);
    assert_eq!(e.ahead, [("f".to_string(), 0.4)]);
    assert!(
        !e.last_row_mixed,
        "the row at 0.3 was recorded before f stepped on"
    );
    assert_eq!(rows.times(), [0.0, 0.1, 0.2, 0.3]);
    // An end time a rounding error before the step's start (as an FMU summing its steps reports)
    // is the step's start, not a failure.
    let text = "stop = 1.0\nstep = 0.1\n\
        [[instance]]\nname = \"c\"\nfmu = \"Counter.fmu\"\n[instance.parameters]\nend_time = 0.29999999999999993\n";
    let (o, rows, _) = run(&system(text));
    assert!(o.error.is_none(), "{:?}", o.error);
    assert_eq!(o.ended.unwrap().time, 0.3);
    assert_eq!(rows.times(), [0.0, 0.1, 0.2, 0.3]);
}

#[test]
fn an_fmu_that_cannot_vary_its_step_is_never_given_a_shorter_one() {
    let fixed = edited("Feedthrough.fmu", "Fixed.fmu", |xml| {
        xml.replace(
            "canHandleVariableCommunicationStepSize=\"true\"",
            "canHandleVariableCommunicationStepSize=\"false\"",
        )
    });
    let block = format!(
        "[[instance]]\nname = \"f\"\nfmu = \"{}\"\n",
        fixed.display()
    );
    // A stop between grid points would need a shorter last step: refused before anything runs.
    let sys = system(&format!("stop = 0.35\nstep = 0.1\n{block}"));
    let e = plan(&sys, &open_fmus(&sys).unwrap())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("instance \"f\" cannot take steps of another size"),
        "{e}"
    );
    // An FMU ending the run within a step: f (after it) stays at the step's start.
    let sys = system(&format!(
        "stop = 1.0\nstep = 0.1\nalgorithm = \"jacobi\"\n{COUNTER}{block}"
    ));
    let (o, _, _) = run(&sys);
    let e = o.ended.unwrap();
    assert_eq!(
        (e.time, e.behind.as_slice()),
        (0.35, ["f".to_string()].as_slice())
    );
    assert!(e.last_row_mixed);
}

#[test]
fn strings_and_booleans_travel_through_a_chain_of_real_fmus() {
    use cosim::coupling::{Coupling, Transfer};
    use model_description::BaseType;
    let open = || {
        let fmu = cosim::Fmu::open(&fmus().join("Feedthrough.fmu")).unwrap();
        let mut i = cosim::Instance::new(fmu, "f", None).unwrap();
        i.setup_experiment(None, 0.0, Some(1.0)).unwrap();
        i
    };
    let mut slaves = vec![open(), open()];
    slaves[0].set_string(0, "x y, \"z\"").unwrap();
    slaves[0].set_boolean(&[0], &[1]).unwrap();
    let mut c = Coupling {
        scheme: Box::new(cosim::algorithm::Jacobi),
        order: vec![0, 1],
        transfers: vec![
            Transfer::new(0, 1, BaseType::String, vec![1], vec![0]),
            Transfer::new(0, 1, BaseType::Boolean, vec![1], vec![0]),
        ],
        inputs: Vec::new(),
    };
    c.initialize(&mut slaves, 0.0).unwrap();
    assert_eq!(slaves[1].get_string(1).unwrap(), "x y, \"z\"");
    let mut b = [0];
    slaves[1].get_boolean(&[1], &mut b).unwrap();
    assert_eq!(b, [1]);
    slaves[0].set_string(0, "next").unwrap();
    c.step(&mut slaves, 0.0, 0.1).unwrap();
    assert_eq!(
        slaves[1].get_string(1).unwrap(),
        "next",
        "read at t_n, set, stepped"
    );
}
