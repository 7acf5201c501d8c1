//! What can be wrong with a model file, each mistake with the bytes of the file it is about,
//! rendered as a diagnostic that names the file, line and column and underlines the part.

use std::fmt;
use std::sync::Arc;

use motus_expr::{ParseError, Span, Symbol};
use motus_mechanics::{ForceError, ForceErrorKind};

/// A model file's name and text, shared (cheaply) by the model and its errors.
#[derive(Clone, PartialEq, Eq)]
pub struct SourceFile(Arc<(String, String)>);

impl SourceFile {
    pub fn new(name: &str, text: &str) -> SourceFile {
        SourceFile(Arc::new((name.to_owned(), text.to_owned())))
    }

    /// The file name, as given (used in diagnostics).
    pub fn name(&self) -> &str {
        &self.0.0
    }

    /// The file's text.
    pub fn text(&self) -> &str {
        &self.0.1
    }

    /// The 1-based line and column (in bytes, as the diagnostics count) of a byte offset.
    pub fn line_column(&self, offset: usize) -> (usize, usize) {
        let text = self.text();
        let offset = offset.min(text.len());
        let before = &text.as_bytes()[..offset];
        let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
        let line_start = before.iter().rposition(|&b| b == b'\n').map_or(0, |p| p + 1);
        (line, offset - line_start + 1)
    }
}

impl fmt::Debug for SourceFile {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "SourceFile({:?})", self.name())
    }
}

/// Why a model file does not give a model, or its model no equations of motion.
///
/// Every variant but [`Io`](ModelError::Io) carries the file and the byte span of the
/// offending part; [`ModelError::report`] renders it.
#[derive(Clone, Debug, thiserror::Error)]
pub enum ModelError {
    #[error("cannot read `{path}`: {reason}")]
    Io { path: String, reason: String },

    #[error("invalid TOML: {message}")]
    Toml { file: SourceFile, message: String, span: Span },

    /// A key or section the format does not have (or a fictitious term it does not know).
    #[error("unknown {what} `{name}` {place}")]
    UnknownKey {
        file: SourceFile,
        what: &'static str,
        name: String,
        place: String,
        span: Span,
        known: Vec<&'static str>,
    },

    #[error("`{key}` must be {expected}, but it is {found}")]
    WrongType { file: SourceFile, key: String, expected: &'static str, found: &'static str, span: Span },

