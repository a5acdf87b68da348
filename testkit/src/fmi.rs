//! The one FMI 2.0 driver of the tests, the benches and the fuzz harnesses: the FMU through
//! its C ABI exactly as an importer calls it (the `extern "C"` functions of
//! `fmi2Functions.h`, declared in [`crate::abi2`]), with a recording logger that keeps every
//! message together with the componentEnvironment it arrived with and checks every call
//! against the logger contract (an fmi2Status, a declared category, format "%s", a
//! message). The unsafe C calls are wrapped here once, each with its SAFETY argument, so
//! that the tests read as plain Rust.

// FMU-state handles are passed to the FMU unchanged, which checks them (the tests pass
// bad ones on purpose), so the wrappers taking one are safe functions.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

use crate::abi2::*;
use trilayer_fmu::interface::LOG_CATEGORIES;
use trilayer_fmu::variables::by_name;

use crate::logger::{self, SinkFn};

pub use crate::abi2::fmi2Status::{self, *};

/// One logger call.
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    pub env: usize,
    pub instance: String,
    pub status: fmi2Status,
    pub category: String,
    pub format: String,
    pub message: String,
}

/// The log of one instance; its address is the componentEnvironment. `#[repr(C)]` with
/// the sink first: the C logger calls the function stored at that address.
#[repr(C)]
pub struct Log {
    sink: SinkFn,
    pub records: Mutex<Vec<Record>>,
    /// The first logger call that broke the logger contract, if any.
    pub bad: Mutex<Option<String>>,
}

impl Default for Log {
    fn default() -> Log {
        Log {
            sink: record,
            records: Mutex::default(),
            bad: Mutex::default(),
        }
    }
}

impl Log {
    /// Number of logger calls so far.
    pub fn count(&self) -> usize {
        self.records.lock().map(|r| r.len()).unwrap_or(0)
    }

    /// The first contract violation of a logger call, if any.
    pub fn violation(&self) -> Option<String> {
        self.bad.lock().ok().and_then(|b| b.clone())
    }

    fn note(&self, what: String) {
        if let Ok(mut bad) = self.bad.lock() {
            bad.get_or_insert(what);
        }
    }
}

/// What the logger contract asks of one call, or why it was broken.
fn contract(status: c_int, r: &Record) -> Result<(), String> {
    if logger::status(status).is_none() {
        return Err(format!("status {status} is not an fmi2Status"));
    }
    if [&r.instance, &r.category, &r.format, &r.message].contains(&&"<NULL>".to_string()) {
        return Err("NULL string argument in a logger call".into());
    }
    if !LOG_CATEGORIES.iter().any(|(name, _)| *name == r.category) {
        return Err(format!("undeclared log category {:?}", r.category));
    }
    if r.format != "%s" {
        return Err(format!("format {:?} is not \"%s\"", r.format));
    }
    if r.message.is_empty() {
        return Err("empty message".into());
    }
    Ok(())
}

fn owned(p: *const c_char) -> String {
    if p.is_null() {
        return "<NULL>".into();
    }
    // SAFETY: the FMU passes NUL-terminated strings valid during the logger call.
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

/// The sink of [`Log`]: called by the C-variadic logger with the message formatted.
extern "C" fn record(
    env: fmi2ComponentEnvironment,
    instance: fmi2String,
    status: c_int,
    category: fmi2String,
    format: fmi2String,
    message: fmi2String,
) {
    if env.is_null() {
        return;
    }
    let record = Record {
        env: env as usize,
        instance: owned(instance),
        // Not an fmi2Status value: recorded as fmi2Pending, which this FMU never logs.
        status: logger::status(status).unwrap_or(fmi2Pending),
        category: owned(category),
        format: owned(format),
        message: owned(message),
    };
    // SAFETY: the C logger calls this sink only through the `sink` field of a `Log`, with
    // that `Log`'s address as env; every test keeps the `Log` alive as long as the instance.
    let log = unsafe { &*(env as *const Log) };
    if let Err(why) = contract(status, &record) {
        log.note(why);
    }
    if let Ok(mut records) = log.records.lock() {
        records.push(record);
    }
}

/// Callbacks whose logger (the C-variadic [`logger::logger`]) records into `log`, passed
/// as componentEnvironment.
pub fn callbacks(log: &Log) -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: Some(logger::logger()),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log as *const Log as *mut c_void,
    }
}

