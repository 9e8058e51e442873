//! The one error type of the core. Every message says what is wrong and what to change, and
//! every error that concerns a field of the design file carries that field's path as data
//! ([`Error::field_name`]), with the cable or actuator it is about where there is one
//! ([`Error::cable`], [`Error::actuator`]), so that a page can mark the input without reading
//! the message.

use thiserror::Error;

/// Everything that can be wrong with a design or a request made of it.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Error {
    /// The text is not JSON, or a field has the wrong type or name.
    #[error("{message}")]
    Parse {
        /// Path of the field the parser stopped at (e.g. `cables[1].base[0]`), when it stopped
        /// inside one.
        field: Option<String>,
        /// The whole message (it names the field too).
        message: String,
    },
    /// A named field holds a value the model cannot use.
    #[error("{field}: {message}")]
    Field {
        /// Path of the field, e.g. `cables[2].base[0]` or `transmission[1]`.
        field: String,
        /// What is wrong and what to change.
        message: String,
        /// The cable (from 0) the problem is about, when the field alone does not say it
        /// (e.g. a column of C with no 1: field `transmission`, cable 3).
        cable: Option<usize>,
        /// The actuator (from 0) the problem is about.
        actuator: Option<usize>,
    },
    /// A pose at which the requested quantity does not exist.
    #[error("{0}")]
    Pose(String),
    /// A bad command-line or link argument.
    #[error("{0}")]
    Usage(String),
    /// A fault of the program, not of its input (a band from a worker that does not fit the
    /// grid, a drawing backend that fails, an edit of a field the page should not send): the
    /// message says so and asks for a report; it never tells the user to change their input.
    /// The command line exits with [`Error::INTERNAL_STATUS`] for it.
    #[error("internal fault of cdpr (a bug, not a mistake in the input; please report it): {0}")]
    Internal(String),
    /// An edit that is not a valid design yet: every problem found, the first one first.
    #[error("{}", invalid_message(.0))]
    Invalid(Vec<Error>),
}

fn invalid_message(problems: &[Error]) -> String {
    let mut msg = match problems.first() {
        Some(p) => p.to_string(),
        None => "the design is not valid".into(),
    };
    if problems.len() > 1 {
        msg.push_str(&format!(" (and {} more)", problems.len() - 1));
    }
    msg
}

impl Error {
    /// The command line's exit status for an [`Error::Internal`] (`EX_SOFTWARE` of BSD's
    /// sysexits.h), apart from 2 (bad input) and 1 (the output could not be written).
    pub const INTERNAL_STATUS: i32 = 70;

    /// An internal fault: `what` says what went wrong inside the program.
    pub fn internal(what: impl Into<String>) -> Self {
        Error::Internal(what.into())
    }

    /// Whether this is a fault of the program ([`Error::Internal`]) rather than of its input.
    pub fn is_internal(&self) -> bool {
        match self {
            Error::Internal(_) => true,
            Error::Invalid(list) => list.iter().any(Error::is_internal),
            _ => false,
        }
    }

    /// An error about one field of the design file.
    pub fn field(field: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Field {
            field: field.into(),
            message: message.into(),
            cable: None,
            actuator: None,
        }
    }

    /// A parse error that names no field (e.g. text that is not JSON).
    pub fn parse(message: impl Into<String>) -> Self {
        Error::Parse {
            field: None,
            message: message.into(),
        }
    }

    /// A parse error inside the field at `path`; `message` is the whole message.
    pub fn parse_at(path: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Parse {
            field: Some(path.into()),
            message: message.into(),
        }
    }

    /// The same error, about cable `j` (from 0).
    pub fn with_cable(mut self, j: usize) -> Self {
        if let Error::Field { cable, .. } = &mut self {
            *cable = Some(j);
        }
        self
    }

    /// The same error, about actuator `i` (from 0).
    pub fn with_actuator(mut self, i: usize) -> Self {
        if let Error::Field { actuator, .. } = &mut self {
            *actuator = Some(i);
        }
        self
    }

    /// The field an error names, when it names one (the first problem's for
    /// [`Error::Invalid`]).
    pub fn field_name(&self) -> Option<&str> {
        match self {
            Error::Field { field, .. } => Some(field),
            Error::Parse { field, .. } => field.as_deref(),
            Error::Invalid(list) => list.first().and_then(Error::field_name),
            _ => None,
        }
    }

    /// The cable (from 0) an error is about, when it says one as data.
    pub fn cable(&self) -> Option<usize> {
        match self {
            Error::Field { cable, .. } => *cable,
            Error::Invalid(list) => list.first().and_then(Error::cable),
            _ => None,
        }
    }

    /// The actuator (from 0) an error is about, when it says one as data.
    pub fn actuator(&self) -> Option<usize> {
        match self {
            Error::Field { actuator, .. } => *actuator,
            Error::Invalid(list) => list.first().and_then(Error::actuator),
            _ => None,
        }
    }

    /// What is wrong, without the field's path in front (the whole message for an error that
    /// names no field in its own right).
    pub fn detail(&self) -> String {
        match self {
            Error::Field { message, .. } => message.clone(),
            other => other.to_string(),
        }
    }

    /// The problems an error stands for: itself, or every problem of [`Error::Invalid`].
    pub fn problems(&self) -> &[Error] {
        match self {
            Error::Invalid(list) => list,
            other => std::slice::from_ref(other),
        }
    }
}

/// Short for `Result<T, cdpr::Error>`.
pub type Result<T> = std::result::Result<T, Error>;
