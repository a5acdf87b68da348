//! The table-driven misuse matrix, run by tests/reliability/matrix.rs and
//! tests/reliability/matrix_params.rs. One [`Case`] = a name, a setup, the call, the
//! expected status, a substring the log must contain (or none at all), an optional extra
//! check, and what must still work afterwards — proven by running a step.
//!
//! What the FMI layer does after an error (and what the matrix asserts): an fmi2Error
//! from a bad argument or an illegal call changes nothing — the instance stays in its
//! state and continues (`After::Continues`). An invalid parameter is reported by
//! fmi2ExitInitializationMode (or by a getter that needs the model) and leaves the
//! instance in initializationMode; the strict reading of FMI 2.0 allows only fmi2Reset
//! or fmi2FreeInstance after an fmi2Error, and the matrix proves that path
//! (`After::ResetAndRerun`). Only a panic caught at the boundary (fmi2Fatal) makes an
//! instance unusable; no case here may produce one.
use std::ffi::CStr;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr::null_mut;

use crate::abi2::*;
pub use crate::fmi::*;

/// Where the instance is when the call is made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Setup {
    /// Straight after fmi2Instantiate.
    Instantiated,
    /// After fmi2SetupExperiment(stop 1 s) and fmi2EnterInitializationMode.
    InitMode,
    /// Initialized (stop 1 s) and one step of 1 ms done: stepComplete at t = 1 ms.
    Stepping,
    /// As `Stepping`, then fmi2Terminate.
    Terminated,
}

/// What must hold after the call.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum After {
    /// The instance continues from the state it was in (argument errors change nothing).
    Continues,
    /// fmi2Reset, then a full initialization and a step succeed (the strict reading).
    ResetAndRerun,
    /// The call had no instance of its own (NULL or refused handle, failed
    /// instantiate): the fixture instance is untouched and continues.
    NoInstance,
}

/// A [`Case`] of the matrix: `case!(name, setup, call, status, log, after [, check])`.
#[macro_export]
macro_rules! case {
    ($name:literal, $setup:expr, $call:expr, $status:expr, $log:expr, $after:expr) => {
        $crate::matrix::Case {
            name: $name,
            setup: $setup,
            call: $call,
            status: $status,
            log: $log,
            check: None,
            after: $after,
        }
    };
    ($name:literal, $setup:expr, $call:expr, $status:expr, $log:expr, $after:expr, $check:expr) => {
        $crate::matrix::Case {
            name: $name,
            setup: $setup,
            call: $call,
            status: $status,
            log: $log,
            check: Some($check),
            after: $after,
        }
    };
}

pub struct Case {
    pub name: &'static str,
    pub setup: Setup,
    pub call: fn(&Fmu) -> fmi2Status,
    pub status: fmi2Status,
    /// `Some(text)`: a message logged during the call contains `text`;
    /// `None`: nothing is logged (there is no instance, or the call succeeded).
    pub log: Option<&'static str>,
    /// Extra assertions right after the call (e.g. that a refused batch wrote nothing).
    pub check: Option<fn(&Fmu)>,
    pub after: After,
}

/// Step size of every probe and setup step.
pub const H: f64 = 1e-3;
pub const STOP: f64 = 1.0;

pub fn prepare(setup: Setup) -> Fmu {
    let fmu = Fmu::new("matrix");
    if setup == Setup::Instantiated {
        return fmu;
    }
    assert_eq!(fmu.setup(None, 0.0, Some(STOP)), fmi2OK);
    assert_eq!(fmu.enter_init(), fmi2OK);
    if setup == Setup::InitMode {
        return fmu;
    }
    assert_eq!(fmu.exit_init(), fmi2OK);
    assert_eq!(fmu.do_step(0.0, H), fmi2OK);
    if setup == Setup::Terminated {
        assert_eq!(fmu.terminate(), fmi2OK);
    }
    fmu
}

/// Initialization (stop 1 s) and one step from the start.
fn init_and_step(fmu: &Fmu) -> Result<(), String> {
    let s = [
        fmu.setup(None, 0.0, Some(STOP)),
        fmu.enter_init(),
        fmu.exit_init(),
    ];
    if s != [fmi2OK; 3] {
        return Err(format!("initialization gave {s:?}: {:?}", fmu.messages()));
    }
    step_ok(fmu)
}

fn step_ok(fmu: &Fmu) -> Result<(), String> {
    let (s, t) = fmu.last_successful_time();
    if s != fmi2OK {
        return Err(format!("fmi2LastSuccessfulTime gave {s:?}"));
    }
    match fmu.do_step(t, H) {
        fmi2OK => Ok(()),
        s => Err(format!(
            "probe step from {t} gave {s:?}: {:?}",
            fmu.messages()
        )),
    }
}

/// Proof that the instance continues in the state `setup` left it in.
pub fn continues(fmu: &Fmu, setup: Setup) -> Result<(), String> {
    match setup {
        Setup::Instantiated => init_and_step(fmu),
        Setup::InitMode => match fmu.exit_init() {
            fmi2OK => step_ok(fmu),
            s => Err(format!("exit gave {s:?}: {:?}", fmu.messages())),
        },
        Setup::Stepping => step_ok(fmu),
        Setup::Terminated => {
            let (s, v) = fmu.get_real(&output_vrs());
            if s != fmi2OK || !v.iter().all(|x| x.is_finite()) {
                return Err(format!("outputs after terminate: {s:?}"));
            }
            reset_and_rerun(fmu)
        }
    }
}

pub fn reset_and_rerun(fmu: &Fmu) -> Result<(), String> {
    match fmu.reset() {
        fmi2OK => init_and_step(fmu),
        s => Err(format!("reset gave {s:?}: {:?}", fmu.messages())),
    }
}

