//! The importer's `logMessage` callback of FMI 3.0: `logMessage(instanceEnvironment,
//! status, category, message)`. Not variadic (unlike FMI 2.0), so the message is passed as
//! it is, with '#' doubled (FMI 3.0 §2.3: `#<valueReference>#` references a variable, `##`
//! is a literal '#'). `instanceEnvironment` goes back unchanged with every call.
//!
//! Filtering is the neutral [`Filter`] (`src/fmi/logging.rs`), with one rule of FMI 3.0 on
//! top: with
//! `loggingOn = fmi3False` at instantiation the callback is never called, errors included,
//! until fmi3SetDebugLogging switches categories on; `fmi3SetDebugLogging(fmi3False, 0, _)`
//! silences it again.

use crate::fmi::args::to_c_text;
use crate::fmi::logging::{Category, Filter, Log};
use crate::fmi::status::Status;

use super::types::{fmi3InstanceEnvironment, fmi3LogMessageCallback, fmi3Status};

pub struct Logger {
    callback: Option<fmi3LogMessageCallback>,
    env: fmi3InstanceEnvironment,
    filter: Filter,
    silenced: bool,
}

impl Logger {
    pub fn new(
        callback: Option<fmi3LogMessageCallback>,
        env: fmi3InstanceEnvironment,
        logging_on: bool,
    ) -> Logger {
        Logger {
            callback,
            env,
            filter: Filter::new(logging_on),
            silenced: !logging_on,
        }
    }
}

impl Log for Logger {
    fn is_enabled(&self, category: Category) -> bool {
        self.callback.is_some() && !self.silenced && self.filter.passes(category)
    }

    fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        if !on && categories.is_empty() {
            self.filter.set(false, &[])?;
            self.silenced = true;
            return Ok(());
        }
        self.filter.set(on, categories)?;
        if on {
            self.silenced = false;
        }
        Ok(())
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
        // SAFETY: `callback` is the importer's logMessage, which the standard requires to
        // stay valid for the life of the instance; both strings are NUL-terminated and
        // owned by this frame, alive during the call; `env` is passed back unchanged and
        // never dereferenced.
        unsafe {
            callback(
                self.env,
                fmi3Status::from(status),
                category.as_ptr(),
                message.as_ptr(),
            )
        }
    }
}
