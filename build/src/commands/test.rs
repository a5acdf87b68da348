//! `cargo fmu test`: every check, in order, stopping at the first failure. Each step says
//! what it runs and how long it took; a step that cannot run here (a tool is missing) is
//! skipped with the one line that installs the tool, and the summary counts it as skipped,
//! never as passed.
//!
//! 1. `cargo fmt --all -- --check`
//! 2. `cargo clippy --workspace --all-targets -- -D warnings`
//! 3. `cargo doc --no-deps -p trilayer-fmu` with `RUSTDOCFLAGS=-D warnings` (every public
//!    item documented; the dev profile, reusing clippy's checked dependencies)
//! 4. `cargo test --profile opt --workspace`: optimized (the physics tests integrate stiff
//!    systems) without fat LTO (Cargo.toml's `opt` profile, the one `cargo fmu` itself runs
//!    in, so nothing is rebuilt between the tool, the tests and `package`)
//! 5. `scripts/valgrind.sh 20`: memcheck of 20 instantiate … free cycles through the C ABI
//!    (reuses the test binary of step 4)
//! 6. `codegen --check`
//! 7. the Python venv: requirements/package.txt, examples.txt and test.txt, and the editable
//!    `examples/` package (downloads once; nothing while the stamps match)
//! 8. `ruff check` and `ruff format --check` of the Python code
//! 9. the cross toolchains of every platform (scripts/install-tools.sh when missing, as
//!    root; otherwise the platform is skipped with one line, never with CI=true)
//! 10. `package`: the FMI 2.0 FMU (linux64, win64, darwin64) and the FMI 3.0 FMU (those and
//!     aarch64-linux, darwin as two slices) from the same libraries, each validated by FMPy
//! 11. the C drivers (tests/c_driver, FMI 2.0 and FMI 3.0) on linux64, win64 under Wine and
//!     aarch64-linux under qemu-user, outputs compared bit for bit across platforms and
//!     across the two FMI versions
//! 12. `cargo test` built for Windows, run under Wine (built in the background, at low
//!     priority, from the start of step 10 on)
//! 13. documentation/index.html rendered in headless Chromium (tests/browser/)
//! 14. pytest tests/fmpy: FMPy (both FMUs), fmutool -check and ecospy (both FMUs), the
//!     compliance-checker loop, libcosimpy, the independent
//!     reference model, the README's Python blocks, the paper examples in `--quick` mode and a
//!     four-run sweep on a two-worker Dask LocalCluster
//!
//! Before step 1 the installs that download start in the background (`cargo fmu venv`,
//! and as root `cargo fmu install-tools` when something is missing): steps 7, 9, 13 and 14
//! wait for them. A step's time is its wall time and the CPU time of the processes that
//! ended in it.
//!
//! A new step is one `steps.push(Step::run(...))` (or `Step::skip(...)`) in [`test()`].

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use std::cell::RefCell;

use super::{codegen, package};
use crate::platforms::{testing, Platform};
use crate::process::{
    available, banner, cargo, children_cpu_seconds, code, run, seconds, status, Background,
};
use crate::{repo_root, venv, Error, Result};

/// pytest's exit code when it collected no tests.
const PYTEST_NO_TESTS: i32 = 5;

/// The Python code `ruff` checks (paths relative to the root).
pub const PYTHON_DIRS: &[&str] = &[
    "build/py",
    "examples",
    "tests/fmpy",
    "tests/reference",
    "tests/browser",
];

fn pytest(dir: &Path, fmu: &Path, env: &[(&str, &Path)]) -> Result<()> {
    let mut c = venv::python();
    // --durations: the slowest tests, so that a CI log shows where pytest's time goes.
    c.args([
        "-m",
        "pytest",
        "-ra",
        "-p",
        "no:cacheprovider",
        "--durations=12",
    ])
    .arg(dir)
    .env("TRILAYER_FMU", fmu);
    for (k, v) in env {
        c.env(k, v);
    }
    let st = status(&mut c)?;
    match st.code() {
        Some(0) => Ok(()),
        Some(PYTEST_NO_TESTS) => Err(Error::Check(format!(
            "pytest collected no tests in {} (it must hold tests)",
            dir.display()
        ))),
        _ => Err(Error::Command {
            what: format!("pytest {}", dir.display()),
            detail: format!("exit status {}", code(st)),
        }),
    }
}

