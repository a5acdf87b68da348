//! Every (function, state) pair of the FMI 3.0 Co-Simulation table: each of the 75
//! functions is called, with valid arguments, in every state an instance can be driven
//! into, and the result is checked against the table (`state_machine.rs`): an allowed call
//! is never refused as "illegal call sequence", a disallowed one is, and — the FMI 3.0 rule
//! — every fmi3Error leaves the instance in Terminated, from where fmi3Reset recovers.

use std::ptr::{null, null_mut};

use trilayer_fmu::interface::{Fmi3Call as Call, Fmi3State as MachineState};
use trilayer_fmu::variables::by_name;
use trilayer_testkit::abi3::*;
use trilayer_testkit::fmi3::*;

/// Call `call` on `c` with valid arguments (an FMU state of this instance where one is
/// needed); None for the functions that take no instance.
fn invoke(
    c: fmi3Instance,
    call: Call,
    state: fmi3FMUState,
    bytes: &mut [u8],
) -> Option<fmi3Status> {
    let u = by_name("U").map(|v| v.vr).unwrap_or(0);
    let n = by_name("n").map(|v| v.vr).unwrap_or(0);
    let mut f64s = [0.5f64];
    let mut i32s = [4i32];
    let mut bools = [false; 1];
    let mut size = 0usize;
    let _ = (&mut f64s, &mut i32s, &mut bools, &mut size);
    // SAFETY: `c` is a live instance of the FMI 3.0 FMU, every array holds the length
    // passed with it, every output pointer is a live local.
    let status = unsafe {
        match call {
            Call::GetVersion => {
                let _ = fmi3GetVersion();
                fmi3OK
            }
            Call::SetDebugLogging => fmi3SetDebugLogging(c, true, 0, null()),
            Call::InstantiateModelExchange => return None,
            Call::InstantiateCoSimulation => return None,
            Call::InstantiateScheduledExecution => return None,
            Call::FreeInstance => return None,
            Call::EnterInitializationMode => {
                fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0)
            }
            Call::ExitInitializationMode => fmi3ExitInitializationMode(c),
            Call::EnterEventMode => fmi3EnterEventMode(c),
            Call::Terminate => fmi3Terminate(c),
            Call::Reset => fmi3Reset(c),
            Call::GetFloat32 => fmi3GetFloat32(c, null(), 0, null_mut(), 0),
            Call::GetFloat64 => fmi3GetFloat64(c, &u, 1, f64s.as_mut_ptr(), 1),
            Call::GetInt8 => fmi3GetInt8(c, null(), 0, null_mut(), 0),
            Call::GetUInt8 => fmi3GetUInt8(c, null(), 0, null_mut(), 0),
            Call::GetInt16 => fmi3GetInt16(c, null(), 0, null_mut(), 0),
            Call::GetUInt16 => fmi3GetUInt16(c, null(), 0, null_mut(), 0),
            Call::GetInt32 => fmi3GetInt32(c, &n, 1, i32s.as_mut_ptr(), 1),
            Call::GetUInt32 => fmi3GetUInt32(c, null(), 0, null_mut(), 0),
            Call::GetInt64 => fmi3GetInt64(c, null(), 0, null_mut(), 0),
            Call::GetUInt64 => fmi3GetUInt64(c, null(), 0, null_mut(), 0),
            Call::GetBoolean => fmi3GetBoolean(c, null(), 0, bools.as_mut_ptr(), 0),
            Call::GetString => fmi3GetString(c, null(), 0, null_mut(), 0),
            Call::GetBinary => fmi3GetBinary(c, null(), 0, null_mut(), null_mut(), 0),
            Call::GetClock => fmi3GetClock(c, null(), 0, null_mut()),
            Call::SetFloat32 => fmi3SetFloat32(c, null(), 0, null(), 0),
            Call::SetFloat64 => fmi3SetFloat64(c, &u, 1, f64s.as_ptr(), 1),
            Call::SetInt8 => fmi3SetInt8(c, null(), 0, null(), 0),
            Call::SetUInt8 => fmi3SetUInt8(c, null(), 0, null(), 0),
            Call::SetInt16 => fmi3SetInt16(c, null(), 0, null(), 0),
            Call::SetUInt16 => fmi3SetUInt16(c, null(), 0, null(), 0),
            Call::SetInt32 => fmi3SetInt32(c, &n, 1, i32s.as_ptr(), 1),
            Call::SetUInt32 => fmi3SetUInt32(c, null(), 0, null(), 0),
            Call::SetInt64 => fmi3SetInt64(c, null(), 0, null(), 0),
            Call::SetUInt64 => fmi3SetUInt64(c, null(), 0, null(), 0),
            Call::SetBoolean => fmi3SetBoolean(c, null(), 0, bools.as_ptr(), 0),
            Call::SetString => fmi3SetString(c, null(), 0, null(), 0),
            Call::SetBinary => fmi3SetBinary(c, null(), 0, null(), null(), 0),
            Call::SetClock => fmi3SetClock(c, null(), 0, null()),
            Call::GetNumberOfVariableDependencies => {
                fmi3GetNumberOfVariableDependencies(c, 0, &mut size)
            }
            Call::GetVariableDependencies => {
                fmi3GetVariableDependencies(c, 0, null_mut(), null_mut(), null_mut(), null_mut(), 0)
            }
            Call::GetFMUState => {
                let mut s = null_mut();
                let st = fmi3GetFMUState(c, &mut s);
                fmi3FreeFMUState(c, &mut s);
                st
            }
            Call::SetFMUState => fmi3SetFMUState(c, state),
            Call::FreeFMUState => {
                let mut s: fmi3FMUState = null_mut();
                fmi3FreeFMUState(c, &mut s)
            }
            Call::SerializedFMUStateSize => fmi3SerializedFMUStateSize(c, state, &mut size),
            Call::SerializeFMUState => {
                fmi3SerializeFMUState(c, state, bytes.as_mut_ptr(), bytes.len())
            }
            Call::DeserializeFMUState => {
                let mut s = null_mut();
                let st = fmi3DeserializeFMUState(c, bytes.as_ptr(), bytes.len(), &mut s);
                fmi3FreeFMUState(c, &mut s);
                st
            }
            Call::GetDirectionalDerivative => {
                fmi3GetDirectionalDerivative(c, null(), 0, null(), 0, null(), 0, null_mut(), 0)
            }
            Call::GetAdjointDerivative => {
                fmi3GetAdjointDerivative(c, null(), 0, null(), 0, null(), 0, null_mut(), 0)
            }
            Call::EnterConfigurationMode => fmi3EnterConfigurationMode(c),
            Call::ExitConfigurationMode => fmi3ExitConfigurationMode(c),
            Call::GetIntervalDecimal => {
                fmi3GetIntervalDecimal(c, null(), 0, null_mut(), null_mut())
            }
            Call::GetIntervalFraction => {
                fmi3GetIntervalFraction(c, null(), 0, null_mut(), null_mut(), null_mut())
            }
            Call::GetShiftDecimal => fmi3GetShiftDecimal(c, null(), 0, null_mut()),
            Call::GetShiftFraction => fmi3GetShiftFraction(c, null(), 0, null_mut(), null_mut()),
            Call::SetIntervalDecimal => fmi3SetIntervalDecimal(c, null(), 0, null()),
            Call::SetIntervalFraction => fmi3SetIntervalFraction(c, null(), 0, null(), null()),
            Call::SetShiftDecimal => fmi3SetShiftDecimal(c, null(), 0, null()),
            Call::SetShiftFraction => fmi3SetShiftFraction(c, null(), 0, null(), null()),
            Call::EvaluateDiscreteStates => fmi3EvaluateDiscreteStates(c),
            Call::UpdateDiscreteStates => {
                let (mut a, mut b, mut d, mut e, mut f, mut t) =
                    (false, false, false, false, false, 0.0);
                fmi3UpdateDiscreteStates(c, &mut a, &mut b, &mut d, &mut e, &mut f, &mut t)
            }
            Call::EnterContinuousTimeMode => fmi3EnterContinuousTimeMode(c),
            Call::CompletedIntegratorStep => {
                let (mut a, mut b) = (false, false);
                fmi3CompletedIntegratorStep(c, false, &mut a, &mut b)
            }
            Call::SetTime => fmi3SetTime(c, 0.0),
            Call::SetContinuousStates => fmi3SetContinuousStates(c, null(), 0),
            Call::GetContinuousStateDerivatives => {
                fmi3GetContinuousStateDerivatives(c, null_mut(), 0)
            }
            Call::GetEventIndicators => fmi3GetEventIndicators(c, null_mut(), 0),
            Call::GetContinuousStates => fmi3GetContinuousStates(c, null_mut(), 0),
            Call::GetNominalsOfContinuousStates => {
                fmi3GetNominalsOfContinuousStates(c, null_mut(), 0)
            }
            Call::GetNumberOfEventIndicators => fmi3GetNumberOfEventIndicators(c, &mut size),
            Call::GetNumberOfContinuousStates => fmi3GetNumberOfContinuousStates(c, &mut size),
            Call::EnterStepMode => fmi3EnterStepMode(c),
            Call::GetOutputDerivatives => {
                fmi3GetOutputDerivatives(c, null(), 0, null(), null_mut(), 0)
            }
            Call::DoStep => {
                let (mut a, mut b, mut d, mut t) = (false, false, false, 0.0);
                let now = time_of(c);
                fmi3DoStep(c, now, 0.01, false, &mut a, &mut b, &mut d, &mut t)
            }
            Call::ActivateModelPartition => fmi3ActivateModelPartition(c, 0, 0.0),
        }
    };
    Some(status)
}

