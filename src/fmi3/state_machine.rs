//! The FMI 3.0 Co-Simulation call-order state machine (FMI 3.0 §2.3 and §4.2) as data: one
//! const table of allowed states per function; the one check and its log text are the
//! neutral guard's (`src/fmi/guard.rs`).
//!
//! The states are the ones this FMU can be in: it has no Event Mode (`eventModeUsed` is
//! refused at instantiation), no Configuration Mode and no clocks, so Co-Simulation is
//! Instantiated → Initialization Mode → Step Mode → Terminated. `stepDiscarded` is Step Mode
//! after an fmi3DoStep that returned fmi3Discard: the step is not repeated from a state the
//! solver gave up in (fmi3DoStep refused, everything else as in Step Mode).
//!
//! The standard's rule for errors (§2.3, super state FMU State Settable): **any fmi3Error
//! puts the instance into `terminated`**, where values may still be read (for debugging),
//! the FMU state saved or restored, and fmi3Reset brings it back to `instantiated`. The
//! guard applies that rule after every call (`Fmi3::after_error`); a caught panic is
//! fmi3Fatal and leaves the instance `fatal`, usable only by fmi3FreeInstance.
//!
//! Deviations towards importers as they are (docs/importers.md):
//! `fmi3Get*` is also accepted in `instantiated` (start values, parameters and the initial
//! outputs computed from them), and `fmi3Set*` of inputs in `instantiated`, which the
//! standard allows anyway. Which *variable* may be set in which state is decided per
//! variable by the neutral rules (`src/fmi/access.rs`).
//!
//! Model Exchange (§3.2) shares Instantiated, Initialization Mode and Terminated and has
//! its own Event Mode and Continuous-Time Mode (its rows above); in the shared states the
//! functions of the other interface are refused by the instance's kind.
//!
//! Functions the FMU does not provide (Scheduled Execution, clocks,
//! configuration mode, event mode, derivatives, dependencies) are allowed in every live
//! state here so that their body can say *why* they do not apply, instead of a bare
//! "illegal call sequence"; they return fmi3Error, so the error rule applies to them too.

#![forbid(unsafe_code)]

use crate::fmi::version::Machine;

/// A state of the Co-Simulation state machine (those this FMU can reach).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum MachineState {
    /// No instance yet (before fmi3InstantiateCoSimulation).
    Start = 0,
    /// After fmi3InstantiateCoSimulation or fmi3Reset.
    Instantiated = 1,
    /// Between fmi3EnterInitializationMode and fmi3ExitInitializationMode.
    InitializationMode = 2,
    /// Step Mode: fmi3DoStep may be called.
    StepMode = 3,
    /// Step Mode after fmi3DoStep returned fmi3Discard.
    StepDiscarded = 4,
    /// After fmi3Terminate or any fmi3Error.
    Terminated = 5,
    /// After a caught panic: only fmi3FreeInstance is accepted.
    Fatal = 6,
    /// Model Exchange: after fmi3ExitInitializationMode and fmi3EnterEventMode.
    EventMode = 7,
    /// Model Exchange: between fmi3EnterContinuousTimeMode and fmi3EnterEventMode.
    ContinuousTimeMode = 8,
}

impl MachineState {
    /// Every state, in discriminant order.
    pub const ALL: [MachineState; 9] = [
        MachineState::Start,
        MachineState::Instantiated,
        MachineState::InitializationMode,
        MachineState::StepMode,
        MachineState::StepDiscarded,
        MachineState::Terminated,
        MachineState::Fatal,
        MachineState::EventMode,
        MachineState::ContinuousTimeMode,
    ];

    const fn bit(self) -> u16 {
        1 << self as u8
    }

