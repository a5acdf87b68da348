//! Every (function, state) pair of the FMI 3.0 Co-Simulation state machine: each function
//! of fmi3Functions.h is called, with valid arguments, in every state an instance can be
//! driven into, and the answer is checked against the standard's table, transcribed here
//! from the FMI 3.0 text (not from the FMU's own table, so that a wrong row fails): a call
//! the standard allows is never refused as "illegal call sequence", one it does not allow
//! is refused with fmi3Error — and, the FMI 3.0 rule, every fmi3Error leaves the instance
//! in Terminated, from where fmi3Reset recovers. The FMU's documented deviations are listed
//! apart ([`deviation`]), each with its reason.

use std::ptr::{null, null_mut};

use trilayer_fmu::interface::FMI3_FUNCTION_NAMES;
use trilayer_fmu::variables::by_name;
use trilayer_testkit::abi3::*;
use trilayer_testkit::fmi3::*;

/// The states of FMI 3.0 Co-Simulation with `eventModeUsed = fmi3False`, no clocks and no
/// structural parameters (what this FMU declares), with the names its messages use. After
/// an fmi3DoStep that returned fmi3Discard the FMU is still in Step Mode (§4.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum State {
    Instantiated,
    InitializationMode,
    StepMode,
    StepModeAfterDiscard,
    Terminated,
}

impl State {
    fn name(self) -> &'static str {
        match self {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "Initialization Mode",
            State::StepMode => "Step Mode",
            State::StepModeAfterDiscard => "Step Mode after a discarded step",
            State::Terminated => "Terminated",
        }
    }
}

const STATES: [State; 5] = [
    State::Instantiated,
    State::InitializationMode,
    State::StepMode,
    State::StepModeAfterDiscard,
    State::Terminated,
];

/// `fmi3Get{VariableType}` (§2.2.6; clocks are not variables of a type here).
fn is_get(f: &str) -> bool {
    f.starts_with("fmi3Get")
        && [
            "Float32", "Float64", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64",
            "UInt64", "Boolean", "String", "Binary",
        ]
        .contains(&&f[7..])
}

/// `fmi3Set{VariableType}`.
fn is_set(f: &str) -> bool {
    f.starts_with("fmi3Set") && is_get(&f.replacen("Set", "Get", 1))
}

/// The FMI 3.0 standard's "Allowed Function Calls" of each state, for Co-Simulation
/// (FMI 3.0 §2.3 "State Machine and Semantics", §4.2 "State: Step Mode"). Functions the
/// standard allows only in Model Exchange or Scheduled Execution, and Event Mode (which
/// needs `eventModeUsed`), are allowed nowhere here.
fn standard_allows(f: &str, s: State) -> bool {
    // Super state FMU State Settable: every state of an instance (and fmi3GetVersion,
    // which takes none, always).
    let settable = [
        "fmi3GetVersion",
        "fmi3SetDebugLogging",
        "fmi3Reset",
        "fmi3GetFMUState",
        "fmi3SetFMUState",
        "fmi3FreeFMUState",
        "fmi3SerializedFMUStateSize",
        "fmi3SerializeFMUState",
        "fmi3DeserializeFMUState",
    ];
    if settable.contains(&f) {
        return true;
    }
    let listed: &[&str] = match s {
        // §2.3.2: Set (initial exact/approx), EnterConfigurationMode, EnterInitializationMode.
        State::Instantiated => &["fmi3EnterConfigurationMode", "fmi3EnterInitializationMode"],
        // §2.3.3: Get, Set, the partial derivatives, the clock intervals and shifts, Exit.
        State::InitializationMode => &[
            "fmi3GetDirectionalDerivative",
            "fmi3GetAdjointDerivative",
            "fmi3GetShiftDecimal",
            "fmi3GetShiftFraction",
            "fmi3GetIntervalDecimal",
            "fmi3GetIntervalFraction",
            "fmi3SetShiftDecimal",
            "fmi3SetShiftFraction",
            "fmi3SetIntervalDecimal",
            "fmi3SetIntervalFraction",
            "fmi3ExitInitializationMode",
        ],
        // §4.2 Step Mode: Get, Set, output and partial derivatives, DoStep,
        // EnterConfigurationMode; super state Initialized (§2.3.4): Terminate.
        State::StepMode | State::StepModeAfterDiscard => &[
            "fmi3GetOutputDerivatives",
            "fmi3GetDirectionalDerivative",
            "fmi3GetAdjointDerivative",
            "fmi3DoStep",
            "fmi3EnterConfigurationMode",
            "fmi3Terminate",
        ],
        // §2.3.9 Terminated: Get and the derivatives.
        State::Terminated => &[
            "fmi3GetDirectionalDerivative",
            "fmi3GetAdjointDerivative",
            "fmi3GetOutputDerivatives",
        ],
    };
    let get = is_get(f) && s != State::Instantiated;
    let set = is_set(f) && s != State::Terminated;
    get || set || listed.contains(&f)
}

