//! The programs the build and the tests call beyond cargo and Python, as listed (with the
//! package of each and a command that checks it runs) in scripts/tools.txt, the one list
//! that scripts/install-tools.sh installs from and checks after installing.

use std::process::{Command, Stdio};

use crate::platforms::toolchain::cross_venv;

/// The list (package | check | what calls it), compiled in.
const TOOLS: &str = include_str!("../../scripts/tools.txt");

/// The script that installs every tool (as root) and checks that each runs.
pub const INSTALL_SCRIPT: &str = "scripts/install-tools.sh";

/// The rows of the list: (package, check command, what calls it).
pub fn rows() -> impl Iterator<Item = (&'static str, &'static str, &'static str)> {
    TOOLS
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .filter_map(|l| {
            let mut f = l.split('|').map(str::trim);
            Some((f.next()?, f.next()?, f.next()?))
        })
}

/// Does the tool of `package` (a row of the list) run here?
pub fn runs(package: &str) -> bool {
    rows()
        .filter(|(p, _, _)| *p == package)
        .all(|(_, check, _)| {
            Command::new("bash")
                .args(["-c", check])
                .env("CROSS_VENV", cross_venv())
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .status()
                .is_ok_and(|s| s.success())
        })
}

/// Why a step cannot run without the tool of `package`, and how to install it.
pub fn missing(package: &str) -> String {
    let what = rows()
        .find(|(p, _, _)| *p == package)
        .map_or("", |(_, _, what)| what);
    format!("{package} is not installed ({what}): sudo bash {INSTALL_SCRIPT}, or apt-get install {package}")
}

/// `bash scripts/install-tools.sh --check`: does every tool of the list run?
pub fn complete() -> bool {
    script(&["--check"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// `bash scripts/install-tools.sh ARGS` from the repository root.
pub fn script(args: &[&str]) -> Command {
    let mut c = Command::new("bash");
    c.current_dir(crate::repo_root())
        .arg(INSTALL_SCRIPT)
        .args(args)
        .env("CROSS_VENV", cross_venv());
    c
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_row_has_a_package_a_check_and_a_reason() {
        let rows: Vec<_> = super::rows().collect();
        assert!(rows.len() > 10, "{rows:?}");
        for (p, check, what) in rows {
            assert!(
                !p.is_empty() && !check.is_empty() && !what.is_empty(),
                "{p}"
            );
        }
        assert!(super::rows().any(|(p, _, _)| p == "rust-web-llvm"));
    }
}
