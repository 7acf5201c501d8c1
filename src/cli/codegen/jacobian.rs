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
