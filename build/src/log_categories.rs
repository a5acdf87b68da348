//! The `<LogCategories>` of modelDescription.xml: the list the FMI layer logs in
//! (`trilayer_fmu::interface::LOG_CATEGORIES`, (name, description) pairs), so that the names
//! fmi2SetDebugLogging accepts and the ones the modelDescription declares are one list.

pub use trilayer_fmu::interface::LOG_CATEGORIES;
