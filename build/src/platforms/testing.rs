//! The platform steps of `cargo fmu test`:
//! - [`prepare`]: every platform's toolchain and test runner, installed by
//!   scripts/install-tools.sh when missing (as root); without root a platform is skipped
//!   with one line naming the install command, and the summary lists it. With CI=true
//!   nothing is skipped: a platform that cannot be built fails the run.
//! - [`run_drivers`]: the C driver on linux64, win64 (Wine) and aarch64-linux (qemu-user),
//!   outputs compared byte for byte; darwin64 is checked structurally by `package`.
//! - [`wine_cargo_test`]: the crate's `cargo test` built for x86_64-pc-windows-gnu and run
//!   under Wine.

use std::process::Command;
use std::time::Instant;

use super::build::{self, platforms_dir};
use super::toolchain::{self, StdSource};
use super::{driver, wine, Platform};
use crate::process::{banner, run, Background};
use crate::tools::{self, INSTALL_SCRIPT};
use crate::{Error, Result};

/// Which platforms this run builds and tests, and which it skips (with why).
#[derive(Clone, Debug, Default)]
pub struct Prepared {
    pub platforms: Vec<Platform>,
    pub skipped: Vec<(Platform, String)>,
}

impl Prepared {
    /// The platforms that go into the FMI 2.0 FMU.
    pub fn fmu_platforms(&self) -> Vec<Platform> {
        self.platforms
            .iter()
            .copied()
            .filter(|p| p.fmi2_folder().is_some())
            .collect()
    }

    /// One line for the summary, or nothing when every platform ran.
    pub fn skipped_line(&self) -> Option<String> {
        (!self.skipped.is_empty()).then(|| {
            let names: Vec<&str> = self.skipped.iter().map(|(p, _)| p.name()).collect();
            format!(
                "platforms skipped (toolchain missing, not root): {}; install with: sudo bash {INSTALL_SCRIPT}",
                names.join(", ")
            )
        })
    }
}

/// What is missing to build and test `p` here, if anything.
fn missing(p: Platform) -> Option<String> {
    if let Err(m) = build::toolchains(p) {
        let lines: Vec<String> = m.iter().map(ToString::to_string).collect();
        return Some(lines.join("; "));
    }
    if p == Platform::Darwin64 {
        return None;
    }
    if let Err(why) = driver::runner(p) {
        return Some(why);
    }
    let cc = match p {
        Platform::Win64 => "x86_64-w64-mingw32-gcc",
        Platform::Aarch64Linux => "aarch64-linux-gnu-gcc",
        _ => "gcc",
    };
    toolchain::find_program(&[cc])
        .is_none()
        .then(|| format!("no C compiler {cc} for the driver"))
}

fn is_root() -> bool {
    Command::new("id")
        .arg("-u")
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim() == "0")
        .unwrap_or(false)
}

fn ci() -> bool {
    std::env::var("CI").is_ok_and(|v| v == "true" || v == "1")
}

/// Would [`install_tools`] install anything (we are root and a tool is missing)?
pub fn can_install_missing() -> bool {
    is_root() && !tools::complete()
}

/// As root, when a tool of scripts/tools.txt is missing: `bash scripts/install-tools.sh`,
/// which installs them and then checks that every one runs (failing with the package of
/// any that does not). Without root it installs nothing: the steps say what is missing.
pub fn install_tools() -> Result<()> {
    if !can_install_missing() {
        return Ok(());
    }
    banner(&format!(
        "installing the missing tools: bash {INSTALL_SCRIPT}"
    ));
    run(&mut tools::script(&[]))
}

/// Find (or install) what every platform needs.
pub fn prepare() -> Result<Prepared> {
    install_tools()?;
    let mut out = Prepared::default();
    for p in Platform::ALL {
        match missing(p) {
            None => out.platforms.push(p),
            Some(why) if ci() => {
                return Err(Error::Check(format!(
                    "{p} cannot be built or tested here (CI=true skips nothing): {why}"
                )))
            }
            Some(why) => {
                eprintln!("    skipping {p}: {why}; install with: sudo bash {INSTALL_SCRIPT}");
                out.skipped.push((p, why));
            }
        }
    }
    Ok(out)
}

