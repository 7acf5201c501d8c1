//! `motus derive --form`: the explicit solve or the mass-matrix form `M q'' = f`, and the
//! automatic choice between them.
//!
//! `--form auto` (the default) keeps the explicit solve unless some block of the mass matrix
//! couples at least [`AUTO_COUPLED`] accelerations (each depends on every other through `M`)
//! and its determinant may have [`AUTO_DETERMINANT_TERMS`] terms or more (the product over the
//! rows of `M` of their entries' terms, [`determinant_terms_bound`]): there the exact inverse
//! grows steeply (SymPy's `M^-1 f` for the n-link pendulum: 202 operations at n = 2, 1.7
//! million at n = 6, issue 13), while `M` and `f` stay a few terms per entry. A coupled `M` of
//! one-term entries (the Cartesian Foucault pendulum's, from its constraint: a bound of 18) is
//! solved explicitly, into short results. Fewer than [`AUTO_COUPLED`] free coordinates never
//! pay for the mass-matrix derivation at all.

use motus_expr::{Assumptions, Expr, Normalizer, Symbol, to_latex};
use motus_model::motus_mechanics::{Component, EquationsOfMotion, MassMatrixForm};
use std::fmt::Write as _;

/// The smallest coupled block of `M` for which `--form auto` prints the mass-matrix form.
pub const AUTO_COUPLED: usize = 3;

/// The smallest [`determinant_terms_bound`] for which `--form auto` prints the mass-matrix form.
pub const AUTO_DETERMINANT_TERMS: usize = 200;

/// An upper bound of the terms of `det(M)` expanded: the product over the rows of the sum of
/// their entries' terms (numerator terms of the normal form).
pub fn determinant_terms_bound(form: &MassMatrixForm) -> usize {
    let real = Assumptions::real();
    let mut nz = Normalizer::new(&real);
    form.mass_matrix
        .iter()
        .map(|row| {
            row.iter().filter(|m| !m.is_zero()).map(|m| nz.normalize(m).numerator().len()).sum::<usize>()
        })
        .fold(1usize, usize::saturating_mul)
}

/// A derivation in the form asked for.
pub enum Derived {
    Explicit(EquationsOfMotion),
    MassMatrix(MassMatrixForm),
}

impl Derived {
    pub fn free_coordinates(&self) -> &[Symbol] {
        match self {
            Derived::Explicit(e) => &e.free_coordinates,
            Derived::MassMatrix(m) => &m.free_coordinates,
        }
    }

    pub fn components(&self) -> &[Component] {
        match self {
            Derived::Explicit(e) => &e.components,
            Derived::MassMatrix(m) => &m.components,
        }
    }
}

/// The size of the largest block of accelerations that `M` couples (rows and columns joined
/// where an entry is not zero).
pub fn largest_coupled_block(form: &MassMatrixForm) -> usize {
    let n = form.free_coordinates.len();
    // union-find over the columns: the columns a row names are one block
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for row in &form.mass_matrix {
        let mut first = None;
        for (j, m) in row.iter().enumerate() {
            if m.is_zero() {
                continue;
            }
            match first {
                None => first = Some(j),
                Some(f) => {
                    let (a, b) = (root(&mut parent, f), root(&mut parent, j));
                    parent[a] = b;
                }
            }
        }
    }
    let mut sizes = vec![0; n];
    for i in 0..n {
        let r = root(&mut parent, i);
        sizes[r] += 1;
    }
    sizes.into_iter().max().unwrap_or(0)
}

/// Row `i` of `M q'' = f` as its left side `sum_j M_ij q_j''` (zero entries left out).
fn row_lhs(form: &MassMatrixForm, i: usize) -> Expr {
    let terms = form.mass_matrix[i]
        .iter()
        .zip(form.accelerations())
        .filter(|(m, _)| !m.is_zero())
        .map(|(m, a)| m * &Expr::sym(a))
        .collect();
    Expr::add(terms)
}

/// The text lines of the form: one equation per row of `M`, then the reactions.
pub fn text(form: &MassMatrixForm) -> String {
    let mut s = String::new();
    let accelerations: Vec<String> = form.accelerations().iter().map(Symbol::to_string).collect();
    let _ = writeln!(
        s,
        "equations of motion (mass-matrix form M*q'' = f, q'' = [{}]):",
        accelerations.join(", ")
    );
    for (i, f) in form.forcing.iter().enumerate() {
        let _ = writeln!(s, "  {} = {}", row_lhs(form, i), f);
    }
    if !form.reactions.is_empty() {
        let _ = writeln!(s, "reactions (in terms of q''):");
        for r in &form.reactions {
            let _ = writeln!(s, "  {} = {}", r.name, r.expr);
        }
    }
    s
}

/// The LaTeX rows (`lhs &= rhs`): one per row of `M`, then the reactions.
pub fn latex_rows(form: &MassMatrixForm) -> Vec<String> {
    let rows = form
        .forcing
        .iter()
        .enumerate()
        .map(|(i, f)| format!("{} &= {}", to_latex(&row_lhs(form, i)), to_latex(f)));
    let reactions =
        form.reactions.iter().map(|r| format!("{} &= {}", to_latex(&Expr::sym(r.name)), to_latex(&r.expr)));
    rows.chain(reactions).collect()
}

/// `M` row by row and `f`, as text, for `--format json`.
pub fn json_matrix(form: &MassMatrixForm) -> (Vec<String>, Vec<Vec<String>>, Vec<String>) {
    (
        form.accelerations().iter().map(Symbol::to_string).collect(),
        form.mass_matrix.iter().map(|row| row.iter().map(Expr::to_string).collect()).collect(),
        form.forcing.iter().map(Expr::to_string).collect(),
    )
}
