//! The `<LogCategories>` of modelDescription.xml.
//!
//! NOTE: the list belongs to the FMI layer (`trilayer_fmu::fmi2::LOG_CATEGORIES`, on branch
//! `fmi`), which logs in these categories. Until it lands in main this is a copy of it,
//! word for word, so that modelDescription.xml does not change when this module becomes
//! `pub use trilayer_fmu::fmi2::LOG_CATEGORIES;`.

/// (name, description) of every category, in `<LogCategories>` order.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logStatusWarning",
        "Warnings: a material law evaluated beyond its characterized range (once per law and run)",
    ),
    (
        "logStatusDiscard",
        "Communication steps the solver could not complete (fmi2Discard), with the last successful time",
    ),
    (
        "logStatusError",
        "Errors: illegal call sequences, bad arguments, invalid parameters (always logged)",
    ),
    (
        "logStatusFatal",
        "Fatal errors: internal failures caught at the C boundary (always logged)",
    ),
    ("logSolver", "Solver statistics per communication step"),
];
