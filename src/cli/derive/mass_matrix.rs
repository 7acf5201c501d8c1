//! `motus derive --form`: the mass-matrix form `M q'' = f` printed (text, LaTeX, JSON). The
//! choice between it and the explicit solve is the library's (src/derivation.rs).

use motus_expr::{Expr, Symbol, to_latex};
use motus_model::motus_mechanics::MassMatrixForm;
use std::fmt::Write as _;

pub(crate) use crate::derivation::Derived;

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
