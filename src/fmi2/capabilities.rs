//! What the FMI layer accepts follows the capability flags the modelDescription declares
//! (`crate::interface::CAPABILITIES`, rendered into `<CoSimulation>`): a call behind a
//! flag that is off is refused here, naming the attribute. A flag that is on needs an
//! implementation; the ones without any are asserted off at compile time.

#![forbid(unsafe_code)]

use crate::interface::CAPABILITIES;

use super::instance::{Failure, FmiResult};

const _: () = assert!(
    !CAPABILITIES.provides_directional_derivative,
    "fmi2GetDirectionalDerivative has no implementation"
);
const _: () = assert!(
    CAPABILITIES.max_output_derivative_order == 0,
    "fmi2GetRealOutputDerivatives has no implementation"
);
const _: () = assert!(
    CAPABILITIES.can_handle_variable_communication_step_size,
    "fmi2DoStep accepts every step size: it has no fixed-step check to enforce"
);

fn not_provided(attribute: &str, value: impl std::fmt::Display) -> Failure {
    Failure::error(format!(
        "not provided: the modelDescription declares {attribute}=\"{value}\""
    ))
}

/// Ok when the flag `declared` is on; otherwise the refusal naming `attribute`.
fn require(declared: bool, attribute: &str) -> Result<(), Failure> {
    if declared {
        Ok(())
    } else {
        Err(not_provided(attribute, false))
    }
}

/// fmi2GetFMUstate, fmi2SetFMUstate, fmi2FreeFMUstate.
pub fn fmu_state() -> Result<(), Failure> {
    require(
        CAPABILITIES.can_get_and_set_fmu_state,
        "canGetAndSetFMUstate",
    )
}

/// fmi2SerializedFMUstateSize, fmi2SerializeFMUstate, fmi2DeSerializeFMUstate.
pub fn serialization() -> Result<(), Failure> {
    require(CAPABILITIES.can_serialize_fmu_state, "canSerializeFMUstate")
}

/// fmi2SetRealInputDerivatives.
pub fn input_derivatives() -> Result<(), Failure> {
    require(CAPABILITIES.can_interpolate_inputs, "canInterpolateInputs")
}

/// fmi2GetDirectionalDerivative: refused (asserted off above).
pub fn directional_derivative() -> FmiResult {
    Err(not_provided("providesDirectionalDerivative", false))
}

/// fmi2GetRealOutputDerivatives: refused (order 0, asserted above).
pub fn output_derivatives() -> FmiResult {
    Err(not_provided(
        "maxOutputDerivativeOrder",
        CAPABILITIES.max_output_derivative_order,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refusals_name_the_attribute() {
        let e = directional_derivative().unwrap_err();
        assert!(
            e.message
                .contains("providesDirectionalDerivative=\"false\""),
            "{}",
            e.message
        );
        let e = output_derivatives().unwrap_err();
        assert!(
            e.message.contains("maxOutputDerivativeOrder=\"0\""),
            "{}",
            e.message
        );
        let e = require(false, "canSerializeFMUstate").unwrap_err();
        assert!(e.message.starts_with("not provided: "), "{}", e.message);
        assert!(fmu_state().is_ok() && serialization().is_ok() && input_derivatives().is_ok());
    }
}
