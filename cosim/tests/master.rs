//! The master against hostile archives, bad system files and the packaged FMUs in `out/` (made by
//! `cargo run --release -p build-fmu -- --out out fmi2-test-fmu fmu-plant fmu-controller`, which the
//! test command runs first).
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

mod support;

use cosim::{Error, Fmu, Instance, RunOptions, System, open_fmus, plan};
use std::path::{Path, PathBuf};
use support::remake;

fn out_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../out")
}

fn packaged(id: &str) -> PathBuf {
    let p = out_dir().join(format!("{id}.fmu"));
    assert!(
        p.is_file(),
        "{} is missing: run build-fmu first (scripts/test.sh does)",
        p.display()
    );
    p
}

fn open_err(path: &Path) -> String {
    match Fmu::open(path) {
        Ok(f) => match Instance::new(f, "probe", None) {
            Ok(_) => "opened and instantiated".into(),
            Err(e) => e.to_string(),
        },
        Err(e) => e.to_string(),
    }
}

#[test]
fn hostile_archives_are_refused_with_a_reason_and_write_nothing_outside() {
    let osc = packaged("Oscillator");
    let tmp = tempfile::tempdir().unwrap();
    let sentinel = std::env::temp_dir().join("cosim-zip-slip-sentinel.txt");
    // ZIP entry names use "/" (a Windows temp path's backslashes would be refused for that alone).
    let zip_name = sentinel.display().to_string().replace('\\', "/");
    let slip_entry = format!("../../../../../../{}", zip_name.trim_start_matches('/'));
    let absolute_entry = zip_name;
    let _ = std::fs::remove_file(&sentinel);
    let (plat, ext) = fmi2_abi::host_platform().unwrap();
    let missing_binary = format!("no binary binaries/{plat}/Oscillator.{ext}");
    let cases: Vec<(&str, PathBuf, &str)> = {
        let mut v = Vec::new();
        let p = tmp.path().join("slip.fmu");
        remake(
            &osc,
            &p,
            |n, d| Some((n.into(), d)),
            &[(slip_entry.as_str(), b"x")],
        );
        v.push(("zip-slip", p, "climbs out of the archive"));
        let p = tmp.path().join("absolute.fmu");
        remake(
            &osc,
            &p,
            |n, d| Some((n.into(), d)),
            &[(absolute_entry.as_str(), b"x")],
        );
        v.push(("absolute path", p, "absolute path"));
        let p = tmp.path().join("nomd.fmu");
        remake(
            &osc,
            &p,
            |n, d| (n != "modelDescription.xml").then(|| (n.into(), d)),
            &[],
        );
        v.push((
            "no modelDescription.xml",
            p,
            "contains no modelDescription.xml",
        ));
        let p = tmp.path().join("badxml.fmu");
        remake(
            &osc,
            &p,
            |n, d| {
                Some((
                    n.into(),
                    if n == "modelDescription.xml" {
                        d[..d.len() / 2].to_vec()
                    } else {
                        d
                    },
                ))
            },
            &[],
        );
        v.push(("malformed XML", p, "modelDescription.xml"));
        let p = tmp.path().join("guid.fmu");
        remake(
            &osc,
            &p,
            |n, d| {
                if n == "modelDescription.xml" {
                    let s = String::from_utf8(d).unwrap();
                    let i = s.find("guid=\"{").unwrap() + 7;
                    let mut s = s.into_bytes();
                    s[i] = if s[i] == b'0' { b'1' } else { b'0' };
                    Some((n.into(), s))
                } else {
                    Some((n.into(), d))
                }
            },
            &[],
        );
        v.push(("GUID mismatch", p, "does not match this binary's GUID"));
        let p = tmp.path().join("nobin.fmu");
        remake(
            &osc,
            &p,
            |n, d| (!n.starts_with("binaries/")).then(|| (n.into(), d)),
            &[],
        );
        v.push(("missing binary", p, missing_binary.as_str()));
        #[cfg(unix)]
        let libm = [
            "/lib/x86_64-linux-gnu/libm.so.6",
            "/usr/lib/x86_64-linux-gnu/libm.so.6",
        ]
        .into_iter()
        .find(|p| Path::new(p).exists())
        .expect("libm");
        // A library that is no FMU in place of the binary (under Windows the C library).
        #[cfg(windows)]
        let libm = r"C:\windows\system32\msvcrt.dll";
        let foreign = std::fs::read(libm).unwrap();
        let p = tmp.path().join("nosym.fmu");
        remake(
            &osc,
            &p,
            |n, d| {
                Some((
                    n.into(),
                    if n.ends_with(&format!("Oscillator.{ext}")) {
                        foreign.clone()
                    } else {
                        d
                    },
                ))
            },
            &[],
        );
        v.push(("missing symbol", p, "does not export fmi2GetTypesPlatform"));
        let p = tmp.path().join("notzip.fmu");
        std::fs::write(&p, b"this is not a zip").unwrap();
        v.push(("not a ZIP", p, "not a ZIP archive"));
        v
    };
    for (what, path, expect) in cases {
        let msg = open_err(&path);
        println!("{what}: {msg}");
        assert!(msg.contains(expect), "{what}: {msg}");
        assert!(
            msg.contains(path.file_name().unwrap().to_str().unwrap()) || what == "GUID mismatch",
            "{what}: the message names the file: {msg}"
        );
    }
    assert!(
        !sentinel.exists(),
        "an entry was written outside the extraction folder"
    );

    // A symbolic link entry.
    let p = tmp.path().join("symlink.fmu");
    {
        let mut z = zip::ZipWriter::new(std::fs::File::create(&p).unwrap());
        z.add_symlink(
            "modelDescription.xml",
            "/etc/passwd",
            zip::write::SimpleFileOptions::default(),
        )
        .unwrap();
        z.finish().unwrap();
    }
    let msg = open_err(&p);
    assert!(msg.contains("symbolic link"), "{msg}");
}