    /// The standard's name of the state, as used in log messages.
    pub fn name(self) -> &'static str {
        match self {
            MachineState::Start => "start",
            MachineState::Instantiated => "Instantiated",
            MachineState::InitializationMode => "Initialization Mode",
            MachineState::StepMode => "Step Mode",
            MachineState::StepDiscarded => "Step Mode after a discarded step",
            MachineState::Terminated => "Terminated",
            MachineState::Fatal => "fatal",
            MachineState::EventMode => "Event Mode",
            MachineState::ContinuousTimeMode => "Continuous-Time Mode",
        }
    }

    /// For FMU-state serialization.
    pub fn to_byte(self) -> u8 {
        self as u8
    }

    /// The state of a serialized byte (`None`: not a state).
    pub fn from_byte(b: u8) -> Option<MachineState> {
        MachineState::ALL.get(b as usize).copied()
    }
}

/// Every function of fmi3Functions.h, in the header's order
/// (`crate::interface::FMI3_FUNCTION_NAMES`).
// The rows of the functions that take no instance (GetVersion, the instantiate functions,
// FreeInstance) are in the table for completeness; no export checks them.
#[allow(dead_code)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum Call {
    /// `fmi3GetVersion`.
    GetVersion,
    /// `fmi3SetDebugLogging`.
    SetDebugLogging,
    /// `fmi3InstantiateModelExchange`.
    InstantiateModelExchange,
    /// `fmi3InstantiateCoSimulation`.
    InstantiateCoSimulation,
    /// `fmi3InstantiateScheduledExecution`.
    InstantiateScheduledExecution,
    /// `fmi3FreeInstance`.
    FreeInstance,
    /// `fmi3EnterInitializationMode`.
    EnterInitializationMode,
    /// `fmi3ExitInitializationMode`.
    ExitInitializationMode,
    /// `fmi3EnterEventMode`.
    EnterEventMode,
    /// `fmi3Terminate`.
    Terminate,
    /// `fmi3Reset`.
    Reset,
    /// `fmi3GetFloat32`.
    GetFloat32,
    /// `fmi3GetFloat64`.
    GetFloat64,
    /// `fmi3GetInt8`.
    GetInt8,
    /// `fmi3GetUInt8`.
    GetUInt8,
    /// `fmi3GetInt16`.
    GetInt16,
    /// `fmi3GetUInt16`.
    GetUInt16,
    /// `fmi3GetInt32`.
    GetInt32,
    /// `fmi3GetUInt32`.
    GetUInt32,
    /// `fmi3GetInt64`.
    GetInt64,
    /// `fmi3GetUInt64`.
    GetUInt64,
    /// `fmi3GetBoolean`.
    GetBoolean,
    /// `fmi3GetString`.
    GetString,
    /// `fmi3GetBinary`.
    GetBinary,
    /// `fmi3GetClock`.
    GetClock,
    /// `fmi3SetFloat32`.
    SetFloat32,
    /// `fmi3SetFloat64`.
    SetFloat64,
    /// `fmi3SetInt8`.
    SetInt8,
    /// `fmi3SetUInt8`.
    SetUInt8,
    /// `fmi3SetInt16`.
    SetInt16,
    /// `fmi3SetUInt16`.
    SetUInt16,
    /// `fmi3SetInt32`.
    SetInt32,
    /// `fmi3SetUInt32`.
    SetUInt32,
    /// `fmi3SetInt64`.
    SetInt64,
    /// `fmi3SetUInt64`.
    SetUInt64,
    /// `fmi3SetBoolean`.
    SetBoolean,
    /// `fmi3SetString`.
    SetString,
    /// `fmi3SetBinary`.
    SetBinary,
    /// `fmi3SetClock`.
    SetClock,
    /// `fmi3GetNumberOfVariableDependencies`.
    GetNumberOfVariableDependencies,
    /// `fmi3GetVariableDependencies`.
    GetVariableDependencies,
    /// `fmi3GetFMUState`.
    GetFMUState,
    /// `fmi3SetFMUState`.
    SetFMUState,
    /// `fmi3FreeFMUState`.
    FreeFMUState,
    /// `fmi3SerializedFMUStateSize`.
    SerializedFMUStateSize,
    /// `fmi3SerializeFMUState`.
    SerializeFMUState,
    /// `fmi3DeserializeFMUState`.
    DeserializeFMUState,
    /// `fmi3GetDirectionalDerivative`.
    GetDirectionalDerivative,
    /// `fmi3GetAdjointDerivative`.
    GetAdjointDerivative,
    /// `fmi3EnterConfigurationMode`.
    EnterConfigurationMode,
    /// `fmi3ExitConfigurationMode`.
    ExitConfigurationMode,
    /// `fmi3GetIntervalDecimal`.
    GetIntervalDecimal,
    /// `fmi3GetIntervalFraction`.
    GetIntervalFraction,
    /// `fmi3GetShiftDecimal`.
    GetShiftDecimal,
    /// `fmi3GetShiftFraction`.
    GetShiftFraction,
    /// `fmi3SetIntervalDecimal`.
    SetIntervalDecimal,
    /// `fmi3SetIntervalFraction`.
    SetIntervalFraction,
    /// `fmi3SetShiftDecimal`.
    SetShiftDecimal,
    /// `fmi3SetShiftFraction`.
    SetShiftFraction,
    /// `fmi3EvaluateDiscreteStates`.
    EvaluateDiscreteStates,
    /// `fmi3UpdateDiscreteStates`.
    UpdateDiscreteStates,
    /// `fmi3EnterContinuousTimeMode`.
    EnterContinuousTimeMode,
    /// `fmi3CompletedIntegratorStep`.
    CompletedIntegratorStep,
    /// `fmi3SetTime`.
    SetTime,
    /// `fmi3SetContinuousStates`.
    SetContinuousStates,
    /// `fmi3GetContinuousStateDerivatives`.
    GetContinuousStateDerivatives,
    /// `fmi3GetEventIndicators`.
    GetEventIndicators,
    /// `fmi3GetContinuousStates`.
    GetContinuousStates,
    /// `fmi3GetNominalsOfContinuousStates`.
    GetNominalsOfContinuousStates,
    /// `fmi3GetNumberOfEventIndicators`.
    GetNumberOfEventIndicators,
    /// `fmi3GetNumberOfContinuousStates`.
    GetNumberOfContinuousStates,
    /// `fmi3EnterStepMode`.
    EnterStepMode,
    /// `fmi3GetOutputDerivatives`.
    GetOutputDerivatives,
    /// `fmi3DoStep`.
    DoStep,
    /// `fmi3ActivateModelPartition`.
    ActivateModelPartition,
}

