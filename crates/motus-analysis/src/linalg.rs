//! The analysis's use of the exact linear algebra over normal forms of
//! [`motus_expr::linsolve`] (shared with the derivation): reduced row echelon forms of linear
//! systems with symbolic coefficients, pivots chosen for the analysis, and determinants.

use motus_expr::linsolve::{self, Echelon, Row};
use motus_expr::{Assumptions, NormalForm, Normalizer};

/// The reduced row echelon form of `[a | b]`. Among the nonzero candidates of a column the
/// pivot is a constant if there is one, then what the assumptions prove nonzero (`Omega`), so
/// that the solution divides by nothing that may vanish (`cos(lambda)`) when it can be
/// helped; then the smallest normal form (fewer terms to carry), then the first row.
pub(crate) fn echelon(
    norm: &mut Normalizer<'_>,
    assumptions: &Assumptions,
    a: Vec<Vec<NormalForm>>,
    b: Vec<NormalForm>,
    unknowns: usize,
) -> Echelon<'static> {
    let rows = a.into_iter().zip(b).map(|(r, b)| Row::dense(r, b)).collect();
    let key = |x: &NormalForm| {
        let rank = if x.as_constant().is_some() {
            0
        } else if assumptions.proves_nonzero(&x.to_expr()) {
            1
        } else {
            2
        };
        (rank, x.numerator().len() + x.denominator().len())
    };
    linsolve::reduce(norm, rows, unknowns, key)
}

/// The unique solution of `a x = b`, or `None` when it is not unique or does not exist.
pub(crate) fn solve_unique(
    norm: &mut Normalizer<'_>,
    assumptions: &Assumptions,
    a: Vec<Vec<NormalForm>>,
    b: Vec<NormalForm>,
    unknowns: usize,
) -> Option<Vec<NormalForm>> {
    echelon(norm, assumptions, a, b, unknowns).solution().ok()
}

/// `det m`, by fraction-free elimination (`O(n^3)` products).
pub(crate) fn determinant(norm: &mut Normalizer<'_>, m: Vec<Vec<NormalForm>>) -> NormalForm {
    linsolve::determinant(norm, m).0
}