fn hauv_system(extra: &str) -> System {
    let text = format!(
        r#"
stop = 1.0
step = 0.002
{extra}
[[instance]]
name = "controller"
fmu = "HauvController.fmu"
[[instance]]
name = "plant"
fmu = "HauvPlant.fmu"
[[connection]]
from = "plant"
to = "controller"
variables = ["x", "y", "z", "vx", "vy", "vz", "q0", "q1", "q2", "q3", "wx", "wy", "wz"]
[[connection]]
from = "controller"
to = "plant"
variables = ["thrust", "torque_x", "torque_y", "torque_z"]
"#
    );
    System::from_toml(&text, &out_dir()).unwrap()
}

#[test]
fn bad_systems_are_refused_with_a_message_that_names_the_problem() {
    let base = hauv_system("");
    packaged("HauvPlant");
    packaged("HauvController");
    let fmus = open_fmus(&base).unwrap();
    assert!(plan(&base, &fmus).is_ok());
    let osc_sys = |conn: &str| -> Result<(), Error> {
        let text = format!(
            "stop = 1.0\nstep = 0.01\n[[instance]]\nname = \"a\"\nfmu = \"Oscillator.fmu\"\n[[instance]]\nname = \"b\"\nfmu = \"HauvPlant.fmu\"\n{conn}"
        );
        let s = System::from_toml(&text, &out_dir())?;
        let f = open_fmus(&s)?;
        plan(&s, &f).map(|_| ())
    };
    let cases: Vec<(Result<(), Error>, &str)> = vec![
        // Unit mismatch: position (m) into a force input (N), refused with both units named
        // unless a transformation converts the value (tests/transformations.rs).
        (
            osc_sys("[[connection]]\nfrom = \"b.x\"\nto = \"a.force\""),
            "unit mismatch, \"m\" -> \"N\"",
        ),
        // Type mismatch: an Integer output into a Real input.
        (
            osc_sys("[[connection]]\nfrom = \"a.steps\"\nto = \"b.thrust\""),
            "type mismatch, Integer -> Real",
        ),
        (
            osc_sys("[[connection]]\nfrom = \"a.nope\"\nto = \"b.thrust\""),
            "has no variable \"nope\"",
        ),
        (
            osc_sys("[[connection]]\nfrom = \"a.force\"\nto = \"b.thrust\""),
            "a.force is not an output",
        ),
        (
            osc_sys("[[connection]]\nfrom = \"zz.x\"\nto = \"b.thrust\""),
            "no instance \"zz\"",
        ),
        (
            osc_sys("[[connection]]\nfrom = \"b.thrust\"\nto = \"a.force\"\n"),
            "b.thrust is not an output",
        ),
    ];
    for (r, expect) in cases {
        let msg = r
            .err()
            .map(|e| e.to_string())
            .unwrap_or_else(|| "accepted".into());
        println!("{expect}: {msg}");
        assert!(msg.contains(expect), "expected \"{expect}\", got \"{msg}\"");
    }
    // Parameters: unknown, wrong type, not settable.
    for (set, expect) in [
        ("plant.nope=1", "has no variable \"nope\""),
        ("plant.enable_waves=3", "the variable is Boolean"),
        ("plant.x=1.0", "cannot be given a value"),
    ] {
        let mut s = base.clone();
        s.set(set).unwrap();
        let msg = plan(&s, &fmus)
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert!(msg.contains(expect), "{set}: {msg}");
    }
    // A missing FMU file.
    let text = "stop = 1\nstep = 0.1\n[[instance]]\nname = \"a\"\nfmu = \"Missing.fmu\"\n";
    let s = System::from_toml(text, &out_dir()).unwrap();
    let msg = open_fmus(&s).unwrap_err().to_string();
    assert!(msg.contains("Missing.fmu does not exist"), "{msg}");
    // Unknown keys and bad times in the file itself.
    assert!(
        System::from_toml("stop = 1\nstep = 0.1\nstpe = 3\n", &out_dir())
            .unwrap_err()
            .to_string()
            .contains("stpe")
    );
    assert!(
        System::from_toml(
            "stop = 1\nstep = -0.1\n[[instance]]\nname=\"a\"\nfmu=\"x.fmu\"\n",
            &out_dir()
        )
        .unwrap_err()
        .to_string()
        .contains("step = -0.1")
    );
}

