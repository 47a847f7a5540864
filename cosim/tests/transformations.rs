//! Connections that transform their values: a linear transformation (factor · output + offset)
//! applied by every coupling scheme, checked against the same run with the transformed values
//! set by hand from a table; ends of different units refused without one.
#![allow(missing_docs, clippy::unwrap_used, clippy::expect_used)]

mod support;

use cosim::{RunOptions, System, open_fmus, plan};
use std::path::{Path, PathBuf};
use support::Rows;

fn out_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../out")
}

/// Two Oscillators, `a.x` (m) into `b.force` (N), with `conn` added to the connection.
fn pair(algorithm: &str, conn: &str) -> String {
    assert!(
        out_dir().join("Oscillator.fmu").is_file(),
        "out/Oscillator.fmu is missing: run build-fmu first (scripts/test.sh does)"
    );
    format!(
        "stop = 2.0\nstep = 0.1\nalgorithm = \"{algorithm}\"\nrecord = [\"a.x\", \"b.force\", \"b.x\"]\n\
         [[instance]]\nname = \"a\"\nfmu = \"Oscillator.fmu\"\nparameters = {{ x0 = 0.75, k = 9.0 }}\n\
         [[instance]]\nname = \"b\"\nfmu = \"Oscillator.fmu\"\nparameters = {{ x0 = -0.5 }}\n\
         [[connection]]\nfrom = \"a.x\"\nto = \"b.force\"\n{conn}"
    )
}

fn rows(text: &str) -> Rows {
    let sys = System::from_toml(text, &out_dir()).unwrap();
    let fmus = open_fmus(&sys).unwrap();
    let mut p = plan(&sys, &fmus).unwrap();
    let mut rows = Rows::default();
    let o = p
        .run_with(&mut [&mut rows], &RunOptions::default())
        .unwrap();
    assert!(o.error.is_none(), "{:?}", o.error);
    rows
}

#[test]
fn every_scheme_sets_factor_times_output_plus_offset_as_a_table_set_by_hand_would() {
    let (factor, offset) = (-2.5, 0.125);
    let conn = format!("factor = {factor:?}\noffset = {offset:?}");
    for entry in cosim::algorithm::REGISTRY {
        let linked = rows(&pair(entry.name, &conn));
        let (ax, force) = (linked.column("a.x"), linked.column("b.force"));
        assert_eq!(
            force[0],
            factor * ax[0] + offset,
            "{}: at initialization",
            entry.name
        );
        // Each row's input is the transformed output of this row (no delay) or of the row
        // before (one step of delay), as the scheme moves values.
        for n in 1..ax.len() {
            let now = factor * ax[n] + offset;
            let before = factor * ax[n - 1] + offset;
            assert!(
                force[n] == now || force[n] == before,
                "{} row {n}: {} is neither {now} nor {before}",
                entry.name,
                force[n]
            );
        }
        // The same b alone, its force set by hand from a table of the values the connection
        // gave it: the value b stepped with from t_n is the one recorded at t_(n+1) (set before
        // its step, kept through it), so the table holds it at t_n.
        let dir = tempfile::tempdir().unwrap();
        let table = dir.path().join("force.csv");
        let times = linked.times();
        let mut csv = String::from("time,force\n");
        for n in 0..times.len() - 1 {
            csv.push_str(&format!("{:?},{:?}\n", times[n], force[n + 1]));
        }
        std::fs::write(&table, csv).unwrap();
        let alone = rows(&format!(
            "stop = 2.0\nstep = 0.1\nrecord = [\"b.x\"]\n[[instance]]\nname = \"b\"\n\
             fmu = \"Oscillator.fmu\"\nparameters = {{ x0 = -0.5 }}\n[[input]]\nfile = '{}'\n\
             instance = \"b\"\n",
            table.display()
        ));
        assert_eq!(
            alone.column("b.x"),
            linked.column("b.x"),
            "{}: the transformed run and the run set by hand",
            entry.name
        );
    }
}

#[test]
fn ends_of_different_units_need_a_transformation() {
    let sys = System::from_toml(&pair("jacobi", ""), &out_dir()).unwrap();
    let fmus = open_fmus(&sys).unwrap();
    let e = plan(&sys, &fmus).map(|_| ()).unwrap_err().to_string();
    assert!(
        e.contains("connection a.x -> b.force: unit mismatch, \"m\" -> \"N\"")
            && e.contains("give the connection a transformation"),
        "{e}"
    );
    // A factor of 1 says the values are meant as they are.
    let sys = System::from_toml(&pair("jacobi", "factor = 1.0"), &out_dir()).unwrap();
    let p = plan(&sys, &fmus).unwrap();
    assert!(
        p.warnings.iter().all(|w| !w.contains("unit")),
        "{:?}",
        p.warnings
    );
}

/// A transformation needs Real ends: the C test FMU with Integer outputs and inputs (built with
/// the host's C compiler, which the win64 test run under wine has not).
#[cfg(target_os = "linux")]
#[test]
fn a_transformation_needs_real_ends() {
    let text = "stop = 1.0\nstep = 0.1\n[[instance]]\nname = \"f\"\nfmu = \"Feedthrough.fmu\"\n\
                [[instance]]\nname = \"g\"\nfmu = \"Feedthrough.fmu\"\n\
                [[connection]]\nfrom = \"f.i_out\"\nto = \"g.i_in\"\nfactor = 2.0\n";
    let sys = System::from_toml(text, support::fmus("transformation-fmus")).unwrap();
    let fmus = open_fmus(&sys).unwrap();
    let e = plan(&sys, &fmus).map(|_| ()).unwrap_err().to_string();
    assert!(e.contains("needs Real ends"), "{e}");
}