/// The functions this FMU does not provide (no Scheduled Execution, clocks, Configuration
/// Mode, discrete states, dependencies or output derivatives in its modelDescription):
/// in every state they answer fmi3Error with "not provided: <why>", not "illegal call
/// sequence", which would not say why.
const NOT_PROVIDED: &[&str] = &[
    "fmi3GetClock",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3ActivateModelPartition",
];

/// The FMU's documented deviations from [`standard_allows`] (src/fmi3/state_machine.rs,
/// docs/importers.md): `Some(true)` accepted although the standard does not list it,
/// `Some(false)` refused although it does.
fn deviation(f: &str, s: State) -> Option<bool> {
    match s {
        // Getters before initialization return start values and the initial outputs
        // (importers read there; later FMI 3 texts allow it too).
        State::Instantiated if is_get(f) => Some(true),
        // The partial derivatives are computed on demand before initialization too.
        State::Instantiated
            if matches!(
                f,
                "fmi3GetDirectionalDerivative" | "fmi3GetAdjointDerivative"
            ) =>
        {
            Some(true)
        }
        // The counts of Model Exchange answer in every state (0 event indicators, the
        // state count of the parameters).
        _ if matches!(
            f,
            "fmi3GetNumberOfEventIndicators" | "fmi3GetNumberOfContinuousStates"
        ) =>
        {
            Some(true)
        }
        // The Model Exchange getters pass the table in the states both interfaces share;
        // a Co-Simulation instance refuses them by its kind, naming it (not as an illegal
        // call sequence).
        State::InitializationMode | State::Terminated
            if matches!(
                f,
                "fmi3GetContinuousStateDerivatives"
                    | "fmi3GetEventIndicators"
                    | "fmi3GetContinuousStates"
                    | "fmi3GetNominalsOfContinuousStates"
            ) =>
        {
            Some(true)
        }
        // A step the solver gave up on is not repeated from where it gave up.
        State::StepModeAfterDiscard if f == "fmi3DoStep" => Some(false),
        _ => None,
    }
}