    #[error("missing `{key}` {place}")]
    MissingKey { file: SourceFile, key: &'static str, place: String, span: Span, hint: String },

    #[error("`{first}` and `{second}` cannot both be given")]
    Conflict { file: SourceFile, first: &'static str, second: &'static str, first_span: Span, span: Span },

    #[error("unknown coordinate system `{name}`")]
    UnknownSystem { file: SourceFile, name: String, span: Span },

    #[error("{system} coordinates have no coordinate `{name}`")]
    NoSuchCoordinate { file: SourceFile, name: String, system: &'static str, known: Vec<String>, span: Span },

    #[error("`{key}` is only for intrinsic coordinates, not {system} ones")]
    NotForSystem { file: SourceFile, key: &'static str, system: &'static str, span: Span },

    /// `origin` naming no particle of the model.
    #[error("no particle `{name}` to measure the coordinates of `{particle}` from")]
    UnknownOrigin { file: SourceFile, name: String, particle: String, span: Span, particles: Vec<String> },

    /// Particles placed relative to each other in a circle (`cycle` from its first particle
    /// back to it); `span` is the first `origin`, `more` the others.
    #[error("the origins make a cycle: {}", cycle.join(" -> "))]
    OriginCycle { file: SourceFile, cycle: Vec<String>, span: Span, more: Vec<Span> },

    /// `origin` in a one-particle model (there is no other particle).
    #[error("`origin` in a one-particle model")]
    OriginAlone { file: SourceFile, span: Span },

    /// An origin or a relative particle without a position on `i, j, k` (intrinsic
    /// coordinates with only the curvature).
    #[error("`{particle}` has no position on i, j, k, so it cannot be {role}")]
    OriginWithoutPosition { file: SourceFile, particle: String, role: &'static str, span: Span },

    /// An expression string with a backslash escape, whose parts could not be located in the file.
    #[error("the expression in `{key}` contains an escape sequence")]
    Escape { file: SourceFile, key: String, span: Span },

    /// Syntax errors in an expression; the spans are already moved into the file.
    #[error("in `{key}`: {}", first_message(.errors))]
    Parse { file: SourceFile, key: String, errors: Vec<ParseError> },

    #[error("`{name}` is not a symbol name")]
    InvalidName { file: SourceFile, name: String, span: Span },

    #[error("unknown symbol `{name}` in {place}")]
    UnknownSymbol { file: SourceFile, name: String, place: String, span: Span, hint: String },

    /// One name for two things: a parameter and an unknown, or a declared name and a
    /// built-in one (a basis vector, a coordinate, `t`, …; then `first_span` is `None`).
    #[error("`{name}` is both {first} and {second}")]
    DuplicateName {
        file: SourceFile,
        name: String,
        first: &'static str,
        first_span: Option<Span>,
        second: &'static str,
        span: Span,
    },

    #[error("no mass: `mass` is not given and its default `m` is not a parameter")]
    NoMass { file: SourceFile, span: Span },

    #[error("`{name}` in [initial] is not a free coordinate or its rate")]
    BadInitial { file: SourceFile, name: String, span: Span, free: Vec<String> },

    /// An `[initial]` expression with no finite value at the parameter values (`sqrt(-a)`).
    #[error("the initial value of `{name}` has no finite value at the parameter values")]
    InitialValue { file: SourceFile, name: String, span: Span },

    /// A force expression with no vector value (a basis vector the system lacks, a scalar, …).
    #[error("in force `{force}`: {error}")]
    Force { file: SourceFile, force: String, error: ForceError },

    /// A `[frame]` vector expression with no vector value.
    #[error("in [frame] `{key}`: {error}")]
    Frame { file: SourceFile, key: String, error: ForceError },

    #[error("the {component} reads `0 = {residual}`: nothing balances it")]
    Inconsistent {
        file: SourceFile,
        component: String,
        residual: String,
        span: Span,
        fixed: Option<(Symbol, Span)>,
        hint: Option<String>,
    },

    #[error("`{unknown}` is not determined by the equations")]
    Underdetermined { file: SourceFile, unknown: Symbol, span: Span, hint: Option<String> },

    #[error("the equations are not linear in `{unknown}` (the {component}: {equation})")]
    NotLinear {
        file: SourceFile,
        unknown: Symbol,
        component: String,
        equation: String,
        span: Span,
        hint: Option<String>,
    },

    /// Another failure of the derivation (a moving frame for curvature-only coordinates, …).
    #[error("{message}")]
    Mechanics { file: SourceFile, message: String, span: Span, hint: Option<String> },

    /// An implicit constraint that cannot hold a motion (`[constraints]`): it names no free
    /// coordinate, its gradient vanishes at the initial state, or it depends on others there.
    #[error("constraint `{name}`: {message}")]
    Constraint {
        file: SourceFile,
        name: String,
        message: String,
        span: Span,
        label: &'static str,
        hint: String,
    },

    /// A parameter's or an output's `unit` that is not a unit.
    #[error("the unit of {what} `{name}` is not a unit: {message}")]
    BadUnit { file: SourceFile, what: &'static str, name: String, message: String, span: Span },

    /// An expression whose dimension is not what its place needs (with the parameters' units).
    #[error("wrong dimension in {place}: `{}` is {found}, but {what} is {expected}", span.text(file.text()))]
    Dimension {
        file: SourceFile,
        /// Where (`force `drag``); the term is the text at `span`.
        place: String,
        found: crate::units::Dim,
        expected: crate::units::Dim,
        what: &'static str,
        span: Span,
    },
}

/// The note under the part of a force (or frame vector) that has no vector meaning.
fn force_label(error: &ForceError) -> &'static str {
    match error.kind {
        ForceErrorKind::BasisNotInSystem { .. } => "not a basis vector of this system",
        ForceErrorKind::NotAVector => "a scalar, not a vector",
        ForceErrorKind::VectorInScalarPosition(_) => "a vector where a scalar belongs",
        ForceErrorKind::Undefined { .. } => "this is 0 here",
        _ => "here",
    }
}

fn first_message(errors: &[ParseError]) -> String {
    errors.first().map(ParseError::message).unwrap_or_default()
}

/// What a diagnostic shows: the main span and its label, further labels, the hint.
struct Parts<'a> {
    file: &'a SourceFile,
    span: Span,
    label: String,
    more: Vec<(Span, String)>,
    hint: Option<String>,
}

/// `known` as `` `a`, `b` or `c` ``.
pub(crate) fn one_of(known: &[&str]) -> String {
    let quoted: Vec<String> = known.iter().map(|k| format!("`{k}`")).collect();
    match quoted.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
    }
}

impl ModelError {
    /// The model file the error is about (none for a file that could not be read).
    pub fn file(&self) -> Option<&SourceFile> {
        use ModelError::*;
        match self {
            Io { .. } => None,
            Toml { file, .. }
            | UnknownKey { file, .. }
            | WrongType { file, .. }
            | MissingKey { file, .. }
            | Conflict { file, .. }
            | UnknownSystem { file, .. }
            | NoSuchCoordinate { file, .. }
            | NotForSystem { file, .. }
            | UnknownOrigin { file, .. }
            | OriginCycle { file, .. }
            | OriginAlone { file, .. }
            | OriginWithoutPosition { file, .. }
            | Escape { file, .. }
            | Parse { file, .. }
            | InvalidName { file, .. }
            | UnknownSymbol { file, .. }
            | DuplicateName { file, .. }
            | NoMass { file, .. }
            | BadInitial { file, .. }
            | InitialValue { file, .. }
            | Force { file, .. }
            | Frame { file, .. }
            | Inconsistent { file, .. }
            | Underdetermined { file, .. }
            | NotLinear { file, .. }
            | Mechanics { file, .. }
            | Constraint { file, .. }
            | BadUnit { file, .. }
            | Dimension { file, .. } => Some(file),
        }
    }

