//! `cargo fmu test`: the steps of [`STEPS`], in order, stopping at the first failure. Each
//! step names what it needs; a step whose need is missing here is skipped with the line
//! that installs it, and the summary counts it as skipped, never as passed.
//!
//! Before the first step the installs that download start in the background (`cargo fmu
//! venv`, and as root `cargo fmu install-tools` when a tool of scripts/tools.txt is
//! missing); a step that needs one waits for it. A step's time is its wall time and the CPU
//! time of the processes that ended in it.

use std::process::Command;
use std::time::Instant;

use super::{codegen, package};
use crate::platforms::{testing, Platform};
use crate::process::{
    available, banner, cargo, children_cpu_seconds, code, run, seconds, status, Background,
};
use crate::{repo_root, tools, venv, Error, Result};

/// The Python code `ruff` checks (paths relative to the root).
pub const PYTHON_DIRS: &[&str] = &[
    "build/py",
    "examples",
    "tests/fmpy",
    "tests/reference",
    "tests/browser",
];

/// What a step needs before it can run; when it is missing, the step is skipped.
#[derive(Clone, Copy)]
enum Need {
    /// A cargo subcommand (a rustup component) and the command that installs it.
    Cargo(&'static str, &'static str),
    /// A tool of scripts/tools.txt, by package: waits for the background install first.
    Tool(&'static str),
    /// A platform the toolchain step found buildable and testable here.
    Platform(Platform),
}

/// One step of the test command.
struct Step {
    name: &'static str,
    needs: &'static [Need],
    run: fn(&mut State) -> Result<()>,
}

/// What the steps share: the background jobs and the platforms found.
struct State {
    venv_job: Option<Background>,
    tools_job: Option<Background>,
    /// `cargo test --no-run` for Windows, started by the package step.
    wine_build: Option<Background>,
    prepared: testing::Prepared,
}

const STEPS: &[Step] = &[
    Step {
        name: "cargo fmt --check",
        needs: &[Need::Cargo("fmt", "rustup component add rustfmt")],
        run: |_| run(cargo().args(["fmt", "--all", "--", "--check"])),
    },
    Step {
        name: "cargo clippy",
        needs: &[Need::Cargo("clippy", "rustup component add clippy")],
        run: |_| {
            run(cargo().args([
                "clippy",
                "--workspace",
                "--all-targets",
                "--",
                "-D",
                "warnings",
            ]))
        },
    },
    // Every public item documented, no broken intra-doc link; the dev profile of the
    // clippy step, whose checked dependencies rustdoc reuses.
    Step {
        name: "cargo doc",
        needs: &[],
        run: |_| {
            run(cargo().env("RUSTDOCFLAGS", "-D warnings").args([
                "doc",
                "--no-deps",
                "-p",
                "trilayer-fmu",
            ]))
        },
    },
    // The `opt` profile: optimized, no fat LTO; the one `cargo fmu` itself runs in.
    Step {
        name: "cargo test",
        needs: &[],
        run: |_| run(cargo().args(["test", "--profile", "opt", "--workspace"])),
    },
    Step {
        name: "codegen --check",
        needs: &[],
        run: |_| codegen(true),
    },
    Step {
        name: "python venv",
        needs: &[],
        run: |s| {
            wait(&mut s.venv_job);
            venv::ensure_for(venv::FOR_TEST).map(|_| ())
        },
    },
    Step {
        name: "ruff check, ruff format --check",
        needs: &[],
        run: |_| ruff(),
    },
    // Installs nothing itself unless the background install failed (as root: the script
    // runs again and names what is missing); without root a platform that cannot be
    // built is skipped (never with CI=true).
    Step {
        name: "tools and cross toolchains",
        needs: &[],
        run: |s| {
            wait(&mut s.tools_job);
            s.prepared = testing::prepare()?;
            Ok(())
        },
    },
    // 20 instantiate … free cycles through the C ABI; reuses the test binary of `cargo test`.
    Step {
        name: "valgrind memcheck (20 cycles)",
        needs: &[Need::Tool("valgrind")],
        run: |_| {
            run(Command::new("bash")
                .arg(repo_root().join("scripts/valgrind.sh"))
                .arg("20"))
        },
    },
    Step {
        name: "package and validate",
        needs: &[],
        run: |s| {
            if s.prepared.platforms.contains(&Platform::Win64) {
                // At low priority, beside the package builds (testing.rs).
                s.wine_build = testing::spawn_wine_test_build()
                    .map_err(|e| eprintln!("    the Wine tests' build did not start: {e}"))
                    .ok();
            }
            let fmus = package::package_platforms(&s.prepared.platforms)?;
            package::validate(&fmus)
        },
    },
    Step {
        name: "C driver on every platform",
        needs: &[],
        run: |s| testing::run_drivers(&s.prepared),
    },
    Step {
        name: "cargo test under Wine",
        needs: &[Need::Platform(Platform::Win64)],
        run: |s| {
            wait(&mut s.wine_build);
            testing::wine_cargo_test()
        },
    },
    Step {
        name: "documentation in headless Chromium",
        needs: &[Need::Tool("chromium")],
        run: |_| {
            let chromium = crate::platforms::toolchain::find_program(&["chromium"])
                .ok_or_else(|| Error::Check("chromium is not on PATH".into()))?;
            pytest(
                "tests/browser",
                &[("TRILAYER_CHROMIUM", chromium.display().to_string())],
            )
        },
    },
    // FMPy (both FMUs), fmutool and ecospy, the compliance-checker loop, libcosimpy, the
    // independent reference model, the README's Python blocks, the paper examples in
    // --quick mode and a four-run sweep on a two-worker Dask LocalCluster.
    Step {
        name: "pytest tests/fmpy",
        needs: &[],
        run: |s| {
            wait(&mut s.tools_job);
            // ecospy's engine links libtbb12 and unpacks each FMU with unzip.
            for package in ["libtbb12", "unzip"] {
                if !tools::runs(package) {
                    return Err(Error::Check(tools::missing(package)));
                }
            }
            let names =
                |ps: Vec<Platform>| ps.iter().map(|p| p.name()).collect::<Vec<_>>().join(",");
            let fmi2 = names(s.prepared.fmu_platforms());
            let fmi3 = names(s.prepared.platforms.clone());
            pytest(
                "tests/fmpy",
                &[
                    ("TRILAYER_FMU_PLATFORMS", fmi2),
                    ("TRILAYER_FMU3_PLATFORMS", fmi3),
                ],
            )
        },
    },
];

/// Wait for a background job; its failure is printed, not returned (the step's own
/// install runs next and says what is wrong).
fn wait(job: &mut Option<Background>) {
    if let Some(b) = job.take() {
        if let Err(e) = b.join() {
            eprintln!("    the background install failed ({e}); trying again here");
        }
    }
}

fn ruff() -> Result<()> {
    let ruff = venv::Venv::project().dir.join("bin").join("ruff");
    let root = repo_root();
    run(Command::new(&ruff)
        .arg("check")
        .args(PYTHON_DIRS)
        .current_dir(&root))?;
    run(Command::new(&ruff)
        .args(["format", "--check"])
        .args(PYTHON_DIRS)
        .current_dir(&root))
    .map_err(|e| Error::Check(format!("{e}\n    run `.venv/bin/ruff format` and commit")))
}

/// pytest on `dir` (relative to the root), with the FMU of `package` and `env`.
fn pytest(dir: &str, env: &[(&str, String)]) -> Result<()> {
    const NO_TESTS: i32 = 5;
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
    .arg(repo_root().join(dir))
    .env("TRILAYER_FMU", package::fmu_path())
    .envs(env.iter().map(|(k, v)| (k, v)));
    let st = status(&mut c)?;
    match st.code() {
        Some(0) => Ok(()),
        Some(NO_TESTS) => Err(Error::Check(format!("pytest collected no tests in {dir}"))),
        _ => Err(Error::Command {
            what: format!("pytest {dir}"),
            detail: format!("exit status {}", code(st)),
        }),
    }
}

/// Why `need` is not met here, if it is not.
fn unmet(need: Need, state: &mut State) -> Option<String> {
    match need {
        Need::Cargo(sub, install) => (!available("cargo", &[sub, "--version"]))
            .then(|| format!("cargo {sub} is not installed: {install}")),
        Need::Tool(package) => {
            wait(&mut state.tools_job);
            (!tools::runs(package)).then(|| tools::missing(package))
        }
        Need::Platform(p) => (!state.prepared.platforms.contains(&p))
            .then(|| format!("{p} cannot be built or tested here: see the toolchain step")),
    }
}

/// `cargo fmu install-tools`: as root, `bash scripts/install-tools.sh` when a tool of
/// scripts/tools.txt is missing; it checks afterwards that every one runs.
pub fn install_tools() -> Result<()> {
    testing::install_tools()
}

/// Start an installing `cargo fmu ARG` in the background, its output to a log.
fn spawn(arg: &str) -> Option<Background> {
    let exe = std::env::current_exe().ok()?;
    let log = crate::process::target_dir()
        .join("fmu-test")
        .join(format!("{arg}.log"));
    Background::spawn(Command::new(exe).arg(arg).current_dir(repo_root()), log)
        .map_err(|e| eprintln!("    {arg} could not start in the background: {e}"))
        .ok()
}

pub fn test() -> Result<()> {
    let started = Instant::now();
    banner("installs that download, started in the background");
    let mut state = State {
        venv_job: spawn("venv"),
        tools_job: testing::can_install_missing()
            .then(|| spawn("install-tools"))
            .flatten(),
        wine_build: None,
        prepared: testing::Prepared::default(),
    };
    let mut times: Vec<(&str, f64, Option<f64>)> = Vec::new();
    let mut skipped: Vec<String> = Vec::new();
    for (k, step) in STEPS.iter().enumerate() {
        banner(&format!(
            "test step {}/{}: {}",
            k + 1,
            STEPS.len(),
            step.name
        ));
        if let Some(why) = step.needs.iter().find_map(|&n| unmet(n, &mut state)) {
            eprintln!("    skipped: {why}");
            skipped.push(format!("{} skipped: {why}", step.name));
            continue;
        }
        let (t0, cpu0) = (Instant::now(), children_cpu_seconds());
        let result = (step.run)(&mut state);
        let cpu = cpu0.zip(children_cpu_seconds()).map(|(a, b)| b - a);
        times.push((step.name, t0.elapsed().as_secs_f64(), cpu));
        if let Err(e) = result {
            report(&times, &skipped);
            // the plain closing line CI reads: test steps, not individual tests
            println!(
                "steps: {} passed, 1 failed, {} skipped",
                times.len() - 1,
                skipped.len()
            );
            return Err(Error::Check(format!(
                "test step `{}` failed: {e}",
                step.name
            )));
        }
    }
    skipped.extend(state.prepared.skipped_line());
    report(&times, &skipped);
    let elapsed = seconds(started.elapsed());
    if skipped.is_empty() {
        eprintln!(
            "\nall {} test steps ran and passed in {elapsed} s",
            STEPS.len()
        );
    } else {
        eprintln!(
            "\n{} of {} test steps ran and passed in {elapsed} s; {}",
            times.len(),
            STEPS.len(),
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

/// The wall time of every step run so far and, beside it, the CPU time (user + system) of
/// the processes that ended during the step; then the skipped ones.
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_tool_a_step_needs_is_in_the_tools_list() {
        for step in STEPS {
            for need in step.needs {
                if let Need::Tool(p) = need {
                    assert!(tools::rows().any(|(q, _, _)| q == *p), "{}: {p}", step.name);
                }
            }
        }
    }

    #[test]
    fn step_names_are_unique() {
        let mut names: Vec<&str> = STEPS.iter().map(|s| s.name).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), STEPS.len());
    }
}
