//! A co-simulation system as data.
//!
//! - [`system`]: instances (an FMU file, parameters and start values), connections, the time grid,
//!   the coupling scheme and what to record, read from the master's TOML system files;
//! - [`ssp`]: the same read from and written to an SSP 1.0 archive (`SystemStructure.ssd`, `.ssv`
//!   parameter sets, the FMUs inside);
//! - [`osp`]: the same written as OSP-IS (`OspSystemStructure.xml` and the FMUs' variable groups)
//!   for libcosim and the Open Simulation Platform's tools;
//! - [`archive`]: extraction of ZIP archives (SSP and FMU) with limits on names, sizes and counts.
//!
//! The master (`cosim`) runs what this crate reads; the packager (`build-fmu`) writes the SSP of the
//! HAUV system from the same system file the master runs. Neither side hard-codes the wiring.
#![forbid(unsafe_code)]

pub mod archive;
pub mod osp;
pub mod ssp;
pub mod system;

pub use system::{Connection, InstanceSpec, Port, SolverSpec, System, Transformation, Value};

use std::path::PathBuf;

/// What can be wrong with a system description or an archive. The variants that wrap another
/// error keep it as their [`source`](std::error::Error::source).
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A bad archive (a name, size or count outside the limits, or an entry that is not readable).
    #[error("{path}: {reason}")]
    Archive {
        /// The archive.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// A system file or parameter set that cannot be read.
    #[error("cannot read {path}: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A TOML system file that does not parse.
    #[error("{}{source}", file_prefix(.file))]
    Toml {
        /// The file, when the text came from one.
        file: Option<PathBuf>,
        /// The parser's error.
        source: toml::de::Error,
    },
    /// An SSD or SSV file that is not well-formed XML.
    #[error("{path}: {source}")]
    Xml {
        /// The file.
        path: PathBuf,
        /// The parser's error.
        source: quick_xml::Error,
    },
    /// A bad system description (TOML, SSD, SSV) or assignment.
    #[error("{0}")]
    System(String),
    /// Writing an archive or a temporary folder failed.
    #[error("{context}: {source}")]
    Io {
        /// What was being written.
        context: String,
        /// Why it failed.
        source: std::io::Error,
    },
    /// The ZIP writer failed.
    #[error("{context}: {source}")]
    Zip {
        /// What was being written.
        context: String,
        /// Why it failed.
        source: zip::result::ZipError,
    },
}

fn file_prefix(file: &Option<PathBuf>) -> String {
    file.as_ref()
        .map(|f| format!("{}: ", f.display()))
        .unwrap_or_default()
}