    /// The byte span of the file the error is mainly about.
    pub fn span(&self) -> Option<Span> {
        self.parts().map(|p| p.span)
    }

    /// The 1-based line and column of [`span`](ModelError::span)'s start.
    pub fn line_column(&self) -> Option<(usize, usize)> {
        let parts = self.parts()?;
        Some(parts.file.line_column(parts.span.start))
    }

    /// A suggestion of what to write instead, where there is one.
    pub fn hint(&self) -> Option<String> {
        match self {
            ModelError::Parse { errors, .. } => errors.first().and_then(ParseError::hint),
            _ => self.parts().and_then(|p| p.hint),
        }
    }

    fn parts(&self) -> Option<Parts<'_>> {
        use ModelError::*;
        let parts = |file, span, label: &str, hint: Option<String>| Parts {
            file,
            span,
            label: label.to_owned(),
            more: Vec::new(),
            hint,
        };
        Some(match self {
            Io { .. } => return None,
            Toml { file, span, message } => {
                let hint = if message == "duplicate key" {
                    // two `[frames.NAME]` (or two keys) with one name: TOML refuses the second
                    "a name is given twice here: each table and key once (two frames need two names)"
                } else {
                    "see the TOML syntax in docs/model-format.md"
                };
                parts(file, *span, "here", Some(hint.into()))
            }
            UnknownKey { file, what, name, span, known, .. } => {
                let hint = match motus_expr::suggest::nearest_key(name, known.iter().copied()) {
                    Some(near) => format!("did you mean `{near}`?"),
                    None => format!("expected {}", one_of(known)),
                };
                parts(file, *span, &format!("unknown {what}"), Some(hint))
            }
            WrongType { file, expected, span, .. } => parts(file, *span, &format!("expected {expected}"), None),
            MissingKey { file, span, hint, key, .. } => {
                parts(file, *span, &format!("`{key}` belongs here"), Some(hint.clone()))
            }
            Conflict { file, first, second, first_span, span } => Parts {
                file,
                span: *span,
                label: format!("`{second}` given here"),
                more: vec![(*first_span, format!("`{first}` given here"))],
                hint: Some(format!("give either `{first}` or `{second}`")),
            },
            UnknownSystem { file, name, span } => {
                let names = ["cartesian", "cylindrical", "spherical", "intrinsic"];
                let hint = match motus_expr::suggest::nearest_key(name, names) {
                    Some(near) => format!("did you mean `{near}`?"),
                    None => format!("the systems are {}", one_of(&names)),
                };
                parts(file, *span, "not a coordinate system", Some(hint))
            }
            NoSuchCoordinate { file, system, known, span, .. } => {
                let names: Vec<&str> = known.iter().map(String::as_str).collect();
                parts(
                    file,
                    *span,
                    &format!("not a {system} coordinate"),
                    Some(format!("the {system} coordinates are {}", one_of(&names))),
                )
            }
            NotForSystem { file, span, .. } => parts(
                file,
                *span,
                "not for this system",
                Some("remove it, or use `system = \"intrinsic\"`".into()),
            ),
            UnknownOrigin { file, name, span, particles, .. } => {
                let names: Vec<&str> = particles.iter().map(String::as_str).collect();
                // (one letter is one edit from every other: no guess among `A`, `B`)
                let near = (name.chars().count() > 2)
                    .then(|| motus_expr::suggest::nearest(name, particles.iter().cloned()))
                    .flatten();
                let hint = match near {
                    Some(near) => format!("did you mean `{near}`?"),
                    None => format!("`origin` names another particle of the model: {}", one_of(&names)),
                };
                parts(file, *span, "not a particle", Some(hint))
            }
            OriginCycle { file, span, more, .. } => Parts {
                file,
                span: *span,
                label: "`origin` here".into(),
                more: more.iter().map(|s| (*s, "and here".to_owned())).collect(),
                hint: Some(
                    "each particle is placed from one before it: the first of a chain has no `origin` (it is placed from the frame's origin)"
                        .into(),
                ),
            },
            OriginAlone { file, span } => parts(
                file,
                *span,
                "no other particle",
                Some("`origin` places a particle from another: declare both as `[particles.A]`, `[particles.B]` and give B `origin = \"A\"`, or remove `origin`".into()),
            ),
            OriginWithoutPosition { file, span, .. } => parts(
                file,
                *span,
                "only the curvature is known here",
                Some("give the intrinsic `path` instead of the curvature, or use another system".into()),
            ),
            Escape { file, span, .. } => parts(
                file,
                *span,
                "escape sequence in this string",
                Some("write the expression without backslash escapes".into()),
            ),
            Parse { file, errors, .. } => {
                let span = errors.first().map(|e| e.span).unwrap_or_default();
                parts(file, span, "", None)
            }
            InvalidName { file, span, .. } => parts(
                file,
                *span,
                "not a name",
                Some("names are made of ASCII letters, digits and `_`, starting with a letter, as in `m` or `k_s`".into()),
            ),
            UnknownSymbol { file, span, hint, .. } => parts(file, *span, "not declared", Some(hint.clone())),
            DuplicateName { file, name, first, first_span, second, span } => Parts {
                file,
                span: *span,
                label: format!("declared as {second} here"),
                more: first_span.iter().map(|s| (*s, format!("declared as {first} here"))).collect(),
                hint: Some(match first_span {
                    Some(_) => format!("rename one of the two `{name}`"),
                    None => format!("`{name}` is {first}: choose another name, such as `{name}_s` or `{name}{name}`"),
                }),
            },
            NoMass { file, span } => parts(
                file,
                *span,
                "no parameter `m` here",
                Some("declare the mass as a parameter `m`, or give `mass = \"…\"` at the top of the file".into()),
            ),
            BadInitial { file, span, free, .. } => parts(
                file,
                *span,
                "not a free coordinate",
                Some(if free.is_empty() {
                    "no coordinate is free, so there is nothing to start".to_owned()
                } else {
                    let names: Vec<&str> = free.iter().map(String::as_str).collect();
                    format!("initial values are for {} and their rates (`x'`)", one_of(&names))
                }),
            ),
            InitialValue { file, span, .. } => parts(
                file,
                *span,
                "no finite value here",
                Some("an initial value is an expression of the parameters with a finite value at their values".into()),
            ),
            Force { file, error, .. } => parts(file, error.span, force_label(error), error.hint()),
            Frame { file, error, .. } => parts(
                file,
                error.span,
                force_label(error),
                Some("the frame's vectors are written on its `i`, `j`, `k`, as in `Omega*k`".into()),
            ),
            Inconsistent { file, span, fixed, component, hint, .. } => Parts {
                file,
                span: *span,
                label: format!("no force or unknown reaction balances the {component}"),
                more: fixed.iter().map(|(c, s)| (*s, format!("`{c}` is fixed here"))).collect(),
                hint: hint.clone(),
            },
            Underdetermined { file, span, hint, .. } => parts(file, *span, "not determined", hint.clone()),
            NotLinear { file, span, unknown, hint, .. } => {
                parts(file, *span, &format!("`{unknown}` enters nonlinearly"), hint.clone())
            }
            Mechanics { file, span, hint, .. } => parts(file, *span, "here", hint.clone()),
            Constraint { file, span, label, hint, .. } => parts(file, *span, label, Some(hint.clone())),
            BadUnit { file, span, .. } => parts(
                file,
                *span,
                "not a unit",
                Some(format!(
                    "write a product of powers of known units, as in `m/s^2` or `N*m^2/C^2`; the units are {}",
                    crate::units::KNOWN_UNITS
                )),
            ),
            Dimension { file, span, found, expected, what, .. } => {
                let hint = if *what == "terms of one dimension" {
                    "every term of a sum must have the same dimension; check the units of the parameters in it"
                        .to_owned()
                } else {
                    format!("{what} is {expected}: check the units of the parameters in this term")
                };
                parts(file, *span, &format!("this is {found}"), Some(hint))
            }
        })
    }

