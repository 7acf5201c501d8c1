//! Exact linear algebra over normal forms, shared by the derivation (motus-mechanics: the
//! accelerations and reactions) and the analysis (motus-analysis: equilibria, closed forms,
//! characteristic polynomials).
//!
//! - [`reduce`]: Gauss–Jordan elimination of a sparse system `A x = b` (a zero coefficient is
//!   `None` and costs nothing; a right side may be borrowed until a row operation changes it),
//!   with the pivot of each column chosen by the caller's key among the nonzero candidates.
//! - [`determinant`]: fraction-free elimination (Bareiss): `O(n^3)` products and exact
//!   divisions, and the entries stay polynomials when the matrix's are.
//!
//! Every decision (is this pivot nonzero, does this row read `0 = b`, does a pivot row leave
//! an unknown free) is taken on the entry itself: `Normalizer`'s products, sums and inverses
//! are canonical, so an entry that is zero is the zero form (crates/motus-expr/tests/canonical.rs).

use std::borrow::Cow;

use crate::{BigRational, NormalForm, Normalizer};

/// Whether `x` is not zero: normal forms are canonical (`Normalizer`'s operations return
/// them), so a zero is the zero form.
pub fn is_nonzero(x: &NormalForm) -> bool {
    !x.is_zero()
}

/// One equation `sum_j coeffs[j] x_j = rhs`.
#[derive(Clone, Debug)]
pub struct Row<'a> {
    /// The coefficients of the unknowns; `None` is zero.
    pub coeffs: Vec<Option<NormalForm>>,
    pub rhs: Cow<'a, NormalForm>,
}

impl<'a> Row<'a> {
    /// A row of dense coefficients (zeros become `None`).
    pub fn dense(coeffs: Vec<NormalForm>, rhs: NormalForm) -> Row<'a> {
        let coeffs = coeffs.into_iter().map(|x| if x.is_zero() { None } else { Some(x) }).collect();
        Row { coeffs, rhs: Cow::Owned(rhs) }
    }
}

/// The reduced row echelon form of a system, from [`reduce`].
#[derive(Debug)]
pub struct Echelon<'a> {
    /// The rows after elimination: the pivot rows first, in the order of their columns
    /// (each pivot is one, the pivot columns elsewhere zero), then the rows without a pivot.
    pub rows: Vec<Row<'a>>,
    /// `order[i]`: the index in the input of `rows[i]`.
    pub order: Vec<usize>,
    /// For each column (unknown), the row where it is a pivot; `None`: the unknown is free.
    pub pivot_row: Vec<Option<usize>>,
    /// The number of pivots.
    pub rank: usize,
    /// The products of normal forms the elimination took (a measure of its work).
    pub products: usize,
}

/// Why [`Echelon::solution`] has no unique solution.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Unsolvable {
    /// The input row `row` reads `0 = residual`, and the residual is not zero.
    Inconsistent { row: usize, residual: NormalForm },
    /// The unknown `column` is not determined.
    Underdetermined { column: usize },
}

impl Echelon<'_> {
    /// The first row without a pivot whose right side is not zero, as an index of the input.
    pub fn inconsistent(&self) -> Option<usize> {
        (self.rank..self.rows.len()).find(|&i| is_nonzero(&self.rows[i].rhs)).map(|i| self.order[i])
    }

    /// A column without a pivot (a free unknown) where row `r` has a nonzero coefficient. (The
    /// pivot columns are cleared exactly: see [`reduce`].)
    pub fn free_in(&self, r: usize) -> Option<usize> {
        let row = &self.rows[r];
        (0..row.coeffs.len())
            .find(|&j| self.pivot_row[j].is_none() && row.coeffs[j].as_ref().is_some_and(is_nonzero))
    }

    /// The unique solution, one normal form per unknown.
    pub fn solution(self) -> Result<Vec<NormalForm>, Unsolvable> {
        if let Some(row) = self.inconsistent() {
            let residual = self.rows[self.order.iter().position(|&i| i == row).expect("a row")].rhs.clone();
            return Err(Unsolvable::Inconsistent { row, residual: residual.into_owned() });
        }
        for (col, r) in self.pivot_row.iter().enumerate() {
            let Some(r) = *r else { return Err(Unsolvable::Underdetermined { column: col }) };
            if let Some(j) = self.free_in(r) {
                return Err(Unsolvable::Underdetermined { column: j });
            }
        }
        let mut rows: Vec<Option<Row<'_>>> = self.rows.into_iter().map(Some).collect();
        Ok(self
            .pivot_row
            .iter()
            .map(|r| rows[r.expect("checked")].take().expect("one pivot per row").rhs.into_owned())
            .collect())
    }
}