/// What a step that did not fail did.
pub enum Ran {
    Done,
    /// It found it cannot run here; why, ending with the command that installs what is
    /// missing.
    Skipped(String),
}

type Action<'a> = Box<dyn FnOnce() -> Result<Ran> + 'a>;

/// One step: a name and what it does, or why it cannot run here.
pub struct Step<'a> {
    pub name: &'static str,
    pub action: std::result::Result<Action<'a>, String>,
}

impl<'a> Step<'a> {
    pub fn run(name: &'static str, f: impl FnOnce() -> Result<()> + 'a) -> Step<'a> {
        Step {
            name,
            action: Ok(Box::new(move || f().map(|()| Ran::Done))),
        }
    }

    /// A step that may find out only when it starts that it cannot run.
    pub fn run_or_skip(name: &'static str, f: impl FnOnce() -> Result<Ran> + 'a) -> Step<'a> {
        Step {
            name,
            action: Ok(Box::new(f)),
        }
    }

    /// A step that cannot run here; `why` ends with the command that installs what is
    /// missing.
    pub fn skip(name: &'static str, why: impl Into<String>) -> Step<'a> {
        let why = why.into();
        eprintln!("    {name}: skipped ({why})");
        Step {
            name,
            action: Err(why),
        }
    }
}

/// The first of `names` on PATH.
fn which(names: &[&str]) -> Option<PathBuf> {
    crate::platforms::toolchain::find_program(names)
}

const INSTALL: &str = "sudo bash scripts/install-tools.sh";

/// Headless Chromium for the documentation check, or why it is missing.
fn chromium() -> std::result::Result<PathBuf, String> {
    which(&["chromium", "chromium-browser"]).ok_or_else(|| {
        format!("chromium is not installed: {INSTALL} (or apt-get install chromium)")
    })
}

/// ecospy's engine links Intel TBB (`libtbb.so.12`, Debian's libtbb12).
fn libtbb() -> std::result::Result<(), String> {
    let present = [
        "/usr/lib/x86_64-linux-gnu/libtbb.so.12",
        "/usr/lib/libtbb.so.12",
    ]
    .iter()
    .any(|p| Path::new(p).is_file());
    if present {
        Ok(())
    } else {
        Err(format!(
            "libtbb12 (for ecospy) is not installed: {INSTALL} (or apt-get install libtbb12)"
        ))
    }
}

/// `cargo fmu install-tools`: as root, `bash scripts/install-tools.sh` when a tool of
/// scripts/tools.txt is missing (the cross toolchains, valgrind, Chromium, libtbb12); it
/// checks afterwards that every one runs. Without root it installs nothing.
pub fn install_tools() -> Result<()> {
    testing::install_tools()
}

/// Would [`install_tools`] install anything here?
fn tools_to_install() -> bool {
    testing::can_install_missing()
}

/// The installs that wait on the network (pip's and apt-get's downloads), started before
/// the first step so that they run while the Rust steps keep both cores busy; each step
/// that needs one waits for it, prints its output and then does its own install as
/// before (which finds everything in place; or, if the background one failed, fails
/// itself with the message).
struct Prefetch {
    venv: RefCell<Option<Background>>,
    tools: RefCell<Option<Background>>,
}

impl Prefetch {
    fn start() -> Prefetch {
        let log_dir = crate::process::target_dir().join("fmu-test");
        let own = std::env::current_exe();
        let spawn = |arg: &str| -> Option<Background> {
            let exe = own.as_ref().ok()?;
            Background::spawn(
                Command::new(exe).arg(arg).current_dir(repo_root()),
                log_dir.join(format!("{arg}.log")),
            )
            .map_err(|e| eprintln!("    {arg} could not start in the background: {e}"))
            .ok()
        };
        banner("installs that download, started in the background");
        let venv = spawn("venv");
        let tools = if tools_to_install() {
            spawn("install-tools")
        } else {
            None
        };
        Prefetch {
            venv: RefCell::new(venv),
            tools: RefCell::new(tools),
        }
    }

