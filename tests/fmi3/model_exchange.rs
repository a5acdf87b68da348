//! FMI 3.0 Model Exchange through the C ABI: the same derivatives as the FMI 2.0 Model
//! Exchange, bit for bit, along a run the test integrates; fmi3GetAdjointDerivative is the
//! transpose of fmi3GetDirectionalDerivative, entry for entry (exactly); a Co-Simulation function on
//! a Model Exchange instance is an illegal call (and, by FMI 3.0's rule, Terminated).

use std::ffi::CString;
use std::ptr::null;

use trilayer_fmu::variables::{by_name, derivative_variables, state_variables};
use trilayer_testkit::abi2::{
    fmi2EnterContinuousTimeMode, fmi2EventInfo, fmi2GetDerivatives, fmi2ModelExchange,
    fmi2NewDiscreteStates, fmi2SetContinuousStates, fmi2SetTime,
};
use trilayer_testkit::abi3::*;
use trilayer_testkit::fmi3::*;

const NX: usize = 22;

fn vr(name: &str) -> u32 {
    by_name(name).map(|v| v.vr).expect("variable")
}

/// A Model Exchange instance in Continuous-Time Mode at t = 0.
fn me3(name: &str) -> Fmu3 {
    let log = Box::new(Log::default());
    let cname = CString::new(name).expect("no NUL");
    let token = token();
    // SAFETY: strings NUL-terminated and alive during the call; the boxed `Log` outlives
    // the instance (returned with it).
    let c = unsafe {
        fmi3InstantiateModelExchange(
            cname.as_ptr(),
            token.as_ptr(),
            null(),
            false,
            true,
            &*log as *const Log as fmi3InstanceEnvironment,
            Some(record),
        )
    };
    let f = Fmu3 { c, log };
    assert!(!f.c.is_null(), "{:?}", f.messages());
    assert_eq!(f.enter_init(Some(1e-6), 0.0, None), fmi3OK);
    assert_eq!(f.exit_init(), fmi3OK);
    let (mut a, mut b, mut c, mut d, mut e, mut t) = (true, true, true, true, true, 1.0);
    // SAFETY: live instance; every flag writable.
    let s =
        unsafe { fmi3UpdateDiscreteStates(f.c, &mut a, &mut b, &mut c, &mut d, &mut e, &mut t) };
    assert_eq!(s, fmi3OK);
    assert!(!(a || b || c || d || e));
    // SAFETY: live instance.
    assert_eq!(unsafe { fmi3EnterContinuousTimeMode(f.c) }, fmi3OK);
    let mut nx = 0;
    // SAFETY: live instance; `nx` writable.
    assert_eq!(
        unsafe { fmi3GetNumberOfContinuousStates(f.c, &mut nx) },
        fmi3OK
    );
    assert_eq!(nx, NX);
    f
}

#[test]
fn the_derivatives_are_the_fmi2_ones_bit_for_bit() {
    let f3 = me3("me3");
    let (c2, _log2) = trilayer_testkit::fmi::Fmu::try_new(
        "me2",
        fmi2ModelExchange,
        &trilayer_testkit::fmi::guid(),
        false,
    );
    let f2 = trilayer_testkit::fmi::Fmu {
        c: c2,
        log: _log2,
        logs: true,
    };
    f2.init();
    // SAFETY (the FMI 2.0 calls below): live instance; arrays hold NX elements.
    let mut info = fmi2EventInfo::default();
    unsafe {
        assert_eq!(fmi2NewDiscreteStates(f2.c, &mut info) as i32, 0);
        assert_eq!(fmi2EnterContinuousTimeMode(f2.c) as i32, 0);
    }
    assert_eq!(f3.set_f64(&[vr("U")], &[1.1]), fmi3OK);
    assert_eq!(f2.set_real(&[vr("U")], &[1.1]) as i32, 0);
    let mut x = vec![0.0; NX];
    // SAFETY: live instance; NX elements.
    assert_eq!(
        unsafe { fmi3GetContinuousStates(f3.c, x.as_mut_ptr(), NX) },
        fmi3OK
    );
    let h = 0.5e-6;
    let (mut d3, mut d2) = (vec![0.0; NX], vec![0.0; NX]);
    for k in 0..1000 {
        let t = k as f64 * h;
        // SAFETY: live instances; arrays hold NX elements.
        unsafe {
            assert_eq!(fmi3SetTime(f3.c, t), fmi3OK);
            assert_eq!(fmi3SetContinuousStates(f3.c, x.as_ptr(), NX), fmi3OK);
            assert_eq!(
                fmi3GetContinuousStateDerivatives(f3.c, d3.as_mut_ptr(), NX),
                fmi3OK
            );
            assert_eq!(fmi2SetTime(f2.c, t) as i32, 0);
            assert_eq!(fmi2SetContinuousStates(f2.c, x.as_ptr(), NX) as i32, 0);
            assert_eq!(fmi2GetDerivatives(f2.c, d2.as_mut_ptr(), NX) as i32, 0);
        }
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&d3), bits(&d2), "step {k}");
        for j in 0..NX {
            x[j] += h * d3[j];
        }
    }
}