/// Gauss–Jordan elimination of `rows` in `columns` unknowns. For each column the pivot is the
/// candidate with the least `key` (ties: the first row), among the nonzero entries; it is scaled to one and its column cleared in every other row. Zero entries
/// are skipped where the arithmetic would give them back unchanged (`0*x = 0`, and `x - 0 = x`
/// for a polynomial `x`), so a sparse system costs what its nonzero entries cost.
pub fn reduce<'a>(
    nz: &mut Normalizer<'_>,
    mut rows: Vec<Row<'a>>,
    columns: usize,
    mut key: impl FnMut(&NormalForm) -> (u8, usize),
) -> Echelon<'a> {
    let zero = NormalForm::constant(BigRational::from_integer(0.into()));
    let one = NormalForm::constant(BigRational::from_integer(1.into()));
    let raw_nonzero = |x: &Option<NormalForm>| x.as_ref().is_some_and(|x| !x.is_zero());
    let mut order: Vec<usize> = (0..rows.len()).collect();
    let mut pivot_row = vec![None; columns];
    let mut products = 0;
    let mut r = 0;
    for (col, pivot_of) in pivot_row.iter_mut().enumerate() {
        if r == rows.len() {
            break;
        }
        let chosen = (r..rows.len())
            .filter(|&i| raw_nonzero(&rows[i].coeffs[col]))
            .map(|i| (key(rows[i].coeffs[col].as_ref().expect("nonzero")), i))
            .min();
        let Some((_, p)) = chosen else { continue };
        rows.swap(r, p);
        order.swap(r, p);
        let inv = nz.inv(rows[r].coeffs[col].as_ref().expect("the pivot")).expect("a nonzero pivot");
        let pivot = &mut rows[r];
        for (j, x) in pivot.coeffs.iter_mut().enumerate() {
            match x {
                // the pivot is one exactly (`p * (1/p)` may not look like one)
                _ if j == col => *x = Some(one.clone()),
                Some(v) if !v.is_zero() => {
                    *v = nz.mul(v, &inv);
                    products += 1;
                }
                _ => {}
            }
        }
        pivot.rhs = Cow::Owned(nz.mul(&pivot.rhs, &inv));
        products += 1;
        let (before, rest) = rows.split_at_mut(r);
        let (pivot, after) = rest.split_first_mut().expect("the pivot row");
        for row in before.iter_mut().chain(after.iter_mut()) {
            let Some(f) = row.coeffs[col].take().filter(|f| !f.is_zero()) else { continue };
            for (j, (x, p)) in row.coeffs.iter_mut().zip(&pivot.coeffs).enumerate() {
                // the pivot column is cleared exactly (`f - f*1` is zero)
                let p_zero = j == col || !raw_nonzero(p);
                if p_zero && x.as_ref().is_none_or(|x| x.is_zero() || x.denominator().is_one()) {
                    continue;
                }
                let t = nz.mul(&f, p.as_ref().unwrap_or(&zero));
                products += 1;
                *x = Some(nz.sub(x.as_ref().unwrap_or(&zero), &t));
            }
            if !pivot.rhs.is_zero() || !row.rhs.denominator().is_one() {
                let t = nz.mul(&f, &pivot.rhs);
                products += 1;
                row.rhs = Cow::Owned(nz.sub(&row.rhs, &t));
            }
        }
        *pivot_of = Some(r);
        r += 1;
    }
    Echelon { rows, order, pivot_row, rank: r, products }
}

/// `det m` of a square matrix by fraction-free elimination (Bareiss): step `k` replaces
/// `a_ij` (`i, j > k`) by `(a_kk a_ij - a_ik a_kj) / a_(k-1)(k-1)`, an exact division (the
/// entries after step `k` are minors of `m`). The pivot is the nonzero candidate
/// with the fewest terms; a row swap changes the sign. Returns the determinant and the number
/// of products of normal forms taken (`O(n^3)`, fewer for a sparse matrix).
pub fn determinant(nz: &mut Normalizer<'_>, mut m: Vec<Vec<NormalForm>>) -> (NormalForm, usize) {
    let n = m.len();
    let one = NormalForm::constant(BigRational::from_integer(1.into()));
    let zero = NormalForm::constant(BigRational::from_integer(0.into()));
    assert!(m.iter().all(|row| row.len() == n), "a square matrix");
    let size = |x: &NormalForm| x.numerator().len() + x.denominator().len();
    let mut products = 0;
    let mut negative = false;
    let mut prev_inv = one.clone();
    for k in 0..n {
        let mut candidates: Vec<(usize, usize)> =
            (k..n).filter(|&i| !m[i][k].is_zero()).map(|i| (size(&m[i][k]), i)).collect();
        candidates.sort();
        let Some(&(_, p)) = candidates.first() else { return (zero, products) };
        if p != k {
            m.swap(p, k);
            negative = !negative;
        }
        let (upper, lower) = m.split_at_mut(k + 1);
        let pivot_row = &upper[k];
        let pivot = &pivot_row[k];
        for row in lower.iter_mut() {
            let f = row[k].clone();
            for j in k + 1..n {
                let keep = !row[j].is_zero();
                let cross = !f.is_zero() && !pivot_row[j].is_zero();
                if !keep && !cross {
                    continue;
                }
                let mut v = if keep {
                    products += 1;
                    nz.mul(pivot, &row[j])
                } else {
                    zero.clone()
                };
                if cross {
                    products += 1;
                    let t = nz.mul(&f, &pivot_row[j]);
                    v = nz.sub(&v, &t);
                }
                if k > 0 && !v.is_zero() {
                    products += 1;
                    v = nz.mul(&v, &prev_inv);
                }
                row[j] = v;
            }
            row[k] = zero.clone();
        }
        if k + 1 < n {
            prev_inv = nz.inv(&m[k][k]).expect("a nonzero pivot");
        }
    }
    let det = if n == 0 { one } else { m[n - 1][n - 1].clone() };
    if negative {
        let neg = nz.neg(&det);
        return (neg, products);
    }
    (det, products)
}