/// Call `function` on `c` with valid arguments (an FMU state of this instance where one is
/// needed); None for the functions that take no instance.
fn invoke(
    c: fmi3Instance,
    function: &str,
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
        match function {
            "fmi3GetVersion" => {
                let _ = fmi3GetVersion();
                fmi3OK
            }
            "fmi3SetDebugLogging" => fmi3SetDebugLogging(c, true, 0, null()),
            "fmi3InstantiateModelExchange" => return None,
            "fmi3InstantiateCoSimulation" => return None,
            "fmi3InstantiateScheduledExecution" => return None,
            "fmi3FreeInstance" => return None,
            "fmi3EnterInitializationMode" => {
                fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0)
            }
            "fmi3ExitInitializationMode" => fmi3ExitInitializationMode(c),
            "fmi3EnterEventMode" => fmi3EnterEventMode(c),
            "fmi3Terminate" => fmi3Terminate(c),
            "fmi3Reset" => fmi3Reset(c),
            "fmi3GetFloat32" => fmi3GetFloat32(c, null(), 0, null_mut(), 0),
            "fmi3GetFloat64" => fmi3GetFloat64(c, &u, 1, f64s.as_mut_ptr(), 1),
            "fmi3GetInt8" => fmi3GetInt8(c, null(), 0, null_mut(), 0),
            "fmi3GetUInt8" => fmi3GetUInt8(c, null(), 0, null_mut(), 0),
            "fmi3GetInt16" => fmi3GetInt16(c, null(), 0, null_mut(), 0),
            "fmi3GetUInt16" => fmi3GetUInt16(c, null(), 0, null_mut(), 0),
            "fmi3GetInt32" => fmi3GetInt32(c, &n, 1, i32s.as_mut_ptr(), 1),
            "fmi3GetUInt32" => fmi3GetUInt32(c, null(), 0, null_mut(), 0),
            "fmi3GetInt64" => fmi3GetInt64(c, null(), 0, null_mut(), 0),
            "fmi3GetUInt64" => fmi3GetUInt64(c, null(), 0, null_mut(), 0),
            "fmi3GetBoolean" => fmi3GetBoolean(c, null(), 0, bools.as_mut_ptr(), 0),
            "fmi3GetString" => fmi3GetString(c, null(), 0, null_mut(), 0),
            "fmi3GetBinary" => fmi3GetBinary(c, null(), 0, null_mut(), null_mut(), 0),
            "fmi3GetClock" => fmi3GetClock(c, null(), 0, null_mut()),
            "fmi3SetFloat32" => fmi3SetFloat32(c, null(), 0, null(), 0),
            "fmi3SetFloat64" => fmi3SetFloat64(c, &u, 1, f64s.as_ptr(), 1),
            "fmi3SetInt8" => fmi3SetInt8(c, null(), 0, null(), 0),
            "fmi3SetUInt8" => fmi3SetUInt8(c, null(), 0, null(), 0),
            "fmi3SetInt16" => fmi3SetInt16(c, null(), 0, null(), 0),
            "fmi3SetUInt16" => fmi3SetUInt16(c, null(), 0, null(), 0),
            "fmi3SetInt32" => fmi3SetInt32(c, &n, 1, i32s.as_ptr(), 1),
            "fmi3SetUInt32" => fmi3SetUInt32(c, null(), 0, null(), 0),
            "fmi3SetInt64" => fmi3SetInt64(c, null(), 0, null(), 0),
            "fmi3SetUInt64" => fmi3SetUInt64(c, null(), 0, null(), 0),
            "fmi3SetBoolean" => fmi3SetBoolean(c, null(), 0, bools.as_ptr(), 0),
            "fmi3SetString" => fmi3SetString(c, null(), 0, null(), 0),
            "fmi3SetBinary" => fmi3SetBinary(c, null(), 0, null(), null(), 0),
            "fmi3SetClock" => fmi3SetClock(c, null(), 0, null()),
            "fmi3GetNumberOfVariableDependencies" => {
                fmi3GetNumberOfVariableDependencies(c, 0, &mut size)
            }
            "fmi3GetVariableDependencies" => {
                fmi3GetVariableDependencies(c, 0, null_mut(), null_mut(), null_mut(), null_mut(), 0)
            }
            "fmi3GetFMUState" => {
                let mut s = null_mut();
                let st = fmi3GetFMUState(c, &mut s);
                fmi3FreeFMUState(c, &mut s);
                st
            }
            "fmi3SetFMUState" => fmi3SetFMUState(c, state),
            "fmi3FreeFMUState" => {
                let mut s: fmi3FMUState = null_mut();
                fmi3FreeFMUState(c, &mut s)
            }
            "fmi3SerializedFMUStateSize" => fmi3SerializedFMUStateSize(c, state, &mut size),
            "fmi3SerializeFMUState" => {
                fmi3SerializeFMUState(c, state, bytes.as_mut_ptr(), bytes.len())
            }
            "fmi3DeserializeFMUState" => {
                let mut s = null_mut();
                let st = fmi3DeserializeFMUState(c, bytes.as_ptr(), bytes.len(), &mut s);
                fmi3FreeFMUState(c, &mut s);
                st
            }
            "fmi3GetDirectionalDerivative" => {
                fmi3GetDirectionalDerivative(c, null(), 0, null(), 0, null(), 0, null_mut(), 0)
            }
            "fmi3GetAdjointDerivative" => {
                fmi3GetAdjointDerivative(c, null(), 0, null(), 0, null(), 0, null_mut(), 0)
            }
            "fmi3EnterConfigurationMode" => fmi3EnterConfigurationMode(c),
            "fmi3ExitConfigurationMode" => fmi3ExitConfigurationMode(c),
            "fmi3GetIntervalDecimal" => {
                fmi3GetIntervalDecimal(c, null(), 0, null_mut(), null_mut())
            }
            "fmi3GetIntervalFraction" => {
                fmi3GetIntervalFraction(c, null(), 0, null_mut(), null_mut(), null_mut())
            }
            "fmi3GetShiftDecimal" => fmi3GetShiftDecimal(c, null(), 0, null_mut()),
            "fmi3GetShiftFraction" => fmi3GetShiftFraction(c, null(), 0, null_mut(), null_mut()),
            "fmi3SetIntervalDecimal" => fmi3SetIntervalDecimal(c, null(), 0, null()),
            "fmi3SetIntervalFraction" => fmi3SetIntervalFraction(c, null(), 0, null(), null()),
            "fmi3SetShiftDecimal" => fmi3SetShiftDecimal(c, null(), 0, null()),
            "fmi3SetShiftFraction" => fmi3SetShiftFraction(c, null(), 0, null(), null()),
            "fmi3EvaluateDiscreteStates" => fmi3EvaluateDiscreteStates(c),
            "fmi3UpdateDiscreteStates" => {
                let (mut a, mut b, mut d, mut e, mut f, mut t) =
                    (false, false, false, false, false, 0.0);
                fmi3UpdateDiscreteStates(c, &mut a, &mut b, &mut d, &mut e, &mut f, &mut t)
            }
            "fmi3EnterContinuousTimeMode" => fmi3EnterContinuousTimeMode(c),
            "fmi3CompletedIntegratorStep" => {
                let (mut a, mut b) = (false, false);
                fmi3CompletedIntegratorStep(c, false, &mut a, &mut b)
            }
            "fmi3SetTime" => fmi3SetTime(c, 0.0),
            "fmi3SetContinuousStates" => fmi3SetContinuousStates(c, null(), 0),
            "fmi3GetContinuousStateDerivatives" => {
                fmi3GetContinuousStateDerivatives(c, null_mut(), 0)
            }
            "fmi3GetEventIndicators" => fmi3GetEventIndicators(c, null_mut(), 0),
            "fmi3GetContinuousStates" => fmi3GetContinuousStates(c, null_mut(), 0),
            "fmi3GetNominalsOfContinuousStates" => {
                fmi3GetNominalsOfContinuousStates(c, null_mut(), 0)
            }
            "fmi3GetNumberOfEventIndicators" => fmi3GetNumberOfEventIndicators(c, &mut size),
            "fmi3GetNumberOfContinuousStates" => fmi3GetNumberOfContinuousStates(c, &mut size),
            "fmi3EnterStepMode" => fmi3EnterStepMode(c),
            "fmi3GetOutputDerivatives" => {
                fmi3GetOutputDerivatives(c, null(), 0, null(), null_mut(), 0)
            }
            "fmi3DoStep" => {
                let (mut a, mut b, mut d, mut t) = (false, false, false, 0.0);
                let now = time_of(c);
                fmi3DoStep(c, now, 0.01, false, &mut a, &mut b, &mut d, &mut t)
            }
            "fmi3ActivateModelPartition" => fmi3ActivateModelPartition(c, 0, 0.0),
            other => panic!("{other} is not a function of fmi3Functions.h this test knows"),
        }
    };
    Some(status)
}

