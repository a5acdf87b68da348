//! The FMI 3.0 FMU through its C ABI exactly as an importer calls it (the `extern "C"`
//! functions of `fmi3Functions.h`, declared in [`crate::abi3`]), with a recording `logMessage` that keeps every
//! message with the instanceEnvironment it arrived with. FMI 3.0's logger is not
//! variadic, so it is a plain Rust `extern "C"` function here.

#![allow(clippy::not_unsafe_ptr_arg_deref)]

use std::ffi::{c_char, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

use crate::abi3::*;

pub use crate::abi3::fmi3Status::{self, *};

/// One logMessage call.
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    pub env: usize,
    pub status: fmi3Status,
    pub category: String,
    pub message: String,
}

/// The log of one instance; its address is the instanceEnvironment.
#[derive(Default)]
pub struct Log {
    pub records: Mutex<Vec<Record>>,
}

fn owned(p: *const c_char) -> String {
    if p.is_null() {
        return "<NULL>".into();
    }
    // SAFETY: the FMU passes NUL-terminated strings valid during the call.
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

/// The `fmi3LogMessageCallback` of the tests: records into the `Log` at `env`.
///
/// # Safety
/// `env` is NULL or the address of a live [`Log`]; the strings are NULL or NUL-terminated.
pub unsafe extern "C" fn record(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    if env.is_null() {
        return;
    }
    let r = Record {
        env: env as usize,
        status,
        category: owned(category),
        message: owned(message),
    };
    // SAFETY: every test passes the address of a live, boxed `Log` as the environment.
    let log = unsafe { &*(env as *const Log) };
    if let Ok(mut records) = log.records.lock() {
        records.push(r);
    }
}

pub fn token() -> CString {
    CString::new(trilayer_fmu::interface::instantiation_token()).expect("no NUL")
}

/// One FMI 3.0 instance, driven through the C ABI; freed on drop.
pub struct Fmu3 {
    pub c: fmi3Instance,
    pub log: Box<Log>,
}

// SAFETY: as for the FMI 2.0 `Fmu`: moved between threads, never used concurrently.
unsafe impl Send for Fmu3 {}

impl Fmu3 {
    /// `fmi3InstantiateCoSimulation`; NULL is returned as it is.
    pub fn try_new(name: &str, token: &CStr, logging_on: bool, event_mode: bool) -> Fmu3 {
        let log = Box::new(Log::default());
        let name = CString::new(name).expect("no NUL");
        // SAFETY: strings NUL-terminated and alive during the call; the boxed `Log`
        // outlives the instance (returned with it); resourcePath NULL is allowed.
        let c = unsafe {
            fmi3InstantiateCoSimulation(
                name.as_ptr(),
                token.as_ptr(),
                null(),
                false,
                logging_on,
                event_mode,
                false,
                null(),
                0,
                &*log as *const Log as fmi3InstanceEnvironment,
                Some(record),
                None,
            )
        };
        Fmu3 { c, log }
    }

    /// A Co-Simulation instance with logging on.
    pub fn new(name: &str) -> Fmu3 {
        let f = Fmu3::try_new(name, &token(), true, false);
        assert!(!f.c.is_null(), "instantiate failed: {:?}", f.messages());
        f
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

    pub fn enter_init(&self, tol: Option<f64>, start: f64, stop: Option<f64>) -> fmi3Status {
        // SAFETY: `self.c` is a live instance (or NULL, refused by the FMU).
        unsafe {
            fmi3EnterInitializationMode(
                self.c,
                tol.is_some(),
                tol.unwrap_or(0.0),
                start,
                stop.is_some(),
                stop.unwrap_or(0.0),
            )
        }
    }

    pub fn exit_init(&self) -> fmi3Status {
        // SAFETY: as above.
        unsafe { fmi3ExitInitializationMode(self.c) }
    }

    /// Enter and exit Initialization Mode at t = 0 with no tolerance or stop time.
    pub fn init(&self) {
        assert_eq!(self.enter_init(None, 0.0, None), fmi3OK);
        let st = self.exit_init();
        assert!(st == fmi3OK || st == fmi3Warning, "{st:?}");
    }

    /// `fmi3DoStep`: the status and lastSuccessfulTime (NaN if not written).
    pub fn do_step(&self, t: f64, h: f64) -> (fmi3Status, f64) {
        let (mut event, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
        // SAFETY: as above; the four outputs are live locals.
        let st = unsafe {
            fmi3DoStep(
                self.c,
                t,
                h,
                false,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        if st == fmi3OK || st == fmi3Warning {
            assert!(!event && !terminate && !early, "no events, no early return");
        }
        (st, last)
    }

    pub fn terminate(&self) -> fmi3Status {
        // SAFETY: as above.
        unsafe { fmi3Terminate(self.c) }
    }

    pub fn reset(&self) -> fmi3Status {
        // SAFETY: as above.
        unsafe { fmi3Reset(self.c) }
    }

    pub fn get_f64(&self, vrs: &[u32]) -> (fmi3Status, Vec<f64>) {
        let mut out = vec![f64::NAN; vrs.len()];
        // SAFETY: both arrays hold vrs.len() elements.
        let st =
            unsafe { fmi3GetFloat64(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) };
        (st, out)
    }

    pub fn set_f64(&self, vrs: &[u32], values: &[f64]) -> fmi3Status {
        // SAFETY: the arrays hold as many elements as passed.
        unsafe {
            fmi3SetFloat64(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }

    pub fn set_i32(&self, vrs: &[u32], values: &[i32]) -> fmi3Status {
        // SAFETY: the arrays hold as many elements as passed.
        unsafe {
            fmi3SetInt32(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }

    pub fn get_state(&self) -> (fmi3Status, fmi3FMUState) {
        let mut s: fmi3FMUState = null_mut();
        // SAFETY: `s` is a live local.
        let st = unsafe { fmi3GetFMUState(self.c, &mut s) };
        (st, s)
    }

    pub fn set_state(&self, s: fmi3FMUState) -> fmi3Status {
        // SAFETY: the FMU checks the handle.
        unsafe { fmi3SetFMUState(self.c, s) }
    }

    pub fn free_state(&self, s: &mut fmi3FMUState) -> fmi3Status {
        // SAFETY: the FMU checks the handle.
        unsafe { fmi3FreeFMUState(self.c, s) }
    }

    pub fn serialize(&self, s: fmi3FMUState) -> (fmi3Status, Vec<u8>) {
        let mut n = 0usize;
        // SAFETY: `n` is a live local; the FMU checks the handle.
        let st = unsafe { fmi3SerializedFMUStateSize(self.c, s, &mut n) };
        if st != fmi3OK {
            return (st, Vec::new());
        }
        let mut bytes = vec![0u8; n];
        // SAFETY: `bytes` holds n writable bytes.
        let st = unsafe { fmi3SerializeFMUState(self.c, s, bytes.as_mut_ptr(), n) };
        (st, bytes)
    }

    pub fn deserialize(&self, bytes: &[u8], s: &mut fmi3FMUState) -> fmi3Status {
        // SAFETY: `bytes` holds its length; `s` is NULL or a state of this instance.
        unsafe { fmi3DeserializeFMUState(self.c, bytes.as_ptr(), bytes.len(), s) }
    }
}

impl Drop for Fmu3 {
    fn drop(&mut self) {
        // SAFETY: `self.c` came from fmi3InstantiateCoSimulation (or is NULL) and is not
        // used after this.
        unsafe { fmi3FreeInstance(self.c) }
    }
}
