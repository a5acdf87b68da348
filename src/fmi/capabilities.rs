//! What both FMI layers accept follows the capability flags the modelDescription declares
//! (`crate::interface::CAPABILITIES`, rendered into `<CoSimulation>` of both files): a
//! call behind a flag that is off is refused here, naming the attribute in the version's
//! spelling. A flag that is on needs an implementation; the ones without any are asserted
//! off at compile time.

#![forbid(unsafe_code)]

use crate::interface::CAPABILITIES;

use super::status::{Failure, FmiResult};
use super::version::Version;

const _: () = assert!(
    CAPABILITIES.max_output_derivative_order == 0,
    "the output-derivative functions have no implementation"
);
const _: () = assert!(
    CAPABILITIES.can_handle_variable_communication_step_size,
    "DoStep accepts every step size: it has no fixed-step check to enforce"
);

/// A capability a call needs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Capability {
    /// Get, set and free an FMU state.
    FmuState,
    /// Serialize, deserialize an FMU state, tell its size.
    Serialization,
    /// Input derivatives (FMI 2.0 SetRealInputDerivatives).
    InputDerivatives,
    /// GetDirectionalDerivative.
    DirectionalDerivative,
    /// Output derivatives (order 1 and up).
    OutputDerivatives,
}

impl Capability {
    /// The declared value: a flag, or the highest output-derivative order.
    fn declared(self) -> (bool, String) {
        let flag = |b: bool| (b, b.to_string());
        match self {
            Capability::FmuState => flag(CAPABILITIES.can_get_and_set_fmu_state),
            Capability::Serialization => flag(CAPABILITIES.can_serialize_fmu_state),
            Capability::InputDerivatives => flag(CAPABILITIES.can_interpolate_inputs),
            Capability::DirectionalDerivative => flag(CAPABILITIES.provides_directional_derivative),
            Capability::OutputDerivatives => {
                let order = CAPABILITIES.max_output_derivative_order;
                (order > 0, order.to_string())
            }
        }
    }
}

/// Ok when the modelDescription declares `c`; otherwise the refusal naming the attribute.
pub fn require<V: Version>(c: Capability) -> Result<(), Failure> {
    match c.declared() {
        (true, _) => Ok(()),
        (false, value) => Err(Failure::error(format!(
            "not provided: the modelDescription declares {}=\"{value}\"",
            V::attribute(c)
        ))),
    }
}

/// The whole answer of a function that only a declared capability would implement.
pub fn refuse<V: Version>(c: Capability) -> FmiResult {
    require::<V>(c)?;
    Err(Failure::error(format!(
        "internal: {} is declared but not implemented",
        V::attribute(c)
    )))
}
