//! The C-ABI driver of the fuzz harnesses: a checking logger (the C-variadic logger of
//! [`crate::logger`] with a sink that checks the logger contract) and thin wrappers of the
//! exports.

// FMU-state handles are passed to the FMU unchanged, which checks them (the tests pass
// bad ones on purpose), so the wrappers taking one are safe functions.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

use std::cell::{Cell, RefCell};
use std::ffi::{c_int, c_void, CStr, CString};
use std::ptr::null_mut;

use crate::abi2::fmi2Status::{self, *};
use crate::abi2::*;
use trilayer_fmu::interface::LOG_CATEGORIES;

use crate::logger::{self, SinkFn};

/// What the logger saw for one instance. Its address is the componentEnvironment;
/// `#[repr(C)]` with the sink function first, which the C logger calls.
#[repr(C)]
pub struct Sink {
    check: SinkFn,
    /// Number of logger calls.
    pub count: Cell<u64>,
    /// The last message.
    pub last: RefCell<String>,
    /// The first contract violation of a logger call, if any.
    pub bad: RefCell<Option<String>>,
}

impl Default for Sink {
    fn default() -> Sink {
        Sink {
            check: checking_logger,
            count: Cell::default(),
            last: RefCell::default(),
            bad: RefCell::default(),
        }
    }
}

impl Sink {
    fn violation(&self, what: String) {
        let mut bad = self.bad.borrow_mut();
        if bad.is_none() {
            *bad = Some(what);
        }
    }
}

/// Checks every logger call: an fmi2Status, instance name, a declared category, format
/// "%s", a message.
extern "C" fn checking_logger(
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
    // SAFETY: the C logger calls this function only through the `check` field of a
    // `Sink`, with its address as env; every harness instance keeps its boxed `Sink` alive
    // as long as the instance and uses it from the calling thread only.
    let sink = unsafe { &*(env as *const Sink) };
    sink.count.set(sink.count.get() + 1);
    if logger::status(status).is_none() {
        sink.violation(format!("status {status} is not an fmi2Status"));
    }
    let text = |p: fmi2String| {
        if p.is_null() {
            None
        } else {
            // SAFETY: the FMU passes NUL-terminated strings valid during the call.
            Some(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
        }
    };
    match (text(instance), text(category), text(format), text(message)) {
        (Some(_), Some(cat), Some(fmt), Some(msg)) => {
            if !LOG_CATEGORIES.iter().any(|(name, _)| *name == cat) {
                sink.violation(format!("undeclared log category {cat:?}"));
            }
            if fmt != "%s" {
                sink.violation(format!("format {fmt:?} is not \"%s\""));
            }
            if msg.is_empty() {
                sink.violation("empty message".into());
            }
            *sink.last.borrow_mut() = msg;
        }
        _ => sink.violation("NULL string argument in a logger call".into()),
    }
}

/// Callbacks whose logger checks into `sink`; `with_logger = false` passes logger NULL.
pub fn callbacks(sink: &Sink, with_logger: bool) -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: with_logger.then(logger::logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: sink as *const Sink as *mut c_void,
    }
}

pub fn guid() -> CString {
    CString::new(trilayer_fmu::variables::guid()).unwrap_or_default()
}

/// One instance (or a NULL one) with its sink; the instance is freed on drop.
pub struct Instance {
    pub c: fmi2Component,
    pub sink: Box<Sink>,
    pub logs: bool,
}

impl Default for Instance {
    fn default() -> Instance {
        Instance::new()
    }
}

impl Instance {
    /// fmi2Instantiate as Co-Simulation with the right GUID and a checking logger.
    pub fn new() -> Instance {
        Instance::with(c"fuzz", fmi2CoSimulation, &guid(), true, true)
    }

