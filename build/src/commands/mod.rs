//! The subcommands of `cargo fmu`.

pub mod package;
pub mod test;

use crate::platforms::driver::first_difference;
use crate::platforms::Platform;
use crate::process::{banner, cargo, run};
use crate::{experiment, model_description, repo_root, variables_md, venv, write_file};
use crate::{Error, Fmi, Result};
use trilayer_fmu::interface::DEFAULT_EXPERIMENT;

/// The generated files: (path relative to the root, expected contents).
pub fn generated_files() -> Vec<(&'static str, String)> {
    vec![
        (
            model_description::PATH_FMI2,
            model_description::generate(Fmi::V2),
        ),
        (
            model_description::PATH_FMI3,
            model_description::generate(Fmi::V3),
        ),
        (variables_md::PATH, variables_md::generate()),
        (
            experiment::JSON_PATH,
            experiment::to_json(&DEFAULT_EXPERIMENT),
        ),
    ]
}

/// `cargo fmu codegen [--check]`: write the generated files, or (`check`) fail naming every
/// one that differs from what the sources give. The one drift check: `cargo fmu test` and
/// `cargo fmu package` run it too.
pub fn codegen(check: bool) -> Result<()> {
    let root = repo_root();
    let mut stale = Vec::new();
    for (rel, want) in generated_files() {
        let path = root.join(rel);
        let have = std::fs::read_to_string(&path).unwrap_or_default();
        if have == want {
            eprintln!("    {rel}: up to date");
        } else if check {
            let diff = match first_difference(&have, &want) {
                Some((n, a, b)) => format!("line {n}: - {a}\n    line {n}: + {b}"),
                None => "(line endings or final newline differ)".into(),
            };
            stale.push(format!(
                "{rel} differs from what src/variables.rs and src/interface.rs give:\n    {diff}\n"
            ));
        } else {
            write_file(&path, &want)?;
            eprintln!("    {rel}: written");
        }
    }
    if stale.is_empty() {
        Ok(())
    } else {
        Err(Error::Check(format!(
            "{}    run `cargo fmu codegen` and commit the result",
            stale.join("")
        )))
    }
}

/// `cargo fmu demo`: package the host platform only (a new user's first run stays fast),
/// then run the default experiment through FMPy.
pub fn demo() -> Result<()> {
    let host = Platform::host().unwrap_or(Platform::Linux64);
    eprintln!(
        "demo: packaging {host} only (this machine); `cargo fmu package` builds linux64, win64 and darwin64"
    );
    let fmus = package::package_platforms(&[host])?;
    package::validate(&fmus)?;
    let fmu = &fmus[0];
    let out = repo_root().join("out").join("demo");
    banner("running the default experiment through FMPy (build/py/demo.py)");
    run(venv::python()
        .arg(repo_root().join("build/py/demo.py"))
        .arg("--fmu")
        .arg(fmu)
        .arg("--out")
        .arg(&out))
}

/// `cargo fmu bench`: the Rust benchmark of the solver helper and any Python benchmarks.
pub fn bench() -> Result<()> {
    let root = repo_root();
    for bench in ["simulation", "long_run"] {
        banner(&format!("cargo bench --bench {bench}"));
        run(cargo().args(["bench", "--bench", bench]))?;
    }
    let [fmu, _] = package::package_platforms(&[Platform::host().unwrap_or(Platform::Linux64)])?;
    venv::ensure_for(venv::FOR_EXAMPLES)?;
    banner("sweep benchmark: python -m trilayer_sweep bench (serial vs LocalCluster)");
    run(venv::python()
        .args(["-m", "trilayer_sweep", "bench"])
        .current_dir(root.join("examples"))
        .env("TRILAYER_FMU", &fmu))
}
