//! The importer's logger, called the one safe way: `logger(env, name, status, category,
//! "%s", text)` with '#' doubled (FMI 2.0 §2.1.5: `#<type><vr>#` is a value-reference
//! escape, `##` a literal '#'), so no text of ours is ever read as a printf format
//! (docs/importers.md, item 10).
//!
//! Filtering (documented behaviour, FMI 2.0 leaves it to the FMU) is the neutral
//! [`Filter`] (`src/fmi/logging.rs`).

use std::ffi::CString;

use crate::fmi::args::to_c_text;
use crate::fmi::logging::{Category, Filter, Log};
use crate::fmi::status::Status;

use super::types::{
    fmi2CallbackFunctions, fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status,
};

pub struct Logger {
    callback: Option<fmi2CallbackLogger>,
    env: fmi2ComponentEnvironment,
    /// The copied instance name (the importer may free its string after instantiate).
    instance_name: CString,
    filter: Filter,
}

impl Logger {
    /// A logger for the given callbacks (`callbacks.logger` may be NULL: then nothing is
    /// logged). `instance_name` is copied.
    pub fn new(callbacks: &fmi2CallbackFunctions, instance_name: &str, logging_on: bool) -> Logger {
        Logger {
            callback: callbacks.logger,
            env: callbacks.componentEnvironment,
            instance_name: to_c_text(instance_name),
            filter: Filter::new(logging_on),
        }
    }
}

impl Log for Logger {
    fn is_enabled(&self, category: Category) -> bool {
        self.callback.is_some() && self.filter.passes(category)
    }

    fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        self.filter.set(on, categories)
    }

    fn log(&self, status: Status, category: Category, text: &str) {
        if !self.is_enabled(category) {
            return;
        }
        let Some(callback) = self.callback else {
            return;
        };
        let category = to_c_text(category.name());
        let message = to_c_text(&text.replace('#', "##"));
        // SAFETY: `callback` is the importer's logger from fmi2CallbackFunctions, which the
        // standard requires to stay valid for the life of the instance; every pointer
        // argument points to a NUL-terminated string owned by this frame or by `self`,
        // alive during the call; `env` is passed back unchanged, never dereferenced. The
        // format is "%s" with exactly one matching `const char*` vararg.
        unsafe {
            callback(
                self.env,
                self.instance_name.as_ptr(),
                fmi2Status::from(status),
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }
}