/// The FMU's time through fmi3GetFloat64 of `time` (so DoStep gets a valid point).
fn time_of(c: fmi3Instance) -> f64 {
    let vr = trilayer_fmu::interface::time_value_reference();
    let mut t = 0.0;
    // SAFETY: one value reference, one value.
    unsafe { fmi3GetFloat64(c, &vr, 1, &mut t, 1) };
    t
}

/// A fresh instance driven into `state`.
fn in_state(state: MachineState) -> Fmu3 {
    let f = Fmu3::new("matrix");
    match state {
        MachineState::Instantiated => {}
        MachineState::InitializationMode => assert_eq!(f.enter_init(None, 0.0, None), fmi3OK),
        MachineState::StepMode => f.init(),
        MachineState::Terminated => {
            f.init();
            assert_eq!(f.terminate(), fmi3OK);
        }
        MachineState::StepDiscarded => {
            let vr = |n: &str| by_name(n).map(|v| v.vr).unwrap_or(0);
            assert_eq!(f.set_f64(&[vr("zeta"), vr("U")], &[0.0, 1.0]), fmi3OK);
            assert_eq!(f.set_i32(&[vr("n")], &[1]), fmi3OK);
            f.init();
            assert_eq!(f.do_step(0.0, 1e4).0, fmi3Discard, "{:?}", f.messages());
        }
        MachineState::Start | MachineState::Fatal => unreachable!(),
    }
    f
}

