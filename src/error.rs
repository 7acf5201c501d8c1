//! [`Error`], the one error of the library API: a model's mistake keeps its file, line and
//! column (its `Display` is the full diagnostic), so `?` in a user's `main` prints where.

use std::fmt;

/// Where a value is written in a model file (1-based line and column, in bytes).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    pub file: String,
    pub line: usize,
    pub column: usize,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}", self.file, self.line, self.column)
    }
}

/// What went wrong loading, deriving, compiling or simulating a model.
#[derive(Debug)]
pub enum Error {
    /// The model file: unreadable, malformed, or its equations cannot be derived. `Display` is
    /// the diagnostic with the file, line and column, the source line underlined and a hint.
    Model(Box<motus_model::ModelError>),
    /// A simulation setting out of its range (`rtol = 5`), an override naming nothing, a stop
    /// condition that does not read; `location` when the value is written in the file.
    Settings { message: String, location: Option<Location> },
    /// The equations do not compile (to the interpreter's tape or to native code).
    Compile(String),
    /// The solver failed (too many steps, a non-finite right-hand side, …).
    Solve(String),
    /// The analysis failed (motus-analysis's error, with the file named).
    Analysis(String),
}

impl Error {
    /// The message without the location (as the command line prints it).
    pub fn message(&self) -> String {
        match self {
            Error::Model(e) => e.report(),
            Error::Settings { message, .. }
            | Error::Compile(message)
            | Error::Solve(message)
            | Error::Analysis(message) => message.clone(),
        }
    }

    /// Where the mistake is, when it is in the model's file.
    pub fn location(&self) -> Option<Location> {
        match self {
            Error::Model(e) => {
                let (line, column) = e.line_column()?;
                Some(Location { file: e.file()?.name().to_owned(), line, column })
            }
            Error::Settings { location, .. } => location.clone(),
            Error::Compile(_) | Error::Solve(_) | Error::Analysis(_) => None,
        }
    }

    pub(crate) fn settings(message: impl Into<String>) -> Error {
        Error::Settings { message: message.into(), location: None }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            // the report starts with the message and names file:line:column below it
            Error::Model(e) => write!(f, "{}", e.report().trim_end()),
            Error::Settings { message, location: Some(at) } => write!(f, "{at}: {message}"),
            Error::Settings { message, location: None }
            | Error::Compile(message)
            | Error::Solve(message)
            | Error::Analysis(message) => {
                write!(f, "{message}")
            }
        }
    }
}

impl std::error::Error for Error {}

impl From<motus_model::ModelError> for Error {
    fn from(e: motus_model::ModelError) -> Error {
        Error::Model(Box::new(e))
    }
}
