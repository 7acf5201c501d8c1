//! `motus derive --format sympy`: each model as a Python script that builds its equations in
//! SymPy, printed by motus-expr's SymPy printer (the one the Python package's `to_sympy()`
//! uses).

use super::mass_matrix::Derived;
use crate::derivation::outputs;
use motus_expr::print::escape::visible;
use motus_expr::print::sympy::{Sympy, SympyError, python_string};
use motus_expr::{Expr, Symbol};
use motus_model::Model;
use std::fmt::Write as _;

/// The script: a comment naming the model, the imports and variables, then `accelerations`
/// (a list of `Eq(q'', rhs)`, or `mass_matrix` and `forcing` in that form), `reactions` and
/// `outputs` (dicts by name).
pub(super) fn script(m: &Model, derived: &Derived) -> Result<String, SympyError> {
    let mut p = Sympy::new(m.problem.time, derived.free_coordinates());
    let mut body = String::new();
    let lhs = |p: &mut Sympy, q: Symbol| p.expr(&Expr::sym(q.derivative().derivative()));
    let reactions = match derived {
        Derived::Explicit(eom) => {
            body.push_str("accelerations = [\n");
            for e in &eom.equations {
                let (l, r) = (lhs(&mut p, e.coordinate)?, p.expr(&e.rhs)?);
                let _ = writeln!(body, "    Eq({l}, {r}),");
            }
            body.push_str("]\n");
            &eom.reactions
        }
        Derived::MassMatrix(form) => {
            let columns =
                form.free_coordinates.iter().map(|q| lhs(&mut p, *q)).collect::<Result<Vec<_>, _>>()?;
            let _ = writeln!(body, "accelerations = Matrix([{}])", columns.join(", "));
            body.push_str("mass_matrix = Matrix([\n");
            for row in &form.mass_matrix {
                let row = row.iter().map(|e| p.expr(e)).collect::<Result<Vec<_>, _>>()?;
                let _ = writeln!(body, "    [{}],", row.join(", "));
            }
            body.push_str("])\nforcing = Matrix([\n");
            for f in &form.forcing {
                let _ = writeln!(body, "    {},", p.expr(f)?);
            }
            body.push_str("])\n");
            &form.reactions
        }
    };
    body.push_str("reactions = {\n");
    for r in reactions {
        let _ = writeln!(body, "    {}: {},", python_string(r.name.name()), p.expr(&r.expr)?);
    }
    body.push_str("}\noutputs = {\n");
    for (name, e) in outputs(m) {
        let _ = writeln!(body, "    {}: {},", python_string(name.name()), p.expr(&e)?);
    }
    body.push_str("}\n");
    // the title is model text: one line, its hidden characters escaped, after `#`
    let title = if m.source.is_empty() { m.name.clone() } else { format!("{} {}", m.name, m.source) };
    Ok(format!(
        "# {}\n{}from sympy import Eq, Matrix\n{body}",
        visible(&title).replace(['\n', '\r'], " "),
        p.preamble()
    ))
}
