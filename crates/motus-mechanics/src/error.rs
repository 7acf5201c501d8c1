//! [`DeriveError`]: why a derivation failed, with where as indices into the [`Problem`]
//! (particle, basis vector, constraint, force), so that a model reader maps it to the place in
//! its file without reading the message.
//!
//! [`Problem`]: crate::Problem

use std::fmt;

use motus_expr::Symbol;

use crate::MechanicsError;
use crate::forces::ForceError;

/// Which scalar equation (row of the solve) of a derivation, as indices into the [`Problem`](crate::Problem).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScalarRow {
    /// Newton–Euler's component of particle `particle` (index in `Problem::particles`) on
    /// basis vector `basis` (index in its system's `basis_names()`: the coordinate's index
    /// too, as coordinate `j` is along basis vector `j`).
    Component { particle: usize, basis: usize },
    /// The moment of momentum of particle `particle` about the origin, on axis `axis`
    /// (0, 1, 2: `i`, `j`, `k`).
    Moment { particle: usize, axis: usize },
    /// The row `phi'' = 0` of implicit constraint `constraint` (index in
    /// `Problem::constraints`).
    Constraint { constraint: usize },
}

/// A scalar equation's place ([`ScalarRow`]) and the names the message gives it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RowAt {
    pub row: ScalarRow,
    /// The particle's name (`constraint NAME` for a constraint's row).
    pub particle: String,
    /// The basis vector's name (`e_r`, `k`; `phi''` for a constraint's row).
    pub basis: &'static str,
}

impl fmt::Display for RowAt {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.row {
            ScalarRow::Constraint { .. } => write!(
                f,
                "second time derivative of constraint `{}`",
                self.particle.trim_start_matches("constraint ")
            ),
            _ => write!(f, "`{}` component of particle `{}`", self.basis, self.particle),
        }
    }
}

/// A force's place: indices in `Problem::particles` and that particle's `forces`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ForceAt {
    pub particle: usize,
    pub force: usize,
}

/// Why a derivation failed.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum DeriveError {
    #[error(transparent)]
    Mechanics(#[from] MechanicsError),
    /// `at` is where; `names`, the particle's and the force's, for the message only (boxed:
    /// the error stays small).
    #[error("in force `{}` of particle `{}`: {error}", names.1, names.0)]
    Force { at: ForceAt, names: Box<(String, String)>, error: ForceError },
    #[error("the equations are not linear in `{unknown}` (the {at}: {equation})")]
    NotLinear { unknown: Symbol, at: RowAt, equation: String },
    #[error("the {at} reads `0 = {residual}`: nothing balances it")]
    Inconsistent { at: RowAt, residual: String },
    #[error("`{unknown}` is not determined by the equations")]
    Underdetermined { unknown: Symbol },
}

impl DeriveError {
    /// A hint for the user.
    pub fn hint(&self) -> Option<String> {
        match self {
            DeriveError::Inconsistent { .. } => Some(
                "free a coordinate along this direction, or add an unknown reaction that acts along it"
                    .into(),
            ),
            // an acceleration: the mass matrix is singular (mass_matrix/rank.rs)
            DeriveError::Underdetermined { unknown } if unknown.order() == 2 => Some(format!(
                "the mass matrix is singular: `{}` moves no mass that the coordinates before it do not (a redundant coordinate); fix it, or give the particle it moves a mass",
                unknown.base()
            )),
            DeriveError::Underdetermined { .. } => {
                Some("an unknown reaction must act along a direction whose coordinate is fixed".into())
            }
            DeriveError::NotLinear { .. } => Some(
                "reactions and accelerations must enter linearly; products of unknowns cannot be solved for"
                    .into(),
            ),
            DeriveError::Force { error, .. } => error.hint(),
            DeriveError::Mechanics(_) => None,
        }
    }
}
