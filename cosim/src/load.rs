//! Reading a system with the command line's overrides: one function for the CLI (`cosim run`,
//! `check`, `sweep`) and the Python package (`hauv_cosim`), so that both read a system the same
//! way.

use crate::Error;
use crate::system::{InputSpec, System};
use std::path::{Path, PathBuf};

/// What a user can change of a system file without editing it (the CLI's common options).
#[derive(Debug, Clone, Default)]
pub struct Overrides {
    /// `instance.variable=value` assignments of parameters and start values, applied in order.
    pub set: Vec<String>,
    /// Coupling scheme, by its name in [`crate::algorithm::REGISTRY`].
    pub algorithm: Option<String>,
    /// Communication step, s (required for an SSP without one).
    pub step: Option<f64>,
    /// Stop time, s.
    pub stop: Option<f64>,
    /// Record every output of every instance instead of the file's `record` list.
    pub all_outputs: bool,
    /// CSV tables that drive unconnected inputs, added to the file's own.
    pub inputs: Vec<PathBuf>,
    /// Relative tolerance for every FMU's fmi2SetupExperiment.
    pub tolerance: Option<f64>,
}

/// A coupling scheme's name checked against the registry (see [`crate::algorithm::lookup`]: an
/// unknown name is an error that lists the registered ones).
pub fn algorithm(name: &str) -> Result<String, Error> {
    crate::algorithm::lookup(name).map(|e| e.name.to_owned())
}

/// A system read from a `.toml` system file or an `.ssp` archive (by the extension, in any
/// case), with `o` applied and its shape checked. For an SSP the [`crate::ssp::Ssp`] comes back
/// too: it owns the folder the FMUs were unpacked to, which must live as long as the system.
pub fn load(path: &Path, o: &Overrides) -> Result<(System, Option<crate::ssp::Ssp>), Error> {
    let is_ssp = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("ssp"));
    let (mut sys, keep) = if is_ssp {
        let ssp = crate::ssp::read(path, o.step)?;
        (ssp.system.clone(), Some(ssp))
    } else {
        (System::from_toml_file(path)?, None)
    };
    apply(&mut sys, o)?;
    Ok((sys, keep))
}

/// Apply overrides to a system read otherwise, and check its shape.
pub fn apply(sys: &mut System, o: &Overrides) -> Result<(), Error> {
    if let Some(h) = o.step {
        sys.step = h;
    }
    if let Some(t) = o.stop {
        sys.stop = t;
    }
    if let Some(t) = o.tolerance {
        sys.tolerance = Some(t);
    }
    sys.inputs.extend(o.inputs.iter().map(|f| InputSpec {
        file: f.clone(),
        instance: None,
    }));
    if let Some(a) = &o.algorithm {
        sys.algorithm = a.clone();
    }
    // The file's name as well as an override's: a system that names no registered scheme is
    // refused here, before any FMU is opened.
    crate::algorithm::lookup(&sys.algorithm)?;
    for s in &o.set {
        sys.set(s)?;
    }
    if o.all_outputs {
        sys.record.clear();
    }
    sys.check_shape()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const TWO: &str = r#"
        stop = 1.0
        step = 0.5
        record = ["a.y"]
        [[instance]]
        name = "a"
        fmu = "a.fmu"
        [[instance]]
        name = "b"
        fmu = "b.fmu"
        [[connection]]
        from = "a"
        to = "b"
        variables = ["y"]
    "#;

    #[test]
    fn every_override_lands_where_the_cli_puts_it() {
        let mut sys = System::from_toml(TWO, Path::new("/base")).unwrap();
        let o = Overrides {
            set: vec!["a.k=2".into(), "a.k=3".into()],
            algorithm: Some("jacobi".into()),
            step: Some(0.25),
            stop: Some(4.0),
            all_outputs: true,
            inputs: vec!["table.csv".into()],
            tolerance: Some(1e-6),
        };
        apply(&mut sys, &o).unwrap();
        assert_eq!((sys.step, sys.stop, sys.tolerance), (0.25, 4.0, Some(1e-6)));
        assert_eq!(sys.algorithm, "jacobi");
        assert!(sys.record.is_empty(), "all outputs");
        assert_eq!(
            sys.inputs.last().map(|i| i.file.clone()),
            Some("table.csv".into())
        );
        assert_eq!(
            sys.instances[0].parameters.get("k"),
            Some(&crate::Value::Integer(3))
        );
    }

    #[test]
    fn a_bad_override_is_an_error_that_names_it() {
        let mut sys = System::from_toml(TWO, Path::new("/base")).unwrap();
        let o = Overrides {
            set: vec!["c.k=1".into()],
            ..Overrides::default()
        };
        let e = apply(&mut sys, &o).unwrap_err();
        assert!(e.to_string().contains("no instance \"c\""), "{e}");
        let e = algorithm("sequential").unwrap_err();
        let listed = crate::algorithm::names().collect::<Vec<_>>().join(", ");
        assert!(
            e.to_string()
                .contains(&format!("registered schemes are {listed}")),
            "{e}"
        );
        assert_eq!(algorithm("gauss-seidel").unwrap(), "gauss-seidel");
        // An unknown name in the file is refused as an override's is.
        let mut sys =
            System::from_toml(&format!("algorithm = \"gs\"\n{TWO}"), Path::new("/b")).unwrap();
        let e = apply(&mut sys, &Overrides::default()).unwrap_err();
        assert!(
            e.to_string().contains("unknown coupling scheme \"gs\""),
            "{e}"
        );
        let o = Overrides {
            algorithm: Some("gauss-seidel-reverse".into()),
            ..Overrides::default()
        };
        apply(&mut sys, &o).unwrap();
        assert_eq!(sys.algorithm, "gauss-seidel-reverse");
    }
}
