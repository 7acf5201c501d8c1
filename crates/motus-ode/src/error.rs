//! `SolveError`: every way a solve can fail, with the time and component where it did.

use std::fmt;

use crate::Method;

/// A number in a message: its shortest round-trip digits, in exponent form when very large or
/// small (`1e-300`, never 300 decimals; `2.5`, `10`).
#[derive(Debug, Clone, Copy)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x == 0.0 || !x.is_finite() || (1e-5..1e16).contains(&x.abs()) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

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
    #[error("invalid option `{option}` = {}: {requirement}", Num(*value))]
    InvalidOption { option: &'static str, value: f64, requirement: &'static str },

    /// `max_steps` is zero.
    #[error("invalid option `max_steps` = 0: must be at least 1")]
    ZeroMaxSteps,

    /// The initial state does not have one value per equation.
    #[error("the initial state has {found} components but the system has {expected}")]
    InitialStateLength { expected: usize, found: usize },

    /// A component of the initial state is NaN or infinite.
    #[error("component {component} of the initial state is not finite ({value})")]
    NonFiniteInitialState { component: usize, value: f64 },

    /// The right-hand side returned a NaN or infinite value that the method could not step
    /// around. `component` is the index of the first non-finite derivative (the caller maps it
    /// to an equation name); `t` is the time of that evaluation.
    #[error("the right-hand side is not finite at t = {}: component {component} is {value}", Num(*t))]
    NonFiniteRhs { t: f64, component: usize, value: f64 },

    /// An accepted state has a NaN or infinite component although every derivative was finite
    /// (an overflow of the state itself).
    #[error("the state is not finite at t = {}: component {component} is {value}", Num(*t))]
    NonFiniteState { t: f64, component: usize, value: f64 },

    /// The numbers overflow: a component of the state or of its derivative is so large (or
    /// became infinite in a step attempt) that the error control cannot scale it, and the steps
    /// shrank to nothing. `value` is the offending value (the derivative's when that is larger).
    #[error(
        "the numbers overflow at t = {}: component {component} reaches {} (beyond what f64 and the error control can scale)",
        Num(*t), Num(*value)
    )]
    Overflow { t: f64, component: usize, value: f64 },

    /// The step size fell below what `t` can resolve (a singularity, a discontinuity, or a
    /// tolerance the method cannot meet).
    #[error(
        "step size underflow at t = {}: the solution may be singular there, or the tolerances too tight",
        Num(*t)
    )]
    StepSizeUnderflow { t: f64 },

    /// `max_steps` step attempts were made before `t_end`.
    #[error("too many steps: {max_steps} steps attempted before t_end, stopped at t = {}", Num(*t))]
    TooManySteps { t: f64, max_steps: usize },

    /// The [`Sink`](crate::Sink) asked to stop at the row of time `t`.
    #[error("the output stopped the solve at t = {}", Num(*t))]
    Halted { t: f64 },

    /// An explicit method detected stiffness (Hairer's test, 15 times) and gave up.
    #[error("{method} stopped at t = {}: the problem looks stiff, use radau5 or bdf", Num(*t))]
    Stiff { method: Method, t: f64 },

    /// The Newton iteration matrix of an implicit method was singular, repeatedly.
    #[error("{method} stopped at t = {}: the Newton iteration matrix is singular", Num(*t))]
    SingularMatrix { method: Method, t: f64 },

    /// Any other failure reported by the `differential-equations` library. Validation in
    /// motus-ode is meant to make this unreachable.
    #[error("{method} failed: {message}")]
    Library { method: Method, message: String },
}
