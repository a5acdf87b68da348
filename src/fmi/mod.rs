//! The FMI-neutral C-ABI core, written once for every FMI version and interface kind (the
//! counterpart of Reference-FMUs' `model.h` + `cosimulation.c`). Knows no physics and no
//! version: each version (`src/fmi2/`, `src/fmi3/`) is an `impl` [`version::Version`]
//! beside its C transcription, its exports, its call-order table and its status cast.
//!
//! - [`status`]: the neutral [`status::Status`], the [`status::Failure`] and
//!   [`status::FmiResult`] the safe code returns;
//! - [`version`]: what a version tells the core (call-order table, state names, logger,
//!   spellings);
//! - [`handle`]: the tagged pointers the importer holds (instances, FMU states);
//! - [`args`]: the NULL/length helpers and C strings of every export;
//! - [`guard`]: the one guard every export runs in: handle check, call-order check, panic
//!   boundary, logging of the failure, the version's rule after an Error;
//! - [`logging`]: the log-category filter and the logger interface;
//! - [`instance`]: the instance of any version and its shared life cycle;
//! - [`access`]: the shared get/set rules through the variable table;
//! - [`capabilities`]: the calls the declared capability flags switch off, refused;
//! - [`fmu_state`]: the FMU-state envelope and its six operations;
//! - [`model_exchange`]: the Model Exchange calls of any version (time, states,
//!   derivatives, nominals, event iteration) and the directional derivatives.
//!
//! ARCHITECTURE.md describes how Model Exchange plugs in.

pub mod access;
pub mod args;
pub mod capabilities;
pub mod fmu_state;
pub mod guard;
pub mod handle;
pub mod instance;
pub mod logging;
pub mod model_exchange;
pub mod status;
pub mod version;

#[cfg(test)]
mod toy;

#[cfg(test)]
mod tests {
    use std::path::Path;

    /// The code of a Rust source line: everything before a `//` comment.
    fn code(line: &str) -> &str {
        line.split("//").next().unwrap_or("")
    }

    /// The lines of `text` whose code names `other` (`fmi3`, `Fmi3`, `FMI 3`, ...).
    fn naming(text: &str, other: char) -> Vec<String> {
        let needles = [format!("fmi{other}"), format!("fmi {other}")];
        text.lines()
            .filter(|l| {
                let c = code(l).to_lowercase();
                needles.iter().any(|n| c.contains(n.as_str()))
            })
            .map(str::to_owned)
            .collect()
    }

    /// Each version's layer is written against the neutral core only: no code line of
    /// src/fmi2/ names FMI 3 and none of src/fmi3/ names FMI 2 (comments that compare the
    /// two standards may).
    #[test]
    fn neither_version_names_the_other() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut found = Vec::new();
        for (dir, other) in [("src/fmi2", '3'), ("src/fmi3", '2')] {
            let entries = std::fs::read_dir(root.join(dir)).expect(dir);
            let mut files = 0;
            for entry in entries.flatten() {
                let path = entry.path();
                if path.extension().is_some_and(|e| e == "rs") {
                    let text = std::fs::read_to_string(&path).expect("source");
                    for line in naming(&text, other) {
                        found.push(format!("{}: {line}", path.display()));
                    }
                    files += 1;
                }
            }
            assert!(files >= 5, "{dir}: only {files} sources found");
        }
        assert!(found.is_empty(), "{}", found.join("\n"));
    }

    #[test]
    fn the_scan_sees_code_and_skips_comments() {
        let text = "use crate::fmi2::types; // fmi3 here is a comment\n/// FMI 3.0 differs\nlet s = \"FMI 3.0\";";
        assert_eq!(naming(text, '3'), ["let s = \"FMI 3.0\";"]);
        assert_eq!(
            naming(text, '2'),
            ["use crate::fmi2::types; // fmi3 here is a comment"]
        );
    }
}
