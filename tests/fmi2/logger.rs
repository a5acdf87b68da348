//! The recording logger of the tests is a real C-variadic `fmi2CallbackLogger`: it reads
//! its variadic arguments with `va_arg` (so it is sound wherever the ABI puts them) and
//! expands any printf format, not only the "%s" this FMU sends.

use std::ffi::c_int;

use trilayer_testkit::fmi::*;
use trilayer_testkit::logger::trilayer_testkit_logger;

fn env(log: &Log) -> *mut std::ffi::c_void {
    callbacks(log).componentEnvironment
}

#[test]
fn a_printf_format_with_int_double_and_string_arguments_is_expanded() {
    let log = Log::default();
    // SAFETY: all strings NUL-terminated; the format's conversions match the arguments
    // (%s: char*, %d: int, %.3f: double, %c: int); `log` outlives the call.
    unsafe {
        trilayer_testkit_logger(
            env(&log),
            c"inst".as_ptr(),
            fmi2Warning,
            c"logStatusWarning".as_ptr(),
            c"%s=%d (%.3f) %c".as_ptr(),
            c"n".as_ptr(),
            42 as c_int,
            1.5f64,
            b'z' as c_int,
        );
    }
    let records = log.records.lock().map(|r| r.clone()).unwrap_or_default();
    assert_eq!(
        records,
        vec![Record {
            env: env(&log) as usize,
            instance: "inst".into(),
            status: fmi2Warning,
            category: "logStatusWarning".into(),
            format: "%s=%d (%.3f) %c".into(),
            message: "n=42 (1.500) z".into(),
        }]
    );
}

#[test]
fn the_fmu_format_passes_its_one_argument_through_unformatted() {
    let log = Log::default();
    // SAFETY: "%s" with one `const char*` argument, as the FMU calls it; a '%' inside the
    // argument is text, not a conversion.
    unsafe {
        trilayer_testkit_logger(
            env(&log),
            c"inst".as_ptr(),
            fmi2Error,
            c"logStatusError".as_ptr(),
            c"%s".as_ptr(),
            c"100 %d ##".as_ptr(),
        );
    }
    let records = log.records.lock().map(|r| r.clone()).unwrap_or_default();
    assert_eq!(records.len(), 1);
    assert_eq!(records[0].status, fmi2Error);
    assert_eq!(records[0].message, "100 %d ##");
}

#[test]
fn a_null_environment_records_nothing_and_does_not_crash() {
    // SAFETY: env NULL: the logger returns before reading anything.
    unsafe {
        trilayer_testkit_logger(
            std::ptr::null_mut(),
            c"inst".as_ptr(),
            fmi2OK,
            c"logSolver".as_ptr(),
            c"%s".as_ptr(),
            c"text".as_ptr(),
        );
    }
}

#[test]
fn the_fmu_messages_arrive_through_the_variadic_logger() {
    // An illegal call logs through the importer's logger: instance name, category and
    // status as the FMU passed them.
    let fmu = Fmu::new("variadic");
    assert_eq!(fmu.do_step(0.0, 1e-3), fmi2Error);
    let r = fmu.records();
    assert_eq!(r.len(), 1, "{r:?}");
    assert_eq!(r[0].env, &*fmu.log as *const Log as usize);
    assert_eq!(r[0].instance, "variadic");
    assert_eq!(r[0].status, fmi2Error);
    assert_eq!(r[0].category, "logStatusError");
    assert_eq!(r[0].format, "%s");
    assert!(r[0].message.starts_with("fmi2DoStep: "), "{}", r[0].message);
}
