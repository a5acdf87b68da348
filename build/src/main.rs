//! `cargo fmu <command>` (alias in .cargo/config.toml): package, demo, test, bench, codegen.

use std::process::ExitCode;

use fmu_build::commands;
use fmu_build::platforms::Platform;

const USAGE: &str = "usage: cargo fmu <command>

commands:
  demo              package, run the default experiment through FMPy, write out/demo/
  test              every check: fmt, clippy, cargo tests, codegen --check, package,
                    the FMPy/libcosim tests, the examples (creates .venv on first use)
  test-platforms [--no-wine-tests]
                    the platform steps of `test` alone: toolchains, package, the C driver
                    on linux64, win64 (Wine) and aarch64-linux (qemu), cargo test under Wine
  package [--platforms linux64,win64,darwin64,aarch64-linux]
                    build target/fmu/TrilayerActuator.fmu and TrilayerActuator-fmi3.fmu
                    (by default for every platform) and check every binary; needs only
                    cargo and the platforms' toolchains (no Python)
  figures           draw build/assets/model.png and default_experiment.png anew (venv)
  inspect PLATFORM FILE
                    check a built library as `package` does (exports, stripping, linked
                    libraries; for darwin64 slices, install name, minimum macOS, signature)
  codegen [--check] write (or check) the generated files: both modelDescription.xml,
                    docs/variables.md, examples/trilayer_sweep/default_experiment.json
  bench             cargo bench --bench simulation and the Python benchmarks; ratios to diffsol and scipy BDF
  venv              make .venv with every pinned lock of requirements/ (what `test` needs)
  install-tools     as root: what `test` installs with apt-get when it is missing (the
                    tools of scripts/tools.txt, installed by scripts/install-tools.sh)";

/// `cargo fmu inspect PLATFORM FILE`.
fn inspect(platform: &str, file: &str) -> fmu_build::Result<()> {
    let p = Platform::parse_list(platform)?[0];
    for fact in fmu_build::platforms::inspect::inspect(p, std::path::Path::new(file))? {
        println!("{p}: {fact}");
    }
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let result = match args.as_slice() {
        ["codegen"] => commands::codegen(false),
        ["codegen", "--check"] => commands::codegen(true),
        ["package"] => commands::package::package().map(|_| ()),
        ["package", "--platforms", list] => Platform::parse_list(list)
            .and_then(|p| commands::package::package_platforms(&p))
            .map(|_| ()),
        ["demo"] => commands::demo(),
        ["figures"] => commands::package::figures(),
        ["inspect", platform, file] => inspect(platform, file),
        ["test"] => commands::test::test(),
        ["test-platforms"] => fmu_build::platforms::testing::test_platforms(true),
        ["test-platforms", "--no-wine-tests"] => {
            fmu_build::platforms::testing::test_platforms(false)
        }
        ["bench"] => commands::bench(),
        ["venv"] => fmu_build::venv::ensure_for(fmu_build::venv::FOR_TEST).map(|_| ()),
        ["install-tools"] => commands::test::install_tools(),
        ["help" | "--help" | "-h"] => {
            println!("{USAGE}");
            Ok(())
        }
        _ => {
            eprintln!("{USAGE}");
            return ExitCode::from(2);
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("\nerror: {e}");
            ExitCode::FAILURE
        }
    }
}
