//! Which toolchain builds a Rust target here, and what to install when none does.
//!
//! For each target the tool takes, in this order:
//! 1. the toolchain running `cargo fmu` (rustup's, normally) when it has the target's std
//!    (the host, or after `rustup target add <target>`);
//! 2. Debian's `rustc-web` + `cargo-web` with the std source `rust-web-src`, which build
//!    std for the target from source (`-Zbuild-std`, enabled on a stable compiler by
//!    `RUSTC_BOOTSTRAP=1`). This is how a machine without internet for rustup builds
//!    every target: the first build of std takes minutes, then it is cached in target/.
//!
//! Each target also needs a linker: the host's `cc` for linux64, mingw-w64 for win64,
//! `aarch64-linux-gnu-gcc` for AArch64 Linux, and zig (through cargo-zigbuild, both from
//! PyPI, pinned in scripts/cross-requirements.txt) for the two macOS slices.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::process::{cargo, target_dir};
use crate::tools::INSTALL_SCRIPT;

/// Where a target's std comes from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum StdSource {
    /// Precompiled, shipped with the toolchain (host, or `rustup target add`).
    Installed,
    /// Built from the std source with `-Zbuild-std` (Debian's rust-web-src).
    BuildStd,
}

/// How a target is linked.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Linker {
    /// The toolchain's default (`cc` for the host).
    Default,
    /// A cross gcc, passed as `CARGO_TARGET_<TRIPLE>_LINKER`.
    Gcc(PathBuf),
    /// zig as the linker, through `cargo-zigbuild` (macOS).
    Zig { cargo_zigbuild: PathBuf },
}

/// Everything needed to build one Rust target.
#[derive(Clone, Debug)]
pub struct TargetToolchain {
    pub target: &'static str,
    /// The cargo to run.
    pub cargo: PathBuf,
    /// The rustc that cargo must use (`RUSTC`), `None` for cargo's own.
    pub rustc: Option<PathBuf>,
    pub std: StdSource,
    pub linker: Linker,
}

impl TargetToolchain {
    /// One line saying which toolchain builds this target.
    pub fn describe(&self) -> String {
        let rustc = self
            .rustc
            .as_deref()
            .map(|p| p.display().to_string())
            .unwrap_or_else(|| "rustc".into());
        let version = rustc_version(self.rustc.as_deref());
        let std = match self.std {
            StdSource::Installed => "its installed std".to_string(),
            StdSource::BuildStd => "std built from source (-Zbuild-std, RUSTC_BOOTSTRAP=1)".into(),
        };
        let linker = match &self.linker {
            Linker::Default => "the default linker".to_string(),
            Linker::Gcc(p) => format!("linker {}", p.display()),
            Linker::Zig { .. } => "zig as linker (cargo-zigbuild)".into(),
        };
        format!("{}: {rustc} ({version}) with {std}, {linker}", self.target)
    }
}

/// What is missing for a target, and how to get it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Missing {
    pub target: &'static str,
    pub what: String,
    /// The command that installs it on this machine (Debian, root) or with rustup.
    pub install: String,
}

impl std::fmt::Display for Missing {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}: {}; install with: {}",
            self.target, self.what, self.install
        )
    }
}

/// Debian's rustc-web installs here (rustup's proxies come first on PATH).
const DEBIAN_RUSTC: &str = "/usr/bin/rustc";
const DEBIAN_CARGO: &str = "/usr/bin/cargo";

/// The project-local venv holding zig and cargo-zigbuild.
pub fn cross_venv() -> PathBuf {
    target_dir().join("cross").join("venv")
}

fn rustc_version(rustc: Option<&Path>) -> String {
    let mut c = Command::new(rustc.map(Path::as_os_str).unwrap_or("rustc".as_ref()));
    c.arg("--version");
    match c.output() {
        Ok(o) if o.status.success() => String::from_utf8_lossy(&o.stdout).trim().to_string(),
        _ => "version unknown".into(),
    }
}

/// Does `rustc` (None: the one on PATH) have a precompiled std for `target`?
fn has_std(rustc: Option<&Path>, target: &str) -> bool {
    let mut c = Command::new(rustc.map(Path::as_os_str).unwrap_or("rustc".as_ref()));
    c.args(["--print", "target-libdir", "--target", target]);
    let Ok(out) = c.output() else { return false };
    if !out.status.success() {
        return false;
    }
    let dir = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    std::fs::read_dir(dir)
        .map(|entries| {
            entries
                .flatten()
                .any(|e| e.file_name().to_string_lossy().starts_with("libstd-"))
        })
        .unwrap_or(false)
}

/// Does `rustc`'s sysroot hold the std source (what -Zbuild-std compiles)?
fn has_std_source(rustc: &Path) -> bool {
    let Ok(out) = Command::new(rustc).args(["--print", "sysroot"]).output() else {
        return false;
    };
    let sysroot = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    sysroot
        .join("lib/rustlib/src/rust/library/std/Cargo.toml")
        .exists()
}

/// Does `rustc`'s sysroot hold rust-objcopy (Debian: rust-web-llvm)?
fn rust_objcopy(rustc: &Path) -> bool {
    let Ok(out) = Command::new(rustc).args(["--print", "sysroot"]).output() else {
        return false;
    };
    let sysroot = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    sysroot
        .join("lib/rustlib/x86_64-unknown-linux-gnu/bin/rust-objcopy")
        .is_file()
}

/// The first of `names` found on PATH, as a full path.
pub fn find_program(names: &[&str]) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    for name in names {
        for dir in std::env::split_paths(&path) {
            let p = dir.join(name);
            if p.is_file() {
                return Some(p);
            }
        }
    }
    None
}

