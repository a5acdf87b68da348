//! Running each built library through the C importers of tests/c_driver/ (fmi2_driver.c
//! and fmi3_driver.c, one per FMI version): linux64 natively, win64 under Wine,
//! aarch64-linux under qemu-user. The drivers print every result as exact bit patterns;
//! the outputs of all platforms must be identical byte for byte (same IEEE arithmetic,
//! same operation order: the solver uses no fused multiply-add and no platform maths
//! beyond correctly rounded sqrt), and the FMI 3.0 driver's experiment lines must equal
//! the FMI 2.0 driver's.
//!
//! darwin64 cannot run here; [`super::inspect`] checks it structurally.

use std::path::{Path, PathBuf};
use std::process::Command;

use trilayer_fmu::interface::DEFAULT_EXPERIMENT;
use trilayer_fmu::variables::{self, Causality, VarType};

use super::toolchain::find_program;
use super::wine;
use super::Platform;
use crate::process::{capture, describe, run};
use crate::{Error, Fmi, Result};

impl Fmi {
    /// The driver's C source.
    pub fn source(self) -> &'static str {
        match self {
            Fmi::V2 => "tests/c_driver/fmi2_driver.c",
            Fmi::V3 => "tests/c_driver/fmi3_driver.c",
        }
    }

    fn stem(self) -> &'static str {
        match self {
            Fmi::V2 => "fmi2_driver",
            Fmi::V3 => "fmi3_driver",
        }
    }
}

/// The FMI 2.0 driver's C source.
pub const SOURCE: &str = "tests/c_driver/fmi2_driver.c";

fn driver_dir() -> PathBuf {
    super::build::platforms_dir().join("driver")
}

/// The C compiler for the driver of `platform` and the executable it writes.
fn compiler(platform: Platform, fmi: Fmi) -> Option<(&'static str, PathBuf)> {
    let dir = driver_dir();
    let stem = fmi.stem();
    match platform {
        Platform::Linux64 => Some(("gcc", dir.join(format!("{stem}-linux64")))),
        Platform::Win64 => Some(("x86_64-w64-mingw32-gcc", dir.join(format!("{stem}.exe")))),
        Platform::Aarch64Linux => {
            Some(("aarch64-linux-gnu-gcc", dir.join(format!("{stem}-aarch64"))))
        }
        Platform::Darwin64 => None,
    }
}

/// What runs the driver of `platform` on this x86-64 Linux machine, or what to install.
pub fn runner(platform: Platform) -> std::result::Result<Vec<String>, String> {
    match platform {
        Platform::Linux64 => Ok(Vec::new()),
        Platform::Win64 => find_program(&["wine"])
            .map(|w| vec![w.display().to_string()])
            .ok_or_else(|| "no wine (apt-get install wine wine64)".into()),
        Platform::Aarch64Linux => find_program(&["qemu-aarch64-static", "qemu-aarch64"])
            .map(|q| {
                vec![
                    q.display().to_string(),
                    "-L".into(),
                    "/usr/aarch64-linux-gnu".into(),
                ]
            })
            .ok_or_else(|| "no qemu-aarch64 (apt-get install qemu-user)".into()),
        Platform::Darwin64 => Err("macOS binaries cannot run on Linux".into()),
    }
}

/// Compile the driver for `platform`.
fn compile(platform: Platform, fmi: Fmi) -> Result<PathBuf> {
    let (cc, exe) = compiler(platform, fmi)
        .ok_or_else(|| Error::Check(format!("no C driver for {platform}")))?;
    std::fs::create_dir_all(driver_dir()).map_err(|source| Error::Io {
        path: driver_dir(),
        source,
    })?;
    let mut c = Command::new(cc);
    c.current_dir(crate::repo_root())
        .args(["-std=c11", "-O2", "-Wall", "-Wextra", "-Werror"])
        .args(experiment_defines())
        .arg("-o")
        .arg(&exe)
        .arg(fmi.source());
    if platform != Platform::Win64 {
        c.arg("-ldl");
    }
    run(&mut c)?;
    Ok(exe)
}

/// The driver's arguments after the library: GUID (FMI 2.0) or instantiation token
/// (FMI 3.0), the input `U`, every Real output.
fn experiment_args_for(fmi: Fmi) -> Vec<String> {
    let mut args = experiment_args();
    if fmi == Fmi::V3 {
        args[0] = trilayer_fmu::interface::instantiation_token().into();
    }
    args
}

