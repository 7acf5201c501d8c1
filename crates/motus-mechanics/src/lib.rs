//! motus-mechanics: kinematics and dynamics of particles (no IO).
//!
//! - [`system`]: the four coordinate systems of (6.2)–(6.5) and their bases.
//! - [`kinematics`]: velocity and acceleration with fixed coordinates and moving frames.
//! - [`forces`]: force expressions evaluated to vectors.
//! - [`dynamics`]: Newton–Euler components and the exact solve.
//! - [`mass_matrix`]: the mass-matrix form `M q'' = f`, the reactions eliminated only.

pub mod constraints;
pub mod dynamics;
mod error;
pub mod forces;
pub mod frames;
pub mod kinematics;
pub mod mass_matrix;
pub mod quantities;
mod relative_angles;
pub mod system;
mod vector;

pub use constraints::Constraint;
pub use dynamics::{
    Component, DeriveError, Equation, EquationsOfMotion, Force, ForceAt, Particle, Problem, Reaction, RowAt,
    ScalarRow, derive, moment_of_momentum,
};
pub use forces::{ForceError, ForceErrorKind};
pub use kinematics::{
    Coordinate, Fictitious, Frame, Kinematics, Placement, kinematics, kinematics_of_particles,
};
pub use mass_matrix::{MassMatrixForm, derive_mass_matrix};
pub use system::SystemKind;
pub use vector::Vector;

/// What can go wrong in a derivation.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum MechanicsError {
    #[error(
        "a moving frame needs the relation to i, j, k: give the intrinsic path r(s), or use another system"
    )]
    FrameNeedsCartesian,
    #[error("the moment-of-momentum route needs {0}")]
    MomentOfMomentum(&'static str),
    #[error(
        "constraint `{0}` needs the particle's position on i, j, k: use cartesian, cylindrical or spherical coordinates"
    )]
    ConstraintNeedsPosition(String),
    #[error("cannot differentiate: {0}")]
    Differentiation(String),
    /// A particle placed relative to another that is not there, a cycle of origins, or an
    /// origin without a position on `i, j, k`.
    #[error("{0}")]
    Origin(String),
    /// A frame within another that cannot be composed (`frames.rs`).
    #[error("{0}")]
    Frame(String),
}
