//! `SolveError`: every way a solve can fail, with the time and component where it did.

use crate::Method;

/// Why [`solve`](crate::solve) (or parsing a [`Method`]) failed.
///
/// Stopping on an [`Event`](crate::Event) is not an error: it is reported in
/// [`Solution::stop`](crate::Solution::stop).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// A method name that is not one of [`Method::ALL`].
    #[error("unknown ODE method `{name}`: expected one of dop853, dopri5, radau5, bdf")]
    UnknownMethod { name: String },

    /// A numeric option outside its domain (`rtol <= 0`, `t_end <= t0`, `dt <= 0`, ...).
    #[error("invalid option `{option}` = {value}: {requirement}")]
    InvalidOption { option: &'static str, value: f64, requirement: &'static str },

    /// `max_steps` is zero.
    #[error("invalid option `max_steps` = 0: must be at least 1")]
    ZeroMaxSteps,

    /// The system has no equations.
    #[error("the system has no equations (dimension 0)")]
    EmptySystem,

    /// The initial state does not have one value per equation.
    #[error("the initial state has {found} components but the system has {expected}")]
    InitialStateLength { expected: usize, found: usize },

    /// A component of the initial state is NaN or infinite.
    #[error("component {component} of the initial state is not finite ({value})")]
    NonFiniteInitialState { component: usize, value: f64 },

    /// The right-hand side returned a NaN or infinite value that the method could not step
    /// around. `component` is the index of the first non-finite derivative (the caller maps it
    /// to an equation name); `t` is the time of that evaluation.
    #[error("the right-hand side is not finite at t = {t}: component {component} is {value}")]
    NonFiniteRhs { t: f64, component: usize, value: f64 },

    /// An accepted state has a NaN or infinite component although every derivative was finite
    /// (an overflow of the state itself).
    #[error("the state is not finite at t = {t}: component {component} is {value}")]
    NonFiniteState { t: f64, component: usize, value: f64 },

    /// The step size fell below what `t` can resolve (a singularity, a discontinuity, or a
    /// tolerance the method cannot meet).
    #[error(
        "step size underflow at t = {t}: the solution may be singular there, or the tolerances too tight"
    )]
    StepSizeUnderflow { t: f64 },

    /// `max_steps` step attempts were made before `t_end`.
    #[error("too many steps: {max_steps} steps attempted before t_end, stopped at t = {t}")]
    TooManySteps { t: f64, max_steps: usize },

    /// An explicit method detected stiffness (Hairer's test, 15 times) and gave up.
    #[error("{method} stopped at t = {t}: the problem looks stiff, use radau5 or bdf")]
    Stiff { method: Method, t: f64 },

    /// The Newton iteration matrix of an implicit method was singular, repeatedly.
    #[error("{method} stopped at t = {t}: the Newton iteration matrix is singular")]
    SingularMatrix { method: Method, t: f64 },

    /// Any other failure reported by the `differential-equations` library. Validation in
    /// motus-ode is meant to make this unreachable.
    #[error("{method} failed: {message}")]
    Library { method: Method, message: String },
}