fn directional(f: &Fmu3, unknowns: &[u32], knowns: &[u32], seed: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; unknowns.len()];
    // SAFETY: live instance; arrays hold their lengths.
    let s = unsafe {
        fmi3GetDirectionalDerivative(
            f.c,
            unknowns.as_ptr(),
            unknowns.len(),
            knowns.as_ptr(),
            knowns.len(),
            seed.as_ptr(),
            seed.len(),
            out.as_mut_ptr(),
            out.len(),
        )
    };
    assert_eq!(s, fmi3OK, "{:?}", f.messages());
    out
}

fn adjoint(f: &Fmu3, unknowns: &[u32], knowns: &[u32], seed: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; knowns.len()];
    // SAFETY: live instance; arrays hold their lengths.
    let s = unsafe {
        fmi3GetAdjointDerivative(
            f.c,
            unknowns.as_ptr(),
            unknowns.len(),
            knowns.as_ptr(),
            knowns.len(),
            seed.as_ptr(),
            seed.len(),
            out.as_mut_ptr(),
            out.len(),
        )
    };
    assert_eq!(s, fmi3OK, "{:?}", f.messages());
    out
}

#[test]
fn the_adjoint_is_the_transpose_of_the_directional_derivative() {
    let f = me3("me3-adjoint");
    assert_eq!(f.set_f64(&[vr("U"), vr("F_tip_y")], &[0.9, 2e-5]), fmi3OK);
    let mut x = vec![0.0; NX];
    // SAFETY: live instance; NX elements.
    assert_eq!(
        unsafe { fmi3GetContinuousStates(f.c, x.as_mut_ptr(), NX) },
        fmi3OK
    );
    x[..5].copy_from_slice(&[1e-4, 2e-4, 3e-4, 2e-4, 1e-4]);
    x[7] += 0.02;
    x[11] = 0.3;
    // SAFETY: live instance; NX elements.
    assert_eq!(
        unsafe { fmi3SetContinuousStates(f.c, x.as_ptr(), NX) },
        fmi3OK
    );
    let mut unknowns = derivative_variables().to_vec();
    unknowns.extend([vr("i"), vr("y_tip"), vr("E_kin")]);
    let mut knowns = state_variables().to_vec();
    knowns.extend([vr("U"), vr("F_tip_x"), vr("F_tip_y")]);
    let unit = |n: usize, k: usize| {
        (0..n)
            .map(|j| f64::from(u8::from(j == k)))
            .collect::<Vec<_>>()
    };
    let mut nonzero = 0;
    for (c, &known) in knowns.iter().enumerate() {
        let column = directional(&f, &unknowns, &[known], &[1.0]);
        for (r, value) in column.iter().enumerate() {
            let row = adjoint(&f, &unknowns, &knowns, &unit(unknowns.len(), r));
            // Equal as numbers (a zero may come out as -0.0 in one and +0.0 in the other).
            assert_eq!(row[c], *value, "row {r}, column {c}");
            nonzero += usize::from(*value != 0.0);
        }
    }
    assert!(nonzero > 100, "{nonzero} non-zero entries");
}

#[test]
fn a_co_simulation_function_on_model_exchange_is_illegal_and_terminates() {
    let f = me3("me3-misuse");
    let (st, _) = f.do_step(0.0, 1e-3);
    assert_eq!(st, fmi3Error);
    assert_eq!(
        f.last_message(),
        "fmi3DoStep: illegal call sequence (state Continuous-Time Mode)"
    );
    let mut dx = [0.0; NX];
    // SAFETY: live instance; NX elements.
    assert_eq!(
        unsafe { fmi3GetContinuousStateDerivatives(f.c, dx.as_mut_ptr(), 3) },
        fmi3Error
    );
    assert!(
        f.last_message()
            .contains("fmi3GetContinuousStateDerivatives: nx = 3"),
        "{}",
        f.last_message()
    );
    // Terminated by the first error: Reset brings the instance back.
    assert_eq!(f.reset(), fmi3OK);
}