/// The FMU's time through fmi3GetFloat64 of `time` (so DoStep gets a valid point).
fn time_of(c: fmi3Instance) -> f64 {
    let vr = trilayer_fmu::variables::time_value_reference();
    let mut t = 0.0;
    // SAFETY: one value reference, one value.
    unsafe { fmi3GetFloat64(c, &vr, 1, &mut t, 1) };
    t
}

/// A fresh instance driven into `state`.
fn in_state(state: State) -> Fmu3 {
    let f = Fmu3::new("matrix");
    match state {
        State::Instantiated => {}
        State::InitializationMode => assert_eq!(f.enter_init(None, 0.0, None), fmi3OK),
        State::StepMode => f.init(),
        State::Terminated => {
            f.init();
            assert_eq!(f.terminate(), fmi3OK);
        }
        State::StepModeAfterDiscard => {
            let vr = |n: &str| by_name(n).map(|v| v.vr).unwrap_or(0);
            assert_eq!(f.set_f64(&[vr("zeta"), vr("U")], &[0.0, 1.0]), fmi3OK);
            assert_eq!(f.set_i32(&[vr("n")], &[1]), fmi3OK);
            f.init();
            assert_eq!(f.do_step(0.0, 1e4).0, fmi3Discard, "{:?}", f.messages());
        }
    }
    f
}