    /// fmi2Instantiate with the given arguments; `c` is NULL if it refused.
    pub fn with(
        name: &CStr,
        ty: fmi2Type,
        guid: &CStr,
        with_callbacks: bool,
        with_logger: bool,
    ) -> Instance {
        let sink = Box::<Sink>::default();
        let cb = callbacks(&sink, with_logger);
        let cb_ptr: *const fmi2CallbackFunctions = if with_callbacks { &cb } else { null_mut() };
        // SAFETY: strings are NUL-terminated and alive during the call; `cb` lives during
        // the call (the FMU copies it) and the boxed sink it points to lives as long as
        // the instance (both are owned by the returned value).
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
        Instance {
            c,
            sink,
            logs: with_callbacks && with_logger,
        }
    }

    /// A NULL instance: every call must answer fmi2Error without touching anything.
    pub fn null() -> Instance {
        Instance {
            c: null_mut(),
            sink: Box::default(),
            logs: false,
        }
    }

    /// Setup (start 0, no stop), enter and exit initialization; the status of the last.
    pub fn init(&self) -> fmi2Status {
        // SAFETY: `c` is a live instance or NULL (refused).
        unsafe {
            let s = fmi2SetupExperiment(self.c, fmi2False, 0.0, 0.0, fmi2False, 0.0);
            if s != fmi2OK {
                return s;
            }
            let s = fmi2EnterInitializationMode(self.c);
            if s != fmi2OK {
                return s;
            }
            fmi2ExitInitializationMode(self.c)
        }
    }

    pub fn do_step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: `c` is a live instance or NULL.
        unsafe { fmi2DoStep(self.c, t, h, fmi2True) }
    }

    /// fmi2LastSuccessfulTime, or None if refused.
    pub fn time(&self) -> Option<f64> {
        let mut t = f64::NAN;
        // SAFETY: `t` is writable.
        let s = unsafe { fmi2GetRealStatus(self.c, fmi2LastSuccessfulTime, &mut t) };
        (s == fmi2OK).then_some(t)
    }

    pub fn get_real(&self, vrs: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut out = vec![f64::NAN; vrs.len()];
        // SAFETY: both arrays hold vrs.len() elements.
        let s = unsafe { fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }

    pub fn get_state(&self, st: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: `st` points to NULL or a live state of this library.
        unsafe { fmi2GetFMUstate(self.c, st) }
    }

    pub fn set_state(&self, st: fmi2FMUstate) -> fmi2Status {
        // SAFETY: `st` is NULL or a live state of this library.
        unsafe { fmi2SetFMUstate(self.c, st) }
    }

    pub fn free_state(&self, st: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: `st` points to NULL or a live state of this library.
        unsafe { fmi2FreeFMUstate(self.c, st) }
    }

    /// Size query + serialize; None if either refused.
    pub fn serialize(&self, st: fmi2FMUstate) -> Option<Vec<u8>> {
        let mut size = 0usize;
        // SAFETY: `size` is writable; `st` NULL or live.
        if unsafe { fmi2SerializedFMUstateSize(self.c, st, &mut size) } != fmi2OK {
            return None;
        }
        let mut bytes = vec![0u8; size];
        // SAFETY: `bytes` holds `size` writable bytes.
        let s = unsafe { fmi2SerializeFMUstate(self.c, st, bytes.as_mut_ptr().cast(), size) };
        (s == fmi2OK).then_some(bytes)
    }

    pub fn deserialize(&self, bytes: &[u8], st: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: `bytes` holds bytes.len() bytes (a dangling non-NULL pointer when empty,
        // which the FMU must not read); `st` points to NULL or a live state.
        unsafe { fmi2DeSerializeFMUstate(self.c, bytes.as_ptr().cast(), bytes.len(), st) }
    }

    /// Panics (a fuzz finding) if the logger saw a contract violation.
    pub fn check_log(&self, context: &str) {
        if let Some(v) = self.sink.bad.borrow().as_ref() {
            panic!("{context}: logger contract violated: {v}");
        }
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: `c` came from fmi2Instantiate (or is NULL) and is freed once, here.
        unsafe { fmi2FreeInstance(self.c) }
    }
}

/// Every Real output's value reference.
pub fn output_vrs() -> Vec<u32> {
    use trilayer_fmu::variables::{variables, Causality};
    variables()
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| v.vr)
        .collect()
}

pub fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}
