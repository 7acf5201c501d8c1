//! Exact linear algebra over normal forms: reduced row echelon form for linear systems with
//! symbolic coefficients, and determinants by expansion (ring operations only, so that a
//! determinant of polynomials stays a polynomial).

use motus_expr::BigRational;
use motus_expr::{Assumptions, NormalForm, Normalizer};
use num_traits::One;

/// The reduced row echelon form of `[a | b]`.
pub(crate) struct Echelon {
    /// For each unknown, the row where it is a pivot (`None`: free).
    pub pivot_row: Vec<Option<usize>>,
    /// The reduced rows; pivots are one, pivot columns elsewhere zero.
    pub a: Vec<Vec<NormalForm>>,
    pub b: Vec<NormalForm>,
    /// Whether a row reads `0 = nonzero`.
    pub inconsistent: bool,
}

/// The normal form again from its expression: a product whose root kernels reduce to a symbol
/// that is already in the monomial with another exponent (`sqrt(m)^2 * m^-1`) can leave the
/// two unmerged, and then a zero is not seen as zero; the round trip merges them.
pub(crate) fn canon(norm: &mut Normalizer<'_>, n: &NormalForm) -> NormalForm {
    norm.normalize(&n.to_expr())
}

/// `a*b`, canonical.
pub(crate) fn mul(norm: &mut Normalizer<'_>, a: &NormalForm, b: &NormalForm) -> NormalForm {
    let p = norm.mul(a, b);
    canon(norm, &p)
}

/// `a - b`, canonical.
pub(crate) fn sub(norm: &mut Normalizer<'_>, a: &NormalForm, b: &NormalForm) -> NormalForm {
    let p = norm.sub(a, b);
    canon(norm, &p)
}

/// `a + b`, canonical.
pub(crate) fn add(norm: &mut Normalizer<'_>, a: &NormalForm, b: &NormalForm) -> NormalForm {
    let p = norm.add(a, b);
    canon(norm, &p)
}

fn size(n: &NormalForm) -> usize {
    n.numerator().len() + n.denominator().len()
}

/// Gauss–Jordan elimination with exact zero tests; among nonzero candidates the pivot with
/// the smallest normal form is chosen (fewer terms to carry, and a deterministic choice).
pub(crate) fn echelon(
    norm: &mut Normalizer<'_>,
    assumptions: &Assumptions,
    mut a: Vec<Vec<NormalForm>>,
    mut b: Vec<NormalForm>,
    unknowns: usize,
) -> Echelon {
    let rows = a.len();
    let mut pivot_row = vec![None; unknowns];
    let mut r = 0;
    for col in 0..unknowns {
        if r == rows {
            break;
        }
        // constants first, then what the assumptions prove nonzero (`Omega`), so that the
        // solution divides by nothing that may vanish (`cos(lambda)`) when it can be helped
        let rank = |x: &NormalForm| {
            if x.as_constant().is_some() {
                0
            } else if assumptions.proves_nonzero(&x.to_expr()) {
                1
            } else {
                2
            }
        };
        let best = (r..rows)
            .filter(|&i| !a[i][col].is_zero())
            .min_by_key(|&i| (rank(&a[i][col]), size(&a[i][col]), i));
        let Some(p) = best else { continue };
        a.swap(r, p);
        b.swap(r, p);
        let Some(inv) = norm.inv(&a[r][col]) else { continue };
        let inv = canon(norm, &inv);
        for x in a[r][col..unknowns].iter_mut() {
            if !x.is_zero() {
                *x = mul(norm, x, &inv);
            }
        }
        b[r] = mul(norm, &b[r], &inv);
        for i in 0..rows {
            if i == r || a[i][col].is_zero() {
                continue;
            }
            let f = a[i][col].clone();
            let pivot_row = a[r].clone();
            for (x, p) in a[i][col..unknowns].iter_mut().zip(&pivot_row[col..unknowns]) {
                if !p.is_zero() {
                    let t = mul(norm, &f, p);
                    *x = sub(norm, x, &t);
                }
            }
            let t = mul(norm, &f, &b[r]);
            b[i] = sub(norm, &b[i], &t);
        }
        pivot_row[col] = Some(r);
        r += 1;
    }
    let inconsistent = (r..rows).any(|i| !b[i].is_zero());
    Echelon { pivot_row, a, b, inconsistent }
}

/// The unique solution of `a x = b`, or `None` when it is not unique or does not exist.
pub(crate) fn solve_unique(
    norm: &mut Normalizer<'_>,
    assumptions: &Assumptions,
    a: Vec<Vec<NormalForm>>,
    b: Vec<NormalForm>,
    unknowns: usize,
) -> Option<Vec<NormalForm>> {
    let e = echelon(norm, assumptions, a, b, unknowns);
    if e.inconsistent {
        return None;
    }
    e.pivot_row.iter().map(|r| r.map(|r| e.b[r].clone())).collect()
}

/// `det m` by expansion along the rows, memoised on the set of columns used
/// (`O(2^n n)` products; `n` is a number of coordinates).
pub(crate) fn determinant(norm: &mut Normalizer<'_>, m: &[Vec<NormalForm>]) -> NormalForm {
    let n = m.len();
    if n == 0 {
        return NormalForm::constant(BigRational::one());
    }
    // dets[mask] = det of the last popcount(mask) rows with the columns in mask
    let mut dets: Vec<Option<NormalForm>> = vec![None; 1 << n];
    dets[0] = Some(NormalForm::constant(BigRational::one()));
    for mask in 1usize..(1 << n) {
        let k = mask.count_ones() as usize;
        let row = n - k;
        let mut acc = NormalForm::constant(BigRational::from_integer(0.into()));
        let mut sign_pos = true;
        for col in 0..n {
            if mask & (1 << col) == 0 {
                continue;
            }
            let entry = &m[row][col];
            if !entry.is_zero() {
                let minor = dets[mask & !(1 << col)].as_ref().expect("smaller masks first");
                let t = mul(norm, entry, minor);
                acc = if sign_pos { add(norm, &acc, &t) } else { sub(norm, &acc, &t) };
            }
            sign_pos = !sign_pos;
        }
        dets[mask] = Some(acc);
    }
    dets[(1 << n) - 1].take().expect("full mask")
}
