//! Whether a mass matrix is symmetric, which chooses its solve: LDLᵀ reads only the diagonal
//! and the upper triangle, so a wrong "symmetric" would solve another matrix without a word.
//! Each entry below the diagonal must be the same expression as its mirror, or (both short)
//! have the same normal form *and* the same value at two points: an equality the normal form
//! alone decides is checked numerically too, and a pair told apart by its values is not
//! symmetric (LU, which is right for any `M`).

use motus_expr::{Assumptions, Expr, Normalizer, Symbol};

/// Entries above this operation count are compared as expressions only (their normal forms
/// would cost more than the solve they might save).
const SYMMETRY_NORMAL_FORM_LIMIT: usize = 200;

/// Whether `M` is symmetric (see the module's comment).
pub(super) fn is_symmetric(mass_matrix: &[Vec<Expr>]) -> bool {
    let assumptions = Assumptions::default();
    let mut nz = Normalizer::new(&assumptions);
    let mut same = |a: &Expr, b: &Expr| {
        a == b
            || (a.operation_count() <= SYMMETRY_NORMAL_FORM_LIMIT
                && b.operation_count() <= SYMMETRY_NORMAL_FORM_LIMIT
                && !told_apart(a, b)
                && nz.normalize(a) == nz.normalize(b))
    };
    mass_matrix.iter().enumerate().all(|(i, row)| (0..i).all(|j| same(&row[j], &mass_matrix[j][i])))
}

/// Whether `a - b` is nonzero beyond its rounding-error bound at one of two points (every
/// symbol at a value fixed by its name and order, in `[1, 2)` and in `(-2, -1]`:
/// deterministic). A point where either side is undefined decides nothing.
fn told_apart(a: &Expr, b: &Expr) -> bool {
    let difference = a.clone() - b.clone();
    [1.0, -1.0].into_iter().any(|sign| {
        let point = |s: Symbol| {
            let h = s.name().bytes().fold(u64::from(s.order()) + 0x51ed, |h, byte| {
                (h ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3)
            });
            Some(sign * (1.0 + (h % 1021) as f64 / 1021.0))
        };
        matches!(difference.eval_with_error(&point), Ok((v, err)) if v.abs() > err)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use motus_expr::parse as parse_expr;

    fn m(rows: &[&[&str]]) -> Vec<Vec<Expr>> {
        rows.iter().map(|r| r.iter().map(|e| parse_expr(e).expect("parses")).collect()).collect()
    }

    #[test]
    fn mirrors_equal_by_identity_or_by_normal_form_are_symmetric() {
        assert!(is_symmetric(&m(&[&["a", "b*cos(x - y)"], &["b*cos(x - y)", "c"]])));
        // (the double pendulum's off-diagonal entry, written two ways)
        assert!(is_symmetric(&m(&[
            &["a", "l1*l2*m2*cos(x - y)"],
            &["m2*l2*l1*(cos(x)*cos(y) + sin(x)*sin(y))", "c"]
        ])));
        assert!(is_symmetric(&m(&[&["1", "sin(x)^2 + cos(x)^2"], &["1", "2"]])));
    }

    #[test]
    fn mirrors_that_differ_are_not_symmetric() {
        assert!(!is_symmetric(&m(&[&["a", "x"], &["y", "c"]])));
        assert!(!is_symmetric(&m(&[&["a", "cos(x - y)"], &["cos(y + x)", "c"]])));
        // equal where x > 0, not for every real x: the normal form keeps |x|, so LU
        assert!(!is_symmetric(&m(&[&["a", "sqrt(x^2)"], &["x", "c"]])));
    }

    #[test]
    fn values_tell_apart_what_differs_and_not_what_is_equal() {
        let e = |s: &str| parse_expr(s).expect("parses");
        assert!(told_apart(&e("x"), &e("x + 1e-9")));
        assert!(told_apart(&e("cos(x - y)"), &e("cos(x + y)")));
        // (equal on the positive point, apart on the negative one)
        assert!(told_apart(&e("sqrt(x^2)"), &e("x")));
        assert!(!told_apart(&e("sin(x)^2 + cos(x)^2"), &e("1")));
        assert!(!told_apart(&e("(x + y)^2"), &e("x^2 + 2*x*y + y^2")));
        // undefined at both points (a root of a negative value): decides nothing
        assert!(!told_apart(&e("sqrt(-x^2 - 1)"), &e("0")));
    }
}