/// `llvm-lipo`, or the newest versioned one (Debian installs `llvm-lipo-14`, ...).
pub fn find_llvm_tool(tool: &str) -> Option<PathBuf> {
    if let Some(p) = find_program(&[tool]) {
        return Some(p);
    }
    let path = std::env::var_os("PATH")?;
    let mut best: Option<(u32, PathBuf)> = None;
    for dir in std::env::split_paths(&path) {
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            let Some(v) = name.strip_prefix(tool).and_then(|r| r.strip_prefix('-')) else {
                continue;
            };
            if let Ok(v) = v.parse::<u32>() {
                if best.as_ref().is_none_or(|(b, _)| v > *b) {
                    best = Some((v, e.path()));
                }
            }
        }
    }
    best.map(|(_, p)| p)
}

fn install_hint(target: &str) -> String {
    let rustup = format!("`rustup target add {target}`");
    let linker = match target {
        "x86_64-pc-windows-gnu" => " and apt-get install gcc-mingw-w64-x86-64-win32",
        "aarch64-unknown-linux-gnu" => {
            " and apt-get install gcc-aarch64-linux-gnu libc6-dev-arm64-cross"
        }
        t if t.ends_with("apple-darwin") => {
            " and pip install ziglang cargo-zigbuild (pinned in scripts/cross-requirements.txt)"
        }
        _ => "",
    };
    format!("`bash {INSTALL_SCRIPT}` (offline Debian route: rustc-web, cargo-web, rust-web-src, rust-web-llvm), or {rustup}{linker}")
}

/// The linker of `target`, or what is missing.
fn linker(target: &'static str) -> Result<Linker, Missing> {
    let missing = |what: &str| Missing {
        target,
        what: what.into(),
        install: install_hint(target),
    };
    match target {
        "x86_64-unknown-linux-gnu" => Ok(Linker::Default),
        "x86_64-pc-windows-gnu" => find_program(&["x86_64-w64-mingw32-gcc"])
            .map(Linker::Gcc)
            .ok_or_else(|| {
                missing("no linker x86_64-w64-mingw32-gcc (Debian gcc-mingw-w64-x86-64-win32)")
            }),
        "aarch64-unknown-linux-gnu" => find_program(&["aarch64-linux-gnu-gcc"])
            .map(Linker::Gcc)
            .ok_or_else(|| {
                missing("no linker aarch64-linux-gnu-gcc (Debian gcc-aarch64-linux-gnu)")
            }),
        _ => {
            let venv_bin = cross_venv().join("bin");
            let zigbuild = venv_bin.join("cargo-zigbuild");
            let zigbuild = if zigbuild.is_file() {
                Some(zigbuild)
            } else {
                find_program(&["cargo-zigbuild"])
            };
            let zig = venv_bin.join("python-zig").is_file() || find_program(&["zig"]).is_some();
            match zigbuild {
                Some(cargo_zigbuild) if zig => Ok(Linker::Zig { cargo_zigbuild }),
                _ => Err(missing(&format!(
                    "no zig + cargo-zigbuild (looked in {} and on PATH)",
                    venv_bin.display()
                ))),
            }
        }
    }
}

/// The toolchain that builds `target` here, or what to install.
pub fn find(target: &'static str) -> Result<TargetToolchain, Missing> {
    let linker = linker(target)?;
    let own_cargo = cargo().get_program().into();
    let rustc_env = std::env::var_os("RUSTC").map(PathBuf::from);
    if has_std(rustc_env.as_deref(), target) {
        return Ok(TargetToolchain {
            target,
            cargo: own_cargo,
            rustc: rustc_env,
            std: StdSource::Installed,
            linker,
        });
    }
    let (rustc, cargo) = (PathBuf::from(DEBIAN_RUSTC), PathBuf::from(DEBIAN_CARGO));
    if rustc.is_file() && cargo.is_file() && has_std_source(&rustc) {
        // rustc-web strips the Apple targets with its own rust-objcopy (rust-web-llvm).
        if target.ends_with("apple-darwin") && !rust_objcopy(&rustc) {
            return Err(Missing {
                target,
                what: "Debian's rustc-web has no rust-objcopy, which strips the Apple targets \
                       (Debian rust-web-llvm)"
                    .into(),
                install: install_hint(target),
            });
        }
        return Ok(TargetToolchain {
            target,
            cargo,
            rustc: Some(rustc),
            std: StdSource::BuildStd,
            linker,
        });
    }
    Err(Missing {
        target,
        what: "no Rust std for this target (rustup has not added it, and Debian's \
               rustc-web with rust-web-src is not installed)"
            .into(),
        install: install_hint(target),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_host_target_builds_with_the_running_toolchain() {
        let t = find("x86_64-unknown-linux-gnu");
        if std::env::consts::ARCH == "x86_64" && std::env::consts::OS == "linux" {
            let t = t.map_err(|m| m.to_string());
            assert_eq!(
                t.map(|t| (t.std, t.linker)),
                Ok((StdSource::Installed, Linker::Default))
            );
        }
    }

    #[test]
    fn every_install_hint_names_the_script_and_rustup() {
        for target in [
            "x86_64-pc-windows-gnu",
            "aarch64-apple-darwin",
            "aarch64-unknown-linux-gnu",
        ] {
            let hint = install_hint(target);
            assert!(
                hint.contains(INSTALL_SCRIPT) && hint.contains(target),
                "{hint}"
            );
        }
        assert!(install_hint("x86_64-pc-windows-gnu").contains("gcc-mingw-w64-x86-64"));
    }
}
