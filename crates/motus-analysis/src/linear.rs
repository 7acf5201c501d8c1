//! The linear part of second-order equations: `q'' = P q' + K q + h(t)`, when `P` and `K`
//! are free of the coordinates, their rates and the time; and its coupled components.

use motus_expr::{Expr, Symbol};

use crate::AnalysisError;
use crate::system::Ctx;

/// `q_i'' = sum_j P_ij q_j' + K_ij q_j + h_i(t)` with constant `P`, `K`.
#[derive(Clone, Debug)]
pub(crate) struct Linear {
    /// `∂f_i/∂q_j'` (damping and gyroscopic terms, with the sign of the right-hand side).
    pub p: Vec<Vec<Expr>>,
    /// `∂f_i/∂q_j` (stiffness, with the sign of the right-hand side).
    pub k: Vec<Vec<Expr>>,
    /// The forcing `f_i(0, 0, t)`.
    pub h: Vec<Expr>,
}

fn diff(e: &Expr, s: Symbol) -> Result<Expr, AnalysisError> {
    e.diff(s).map_err(|err| AnalysisError::Differentiation(err.to_string()))
}

/// A square matrix of expressions, by rows.
pub(crate) type Matrix = Vec<Vec<Expr>>;

/// The derivatives `(∂f/∂q, ∂f/∂q')` of each right-hand side, in normal form.
pub(crate) fn jacobian(
    ctx: &mut Ctx<'_>,
    rhs: &[Expr],
    coords: &[Symbol],
) -> Result<(Matrix, Matrix), AnalysisError> {
    let mut k = Vec::new();
    let mut p = Vec::new();
    for f in rhs {
        let mut krow = Vec::new();
        let mut prow = Vec::new();
        for q in coords {
            krow.push(ctx.normal(&diff(f, *q)?));
            prow.push(ctx.normal(&diff(f, q.derivative())?));
        }
        k.push(krow);
        p.push(prow);
    }
    Ok((k, p))
}

/// Every coordinate and rate set to zero.
pub(crate) fn at_zero_state(e: &Expr, coords: &[Symbol]) -> Expr {
    let mut out = e.clone();
    for q in coords {
        out = out.subs(q.derivative(), &Expr::zero()).subs(*q, &Expr::zero());
    }
    out
}

/// The linear constant-coefficient form of the equations, or `None` when they are not of it.
pub(crate) fn linear_part(
    ctx: &mut Ctx<'_>,
    rhs: &[Expr],
    coords: &[Symbol],
) -> Result<Option<Linear>, AnalysisError> {
    let (k, p) = jacobian(ctx, rhs, coords)?;
    if k.iter().chain(p.iter()).flatten().any(|e| ctx.depends_on_state(e)) {
        return Ok(None);
    }
    let h: Vec<Expr> = rhs.iter().map(|f| ctx.normal(&at_zero_state(f, coords))).collect();
    // constant partial derivatives make f affine in the state; check it all the same
    for (i, f) in rhs.iter().enumerate() {
        let mut terms = vec![h[i].clone()];
        for (j, q) in coords.iter().enumerate() {
            terms.push(&k[i][j] * Expr::sym(*q));
            terms.push(&p[i][j] * Expr::sym(q.derivative()));
        }
        if !ctx.equivalent(&Expr::add(terms), f) {
            return Ok(None);
        }
    }
    Ok(Some(Linear { p, k, h }))
}

/// The coupled groups of coordinates: `i` and `j` are coupled when `f_i` involves `q_j` or
/// `q_j'` (or the other way round). Groups in order of their first coordinate.
pub(crate) fn components(p: &[Vec<Expr>], k: &[Vec<Expr>]) -> Vec<Vec<usize>> {
    let n = p.len();
    let mut group: Vec<usize> = (0..n).collect();
    fn find(g: &mut [usize], i: usize) -> usize {
        let mut r = i;
        while g[r] != r {
            r = g[r];
        }
        g[i] = r;
        r
    }
    for i in 0..n {
        for j in 0..n {
            if i != j && (!p[i][j].is_zero() || !k[i][j].is_zero()) {
                let (a, b) = (find(&mut group, i), find(&mut group, j));
                if a != b {
                    group[a.max(b)] = a.min(b);
                }
            }
        }
    }
    let roots: Vec<usize> = (0..n).map(|i| find(&mut group, i)).collect();
    let mut out: Vec<Vec<usize>> = Vec::new();
    for i in 0..n {
        match out.iter_mut().find(|c| roots[c[0]] == roots[i]) {
            Some(c) => c.push(i),
            None => out.push(vec![i]),
        }
    }
    out
}