const STATES: [MachineState; 5] = [
    MachineState::Instantiated,
    MachineState::InitializationMode,
    MachineState::StepMode,
    MachineState::StepDiscarded,
    MachineState::Terminated,
];

const ALL_CALLS: [Call; 75] = [
    Call::GetVersion,
    Call::SetDebugLogging,
    Call::InstantiateModelExchange,
    Call::InstantiateCoSimulation,
    Call::InstantiateScheduledExecution,
    Call::FreeInstance,
    Call::EnterInitializationMode,
    Call::ExitInitializationMode,
    Call::EnterEventMode,
    Call::Terminate,
    Call::Reset,
    Call::GetFloat32,
    Call::GetFloat64,
    Call::GetInt8,
    Call::GetUInt8,
    Call::GetInt16,
    Call::GetUInt16,
    Call::GetInt32,
    Call::GetUInt32,
    Call::GetInt64,
    Call::GetUInt64,
    Call::GetBoolean,
    Call::GetString,
    Call::GetBinary,
    Call::GetClock,
    Call::SetFloat32,
    Call::SetFloat64,
    Call::SetInt8,
    Call::SetUInt8,
    Call::SetInt16,
    Call::SetUInt16,
    Call::SetInt32,
    Call::SetUInt32,
    Call::SetInt64,
    Call::SetUInt64,
    Call::SetBoolean,
    Call::SetString,
    Call::SetBinary,
    Call::SetClock,
    Call::GetNumberOfVariableDependencies,
    Call::GetVariableDependencies,
    Call::GetFMUState,
    Call::SetFMUState,
    Call::FreeFMUState,
    Call::SerializedFMUStateSize,
    Call::SerializeFMUState,
    Call::DeserializeFMUState,
    Call::GetDirectionalDerivative,
    Call::GetAdjointDerivative,
    Call::EnterConfigurationMode,
    Call::ExitConfigurationMode,
    Call::GetIntervalDecimal,
    Call::GetIntervalFraction,
    Call::GetShiftDecimal,
    Call::GetShiftFraction,
    Call::SetIntervalDecimal,
    Call::SetIntervalFraction,
    Call::SetShiftDecimal,
    Call::SetShiftFraction,
    Call::EvaluateDiscreteStates,
    Call::UpdateDiscreteStates,
    Call::EnterContinuousTimeMode,
    Call::CompletedIntegratorStep,
    Call::SetTime,
    Call::SetContinuousStates,
    Call::GetContinuousStateDerivatives,
    Call::GetEventIndicators,
    Call::GetContinuousStates,
    Call::GetNominalsOfContinuousStates,
    Call::GetNumberOfEventIndicators,
    Call::GetNumberOfContinuousStates,
    Call::EnterStepMode,
    Call::GetOutputDerivatives,
    Call::DoStep,
    Call::ActivateModelPartition,
];

