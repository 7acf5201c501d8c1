//! motus-mechanics: kinematics and dynamics of particles (no IO).
//!
//! - [`system`]: the four coordinate systems of (6.2)–(6.5) and their bases.
//! - [`kinematics`]: velocity and acceleration with fixed coordinates and moving frames.

pub mod kinematics;
pub mod system;
mod vector;

pub use kinematics::{Coordinate, Fictitious, Frame, Kinematics, Placement, kinematics};
pub use system::SystemKind;
pub use vector::Vector;

/// What can go wrong in a derivation.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum MechanicsError {
    #[error("a moving frame needs the relation to i, j, k: give the intrinsic path r(s), or use another system")]
    FrameNeedsCartesian,
    #[error("cannot differentiate: {0}")]
    Differentiation(String),
}