#[test]
fn an_unconnected_input_without_start_is_refused() {
    // Make a copy of the Oscillator whose input has no start value.
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path().join("Oscillator.fmu");
    remake(
        &packaged("Oscillator"),
        &p,
        |n, d| {
            if n == "modelDescription.xml" {
                let s = String::from_utf8(d).unwrap().replacen(
                    "<Real unit=\"N\" start=\"0\"/>",
                    "<Real unit=\"N\"/>",
                    1,
                );
                Some((n.into(), s.into_bytes()))
            } else {
                Some((n.into(), d))
            }
        },
        &[],
    );
    let s = System::from_toml(
        "stop = 1\nstep = 0.1\n[[instance]]\nname = \"osc\"\nfmu = \"Oscillator.fmu\"\n",
        tmp.path(),
    )
    .unwrap();
    let f = open_fmus(&s).unwrap();
    let msg = plan(&s, &f).unwrap_err().to_string();
    assert!(
        msg.contains("osc.force: the input is not connected and has no start value"),
        "{msg}"
    );
}

#[test]
fn a_failing_fmu_stops_the_run_keeping_the_rows_and_naming_instance_and_time() {
    let text = "stop = 1.0\nstep = 0.1\nrecord = [\"osc.x\"]\n[[instance]]\nname = \"osc\"\nfmu = \"Oscillator.fmu\"\n";
    packaged("Oscillator");
    let s = System::from_toml(text, &out_dir()).unwrap();
    let fmus = open_fmus(&s).unwrap();
    // fault = 4 makes every step fail; it is tunable, so set it as a parameter from the start.
    let mut s2 = s.clone();
    s2.set("osc.fault=4").unwrap();
    let mut p = plan(&s2, &fmus).unwrap();
    let mut buf = Vec::new();
    let o = p.run(Some(&mut buf), &RunOptions::default()).unwrap();
    let e = o.error.expect("the run fails");
    let msg = e.to_string();
    assert!(
        msg.contains("instance \"osc\"")
            && msg.contains("fmi2DoStep at t = 0")
            && msg.contains("fmi2Error"),
        "{msg}"
    );
    assert_eq!(e.exit_code(), 6);
    let csv = String::from_utf8(buf).unwrap();
    assert_eq!(
        csv.lines().count(),
        2,
        "header and the initial row are kept: {csv}"
    );
    // The same system without the fault runs to the end, 11 rows.
    let mut p = plan(&s, &fmus).unwrap();
    let mut buf = Vec::new();
    let o = p.run(Some(&mut buf), &RunOptions::default()).unwrap();
    assert!(o.error.is_none());
    assert_eq!(String::from_utf8(buf).unwrap().lines().count(), 12);
    // A wall-clock limit that has already passed stops after the first step, rows kept.
    let mut p = plan(&s, &fmus).unwrap();
    let mut buf = Vec::new();
    let opts = RunOptions {
        deadline: Some(std::time::Instant::now()),
        ..Default::default()
    };
    let o = p.run(Some(&mut buf), &opts).unwrap();
    let e = o.error.expect("deadline");
    assert_eq!(e.exit_code(), 3);
    assert!(e.to_string().contains("wall-clock limit"), "{e}");
    assert_eq!(String::from_utf8(buf).unwrap().lines().count(), 3);
}