#[test]
fn every_function_in_every_state_follows_the_table_and_the_error_rule() {
    let mut checked = 0;
    for s in STATES {
        // One FMU state of an instance in `s`, and its bytes, for the state functions.
        let template = in_state(s);
        let (st, saved) = template.get_state();
        assert_eq!(st, fmi3OK);
        let (st, bytes) = template.serialize(saved);
        assert_eq!(st, fmi3OK);
        for call in ALL_CALLS {
            // A fresh instance put into `s` by the saved state (the machine state is part
            // of it), which is much cheaper than driving each one there.
            let f = Fmu3::new("matrix");
            let mut restored = null_mut();
            assert_eq!(f.deserialize(&bytes, &mut restored), fmi3OK);
            assert_eq!(f.set_state(restored), fmi3OK);
            assert_eq!(f.free_state(&mut restored), fmi3OK);
            let (st, state) = f.get_state();
            assert_eq!(st, fmi3OK);
            let mut b = bytes.clone();
            let Some(status) = invoke(f.c, call, state, &mut b) else {
                continue;
            };
            let illegal = f
                .messages()
                .iter()
                .any(|m| m.contains("illegal call sequence"));
            let allowed = call.allowed_in(s);
            assert_eq!(
                illegal,
                !allowed,
                "{} in {s:?}: {:?}",
                call.name(),
                f.messages()
            );
            if !allowed {
                assert_eq!(status, fmi3Error, "{} in {s:?}", call.name());
                assert_eq!(
                    f.last_message(),
                    format!(
                        "{}: illegal call sequence (state {})",
                        call.name(),
                        s.name()
                    )
                );
            }
            if status == fmi3Error {
                // The error rule: Terminated, where DoStep is refused and Reset recovers.
                let (st, _) = f.do_step(0.0, 0.01);
                assert_eq!(st, fmi3Error, "{} in {s:?}", call.name());
                assert!(
                    f.last_message().ends_with("(state Terminated)"),
                    "{}",
                    f.last_message()
                );
                assert_eq!(f.reset(), fmi3OK);
                f.init();
                assert_eq!(f.do_step(0.0, 0.01).0, fmi3OK);
            }
            let mut state = state;
            f.free_state(&mut state);
            checked += 1;
        }
        let mut saved = saved;
        template.free_state(&mut saved);
    }
    assert_eq!(checked, 5 * (75 - 4));
}
