//! Building the FMU's library for one platform: the cdylib alone (`cargo rustc
//! --crate-type cdylib`, so the release profile's fat LTO applies: cargo skips LTO when
//! `rlib` is built beside it), release profile, stripped, with the artifact found in
//! cargo's own `--message-format=json` output.
//!
//! Every Rust target builds in its own cargo target directory,
//! `target/platforms/cargo/<target>/` (apart from `target/release/`, so that the packaging
//! build never invalidates the rlib + cdylib build of `cargo test`, and the std built by
//! `-Zbuild-std` stays cached between runs). Apart from each other too: cargo locks the
//! host directory of a target directory for the whole build, so two builds sharing one
//! would run one after the other. [`build_all`] builds the targets two at a time: the
//! release profile's single codegen unit and fat LTO keep one core busy for most of a
//! build, so one build alone leaves the other core idle.
//!
//! darwin64 is two builds, x86_64 and arm64, each with its own minimum macOS
//! (`MACOSX_DEPLOYMENT_TARGET`) and the install name `@rpath/TrilayerActuator.dylib` given
//! to the linker (so the arm64 slice's ad-hoc signature, made by the linker, covers it),
//! merged into one universal Mach-O by `llvm-lipo`.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use super::toolchain::{self, Linker, Missing, StdSource, TargetToolchain};
use super::{Platform, MACOS_MIN_ARM64, MACOS_MIN_X86_64};
use crate::process::{describe, run, stream, target_dir};
use crate::{Error, Result, MODEL_IDENTIFIER};

/// One platform's built library.
#[derive(Clone, Debug)]
pub struct Built {
    pub platform: Platform,
    /// The library as it goes into the FMU: `target/platforms/out/<platform>/<name>`.
    pub library: PathBuf,
    /// The library of each Rust target, in [`Platform::rust_targets`] order (darwin64: the
    /// two slices the universal binary is made of; otherwise `library` itself).
    pub slices: Vec<PathBuf>,
    /// The toolchain of each Rust target, one line each.
    pub toolchains: Vec<String>,
    /// Seconds its builds took, summed over its slices (other builds ran beside them).
    pub seconds: f64,
}

/// The directory of the per-platform builds: their cargo target directories, the
/// libraries as they go into the FMU (`out/`), the C drivers and the Wine prefix.
pub fn platforms_dir() -> PathBuf {
    target_dir().join("platforms")
}

/// The cargo target directory of one Rust target (see the module comment).
pub fn cargo_target_dir(target: &str) -> PathBuf {
    platforms_dir().join("cargo").join(target)
}

/// Where the build of one Rust target writes cargo's messages (printed when it is done).
fn log_path(target: &str) -> PathBuf {
    platforms_dir().join("logs").join(format!("{target}.log"))
}

/// The toolchains of `platform`, or everything that is missing for it.
pub fn toolchains(platform: Platform) -> std::result::Result<Vec<TargetToolchain>, Vec<Missing>> {
    let mut found = Vec::new();
    let mut missing = Vec::new();
    for &target in platform.rust_targets() {
        match toolchain::find(target) {
            Ok(t) => found.push(t),
            Err(m) => missing.push(m),
        }
    }
    if platform == Platform::Darwin64 && toolchain::find_llvm_tool("llvm-lipo").is_none() {
        missing.push(Missing {
            target: "darwin64",
            what: "no llvm-lipo (merges the two slices)".into(),
            install: "apt-get install rust-web-llvm (its llvm-22), or llvm".into(),
        });
    }
    if missing.is_empty() {
        Ok(found)
    } else {
        Err(missing)
    }
}

/// The error for a platform that cannot be built here.
pub fn missing_error(platform: Platform, missing: &[Missing]) -> Error {
    let lines: Vec<String> = missing.iter().map(|m| format!("    {m}")).collect();
    Error::Check(format!(
        "cannot build {platform} here:\n{}\n    (or leave it out: cargo fmu package --platforms linux64)",
        lines.join("\n")
    ))
}

/// `CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER` for `x86_64-pc-windows-gnu`.
fn target_env(target: &str, key: &str) -> String {
    format!(
        "CARGO_TARGET_{}_{key}",
        target.to_uppercase().replace('-', "_")
    )
}

