//! Running other programs: say what runs, and fail loudly with the exit status.

use std::ffi::OsStr;
use std::io::{BufRead, BufReader, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use crate::{Error, Result};

/// The cargo that runs us (cargo sets `CARGO` for `cargo run`), else `cargo` on PATH.
pub fn cargo() -> Command {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut c = Command::new(cargo);
    c.current_dir(crate::repo_root());
    c
}

/// The whole command line, for messages.
pub fn describe(c: &Command) -> String {
    let mut s = c.get_program().to_string_lossy().into_owned();
    for a in c.get_args() {
        s.push(' ');
        s.push_str(&a.to_string_lossy());
    }
    s
}

/// Print a step banner.
pub fn banner(what: &str) {
    eprintln!("\n==> {what}");
}

/// How often a running command that has been quiet gets a "still running" line.
const HEARTBEAT: Duration = Duration::from_secs(15);

/// Run to completion with inherited stdio, saying how long it took (and, every 15 s, that
/// it is still running: a fat-LTO link or a long test prints nothing for a while); the exit
/// status, or an error if it could not start.
pub fn status(c: &mut Command) -> Result<ExitStatus> {
    let what = describe(c);
    eprintln!("    $ {what}");
    let started = Instant::now();
    let mut child = c.spawn().map_err(|e| Error::Command {
        what: what.clone(),
        detail: format!("could not start: {e}"),
    })?;
    // Its output goes straight to the terminal, unseen here: a line every 15 s.
    let quiet = Mutex::new(Instant::now());
    let st = wait_with_heartbeat(&mut child, &what, &quiet, true)?;
    eprintln!("    ({} s: {})", seconds(started.elapsed()), short(&what));
    Ok(st)
}

/// Wait for `child`, printing a "still running" line whenever nothing was printed for 15 s
/// (`quiet` holds when the last line was; `always`: every 15 s, the output being unseen).
fn wait_with_heartbeat(
    child: &mut Child,
    what: &str,
    quiet: &Mutex<Instant>,
    always: bool,
) -> Result<ExitStatus> {
    let started = Instant::now();
    loop {
        match child.try_wait() {
            Ok(Some(st)) => return Ok(st),
            Ok(None) => {}
            Err(e) => {
                return Err(Error::Command {
                    what: what.to_string(),
                    detail: format!("could not wait for it: {e}"),
                })
            }
        }
        {
            let mut last = quiet.lock().unwrap_or_else(|p| p.into_inner());
            if last.elapsed() >= HEARTBEAT {
                let silent = if always {
                    String::new()
                } else {
                    " (no output for 15 s)".into()
                };
                eprintln!(
                    "    ... still running after {:.0} s{silent}: {}",
                    started.elapsed().as_secs_f64(),
                    short(what)
                );
                *last = Instant::now();
            }
        }
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// Run `c` to completion, its stdout returned, its stderr printed as it comes, each line
/// after `prefix` (parallel builds: which one it is) and copied to `log` if given; a
/// "still running" line when it has been quiet for 15 s. An error unless it exits with 0.
pub fn stream(c: &mut Command, prefix: &str, log: Option<&Path>) -> Result<String> {
    let what = describe(c);
    let mut log_file = match log {
        Some(path) => {
            let io = |source| Error::Io {
                path: path.to_path_buf(),
                source,
            };
            if let Some(dir) = path.parent() {
                std::fs::create_dir_all(dir).map_err(io)?;
            }
            Some(std::fs::File::create(path).map_err(io)?)
        }
        None => None,
    };
    let mut child = c
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| Error::Command {
            what: what.clone(),
            detail: format!("could not start: {e}"),
        })?;
    let quiet = Mutex::new(Instant::now());
    let (mut out, err) = (child.stdout.take(), child.stderr.take());
    let (stdout, st) = std::thread::scope(|s| {
        let reader = s.spawn(|| {
            let mut text = String::new();
            if let Some(o) = out.as_mut() {
                let _ = o.read_to_string(&mut text);
            }
            text
        });
        s.spawn(|| {
            let Some(err) = err else { return };
            for line in BufReader::new(err).lines().map_while(std::io::Result::ok) {
                eprintln!("{prefix}{line}");
                if let Some(f) = log_file.as_mut() {
                    let _ = writeln!(f, "{line}");
                }
                *quiet.lock().unwrap_or_else(|p| p.into_inner()) = Instant::now();
            }
        });
        let st = wait_with_heartbeat(&mut child, &what, &quiet, false);
        (reader.join().unwrap_or_default(), st)
    });
    let st = st?;
    if st.success() {
        Ok(stdout)
    } else {
        Err(Error::Command {
            what,
            detail: format!("exit status {}\n{stdout}", code(st)),
        })
    }
}

/// Run `c` to completion, its stdout returned, its stderr printed as it comes.
pub fn capture(c: &mut Command) -> Result<String> {
    stream(c, "    ", None)
}

/// A duration for messages: one decimal below a minute, else "2 min 05 s".
pub fn seconds(d: Duration) -> String {
    let s = d.as_secs_f64();
    if s < 60.0 {
        format!("{s:.1}")
    } else {
        format!("{} min {:02.0}", (s / 60.0).floor(), s % 60.0)
    }
}

/// The program and its first few words that are not options, for progress lines
/// ("python pip install", "cargo build").
fn short(what: &str) -> String {
    let name = |w: &str| {
        std::path::Path::new(w)
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_else(|| w.to_string())
    };
    let words: Vec<String> = what
        .split(' ')
        .filter(|w| !w.starts_with('-'))
        .take(3)
        .map(name)
        .collect();
    words.join(" ")
}

/// Run to completion; an error unless it exits with status 0.
pub fn run(c: &mut Command) -> Result<()> {
    let st = status(c)?;
    if st.success() {
        Ok(())
    } else {
        Err(Error::Command {
            what: describe(c),
            detail: format!("exit status {}", code(st)),
        })
    }
}

/// The exit code as text (or the signal that ended it).
pub fn code(st: ExitStatus) -> String {
    match st.code() {
        Some(c) => c.to_string(),
        None => "none (killed by a signal)".into(),
    }
}

/// Is `program` startable (`program --version` exits 0)?
pub fn available(program: impl AsRef<OsStr>, args: &[&str]) -> bool {
    Command::new(program)
        .args(args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .map(|s| s.success())
        .unwrap_or(false)
}

/// The release build of the FMU's shared library.
pub fn fmu_library() -> PathBuf {
    target_dir().join("release").join("libtrilayer_fmu.so")
}

/// The workspace's target directory (CARGO_TARGET_DIR if set).
pub fn target_dir() -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(d) => {
            let d = PathBuf::from(d);
            if d.is_absolute() {
                d
            } else {
                crate::repo_root().join(d)
            }
        }
        None => crate::repo_root().join("target"),
    }
}

/// A command started in the background (an install that waits on the network while the
/// foreground compiles), its stdout and stderr going to a log file. [`Background::join`]
/// waits for it and prints the log; dropping it waits too (an apt-get or pip install is
/// never cut off halfway).
pub struct Background {
    what: String,
    child: Option<std::process::Child>,
    log: PathBuf,
    started: Instant,
}

impl Background {
    /// Start `c` with its output going to `log`.
    pub fn spawn(c: &mut Command, log: PathBuf) -> Result<Background> {
        let what = describe(c);
        let io = |source| Error::Io {
            path: log.clone(),
            source,
        };
        if let Some(dir) = log.parent() {
            std::fs::create_dir_all(dir).map_err(io)?;
        }
        let out = std::fs::File::create(&log).map_err(io)?;
        let err = out.try_clone().map_err(io)?;
        let child = c
            .stdin(std::process::Stdio::null())
            .stdout(out)
            .stderr(err)
            .spawn()
            .map_err(|e| Error::Command {
                what: what.clone(),
                detail: format!("could not start: {e}"),
            })?;
        eprintln!(
            "    started in the background: {what}\n    (output: {})",
            log.display()
        );
        Ok(Background {
            what,
            child: Some(child),
            log,
            started: Instant::now(),
        })
    }

    /// Wait for it to end, print what it printed; an error unless it exited with 0.
    pub fn join(mut self) -> Result<()> {
        self.wait()
    }

    fn wait(&mut self) -> Result<()> {
        let Some(mut child) = self.child.take() else {
            return Ok(());
        };
        let waited = Instant::now();
        let ended_before = matches!(child.try_wait(), Ok(Some(_)));
        banner(&format!(
            "{} in the background: {} (started {} s ago)",
            if ended_before { "ran" } else { "running" },
            short(&self.what),
            seconds(self.started.elapsed()),
        ));
        eprintln!("    $ {}", self.what);
        // Its log so far, then each new line as it is written, until it ends.
        let mut printed = 0;
        let show = |printed: &mut usize| {
            let text = std::fs::read_to_string(&self.log).unwrap_or_default();
            let Some(done) = text.get(*printed..).and_then(|t| t.rfind('\n')) else {
                return false;
            };
            for line in text[*printed..*printed + done].lines() {
                eprintln!("    | {line}");
            }
            *printed += done + 1;
            true
        };
        let mut quiet = Instant::now();
        let st = loop {
            if show(&mut printed) {
                quiet = Instant::now();
            }
            match child.try_wait() {
                Ok(Some(st)) => break st,
                Ok(None) => {}
                Err(e) => {
                    return Err(Error::Command {
                        what: self.what.clone(),
                        detail: format!("could not wait for it: {e}"),
                    })
                }
            }
            if quiet.elapsed() >= HEARTBEAT {
                eprintln!(
                    "    ... still waiting for it after {:.0} s: {}",
                    waited.elapsed().as_secs_f64(),
                    short(&self.what)
                );
                quiet = Instant::now();
            }
            std::thread::sleep(Duration::from_millis(200));
        };
        show(&mut printed);
        let text = std::fs::read_to_string(&self.log).unwrap_or_default();
        if let Some(rest) = text.get(printed..).filter(|r| !r.is_empty()) {
            eprintln!("    | {rest}");
        }
        if !ended_before {
            eprintln!("    (waited {} s for it here)", seconds(waited.elapsed()));
        }
        if st.success() {
            Ok(())
        } else {
            Err(Error::Command {
                what: self.what.clone(),
                detail: format!("exit status {}", code(st)),
            })
        }
    }
}

impl Drop for Background {
    fn drop(&mut self) {
        if self.child.is_some() {
            eprintln!(
                "    waiting for the background {} to end",
                short(&self.what)
            );
            let _ = self.wait();
        }
    }
}

/// CPU seconds (user + system) of this process's children that have ended and been waited
/// for, from /proc/self/stat (Linux); `None` elsewhere.
pub fn children_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // The fields after the command name (which is in parentheses and may hold spaces):
    // state is field 3, cutime and cstime are fields 16 and 17, in clock ticks (USER_HZ,
    // 100 on Linux).
    let rest = &stat[stat.rfind(')')? + 2..];
    let fields: Vec<&str> = rest.split(' ').collect();
    let ticks = |i: usize| fields.get(i - 3)?.parse::<f64>().ok();
    Some((ticks(16)? + ticks(17)?) / 100.0)
}
