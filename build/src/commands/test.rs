//! `cargo fmu test`: every check, in order, stopping at the first failure.
//!
//! 1. `cargo fmt --all -- --check` (when rustfmt is installed)
//! 2. `cargo clippy --workspace --all-targets -- -D warnings` (when clippy is installed)
//! 3. `cargo test --release --workspace` (optimized: the physics tests integrate stiff
//!    systems), with fat LTO and codegen-units = 1 switched off for this build only: they
//!    cost minutes of linking per test binary and change nothing a test can see. The
//!    packaged library is built by `package` with the real release profile.
//! 4. `codegen --check`
//! 5. `package` (ends with FMPy's validation)
//! 6. pytest tests/fmpy (FMPy, the compliance-checker loop, libcosimpy)
//! 7. `examples/run_all.py --quick` (unless a pytest under tests/ already runs it) and
//!    pytest tests/examples, when they exist

use std::path::Path;
use std::time::Instant;

use super::{codegen, package};
use crate::process::{available, banner, cargo, code, run, status};
use crate::{repo_root, venv, Error, Result};

/// pytest's exit code when it collected no tests.
const PYTEST_NO_TESTS: i32 = 5;

fn pytest(dir: &Path, fmu: &Path, required: bool) -> Result<()> {
    let mut c = venv::python();
    c.args(["-m", "pytest", "-ra", "-p", "no:cacheprovider"])
        .arg(dir)
        .env("TRILAYER_FMU", fmu);
    let st = status(&mut c)?;
    match st.code() {
        Some(0) => Ok(()),
        Some(PYTEST_NO_TESTS) if !required => {
            eprintln!("    pytest collected no tests in {}", dir.display());
            Ok(())
        }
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

type Step<'a> = (&'static str, Box<dyn FnOnce() -> Result<()> + 'a>);

pub fn test() -> Result<()> {
    let root = repo_root();
    let started = Instant::now();
    let fmu = package::fmu_path();
    let fmpy_dir = root.join("tests/fmpy");
    let run_all = root.join("examples/run_all.py");
    let examples_tests = root.join("tests/examples");
    let has = |tool: &str| available("cargo", &[tool, "--version"]);
    let mut steps: Vec<Step> = Vec::new();

    if has("fmt") {
        steps.push((
            "cargo fmt --check",
            Box::new(|| run(cargo().args(["fmt", "--all", "--", "--check"]))),
        ));
    } else {
        eprintln!("    rustfmt is not installed: skipping the format check");
    }
    if has("clippy") {
        steps.push((
            "cargo clippy",
            Box::new(|| {
                run(cargo().args([
                    "clippy",
                    "--workspace",
                    "--all-targets",
                    "--",
                    "-D",
                    "warnings",
                ]))
            }),
        ));
    } else {
        eprintln!("    clippy is not installed: skipping the lint step");
    }
    steps.push((
        "cargo test",
        Box::new(|| {
            run(cargo()
                .args(["test", "--release", "--workspace"])
                .env("CARGO_PROFILE_RELEASE_LTO", "false")
                .env("CARGO_PROFILE_RELEASE_CODEGEN_UNITS", "16"))
        }),
    ));
    steps.push(("codegen --check", Box::new(|| codegen(true))));
    steps.push(("package", Box::new(|| package::package().map(|_| ()))));
    steps.push((
        "pytest tests/fmpy",
        Box::new(|| pytest(&fmpy_dir, &fmu, true)),
    ));
    if run_all.exists() && tested_by_pytest(&root.join("tests"), "run_all.py") {
        eprintln!("    examples/run_all.py is run by a pytest under tests/ (it names run_all.py)");
    } else if run_all.exists() {
        steps.push((
            "examples/run_all.py --quick",
            Box::new(|| {
                run(venv::python()
                    .arg(&run_all)
                    .arg("--quick")
                    .env("TRILAYER_FMU", &fmu))
            }),
        ));
    } else {
        eprintln!("    examples/run_all.py does not exist yet: no examples to run");
    }
    if examples_tests.is_dir() {
        steps.push((
            "pytest tests/examples (sweep smoke test)",
            Box::new(|| pytest(&examples_tests, &fmu, false)),
        ));
    } else {
        eprintln!("    tests/examples/ does not exist yet: no sweep smoke test to run");
    }

    let mut times = Vec::new();
    for (name, step) in steps {
        banner(&format!("test step: {name}"));
        let t0 = Instant::now();
        let r = step();
        times.push((name, t0.elapsed().as_secs_f64()));
        if let Err(e) = r {
            report(&times);
            // the plain closing line CI reads: test steps, not individual tests
            println!("steps: {} passed, 1 failed", times.len() - 1);
            return Err(Error::Check(format!("test step `{name}` failed: {e}")));
        }
    }
    report(&times);
    eprintln!(
        "\nall test steps passed in {:.0} s",
        started.elapsed().as_secs_f64()
    );
    println!("steps: {} passed, 0 failed", times.len());
    Ok(())
}

/// Does any `test_*.py` under `dir` (recursively) mention `needle`?
fn tested_by_pytest(dir: &Path, needle: &str) -> bool {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return false;
    };
    entries.filter_map(|e| e.ok().map(|e| e.path())).any(|p| {
        if p.is_dir() {
            tested_by_pytest(&p, needle)
        } else {
            let is_test = p
                .file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("test_") && n.ends_with(".py"));
            is_test
                && std::fs::read_to_string(&p)
                    .map(|t| t.contains(needle))
                    .unwrap_or(false)
        }
    })
}

fn report(times: &[(&str, f64)]) {
    eprintln!("\nstep times:");
    for (name, t) in times {
        eprintln!("    {t:7.1} s  {name}");
    }
}
