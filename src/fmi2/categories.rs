//! The log categories of the FMU, in one place: the logger filters by them,
//! `fmi2SetDebugLogging` names them, and the packager writes `<LogCategories>` from
//! [`LOG_CATEGORIES`]. Safe code with no FFI types, so `build/` can import it.

/// A log category. The discriminant is the index into [`LOG_CATEGORIES`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    /// Messages that come with an fmi2Warning (material laws beyond their fitted range).
    StatusWarning = 0,
    /// Messages that come with an fmi2Discard (a communication step the solver could not finish).
    StatusDiscard = 1,
    /// Messages that come with an fmi2Error (illegal call, bad argument, invalid parameter).
    StatusError = 2,
    /// Messages that come with an fmi2Fatal (an internal failure caught at the C boundary).
    StatusFatal = 3,
    /// Solver statistics per communication step (debug; only with logging on).
    Solver = 4,
}

/// `(name, description)` of every category, in `<LogCategories>` order.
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

impl Category {
    pub const ALL: [Category; 5] = [
        Category::StatusWarning,
        Category::StatusDiscard,
        Category::StatusError,
        Category::StatusFatal,
        Category::Solver,
    ];

    pub fn index(self) -> usize {
        self as usize
    }

    pub fn name(self) -> &'static str {
        LOG_CATEGORIES[self.index()].0
    }

    pub fn from_name(name: &str) -> Option<Category> {
        Category::ALL.into_iter().find(|c| c.name() == name)
    }

    /// Errors and fatal errors are logged whatever the debug-logging settings say.
    pub fn always_logged(self) -> bool {
        matches!(self, Category::StatusError | Category::StatusFatal)
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn enum_and_table_agree() {
        assert_eq!(Category::ALL.len(), LOG_CATEGORIES.len());
        for (k, c) in Category::ALL.into_iter().enumerate() {
            assert_eq!(c.index(), k);
            assert_eq!(Category::from_name(c.name()), Some(c));
        }
        assert_eq!(Category::from_name("logNothing"), None);
    }
}