    /// Wait for one; its failure is printed, not returned (the step's own install runs next
    /// and says what is wrong).
    fn wait(job: &RefCell<Option<Background>>) {
        if let Some(b) = job.borrow_mut().take() {
            if let Err(e) = b.join() {
                eprintln!("    the background install failed ({e}); trying again here");
            }
        }
    }
}

pub fn test() -> Result<()> {
    let root = repo_root();
    let started = Instant::now();
    let fmu = package::fmu_path();
    let fmpy_dir = root.join("tests/fmpy");
    let browser_dir = root.join("tests/browser");
    let has = |tool: &str| available("cargo", &[tool, "--version"]);
    let prepared = RefCell::new(testing::Prepared::default());
    let prefetch = Prefetch::start();
    // `cargo test --no-run` for Windows, started by the package step (testing.rs).
    let wine_build = RefCell::new(None);
    let mut steps: Vec<Step> = Vec::new();

    steps.push(if has("fmt") {
        Step::run("cargo fmt --check", || {
            run(cargo().args(["fmt", "--all", "--", "--check"]))
        })
    } else {
        Step::skip(
            "cargo fmt --check",
            "rustfmt is not installed: rustup component add rustfmt",
        )
    });
    steps.push(if has("clippy") {
        Step::run("cargo clippy", || {
            run(cargo().args([
                "clippy",
                "--workspace",
                "--all-targets",
                "--",
                "-D",
                "warnings",
            ]))
        })
    } else {
        Step::skip(
            "cargo clippy",
            "clippy is not installed: rustup component add clippy",
        )
    });
    // The FMU crate's rustdoc: every public item documented (`#![warn(missing_docs)]`), no
    // broken or private intra-doc link. Only the crate itself, in the dev profile of the
    // clippy step: rustdoc needs the dependencies checked (metadata only), and those of
    // clippy's `cargo check` serve (in the tests' `opt` profile it checked them all again,
    // 54 s on a fresh target).
    steps.push(Step::run("cargo doc", || {
        run(cargo().env("RUSTDOCFLAGS", "-D warnings").args([
            "doc",
            "--no-deps",
            "-p",
            "trilayer-fmu",
        ]))
    }));
    steps.push(Step::run("cargo test", || {
        run(cargo().args(["test", "--profile", "opt", "--workspace"]))
    }));
    steps.push(Step::run("codegen --check", || codegen(true)));
    steps.push(Step::run("python venv", || {
        Prefetch::wait(&prefetch.venv);
        venv::ensure_for(venv::FOR_TEST).map(|_| ())
    }));
    let ruff_root = root.clone();
    steps.push(Step::run("ruff check, ruff format --check", move || {
        let ruff = venv::Venv::project().dir.join("bin").join("ruff");
        run(Command::new(&ruff)
            .arg("check")
            .args(PYTHON_DIRS)
            .current_dir(&ruff_root))?;
        run(Command::new(&ruff)
            .args(["format", "--check"])
            .args(PYTHON_DIRS)
            .current_dir(&ruff_root))
        .map_err(|e| Error::Check(format!("{e}\n    run `.venv/bin/ruff format` and commit")))
    }));
    steps.push(Step::run("cross toolchains", || {
        Prefetch::wait(&prefetch.tools);
        *prepared.borrow_mut() = testing::prepare()?;
        Ok(())
    }));
    let script = root.join("scripts/valgrind.sh");
    steps.push(Step::run_or_skip(
        "valgrind memcheck (20 cycles)",
        move || {
            if available("valgrind", &["--version"]) {
                run(Command::new("bash").arg(&script).arg("20")).map(|()| Ran::Done)
            } else {
                Ok(Ran::Skipped(format!(
                    "valgrind is not installed: {INSTALL} (or apt-get install valgrind)"
                )))
            }
        },
    ));
    steps.push(Step::run("package", || {
        if prepared.borrow().platforms.contains(&Platform::Win64) {
            *wine_build.borrow_mut() = testing::spawn_wine_test_build()
                .map_err(|e| eprintln!("    the Wine tests' build did not start: {e}"))
                .ok();
        }
        package::package_platforms(&prepared.borrow().packaged_platforms()).map(|_| ())
    }));
    steps.push(Step::run("C driver on every platform", || {
        testing::run_drivers(&prepared.borrow())
    }));
    steps.push(Step::run_or_skip("cargo test under Wine", || {
        if prepared.borrow().platforms.contains(&Platform::Win64) {
            Prefetch::wait(&wine_build);
            testing::wine_cargo_test().map(|()| Ran::Done)
        } else {
            Ok(Ran::Skipped(
                "win64 toolchain missing: see the cross toolchains step".into(),
            ))
        }
    }));
    steps.push(Step::run_or_skip(
        "documentation in headless Chromium",
        || {
            Prefetch::wait(&prefetch.tools);
            match chromium() {
                Ok(chrome) => pytest(&browser_dir, &fmu, &[("TRILAYER_CHROMIUM", &chrome)])
                    .map(|()| Ran::Done),
                Err(why) => Ok(Ran::Skipped(why)),
            }
        },
    ));
    steps.push(Step::run("pytest tests/fmpy", || {
        Prefetch::wait(&prefetch.tools);
        libtbb().map_err(Error::Check)?;
        let names: Vec<&str> = prepared
            .borrow()
            .fmu_platforms()
            .iter()
            .map(|p| p.name())
            .collect();
        let names = names.join(",");
        let names3: Vec<&str> = prepared
            .borrow()
            .packaged_platforms()
            .iter()
            .map(|p| p.name())
            .collect();
        let names3 = names3.join(",");
        pytest(
            &fmpy_dir,
            &fmu,
            &[
                ("TRILAYER_FMU_PLATFORMS", Path::new(&names)),
                ("TRILAYER_FMU3_PLATFORMS", Path::new(&names3)),
            ],
        )
    }));

    let total = steps.len();
    let mut times = Vec::new();
    let mut skipped = Vec::new();
    for step in steps {
        let name = step.name;
        let action = match step.action {
            Ok(a) => a,
            Err(why) => {
                skipped.push(format!("{name} skipped: {why}"));
                continue;
            }
        };
        banner(&format!(
            "test step {}/{total}: {name}",
            times.len() + skipped.len() + 1
        ));
        let t0 = Instant::now();
        let cpu0 = children_cpu_seconds();
        let r = action();
        if let Ok(Ran::Skipped(why)) = &r {
            eprintln!("    skipped: {why}");
            skipped.push(format!("{name} skipped: {why}"));
            continue;
        }
        let cpu = cpu0.zip(children_cpu_seconds()).map(|(a, b)| b - a);
        times.push((name, t0.elapsed().as_secs_f64(), cpu));
        if let Err(e) = r {
            report(&times, &skipped);
            // the plain closing line CI reads: test steps, not individual tests
            println!(
                "steps: {} passed, 1 failed, {} skipped",
                times.len() - 1,
                skipped.len()
            );
            return Err(Error::Check(format!("test step `{name}` failed: {e}")));
        }
    }
    if let Some(line) = prepared.borrow().skipped_line() {
        skipped.push(line);
    }
    report(&times, &skipped);
    let elapsed = seconds(started.elapsed());
    if skipped.is_empty() {
        eprintln!("\nall {total} test steps ran and passed in {elapsed} s");
    } else {
        eprintln!(
            "\n{} of {total} test steps ran and passed in {elapsed} s; {}",
            times.len(),
            skipped.join("; ")
        );
    }
    println!(
        "steps: {} passed, 0 failed, {} skipped",
        times.len(),
        skipped.len()
    );
    Ok(())
}

/// Print the wall time of every step run so far, and the skipped ones; beside it the CPU
/// time (user + system) of the processes that ended during the step, a background install
/// counted in the step that waited for it.
fn report(times: &[(&str, f64, Option<f64>)], skipped: &[String]) {
    eprintln!("\nstep times (wall, and CPU of the processes that ended in the step):");
    for (name, t, cpu) in times {
        match cpu {
            Some(c) => eprintln!("    {t:7.1} s  {c:7.1} s CPU  {name}"),
            None => eprintln!("    {t:7.1} s  {name}"),
        }
    }
    for s in skipped {
        eprintln!("    skipped    {s}");
    }
}
