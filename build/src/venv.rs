//! The project-local Python environment: `.venv/` at the repository root, created on first
//! use with `python3 -m venv` and filled from the pinned `requirements.txt`. A stamp file
//! holds the hash of the requirements it was installed from; when requirements.txt
//! changes, the packages are installed again.

use std::path::PathBuf;
use std::process::Command;

use crate::process::{banner, run};
use crate::{read_text, repo_root, write_file, Error, Result};

const STAMP: &str = ".requirements-hash";

pub fn dir() -> PathBuf {
    repo_root().join(".venv")
}

/// The venv's interpreter (it may not exist yet: see [`ensure`]).
pub fn python_path() -> PathBuf {
    dir().join("bin").join("python")
}

/// A command running the venv's Python with matplotlib on its headless backend.
pub fn python() -> Command {
    let mut c = Command::new(python_path());
    c.current_dir(repo_root()).env("MPLBACKEND", "Agg");
    c
}

/// FNV-1a, 64 bit: stable across Rust versions (unlike `DefaultHasher`).
fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Create the venv if it is missing and install the requirements if they changed.
/// Returns the interpreter's path.
pub fn ensure() -> Result<PathBuf> {
    let root = repo_root();
    let req_path = root.join("requirements.txt");
    let req = read_text(&req_path)?;
    let want = format!("{:016x}\n", fnv1a(req.as_bytes()));
    let py = python_path();
    if !py.exists() {
        let base = std::env::var_os("FMU_PYTHON").unwrap_or_else(|| "python3".into());
        banner(&format!(
            "creating the Python venv {} (first use; set FMU_PYTHON to choose the interpreter)",
            dir().display()
        ));
        run(Command::new(&base)
            .current_dir(&root)
            .args(["-m", "venv"])
            .arg(dir()))
        .map_err(|e| {
            Error::Check(format!(
                "{e}\n    cannot create a venv: Python 3 with the venv module is needed \
                 (Debian: apt-get install python3-venv)"
            ))
        })?;
    }
    let stamp = dir().join(STAMP);
    let have = std::fs::read_to_string(&stamp).unwrap_or_default();
    if have != want {
        banner("installing the pinned Python packages of requirements.txt into .venv");
        run(Command::new(&py)
            .current_dir(&root)
            .args([
                "-m",
                "pip",
                "install",
                "--disable-pip-version-check",
                "--no-input",
                "--requirement",
            ])
            .arg(&req_path))?;
        write_file(&stamp, want)?;
    }
    Ok(py)
}
