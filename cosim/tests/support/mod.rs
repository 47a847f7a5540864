//! What the master's tests of the C test FMUs share: the FMUs, built once per test binary, and an
//! observer that keeps every row.
#![allow(dead_code)]

use cosim::{Error, Observer};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The folder with the C test FMUs of `test-fmus`, built once per test binary into the target's
/// temporary folder `dir`.
pub fn fmus(dir: &str) -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(dir);
        test_fmus::build(&dir).expect("the C test FMUs build");
        dir
    })
}

/// Every row a run reports.
#[derive(Default)]
pub struct Rows {
    pub columns: Vec<String>,
    pub rows: Vec<(f64, Vec<f64>)>,
}

impl Observer for Rows {
    fn start(&mut self, columns: &[String]) -> Result<(), Error> {
        self.columns = columns.to_vec();
        Ok(())
    }
    fn row(&mut self, time: f64, values: &[f64]) -> Result<(), Error> {
        self.rows.push((time, values.to_vec()));
        Ok(())
    }
}

impl Rows {
    /// One recorded column by name.
    pub fn column(&self, name: &str) -> Vec<f64> {
        let k = self
            .columns
            .iter()
            .position(|c| c == name)
            .unwrap_or_else(|| panic!("no column {name} in {:?}", self.columns));
        self.rows.iter().map(|r| r.1[k]).collect()
    }
    /// The times of the rows.
    pub fn times(&self) -> Vec<f64> {
        self.rows.iter().map(|r| r.0).collect()
    }
}
