//! The one error enum of the crate.

use motus_expr::Symbol;

/// Why an analysis could not be made. Things the analysis cannot *decide* (a sign without
/// parameter values, a polynomial without symbolic roots) are not errors: they are reported as
/// notes, with numbers where numbers can be had.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum AnalysisError {
    #[error("the equations of motion have no equation for the free coordinate `{0}`")]
    MissingEquation(Symbol),
    #[error("the range of `{coordinate}` is empty or not finite ({low} to {high})")]
    BadRange { coordinate: Symbol, low: String, high: String },
    #[error("`{0}` in a range is not a free coordinate")]
    RangeNotCoordinate(Symbol),
    #[error("the initial value of `{0}` is not a free coordinate or its rate")]
    InitialNotCoordinate(Symbol),
    #[error("`{0}` cannot be set: it is a coordinate, a rate or the time")]
    SetNotParameter(Symbol),
    #[error("the equations are in the mass-matrix form M*q'' = f: solve them for q'' first")]
    MassMatrixForm,
    /// A switched force (`step`, `min`, `max`, `if`): equilibria, linearisation and closed
    /// forms hold on one side of a switch only, so none is given across one.
    #[error(
        "the equation of `{coordinate}''` switches (`{call}`): equilibria, stability and closed forms do not apply across a switch; analyse each side as its own model (write the force of that side without `{func}`)"
    )]
    Switched { coordinate: Symbol, call: String, func: String },
    #[error("cannot differentiate the equations: {0}")]
    Differentiation(String),
    /// The search for equilibria of coupled coordinates (the mass-matrix form) found more
    /// candidates than an analysis linearises: each costs a linearisation of the whole system,
    /// and an n-link chain has 2^n. The search stops at one more than the limit, so that a
    /// 10-link chain's 1024 are never enumerated. (Explicit equations list the first ones,
    /// with a note.)
    #[error(
        "the search for equilibria finds more than {limit} candidates (it stopped at {stopped_at}; each is linearised, and the limit MAX_EQUILIBRIUM_CANDIDATES bounds that work): analyse a smaller model (fewer coupled angles: a chain of n links has 2^n candidates, so at most 6 links)"
    )]
    TooManyEquilibria { limit: usize, stopped_at: usize },
}
