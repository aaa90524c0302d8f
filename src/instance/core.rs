//! What every instance has, whichever model it runs (the vibration table or a companion of the
//! plant): its name and interface, the importer's logger with the categories switched on, and
//! the call-sequence check against a function's mask of allowed states.

use super::{refuse, state_name, states, Answer, Api, LogSink, Refusal, Status, LOG_CATEGORIES};

pub struct Core {
    pub name: String,
    pub api: Api,
    logger: Option<LogSink>,
    logging_on: bool,
    categories: [bool; LOG_CATEGORIES.len()],
}

fn category_index(name: &str) -> Option<usize> {
    LOG_CATEGORIES.iter().position(|(c, _)| *c == name)
}

/// The index of category logCalls in [`LOG_CATEGORIES`].
const LOG_CALLS: usize = 3;

impl Core {
    pub fn new(name: String, api: Api, logger: Option<LogSink>, logging_on: bool) -> Self {
        Core { name, api, logger, logging_on, categories: [logging_on; LOG_CATEGORIES.len()] }
    }

    /// Are debug messages of category `index` (of [`LOG_CATEGORIES`]) switched on?
    #[inline]
    pub fn enabled(&self, index: usize) -> bool {
        self.logging_on && self.categories[index]
    }

    /// Send a message to the importer's logger: problems always, debug messages only where
    /// switched on.
    pub fn log(&self, status: Status, category: &str, message: &str) {
        let Some(sink) = &self.logger else {
            return;
        };
        let enabled = category_index(category).map(|i| self.categories[i]).unwrap_or(false);
        if status == Status::Ok && !(self.logging_on && enabled) {
            return;
        }
        sink(status, category, message);
    }

    pub fn log_call(&self, message: impl FnOnce() -> String) {
        if self.enabled(LOG_CALLS) {
            self.log(Status::Ok, "logCalls", &message());
        }
    }

    pub fn log_refusal(&self, function: &str, refusal: &Refusal) {
        let category = match refusal.status {
            Status::Discard => "logStatusDiscard",
            Status::Warning => "logStatusWarning",
            _ => "logStatusError",
        };
        self.log(refusal.status, category, &format!("{function}: {}", refusal.message));
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Answer {
        if categories.is_empty() {
            self.logging_on = on;
            self.categories = [on; LOG_CATEGORIES.len()];
            return Ok(());
        }
        let mut indices = vec![];
        for c in categories {
            match category_index(c) {
                Some(i) => indices.push(i),
                None => {
                    let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(c, _)| *c).collect();
                    return refuse(format!("unknown log category \"{c}\" (known: {})", known.join(", ")));
                }
            }
        }
        for i in indices {
            self.categories[i] = on;
        }
        if on {
            self.logging_on = true;
        }
        Ok(())
    }

    /// Is `function` (its mask of allowed states and interface) allowed in call-sequence state
    /// `state` of an instance made for Model Exchange (`model_exchange`) or Co-Simulation?
    /// Inlined into every exported function: the answer is a few bit tests; the refusal's
    /// message is built apart.
    #[inline]
    pub fn check_state(&self, state: u32, model_exchange: bool, function: &str, mask: u32) -> Answer {
        let wrong_interface =
            mask & if model_exchange { states::CO_SIMULATION_ONLY } else { states::MODEL_EXCHANGE_ONLY };
        if wrong_interface == 0 && state & mask != 0 {
            Ok(())
        } else {
            self.illegal_call(state, model_exchange, function, wrong_interface != 0)
        }
    }

    #[cold]
    #[inline(never)]
    fn illegal_call(&self, state: u32, model_exchange: bool, function: &str, wrong_interface: bool) -> Answer {
        if wrong_interface {
            let this = if model_exchange { "Model Exchange" } else { "Co-Simulation" };
            refuse(format!(
                "Illegal call sequence: {function} is not a function of the {this} interface this instance was made for"
            ))
        } else {
            refuse(format!("Illegal call sequence: {function} is not allowed in state {}", state_name(self.api, state)))
        }
    }
}
