//! Bad arguments are refused with fmi3Error and a message naming what was wrong, nothing
//! is written, and (FMI 3.0) the instance is then Terminated.

use std::ptr::{null, null_mut};

use trilayer_fmu::variables::time_value_reference;
use trilayer_testkit::abi3::*;
use trilayer_testkit::fmi::vr;
use trilayer_testkit::fmi3::*;

fn refused(f: &Fmu3, status: fmi3Status, message: &str) {
    assert_eq!(status, fmi3Error, "{message}");
    assert_eq!(f.last_message(), message);
    let r = f.records();
    let last = r.last().expect("a record");
    assert_eq!(last.category, "logStatusError");
    assert_eq!(
        last.env, &*f.log as *const Log as usize,
        "instanceEnvironment passed back"
    );
    // The FMI 3.0 rule: Terminated; Reset recovers.
    assert_eq!(f.do_step(0.0, 0.01).0, fmi3Error);
    assert_eq!(f.reset(), fmi3OK);
}

#[test]
fn wrong_n_values_is_refused_by_name_and_writes_nothing() {
    let f = Fmu3::new("nvalues");
    let vrs = [vr("U"), vr("theta_tip")];
    let mut out = [7.0f64; 3];
    // SAFETY: `vrs` holds 2 and `out` 3 elements; nValues = 3 is the error under test.
    let st = unsafe { fmi3GetFloat64(f.c, vrs.as_ptr(), 2, out.as_mut_ptr(), 3) };
    refused(
        &f,
        st,
        "fmi3GetFloat64: nValues = 3 but the 2 value references name 2 scalar values (every variable of this FMU is a scalar)",
    );
    assert_eq!(out, [7.0; 3]);
    // SAFETY: as above, with 1 value for 2 references.
    let st = unsafe { fmi3SetFloat64(f.c, vrs.as_ptr(), 2, out.as_ptr(), 1) };
    refused(
        &f,
        st,
        "fmi3SetFloat64: nValues = 1 but the 2 value references name 2 scalar values (every variable of this FMU is a scalar)",
    );
}

#[test]
fn null_arrays_are_refused_by_name() {
    let f = Fmu3::new("null");
    let vrs = [vr("U")];
    // SAFETY: NULL values with nValues = 1 is the error under test.
    let st = unsafe { fmi3GetFloat64(f.c, vrs.as_ptr(), 1, null_mut(), 1) };
    refused(
        &f,
        st,
        "fmi3GetFloat64: argument values[] is NULL but its length is 1",
    );
    let mut x = [0.0];
    // SAFETY: NULL valueReferences with length 1 is the error under test.
    let st = unsafe { fmi3GetFloat64(f.c, null(), 1, x.as_mut_ptr(), 1) };
    refused(
        &f,
        st,
        "fmi3GetFloat64: argument valueReferences[] is NULL but its length is 1",
    );
    f.init();
    let (mut a, mut b, mut c) = (false, false, false);
    // SAFETY: lastSuccessfulTime NULL is the error under test; the rest are locals.
    let st = unsafe { fmi3DoStep(f.c, 0.0, 0.01, false, &mut a, &mut b, &mut c, null_mut()) };
    refused(&f, st, "fmi3DoStep: argument lastSuccessfulTime is NULL");
    // Empty requests with NULL arrays are fine.
    // SAFETY: zero lengths, NULL pointers.
    let st = unsafe { fmi3GetFloat64(f.c, null(), 0, null_mut(), 0) };
    assert_eq!(st, fmi3OK);
}

#[test]
fn unknown_and_wrong_type_value_references_are_refused_by_name() {
    let f = Fmu3::new("vr");
    let (st, _) = f.get_f64(&[99_999]);
    refused(&f, st, "fmi3GetFloat64: unknown value reference 99999");
    let (st, _) = f.get_f64(&[vr("n")]);
    refused(
        &f,
        st,
        &format!(
            "fmi3GetFloat64: variable n (value reference {}) is Int32, not Float64",
            vr("n")
        ),
    );
    let t = time_value_reference();
    let st = f.set_f64(&[t], &[1.0]);
    refused(
        &f,
        st,
        &format!(
            "fmi3SetFloat64: the independent variable time (value reference {t}) cannot be set"
        ),
    );
    let mut x = [0u8; 1];
    // SAFETY: one reference, one value.
    let st = unsafe { fmi3GetUInt8(f.c, &t, 1, x.as_mut_ptr(), 1) };
    refused(
        &f,
        st,
        &format!("fmi3GetUInt8: variable time (value reference {t}) is Float64, not UInt8"),
    );
    let st = f.set_f64(&[vr("theta_tip")], &[0.1]);
    refused(
        &f,
        st,
        &format!(
            "fmi3SetFloat64: output theta_tip (value reference {}) cannot be set",
            vr("theta_tip")
        ),
    );
    let st = f.set_f64(&[vr("U")], &[f64::NAN]);
    refused(
        &f,
        st,
        &format!(
            "fmi3SetFloat64: value NaN for U (value reference {}) is not finite",
            vr("U")
        ),
    );
}

#[test]
fn bad_instantiation_is_null_with_the_reason_logged() {
    let f = Fmu3::try_new("bad", c"{not-the-token}", true, false);
    assert!(f.c.is_null());
    assert!(f.last_message().starts_with(
        "fmi3InstantiateCoSimulation: instantiationToken {not-the-token} does not match"
    ));
    let f = Fmu3::try_new("events", &token(), true, true);
    assert!(f.c.is_null());
    assert!(f
        .last_message()
        .contains("eventModeUsed = fmi3True is not supported"));
    let f = Fmu3::try_new(" ", &token(), true, false);
    assert!(f.c.is_null());
    assert_eq!(
        f.last_message(),
        "fmi3InstantiateCoSimulation: instanceName is empty"
    );
    // loggingOn = false: FMI 3.0 forbids any logMessage call, errors included.
    let f = Fmu3::try_new("quiet", c"{wrong}", false, false);
    assert!(f.c.is_null());
    assert!(f.records().is_empty());
}
