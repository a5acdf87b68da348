//! The checks every packaged binary passes, whatever the platform: it exports exactly
//! the 34 fmi2 functions of FMI 2.0 (common + Co-Simulation) and the 75 fmi3 functions of
//! FMI 3.0 (one library serves both FMUs) and no Rust symbol, it is
//! stripped, it links only system libraries every machine of that platform has, and for
//! darwin64 both slices are there, with the install name `@rpath/TrilayerActuator.dylib`,
//! the minimum macOS set on purpose and, on arm64, a valid ad-hoc code signature.
//!
//! ELF is read with binutils' `readelf` (both architectures), PE and Mach-O with the
//! small readers here and in [`super::macho`].

use std::collections::BTreeSet;
use std::path::Path;
use std::process::Command;

use trilayer_fmu::interface::FMI2_CS_FUNCTION_NAMES;
use trilayer_fmu::interface::FMI3_FUNCTION_NAMES;

use super::macho::{self, CPU_TYPE_ARM64, CS_ADHOC, MH_DYLIB};
use super::{Platform, MACOS_MIN_ARM64, MACOS_MIN_X86_64};
use crate::process::describe;
use crate::{Error, Result, MODEL_IDENTIFIER};

/// Libraries a Linux FMU may link: glibc's and libgcc's, present on every distribution.
const LINUX_LIBRARIES: [&str; 8] = [
    "libc.so.6",
    "libm.so.6",
    "libdl.so.2",
    "libpthread.so.0",
    "librt.so.1",
    "libgcc_s.so.1",
    "ld-linux-x86-64.so.2",
    "ld-linux-aarch64.so.1",
];

/// DLLs a Windows FMU may import: part of every Windows 10 and later (no MinGW runtime
/// DLL such as libgcc_s_seh-1.dll or libwinpthread-1.dll, no Visual C++ redistributable).
const WINDOWS_DLLS: [&str; 10] = [
    "kernel32.dll",
    "ntdll.dll",
    "msvcrt.dll",
    "advapi32.dll",
    "ws2_32.dll",
    "userenv.dll",
    "bcrypt.dll",
    "bcryptprimitives.dll",
    "api-ms-win-core-synch-l1-2-0.dll",
    "shell32.dll",
];

/// The symbols zig's Mach-O linker defines and exports in every dylib.
const ZIG_LINKER_SYMBOLS: [&str; 2] = ["__mh_dylib_header", "___dso_handle"];

fn expected_exports() -> BTreeSet<String> {
    FMI2_CS_FUNCTION_NAMES
        .iter()
        .chain(FMI3_FUNCTION_NAMES)
        .map(|s| s.to_string())
        .collect()
}

fn check(ok: bool, what: impl FnOnce() -> String) -> Result<()> {
    if ok {
        Ok(())
    } else {
        Err(Error::Check(what()))
    }
}

/// Record a problem (the Mach-O check reports all of them at once).
fn note(problems: &mut Vec<String>, ok: bool, what: impl FnOnce() -> String) {
    if !ok {
        problems.push(what());
    }
}

fn compare_exports(platform: Platform, have: &BTreeSet<String>) -> Result<()> {
    let want = expected_exports();
    let extra: Vec<&String> = have.difference(&want).collect();
    let absent: Vec<&String> = want.difference(have).collect();
    check(extra.is_empty() && absent.is_empty(), || {
        format!("{platform}: exports differ from the 34 fmi2 and 75 fmi3 functions: extra {extra:?}, missing {absent:?}")
    })
}

