//! FMI 3.0 Co-Simulation FMUs in the master, against their FMI 2.0 twins: the Oscillator of
//! `out/fmi3/` (written by build-fmu beside `out/Oscillator.fmu`, from the same binary) must run
//! bit for bit as the FMI 2.0 one, and what the master cannot do with an FMI 3.0 FMU is refused
//! with a reason.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

mod support;

use cosim::{Fmu, Instance3, RunOptions, Slave, System, open_fmus, plan};
use std::path::{Path, PathBuf};
use support::remake;

fn out_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../out")
}

/// The packaged Oscillator of FMI version 2 or 3.
fn oscillator(version: u32) -> PathBuf {
    let p = match version {
        2 => out_dir().join("Oscillator.fmu"),
        _ => out_dir().join("fmi3").join("Oscillator.fmu"),
    };
    assert!(
        p.is_file(),
        "{} is missing: run build-fmu first (scripts/test.sh does)",
        p.display()
    );
    p
}

/// A copy of `src` whose modelDescription.xml has `from` replaced by `to`.
fn with_description(src: &Path, dst: &Path, from: &str, to: &str) {
    remake(
        src,
        dst,
        |n, d| {
            if n == "modelDescription.xml" {
                let s = String::from_utf8(d).unwrap();
                assert!(s.contains(from), "{from}");
                Some((n.into(), s.replacen(from, to, 1).into_bytes()))
            } else {
                Some((n.into(), d))
            }
        },
        &[],
    );
}

/// One Oscillator instance `osc` of `fmu`, with `extra` TOML lines at the top.
fn system(fmu: &Path, extra: &str, parameters: &str) -> System {
    let text = format!(
        "stop = 3.0\nstep = 0.01\n{extra}\n[[instance]]\nname = \"osc\"\nfmu = \"{}\"\n\
         parameters = {{ {parameters} }}\n",
        fmu.display().to_string().replace('\\', "/")
    );
    System::from_toml(&text, &out_dir()).unwrap()
}

/// The CSV of a run of `sys`, and its error if it failed.
fn csv(sys: &System) -> (String, Option<cosim::Error>) {
    let (text, o) = run(sys);
    (text, o.error)
}

/// The CSV and the outcome of a run of `sys`.
fn run(sys: &System) -> (String, cosim::Outcome) {
    let fmus = open_fmus(sys).unwrap();
    let mut p = plan(sys, &fmus).unwrap();
    let mut buf = Vec::new();
    let o = p.run(Some(&mut buf), &RunOptions::default()).unwrap();
    (String::from_utf8(buf).unwrap(), o)
}

const RECORD: &str =
    r#"record = ["osc.x", "osc.v", "osc.energy", "osc.steps", "osc.damping_on", "osc.c"]"#;

#[test]
fn the_fmi3_oscillator_runs_bit_for_bit_as_its_fmi2_twin() {
    let cases = [
        "",
        // A Boolean set false (the damper is off although c > 0), an Integer and Reals.
        "c = 0.7, damping_on = false, substeps = 3, x0 = -0.25, mass = 2.5",
        "c = 0.7, damping_on = true, label = \"fmi3\"",
    ];
    for parameters in cases {
        let (a, ea) = csv(&system(&oscillator(2), RECORD, parameters));
        let (b, eb) = csv(&system(&oscillator(3), RECORD, parameters));
        assert!(ea.is_none() && eb.is_none(), "{ea:?} {eb:?}");
        assert_eq!(a.lines().count(), 302, "{parameters}");
        assert!(
            a == b,
            "{{{parameters}}}: the FMI 3.0 run differs:\n{a}\n---\n{b}"
        );
    }
    // The damper's switch shows in the result: the Boolean reaches the FMU as false.
    let on = csv(&system(
        &oscillator(3),
        RECORD,
        "c = 0.7, damping_on = true",
    ))
    .0;
    let off = csv(&system(
        &oscillator(3),
        RECORD,
        "c = 0.7, damping_on = false",
    ))
    .0;
    assert_ne!(on, off);
    let damping = |text: &str| {
        text.lines()
            .nth(1)
            .unwrap()
            .split(',')
            .nth(5)
            .map(str::to_owned)
    };
    assert_eq!(
        (damping(&on).as_deref(), damping(&off).as_deref()),
        (Some("1.0"), Some("0.0"))
    );
}