use MachineState as S;

const fn mask(states: &[MachineState]) -> u16 {
    let mut m = 0;
    let mut k = 0;
    while k < states.len() {
        m |= states[k].bit();
        k += 1;
    }
    m
}

/// The Model Exchange states after initialization.
const ME: u16 = mask(&[S::EventMode, S::ContinuousTimeMode]);
/// Where the Model Exchange getters answer (§3.2, plus Initialization Mode).
const ME_GET: u16 = ME | mask(&[S::InitializationMode, S::Terminated]);
/// Every state in which an instance exists and is not broken.
const ALIVE: u16 = ME
    | mask(&[
        S::Instantiated,
        S::InitializationMode,
        S::StepMode,
        S::StepDiscarded,
        S::Terminated,
    ]);
const GET: u16 = ALIVE;
/// Step Mode after a discarded step is Step Mode (§4.2): inputs may be set there too.
const SET: u16 = ME
    | mask(&[
        S::Instantiated,
        S::InitializationMode,
        S::StepMode,
        S::StepDiscarded,
    ]);

impl Call {
    /// The number of rows: one per function of `FMI3_FUNCTION_NAMES`.
    pub const COUNT: usize = Call::ActivateModelPartition as usize + 1;
}

const _: () = assert!(
    Call::COUNT == crate::interface::FMI3_FUNCTION_NAMES.len(),
    "one row per function"
);

