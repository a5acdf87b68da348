//! Misuse matrix through the C ABI, part 1: NULL and foreign handles,
//! fmi2Instantiate arguments, arrays, value references, illegal call orders, fmi2DoStep
//! times, FMU states. Part 2 (parameters, NaN/±Inf) is matrix_params.rs;
//! the runner and the after-error rule it asserts are in testkit/src/matrix.rs.

use std::ptr::{null, null_mut};

use trilayer_testkit::abi2::*;
use trilayer_testkit::case;
use trilayer_testkit::matrix::{After::*, Setup::*, *};

/// Readable, aligned memory that is not an instance or an FMU state of this FMU.
static FOREIGN: [u64; 8] = [0; 8];

fn foreign() -> *mut std::ffi::c_void {
    FOREIGN.as_ptr() as *mut std::ffi::c_void
}

const CS: fmi2Type = fmi2CoSimulation;
const BAD_GUID: &std::ffi::CStr = c"{00000000-0000-0000-0000-000000000000}";

// SAFETY (every `unsafe` block in the cases below): `f.c` is the fixture's live instance
// (or NULL / the readable foreign block, which the FMU must refuse without use); every
// non-NULL array holds as many elements as the length passed; outputs are writable.
#[allow(clippy::type_complexity)]
fn cases() -> Vec<Case> {
    vec![
        // ---- NULL and foreign instances: fmi2Error, nothing to log to ------------------
        case! {"null_instance_do_step", Stepping, |_| unsafe { fmi2DoStep(null_mut(), 0.0, H, 1) }, fmi2Error, None, NoInstance},
        case! {"null_instance_get_real", Stepping, |_| unsafe { fmi2GetReal(null_mut(), &0, 1, &mut 0.0) }, fmi2Error, None, NoInstance},
        case! {"null_instance_set_real", Stepping, |_| unsafe { fmi2SetReal(null_mut(), &0, 1, &1.0) }, fmi2Error, None, NoInstance},
        case! {"null_instance_setup_experiment", Instantiated, |_| unsafe { fmi2SetupExperiment(null_mut(), 0, 0.0, 0.0, 0, 0.0) }, fmi2Error, None, NoInstance},
        case! {"null_instance_get_fmu_state", Stepping, |_| unsafe { fmi2GetFMUstate(null_mut(), &mut null_mut()) }, fmi2Error, None, NoInstance},
        case! {"null_instance_reset", Stepping, |_| unsafe { fmi2Reset(null_mut()) }, fmi2Error, None, NoInstance},
        case! {"foreign_instance_do_step", Stepping, |_| unsafe { fmi2DoStep(foreign(), 0.0, H, 1) }, fmi2Error, None, NoInstance},
        case! {"free_instance_null_is_a_no_op", Stepping, |_| { unsafe { fmi2FreeInstance(null_mut()) }; fmi2OK }, fmi2OK, None, NoInstance},
        case! {"free_instance_foreign_is_a_no_op", Stepping, |_| { unsafe { fmi2FreeInstance(foreign()) }; fmi2OK }, fmi2OK, None, NoInstance},
        // ---- fmi2Instantiate: NULL result with the reason logged -----------------------
        case! {"instantiate_null_name", Instantiated, |f| instantiate(f, None, CS, Some(&guid()), Callbacks::Recording), fmi2Error, Some("fmi2Instantiate: argument instanceName is NULL"), NoInstance},
        case! {"instantiate_empty_name", Instantiated, |f| instantiate(f, Some(c""), CS, Some(&guid()), Callbacks::Recording), fmi2Error, Some("fmi2Instantiate: instanceName is empty"), NoInstance},
        case! {"instantiate_null_guid", Instantiated, |f| instantiate(f, Some(c"x"), CS, None, Callbacks::Recording), fmi2Error, Some("argument fmuGUID is NULL"), NoInstance},
        case! {"instantiate_wrong_guid", Instantiated, |f| instantiate(f, Some(c"x"), CS, Some(BAD_GUID), Callbacks::Recording), fmi2Error, Some("GUID {00000000-0000-0000-0000-000000000000} does not match this FMU's GUID"), NoInstance},
        case! {"model_exchange_function_on_co_simulation", Stepping, |f| unsafe { fmi2GetDerivatives(f.c, [0.0; 22].as_mut_ptr(), 22) }, fmi2Error, Some("fmi2GetDerivatives: illegal call sequence (state stepComplete)"), Continues},
        case! {"instantiate_invalid_fmu_type", Instantiated, |f| instantiate(f, Some(c"x"), fmi2Type(7), Some(&guid()), Callbacks::Recording), fmi2Error, Some("fmuType 7 is not a valid fmi2Type"), NoInstance},
        case! {"instantiate_null_callbacks", Instantiated, |f| instantiate(f, Some(c"x"), CS, Some(&guid()), Callbacks::Null), fmi2Error, None, NoInstance},
        case! {"instantiate_null_logger_works_silently", Instantiated, |f| instantiate(f, Some(c"x"), CS, Some(&guid()), Callbacks::NullLogger), fmi2OK, None, NoInstance},
        case! {"instantiate_null_logger_wrong_guid", Instantiated, |f| instantiate(f, Some(c"x"), CS, Some(BAD_GUID), Callbacks::NullLogger), fmi2Error, None, NoInstance},
        // ---- arrays: NULL with nvr > 0 is an error, NULL with nvr = 0 is fine --------
        case! {"get_real_null_vr", Stepping, |f| unsafe { fmi2GetReal(f.c, null(), 2, [0.0; 2].as_mut_ptr()) }, fmi2Error, Some("fmi2GetReal: argument vr[] is NULL but its length is 2"), Continues},
        case! {"get_real_null_value", Stepping, |f| unsafe { fmi2GetReal(f.c, [0, 1].as_ptr(), 2, null_mut()) }, fmi2Error, Some("fmi2GetReal: argument value[] is NULL but its length is 2"), Continues},
        case! {"set_real_null_vr", Stepping, |f| unsafe { fmi2SetReal(f.c, null(), 1, &1.0) }, fmi2Error, Some("fmi2SetReal: argument vr[] is NULL"), Continues},
        case! {"set_real_null_value", Stepping, |f| unsafe { fmi2SetReal(f.c, &0, 1, null()) }, fmi2Error, Some("fmi2SetReal: argument value[] is NULL"), Continues},
        case! {"get_integer_null_value", Instantiated, |f| unsafe { fmi2GetInteger(f.c, &vr("n"), 1, null_mut()) }, fmi2Error, Some("fmi2GetInteger: argument value[] is NULL"), Continues},
        case! {"set_boolean_null_vr", Instantiated, |f| unsafe { fmi2SetBoolean(f.c, null(), 1, &1) }, fmi2Error, Some("fmi2SetBoolean: argument vr[] is NULL"), Continues},
        case! {"input_derivatives_null_order", Stepping, |f| unsafe { fmi2SetRealInputDerivatives(f.c, &0, 1, null(), &1.0) }, fmi2Error, Some("argument order[] is NULL"), Continues},
        case! {"set_debug_logging_null_categories", Stepping, |f| unsafe { fmi2SetDebugLogging(f.c, 1, 2, null()) }, fmi2Error, Some("argument categories[] is NULL"), Continues},
        case! {"set_debug_logging_unknown_category", Stepping, |f| unsafe { fmi2SetDebugLogging(f.c, 1, 1, [c"logNothing".as_ptr()].as_ptr()) }, fmi2Error, Some("unknown log category \"logNothing\""), Continues},
        case! {"get_real_null_nvr_0_is_ok", Stepping, |f| unsafe { fmi2GetReal(f.c, null(), 0, null_mut()) }, fmi2OK, None, Continues},
        case! {"set_real_null_nvr_0_is_ok", Stepping, |f| unsafe { fmi2SetReal(f.c, null(), 0, null()) }, fmi2OK, None, Continues},
        case! {"set_integer_null_nvr_0_is_ok", Instantiated, |f| unsafe { fmi2SetInteger(f.c, null(), 0, null()) }, fmi2OK, None, Continues},
        case! {"get_string_null_nvr_0_is_ok", Stepping, |f| unsafe { fmi2GetString(f.c, null(), 0, null_mut()) }, fmi2OK, None, Continues},
        // ---- value references ----------------------------------------------------------
        case! {"get_real_unknown_vr", Stepping, |f| f.get_real(&[vr("i"), 99_999]).0, fmi2Error, Some("fmi2GetReal: unknown value reference 99999"), Continues},
        case! {"set_real_unknown_vr_max", Stepping, |f| f.set_real(&[u32::MAX], &[1.0]), fmi2Error, Some("unknown value reference 4294967295"), Continues},
        case! {"get_integer_of_a_real", Stepping, |f| f.get_integer(&[vr("U")]).0, fmi2Error, Some("variable U (value reference 0) is Real, not Integer"), Continues},
        case! {"set_real_of_an_integer", Instantiated, |f| f.set_real(&[vr("n")], &[3.0]), fmi2Error, Some("variable n (value reference 51) is Integer, not Real"), Continues},
        case! {"set_boolean_of_a_real", Instantiated, |f| f.set_boolean(&[vr("L")], &[1]), fmi2Error, Some("variable L (value reference 52) is Real, not Boolean"), Continues},
        case! {"get_string_of_any_vr", Stepping, |f| unsafe { fmi2GetString(f.c, &0, 1, &mut null()) }, fmi2Error, Some("this FMU has no String variables (value reference 0)"), Continues},
        case! {"set_output", Stepping, |f| f.set_real(&[vr("i")], &[1.0]), fmi2Error, Some("output i (value reference 3) cannot be set"), Continues},
        case! {"set_calculated_parameter", Instantiated, |f| f.set_real(&[vr("f_1")], &[10.0]), fmi2Error, Some("calculated parameter f_1"), Continues},
        case! {"set_fixed_parameter_after_init", Stepping, |f| f.set_real(&[vr("L")], &[4e-3]), fmi2Error, Some("fixed parameter L (value reference 52) cannot be set in state stepComplete"), Continues, |f| assert_eq!(f.real("L"), 5e-3)},
        case! {"set_n_after_init", Stepping, |f| f.set_integer(&[vr("n")], &[3]), fmi2Error, Some("fixed parameter n (value reference 51) cannot be set"), Continues},
        case! {"set_massless_after_init", Stepping, |f| f.set_boolean(&[vr("massless")], &[1]), fmi2Error, Some("fixed parameter massless"), Continues},
        case! {"refused_batch_writes_nothing", Stepping, |f| f.set_real(&[vr("U"), vr("i")], &[0.7, 1.0]), fmi2Error, Some("output i"), Continues, |f| assert_eq!(f.real("U"), 0.0)},
        case! {"refused_get_writes_nothing", Stepping, |f| { let mut v = [7.0; 2]; let s = unsafe { fmi2GetReal(f.c, [vr("i"), 9999].as_ptr(), 2, v.as_mut_ptr()) }; assert_eq!(v, [7.0; 2]); s }, fmi2Error, Some("unknown value reference 9999"), Continues},
        // ---- illegal call orders: "fmi2X: illegal call sequence (state Y)" -------------
        case! {"do_step_before_initialization", Instantiated, |f| f.do_step(0.0, H), fmi2Error, Some("fmi2DoStep: illegal call sequence (state instantiated)"), Continues},
        case! {"do_step_in_initialization_mode", InitMode, |f| f.do_step(0.0, H), fmi2Error, Some("fmi2DoStep: illegal call sequence (state initializationMode)"), Continues},
        case! {"do_step_after_terminate", Terminated, |f| f.do_step(H, H), fmi2Error, Some("fmi2DoStep: illegal call sequence (state terminated)"), Continues},
        case! {"double_enter_initialization", InitMode, |f| f.enter_init(), fmi2Error, Some("fmi2EnterInitializationMode: illegal call sequence (state initializationMode)"), Continues},
        case! {"exit_without_enter", Instantiated, |f| f.exit_init(), fmi2Error, Some("fmi2ExitInitializationMode: illegal call sequence (state instantiated)"), Continues},
        case! {"double_exit_initialization", Stepping, |f| f.exit_init(), fmi2Error, Some("fmi2ExitInitializationMode: illegal call sequence (state stepComplete)"), Continues},
        case! {"enter_initialization_after_steps", Stepping, |f| f.enter_init(), fmi2Error, Some("fmi2EnterInitializationMode: illegal call sequence (state stepComplete)"), Continues},
        case! {"setup_experiment_after_init", Stepping, |f| f.setup(None, 0.0, None), fmi2Error, Some("fmi2SetupExperiment: illegal call sequence (state stepComplete)"), Continues},
        case! {"setup_experiment_in_init_mode", InitMode, |f| f.setup(None, 0.0, None), fmi2Error, Some("fmi2SetupExperiment: illegal call sequence (state initializationMode)"), Continues},
        case! {"terminate_before_initialization", Instantiated, |f| f.terminate(), fmi2Error, Some("fmi2Terminate: illegal call sequence (state instantiated)"), Continues},
        case! {"double_terminate", Terminated, |f| f.terminate(), fmi2Error, Some("fmi2Terminate: illegal call sequence (state terminated)"), Continues},
        case! {"set_input_after_terminate", Terminated, |f| f.set_real(&[vr("U")], &[1.0]), fmi2Error, Some("fmi2SetReal: illegal call sequence (state terminated)"), Continues},
        case! {"status_query_before_initialization", Instantiated, |f| f.last_successful_time().0, fmi2Error, Some("fmi2GetRealStatus: illegal call sequence (state instantiated)"), Continues},
        case! {"cancel_step_does_not_apply", Stepping, |f| unsafe { fmi2CancelStep(f.c) }, fmi2Error, Some("fmi2CancelStep: does not apply"), Continues},
        case! {"directional_derivative_null_seed", Stepping, |f| unsafe { fmi2GetDirectionalDerivative(f.c, &vr("i"), 1, &vr("U"), 1, null(), [0.0].as_mut_ptr()) }, fmi2Error, Some("fmi2GetDirectionalDerivative: argument dvKnown[] is NULL"), Continues},
        case! {"output_derivatives_not_provided", Stepping, |f| unsafe { fmi2GetRealOutputDerivatives(f.c, null(), 0, null(), null_mut()) }, fmi2Error, Some("fmi2GetRealOutputDerivatives: not provided"), Continues},
        case! {"status_kind_pending_does_not_apply", Stepping, |f| unsafe { fmi2GetStatus(f.c, fmi2PendingStatus, &mut fmi2OK) }, fmi2Error, Some("fmi2PendingStatus does not apply"), Continues},
        case! {"status_kind_out_of_range", Stepping, |f| unsafe { fmi2GetRealStatus(f.c, fmi2StatusKind(42), &mut 0.0) }, fmi2Error, Some("42 is not an fmi2StatusKind"), Continues},
        // ---- fmi2SetupExperiment and fmi2DoStep arguments -----------------------------
        case! {"setup_tolerance_negative", Instantiated, |f| f.setup(Some(-1e-6), 0.0, None), fmi2Error, Some("tolerance -0.000001 must be positive and finite"), Continues},
        case! {"setup_start_nan", Instantiated, |f| f.setup(None, f64::NAN, None), fmi2Error, Some("startTime NaN is not finite"), Continues},
        case! {"setup_stop_before_start", Instantiated, |f| f.setup(None, 1.0, Some(0.5)), fmi2Error, Some("stopTime 0.5 must be finite and not before startTime 1"), Continues},
        case! {"step_size_zero", Stepping, |f| f.do_step(H, 0.0), fmi2Error, Some("fmi2DoStep: communicationStepSize 0 must be positive and finite"), Continues},
        case! {"step_size_negative", Stepping, |f| f.do_step(H, -H), fmi2Error, Some("communicationStepSize -0.001 must be positive"), Continues},
        case! {"step_size_nan", Stepping, |f| f.do_step(H, f64::NAN), fmi2Error, Some("communicationStepSize NaN"), Continues},
        case! {"step_size_infinite", Stepping, |f| f.do_step(H, f64::INFINITY), fmi2Error, Some("communicationStepSize inf"), Continues},
        case! {"communication_point_far_ahead", Stepping, |f| f.do_step(0.5, H), fmi2Error, Some("currentCommunicationPoint 0.5 is not the FMU's time 0.001"), Continues},
        case! {"communication_point_behind", Stepping, |f| f.do_step(0.0, H), fmi2Error, Some("currentCommunicationPoint 0 is not the FMU's time 0.001"), Continues},
        case! {"communication_point_nan", Stepping, |f| f.do_step(f64::NAN, H), fmi2Error, Some("currentCommunicationPoint NaN is not finite"), Continues},
        case! {"communication_point_drift_is_accepted", Stepping, |f| f.do_step(H * (1.0 + 4.0 * f64::EPSILON), H), fmi2OK, None, Continues},
        case! {"step_past_stop_time", Stepping, |f| f.do_step(H, STOP), fmi2Error, Some("ends at 1.001, past stopTime 1"), Continues},
        case! {"step_onto_stop_time_with_drift", Stepping, |f| f.do_step(H, STOP - H + 1e-15), fmi2OK, None, ResetAndRerun, |f| assert_eq!(f.do_step(STOP, H), fmi2Error)},
        // ---- FMU states ----------------------------------------------------------------
        case! {"free_fmu_state_of_null_handle", Stepping, |f| f.free_state(&mut null_mut()), fmi2OK, None, Continues},
        case! {"free_fmu_state_null_pointer", Stepping, |f| unsafe { fmi2FreeFMUstate(f.c, null_mut()) }, fmi2Error, Some("fmi2FreeFMUstate: argument FMUstate is NULL"), Continues},
        case! {"get_fmu_state_null_pointer", Stepping, |f| unsafe { fmi2GetFMUstate(f.c, null_mut()) }, fmi2Error, Some("fmi2GetFMUstate: argument FMUstate is NULL"), Continues},
        case! {"set_fmu_state_null", Stepping, |f| f.set_state(null_mut()), fmi2Error, Some("fmi2SetFMUstate: argument FMUstate is NULL"), Continues},
        case! {"set_fmu_state_foreign", Stepping, |f| f.set_state(foreign()), fmi2Error, Some("is not an FMU state of this FMI 2.0 FMU"), Continues},
        case! {"serialized_size_null_size", Stepping, |f| { let (_, mut st) = f.get_state(); let s = unsafe { fmi2SerializedFMUstateSize(f.c, st, null_mut()) }; f.free_state(&mut st); s }, fmi2Error, Some("argument size is NULL"), Continues},
        case! {"serialize_into_too_small_buffer", Stepping, |f| { let (_, mut st) = f.get_state(); let mut buf = [0 as fmi2Byte; 16]; let s = unsafe { fmi2SerializeFMUstate(f.c, st, buf.as_mut_ptr(), 16) }; f.free_state(&mut st); s }, fmi2Error, Some("size 16 is smaller than the serialized state"), Continues},
        case! {"deserialize_empty", Stepping, |f| deserialize_status(f, &[]), fmi2Error, Some("serialized state refused: empty: 0 bytes"), Continues},
        case! {"deserialize_null_bytes", Stepping, |f| unsafe { fmi2DeSerializeFMUstate(f.c, null(), 100, &mut null_mut()) }, fmi2Error, Some("argument serializedState[] is NULL but its length is 100"), Continues},
        case! {"deserialize_truncated_header", Stepping, |f| deserialize_status(f, &state_bytes(f)[..20]), fmi2Error, Some("refused: truncated: 20 bytes, ended while reading the GUID"), Continues},
        case! {"deserialize_truncated_body", Stepping, |f| { let b = state_bytes(f); deserialize_status(f, &b[..b.len() / 2]) }, fmi2Error, Some("refused: length mismatch"), Continues},
        case! {"deserialize_truncated_by_one", Stepping, |f| { let b = state_bytes(f); deserialize_status(f, &b[..b.len() - 1]) }, fmi2Error, Some("refused: length mismatch"), Continues},
        case! {"deserialize_oversized", Stepping, |f| { let mut b = state_bytes(f); b.extend_from_slice(&[0; 64]); deserialize_status(f, &b) }, fmi2Error, Some("refused: length mismatch"), Continues},
        case! {"deserialize_corrupted_payload", Stepping, |f| { let mut b = state_bytes(f); let k = b.len() / 2; b[k] ^= 0x10; deserialize_status(f, &b) }, fmi2Error, Some("refused: checksum mismatch"), Continues},
        case! {"deserialize_corrupted_checksum", Stepping, |f| { let mut b = state_bytes(f); let k = b.len() - 1; b[k] ^= 1; deserialize_status(f, &b) }, fmi2Error, Some("refused: checksum mismatch"), Continues},
        case! {"deserialize_other_model", Stepping, |f| deserialize_status(f, b"FMUSTATE\x01\x00\x00\x00another model's bytes, long enough to look like a state"), fmi2Error, Some("refused: bad magic number"), Continues},
        case! {"deserialize_other_version", Stepping, |f| { let mut b = state_bytes(f); b[8] = 9; deserialize_status(f, &b) }, fmi2Error, Some("refused: format version 9, this FMU reads version 2"), Continues},
        case! {"deserialize_other_guid", Stepping, |f| { let mut b = state_bytes(f); b[17] ^= 0x01; deserialize_status(f, &b) }, fmi2Error, Some("is not this FMU's GUID"), Continues},
        case! {"deserialize_forged_step_limit", Stepping, |f| deserialize_status(f, &forged_step_limit(f, u64::MAX)), fmi2Error, Some("refused: payload: max_steps 18446744073709551615 is not in 1..=100000"), Continues},
        case! {"deserialize_forged_step_limit_zero", Stepping, |f| deserialize_status(f, &forged_step_limit(f, 0)), fmi2Error, Some("max_steps 0 is not in 1..=100000"), Continues},
        case! {"deserialize_refusal_keeps_handle", Stepping, |f| { let (_, mut st) = f.get_state(); let before = st; let s = f.deserialize(b"junk that is long enough to have a magic number", &mut st); assert_eq!(st, before); assert_eq!(f.set_state(st), fmi2OK); f.free_state(&mut st); s }, fmi2Error, Some("bad magic number"), Continues},
        case! {"set_fmu_state_across_instances_with_different_n", Stepping, set_state_from_n3, fmi2OK, None, Continues, |f| assert_eq!(f.get_integer(&[vr("n")]), (fmi2OK, vec![3]))},
    ]
}

