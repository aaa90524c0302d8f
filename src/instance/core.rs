//! What every instance has, whichever model it runs: its name, the standard it was made through
//! (as a [`Dialect`]: the names its messages use), the importer's logger with the categories
//! switched on, and the call-sequence check against a function's mask of allowed states.

use super::{refuse, states, Answer, LogSink, Status};

/// The log categories, in the order the descriptions list them.
pub mod category {
    pub const STATUS_ERROR: usize = 0;
    pub const STATUS_WARNING: usize = 1;
    pub const STATUS_DISCARD: usize = 2;
    pub const CALLS: usize = 3;
    pub const SOLVER: usize = 4;
    pub const STEPPER_SWITCH: usize = 5;
}

/// Log categories offered in the modelDescription.xml, by [`category`] index.
pub const LOG_CATEGORIES: [(&str, &str); 6] = [
    ("logStatusError", "Calls that return Error or Fatal"),
    ("logStatusWarning", "Warnings: calls that return Warning, and importer mistakes the FMU tolerates"),
    ("logStatusDiscard", "Calls that return Discard (a step the stepper cannot complete)"),
    ("logCalls", "Every call into the FMU, with its arguments"),
    ("logSolver", "Work of the stepper in each communication step"),
    (
        "logStepperSwitch",
        "solver_method auto: each hand-over between DOP853 and Rodas5P, with the time and the |h lambda| that decided it",
    ),
];

/// What the core's messages and lookups take from the standard an instance was made through:
/// its names and the variables it lists. Each C boundary defines its own (`fmi2::DIALECT`,
/// `fmi3::DIALECT`); the core reads them and decides nothing by the standard.
pub struct Dialect {
    /// The functions' prefix: "fmi2".
    pub prefix: &'static str,
    /// The function that sets the experiment's tolerance, for logSolver.
    pub experiment_function: &'static str,
    /// The name of a call-sequence state.
    pub state_name: fn(u32) -> &'static str,
    /// The standard lists the independent variable `time` (FMI 3.0.2 section 2.4.7.4).
    pub time_is_a_variable: bool,
    /// The importer may set continuous states with the Real setter in Event and
    /// Continuous-Time Mode (FMI 3.0.2 sections 3.2.1 and 2.3.6).
    pub setter_sets_states: bool,
    /// The getters and setters are typed finer than Real, Integer and Boolean (FMI 3.0's Int32
    /// and UInt64): a variable must have the getter's own type.
    pub typed_accessors: bool,
    /// The type name of a variable in messages and in typed lookups (FMI 2.0 "Real", FMI 3.0
    /// "Float64").
    pub type_name: fn(&crate::contract::variables::Variable) -> &'static str,
    /// The name of a lookup's type when the getter does not say it: Real, Integer or Boolean.
    pub generic_type_name: fn(crate::contract::variables::VarType) -> &'static str,
}

impl Dialect {
    /// The standard's name of function `name` (without prefix).
    pub fn call(&self, name: &str) -> String {
        format!("{}{name}", self.prefix)
    }
}

pub struct Core {
    pub name: String,
    pub dialect: &'static Dialect,
    logger: Option<LogSink>,
    logging_on: bool,
    categories: [bool; LOG_CATEGORIES.len()],
}

fn category_index(name: &str) -> Option<usize> {
    LOG_CATEGORIES.iter().position(|(c, _)| *c == name)
}

impl Core {
    pub fn new(name: String, dialect: &'static Dialect, logger: Option<LogSink>, logging_on: bool) -> Self {
        Core { name, dialect, logger, logging_on, categories: [logging_on; LOG_CATEGORIES.len()] }
    }

    /// Are debug messages of category `index` (a [`category`]) switched on?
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

    /// A debug message of category `index` (a [`category`]), built only where it is switched on.
    pub fn debug(&self, index: usize, message: impl FnOnce() -> String) {
        if self.enabled(index) {
            self.log(Status::Ok, LOG_CATEGORIES[index].0, &message());
        }
    }

    pub fn log_call(&self, message: impl FnOnce() -> String) {
        self.debug(category::CALLS, message);
    }

    /// A call's answer other than Ok, with its reason, in the category of its status.
    pub fn log_status(&self, function: &str, status: Status, message: &str) {
        let category = match status {
            Status::Discard => category::STATUS_DISCARD,
            Status::Warning => category::STATUS_WARNING,
            _ => category::STATUS_ERROR,
        };
        self.log(status, LOG_CATEGORIES[category].0, &format!("{function}: {message}"));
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
            refuse(format!(
                "Illegal call sequence: {function} is not allowed in state {}",
                (self.dialect.state_name)(state)
            ))
        }
    }
}
