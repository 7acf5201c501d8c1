//! `[outputs]` in derive's forms: each named quantity as a function of the state, simplified
//! as the equations are (the factored normal form and the presentation stage), or as written
//! when that reads shorter.

use motus_expr::{Expr, Normalizer, Symbol};
use motus_model::Model;
use motus_simplify::{Config, readability_key, simplify};

/// Each output of `m` and its expression, in the order of the file.
pub(crate) fn outputs(m: &Model) -> Vec<(Symbol, Expr)> {
    let assumptions = &m.problem.assumptions;
    let cfg = Config {
        iter_limit: 0,
        ties_to_fewer_operations: true,
        ..Config::with_assumptions(assumptions.clone())
    };
    let mut nz = Normalizer::new(assumptions);
    m.outputs
        .iter()
        .map(|o| {
            let simplified = simplify(&nz.normal_expr(&o.expr), &cfg);
            let shorter = if readability_key(&o.expr) <= readability_key(&simplified) {
                o.expr.clone()
            } else {
                simplified
            };
            (o.symbol, shorter)
        })
        .collect()
}