/// Check the library of `platform` at `path`; the facts found, one line each.
pub fn inspect(platform: Platform, path: &Path) -> Result<Vec<String>> {
    let bytes = std::fs::read(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let mut facts = vec![format!("{} bytes", bytes.len())];
    match platform {
        Platform::Linux64 | Platform::Aarch64Linux => elf(platform, path, &mut facts)?,
        Platform::Win64 => pe(&bytes, &mut facts)?,
        Platform::Darwin64 => mach_o(&bytes, &mut facts)?,
    }
    Ok(facts)
}

fn readelf(args: &[&str], path: &Path) -> Result<String> {
    let mut c = Command::new("readelf");
    c.args(args).arg(path);
    let out = c.output().map_err(|e| Error::Command {
        what: describe(&c),
        detail: format!("could not start (binutils): {e}"),
    })?;
    check(out.status.success(), || {
        format!(
            "{} failed: {}",
            describe(&c),
            String::from_utf8_lossy(&out.stderr)
        )
    })?;
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

fn elf(platform: Platform, path: &Path, facts: &mut Vec<String>) -> Result<()> {
    let machine = readelf(&["-h", "-W"], path)?;
    let want_machine = match platform {
        Platform::Aarch64Linux => "AArch64",
        _ => "X86-64",
    };
    check(
        machine
            .lines()
            .any(|l| l.contains("Machine:") && l.contains(want_machine)),
        || {
            format!(
                "{platform}: {} is not an {want_machine} ELF",
                path.display()
            )
        },
    )?;
    // Defined functions of the dynamic symbol table (columns: Num Value Size Type Bind Vis Ndx Name).
    let dynsym = readelf(&["--dyn-syms", "-W"], path)?;
    let mut exports = BTreeSet::new();
    let mut glibc = (0u32, 0u32);
    for line in dynsym.lines() {
        let f: Vec<&str> = line.split_whitespace().collect();
        if f.len() < 8 || !f[0].ends_with(':') {
            continue;
        }
        let name = f[7].split('@').next().unwrap_or("");
        if let Some(v) = f[7].split("@GLIBC_").nth(1) {
            let mut p = v.split('.').map(|x| x.parse::<u32>().unwrap_or(0));
            glibc = glibc.max((p.next().unwrap_or(0), p.next().unwrap_or(0)));
        }
        if f[6] == "UND" {
            continue;
        }
        check(!name.starts_with("_ZN") && !name.starts_with("_R"), || {
            format!("{platform}: the dynamic symbol table leaks the Rust symbol {name}")
        })?;
        if f[3] == "FUNC" && f[4] == "GLOBAL" {
            exports.insert(name.to_string());
        }
    }
    compare_exports(platform, &exports)?;
    let sections = readelf(&["-S", "-W"], path)?;
    check(
        !sections.contains(".symtab") && !sections.contains(".debug_"),
        || format!("{platform}: not stripped (.symtab or .debug_* sections present)"),
    )?;
    let dynamic = readelf(&["-d", "-W"], path)?;
    let needed: Vec<String> = dynamic
        .lines()
        .filter(|l| l.contains("(NEEDED)"))
        .filter_map(|l| l.split('[').nth(1)?.split(']').next().map(str::to_string))
        .collect();
    for lib in &needed {
        check(LINUX_LIBRARIES.contains(&lib.as_str()), || {
            format!("{platform}: links {lib}, not a library of every Linux")
        })?;
    }
    facts.push(format!("{want_machine} ELF shared object, stripped"));
    facts.push(format!(
        "exports the {} fmi2 and fmi3 functions and nothing else",
        exports.len()
    ));
    facts.push(format!(
        "links {}; needs glibc >= {}.{}",
        needed.join(", "),
        glibc.0,
        glibc.1
    ));
    Ok(())
}

/// The parts of a PE image the checks need.
struct PeInfo {
    machine: u16,
    coff_symbols: u32,
    sections: Vec<(String, u32, u32, u32)>, // name, rva, size, file offset
    exports: BTreeSet<String>,
    dll_name: String,
    imports: Vec<String>,
}

fn u16le(b: &[u8], at: usize) -> std::result::Result<u16, String> {
    b.get(at..at + 2)
        .map(|s| u16::from_le_bytes([s[0], s[1]]))
        .ok_or_else(|| format!("PE truncated at {at}"))
}

fn u32le(b: &[u8], at: usize) -> std::result::Result<u32, String> {
    b.get(at..at + 4)
        .map(|s| u32::from_le_bytes([s[0], s[1], s[2], s[3]]))
        .ok_or_else(|| format!("PE truncated at {at}"))
}

fn pe_string(b: &[u8], at: usize) -> std::result::Result<String, String> {
    let rest = b.get(at..).ok_or("PE string out of range")?;
    let end = rest.iter().position(|&c| c == 0).unwrap_or(rest.len());
    Ok(String::from_utf8_lossy(&rest[..end]).into_owned())
}

fn parse_pe(b: &[u8]) -> std::result::Result<PeInfo, String> {
    if b.get(0..2) != Some(b"MZ") {
        return Err("not a PE image (no MZ header)".into());
    }
    let pe = u32le(b, 0x3c)? as usize;
    if b.get(pe..pe + 4) != Some(b"PE\0\0") {
        return Err("no PE signature".into());
    }
    let coff = pe + 4;
    let machine = u16le(b, coff)?;
    let nsections = u16le(b, coff + 2)? as usize;
    let coff_symbols = u32le(b, coff + 12)?;
    let opt_size = u16le(b, coff + 16)? as usize;
    let opt = coff + 20;
    if u16le(b, opt)? != 0x20b {
        return Err("not a PE32+ (64-bit) image".into());
    }
    let dirs = u32le(b, opt + 108)? as usize;
    let dir = |k: usize| -> std::result::Result<(u32, u32), String> {
        if k >= dirs {
            return Ok((0, 0));
        }
        Ok((u32le(b, opt + 112 + 8 * k)?, u32le(b, opt + 116 + 8 * k)?))
    };
    let mut sections = Vec::new();
    for k in 0..nsections {
        let at = opt + opt_size + 40 * k;
        let name = pe_string(&b[at..at + 8], 0)?;
        let vsize = u32le(b, at + 8)?;
        let rva = u32le(b, at + 12)?;
        let raw_size = u32le(b, at + 16)?;
        let raw = u32le(b, at + 20)?;
        sections.push((name, rva, vsize.max(raw_size), raw));
    }
    let offset = |rva: u32| -> std::result::Result<usize, String> {
        sections
            .iter()
            .find(|(_, va, size, _)| rva >= *va && rva < va + size)
            .map(|(_, va, _, raw)| (rva - va + raw) as usize)
            .ok_or_else(|| format!("RVA {rva:#x} is in no section"))
    };
    let mut exports = BTreeSet::new();
    let mut dll_name = String::new();
    let (export_rva, _) = dir(0)?;
    if export_rva != 0 {
        let e = offset(export_rva)?;
        dll_name = pe_string(b, offset(u32le(b, e + 12)?)?)?;
        let names = u32le(b, e + 24)? as usize;
        let table = offset(u32le(b, e + 32)?)?;
        for k in 0..names {
            exports.insert(pe_string(b, offset(u32le(b, table + 4 * k)?)?)?);
        }
    }
    let mut imports = Vec::new();
    let (import_rva, _) = dir(1)?;
    if import_rva != 0 {
        let mut d = offset(import_rva)?;
        loop {
            let name_rva = u32le(b, d + 12)?;
            if name_rva == 0 {
                break;
            }
            imports.push(pe_string(b, offset(name_rva)?)?);
            d += 20;
        }
    }
    Ok(PeInfo {
        machine,
        coff_symbols,
        sections,
        exports,
        dll_name,
        imports,
    })
}

fn pe(bytes: &[u8], facts: &mut Vec<String>) -> Result<()> {
    let p = Platform::Win64;
    let info = parse_pe(bytes).map_err(|e| Error::Check(format!("{p}: {e}")))?;
    check(info.machine == 0x8664, || {
        format!("{p}: machine {:#x}, not x86-64", info.machine)
    })?;
    compare_exports(p, &info.exports)?;
    for name in &info.exports {
        check(!name.starts_with("_ZN") && !name.starts_with("_R"), || {
            format!("{p}: exports the Rust symbol {name}")
        })?;
    }
    check(
        info.coff_symbols == 0
            && !info
                .sections
                .iter()
                .any(|s| s.0.starts_with(".debug") || s.0.starts_with('/')),
        || {
            format!(
                "{p}: not stripped ({} COFF symbols, or debug sections)",
                info.coff_symbols
            )
        },
    )?;
    for dll in &info.imports {
        check(
            WINDOWS_DLLS.contains(&dll.to_ascii_lowercase().as_str()),
            || format!("{p}: imports {dll}, which a plain Windows 10 does not have"),
        )?;
    }
    facts.push(format!(
        "PE32+ x86-64 DLL {:?}, stripped (no COFF symbol table)",
        info.dll_name
    ));
    facts.push(format!(
        "exports the {} fmi2 and fmi3 functions and nothing else",
        info.exports.len()
    ));
    facts.push(format!("imports {}", info.imports.join(", ")));
    Ok(())
}

fn version(v: &str) -> (u32, u32, u32) {
    let mut p = v.split('.').map(|x| x.parse().unwrap_or(0));
    (
        p.next().unwrap_or(0),
        p.next().unwrap_or(0),
        p.next().unwrap_or(0),
    )
}

fn mach_o(bytes: &[u8], facts: &mut Vec<String>) -> Result<()> {
    // Every problem of every slice is reported, not only the first.
    let mut problems: Vec<String> = Vec::new();

    let p = Platform::Darwin64;
    let slices = macho::parse(bytes).map_err(|e| Error::Check(format!("{p}: {e}")))?;
    let archs: Vec<&str> = slices.iter().map(macho::Slice::arch).collect();
    facts.push(format!("Mach-O slices: {}", archs.join(" + ")));
    let install_name = format!("@rpath/{MODEL_IDENTIFIER}.dylib");
    for s in &slices {
        let arch = s.arch();
        note(&mut problems, s.file_type == MH_DYLIB, || {
            format!("{p} {arch}: not a dylib (type {})", s.file_type)
        });
        note(
            &mut problems,
            s.install_name.as_deref() == Some(install_name.as_str()),
            || {
                format!(
                    "{p} {arch}: install name {:?}, want {install_name}",
                    s.install_name
                )
            },
        );
        let want_min = version(if s.cpu_type == CPU_TYPE_ARM64 {
            MACOS_MIN_ARM64
        } else {
            MACOS_MIN_X86_64
        });
        note(&mut problems, s.min_macos == Some(want_min), || {
            format!(
                "{p} {arch}: minimum macOS {:?}, want {want_min:?}",
                s.min_macos
            )
        });
        // zig's linker exports the two symbols it defines for every dylib (the Mach-O
        // header, as `__mh_dylib_header` and `___dso_handle`); they hold no code.
        let exports: BTreeSet<String> = s
            .exports
            .iter()
            .filter(|n| !ZIG_LINKER_SYMBOLS.contains(&n.as_str()))
            .map(|n| n.strip_prefix('_').unwrap_or(n).to_string())
            .collect();
        if let Err(e) = compare_exports(p, &exports) {
            problems.push(format!("{arch}: {e}"));
        }
        note(&mut problems, s.leaked_symbols.is_empty(), || {
            format!(
                "{p} {arch}: symbol table keeps {} Rust/debug symbols, e.g. {:?}",
                s.leaked_symbols.len(),
                s.leaked_symbols.first()
            )
        });
        for lib in &s.linked_libraries {
            note(
                &mut problems,
                lib.starts_with("/usr/lib/") || lib.starts_with("/System/Library/"),
                || format!("{p} {arch}: links {lib}, not a macOS system library"),
            );
        }
        let signature = match &s.signature {
            Some(sig) => {
                note(&mut problems, sig.valid, || {
                    format!("{p} {arch}: the code signature does not match the file")
                });
                format!(
                    "signed ({}{}, {} pages, identifier {:?}), hashes verified",
                    if sig.flags & CS_ADHOC != 0 {
                        "ad-hoc"
                    } else {
                        "not ad-hoc"
                    },
                    if sig.flags & macho::CS_LINKER_SIGNED != 0 {
                        ", linker-signed"
                    } else {
                        ""
                    },
                    sig.pages,
                    sig.identifier
                )
            }
            None => {
                note(&mut problems, s.cpu_type != CPU_TYPE_ARM64, || {
                    format!(
                        "{p} arm64: no code signature (macOS on Apple Silicon refuses to load it)"
                    )
                });
                "not signed (x86_64 needs no signature)".into()
            }
        };
        let (a, b, c) = s.min_macos.unwrap_or_default();
        facts.push(format!(
            "{arch}: dylib, install name {install_name}, minimum macOS {a}.{b}.{c}, exports the {} fmi2 and fmi3 functions and nothing else, links {}, {signature}",
            exports.len(),
            s.linked_libraries.join(", ")
        ));
    }
    note(
        &mut problems,
        archs.len() == 2 && archs.contains(&"x86_64") && archs.contains(&"arm64"),
        || format!("{p}: slices {archs:?}, want one x86_64 and one arm64"),
    );
    if problems.is_empty() {
        Ok(())
    } else {
        Err(Error::Check(format!("{p}: {}", problems.join("; "))))
    }
}
