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

/// `cargo fmu bench`: the Rust benchmarks, the sweep benchmark, and this FMU's time against
/// diffsol's best method and scipy's BDF as ratios (`ratios`).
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
        .env("TRILAYER_FMU", &fmu))?;
    ratios()
}

/// The stdout of `c`, which must exit with status 0.
fn stdout_of(c: &mut std::process::Command) -> Result<String> {
    let what = crate::process::describe(c);
    let out = c.output().map_err(|e| crate::Error::Command {
        what: what.clone(),
        detail: e.to_string(),
    })?;
    if !out.status.success() {
        return Err(crate::Error::Command {
            what,
            detail: String::from_utf8_lossy(&out.stderr).into_owned(),
        });
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

/// The number after `key` on the first line that starts with it.
fn field(text: &str, key: &str) -> Option<f64> {
    text.lines()
        .find_map(|l| l.strip_prefix(key)?.split_whitespace().next()?.parse().ok())
}

/// This FMU's integrator against diffsol's fastest method (benches/diffsol, `ratios`: the
/// same model, Jacobian and tolerances in one process) and against scipy's BDF on the
/// tests' independent reference model (benches/scipy_reference.py), the default experiment
/// as 4 do_steps at rtol 1e-6, one after the other on this machine.
fn ratios() -> Result<()> {
    let root = repo_root();
    banner("ratios: this FMU against diffsol's best method and scipy BDF (default experiment, rtol 1e-6)");
    let diffsol = stdout_of(cargo().args([
        "run",
        "--release",
        "--manifest-path",
        "benches/diffsol/Cargo.toml",
        "--",
        "ratios",
    ]))?;
    venv::ensure_for(venv::FOR_TEST)?;
    let scipy = stdout_of(venv::python().arg(root.join("benches/scipy_reference.py")))?;
    let missing = |what: &str| crate::Error::Check(format!("no `{what}` in the benchmark output"));
    let fmu = field(&diffsol, "fmu_ms").ok_or_else(|| missing("fmu_ms"))?;
    let best = field(&diffsol, "diffsol_best_ms").ok_or_else(|| missing("diffsol_best_ms"))?;
    let best_name = diffsol
        .lines()
        .find_map(|l| l.strip_prefix("diffsol_best_ms")?.split_whitespace().nth(1))
        .unwrap_or("?");
    let bdf = field(&scipy, "scipy_bdf_ms").ok_or_else(|| missing("scipy_bdf_ms"))?;
    println!("| integrator | median wall ms | ratio to this FMU |");
    println!("|---|---|---|");
    println!("| this FMU (Rodas4) | {fmu:.2} | 1 |");
    println!(
        "| diffsol {best_name} (fastest of BDF, TR-BDF2, ESDIRK34) | {best:.2} | {:.1} |",
        best / fmu
    );
    println!(
        "| scipy BDF, reference model of tests/reference | {bdf:.0} | {:.0} |",
        bdf / fmu
    );
    Ok(())
}
