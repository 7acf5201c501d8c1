//! The class of a linearisation `χ'' = P χ' + K χ` whose matrices are exact rationals (the
//! parameters at their values), decided exactly, in work polynomial in the size.
//!
//! Undamped (`P = 0`), the roots are `λ = ±sqrt(μ)` for the eigenvalues `μ` of `K`. When `K W`
//! is symmetric for a positive diagonal `W` (found from the ratios `K_ji / K_ij` along the
//! coupling graph, then checked entry by entry: what particles coupled by springs give), `K`
//! is similar to the symmetric `W^(-1/2) (K W) W^(-1/2)`, so it is diagonalisable with real
//! eigenvalues, whose signs are the inertia of `K W` (Sylvester's law: an exact symmetric
//! elimination over the rationals, sparse). Then every `μ < 0` gives a pair `±i ω` with all its
//! eigenvectors (infinitesimally stable); a `μ > 0` a real root `λ > 0` (unstable); a `μ = 0`
//! a double root `λ = 0` with one eigenvector, the free motion `χ = a + b t` (unstable).
//!
//! Other systems (damped, gyroscopic, not symmetrisable) are not decided here.

use std::collections::BTreeMap;

use motus_expr::BigRational;
use num_traits::{Signed, Zero};

use crate::stability::Class;

/// An exact decision and the work it took.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ExactClass {
    /// The class, `None` when this method does not decide it.
    pub class: Option<Class>,
    /// Why, in a sentence (for the report's notes).
    pub reason: String,
    /// Products and quotients of rationals taken (a measure of the work: linear in the size
    /// for a chain, at most cubic).
    pub operations: usize,
}

/// The class of `χ'' = P χ' + K χ` for rational `K`, `P` (square, the same size), exactly
/// where the method of the module documentation applies.
pub fn classify_rational(k: &[Vec<BigRational>], p: &[Vec<BigRational>]) -> ExactClass {
    let n = k.len();
    let mut operations = 0;
    let undecided =
        |reason: &str, operations| ExactClass { class: None, reason: reason.to_owned(), operations };
    if p.iter().flatten().any(|x| !x.is_zero()) {
        return undecided("damped or gyroscopic terms: not decided exactly", operations);
    }
    let Some(w) = symmetrizer(k, &mut operations) else {
        return undecided(
            "the stiffness is not symmetric under a positive scaling: not decided exactly",
            operations,
        );
    };
    // K W, sparse by rows
    let mut s: Vec<BTreeMap<usize, BigRational>> = vec![BTreeMap::new(); n];
    for i in 0..n {
        for j in 0..n {
            if !k[i][j].is_zero() {
                operations += 1;
                s[i].insert(j, &k[i][j] * &w[j]);
            }
        }
    }
    let inertia = inertia(s, &mut operations);
    let (class, reason) = if inertia.positive > 0 {
        (
            Class::Unstable,
            format!("{} real root(s) λ > 0 (a positive eigenvalue of the stiffness)", inertia.positive),
        )
    } else if inertia.zero > 0 {
        (
            Class::Unstable,
            format!(
                "a double root λ = 0 with one eigenvector ({} free motion(s) χ = a + b t: the stiffness is singular)",
                inertia.zero
            ),
        )
    } else {
        (Class::InfinitesimallyStable, "every root is ±i ω with all its eigenvectors".to_owned())
    };
    ExactClass {
        class: Some(class),
        reason: format!("decided exactly at the parameter values: {reason}"),
        operations,
    }
}

/// A positive diagonal `w` with `K_ij w_j = K_ji w_i` for all `i, j` (`K W` symmetric), or `None`.
fn symmetrizer(k: &[Vec<BigRational>], operations: &mut usize) -> Option<Vec<BigRational>> {
    let n = k.len();
    let mut w: Vec<Option<BigRational>> = vec![None; n];
    for root in 0..n {
        if w[root].is_some() {
            continue;
        }
        w[root] = Some(BigRational::from_integer(1.into()));
        let mut stack = vec![root];
        while let Some(i) = stack.pop() {
            let wi = w[i].clone().expect("assigned");
            for j in 0..n {
                if j == i || (k[i][j].is_zero() && k[j][i].is_zero()) {
                    continue;
                }
                // K_ij w_j = K_ji w_i with w_j > 0 needs K_ij and K_ji of one sign
                if k[i][j].is_zero() || k[j][i].is_zero() || k[i][j].is_positive() != k[j][i].is_positive() {
                    return None;
                }
                *operations += 2;
                let wj = &wi * &k[j][i] / &k[i][j];
                match &w[j] {
                    None => {
                        w[j] = Some(wj);
                        stack.push(j);
                    }
                    Some(old) if *old == wj => {}
                    Some(_) => return None,
                }
            }
        }
    }
    Some(w.into_iter().map(|x| x.expect("every index is reached")).collect())
}

