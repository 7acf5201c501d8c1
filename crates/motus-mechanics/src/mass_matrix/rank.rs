//! The rank check of the mass-matrix form: `M(q, t)` must be regular where the motion runs,
//! or `M q'' = f` does not determine the accelerations and the numeric solve at each call
//! would divide by a zero pivot (or by rounding noise). A model with a redundant coordinate
//! (two coordinates moving the same mass: a massless particle with another placed relative
//! to it) has an `M` that is singular at every state, while every row still names an
//! acceleration, so neither route's row count notices it.
//!
//! The check is numeric: the determinant of a symbolic `M` (16 x 16 for the 16-link pendulum)
//! is far larger than `M`, while a polynomial (or trigonometric polynomial) in the state and
//! the parameters that is not zero everywhere is almost never zero at a point drawn at random.
//! `M` is evaluated at [`POINTS`] fixed pseudo-random points (parameters assumed positive in
//! `[1/2, 2]`, every other symbol in `[-3/2, 3/2]`: the same points every run, so the same
//! answer) and reduced by Gaussian elimination with partial pivoting; a column whose pivot is
//! below `1e-9` of the largest entry of its row at every point is dependent on the columns
//! before it. Only a rank deficiency found at every point is reported: a state where a
//! regular `M` happens to be singular (a point of measure zero) is not a redundant coordinate.

use motus_expr::{Assumptions, Expr, Symbol};

/// Points `M` is evaluated at.
const POINTS: usize = 3;

/// A pivot below this fraction of its row's largest entry counts as zero.
const RELATIVE_ZERO: f64 = 1e-9;

/// The first column of `matrix` (rows of entries, square) that depends on the columns before
/// it at every one of [`POINTS`] points, or `None` when `M` is regular at one of them (or no
/// point gives finite values: nothing can be said).
pub(super) fn dependent_column(matrix: &[Vec<Expr>], assumptions: &Assumptions) -> Option<usize> {
    let n = matrix.len();
    if n == 0 || matrix.iter().any(|row| row.len() != n) {
        return None;
    }
    let mut symbols: Vec<Symbol> = matrix.iter().flatten().flat_map(Expr::symbols).collect();
    symbols.sort();
    symbols.dedup();
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let mut uniform = move || {
        // SplitMix64: a fixed sequence, so the check is deterministic
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut dependent: Option<usize> = None;
    for _ in 0..POINTS {
        let values: Vec<(Symbol, f64)> = symbols
            .iter()
            .map(|s| {
                let u = uniform();
                (*s, if assumptions.is_positive(*s) { 0.5 + 1.5 * u } else { 3.0 * u - 1.5 })
            })
            .collect();
        let env = |s: Symbol| values.iter().find(|(v, _)| *v == s).map(|(_, x)| *x);
        let Ok(numeric) = matrix
            .iter()
            .map(|row| row.iter().map(|e| e.eval(&env)).collect::<Result<Vec<f64>, _>>())
            .collect::<Result<Vec<Vec<f64>>, _>>()
        else {
            continue;
        };
        match first_dependent_column(numeric) {
            // regular here: regular as a function
            None => return None,
            Some(c) => dependent = Some(dependent.map_or(c, |d| d.min(c))),
        }
    }
    dependent
}

/// Gaussian elimination with partial pivoting, column by column: the first column with no
/// pivot above [`RELATIVE_ZERO`] times the largest entry of the matrix.
fn first_dependent_column(mut a: Vec<Vec<f64>>) -> Option<usize> {
    let n = a.len();
    let scale = a.iter().flatten().fold(0.0_f64, |m, x| m.max(x.abs()));
    if scale == 0.0 {
        return Some(0);
    }
    for col in 0..n {
        // the rows above `col` hold the pivots of the columns before it
        let (p, value) = (col..n)
            .map(|r| (r, a[r][col].abs()))
            .fold((col, -1.0), |best, x| if x.1 > best.1 { x } else { best });
        if value <= RELATIVE_ZERO * scale {
            return Some(col);
        }
        a.swap(col, p);
        let (top, below) = a.split_at_mut(col + 1);
        let pivot = &top[col];
        for r in below {
            let factor = r[col] / pivot[col];
            for (x, q) in r[col..].iter_mut().zip(&pivot[col..]) {
                *x -= factor * q;
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(rows: &[&[&str]]) -> Vec<Vec<Expr>> {
        rows.iter().map(|r| r.iter().map(|e| motus_expr::parse(e).expect("parses")).collect()).collect()
    }

    #[test]
    fn a_regular_matrix_has_no_dependent_column() {
        let double =
            m(&[&["(m1 + m2)*l1^2", "m2*l1*l2*cos(phi1 - phi2)"], &["m2*l1*l2*cos(phi1 - phi2)", "m2*l2^2"]]);
        let positive = Assumptions::positive(["m1", "m2", "l1", "l2"].map(Symbol::new));
        assert_eq!(dependent_column(&double, &positive), None);
    }

    #[test]
    fn equal_columns_and_a_zero_column_are_dependent() {
        assert_eq!(dependent_column(&m(&[&["m", "m"], &["m", "m"]]), &Assumptions::real()), Some(1));
        assert_eq!(dependent_column(&m(&[&["0", "0"], &["0", "m"]]), &Assumptions::real()), Some(0));
        // singular everywhere, though no entry is zero: the third column is the sum of the others
        let sum = m(&[&["a", "b", "a + b"], &["cos(x)", "c", "cos(x) + c"], &["1", "sin(x)", "1 + sin(x)"]]);
        assert_eq!(dependent_column(&sum, &Assumptions::real()), Some(2));
    }

    #[test]
    fn a_matrix_singular_only_at_some_states_is_regular() {
        // det = cos(x): zero at x = pi/2 only
        assert_eq!(dependent_column(&m(&[&["cos(x)", "0"], &["0", "1"]]), &Assumptions::real()), None);
    }
}
