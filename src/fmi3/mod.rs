//! The FMI 3.0 Co-Simulation C ABI, in the same library as the FMI 2.0 one. Knows no
//! physics and no other FMI version: what is not FMI 3.0's — the guard, the instance and
//! its core ([`crate::simulation::Simulation`]), the get/set rules, the capabilities, the
//! FMU-state envelope, the log categories — is the neutral core's (`src/fmi/`), and this
//! layer plugs into it with [`Fmi3`], its `impl Version`.
//!
//! - [`types`]: the C types of fmi3PlatformTypes.h / fmi3FunctionTypes.h, transcribed once,
//!   and the status cast;
//! - [`exports`] (+ [`exports_other`]): the `#[no_mangle]` functions of
//!   `crate::interface::FMI3_FUNCTION_NAMES`, each checked against its `fmi3XxxTYPE` at
//!   compile time;
//! - [`boundary`]: the neutral guard with the FMI 3.0 status at its edge;
//! - [`state_machine`]: the Co-Simulation call-order table and its state names;
//! - [`instance`] and [`dispatch`] (safe): fmi3InstantiateCoSimulation's checks, the
//!   `nValues` rule, the types without variables;
//! - [`logger`]: the importer's `logMessage` (not variadic).
//!
//! # Behaviour (where it differs from the FMI 2.0 FMU, docs/importers.md)
//! - **fmi3Error ends in Terminated** (FMI 3.0 §2.3): any call that returns fmi3Error —
//!   a bad argument, an illegal call, an invalid parameter at fmi3ExitInitializationMode —
//!   leaves the instance in Terminated, from where fmi3Reset (or fmi3SetFMUState) recovers.
//!   (The FMI 2.0 FMU instead treats its Error as "refused, no effect".)
//! - **Logging** is off entirely with `loggingOn = fmi3False` (errors included), as FMI 3.0
//!   requires; fmi3SetDebugLogging switches categories on.
//! - **Inputs are held** over every step: FMI 3.0 has no input derivatives.
//! - **No events**: eventModeUsed is refused; fmi3DoStep never reports an event, an early
//!   return or a request to terminate; `lastSuccessfulTime` is `t + h` (after fmi3Discard
//!   the last time the solver reached).
//! - **Independent variable** `time` (Float64, value reference after the table's last).
//!
//! Everything else — start values, parameters, get before initialization, tolerance
//! handling, communication-point tolerance, warnings — is the FMI 2.0 FMU's behaviour.

pub mod boundary;
pub mod dispatch;
pub mod exports;
pub mod exports_other;
pub mod instance;
pub mod logger;
pub mod model_exchange;
pub mod state_machine;
pub mod types;

use crate::fmi::capabilities::Capability;
use crate::fmi::status::Failure;
use crate::fmi::version::Version;
use crate::variables::VarType;

use state_machine::{Call, MachineState};

/// The FMI 3.0 Co-Simulation interface, as the neutral core (`src/fmi/`) sees it.
pub struct Fmi3;

impl Version for Fmi3 {
    type State = MachineState;
    type Call = Call;
    type Logger = logger::Logger;

    const STANDARD: &'static str = "FMI 3.0";
    const INSTANCE_MAGIC: u64 = 0x5452_494c_4659_4d33; // "TRILFYM3"
    const STATE_MAGIC: u64 = 0x5452_494c_5354_4133; // "TRILSTA3"
    const TOKEN_NAME: &'static str = "instantiationToken";
    const STATE_ARG: (&'static str, &'static str) = ("FMUState", "*FMUState");
    const EXIT_INITIALIZATION_MODE: Call = Call::ExitInitializationMode;
    const SERIALIZED_STATE_SIZE: Call = Call::SerializedFMUStateSize;
    const HAS_TIME: bool = true;

    fn name(call: Call) -> &'static str {
        call.name()
    }

    fn allowed(call: Call, state: MachineState) -> bool {
        call.allowed_in(state)
    }

    /// §2.3: an fmi3Error in FMU State Settable leads to Terminated (not out of fatal).
    fn after_error(state: MachineState) -> MachineState {
        if state == MachineState::Fatal {
            state
        } else {
            MachineState::Terminated
        }
    }

    fn type_name(ty: VarType) -> &'static str {
        ty.fmi3_name()
    }

    fn check_lengths(n_vr: usize, n_values: usize) -> Result<(), Failure> {
        dispatch::check_n_values(n_vr, n_values)
    }

    fn attribute(c: Capability) -> &'static str {
        match c {
            Capability::FmuState => "canGetAndSetFMUState",
            Capability::Serialization => "canSerializeFMUState",
            Capability::InputDerivatives => "canInterpolateInputs",
            Capability::DirectionalDerivative => "providesDirectionalDerivatives",
            Capability::OutputDerivatives => "maxOutputDerivativeOrder",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi::capabilities::require;

    #[test]
    fn the_version_has_a_state_magic_and_names_its_capabilities() {
        assert!(crate::interface::FMU_STATE_MAGICS
            .iter()
            .any(|(standard, _)| *standard == Fmi3::STANDARD));
        assert!(require::<Fmi3>(Capability::FmuState).is_ok());
        assert!(require::<Fmi3>(Capability::DirectionalDerivative).is_ok());
        let e = require::<Fmi3>(Capability::OutputDerivatives).unwrap_err();
        assert_eq!(
            e.message,
            format!(
                "not provided: the modelDescription declares {}=\"0\"",
                Fmi3::attribute(Capability::OutputDerivatives)
            )
        );
    }
}
