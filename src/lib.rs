//! motus: equations of motion of a particle, derived from the forces on it, simplified into
//! the scalar ODEs an engineer would write by hand, compiled and solved.
//!
//! The library API is [`Model`]: load a model file, [`derive`](Model::derive) its equations,
//! [`simulate`](Model::simulate) it with [`Settings`] into a [`Trajectory`] of named columns,
//! [`analyze`](Model::analyze) it. Every error is an [`Error`] whose `Display` keeps the
//! file, line and column of a mistake in the model. The crates of the pipeline are
//! re-exported for what the facade does not cover; the `motus` binary is [`cli`].
//! See `docs/library.md` for a walk-through and `docs/ARCHITECTURE.md` for the map.
//!
//! ```
//! use motus::{Model, Settings};
//! let model = Model::load("examples/projectile-drag.toml")?;
//! let run = model.simulate(&Settings::default().dt(0.01))?; // stops when y < 0 ([simulate])
//! let stop = run.stop.as_ref().expect("the projectile lands");
//! assert_eq!(stop.condition, "y < 0");
//! let x = run.column("x").unwrap();
//! assert!(x.windows(2).all(|w| w[1] > w[0]), "drag never reverses x'");
//! # Ok::<(), motus::Error>(())
//! ```

pub use motus_compile as compile;
pub use motus_expr as expr;
pub use motus_mechanics as mechanics;
pub use motus_model as model;
pub use motus_ode as ode;
pub use motus_simplify as simplify;

pub mod analysis;
mod derivation;
mod error;
mod pipeline;
pub(crate) mod simulation;
// Parameter sweeps of a compiled model on a pool of threads (`motus sweep`).
pub mod sweep;
mod trajectory;

pub use error::{Error, Location};
pub use motus_ode::Method;
pub use pipeline::{Analyzed, Compiled, Equations, Model, Rhs};
pub use simulation::{Form, Settings};
pub use trajectory::{Crossing, Stats, Stop, Trajectory};

pub mod cli;

/// The walk-through of `docs/library.md`, run as a doctest so that the page stays true.
#[cfg(doctest)]
#[doc = include_str!("../docs/library.md")]
pub struct LibraryWalkThrough;

/// The walk-through of `docs/sweep.md`, run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../docs/sweep.md")]
pub struct SweepWalkThrough;