/// The default experiment as C definitions (`{:?}` prints a double with its point or exponent).
fn experiment_defines() -> Vec<String> {
    let e = DEFAULT_EXPERIMENT;
    assert_eq!(e.start_time, 0.0, "the C driver starts at t = 0");
    let steps = ((e.stop_time - e.start_time) / e.step_size).round();
    vec![
        format!("-DSTOP_TIME={:?}", e.stop_time),
        format!("-DSTEP_SIZE={:?}", e.step_size),
        format!("-DSTEPS={steps}"),
        format!("-DTOLERANCE={:?}", e.tolerance),
        format!("-DAMPLITUDE={:?}", e.drive.amplitude),
        format!("-DFREQUENCY={:?}", e.drive.frequency),
    ]
}

/// The FMI 2.0 driver's arguments after the library: GUID, the input `U`, every Real output.
fn experiment_args() -> Vec<String> {
    let input = variables::by_name("U").map(|v| v.vr).unwrap_or(0);
    let outputs: Vec<String> = variables::variables()
        .iter()
        .filter(|v| v.causality == Causality::Output && v.ty == VarType::Real)
        .map(|v| v.vr.to_string())
        .collect();
    vec![
        variables::guid().into(),
        input.to_string(),
        outputs.join(","),
    ]
}

/// Run the FMI 2.0 driver of `platform` on `library`; its standard output.
pub fn run_driver(platform: Platform, library: &Path) -> Result<String> {
    run_driver_for(platform, library, Fmi::V2)
}

/// Run the driver of `fmi` for `platform` on `library`; its standard output.
pub fn run_driver_for(platform: Platform, library: &Path, fmi: Fmi) -> Result<String> {
    let exe = compile(platform, fmi)?;
    let runner = runner(platform).map_err(|why| Error::Check(format!("{platform}: {why}")))?;
    let mut c = match runner.split_first() {
        Some((program, args)) => {
            let mut c = Command::new(program);
            c.args(args).arg(&exe);
            c
        }
        None => Command::new(&exe),
    };
    let library_arg = if platform == Platform::Win64 {
        wine::prepare(&mut c)?;
        wine::windows_path(library)
    } else {
        library.display().to_string()
    };
    c.arg(library_arg).args(experiment_args_for(fmi));
    eprintln!("    $ {}", describe(&c));
    // Wine's first start in a new prefix is quiet for half a minute: stderr as it comes.
    capture(&mut c)
}

/// The lines of a driver's output that describe the experiment's results, the same for
/// both FMI versions (not the function count, the version strings or the FMU state's size
/// and digest, whose byte format carries the FMI version's own header).
pub fn experiment_lines(out: &str) -> String {
    out.lines()
        .filter(|l| {
            !(l.starts_with("functions resolved")
                || l.starts_with("fmi2GetVersion")
                || l.starts_with("fmi3GetVersion")
                || l.starts_with("state at t"))
        })
        .map(|l| format!("{l}\n"))
        .collect()
}

/// The first line where two driver outputs differ.
pub fn first_difference(a: &str, b: &str) -> Option<(usize, String, String)> {
    let (mut la, mut lb) = (a.lines(), b.lines());
    for n in 1.. {
        match (la.next(), lb.next()) {
            (None, None) => return None,
            (x, y) if x == y => continue,
            (x, y) => {
                return Some((n, x.unwrap_or("<end>").into(), y.unwrap_or("<end>").into()));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_differing_line_is_reported() {
        assert_eq!(first_difference("a\nb\n", "a\nb\n"), None);
        assert_eq!(
            first_difference("a\nb\nc", "a\nB\nc"),
            Some((2, "b".into(), "B".into()))
        );
        assert_eq!(
            first_difference("a", "a\nb"),
            Some((2, "<end>".into(), "b".into()))
        );
    }

    #[test]
    fn the_driver_is_compiled_with_the_default_experiment() {
        let e = DEFAULT_EXPERIMENT;
        let value = |name: &str| -> f64 {
            let prefix = format!("-D{name}=");
            let d = experiment_defines();
            let v = d.iter().find_map(|d| d.strip_prefix(&prefix));
            v.and_then(|v| v.parse().ok()).unwrap_or(f64::NAN)
        };
        assert_eq!(value("STOP_TIME"), e.stop_time);
        assert_eq!(value("STEP_SIZE"), e.step_size);
        assert_eq!(value("STEPS") * e.step_size, e.stop_time);
        assert_eq!(value("TOLERANCE"), e.tolerance);
        assert_eq!(value("AMPLITUDE"), e.drive.amplitude);
        assert_eq!(value("FREQUENCY"), e.drive.frequency);
    }

    #[test]
    fn the_driver_gets_the_guid_the_input_and_every_real_output() {
        let args = experiment_args();
        assert_eq!(args[0], variables::guid());
        assert_eq!(args[1], "0");
        let outputs: Vec<&str> = args[2].split(',').collect();
        assert!(outputs.len() > 10 && outputs.contains(&"4"), "{outputs:?}");
    }
}