#[test]
fn a_lone_fmi3_fmu_runs_its_default_experiment_as_the_fmi2_one() {
    let run = |p: &Path| {
        let sys = cosim::single::fmu_system(p).unwrap();
        assert_eq!((sys.start, sys.stop, sys.step), (0.0, 10.0, 0.01));
        csv(&sys)
    };
    let (a, b) = (run(&oscillator(2)), run(&oscillator(3)));
    assert!(a.1.is_none() && b.1.is_none());
    assert!(
        a.0 == b.0,
        "the FMI 3.0 run of the default experiment differs"
    );
}

#[test]
fn an_fmi3_fmu_opens_with_its_version_and_an_fmi2_view_of_its_description() {
    let f3 = Fmu::open(&oscillator(3)).unwrap();
    let f2 = Fmu::open(&oscillator(2)).unwrap();
    assert_eq!((f2.fmi_version(), f3.fmi_version()), ("2.0", "3.0"));
    assert!(f3.is_fmi3() && !f2.is_fmi3());
    assert_eq!(f3.md.model_variables, f2.md.model_variables);
    assert_eq!(f3.md.model_structure, f2.md.model_structure);
    assert_eq!(f3.md.guid, f2.md.guid);
    let d = f3.fmi3_description().unwrap();
    assert_eq!(d.instantiation_token, f2.md.guid);
    // An FMI 2.0 instance of an FMI 3.0 FMU is refused, not attempted.
    let e = cosim::Instance::new(f3.clone(), "probe", None)
        .err()
        .unwrap();
    assert!(e.to_string().contains("FMI 3.0"), "{e}");
    // Getters and setters of every type the view has, on a live instance.
    let mut i = Instance3::new(f3, "probe", None).unwrap();
    i.setup_experiment(None, 0.0, Some(1.0)).unwrap();
    i.set_boolean(&[11], &[0]).unwrap();
    i.set_integer(&[10], &[7]).unwrap();
    i.set_string(12, "three").unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    // Two Booleans in one call: C bools are one byte each, the slave's values four.
    let (mut b, mut n, mut x) = ([7, 7], [0], [0.0; 2]);
    i.get_boolean(&[11, 11], &mut b).unwrap();
    i.get_integer(&[10], &mut n).unwrap();
    i.get_real(&[1, 2], &mut x).unwrap();
    assert_eq!((b, n, x), ([0, 0], [7], [1.0, 0.0]));
    assert_eq!(i.get_string(12).unwrap(), "three");
    // damping_on is tunable: any non-zero value is true.
    i.set_boolean(&[11], &[2]).unwrap();
    i.do_step(0.0, 0.5).unwrap();
    i.get_boolean(&[11, 11], &mut b).unwrap();
    assert_eq!(b, [1, 1]);
    i.get_real(&[1, 2], &mut x).unwrap();
    assert!(x[0] < 1.0, "{x:?}");
    // Slices of different lengths are refused before the FMU is called.
    let e = i.get_real(&[1, 2], &mut [0.0]).unwrap_err();
    assert!(e.to_string().contains("fmi3GetFloat64"), "{e}");
    i.terminate().unwrap();
}

#[test]
fn a_bad_token_is_refused_with_the_reason_the_fmu_logged() {
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path().join("token.fmu");
    with_description(
        &oscillator(3),
        &p,
        "instantiationToken=\"{",
        "instantiationToken=\"{0",
    );
    let fmu = Fmu::open(&p).unwrap();
    let e = Instance3::new(fmu, "probe", None)
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("instance \"probe\"")
            && e.contains("token.fmu")
            && e.contains("instantiationToken")
            && e.contains("does not match this binary's GUID"),
        "{e}"
    );
}

#[test]
fn interface_me_is_refused_for_an_fmi3_fmu() {
    let sys = system(&oscillator(3), "", "").clone();
    let mut me = sys.clone();
    me.instances[0].interface = Some("me".into());
    let fmus = open_fmus(&me).unwrap();
    let e = plan(&me, &fmus).err().unwrap().to_string();
    assert!(
        e.contains("instance \"osc\"") && e.contains("FMI 3.0") && e.contains("Model Exchange"),
        "{e}"
    );
    // The same FMU as Co-Simulation plans.
    assert!(plan(&sys, &fmus).is_ok());
}

