//! fmu-build: the packager and developer driver of the TrilayerActuator FMU.
//!
//! `cargo fmu <command>` (alias in `.cargo/config.toml`) runs `src/main.rs`, which hands
//! off to the modules here:
//! - [`model_description`]: the FMI 2.0 and FMI 3.0 modelDescription.xml from
//!   `trilayer_fmu::variables` (codegen);
//! - [`variables_md`]: docs/variables.md, the generated variable table;
//! - [`experiment`]: the default experiment and its reference result, computed by the
//!   safe simulation core (no Python);
//! - [`docs`]: documentation/index.html of the FMU;
//! - [`archive`]: the FMU zip, laid out as FMI 2.0 §2.3 wants it;
//! - [`platforms`]: the per-platform builds (linux64, win64, darwin64, aarch64-linux), their
//!   toolchains and the checks of every binary;
//! - [`venv`]: the project-local Python venv from the pinned locks in requirements/;
//! - [`tools`]: the programs of scripts/tools.txt (what scripts/install-tools.sh installs);
//! - [`commands`]: `codegen`, `package`, `demo`, `test`, `bench`.

pub mod archive;
pub mod commands;
pub mod docs;
pub mod experiment;
pub mod log_categories;
pub mod model_description;
pub mod platforms;
pub mod process;
pub mod tools;
pub mod variables_md;
pub mod venv;

use std::path::{Path, PathBuf};

pub use trilayer_fmu::interface::MODEL_IDENTIFIER;

/// An FMI version: where the two FMUs differ in shape, one function takes this.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fmi {
    V2,
    V3,
}

/// What went wrong in a build step; printed by `main` and turned into exit code 1.
#[derive(Debug)]
pub enum Error {
    /// A file could not be read or written.
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// A command could not be started or exited unsuccessfully.
    Command { what: String, detail: String },
    /// A check failed (drift, validation, ...); the message says what and how to fix it.
    Check(String),
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Error::Io { path, source } => write!(f, "{}: {source}", path.display()),
            Error::Command { what, detail } => write!(f, "{what} failed: {detail}"),
            Error::Check(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for Error {}

pub type Result<T> = std::result::Result<T, Error>;

/// The repository root (the parent of `build/`).
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from(".."))
}

/// `std::fs::read_to_string` with the path in the error.
pub fn read_text(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Write a file, creating its parent directories.
pub fn write_file(path: &Path, contents: impl AsRef<[u8]>) -> Result<()> {
    let io = |source| Error::Io {
        path: path.to_path_buf(),
        source,
    };
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(io)?;
    }
    std::fs::write(path, contents).map_err(io)
}
