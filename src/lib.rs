//! motus: equations of motion of a particle, derived from the forces on it, simplified into
//! the scalar ODEs an engineer would write by hand.
//!
//! This facade re-exports the crates of the pipeline; the `motus` binary is its command line.
//! See `docs/ARCHITECTURE.md` for the map.

pub use motus_expr as expr;
pub use motus_mechanics as mechanics;
pub use motus_model as model;
pub use motus_simplify as simplify;

pub mod cli;