/// The numbers of positive, zero and negative eigenvalues of a symmetric matrix.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Inertia {
    pub positive: usize,
    pub zero: usize,
    pub negative: usize,
}

/// The inertia of the symmetric matrix `s` (rows as maps of the nonzero entries) by exact
/// symmetric elimination: a nonzero diagonal pivot (the one with the fewest entries in its
/// row, which keeps a band or a tree sparse), else a 2×2 pivot `[[0, a], [a, 0]]` (one positive
/// and one negative eigenvalue); each Schur complement keeps the inertia of the rest.
pub(crate) fn inertia(mut s: Vec<BTreeMap<usize, BigRational>>, operations: &mut usize) -> Inertia {
    let n = s.len();
    let mut alive: Vec<bool> = vec![true; n];
    let mut out = Inertia::default();
    let mut left = n;
    while left > 0 {
        let diagonal = (0..n)
            .filter(|&i| alive[i] && s[i].get(&i).is_some_and(|d| !d.is_zero()))
            .min_by_key(|&i| (s[i].len(), i));
        if let Some(i) = diagonal {
            let d = s[i][&i].clone();
            if d.is_positive() {
                out.positive += 1;
            } else {
                out.negative += 1;
            }
            let row: Vec<(usize, BigRational)> =
                s[i].iter().filter(|(j, _)| **j != i).map(|(j, v)| (*j, v.clone())).collect();
            for (a, va) in &row {
                *operations += 1;
                let f = va / &d;
                for (b, vb) in &row {
                    *operations += 1;
                    let t = &f * vb;
                    let e = s[*a].entry(*b).or_insert_with(BigRational::zero);
                    *e -= t;
                    if e.is_zero() {
                        s[*a].remove(b);
                    }
                }
                s[*a].remove(&i);
            }
            s[i].clear();
            alive[i] = false;
            left -= 1;
            continue;
        }
        let pair = (0..n).filter(|&i| alive[i]).find_map(|i| s[i].keys().next().map(|&j| (i, j)));
        let Some((i, j)) = pair else {
            out.zero += left;
            break;
        };
        // S_ii = S_jj = 0, S_ij = a: the block [[0, a], [a, 0]], inverse [[0, 1/a], [1/a, 0]]
        out.positive += 1;
        out.negative += 1;
        let a = s[i][&j].clone();
        let ri: Vec<(usize, BigRational)> =
            s[i].iter().filter(|(x, _)| **x != i && **x != j).map(|(x, v)| (*x, v.clone())).collect();
        let rj: Vec<(usize, BigRational)> =
            s[j].iter().filter(|(x, _)| **x != i && **x != j).map(|(x, v)| (*x, v.clone())).collect();
        let mut update: BTreeMap<(usize, usize), BigRational> = BTreeMap::new();
        for (x, vxi) in &ri {
            for (y, vyj) in &rj {
                // S_xy -= (S_xi S_jy + S_xj S_iy) / a, symmetric in x, y
                *operations += 2;
                let t = vxi * vyj / &a;
                *update.entry((*x, *y)).or_insert_with(BigRational::zero) += t.clone();
                *update.entry((*y, *x)).or_insert_with(BigRational::zero) += t;
            }
        }
        for ((x, y), t) in update {
            let e = s[x].entry(y).or_insert_with(BigRational::zero);
            *e -= t;
            if e.is_zero() {
                s[x].remove(&y);
            }
        }
        for x in [i, j] {
            s[x].clear();
            alive[x] = false;
        }
        for row in s.iter_mut() {
            row.remove(&i);
            row.remove(&j);
        }
        left -= 2;
    }
    out
}
