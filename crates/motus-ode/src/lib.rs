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
//! - **The integrators are `differential-equations`' own** (DOP853, DOPRI5, Radau5, BDF), driven
//!   step by step through its `OrdinaryNumericalMethod` and `Interpolation` traits rather than
//!   through its `solve_ode` loop, so that this crate decides where steps end (exactly on `t_end`),
//!   what is recorded, how failures are reported, and how events are located.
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
//! - **Repairs of differential-equations 0.7.0** (pinned exactly, since a fixed release would
//!   be repaired twice), each tested against closed forms in `tests/accuracy.rs`:
//!   - DOP853's dense output swaps `s` and `1 - s` in its high-order part (errors 4000 times the
//!     step error between steps); `repair.rs` evaluates it at the mirrored time and adds the
//!     closed-form difference of the Hermite parts.
//!   - DOPRI5's dense output never fills its fifth coefficient (it reads the wrong row of its
//!     weights), leaving the cubic Hermite interpolant; `repair.rs` computes the coefficient from
//!     the step's stage derivatives, which the wrapper records.
//!   - BDF's interpolant assumes the old step size after the difference table has been
//!     rescaled to the next one (errors ~1e-2); the table is rescaled back for the step's dense
//!     output. Its initial step estimate uses the wrong exponent (1e-17 on a stiff start, then
//!     failure); `repair.rs` supplies SciPy's.
//!   - `Y::zeros()` has no length: with `Vec<f64>` Radau5 and BDF panic. `adapter.rs` gives its
//!     own state type a thread-local length for the duration of a solve.
//! - **Non-finite derivatives** in an attempt the method rejects are stepped around; in an
//!   accepted step, in the dense output, or before a failure to proceed, they are the error,
//!   with time and component. Radau5 accepts NaN stages (its Newton test compares with NaN), so
//!   for it any NaN is fatal.
//! - **Deterministic**: no clocks, no randomness, no threads; the same input gives the same bits.

mod adapter;
mod error;
mod event;
mod options;
mod repair;
mod solve;
mod system;

pub use error::SolveError;
pub use event::{Direction, Event};
pub use options::{Method, Options, Output};
pub use solve::{Solution, Stats, StopInfo, solve};
pub use system::{FnSystem, OdeSystem};
