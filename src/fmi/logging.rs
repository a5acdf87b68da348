//! What both versions' loggers share: the category filter and the [`Log`] interface the
//! guard and the instance log through. The categories themselves are an interface fact
//! ([`crate::interface::LogCategory`], `<LogCategories>`); each version's logger calls its
//! importer's callback in its own C shape and casts the [`Status`].

#![forbid(unsafe_code)]

pub use crate::interface::LogCategory as Category;

use super::status::Status;

/// A version's logger, as the neutral core uses it.
pub trait Log {
    /// Would a message of this category reach the importer?
    fn is_enabled(&self, category: Category) -> bool;
    /// Pass one message to the importer, if it has a callback and the category is on.
    fn log(&self, status: Status, category: Category, text: &str);
    /// SetDebugLogging: `Err` names an unknown category (then nothing changes).
    fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String>;
}

/// Which categories reach the importer: the filtering both FMI layers' loggers share.
///
/// Messages of `logStatusError` and `logStatusFatal` always pass; every other category
/// has an on/off flag. At instantiation the status categories `logStatusWarning` and
/// `logStatusDiscard` are on (they explain a non-OK return status, and FMPy never calls
/// SetDebugLogging), the debug categories (`logSolver`) follow `loggingOn`.
#[derive(Clone, Debug)]
pub struct Filter {
    enabled: [bool; Category::ALL.len()],
}

impl Filter {
    pub fn new(logging_on: bool) -> Filter {
        let mut enabled = [logging_on; Category::ALL.len()];
        enabled[Category::StatusWarning.index()] = true;
        enabled[Category::StatusDiscard.index()] = true;
        Filter { enabled }
    }

    pub fn passes(&self, category: Category) -> bool {
        category.always_logged() || self.enabled[category.index()]
    }

    /// SetDebugLogging: `(on, [])` sets every flag, a list only the listed ones. `Err`
    /// names an unknown category (then nothing changes).
    pub fn set(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        if categories.is_empty() {
            self.enabled = [on; Category::ALL.len()];
            return Ok(());
        }
        let mut found = Vec::with_capacity(categories.len());
        for name in categories {
            match Category::from_name(name) {
                Some(c) => found.push(c),
                None => {
                    let known: Vec<&str> = Category::ALL.iter().map(|c| c.name()).collect();
                    return Err(format!(
                        "unknown log category \"{name}\" (known: {})",
                        known.join(", ")
                    ));
                }
            }
        }
        for c in found {
            self.enabled[c.index()] = on;
        }
        Ok(())
    }
}
