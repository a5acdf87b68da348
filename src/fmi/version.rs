//! What an FMI version (and interface kind) tells the neutral core about itself: its
//! call-order state machine, its logger, its spellings. One `impl Version` per layer
//! (`src/fmi2/mod.rs`, `src/fmi3/mod.rs`); the guard, the instance, the get/set rules and
//! the FMU-state envelope of this module are written once against it.

#![forbid(unsafe_code)]

use std::fmt::Debug;

use crate::variables::VarType;

use super::capabilities::Capability;
use super::logging::Log;
use super::status::Failure;

/// A state of a version's call-order state machine, with the states the neutral core
/// moves an instance between under neutral names.
pub trait Machine: Copy + Eq + Debug + 'static {
    /// After instantiation or Reset.
    const INSTANTIATED: Self;
    /// Between Enter- and ExitInitializationMode.
    const INITIALIZATION_MODE: Self;
    /// Where DoStep may be called (FMI 2.0 stepComplete, FMI 3.0 Step Mode).
    const STEPPING: Self;
    /// After a DoStep the solver could not finish (status Discard).
    const STEP_FAILED: Self;
    /// After Terminate.
    const TERMINATED: Self;
    /// After a caught panic: only FreeInstance is accepted.
    const FATAL: Self;

    /// The standard's name of the state, as used in log messages.
    fn name(self) -> &'static str;
    /// The state as the layer byte of an FMU state.
    fn to_byte(self) -> u8;
    /// The state of a layer byte (`None`: not a state).
    fn from_byte(b: u8) -> Option<Self>;
    /// May an FMU state hold this state, and must its simulation then be initialized
    /// (`Some(Some(true))`), must it not be (`Some(Some(false))`), or either (`Some(None)`)?
    /// `None`: no FMU state is taken in this state.
    fn saved_initialization(self) -> Option<Option<bool>>;

    /// Is the state one of Model Exchange only (`Some(true)`), of Co-Simulation only
    /// (`Some(false)`), or shared (`None`)? An FMU state of one kind is refused by an
    /// instance of the other.
    fn model_exchange(self) -> Option<bool> {
        None
    }

    /// Before ExitInitializationMode: parameters may still change.
    fn configuring(self) -> bool {
        self == Self::INSTANTIATED || self == Self::INITIALIZATION_MODE
    }
}

/// One FMI version, both interface kinds, as the neutral core needs it. Co-Simulation and
/// Model Exchange share one `Call` enum and one call-order table: each kind has its own
/// states after initialization, so their rows keep the kinds apart, and the instance's
/// kind (`Instance::model_exchange`) refuses the other kind's functions in the states
/// they share.
pub trait Version: Sized + 'static {
    /// The call-order state.
    type State: Machine;
    /// The functions, one variant each, as indexed by the call-order table.
    type Call: Copy + Debug;
    /// The importer's logger in this version's C shape.
    type Logger: Log;

    /// "FMI 2.0", "FMI 3.0": how messages name the version.
    const STANDARD: &'static str;
    /// The magic number of an instance handle of this version.
    const INSTANCE_MAGIC: u64;
    /// The magic number of an FMU-state handle of this version.
    const STATE_MAGIC: u64;
    /// What the identity token is called in messages ("GUID", "instantiationToken").
    const TOKEN_NAME: &'static str;
    /// The name of the FMU-state argument in messages (`FMUstate` / `FMUState`) and of its
    /// dereference.
    const STATE_ARG: (&'static str, &'static str);
    /// The function that ends Initialization Mode, named in refusals of parameters.
    const EXIT_INITIALIZATION_MODE: Self::Call;
    /// The function that tells the size of a serialized FMU state.
    const SERIALIZED_STATE_SIZE: Self::Call;
    /// Has the version the independent variable `time` as a value reference
    /// (`crate::variables::time_value_reference`)?
    const HAS_TIME: bool;

    /// The C name of a function.
    fn name(call: Self::Call) -> &'static str;
    /// The call-order table: may `call` be made in `state`?
    fn allowed(call: Self::Call, state: Self::State) -> bool;
    /// The state after a call returned Error: FMI 2.0 leaves it (the call was refused and
    /// had no effect), FMI 3.0 goes to Terminated (§2.3, not out of fatal).
    fn after_error(state: Self::State) -> Self::State;
    /// The version's name of a variable type (`Real` / `Float64`).
    fn type_name(ty: VarType) -> &'static str;
    /// A batched get/set with `n_vr` value references and `n_values` values: `Err` when
    /// the version's rule for the two lengths is broken.
    fn check_lengths(n_vr: usize, n_values: usize) -> Result<(), Failure>;
    /// The modelDescription attribute of a capability, as this version spells it.
    fn attribute(c: Capability) -> &'static str;

    /// The log text of an illegal call.
    fn illegal(call: Self::Call, state: Self::State) -> String {
        format!(
            "{}: illegal call sequence (state {})",
            Self::name(call),
            state.name()
        )
    }
}
