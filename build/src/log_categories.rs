//! The `<LogCategories>` of modelDescription.xml.
//!
//! NOTE: the list belongs to `trilayer_fmu::fmi2` (the code that logs in these categories,
//! `fmi2::LOG_CATEGORIES: &[(&str, &str)]`). Until that lands this is the one place the
//! list is defined; then this module becomes a re-export of it.

/// (name, description) of every log category, in the order fmi2SetDebugLogging accepts them.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    ("logStatusWarning", "Calls that return fmi2Warning"),
    (
        "logStatusError",
        "Calls that return fmi2Error or fmi2Discard",
    ),
    ("logStatusFatal", "Calls that return fmi2Fatal"),
    (
        "logSolverStatistics",
        "Integrator statistics after every fmi2DoStep",
    ),
];
