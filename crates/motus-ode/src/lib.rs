//! Numerical integration of `y' = f(t, y)` for motus: adaptive explicit and stiff methods,
//! uniform output from dense output, and stop conditions located exactly.
//!
//! This crate knows nothing about symbols: a system is a dimension and a function on slices
//! ([`OdeSystem`], or a closure in [`FnSystem`]); compiled equations of motion plug in there.
//!
//! ```
//! use motus_ode::{Event, FnSystem, Options, Output, solve};
//! // A projectile y'' = -g as [y, y'], stopped when it falls below the ground.
//! let g = 9.81;
//! let projectile = FnSystem::new(2, move |_t, y: &[f64], dy: &mut [f64]| {
//!     dy[0] = y[1];
//!     dy[1] = -g;
//! });
//! let ground = Event::falling("y < 0", |_t, y| y[0]);
//! let options = Options { output: Output::Grid(0.1), ..Options::new(0.0, 10.0) };
//! let solution = solve(&projectile, &[0.0, 10.0], &options, &[ground]).unwrap();
//! let stop = solution.stop.as_ref().unwrap();
//! assert!((stop.t - 2.0 * 10.0 / g).abs() < 1e-12);
//! assert_eq!(solution.last().0, stop.t);
//! ```
//!
//! # Design
//!
//! - **The explicit methods are our own** (`explicit.rs`, coefficients in `tableau.rs`):
//!   Dormand & Prince's 8(5,3) pair with Hairer's order-7 dense output (DOP853) and their 5(4)
//!   pair with Shampine's order-4 dense output (DOPRI5), with SciPy's `solve_ivp` step-size
//!   controller and initial step (so that a solve costs no more evaluations than SciPy's at the
//!   same tolerances), every buffer allocated once per solve, the derivative at a step's end
//!   reused as the next step's first stage, and DOP853's 3 dense-output stages evaluated only
//!   for a step whose interior a row or an event needs.
//! - **The stiff methods are `differential-equations`' own** (Radau5, BDF), driven step by step
//!   through its `OrdinaryNumericalMethod` and `Interpolation` traits rather than through its
//!   `solve_ode` loop, so that this crate decides where steps end (exactly on `t_end`), what is
//!   recorded, how failures are reported, and how events are located.
//! - **Events are located here**, not by the library's `Event` solout: that one finds roots to a
//!   relative 1e-12 only, takes a single event, looks at step ends only, and, composed with
//!   uniform output, records grid points past the event before the event row. Here every event
//!   is sampled at 8 points per step and its first transition is bracketed down to adjacent
//!   floats by the Illinois method on the dense output (no extra right-hand side evaluations);
//!   see [`Event`].
//! - **Counts are ours.** Every right-hand side evaluation goes through a wrapper that counts it
//!   (the library leaves out those of finite-difference Jacobians), fills the output with NaN
//!   first, and remembers the first non-finite derivative so that a failure names the time and
//!   component ([`SolveError::NonFiniteRhs`]).
//! - **Stiff methods use finite-difference Jacobians** (forward differences, `dim + 1`
//!   evaluations each, counted in [`Stats`]).
//! - **Steps end exactly on `t_end`**: the last step is stretched by up to 1% (as in Hairer's
//!   codes) and chosen so that `t + h == t_end` in floating point.
//! - **An explicit method gives up on a stiff problem** by Hairer's test: `h λ` estimated from
//!   the last stage, every 100 accepted steps (and at every step while the estimate stays beyond
//!   the stability boundary), 15 findings without 6 in a row below it ([`SolveError::Stiff`]).
//! - **Repairs of differential-equations 0.7.0** (pinned exactly, since a fixed release would
//!   be repaired twice), each tested against closed forms in `tests/accuracy.rs`. (Its DOP853 and
//!   DOPRI5, used before this crate had its own, had wrong dense outputs: DOP853's swapped `s`
//!   and `1 - s` in the high-order part, DOPRI5's never filled its fifth coefficient.)
//!   - BDF's interpolant assumes the old step size after the difference table has been
//!     rescaled to the next one (errors ~1e-2); the table is rescaled back for the step's dense
//!     output. Its initial step estimate uses the wrong exponent (1e-17 on a stiff start, then
//!     failure); `repair.rs` supplies SciPy's.
//!   - `Y::zeros()` has no length: with `Vec<f64>` Radau5 and BDF panic. `adapter.rs` gives its
//!     own state type a thread-local length for the duration of a solve.
//! - **Non-finite derivatives** in an attempt the method rejects are stepped around (an explicit
//!   attempt stops at the first and shrinks the step by SciPy's smallest factor, 0.2); in an
//!   accepted step, in the dense output, or before a failure to proceed, they are the error,
//!   with time and component. Radau5 accepts NaN stages (its Newton test compares with NaN), so
//!   for it any NaN is fatal.
//! - **Rows are streamed**: the step loops hand each row to a [`Sink`] as soon as it is computed
//!   ([`solve_into`]; [`solve`] collects them), from one reused buffer, so memory does not grow
//!   with the number of rows, and a failed solve ([`Failure`]) leaves the rows computed before
//!   it (and its counts) with the caller.
//! - **Deterministic**: no clocks, no randomness, no threads; the same input gives the same bits.

mod adapter;
mod error;
mod event;
mod explicit;
mod options;
mod output;
mod repair;
mod solve;
mod system;
mod tableau;
mod zero;

pub use error::{Num, SolveError};
pub use event::{Direction, Event};
pub use options::{Method, Options, Output};
pub use output::Sink;
pub use solve::{Failure, Solution, Stats, StopInfo, Streamed, solve, solve_into};
pub use system::{FnSystem, OdeSystem};