pub fn vr(name: &str) -> u32 {
    match by_name(name) {
        Some(v) => v.vr,
        None => panic!("no variable {name}"),
    }
}

pub fn guid() -> CString {
    CString::new(trilayer_fmu::variables::guid()).expect("GUID has no NUL")
}

/// All Real outputs, in table order.
pub fn output_vrs() -> Vec<u32> {
    use trilayer_fmu::variables::{variables, Causality, VarType};
    variables()
        .iter()
        .filter(|v| v.causality == Causality::Output && v.ty == VarType::Real)
        .map(|v| v.vr)
        .collect()
}

/// One instance (or a NULL one), driven through the C ABI; freed on drop.
pub struct Fmu {
    pub c: fmi2Component,
    pub log: Box<Log>,
    /// Whether the FMU got a logger (callbacks and a logger function): only then must an
    /// fmi2Error come with a log line.
    pub logs: bool,
}

// SAFETY: an FMI instance may be used from any thread as long as calls are not
// concurrent; `Fmu` is moved between threads, never shared.
unsafe impl Send for Fmu {}

impl Fmu {
    pub fn try_new(
        name: &str,
        fmu_type: fmi2Type,
        guid: &CStr,
        logging_on: bool,
    ) -> (fmi2Component, Box<Log>) {
        let log = Box::new(Log::default());
        let cb = callbacks(&log);
        let name = CString::new(name).expect("no NUL");
        // SAFETY: all strings NUL-terminated and alive during the call; `cb` and the `Log`
        // it points to outlive the instance (the Log is boxed and returned with it).
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                fmu_type,
                guid.as_ptr(),
                c"file:///tmp/resources".as_ptr(),
                &cb,
                fmi2False,
                fmi2Boolean::from(logging_on),
            )
        };
        // The caller's string is freed right away: the FMU must have copied it.
        drop(name);
        (c, log)
    }

    pub fn new(name: &str) -> Fmu {
        let (c, log) = Fmu::try_new(name, fmi2CoSimulation, &guid(), false);
        assert!(
            !c.is_null(),
            "fmi2Instantiate failed: {:?}",
            log.records.lock().map(|r| r.clone())
        );
        Fmu { c, log, logs: true }
    }

    /// fmi2Instantiate with the given arguments, without callbacks (NULL) or with a NULL
    /// logger if asked; `c` is NULL if it refused.
    pub fn with(
        name: &CStr,
        ty: fmi2Type,
        guid: &CStr,
        with_callbacks: bool,
        with_logger: bool,
    ) -> Fmu {
        let log = Box::new(Log::default());
        let mut cb = callbacks(&log);
        if !with_logger {
            cb.logger = None;
        }
        let cb_ptr: *const fmi2CallbackFunctions = if with_callbacks { &cb } else { null() };
        // SAFETY: strings are NUL-terminated and alive during the call; `cb` lives during
        // the call (the FMU copies it) and the boxed log it points to lives as long as the
        // instance (both are owned by the returned value).
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                ty,
                guid.as_ptr(),
                c"file:///tmp".as_ptr(),
                cb_ptr,
                fmi2False,
                fmi2False,
            )
        };
        Fmu {
            c,
            log,
            logs: with_callbacks && with_logger,
        }
    }

    /// A NULL instance: every call must answer fmi2Error without touching anything.
    pub fn null() -> Fmu {
        Fmu {
            c: null_mut(),
            log: Box::default(),
            logs: false,
        }
    }

    /// Panics if a logger call broke the logger contract.
    pub fn check_log(&self, context: &str) {
        if let Some(v) = self.log.violation() {
            panic!("{context}: logger contract violated: {v}");
        }
    }

    pub fn records(&self) -> Vec<Record> {
        self.log
            .records
            .lock()
            .map(|r| r.clone())
            .unwrap_or_default()
    }

    pub fn messages(&self) -> Vec<String> {
        self.records().into_iter().map(|r| r.message).collect()
    }

    pub fn last_message(&self) -> String {
        self.messages().pop().unwrap_or_default()
    }

    pub fn clear_log(&self) {
        if let Ok(mut r) = self.log.records.lock() {
            r.clear();
        }
    }

    /// `fmi2SetupExperiment(tolerance?, start, stop?)`.
    pub fn setup(&self, tol: Option<f64>, start: f64, stop: Option<f64>) -> fmi2Status {
        // SAFETY: `self.c` is a live instance.
        unsafe {
            fmi2SetupExperiment(
                self.c,
                fmi2Boolean::from(tol.is_some()),
                tol.unwrap_or(0.0),
                start,
                fmi2Boolean::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }

    pub fn enter_init(&self) -> fmi2Status {
        // SAFETY: `self.c` is a live instance.
        unsafe { fmi2EnterInitializationMode(self.c) }
    }

    pub fn exit_init(&self) -> fmi2Status {
        // SAFETY: `self.c` is a live instance.
        unsafe { fmi2ExitInitializationMode(self.c) }
    }

    /// setup(start 0, no stop) + enter + exit, stopping at the first status that is not
    /// OK; the status of the last call made.
    pub fn try_init(&self) -> fmi2Status {
        for s in [Fmu::setup_default, Fmu::enter_init, Fmu::exit_init] {
            let status = s(self);
            if status != fmi2OK {
                return status;
            }
        }
        fmi2OK
    }

    fn setup_default(&self) -> fmi2Status {
        self.setup(None, 0.0, None)
    }

    /// setup(start 0, no stop) + enter + exit, asserting OK.
    pub fn init(&self) {
        assert_eq!(self.setup(None, 0.0, None), fmi2OK);
        assert_eq!(self.enter_init(), fmi2OK);
        assert_eq!(self.exit_init(), fmi2OK, "{:?}", self.messages());
    }

    pub fn do_step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: `self.c` is a live instance.
        unsafe { fmi2DoStep(self.c, t, h, fmi2True) }
    }

    pub fn terminate(&self) -> fmi2Status {
        // SAFETY: `self.c` is a live instance.
        unsafe { fmi2Terminate(self.c) }
    }

    pub fn reset(&self) -> fmi2Status {
        // SAFETY: `self.c` is a live instance.
        unsafe { fmi2Reset(self.c) }
    }

    pub fn get_real(&self, vrs: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut out = vec![f64::NAN; vrs.len()];
        // SAFETY: both arrays hold vrs.len() elements.
        let s = unsafe { fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }

    /// `fmi2GetReal` into a caller's buffer (no allocation: the long-run and 1 kHz loops).
    pub fn get_real_into(&self, vrs: &[u32], out: &mut [f64]) -> fmi2Status {
        assert_eq!(vrs.len(), out.len());
        // SAFETY: both arrays hold vrs.len() elements.
        unsafe { fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) }
    }

    /// Step k of the 1 kHz control-loop drive (long-run test and bench): U = sin(2π t) set at
    /// t = k·h, one `fmi2DoStep` of h, then every output in `out_vrs` read into `out`.
    pub fn sine_drive_step(&self, k: usize, h: f64, vr_u: u32, out_vrs: &[u32], out: &mut [f64]) {
        let t = k as f64 * h;
        let u = (2.0 * std::f64::consts::PI * t).sin();
        assert_eq!(self.set_real(&[vr_u], &[u]), fmi2OK);
        let s = self.do_step(t, h);
        assert_eq!(s, fmi2OK, "step {k}: {:?}", self.messages());
        assert_eq!(self.get_real_into(out_vrs, out), fmi2OK);
    }

    pub fn real(&self, name: &str) -> f64 {
        let (s, v) = self.get_real(&[vr(name)]);
        assert_eq!(s, fmi2OK, "get {name}: {:?}", self.messages());
        v[0]
    }

    pub fn set_real(&self, vrs: &[u32], values: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: both arrays hold vrs.len() elements.
        unsafe { fmi2SetReal(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn get_integer(&self, vrs: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut out = vec![-7; vrs.len()];
        // SAFETY: both arrays hold vrs.len() elements.
        let s = unsafe { fmi2GetInteger(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }

    pub fn set_integer(&self, vrs: &[u32], values: &[i32]) -> fmi2Status {
        // SAFETY: both arrays hold vrs.len() elements.
        unsafe { fmi2SetInteger(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn get_boolean(&self, vrs: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut out = vec![-7; vrs.len()];
        // SAFETY: both arrays hold vrs.len() elements.
        let s = unsafe { fmi2GetBoolean(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }

    pub fn set_boolean(&self, vrs: &[u32], values: &[i32]) -> fmi2Status {
        // SAFETY: both arrays hold vrs.len() elements.
        unsafe { fmi2SetBoolean(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn set_input_derivatives(&self, vrs: &[u32], orders: &[i32], values: &[f64]) -> fmi2Status {
        // SAFETY: the three arrays hold vrs.len() elements.
        unsafe {
            fmi2SetRealInputDerivatives(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                orders.as_ptr(),
                values.as_ptr(),
            )
        }
    }

    /// fmi2LastSuccessfulTime, or None if refused.
    pub fn time(&self) -> Option<f64> {
        let (s, t) = self.last_successful_time();
        (s == fmi2OK).then_some(t)
    }

    pub fn last_successful_time(&self) -> (fmi2Status, f64) {
        let mut t = f64::NAN;
        // SAFETY: `t` is writable.
        let s = unsafe { fmi2GetRealStatus(self.c, fmi2LastSuccessfulTime, &mut t) };
        (s, t)
    }

    pub fn get_state(&self) -> (fmi2Status, fmi2FMUstate) {
        let mut st: fmi2FMUstate = null_mut();
        // SAFETY: `st` is a writable NULL handle.
        let s = unsafe { fmi2GetFMUstate(self.c, &mut st) };
        (s, st)
    }

    /// fmi2GetFMUstate into `*st` (NULL allocates, a state is overwritten).
    pub fn get_state_into(&self, st: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: `st` points to NULL or to a state from this library (the FMU checks).
        unsafe { fmi2GetFMUstate(self.c, st) }
    }

    pub fn set_state(&self, st: fmi2FMUstate) -> fmi2Status {
        // SAFETY: `st` is NULL or a state from this library (the FMU checks).
        unsafe { fmi2SetFMUstate(self.c, st) }
    }

    pub fn free_state(&self, st: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: `st` points to NULL or to a state from this library.
        unsafe { fmi2FreeFMUstate(self.c, st) }
    }

    pub fn serialize(&self, st: fmi2FMUstate) -> (fmi2Status, Vec<u8>) {
        let mut size = 0usize;
        // SAFETY: `size` is writable.
        let s = unsafe { fmi2SerializedFMUstateSize(self.c, st, &mut size) };
        if s != fmi2OK {
            return (s, Vec::new());
        }
        let mut bytes = vec![0u8; size];
        // SAFETY: `bytes` holds `size` writable bytes.
        let s =
            unsafe { fmi2SerializeFMUstate(self.c, st, bytes.as_mut_ptr() as *mut fmi2Byte, size) };
        (s, bytes)
    }

    /// Size query + serialize; None if either refused.
    pub fn try_serialize(&self, st: fmi2FMUstate) -> Option<Vec<u8>> {
        let (s, bytes) = self.serialize(st);
        (s == fmi2OK).then_some(bytes)
    }

    /// DeSerialize into `*st` (NULL allocates).
    pub fn deserialize(&self, bytes: &[u8], st: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: `bytes` holds bytes.len() bytes (a dangling non-NULL pointer when empty,
        // which the FMU must not read); `st` points to NULL or a live state.
        unsafe { fmi2DeSerializeFMUstate(self.c, bytes.as_ptr().cast(), bytes.len(), st) }
    }

    pub fn outputs(&self) -> Vec<f64> {
        let (s, v) = self.get_real(&output_vrs());
        assert_eq!(s, fmi2OK, "{:?}", self.messages());
        v
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: `self.c` came from fmi2Instantiate and is freed once, here.
        unsafe { fmi2FreeInstance(self.c) }
    }
}

/// Bitwise view of floats, for bit-identical comparisons that also treat NaN == NaN.
pub fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}