/// The cargo command building the cdylib of `t.target`.
fn cargo_command(t: &TargetToolchain) -> Command {
    let mut c = match &t.linker {
        Linker::Zig { cargo_zigbuild } => {
            let mut c = Command::new(cargo_zigbuild);
            c.arg("rustc");
            // cargo-zigbuild runs the cargo named by CARGO; zig comes from the venv's Python
            // (`python3 -m ziglang`), so the venv's bin goes first on PATH.
            c.env("CARGO", &t.cargo);
            let venv_bin = toolchain::cross_venv().join("bin");
            let path = std::env::var_os("PATH").unwrap_or_default();
            let mut dirs = vec![venv_bin];
            dirs.extend(std::env::split_paths(&path));
            if let Ok(p) = std::env::join_paths(dirs) {
                c.env("PATH", p);
            }
            c
        }
        _ => {
            let mut c = Command::new(&t.cargo);
            c.arg("rustc");
            c
        }
    };
    c.current_dir(crate::repo_root());
    c.args([
        "--release",
        "-p",
        "trilayer-fmu",
        "--lib",
        "--crate-type",
        "cdylib",
    ])
    .args(["--target", t.target])
    .arg("--target-dir")
    .arg(cargo_target_dir(t.target))
    .arg("--message-format=json-render-diagnostics");
    // The release profile as Cargo.toml has it (fat LTO, one codegen unit), whatever the
    // environment says (`cargo fmu test` relaxes both for its test build), and stripped.
    c.env_remove("CARGO_PROFILE_RELEASE_LTO")
        .env_remove("CARGO_PROFILE_RELEASE_CODEGEN_UNITS")
        .env("CARGO_PROFILE_RELEASE_STRIP", "symbols");
    if let Some(rustc) = &t.rustc {
        c.env("RUSTC", rustc);
    }
    if t.std == StdSource::BuildStd {
        c.env("RUSTC_BOOTSTRAP", "1")
            .arg("-Zbuild-std=std,panic_abort");
    }
    if let Linker::Gcc(gcc) = &t.linker {
        c.env(target_env(t.target, "LINKER"), gcc);
    }
    match t.target {
        "x86_64-apple-darwin" => {
            c.env("MACOSX_DEPLOYMENT_TARGET", MACOS_MIN_X86_64);
        }
        "aarch64-apple-darwin" => {
            c.env("MACOSX_DEPLOYMENT_TARGET", MACOS_MIN_ARM64);
        }
        _ => {}
    }
    if t.target.ends_with("apple-darwin") {
        // zig's Mach-O linker ignores the exported-symbols list rustc gives a cdylib (ld64
        // honours it), so every global symbol would be exported, std's internal ones too:
        // give Rust-level symbols hidden visibility instead (unstable flag, hence
        // RUSTC_BOOTSTRAP; it applies to the std built with -Zbuild-std as well).
        c.env("RUSTC_BOOTSTRAP", "1").env(
            target_env(t.target, "RUSTFLAGS"),
            "-Zdefault-visibility=hidden",
        );
        c.args([
            "--",
            "-C",
            &format!("link-arg=-Wl,-install_name,@rpath/{MODEL_IDENTIFIER}.dylib"),
        ]);
    }
    c
}

/// The cdylib of trilayer_fmu among the artifacts cargo reported on stdout (JSON, one
/// message a line).
pub fn cdylib_from_messages(stdout: &str) -> Option<PathBuf> {
    let cdylib = |m: serde_json::Value| -> Option<PathBuf> {
        let kinds = m["target"]["kind"].as_array()?;
        let ours = m["reason"] == "compiler-artifact"
            && m["target"]["name"] == "trilayer_fmu"
            && kinds.iter().any(|k| k == "cdylib");
        let files = m["filenames"].as_array().filter(|_| ours)?;
        files
            .iter()
            .filter_map(serde_json::Value::as_str)
            .find(|f| [".so", ".dll", ".dylib"].iter().any(|e| f.ends_with(e)))
            .map(PathBuf::from)
    };
    stdout
        .lines()
        .rev()
        .filter_map(|l| serde_json::from_str(l).ok())
        .find_map(cdylib)
}

/// One Rust target built: its cdylib and how long the build took.
struct TargetBuild {
    library: Result<PathBuf>,
    seconds: f64,
}

/// Build one Rust target, cargo's diagnostics streamed as they come, each line after
/// `[target]` (two builds run at once), and kept in [`log_path`].
fn build_target(t: &TargetToolchain) -> TargetBuild {
    let started = Instant::now();
    let mut c = cargo_command(t);
    let prefix = format!("    [{}] ", t.target);
    eprintln!("{prefix}{}\n{prefix}$ {}", t.describe(), describe(&c));
    let library = stream(&mut c, &prefix, Some(&log_path(t.target))).and_then(|messages| {
        cdylib_from_messages(&messages).ok_or_else(|| {
            Error::Check(format!(
                "cargo reported no cdylib of trilayer_fmu for {} (its JSON messages name none)",
                t.target
            ))
        })
    });
    TargetBuild {
        library,
        seconds: started.elapsed().as_secs_f64(),
    }
}

fn copy(from: &Path, to: &Path) -> Result<()> {
    if let Some(dir) = to.parent() {
        std::fs::create_dir_all(dir).map_err(|source| Error::Io {
            path: dir.to_path_buf(),
            source,
        })?;
    }
    std::fs::copy(from, to)
        .map(|_| ())
        .map_err(|source| Error::Io {
            path: from.to_path_buf(),
            source,
        })
}

/// How many Rust targets [`build_all`] builds at once: one per core, at most two (each
/// cargo runs its own jobs on every core as well; more would only share the same cores).
fn lanes(targets: usize) -> usize {
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    cores.clamp(1, 2).min(targets.max(1))
}

