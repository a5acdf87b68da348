//! The platforms the FMU is built for: their Rust targets, FMI folders and library names,
//! the toolchain that builds each one here ([`toolchain`]), the build itself ([`build`])
//! and the checks of every binary ([`inspect`]).
//!
//! | platform      | Rust target(s)                             | FMI 2.0 folder    | FMI 3.0 folder(s)               |
//! |---------------|--------------------------------------------|-------------------|---------------------------------|
//! | linux64       | x86_64-unknown-linux-gnu                   | binaries/linux64  | binaries/x86_64-linux           |
//! | win64         | x86_64-pc-windows-gnu                      | binaries/win64    | binaries/x86_64-windows         |
//! | darwin64      | x86_64-apple-darwin + aarch64-apple-darwin | binaries/darwin64 | x86_64-darwin, aarch64-darwin   |
//! | aarch64-linux | aarch64-unknown-linux-gnu                  | none              | binaries/aarch64-linux          |
//!
//! darwin64 is one universal Mach-O in FMI 2.0: it has a single darwin64 folder, and FMPy
//! (like most FMI 2 importers) looks there on Apple Silicon too. FMI 3.0 has a folder per
//! architecture, so the FMI 3.0 FMU ships the two slices the universal binary is made of,
//! each in its own folder. FMI 2.0 has no folder for AArch64 Linux, so that build goes into
//! the FMI 3.0 FMU only.

pub mod build;
pub mod driver;
pub mod inspect;
pub mod testing;
pub mod toolchain;
pub mod wine;

use crate::{Error, Result, MODEL_IDENTIFIER};

/// One platform of the FMU.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Platform {
    Linux64,
    Win64,
    Darwin64,
    Aarch64Linux,
}

/// The minimum macOS of each darwin slice, set on purpose (the linker would stamp the
/// SDK it knows, e.g. macOS 15): 10.12 is the oldest macOS Rust's std supports on x86-64,
/// 11.0 the first macOS on Apple Silicon.
pub const MACOS_MIN_X86_64: &str = "10.12";
pub const MACOS_MIN_ARM64: &str = "11.0";

impl Platform {
    /// Every platform built and tested by `cargo fmu test`.
    pub const ALL: [Platform; 4] = [
        Platform::Linux64,
        Platform::Win64,
        Platform::Darwin64,
        Platform::Aarch64Linux,
    ];
    /// The platforms packaged into the FMI 2.0 FMU by default.
    pub const FMU: [Platform; 3] = [Platform::Linux64, Platform::Win64, Platform::Darwin64];

    /// The name used on the command line (`--platforms linux64,win64`).
    pub fn name(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
            Platform::Darwin64 => "darwin64",
            Platform::Aarch64Linux => "aarch64-linux",
        }
    }

    /// The folder under `binaries/` of an FMI 2.0 FMU, if FMI 2.0 has one.
    pub fn fmi2_folder(self) -> Option<&'static str> {
        match self {
            Platform::Aarch64Linux => None,
            p => Some(p.name()),
        }
    }

    /// The folders under `binaries/` of an FMI 3.0 FMU, one per Rust target of
    /// [`Platform::rust_targets`] (darwin64: one per slice, in the same order).
    pub fn fmi3_folders(self) -> &'static [&'static str] {
        match self {
            Platform::Linux64 => &["x86_64-linux"],
            Platform::Win64 => &["x86_64-windows"],
            Platform::Darwin64 => &["x86_64-darwin", "aarch64-darwin"],
            Platform::Aarch64Linux => &["aarch64-linux"],
        }
    }

    /// The Rust targets that make up the binary (two slices for darwin64).
    pub fn rust_targets(self) -> &'static [&'static str] {
        match self {
            Platform::Linux64 => &["x86_64-unknown-linux-gnu"],
            Platform::Win64 => &["x86_64-pc-windows-gnu"],
            Platform::Darwin64 => &["x86_64-apple-darwin", "aarch64-apple-darwin"],
            Platform::Aarch64Linux => &["aarch64-unknown-linux-gnu"],
        }
    }

    /// The library's file name inside the FMU (FMI 2.0 §2.3: `<modelIdentifier>.<ext>`).
    pub fn library_name(self) -> String {
        let ext = match self {
            Platform::Linux64 | Platform::Aarch64Linux => "so",
            Platform::Win64 => "dll",
            Platform::Darwin64 => "dylib",
        };
        format!("{MODEL_IDENTIFIER}.{ext}")
    }

    /// The platform of the machine running this tool, if it is one of ours.
    pub fn host() -> Option<Platform> {
        match (std::env::consts::OS, std::env::consts::ARCH) {
            ("linux", "x86_64") => Some(Platform::Linux64),
            ("windows", "x86_64") => Some(Platform::Win64),
            ("macos", _) => Some(Platform::Darwin64),
            ("linux", "aarch64") => Some(Platform::Aarch64Linux),
            _ => None,
        }
    }

    pub fn parse(name: &str) -> Option<Platform> {
        Platform::ALL.into_iter().find(|p| p.name() == name)
    }

    /// `linux64,win64` → the platforms, in the canonical order, without repeats.
    pub fn parse_list(list: &str) -> Result<Vec<Platform>> {
        let mut out = Vec::new();
        for name in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let p = Platform::parse(name).ok_or_else(|| {
                Error::Check(format!(
                    "unknown platform {name:?}: choose from {}",
                    Platform::ALL.map(Platform::name).join(", ")
                ))
            })?;
            if !out.contains(&p) {
                out.push(p);
            }
        }
        if out.is_empty() {
            return Err(Error::Check("--platforms names no platform".into()));
        }
        out.sort();
        Ok(out)
    }
}

impl std::fmt::Display for Platform {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_list_is_parsed_sorted_and_without_repeats() {
        let p = Platform::parse_list("darwin64, linux64,darwin64").map_err(|e| e.to_string());
        assert_eq!(p, Ok(vec![Platform::Linux64, Platform::Darwin64]));
    }

    #[test]
    fn an_unknown_platform_is_an_error_naming_the_choices() {
        let e = Platform::parse_list("linux64,win32")
            .map(|_| ())
            .map_err(|e| e.to_string());
        let Err(e) = e else { panic!("win32 accepted") };
        assert!(
            e.contains("\"win32\"") && e.contains("aarch64-linux"),
            "{e}"
        );
        assert!(Platform::parse_list(" , ").is_err());
    }

    #[test]
    fn only_fmi2_platforms_have_a_folder() {
        for p in Platform::ALL {
            assert_eq!(p.fmi2_folder().is_some(), Platform::FMU.contains(&p), "{p}");
        }
        assert_eq!(Platform::Win64.library_name(), "TrilayerActuator.dll");
        for p in Platform::ALL {
            assert_eq!(p.fmi3_folders().len(), p.rust_targets().len(), "{p}");
        }
    }
}
