//! Why a call on a [`super::Simulation`] failed.

/// Why a call on a [`super::Simulation`] failed; an FMI layer maps it to a status
/// (`Solver` to Discard, the rest to Error) and logs its text.
#[derive(Clone, Debug, PartialEq)]
pub enum SimError {
    /// A parameter broke a rule of docs/model.md §2.
    Param {
        /// The FMI name of the parameter.
        parameter: &'static str,
        /// What went wrong.
        message: String,
    },
    /// The integrator gave up; the state is the last accepted one, at `last_successful_time`.
    Solver {
        /// What went wrong.
        message: String,
        /// Time of the last accepted state, s.
        last_successful_time: f64,
    },
    /// Serialized bytes could not be read.
    State(String),
    /// A bad argument (h <= 0, non-finite input, ...).
    Argument(String),
}

impl std::fmt::Display for SimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SimError::Param { parameter, message } => write!(f, "parameter {parameter}: {message}"),
            SimError::Solver {
                message,
                last_successful_time,
            } => {
                write!(
                    f,
                    "{message} (last successful time {last_successful_time} s)"
                )
            }
            SimError::State(m) => write!(f, "FMU state: {m}"),
            SimError::Argument(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for SimError {}