/// The fixture's state bytes with the solver's per-step limit (stored as the u64
/// 100000) replaced by `limit`, and the checksum made valid again: a forged state that
/// would lift the bound on the work per fmi2DoStep.
fn forged_step_limit(f: &Fmu, limit: u64) -> Vec<u8> {
    let mut b = state_bytes(f);
    let word = 100_000u64.to_le_bytes();
    let at: Vec<usize> = (0..b.len() - 8).filter(|&k| b[k..k + 8] == word).collect();
    assert_eq!(at.len(), 1, "the step limit appears once in the bytes");
    b[at[0]..at[0] + 8].copy_from_slice(&limit.to_le_bytes());
    let end = b.len() - 8;
    let sum = trilayer_fmu::fnv::fnv1a64(&b[..end]);
    b[end..].copy_from_slice(&sum.to_le_bytes());
    b
}

/// A state of an instance with n = 3 restored into the fixture (n = 5): the state carries
/// its parameters, so the fixture becomes that n = 3 run and continues it bit for bit.
fn set_state_from_n3(f: &Fmu) -> fmi2Status {
    let other = Fmu::new("n3");
    assert_eq!(other.set_integer(&[vr("n")], &[3]), fmi2OK);
    assert_eq!(other.setup(None, 0.0, Some(STOP)), fmi2OK);
    assert_eq!(other.enter_init(), fmi2OK);
    assert_eq!(other.exit_init(), fmi2OK);
    assert_eq!(other.set_real(&[vr("U")], &[1.0]), fmi2OK);
    assert_eq!(other.do_step(0.0, 0.01), fmi2OK);
    let (_, mut st) = other.get_state();
    // Through bytes too, as a state travels between processes.
    let (_, bytes) = other.serialize(st);
    assert_eq!(other.do_step(0.01, 0.01), fmi2OK);
    let expected = bits(&other.outputs());
    let mut st2 = null_mut();
    assert_eq!(f.deserialize(&bytes, &mut st2), fmi2OK);
    let status = f.set_state(st2);
    assert_eq!(f.do_step(0.01, 0.01), fmi2OK);
    assert_eq!(bits(&f.outputs()), expected);
    assert_eq!(other.free_state(&mut st), fmi2OK);
    assert_eq!(f.free_state(&mut st2), fmi2OK);
    status
}

#[test]
fn misuse_matrix_part_1() {
    let cases = cases();
    // docs/reliability.md states the case counts (97 + 13 + 28 = 138).
    assert_eq!(cases.len(), 97, "update the counts in docs/reliability.md");
    run_matrix(&cases);
}
