//! The FMU's interface facts beside its variables ([`crate::variables`], which also holds
//! each output's feed-through and initial-value dependencies): the model identifier and
//! version, the Co-Simulation capabilities, and the default experiment with the drive that
//! makes it one.
//!
//! Each fact is written here once. The FMI layer decides from [`CAPABILITIES`] what it
//! refuses (`src/fmi2/capabilities.rs`); `fmu-build` renders everything into
//! modelDescription.xml and examples/trilayer_sweep/default_experiment.json (the Python
//! side reads that file); the benches and tests drive the model with [`DEFAULT_EXPERIMENT`].

#![forbid(unsafe_code)]

/// The FMI model identifier: the name of the shared library and of the .fmu.
pub const MODEL_IDENTIFIER: &str = "TrilayerActuator";

/// The FMU's version (modelDescription `version`, part of the GUID): the crate's.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// modelDescription `author`: the crate's authors.
pub const AUTHOR: &str = env!("CARGO_PKG_AUTHORS");

/// The crate's license (documentation/index.html of the FMU).
pub const LICENSE: &str = env!("CARGO_PKG_LICENSE");

/// modelDescription `description`.
pub const DESCRIPTION: &str = "Ultrathin PEDOT/NBR-PEO/PEDOT conducting-polymer trilayer \
actuator (after Nguyen et al.): an RC transmission line coupled to a rigid-finite-element \
beam. Voltage in; current, tip angle, beam shape and the energy budget out.";

/// The `<CoSimulation>` capability flags (FMI 2.0 §4.3.1), under their FMI names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Capabilities {
    /// fmi2DoStep accepts any step size (the adaptive integrator runs inside each step).
    pub can_handle_variable_communication_step_size: bool,
    /// fmi2SetRealInputDerivatives of order 1: the input ramps linearly over the next step.
    pub can_interpolate_inputs: bool,
    /// Highest order fmi2GetRealOutputDerivatives answers (0: it refuses every call).
    pub max_output_derivative_order: u32,
    /// fmi2GetFMUstate, fmi2SetFMUstate, fmi2FreeFMUstate.
    pub can_get_and_set_fmu_state: bool,
    /// fmi2SerializedFMUstateSize, fmi2SerializeFMUstate, fmi2DeSerializeFMUstate.
    pub can_serialize_fmu_state: bool,
    /// The FMU never calls the importer's allocateMemory/freeMemory.
    pub can_not_use_memory_management_functions: bool,
    /// fmi2GetDirectionalDerivative.
    pub provides_directional_derivative: bool,
}

/// What this FMU can do. The FMI layer refuses every call a `false` (or an order of 0)
/// here stands for, naming the attribute; a `true` without an implementation behind it
/// does not compile (`src/fmi2/capabilities.rs`).
pub const CAPABILITIES: Capabilities = Capabilities {
    can_handle_variable_communication_step_size: true,
    can_interpolate_inputs: true,
    max_output_derivative_order: 0,
    can_get_and_set_fmu_state: true,
    can_serialize_fmu_state: true,
    can_not_use_memory_management_functions: true,
    provides_directional_derivative: false,
};

/// The square-wave drive of the input `U`: `+amplitude` in the first half period, then
/// `-amplitude`, and so on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SquareWave {
    /// V.
    pub amplitude: f64,
    /// Hz.
    pub frequency: f64,
}

impl SquareWave {
    /// Half the period, s: the time between two switches.
    pub fn half_period(&self) -> f64 {
        0.5 / self.frequency
    }

    /// The value at `t` seconds after the start. At a switch (within 1e-9 half periods) it
    /// is the value after the switch, whatever the last bits of `t` are: `k·h` on a
    /// communication grid lands on either side of `5.0`.
    pub fn at(&self, t: f64) -> f64 {
        let phase = (t / self.half_period() + 1e-9).floor() as i64;
        if phase.rem_euclid(2) == 0 {
            self.amplitude
        } else {
            -self.amplitude
        }
    }
}

/// `<DefaultExperiment>` plus the drive that makes it an experiment (the tip force is 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    /// s.
    pub start_time: f64,
    /// s.
    pub stop_time: f64,
    /// Communication (= output) interval, s.
    pub step_size: f64,
    /// Relative tolerance of the integrator.
    pub tolerance: f64,
    /// The voltage `U`.
    pub drive: SquareWave,
}

/// The paper's experiment: a ±1.1 V square wave at 0.1 Hz starting at +1.1 V, 0 to 20 s,
/// communication interval 0.01 s, tolerance 1e-6.
pub const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment {
    start_time: 0.0,
    stop_time: 20.0,
    step_size: 0.01,
    tolerance: 1e-6,
    drive: SquareWave {
        amplitude: 1.1,
        frequency: 0.1,
    },
};

impl DefaultExperiment {
    /// The drive at time `t` (not relative to the start).
    pub fn u_at(&self, t: f64) -> f64 {
        self.drive.at(t - self.start_time)
    }
}

// ---- The facts of the two C ABIs that the packager and importers need -----------------
// The FMI layers themselves are private: an importer reaches them through the exported C
// symbols only.

/// The `<LogCategories>`: `(name, description)` in declaration order (both FMI versions).
pub use crate::fmi2::categories::LOG_CATEGORIES;
/// The 34 C functions of an FMI 2.0 Co-Simulation FMU, all exported by this library.
pub use crate::fmi2::types::FMI2_CS_FUNCTION_NAMES;
/// The FMI 3.0 value reference of the independent variable `time` (after the table's last).
pub use crate::fmi3::dispatch::time_value_reference;
/// The FMI 3.0 type name (`Float64`, `Int32`, `Boolean`) of a variable type.
pub use crate::fmi3::dispatch::type_name as fmi3_type_name;
/// The FMI 3.0 `instantiationToken` (the FMI 2.0 GUID, [`crate::variables::guid`]).
pub use crate::fmi3::instance::instantiation_token;
/// The FMI 3.0 Co-Simulation call-order table this FMU enforces: a call is accepted in a
/// state if and only if [`Fmi3Call::allowed_in`] says so; otherwise it is refused with
/// fmi3Error (illegal call sequence).
pub use crate::fmi3::state_machine::{Call as Fmi3Call, MachineState as Fmi3State};
/// The 75 C functions of fmi3Functions.h, all exported by this library.
pub use crate::fmi3::types::FMI3_FUNCTION_NAMES;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_square_wave_switches_on_the_half_periods() {
        let e = DEFAULT_EXPERIMENT;
        assert_eq!(e.drive.half_period(), 5.0);
        for (t, u) in [
            (0.0, 1.1),
            (4.99, 1.1),
            (5.0, -1.1),
            (9.99, -1.1),
            (10.0, 1.1),
        ] {
            assert_eq!(e.u_at(t), u, "t = {t}");
        }
        // 500·0.01 is 5.000000000000001 and 0.01·500 rounds either way: both switch.
        assert_eq!(e.u_at(500.0 * 0.01), -1.1);
        assert_eq!(e.u_at(4.999_999_999_999_999), -1.1);
        assert_eq!(
            e.u_at(-1e-3),
            -1.1,
            "before the start: the half period before"
        );
    }

    #[test]
    fn the_version_is_the_crates() {
        assert_eq!(VERSION.split('.').count(), 3);
        assert!(!AUTHOR.is_empty() && !LICENSE.is_empty());
    }
}
