//! A co-simulation system as data.
//!
//! - [`system`]: instances (an FMU file, parameters and start values), connections, the time grid,
//!   the coupling scheme and what to record, read from the master's TOML system files;
//! - [`ssp`]: the same read from and written to an SSP 1.0 archive (`SystemStructure.ssd`, `.ssv`
//!   parameter sets, the FMUs inside);
//! - [`archive`]: extraction of ZIP archives (SSP and FMU) with limits on names, sizes and counts.
//!
//! The master (`cosim`) runs what this crate reads; the packager (`build-fmu`) writes the SSP of the
//! HAUV system from the same system file the master runs. Neither side hard-codes the wiring.
#![forbid(unsafe_code)]

pub mod archive;
pub mod ssp;
pub mod system;

pub use system::{Algorithm, Connection, InstanceSpec, Port, System, Value};

use std::path::PathBuf;

/// What can be wrong with a system description or an archive.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A bad archive.
    #[error("{path}: {reason}")]
    Archive {
        /// The archive.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// A bad system description (TOML, SSD, SSV) or assignment.
    #[error("{0}")]
    System(String),
    /// Input/output.
    #[error("{0}")]
    Io(String),
}
