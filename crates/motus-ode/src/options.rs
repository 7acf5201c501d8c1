//! `Method`, `Output` and `Options`: what to integrate with, over what interval, and what to record.

use std::fmt;
use std::str::FromStr;

use crate::SolveError;

/// The integration method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub enum Method {
    /// Dormand–Prince 8(5,3), 12 stages, 7th-order dense output. The default: cheapest per
    /// digit at tight tolerances on non-stiff problems.
    #[default]
    Dop853,
    /// Dormand–Prince 5(4), 7 stages, 4th-order dense output.
    Dopri5,
    /// Radau IIA of order 5 (implicit, L-stable) for stiff problems; dense output of order 3.
    Radau5,
    /// Variable-order (1 to 5) backward differentiation formulas for stiff problems.
    Bdf,
}

impl Method {
    /// Every method, in the order of their names in messages.
    pub const ALL: [Method; 4] = [Method::Dop853, Method::Dopri5, Method::Radau5, Method::Bdf];

    /// The name `FromStr` reads and `Display` writes: `dop853`, `dopri5`, `radau5`, `bdf`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Dop853 => "dop853",
            Method::Dopri5 => "dopri5",
            Method::Radau5 => "radau5",
            Method::Bdf => "bdf",
        }
    }

    /// Whether the method is implicit (uses a Jacobian, suited to stiff problems).
    pub fn is_implicit(self) -> bool {
        matches!(self, Method::Radau5 | Method::Bdf)
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = SolveError;

    /// Reads a method name, ignoring ASCII case and surrounding spaces.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Method::ALL
            .into_iter()
            .find(|m| m.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| SolveError::UnknownMethod { name: s.to_string() })
    }
}

/// Which rows the [`Solution`](crate::Solution) records.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Output {
    /// `t0`, then the end of every accepted step (the last one is `t_end` exactly).
    Steps,
    /// A uniform grid `t0 + k dt` from the dense output, ending with `t_end` exactly. When
    /// `t_end - t0` is a multiple of `dt` (to a relative 1e-9) the last interval is a full `dt`,
    /// otherwise it is shorter.
    Grid(f64),
}

/// How to integrate: method, tolerances, interval, output and limits.
///
/// Build with [`Options::new`] and struct update syntax:
///
/// ```
/// use motus_ode::{Method, Options, Output};
/// let options = Options { method: Method::Radau5, output: Output::Grid(0.1), ..Options::new(0.0, 10.0) };
/// assert_eq!(options.rtol, 1e-10);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    pub method: Method,
    /// Relative tolerance of the local error, per component: between `10 * f64::EPSILON` and 1.
    pub rtol: f64,
    /// Absolute tolerance of the local error, per component: positive.
    pub atol: f64,
    /// Initial time.
    pub t0: f64,
    /// Final time, greater than `t0` (integration runs forward only).
    pub t_end: f64,
    pub output: Output,
    /// Maximum number of step attempts (accepted and rejected).
    pub max_steps: usize,
    /// Initial step size; `None` lets the method choose: SciPy's `select_initial_step` for
    /// DOP853 and DOPRI5 (one evaluation besides `f(t0, y0)`) and for BDF, the library's
    /// estimate for Radau5.
    pub h0: Option<f64>,
    /// Largest step size; `None` for no limit. Bounding it bounds how briefly an event condition
    /// may hold and still be seen (see [`Event`](crate::Event)).
    pub max_step: Option<f64>,
}

impl Options {
    /// Dop853 on `[t0, t_end]` with `rtol = 1e-10`, `atol = 1e-12`, a row at every step and
    /// at most 100 000 step attempts.
    pub fn new(t0: f64, t_end: f64) -> Self {
        Self {
            method: Method::Dop853,
            rtol: 1e-10,
            atol: 1e-12,
            t0,
            t_end,
            output: Output::Steps,
            max_steps: 100_000,
            h0: None,
            max_step: None,
        }
    }

    /// Checks every option against its domain.
    pub(crate) fn validate(&self) -> Result<(), SolveError> {
        let invalid =
            |option, value, requirement| Err(SolveError::InvalidOption { option, value, requirement });
        if !self.t0.is_finite() {
            return invalid("t0", self.t0, "must be finite");
        }
        if !(self.t_end.is_finite() && self.t_end > self.t0) {
            return invalid("t_end", self.t_end, "must be finite and greater than t0");
        }
        if !(self.rtol > 10.0 * f64::EPSILON && self.rtol < 1.0) {
            return invalid("rtol", self.rtol, "must be between 10 * f64::EPSILON (2.2e-15) and 1");
        }
        if !(self.atol > 0.0 && self.atol.is_finite()) {
            return invalid("atol", self.atol, "must be positive and finite");
        }
        if self.max_steps == 0 {
            return Err(SolveError::ZeroMaxSteps);
        }
        if let Some(h0) = self.h0
            && !(h0 > 0.0 && h0 <= self.t_end - self.t0)
        {
            return invalid("h0", h0, "must be positive and at most t_end - t0");
        }
        if let Some(h) = self.max_step
            && (h.is_nan() || h <= 0.0)
        {
            return invalid("max_step", h, "must be positive");
        }
        if let Output::Grid(dt) = self.output {
            if !(dt > 0.0 && dt.is_finite()) {
                return invalid("dt", dt, "must be positive and finite");
            }
            if (self.t_end - self.t0) / dt > MAX_GRID_INTERVALS {
                return invalid("dt", dt, "gives more than 1e9 grid intervals over [t0, t_end]");
            }
        }
        Ok(())
    }
}

/// Bound on the rows of a grid, so that a tiny `dt` is an error rather than an allocation failure.
const MAX_GRID_INTERVALS: f64 = 1e9;

/// The uniform output grid `t0 + k dt` (`k = 0..n`) followed by `t_end`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Grid {
    t0: f64,
    dt: f64,
    /// Number of intervals: points `t0 + k dt` for `k < n`, then `t_end`.
    n: u64,
    t_end: f64,
}

impl Grid {
    pub(crate) fn new(t0: f64, t_end: f64, dt: f64) -> Self {
        let ratio = (t_end - t0) / dt;
        // A ratio within 1e-9 of an integer is that integer: 10 steps of 0.1 end at 1.0.
        let n = ((ratio * (1.0 - 1e-9)).ceil() as u64).max(1);
        Self { t0, dt, n, t_end }
    }

    /// The `k`-th grid time (`k <= n`): `t0 + k dt` for `k < n`, `t_end` for `k == n`.
    #[inline]
    pub(crate) fn time(&self, k: u64) -> f64 {
        // `k` through `i64`: the same value (any k < 2^63), one instruction where `u64 → f64`
        // takes a branch and several (once a grid row).
        if k < self.n { self.t0 + (k as i64) as f64 * self.dt } else { self.t_end }
    }

    /// Number of intervals (the index of `t_end`).
    pub(crate) fn intervals(&self) -> u64 {
        self.n
    }
}