/// The delays asserted on values. In the HAUV system Jacobi sets the plant's inputs over
/// [t_n, t_(n+1)] from the controller's outputs at t_n (row n); Gauss–Seidel with the order
/// [controller, plant] from the controller's outputs after its step from t_n (row n + 1). The
/// plant's trajectory is recomputed here with a standalone plant fed the recorded commands with the
/// delay each scheme must have, and compared bit for bit.
#[test]
fn jacobi_has_a_one_step_delay_and_gauss_seidel_none_on_the_values() {
    let plant_path = packaged("HauvPlant");
    packaged("HauvController");
    let rec = "record = [\"controller.thrust\", \"controller.torque_x\", \"controller.torque_y\", \
               \"controller.torque_z\", \"plant.x\", \"plant.y\", \"plant.z\"]";
    let gs = hauv_system(&format!("algorithm = \"gauss-seidel\"\n{rec}"));
    let jac = hauv_system(&format!("algorithm = \"jacobi\"\n{rec}"));
    let fmus = open_fmus(&gs).unwrap();
    let rows = |s: &System| -> Vec<Vec<f64>> {
        let mut p = plan(s, &fmus).unwrap();
        let mut buf = Vec::new();
        let o = p.run(Some(&mut buf), &RunOptions::default()).unwrap();
        assert!(o.error.is_none());
        // The stepping time is the part of the wall time from the first step on.
        assert!(
            o.stepping > std::time::Duration::ZERO && o.stepping < o.wall,
            "{:?} of {:?}",
            o.stepping,
            o.wall
        );
        String::from_utf8(buf)
            .unwrap()
            .lines()
            .skip(1)
            .map(|l| l.split(',').skip(1).map(|x| x.parse().unwrap()).collect())
            .collect()
    };
    let fmu = cosim::Fmu::open(&plant_path).unwrap();
    let vr = |name: &str| {
        fmu.md
            .model_variables
            .variables
            .iter()
            .find(|v| v.name == name)
            .unwrap()
            .value_reference
    };
    let commands = ["thrust", "torque_x", "torque_y", "torque_z"].map(vr);
    let position = ["x", "y", "z"].map(vr);
    // The plant alone, fed `inputs[n]` over [t_n, t_(n+1)]; its positions at every t_n.
    let standalone = |inputs: &[&[f64]]| -> Vec<[f64; 3]> {
        let mut p = cosim::Instance::new(fmu.clone(), "plant_alone", None).unwrap();
        p.setup_experiment(None, 0.0, Some(1.0)).unwrap();
        p.enter_initialization_mode().unwrap();
        p.exit_initialization_mode().unwrap();
        let mut v = [0.0; 3];
        p.get_real(&position, &mut v).unwrap();
        let mut out = vec![v];
        for (n, u) in inputs.iter().enumerate() {
            p.set_real(&commands, &u[..4]).unwrap();
            let t = (n as i64 * 2_000_000) as f64 / 1e9;
            let h = ((n as i64 + 1) * 2_000_000) as f64 / 1e9 - t;
            p.do_step(t, h).unwrap();
            p.get_real(&position, &mut v).unwrap();
            out.push(v);
        }
        out
    };
    let positions =
        |r: &[Vec<f64>]| -> Vec<[f64; 3]> { r.iter().map(|x| [x[4], x[5], x[6]]).collect() };
    let (j, g) = (rows(&jac), rows(&gs));
    assert_eq!(j.len(), 501);
    let j_in: Vec<&[f64]> = j[..500].iter().map(|r| &r[..]).collect();
    assert_eq!(
        positions(&j),
        standalone(&j_in),
        "Jacobi: the command of row n over [t_n, t_n+1]"
    );
    let g_in: Vec<&[f64]> = g[1..].iter().map(|r| &r[..]).collect();
    assert_eq!(
        positions(&g),
        standalone(&g_in),
        "Gauss-Seidel: the command of row n + 1"
    );
    assert_ne!(positions(&j), positions(&g));
}

