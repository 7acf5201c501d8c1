//! `motus codegen --jacobian`: `J = d(rhs)/dy` of the explicit first-order system, derived
//! symbolically. With `y = [q1, q1', q2, q2', …]` and `dy = [q1', f1, q2', f2, …]`, the rows
//! of the rates are unit rows (`d q_i'/d y_j` is 1 at `q_i'`, 0 elsewhere) and the rows of the
//! accelerations are `d f_i / d y_j` by motus-expr's `diff`, simplified as derive simplifies
//! (the model's assumptions), then compiled into one tape of `n*n` outputs, row-major.

use motus_compile::{Inputs, Tape};
use motus_expr::{Expr, Symbol};
use motus_mechanics::EquationsOfMotion;
use motus_simplify::{Config, simplify_all};

/// The right-hand sides `f_i` of `eom`, in the order of its free coordinates, with every
/// acceleration an equation names replaced by that acceleration's own right-hand side (the
/// compiled system binds them so; the derivative must see them too).
fn accelerations(eom: &EquationsOfMotion) -> anyhow::Result<Vec<Expr>> {
    let mut solved: Vec<(Symbol, Expr)> = Vec::new();
    for q in &eom.free_coordinates {
        let eq = eom
            .equations
            .iter()
            .find(|e| e.coordinate == *q)
            .ok_or_else(|| anyhow::anyhow!("no equation of motion for {q}"))?;
        let mut f = eq.rhs.clone();
        for (a, e) in &solved {
            if f.contains(*a) {
                f = f.subs(*a, e);
            }
        }
        solved.push((q.derivative().derivative(), f));
    }
    Ok(solved.into_iter().map(|(_, f)| f).collect())
}

/// The tape of `J` over `inputs` (the right-hand side's: `t`, `y`, `p`).
pub fn tape(model: &motus_model::Model, eom: &EquationsOfMotion, inputs: &Inputs) -> anyhow::Result<Tape> {
    let states = &inputs.states;
    let n = states.len();
    let f = accelerations(eom)?;
    // the nonzero derivatives, simplified together (one normalizer for their shared parts)
    let mut entries = vec![Expr::zero(); n * n];
    let mut nonzero: Vec<(usize, Expr)> = Vec::new();
    for (i, (fi, q)) in f.iter().zip(&eom.free_coordinates).enumerate() {
        let rate_row = 2 * i;
        entries[rate_row * n + rate_row + 1] = Expr::one();
        for (j, s) in states.iter().enumerate() {
            let d =
                fi.diff(*s).map_err(|e| anyhow::anyhow!("--jacobian: d/d{s} of the equation of {q}: {e}"))?;
            if !d.is_zero() {
                nonzero.push(((rate_row + 1) * n + j, d));
            }
        }
    }
    let exprs: Vec<Expr> = nonzero.iter().map(|(_, e)| e.clone()).collect();
    let simplified = simplify_all(&exprs, &Config::with_assumptions(model.problem.assumptions.clone()));
    for ((k, _), e) in nonzero.iter().zip(simplified) {
        entries[*k] = e;
    }
    Tape::compile(&entries, inputs)
        .map_err(|e| anyhow::anyhow!("--jacobian: cannot compile the Jacobian: {e}"))
}

/// The tape of the mass-matrix form's Jacobian terms over `yq = [y…, q''…]`:
/// `G[i][j] = d f_i/d y_j - sum_k d M_ik/d y_j q_k''`, row-major `n x 2n`. Differentiating
/// `M(y) q'' = f(y)` at a solution gives `M d q''/d y_j = G[.][j]`: the generated
/// `jacobian` solves that for every column.
pub fn mass_matrix_terms_tape(
    model: &motus_model::Model,
    form: &motus_mechanics::MassMatrixForm,
) -> anyhow::Result<Tape> {
    let n = form.free_coordinates.len();
    let states: Vec<Symbol> = form.free_coordinates.iter().flat_map(|q| [*q, q.derivative()]).collect();
    let accelerations = form.accelerations();
    let d = |e: &Expr, s: Symbol| e.diff(s).map_err(|err| anyhow::anyhow!("--jacobian: d/d{s}: {err}"));
    let mut entries = Vec::with_capacity(2 * n * n);
    for i in 0..n {
        for s in &states {
            let mut terms = vec![d(&form.forcing[i], *s)?];
            for (k, a) in accelerations.iter().enumerate() {
                let dm = d(&form.mass_matrix[i][k], *s)?;
                if !dm.is_zero() {
                    terms.push(-Expr::mul(vec![dm, Expr::sym(*a)]));
                }
            }
            entries.push(Expr::add(terms));
        }
    }
    let simplified = simplify_all(&entries, &Config::with_assumptions(model.problem.assumptions.clone()));
    let parameters: Vec<Symbol> = model.parameters.iter().map(|p| p.symbol).collect();
    let inputs =
        Inputs::new(model.problem.time, states.iter().chain(&accelerations).copied().collect(), parameters);
    Tape::compile(&simplified, &inputs)
        .map_err(|e| anyhow::anyhow!("--jacobian: cannot compile the Jacobian terms: {e}"))
}