/// The packaged libraries (built by `package`, cached), each run by the C driver; every
/// output must equal linux64's byte for byte.
pub fn run_drivers(prepared: &Prepared) -> Result<()> {
    let mut runs: Vec<(Platform, String)> = Vec::new();
    for &p in &prepared.platforms {
        if p == Platform::Darwin64 {
            continue;
        }
        // Built and checked by `package`, which runs first.
        let library = platforms_dir()
            .join("out")
            .join(p.name())
            .join(p.library_name());
        banner(&format!(
            "C driver on {p} ({})",
            match p {
                Platform::Win64 => "under Wine",
                Platform::Aarch64Linux => "under qemu-user",
                _ => "native",
            }
        ));
        let t0 = Instant::now();
        let out = driver::run_driver(p, &library)?;
        eprintln!("    {p}: driver ran in {:.1} s", t0.elapsed().as_secs_f64());
        let t0 = Instant::now();
        let out3 = driver::run_driver_for(p, &library, crate::Fmi::V3)?;
        eprintln!(
            "    {p}: FMI 3.0 driver ran in {:.1} s",
            t0.elapsed().as_secs_f64()
        );
        // The same library through the FMI 3.0 ABI: the same results, bit for bit.
        let (a, b) = (
            driver::experiment_lines(&out),
            driver::experiment_lines(&out3),
        );
        if let Some((n, x, y)) = driver::first_difference(&a, &b) {
            return Err(Error::Check(format!(
                "{p}: the FMI 3.0 driver's results differ from the FMI 2.0 driver's at result line {n}:\n    fmi2: {x}\n    fmi3: {y}"
            )));
        }
        eprintln!(
            "    {p}: FMI 3.0 results identical to FMI 2.0, bit for bit ({} lines)",
            a.lines().count()
        );
        runs.push((p, format!("{out}{out3}")));
    }
    let Some((first, reference)) = runs.first() else {
        return Err(Error::Check("no platform ran the C driver".into()));
    };
    eprintln!("\n    {first} driver output:");
    for line in reference.lines().filter(|l| !l.starts_with("t=20 vr ")) {
        eprintln!("      {line}");
    }
    for (p, out) in &runs[1..] {
        if let Some((n, a, b)) = driver::first_difference(reference, out) {
            return Err(Error::Check(format!(
                "the C driver's output on {p} differs from {first} at line {n}:\n    {first}: {a}\n    {p}: {b}"
            )));
        }
        eprintln!(
            "    {p}: output identical to {first}, bit for bit ({} lines)",
            out.lines().count()
        );
    }
    Ok(())
}

/// `cargo test` of the FMU crate built for Windows and run under Wine. The tests' recording
/// logger is the C-variadic function of testkit/src/logger.c, compiled by mingw-w64 for this
/// target; the exports check (tests/fmi/exports.rs) gets the packaged DLL.
pub fn wine_cargo_test() -> Result<()> {
    let mut c = wine_test_command(&["--lib", "--tests"])?;
    wine::prepare(&mut c)?;
    run(&mut c)
}

/// Build the test executables of [`wine_cargo_test`] (`cargo test --no-run`) in the
/// background, at a lower priority (nice 10): it only takes the cycles the `package` step
/// and the C drivers leave idle (the fat-LTO links and the Python validation run on one
/// core). `wine_cargo_test` then finds them built. The target directory is the tests'
/// own, so the background build never waits for the win64 package build's lock.
pub fn spawn_wine_test_build() -> Result<Background> {
    let c = wine_test_command(&["--lib", "--tests", "--no-run"])?;
    let mut nice = Command::new("nice");
    nice.args(["-n", "10"])
        .arg(c.get_program())
        .args(c.get_args());
    if let Some(dir) = c.get_current_dir() {
        nice.current_dir(dir);
    }
    for (k, v) in c.get_envs() {
        match v {
            Some(v) => nice.env(k, v),
            None => nice.env_remove(k),
        };
    }
    Background::spawn(
        &mut nice,
        platforms_dir().join("logs").join("wine-tests-build.log"),
    )
}

/// `cargo test` of the FMU crate for x86_64-pc-windows-gnu with `args` (the runner is
/// Wine; the Wine prefix is set up by [`wine::prepare`]).
fn wine_test_command(args: &[&str]) -> Result<Command> {
    let target = "x86_64-pc-windows-gnu";
    let t = toolchain::find(target).map_err(|m| Error::Check(m.to_string()))?;
    let dll = platforms_dir()
        .join("out/win64")
        .join(Platform::Win64.library_name());
    let mut c = Command::new(&t.cargo);
    c.current_dir(crate::repo_root())
        .args([
            "test",
            "--release",
            "-p",
            "trilayer-fmu",
            "--target",
            target,
        ])
        .arg("--target-dir")
        .arg(platforms_dir().join("cargo").join("wine-tests"))
        .env("CARGO_PROFILE_RELEASE_LTO", "false")
        .env("CARGO_PROFILE_RELEASE_CODEGEN_UNITS", "16")
        .env("CARGO_TARGET_X86_64_PC_WINDOWS_GNU_RUNNER", "wine")
        .env("TRILAYER_CDYLIB", wine::windows_path(&dll));
    if let Some(rustc) = &t.rustc {
        c.env("RUSTC", rustc);
    }
    if t.std == StdSource::BuildStd {
        c.env("RUSTC_BOOTSTRAP", "1")
            .arg("-Zbuild-std=std,panic_abort");
    }
    if let toolchain::Linker::Gcc(gcc) = &t.linker {
        c.env("CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER", gcc);
    }
    // Both the benches' and the examples' targets are left out: only the tests run.
    c.args(args);
    Ok(c)
}

/// `cargo fmu test-platforms [--no-wine-tests]`: the platform steps of `cargo fmu test`
/// alone: toolchains, package, the C driver everywhere and (unless told not to) `cargo
/// test` under Wine.
pub fn test_platforms(wine_tests: bool) -> Result<()> {
    let prepared = prepare()?;
    crate::commands::package::package_platforms(&prepared.platforms)?;
    run_drivers(&prepared)?;
    if wine_tests && prepared.platforms.contains(&Platform::Win64) {
        wine_cargo_test()?;
    }
    if let Some(line) = prepared.skipped_line() {
        eprintln!("\n{line}");
    }
    Ok(())
}
