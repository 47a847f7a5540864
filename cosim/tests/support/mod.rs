//! What the master's tests share: the C test FMUs, built once per test binary, an observer that
//! keeps every row, and the rewriting of an FMU archive.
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

/// Copy the FMU archive `src` to `dst`, each entry through `edit` (its name and bytes in, the new
/// ones out, `None` to drop it), then the entries of `extra`.
pub fn remake(
    src: &Path,
    dst: &Path,
    edit: impl Fn(&str, Vec<u8>) -> Option<(String, Vec<u8>)>,
    extra: &[(&str, &[u8])],
) {
    use std::io::Write;
    let mut zin = zip::ZipArchive::new(std::fs::File::open(src).unwrap()).unwrap();
    let mut zout = zip::ZipWriter::new(std::fs::File::create(dst).unwrap());
    let opts = zip::write::SimpleFileOptions::default();
    for i in 0..zin.len() {
        let mut e = zin.by_index(i).unwrap();
        let name = e.name().unwrap().into_owned();
        let mut data = Vec::new();
        std::io::Read::read_to_end(&mut e, &mut data).unwrap();
        if let Some((n, d)) = edit(&name, data) {
            zout.start_file(n.as_str(), opts).unwrap();
            zout.write_all(&d).unwrap();
        }
    }
    for (n, d) in extra {
        zout.start_file(*n, opts).unwrap();
        zout.write_all(d).unwrap();
    }
    zout.finish().unwrap();
}