/// Build every platform of `platforms` (each with its toolchains, from [`toolchains`]),
/// [`lanes`] Rust targets at a time, those that build std from source first (the longest);
/// cargo's output of each target is printed when it is done. The first error, after every
/// build has ended.
pub fn build_all(platforms: &[(Platform, Vec<TargetToolchain>)]) -> Result<Vec<Built>> {
    let mut tasks: Vec<(usize, usize, &TargetToolchain)> = Vec::new();
    for (i, (_, toolchains)) in platforms.iter().enumerate() {
        for (j, t) in toolchains.iter().enumerate() {
            tasks.push((i, j, t));
        }
    }
    // Stable: the platforms' order within each kind.
    tasks.sort_by_key(|&(_, _, t)| t.std != StdSource::BuildStd);
    let lanes = lanes(tasks.len());
    if lanes > 1 {
        eprintln!(
            "    building {} Rust targets, {lanes} at a time (each line after its target)",
            tasks.len()
        );
    }
    let next = AtomicUsize::new(0);
    let done: Mutex<Vec<Option<TargetBuild>>> =
        Mutex::new((0..tasks.len()).map(|_| None).collect());
    std::thread::scope(|s| {
        for _ in 0..lanes {
            s.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::SeqCst);
                let Some(&(_, _, t)) = tasks.get(k) else {
                    break;
                };
                let b = build_target(t);
                let mut done = done.lock().unwrap_or_else(|p| p.into_inner());
                match &b.library {
                    Ok(lib) => eprintln!("    built {} in {:.1} s", lib.display(), b.seconds),
                    Err(e) => eprintln!("    {} failed after {:.1} s: {e}", t.target, b.seconds),
                }
                done[k] = Some(b);
            });
        }
    });
    let done = done.into_inner().unwrap_or_else(|p| p.into_inner());
    let mut slices: Vec<Vec<Option<(PathBuf, f64)>>> = platforms
        .iter()
        .map(|(_, t)| t.iter().map(|_| None).collect())
        .collect();
    for (&(i, j, _), b) in tasks.iter().zip(done) {
        let b = b.ok_or_else(|| Error::Check("a platform build did not finish".into()))?;
        slices[i][j] = Some((b.library?, b.seconds));
    }
    platforms
        .iter()
        .zip(slices)
        .map(|((p, toolchains), slices)| {
            let slices: Vec<(PathBuf, f64)> = slices.into_iter().flatten().collect();
            finish(*p, toolchains, slices)
        })
        .collect()
}

/// The library of `platform` from its built slices: the darwin64 slices merged by
/// llvm-lipo, otherwise the one library copied to `out/`.
fn finish(
    platform: Platform,
    toolchains: &[TargetToolchain],
    built: Vec<(PathBuf, f64)>,
) -> Result<Built> {
    let out = platforms_dir()
        .join("out")
        .join(platform.name())
        .join(platform.library_name());
    let seconds = built.iter().map(|(_, s)| s).sum();
    let mut slices: Vec<PathBuf> = built.into_iter().map(|(lib, _)| lib).collect();
    if platform == Platform::Darwin64 {
        let lipo = toolchain::find_llvm_tool("llvm-lipo").ok_or_else(|| {
            Error::Check("llvm-lipo not found (apt-get install rust-web-llvm, or llvm)".into())
        })?;
        if let Some(dir) = out.parent() {
            std::fs::create_dir_all(dir).map_err(|source| Error::Io {
                path: dir.to_path_buf(),
                source,
            })?;
        }
        run(Command::new(lipo)
            .arg("-create")
            .args(&slices)
            .arg("-output")
            .arg(&out))?;
    } else {
        copy(&slices[0], &out)?;
        slices = vec![out.clone()];
    }
    Ok(Built {
        platform,
        library: out,
        slices,
        toolchains: toolchains.iter().map(TargetToolchain::describe).collect(),
        seconds,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cdylib_is_found_in_cargos_messages() {
        let stdout = concat!(
            r#"{"reason":"compiler-artifact","package_id":"path+file:///r#libc@0.2.1","target":{"kind":["lib"],"crate_types":["lib"],"name":"libc"},"filenames":["/r/target/libc.rlib"]}"#,
            "\n",
            r#"{"reason":"compiler-artifact","target":{"kind":["cdylib"],"crate_types":["cdylib"],"name":"trilayer_fmu"},"filenames":["/r/target/x86_64-pc-windows-gnu/release/trilayer_fmu.dll","/r/target/x86_64-pc-windows-gnu/release/libtrilayer_fmu.dll.a"],"executable":null}"#,
            "\n",
            r#"{"reason":"build-finished","success":true}"#,
        );
        assert_eq!(
            cdylib_from_messages(stdout),
            Some(PathBuf::from(
                "/r/target/x86_64-pc-windows-gnu/release/trilayer_fmu.dll"
            ))
        );
        assert_eq!(cdylib_from_messages(r#"{"reason":"build-finished"}"#), None);
    }

    #[test]
    fn the_linker_variable_follows_cargos_spelling() {
        assert_eq!(
            target_env("x86_64-pc-windows-gnu", "LINKER"),
            "CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER"
        );
    }
}
