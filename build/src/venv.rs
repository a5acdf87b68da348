//! The project-local Python environment: `.venv/` at the repository root, made on first use
//! with `python3 -m venv` (or `$FMU_PYTHON -m venv`) and filled from pinned lock files, one
//! per purpose (requirements/*.txt): a command installs only the locks it needs (`package`
//! and `demo` FMPy and matplotlib; `test` also the examples' and the tests' packages).
//!
//! Before it is used the venv is checked whole: its interpreter runs, is a supported version
//! ([`SUPPORTED`]), imports pip, and was made from `$FMU_PYTHON` when that is set. A venv
//! that fails a check is made anew (it is a cache of the locks, nothing else lives there);
//! a `.venv` that is not a venv at all is left alone and the error says what to run.
//! Each installed lock leaves a stamp (a hash of the lock, the interpreter version and
//! the `examples/` package metadata): a lock that changed is installed again, and nothing
//! is downloaded while every stamp matches.

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::Command;

use trilayer_fmu::fnv::fnv1a64;

use crate::process::{banner, run};
use crate::{read_text, repo_root, write_file, Error, Result};

/// One pinned lock file: every package with its version, dependencies included. Installed
/// with `pip install --no-deps` so nothing unpinned comes in, then `pip check`ed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Lock {
    /// Short name, used for the stamp and in messages.
    pub name: &'static str,
    /// Path relative to the repository root.
    pub file: &'static str,
    /// What needs it (shown while installing).
    pub purpose: &'static str,
}

/// FMPy, numpy, matplotlib and their dependencies: `package`, `demo`.
pub const PACKAGE: Lock = Lock {
    name: "package",
    file: "requirements/package.txt",
    purpose: "FMPy and matplotlib, for packaging and the demo",
};
/// Dask distributed, pyarrow and scipy: the parameter studies and the fit of examples/, `bench`.
pub const EXAMPLES: Lock = Lock {
    name: "examples",
    file: "requirements/examples.txt",
    purpose:
        "Dask distributed, pyarrow and scipy, for the parameter studies and the fit of examples/",
};
/// pytest, libcosimpy, ruff: `test`.
pub const TEST: Lock = Lock {
    name: "test",
    file: "requirements/test.txt",
    purpose: "pytest, libcosimpy and ruff, for `cargo fmu test`",
};

/// Every lock of the project (checked by build/tests/venv.rs: pinned, no package twice).
/// A new purpose is one `Lock` constant and one entry here.
pub const ALL: &[Lock] = &[PACKAGE, EXAMPLES, TEST];

/// The locks `cargo fmu test` needs (the tests run the examples and a sweep).
pub const FOR_TEST: &[Lock] = &[PACKAGE, EXAMPLES, TEST];
/// The locks the parameter studies need.
pub const FOR_EXAMPLES: &[Lock] = &[PACKAGE, EXAMPLES];

/// The Python versions the pins have wheels for and the project supports, (major, minor)
/// inclusive. numpy 2.4 and scipy 1.17 need 3.11 or later; the locks are resolved on 3.11.
pub const SUPPORTED: ((u32, u32), (u32, u32)) = ((3, 11), (3, 13));

/// The project's editable package (examples/pyproject.toml: `trilayer_sweep`).
pub const EDITABLE: &str = "examples";

const STAMPS: &str = "fmu-stamps";

/// The environment variable naming the interpreter the venv is made from.
pub const PYTHON_ENV: &str = "FMU_PYTHON";

/// A venv directory and the interpreter it is made from (the project's is
/// [`Venv::project`]).
#[derive(Debug, Clone)]
pub struct Venv {
    pub dir: PathBuf,
    /// The base interpreter, and whether the user chose it (`$FMU_PYTHON`): then an
    /// existing venv made from another interpreter is made anew.
    pub base: OsString,
    pub chosen: bool,
}

/// What an interpreter says about itself.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Probe {
    pub version: (u32, u32, u32),
    /// The real path of the base interpreter (for a venv: the one it was made from).
    pub base: PathBuf,
    pub has_pip: bool,
}