#[test]
fn versions_other_than_2_0_and_3_x_and_a_missing_fmi3_binary_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path().join("v1.fmu");
    with_description(
        &oscillator(3),
        &p,
        "fmiVersion=\"3.0\"",
        "fmiVersion=\"1.0\"",
    );
    let e = Fmu::open(&p).unwrap_err().to_string();
    assert!(
        e.contains("v1.fmu") && e.contains("\"1.0\"") && e.contains("FMI 2.0 and FMI 3.x"),
        "{e}"
    );
    // An FMI 3.0 description with the binary under the FMI 2.0 folder name.
    let (plat3, _) = fmi2_abi::fmi3_host_platform().unwrap();
    let (plat2, _) = fmi2_abi::host_platform().unwrap();
    let p = tmp.path().join("folder.fmu");
    remake(
        &oscillator(3),
        &p,
        |n, d| {
            Some((
                n.replace(&format!("binaries/{plat3}/"), &format!("binaries/{plat2}/")),
                d,
            ))
        },
        &[],
    );
    let e = Fmu::open(&p).unwrap_err().to_string();
    assert!(e.contains(&format!("no binary binaries/{plat3}/")), "{e}");
    // An Int8 variable: refused by name and type.
    let p = tmp.path().join("int8.fmu");
    with_description(
        &oscillator(3),
        &p,
        "<Int32 name=\"steps\"",
        "<Int8 name=\"steps\"",
    );
    let e = Fmu::open(&p).unwrap_err().to_string();
    assert!(e.contains("\"steps\"") && e.contains("Int8"), "{e}");
}

#[test]
fn with_resources_it_runs_and_failures_name_the_fmi3_function_and_status() {
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path().join("res.fmu");
    remake(
        &oscillator(3),
        &p,
        |n, d| Some((n.into(), d)),
        &[("resources/readme.txt", b"nothing to read")],
    );
    let (a, _) = csv(&system(&oscillator(2), RECORD, ""));
    let (b, e) = csv(&system(&p, RECORD, ""));
    assert!(e.is_none() && a == b, "{e:?}");
    // fault = 4: fmi3DoStep returns fmi3Error, named with the function and the time.
    let (rows, e) = csv(&system(&oscillator(3), RECORD, "fault = 4"));
    let e = e.expect("the run fails").to_string();
    assert!(
        e.contains("instance \"osc\"")
            && e.contains("fmi3DoStep at t = 0")
            && e.contains("fmi3Error"),
        "{e}"
    );
    assert_eq!(rows.lines().count(), 2, "header and initial row kept");
    // fault = 2: the model ends the run (terminateSimulation; FMI 2.0: fmi2Discard with
    // fmi2Terminated), which ends the run normally at the FMU's lastSuccessfulTime.
    let (a, oa) = run(&system(&oscillator(2), RECORD, "fault = 2"));
    let (b, ob) = run(&system(&oscillator(3), RECORD, "fault = 2"));
    assert!(oa.error.is_none() && ob.error.is_none(), "{:?}", ob.error);
    let (ea, eb) = (
        oa.ended.expect("FMI 2.0 ended"),
        ob.ended.expect("FMI 3.0 ended"),
    );
    assert_eq!((eb.instance.as_str(), eb.time), ("osc", ea.time));
    assert_eq!(eb.message, ea.message);
    assert!(a == b);
}

/// EarlyReturn3 (C, test-fmus) declares mightReturnEarlyFromDoStep: the master instantiates it
/// with earlyReturnAllowed, and a step that returns early at one of its events (every 0.25 s) is
/// continued to the step's end: two fmi3DoStep calls for the step over 0.25, one for a step
/// without an event, and the events counted as in whole steps.
#[cfg(target_os = "linux")]
#[test]
fn a_step_that_returns_early_is_continued_to_its_end() {
    let path = support::fmus("fmi3-early-return").join("EarlyReturn3.fmu");
    let fmu = Fmu::open(&path).expect("opens");
    let vr = |n: &str| {
        fmu.md
            .model_variables
            .variables
            .iter()
            .find(|v| v.name == n)
            .map(|v| v.value_reference)
            .expect("variable")
    };
    let (events, last_event) = (vr("events"), vr("last_event"));
    let mut i = Instance3::new(fmu.clone(), "early", None).expect("instantiates");
    i.setup_experiment(None, 0.0, Some(1.0)).expect("setup");
    i.enter_initialization_mode().expect("init");
    i.exit_initialization_mode().expect("exit");
    let mut calls = Vec::new();
    for (t, h) in [(0.0, 0.2), (0.2, 0.2), (0.4, 0.2)] {
        let before = i.counts.do_step;
        i.do_step(t, h).expect("a whole step");
        calls.push(i.counts.do_step - before);
    }
    assert_eq!(calls, [1, 2, 2], "an early return at 0.25 and at 0.5");
    let mut n = [0];
    i.get_integer(&[events], &mut n).expect("events");
    let mut at = [0.0];
    i.get_real(&[last_event], &mut at).expect("last event");
    assert_eq!((n[0], at[0]), (2, 0.5));
}
