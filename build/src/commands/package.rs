//! `cargo fmu package`: build the release cdylib and write target/fmu/TrilayerActuator.fmu,
//! then validate it with FMPy (zero problems, or it fails).

use std::path::PathBuf;
use std::time::Instant;

use trilayer_fmu::variables;

use crate::archive::{self, Entry};
use crate::experiment::{self, DEFAULT_EXPERIMENT, REFERENCE_ENTRY};
use crate::process::{banner, cargo, fmu_library, run, target_dir};
use crate::{docs, fmu_version, model_description, repo_root, venv, write_file};
use crate::{Error, Result, MODEL_IDENTIFIER};

/// Where the FMU is written.
pub fn fmu_path() -> PathBuf {
    target_dir()
        .join("fmu")
        .join(format!("{MODEL_IDENTIFIER}.fmu"))
}

fn read_bytes(path: &std::path::Path) -> Result<Vec<u8>> {
    std::fs::read(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Does the library's dynamic symbol table name the FMI entry points? (A byte search of
/// the .so for the names: enough to warn before FMPy fails to load it.)
fn exports_fmi2(lib: &[u8]) -> bool {
    ["fmi2Instantiate", "fmi2DoStep", "fmi2GetReal"]
        .iter()
        .all(|name| lib.windows(name.len()).any(|w| w == name.as_bytes()))
}

/// Package and validate; returns the path of the .fmu.
pub fn package() -> Result<PathBuf> {
    let started = Instant::now();
    let root = repo_root();

    banner("building the FMU's shared library (release)");
    run(cargo().args(["build", "--release", "-p", "trilayer-fmu", "--lib"]))?;
    let lib_path = fmu_library();
    let lib = read_bytes(&lib_path)?;
    if !exports_fmi2(&lib) {
        eprintln!(
            "    WARNING: {} exports no fmi2 functions yet (src/fmi2 has not landed): the FMU \
             validates but no importer can load it",
            lib_path.display()
        );
    }

    banner("modelDescription.xml from src/variables.rs");
    let md = model_description::generate();
    let committed = root.join(model_description::PATH);
    if std::fs::read_to_string(&committed).ok().as_deref() != Some(md.as_str()) {
        write_file(&committed, &md)?;
        eprintln!(
            "    {} was stale: rewritten (commit it)",
            model_description::PATH
        );
    }

    banner("reference result of the default experiment (safe core, no FMI)");
    let t0 = Instant::now();
    let reference = experiment::reference_result(&DEFAULT_EXPERIMENT).map_err(|e| {
        Error::Check(format!(
            "the default experiment failed on the safe core: {e}"
        ))
    })?;
    let csv = reference.to_csv();
    eprintln!(
        "    {} rows x {} columns in {:.2} s",
        reference.rows.len(),
        reference.columns.len(),
        t0.elapsed().as_secs_f64()
    );
    let staging = target_dir().join("fmu").join("staging");
    let csv_path = staging.join("default_experiment.csv");
    write_file(&csv_path, &csv)?;

    let python = venv::ensure()?;
    banner("documentation plot and model icon (build/py/figures.py)");
    run(venv::python()
        .arg(root.join("build/py/figures.py"))
        .arg("--reference")
        .arg(&csv_path)
        .arg("--out-dir")
        .arg(&staging))?;
    let plot = read_bytes(&staging.join("default_experiment.png"))?;
    let icon = read_bytes(&staging.join("model.png"))?;
    let html = docs::index_html(&DEFAULT_EXPERIMENT, &variables::guid(), fmu_version());

    let entries = vec![
        Entry {
            name: "modelDescription.xml".into(),
            data: md.into_bytes(),
            executable: false,
        },
        Entry {
            name: "model.png".into(),
            data: icon,
            executable: false,
        },
        Entry {
            name: format!("binaries/linux64/{MODEL_IDENTIFIER}.so"),
            data: lib,
            executable: true,
        },
        Entry {
            name: "documentation/index.html".into(),
            data: html.into_bytes(),
            executable: false,
        },
        Entry {
            name: docs::PLOT_ENTRY.into(),
            data: plot,
            executable: false,
        },
        Entry {
            name: REFERENCE_ENTRY.into(),
            data: csv.into_bytes(),
            executable: false,
        },
    ];
    let fmu = fmu_path();
    archive::write_fmu(&fmu, &entries)?;

    banner("checking the zip layout and validating with FMPy (fmpy.validate_fmu)");
    let bytes = read_bytes(&fmu)?;
    for (name, method, needed) in archive::central_directory(&bytes)? {
        if let Some(why) = archive::check_name(&name) {
            return Err(Error::Check(format!("zip entry {name:?} {why}")));
        }
        if method != 0 && method != 8 {
            return Err(Error::Check(format!(
                "zip entry {name}: compression method {method} (only store/deflate allowed)"
            )));
        }
        if needed > 20 {
            return Err(Error::Check(format!(
                "zip entry {name}: version needed {needed} > 2.0 (zip64?)"
            )));
        }
    }
    run(std::process::Command::new(&python)
        .current_dir(&root)
        .arg(root.join("build/py/validate.py"))
        .arg(&fmu))
    .map_err(|e| Error::Check(format!("FMPy's validation of the FMU failed: {e}")))?;

    let size = bytes.len() as f64 / 1e6;
    eprintln!(
        "\npackaged {} ({size:.2} MB) in {:.1} s",
        fmu.display(),
        started.elapsed().as_secs_f64()
    );
    Ok(fmu)
}
