//! The outcome of an FMI call in the neutral core: a [`Status`] with the values both
//! standards give their status enums (each layer casts it at its edge, as Reference-FMUs'
//! `model.h` does), and the [`Failure`] the safe code returns, logged by the guard.

#![forbid(unsafe_code)]

use crate::interface::LogCategory;
use crate::simulation::SimError;

/// The status of a call, before it is cast to the C status of an FMI version. The five
/// values and their numbers are those of both standards (FMI 2.0's `Pending`, which this
/// FMU never returns, has no counterpart).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
#[repr(u8)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

impl Status {
    /// The log category of a message that comes with this status.
    pub fn category(self) -> LogCategory {
        match self {
            Status::Warning => LogCategory::StatusWarning,
            Status::Discard => LogCategory::StatusDiscard,
            Status::Fatal => LogCategory::StatusFatal,
            Status::Ok | Status::Error => LogCategory::StatusError,
        }
    }
}

/// A call that did not succeed: the status to return and the text to log.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    pub status: Status,
    pub message: String,
}

impl Failure {
    pub fn error(message: impl Into<String>) -> Failure {
        Failure {
            status: Status::Error,
            message: message.into(),
        }
    }
}

/// `Ok` is OK or Warning (the warning already logged); `Err` is logged by the guard,
/// prefixed with the function name.
pub type FmiResult<T = Status> = Result<T, Failure>;

/// A [`SimError`] as an FMI failure: solver trouble is a Discard, the rest an Error.
pub fn sim_failure(e: SimError) -> Failure {
    let status = match e {
        SimError::Solver { .. } => Status::Discard,
        _ => Status::Error,
    };
    Failure {
        status,
        message: e.to_string(),
    }
}