/// The allowed states of each [`Call`], indexed by `Call as usize`.
const ALLOWED: [u16; Call::COUNT] = [
    /* GetVersion */ u16::MAX,
    /* SetDebugLogging */ ALIVE,
    /* InstantiateModelExchange */ mask(&[S::Start]),
    /* InstantiateCoSimulation */ mask(&[S::Start]),
    /* InstantiateScheduledExecution */ mask(&[S::Start]),
    /* FreeInstance */ u16::MAX,
    /* EnterInitializationMode */ mask(&[S::Instantiated]),
    /* ExitInitializationMode */ mask(&[S::InitializationMode]),
    /* EnterEventMode */ ME,
    /* Terminate */ ME | mask(&[S::StepMode, S::StepDiscarded]),
    /* Reset */ ALIVE,
    /* GetFloat32 */ GET,
    /* GetFloat64 */ GET,
    /* GetInt8 */ GET,
    /* GetUInt8 */ GET,
    /* GetInt16 */ GET,
    /* GetUInt16 */ GET,
    /* GetInt32 */ GET,
    /* GetUInt32 */ GET,
    /* GetInt64 */ GET,
    /* GetUInt64 */ GET,
    /* GetBoolean */ GET,
    /* GetString */ GET,
    /* GetBinary */ GET,
    /* GetClock */ ALIVE,
    /* SetFloat32 */ SET,
    /* SetFloat64 */ SET,
    /* SetInt8 */ SET,
    /* SetUInt8 */ SET,
    /* SetInt16 */ SET,
    /* SetUInt16 */ SET,
    /* SetInt32 */ SET,
    /* SetUInt32 */ SET,
    /* SetInt64 */ SET,
    /* SetUInt64 */ SET,
    /* SetBoolean */ SET,
    /* SetString */ SET,
    /* SetBinary */ SET,
    /* SetClock */ ALIVE,
    /* GetNumberOfVariableDependencies */ ALIVE,
    /* GetVariableDependencies */ ALIVE,
    /* GetFMUState */ ALIVE,
    /* SetFMUState */ ALIVE,
    /* FreeFMUState */ ALIVE,
    /* SerializedFMUStateSize */ ALIVE,
    /* SerializeFMUState */ ALIVE,
    /* DeserializeFMUState */ ALIVE,
    /* GetDirectionalDerivative */ ALIVE,
    /* GetAdjointDerivative */ ALIVE,
    /* EnterConfigurationMode */ ALIVE,
    /* ExitConfigurationMode */ ALIVE,
    /* GetIntervalDecimal */ ALIVE,
    /* GetIntervalFraction */ ALIVE,
    /* GetShiftDecimal */ ALIVE,
    /* GetShiftFraction */ ALIVE,
    /* SetIntervalDecimal */ ALIVE,
    /* SetIntervalFraction */ ALIVE,
    /* SetShiftDecimal */ ALIVE,
    /* SetShiftFraction */ ALIVE,
    /* EvaluateDiscreteStates */ ALIVE,
    /* UpdateDiscreteStates */ mask(&[S::EventMode]),
    /* EnterContinuousTimeMode */ mask(&[S::EventMode]),
    /* CompletedIntegratorStep */ mask(&[S::ContinuousTimeMode]),
    /* SetTime */ ME,
    /* SetContinuousStates */ mask(&[S::ContinuousTimeMode]),
    /* GetContinuousStateDerivatives */ ME_GET,
    /* GetEventIndicators */ ME_GET,
    /* GetContinuousStates */ ME_GET,
    /* GetNominalsOfContinuousStates */ ME_GET,
    /* GetNumberOfEventIndicators */ ALIVE,
    /* GetNumberOfContinuousStates */ ALIVE,
    /* EnterStepMode */ ALIVE,
    /* GetOutputDerivatives */ ALIVE,
    /* DoStep */ mask(&[S::StepMode]),
    /* ActivateModelPartition */ ALIVE,
];