#[test]
fn every_function_in_every_state_follows_the_standard_and_the_error_rule() {
    let mut checked = 0;
    for s in STATES {
        // One FMU state of an instance in `s`, and its bytes, for the state functions.
        let template = in_state(s);
        let (st, saved) = template.get_state();
        assert_eq!(st, fmi3OK);
        let (st, bytes) = template.serialize(saved);
        assert_eq!(st, fmi3OK);
        for &function in FMI3_FUNCTION_NAMES {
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
            let Some(status) = invoke(f.c, function, state, &mut b) else {
                continue;
            };
            let messages = f.messages();
            let illegal = messages.iter().any(|m| m.contains("illegal call sequence"));
            if NOT_PROVIDED.contains(&function) {
                assert_eq!(status, fmi3Error, "{function} in {s:?}");
                assert!(
                    !illegal
                        && f.last_message()
                            .starts_with(&format!("{function}: not provided: ")),
                    "{function} in {s:?}: {messages:?}"
                );
            } else {
                let allowed = deviation(function, s).unwrap_or(standard_allows(function, s));
                assert_eq!(illegal, !allowed, "{function} in {s:?}: {messages:?}");
                if !allowed {
                    assert_eq!(status, fmi3Error, "{function} in {s:?}");
                    assert_eq!(
                        f.last_message(),
                        format!("{function}: illegal call sequence (state {})", s.name())
                    );
                }
            }
            if status == fmi3Error {
                // The error rule: Terminated, where DoStep is refused and Reset recovers.
                let (st, _) = f.do_step(0.0, 0.01);
                assert_eq!(st, fmi3Error, "{function} in {s:?}");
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
    // Every function but the four that take no instance, in every state.
    assert_eq!(checked, STATES.len() * (FMI3_FUNCTION_NAMES.len() - 4));
}

/// The transcription itself, on rows that are easy to check against the standard's text.
#[test]
fn the_transcribed_table_has_the_standards_key_rows() {
    for s in STATES {
        assert_eq!(
            standard_allows("fmi3DoStep", s),
            matches!(s, State::StepMode | State::StepModeAfterDiscard)
        );
        assert!(standard_allows("fmi3Reset", s) && standard_allows("fmi3GetFMUState", s));
    }
    assert!(!standard_allows("fmi3GetFloat64", State::Instantiated));
    assert!(standard_allows("fmi3SetFloat64", State::Instantiated));
    assert!(standard_allows("fmi3GetFloat64", State::Terminated));
    assert!(!standard_allows("fmi3SetFloat64", State::Terminated));
    assert!(!standard_allows("fmi3Terminate", State::InitializationMode));
    assert!(!standard_allows(
        "fmi3EnterInitializationMode",
        State::StepMode
    ));
    assert!(is_set("fmi3SetBinary") && !is_set("fmi3SetClock") && !is_get("fmi3GetClock"));
}