fn run_case(case: &Case) -> Result<(), String> {
    let fmu = prepare(case.setup);
    fmu.clear_log();
    let status = (case.call)(&fmu);
    let records = fmu.records();
    if status != case.status {
        return Err(format!(
            "status {status:?}, expected {:?}; log {:?}",
            case.status,
            records.iter().map(|r| &r.message).collect::<Vec<_>>()
        ));
    }
    match case.log {
        None if !records.is_empty() => {
            return Err(format!("expected no log line, got {records:?}"));
        }
        None => {}
        Some(text) => {
            let Some(r) = records.iter().find(|r| r.message.contains(text)) else {
                return Err(format!(
                    "no log line contains {text:?}: {:?}",
                    records.iter().map(|r| &r.message).collect::<Vec<_>>()
                ));
            };
            // The line comes with the status returned, in its category.
            let category = match r.status {
                fmi2Error => "logStatusError",
                fmi2Warning => "logStatusWarning",
                fmi2Discard => "logStatusDiscard",
                _ => "logStatusFatal",
            };
            if status != fmi2OK && (r.status != status || r.category != category) {
                return Err(format!("log line {r:?} does not match status {status:?}"));
            }
        }
    }
    if let Some(check) = case.check {
        catch_unwind(AssertUnwindSafe(|| check(&fmu))).map_err(|_| "check failed".to_string())?;
    }
    fmu.clear_log();
    match case.after {
        After::Continues | After::NoInstance => continues(&fmu, case.setup),
        After::ResetAndRerun => reset_and_rerun(&fmu),
    }
    .map_err(|e| format!("not usable afterwards ({:?}): {e}", case.after))
}

/// Runs every case and reports all failures at once.
pub fn run_matrix(cases: &[Case]) {
    let mut failures = Vec::new();
    let mut names = std::collections::HashSet::new();
    for case in cases {
        assert!(names.insert(case.name), "duplicate case name {}", case.name);
        match catch_unwind(AssertUnwindSafe(|| run_case(case))) {
            Ok(Ok(())) => {}
            Ok(Err(e)) => failures.push(format!("{}: {e}", case.name)),
            Err(_) => failures.push(format!("{}: panicked", case.name)),
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}

// ---- helpers for the calls ------------------------------------------------------------------

/// fmi2Instantiate with callbacks logging into the fixture's log; a created instance is
/// freed at once. Returns fmi2OK if an instance was created, fmi2Error for NULL.
pub fn instantiate(
    fmu: &Fmu,
    name: Option<&CStr>,
    ty: fmi2Type,
    guid: Option<&CStr>,
    callbacks_mode: Callbacks,
) -> fmi2Status {
    let mut cb = callbacks(&fmu.log);
    if callbacks_mode == Callbacks::NullLogger {
        cb.logger = None;
    }
    let cb_ptr: *const fmi2CallbackFunctions = if callbacks_mode == Callbacks::Null {
        std::ptr::null()
    } else {
        &cb
    };
    // SAFETY: strings NULL or NUL-terminated and alive; `cb` alive during the call, and
    // the fixture's log it points to outlives the instance (freed below).
    let c = unsafe {
        fmi2Instantiate(
            name.map_or(std::ptr::null(), CStr::as_ptr),
            ty,
            guid.map_or(std::ptr::null(), CStr::as_ptr),
            std::ptr::null(),
            cb_ptr,
            fmi2False,
            fmi2False,
        )
    };
    if c.is_null() {
        return fmi2Error;
    }
    // An instance without a logger must still work, silently.
    // SAFETY: `c` is the live instance just created, freed once at the end.
    unsafe {
        let ok = fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK
            && fmi2EnterInitializationMode(c) == fmi2OK
            && fmi2ExitInitializationMode(c) == fmi2OK
            && fmi2DoStep(c, 0.0, H, fmi2True) == fmi2OK
            && fmi2DoStep(c, 5.0, H, fmi2True) == fmi2Error;
        fmi2FreeInstance(c);
        if ok {
            fmi2OK
        } else {
            fmi2Fatal
        }
    }
}

#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Callbacks {
    Recording,
    NullLogger,
    Null,
}

/// The serialized bytes of the fixture's current state.
pub fn state_bytes(fmu: &Fmu) -> Vec<u8> {
    let (s, mut st) = fmu.get_state();
    assert_eq!(s, fmi2OK);
    let (s, bytes) = fmu.serialize(st);
    assert_eq!(s, fmi2OK);
    assert_eq!(fmu.free_state(&mut st), fmi2OK);
    bytes
}

/// DeSerialize `bytes` into a fresh handle (freed again if it was accepted).
pub fn deserialize_status(fmu: &Fmu, bytes: &[u8]) -> fmi2Status {
    let mut st: fmi2FMUstate = null_mut();
    let s = fmu.deserialize(bytes, &mut st);
    if !st.is_null() {
        assert_eq!(fmu.free_state(&mut st), fmi2OK);
    }
    s
}

/// Set real parameters in `instantiated`, then try to initialize: the status of
/// fmi2ExitInitializationMode.
pub fn exit_with_reals(fmu: &Fmu, params: &[(&str, f64)]) -> fmi2Status {
    for &(name, x) in params {
        assert_eq!(fmu.set_real(&[vr(name)], &[x]), fmi2OK, "set {name}");
    }
    assert_eq!(fmu.setup(None, 0.0, Some(STOP)), fmi2OK);
    assert_eq!(fmu.enter_init(), fmi2OK);
    fmu.exit_init()
}