    /// The error rendered as a diagnostic: the message, the file, line and column, the source
    /// line with the offending part underlined, and the hint. Plain text (no colour), stable.
    pub fn report(&self) -> String {
        use ariadne::{Config, IndexType, Label, Report, ReportKind, Source};
        if let ModelError::Parse { file, errors, .. } = self {
            return ParseError::report_all(errors, file.name(), file.text());
        }
        // the message, labels, hint and file name quote model text: hidden characters escaped
        // (one line each); the source lines are shown as they are
        use motus_expr::print::escape::visible;
        let message = visible(&self.to_string()).into_owned();
        let Some(parts) = self.parts() else { return format!("Error: {message}\n") };
        let (name, text) = (&*visible(parts.file.name()), parts.file.text());
        let range = |s: Span| clamp(s, text);
        let config = Config::default().with_color(false).with_index_type(IndexType::Byte);
        let mut report = Report::build(ReportKind::Error, (name, range(parts.span)))
            .with_config(config)
            .with_message(&message);
        // labels in the order of the file, so that ariadne shows them in one snippet
        let mut labels = vec![(parts.span, parts.label.clone())];
        labels.extend(parts.more.iter().cloned());
        labels.sort_by_key(|(s, _)| (s.start, s.end));
        for (span, label) in labels {
            report = report.with_label(Label::new((name, range(span))).with_message(visible(&label)));
        }
        if let Some(hint) = parts.hint {
            report = report.with_help(visible(&hint));
        }
        let mut out = Vec::new();
        match report.finish().write((name, Source::from(text)), &mut out) {
            Ok(()) => String::from_utf8_lossy(&out).into_owned(),
            Err(_) => {
                let (line, col) = parts.file.line_column(parts.span.start);
                format!("Error: {message}\n  at {name}:{line}:{col}\n")
            }
        }
    }
}

/// `span` made to fit `text` and to start and end on character boundaries.
fn clamp(span: Span, text: &str) -> std::ops::Range<usize> {
    let mut end = span.end.min(text.len());
    while !text.is_char_boundary(end) {
        end += 1;
    }
    let mut start = span.start.min(end);
    while !text.is_char_boundary(start) {
        start -= 1;
    }
    start..end
}