#[test]
fn jacobi_delays_every_connection_and_gauss_seidel_only_backward_ones() {
    packaged("HauvPlant");
    packaged("HauvController");
    let gs =
        hauv_system("algorithm = \"gauss-seidel\"\nrecord = [\"plant.z\", \"controller.thrust\"]");
    let jac = hauv_system("algorithm = \"jacobi\"\nrecord = [\"plant.z\", \"controller.thrust\"]");
    let fmus = open_fmus(&gs).unwrap();
    let run = |s: &System| {
        let mut p = plan(s, &fmus).unwrap();
        let mut buf = Vec::new();
        let o = p.run(Some(&mut buf), &RunOptions::default()).unwrap();
        assert!(o.error.is_none());
        String::from_utf8(buf).unwrap()
    };
    let (a, b) = (run(&gs), run(&jac));
    let row = |s: &str, k: usize| s.lines().nth(k + 1).unwrap().to_owned();
    assert_eq!(row(&a, 0), row(&b, 0), "the same initial values");
    // After one step the plant has integrated with the command of t = 0 in Gauss-Seidel, and with the
    // controller's initial output (the same command) in Jacobi; later they differ.
    assert_ne!(a, b);
    let p = plan(&gs, &fmus).unwrap();
    assert_eq!(p.order, vec![0, 1], "file order: controller, then plant");
}

#[test]
fn initial_unknowns_declare_their_dependencies_so_the_loop_is_none_at_initialization() {
    // The plant's state outputs depend on parameters only at initialization, its accelerations
    // on the inputs too; read back and validated by the modelDescription crate.
    let plant = Fmu::open(&packaged("HauvPlant")).unwrap();
    let md = &plant.md;
    assert!(md.validate().is_empty(), "{:?}", md.validate());
    let index = |name: &str| md.variable(name).unwrap().0;
    let deps = |name: &str| {
        let i = index(name);
        md.model_structure
            .initial_unknowns
            .as_ref()
            .unwrap()
            .unknowns
            .iter()
            .find(|u| u.index == i)
            .unwrap_or_else(|| panic!("{name} is no initial unknown"))
            .dependencies
            .clone()
            .unwrap_or_else(|| panic!("{name} declares no dependencies"))
    };
    let (thrust, x0) = (index("thrust"), index("x0"));
    assert!(!deps("x").contains(&thrust) && deps("x").contains(&x0));
    assert!(deps("ax").contains(&thrust) && deps("ax").contains(&x0));
    let sys = hauv_system("");
    let p = plan(&sys, &open_fmus(&sys).unwrap()).unwrap();
    assert!(
        !p.warnings.iter().any(|w| w.contains("algebraic loop")),
        "{:?}",
        p.warnings
    );
    // Without the dependencies (every known, as the standard reads a missing list) the master
    // sees the loop OMSimulator reported.
    let dir = tempfile::tempdir().unwrap();
    let stripped = dir.path().join("HauvPlant.fmu");
    remake(
        &packaged("HauvPlant"),
        &stripped,
        |name, data| {
            if name != "modelDescription.xml" {
                return Some((name.into(), data));
            }
            let xml = String::from_utf8(data).unwrap();
            let (head, rest) = xml.split_once("<InitialUnknowns>").unwrap();
            let (list, tail) = rest.split_once("</InitialUnknowns>").unwrap();
            let list: String = list
                .lines()
                .map(|l| match l.find(" dependencies=") {
                    Some(k) => format!("{}/>", &l[..k]),
                    None => l.to_owned(),
                })
                .collect::<Vec<_>>()
                .join("\n");
            Some((
                name.into(),
                format!("{head}<InitialUnknowns>{list}</InitialUnknowns>{tail}").into_bytes(),
            ))
        },
        &[],
    );
    std::fs::copy(
        packaged("HauvController"),
        dir.path().join("HauvController.fmu"),
    )
    .unwrap();
    let mut sys = hauv_system("");
    for i in &mut sys.instances {
        i.fmu = dir.path().join(i.fmu.file_name().unwrap());
    }
    let p = plan(&sys, &open_fmus(&sys).unwrap()).unwrap();
    assert!(
        p.warnings
            .iter()
            .any(|w| w.contains("algebraic loop through direct feedthrough at initialization")),
        "{:?}",
        p.warnings
    );
}
