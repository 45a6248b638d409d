//! Errors. Bad input (exit code 2) names the file, the key and, where it can be found,
//! the line. A run that fails midway (exit code 1) says when and why.

use std::fmt;
use std::path::PathBuf;

/// Something wrong in the input: the case file, an override, a generated scene.
#[derive(Debug, Clone, PartialEq)]
pub struct InputError {
    /// The case file; filled in by the loader when a plugin reports the error.
    pub file: Option<PathBuf>,
    /// Key path in the case file, e.g. `grains[3].radius` or `contact.tolerance`.
    pub key: Option<String>,
    /// 1-based line in the case file.
    pub line: Option<usize>,
    pub message: String,
}

impl InputError {
    pub fn new(message: impl Into<String>) -> Self {
        InputError {
            file: None,
            key: None,
            line: None,
            message: message.into(),
        }
    }

    pub fn at(key: impl Into<String>, message: impl Into<String>) -> Self {
        InputError {
            key: Some(key.into()),
            ..InputError::new(message)
        }
    }

    pub fn in_file(mut self, file: impl Into<PathBuf>) -> Self {
        self.file.get_or_insert(file.into());
        self
    }

    pub fn on_line(mut self, line: Option<usize>) -> Self {
        if self.line.is_none() {
            self.line = line;
        }
        self
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(file) = &self.file {
            write!(f, "{}", file.display())?;
            if let Some(line) = self.line {
                write!(f, ":{line}")?;
            }
            write!(f, ": ")?;
        }
        if let Some(key) = &self.key {
            write!(f, "key `{key}`: ")?;
        }
        write!(f, "{}", self.message)
    }
}

impl std::error::Error for InputError {}

/// A run that cannot go on. What was written stays readable.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(
        "contact solve did not converge at t = {time:.6e} s (step {step}) after {retries} retries with smaller dt (last dt = {dt:.3e} s): residual {residual:.3e} m > tolerance {tolerance:.3e} m{detail}{}",
        if *more_work_may_help { format!("; raise contact.{solver}.max_iterations or lower case.dt_max") } else { String::new() }
    )]
    NotConverged {
        /// The contact solver's name, whose table holds its iteration cap.
        solver: String,
        time: f64,
        step: u64,
        retries: u32,
        dt: f64,
        residual: f64,
        tolerance: f64,
        /// "; " and the solver's account of the contacts left unsettled, or empty.
        detail: String,
        more_work_may_help: bool,
    },
    #[error("{stage}: grain {grain} has a non-finite {field} at t = {time:.6e} s (step {step})")]
    NonFinite {
        /// The stage of the step that produced it.
        stage: &'static str,
        grain: usize,
        field: &'static str,
        time: f64,
        step: u64,
    },
    #[error("{stage}: {message}")]
    Stage {
        stage: &'static str,
        message: String,
    },
    /// Input refused once the run had started (a checkpoint that cannot be resumed).
    #[error("{0}")]
    Input(InputError),
    #[error("writing {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
}

impl RunError {
    /// The error with the time of the step it stopped, where its message lacks it.
    pub fn at(self, time: f64, step: u64) -> Self {
        match self {
            RunError::Stage { stage, message } if !message.contains("t = ") => RunError::Stage {
                stage,
                message: format!("{message} (at t = {time:.6e} s, step {step})"),
            },
            other => other,
        }
    }

    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        RunError::Io {
            path: path.into(),
            source,
        }
    }
}