/// The state of a venv directory.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Health {
    /// No such directory: it will be made.
    Missing,
    /// The directory exists but is no venv (no pyvenv.cfg): never touched.
    NotAVenv,
    /// A venv that cannot be used as it is; the reason. It is made anew.
    Broken(String),
    /// Usable.
    Whole(Probe),
}

/// The probe: version, base interpreter, whether pip imports. One line each.
const PROBE: &str = "import os, sys\n\
print('%d.%d.%d' % sys.version_info[:3])\n\
print(os.path.realpath(getattr(sys, '_base_executable', sys.executable)))\n\
try:\n    import pip\n    print('pip')\nexcept Exception:\n    print('no-pip')\n";

/// Run the probe with `python`; an error message if it does not start or answer.
pub fn probe(python: impl AsRef<std::ffi::OsStr>) -> std::result::Result<Probe, String> {
    let python = python.as_ref();
    let out = Command::new(python)
        .args(["-c", PROBE])
        .env_remove("PYTHONHOME")
        .output()
        .map_err(|e| format!("{} does not start: {e}", python.to_string_lossy()))?;
    if !out.status.success() {
        return Err(format!(
            "{} exits with status {}: {}",
            python.to_string_lossy(),
            crate::process::code(out.status),
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let mut lines = text.lines();
    let bad = || {
        format!(
            "{} is not a Python interpreter this tool understands (it printed {:?})",
            python.to_string_lossy(),
            text.trim()
        )
    };
    let version = lines.next().and_then(parse_version).ok_or_else(bad)?;
    let base = PathBuf::from(lines.next().ok_or_else(bad)?);
    let has_pip = lines.next() == Some("pip");
    Ok(Probe {
        version,
        base,
        has_pip,
    })
}

fn parse_version(s: &str) -> Option<(u32, u32, u32)> {
    let mut it = s.trim().split('.').map(|p| p.parse::<u32>().ok());
    Some((it.next()??, it.next()??, it.next()??))
}

/// Is this version one the project supports? Else the sentence saying what is needed.
pub fn check_version(v: (u32, u32, u32)) -> std::result::Result<(), String> {
    let ((a, b), (c, d)) = SUPPORTED;
    if (v.0, v.1) >= (a, b) && (v.0, v.1) <= (c, d) {
        Ok(())
    } else {
        Err(format!(
            "Python {}.{}.{} is not supported: this project needs Python {a}.{b} to {c}.{d} \
             (the pinned numpy and scipy have no wheels for older versions; the locks are \
             resolved on 3.11)",
            v.0, v.1, v.2
        ))
    }
}

/// The interpreter a venv is made from: `$FMU_PYTHON`, else `python3`.
pub fn base_interpreter() -> (OsString, bool) {
    match std::env::var_os(PYTHON_ENV) {
        Some(p) if !p.is_empty() => (p, true),
        _ => ("python3".into(), false),
    }
}

impl Venv {
    /// `.venv/` at the repository root.
    pub fn project() -> Venv {
        let (base, chosen) = base_interpreter();
        Venv {
            dir: repo_root().join(".venv"),
            base,
            chosen,
        }
    }

    /// The venv's interpreter (it may not exist yet).
    pub fn python_path(&self) -> PathBuf {
        self.dir.join("bin").join("python")
    }

    /// Look at the venv: is it there, a venv, and whole?
    pub fn health(&self) -> Health {
        if !self.dir.exists() {
            return Health::Missing;
        }
        if !self.dir.join("pyvenv.cfg").is_file() {
            return Health::NotAVenv;
        }
        let py = self.python_path();
        if !py.exists() {
            return Health::Broken(format!("{} is missing", py.display()));
        }
        match probe(&py) {
            Err(e) => Health::Broken(e),
            Ok(p) if !p.has_pip => Health::Broken(format!("{} cannot import pip", py.display())),
            Ok(p) => match check_version(p.version) {
                Err(e) => Health::Broken(e),
                Ok(()) => Health::Whole(p),
            },
        }
    }

    fn stamp_path(&self, name: &str) -> PathBuf {
        self.dir.join(STAMPS).join(name)
    }

    /// Make the venv from `base` (removing a broken one first).
    fn create(&self, base: &std::ffi::OsStr) -> Result<()> {
        if self.dir.join("pyvenv.cfg").is_file() {
            std::fs::remove_dir_all(&self.dir).map_err(|source| Error::Io {
                path: self.dir.clone(),
                source,
            })?;
        }
        banner(&format!(
            "creating the Python venv {} from {}",
            self.dir.display(),
            base.to_string_lossy()
        ));
        let out = Command::new(base)
            .args(["-m", "venv"])
            .arg(&self.dir)
            .output()
            .map_err(|e| Error::Check(format!("{} does not start: {e}", base.to_string_lossy())))?;
        if !out.status.success() {
            let err = String::from_utf8_lossy(&out.stderr);
            let _ = std::fs::remove_dir_all(&self.dir);
            let hint = if err.contains("ensurepip") || err.contains("No module named venv") {
                "the venv module or its ensurepip is missing; install it: apt-get install python3-venv"
            } else {
                "see the message above"
            };
            return Err(Error::Check(format!(
                "`{} -m venv {}` failed: {}\n    {hint}",
                base.to_string_lossy(),
                self.dir.display(),
                err.trim()
            )));
        }
        Ok(())
    }

    /// Make sure the venv is whole and holds `locks` (and the editable package of
    /// `root/examples` when `root` is given); returns the interpreter.
    pub fn ensure(&self, root: &Path, locks: &[Lock], editable: bool) -> Result<PathBuf> {
        let (base, from_env) = (self.base.clone(), self.chosen);
        let base_probe = || -> Result<Probe> {
            let p = probe(&base).map_err(|e| {
                Error::Check(format!(
                    "{e}\n    Python {}.{} to {}.{} with the venv module is needed: install it \
                     (Debian: apt-get install python3 python3-venv) or set {PYTHON_ENV} to one",
                    SUPPORTED.0 .0, SUPPORTED.0 .1, SUPPORTED.1 .0, SUPPORTED.1 .1
                ))
            })?;
            check_version(p.version).map_err(|e| {
                Error::Check(format!(
                    "{e}\n    {} is {}; set {PYTHON_ENV} to a supported interpreter, e.g. \
                     {PYTHON_ENV}=python3.11 cargo fmu ...",
                    base.to_string_lossy(),
                    if from_env { PYTHON_ENV } else { "the default" }
                ))
            })?;
            Ok(p)
        };
        match self.health() {
            Health::Whole(p) => {
                if from_env {
                    let want = base_probe()?;
                    if want.base != p.base {
                        eprintln!(
                            "    {PYTHON_ENV}={} is {}, but {} was made from {}: making it anew",
                            base.to_string_lossy(),
                            want.base.display(),
                            self.dir.display(),
                            p.base.display()
                        );
                        self.create(&base)?;
                    }
                }
            }
            Health::Missing => {
                let p = base_probe()?;
                eprintln!(
                    "    Python {}.{}.{} ({}); set {PYTHON_ENV} to choose another",
                    p.version.0,
                    p.version.1,
                    p.version.2,
                    p.base.display()
                );
                self.create(&base)?;
            }
            Health::Broken(why) => {
                eprintln!(
                    "    {} cannot be used: {why}: making it anew",
                    self.dir.display()
                );
                base_probe()?;
                self.create(&base)?;
            }
            Health::NotAVenv => {
                return Err(Error::Check(format!(
                    "{dir} exists but is not a Python venv (no pyvenv.cfg); move it away or \
                     remove it (rm -rf {dir}) and run again",
                    dir = self.dir.display()
                )))
            }
        }
        let py = self.python_path();
        let probe = match self.health() {
            Health::Whole(p) => p,
            Health::Broken(why) => {
                return Err(Error::Check(format!(
                    "the new venv {} is not usable: {why}",
                    self.dir.display()
                )))
            }
            h => return Err(Error::Check(format!("{}: {h:?}", self.dir.display()))),
        };
        self.install(root, &py, &probe, locks, editable)?;
        Ok(py)
    }

    /// Install the locks whose stamp does not match, then the editable package.
    fn install(
        &self,
        root: &Path,
        py: &Path,
        probe: &Probe,
        locks: &[Lock],
        editable: bool,
    ) -> Result<()> {
        let tag = format!(
            "python {}.{}.{}\n",
            probe.version.0, probe.version.1, probe.version.2
        );
        let mut stale = Vec::new();
        for lock in locks {
            let text = read_text(&root.join(lock.file))?;
            let want = format!("{tag}{:016x}\n", fnv1a64(text.as_bytes()));
            let have = std::fs::read_to_string(self.stamp_path(lock.name)).unwrap_or_default();
            if have != want {
                stale.push((lock, want, pinned(&text).len()));
            }
        }
        if !stale.is_empty() {
            let names: Vec<String> = stale
                .iter()
                .map(|(l, _, n)| format!("{} ({n} packages: {})", l.file, l.purpose))
                .collect();
            banner(&format!(
                "installing into {}: {} (downloaded once, then cached by pip)",
                self.dir.display(),
                names.join("; ")
            ));
            let mut c = pip(py);
            c.args(["install", "--no-deps", "--progress-bar", "off"]);
            for (lock, _, _) in &stale {
                c.arg("--requirement").arg(root.join(lock.file));
            }
            run(c.current_dir(root))?;
        }
        let meta = root.join(EDITABLE).join("pyproject.toml");
        let editable_want = if editable && meta.is_file() {
            let text = read_text(&meta)?;
            Some(format!("{tag}{:016x}\n", fnv1a64(text.as_bytes())))
        } else {
            None
        };
        let editable_stale = editable_want.as_ref().is_some_and(|want| {
            std::fs::read_to_string(self.stamp_path("editable"))
                .ok()
                .as_ref()
                != Some(want)
        });
        if editable_stale {
            banner(&format!(
                "installing the project's Python package ({}/, editable) into {}",
                EDITABLE,
                self.dir.display()
            ));
            run(pip(py)
                .args([
                    "install",
                    "--no-deps",
                    "--no-build-isolation",
                    "--progress-bar",
                    "off",
                    "--editable",
                ])
                .arg(root.join(EDITABLE))
                .current_dir(root))?;
        }
        if !stale.is_empty() || editable_stale {
            run(pip(py).arg("check").current_dir(root)).map_err(|e| {
                Error::Check(format!(
                    "{e}\n    a lock in requirements/ misses a dependency or pins a wrong \
                     version: add the package pip names above"
                ))
            })?;
            for (lock, want, _) in &stale {
                write_file(&self.stamp_path(lock.name), want)?;
            }
            if let (true, Some(want)) = (editable_stale, editable_want) {
                write_file(&self.stamp_path("editable"), want)?;
            }
        }
        Ok(())
    }
}

fn pip(py: &Path) -> Command {
    let mut c = Command::new(py);
    c.args(["-m", "pip", "--disable-pip-version-check", "--no-input"]);
    c
}

/// The `name==version` lines of a lock (comments and blanks dropped), lower-cased names
/// with `_` and `.` as `-` (PEP 503).
pub fn pinned(lock: &str) -> Vec<(String, String)> {
    lock.lines()
        .map(|l| l.split('#').next().unwrap_or("").trim())
        .filter(|l| !l.is_empty())
        .map(|l| match l.split_once("==") {
            Some((n, v)) => (
                n.trim().to_lowercase().replace(['_', '.'], "-"),
                v.trim().to_string(),
            ),
            None => (l.to_string(), String::new()),
        })
        .collect()
}

/// The project's venv interpreter (it may not exist yet: see [`ensure`]).
pub fn python_path() -> PathBuf {
    Venv::project().python_path()
}

/// A command running the venv's Python with matplotlib on its headless backend.
pub fn python() -> Command {
    let mut c = Command::new(python_path());
    c.current_dir(repo_root()).env("MPLBACKEND", "Agg");
    c
}

/// The project's venv with the package lock and the editable package: what `package` and
/// `demo` need. Returns the interpreter.
pub fn ensure() -> Result<PathBuf> {
    ensure_for(&[PACKAGE])
}

/// The project's venv with `locks` and the editable package. Returns the interpreter.
pub fn ensure_for(locks: &[Lock]) -> Result<PathBuf> {
    Venv::project().ensure(&repo_root(), locks, true)
}