impl Call {
    /// The C name of the function.
    pub fn name(self) -> &'static str {
        crate::interface::FMI3_FUNCTION_NAMES[self as usize]
    }

    /// Whether the table accepts this call in `state`.
    pub fn allowed_in(self, state: MachineState) -> bool {
        ALLOWED[self as usize] & state.bit() != 0
    }
}

impl Machine for MachineState {
    const INSTANTIATED: Self = S::Instantiated;
    const INITIALIZATION_MODE: Self = S::InitializationMode;
    const STEPPING: Self = S::StepMode;
    const STEP_FAILED: Self = S::StepDiscarded;
    const TERMINATED: Self = S::Terminated;
    const FATAL: Self = S::Fatal;

    fn name(self) -> &'static str {
        MachineState::name(self)
    }

    fn to_byte(self) -> u8 {
        MachineState::to_byte(self)
    }

    fn from_byte(b: u8) -> Option<Self> {
        MachineState::from_byte(b)
    }

    /// No state is taken in start or fatal; Step Mode needs an initialized simulation, the
    /// configuring states must not have one, Terminated (reached from any state by the
    /// error rule) may be either.
    fn saved_initialization(self) -> Option<Option<bool>> {
        match self {
            S::Start | S::Fatal => None,
            S::StepMode | S::StepDiscarded => Some(Some(true)),
            S::Instantiated | S::InitializationMode => Some(Some(false)),
            S::Terminated => Some(None),
            S::EventMode | S::ContinuousTimeMode => Some(Some(true)),
        }
    }

    fn model_exchange(self) -> Option<bool> {
        match self {
            S::EventMode | S::ContinuousTimeMode => Some(true),
            S::StepMode | S::StepDiscarded => Some(false),
            _ => None,
        }
    }
}

/// The one check: `Err` holds the log text of an illegal call.
#[cfg(test)]
fn check(call: Call, state: MachineState) -> Result<(), String> {
    use crate::fmi::version::Version;
    if call.allowed_in(state) {
        Ok(())
    } else {
        Err(super::Fmi3::illegal(call, state))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_follow_the_header_order() {
        assert_eq!(Call::GetVersion.name(), "fmi3GetVersion");
        assert_eq!(
            Call::InstantiateCoSimulation.name(),
            "fmi3InstantiateCoSimulation"
        );
        assert_eq!(Call::GetFloat64.name(), "fmi3GetFloat64");
        assert_eq!(Call::DeserializeFMUState.name(), "fmi3DeserializeFMUState");
        assert_eq!(Call::DoStep.name(), "fmi3DoStep");
        assert_eq!(
            Call::ActivateModelPartition.name(),
            "fmi3ActivateModelPartition"
        );
    }

    #[test]
    fn key_rows_of_the_table() {
        for s in MachineState::ALL {
            assert_eq!(check(Call::DoStep, s).is_ok(), s == S::StepMode, "{s:?}");
            assert_eq!(MachineState::from_byte(s.to_byte()), Some(s));
            assert!(check(Call::GetVersion, s).is_ok());
        }
        assert_eq!(
            check(Call::DoStep, S::Terminated).unwrap_err(),
            "fmi3DoStep: illegal call sequence (state Terminated)"
        );
        assert!(check(Call::Reset, S::Terminated).is_ok());
        assert!(check(Call::Reset, S::Fatal).is_err());
        assert!(check(Call::SetFloat64, S::Terminated).is_err());
        assert!(check(Call::GetFloat64, S::Terminated).is_ok());
        assert!(check(Call::Terminate, S::StepDiscarded).is_ok());
        assert!(check(Call::Terminate, S::Instantiated).is_err());
        assert_eq!(MachineState::from_byte(9), None);
    }
}
