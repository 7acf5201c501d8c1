//! `[constraints]`: implicit holonomic constraints `NAME = "phi"` (an expression of the
//! coordinates of any particles, the parameters and `t` that must stay 0), or
//! `NAME = { expr = "phi", multiplier = "T" }` to name the multiplier. The multiplier (by
//! default `lambda_NAME`) is an unknown reaction: the force `multiplier * grad(phi)` acts on
//! each particle whose coordinates `phi` names (motus_mechanics::constraints), it is printed
//! with the reactions and may be used in `stop_when`.
//!
//! Checked here: the names in `phi`, the multiplier's name (not a parameter, unknown or other
//! name of the file), that `phi` names a free coordinate once fixed coordinates are put in;
//! and, when the model has initial values, [`check_at_start`]: the gradient of each constraint
//! nonzero at the initial state and the constraints independent there.

use motus_expr::{Ast, Expr, Span, Symbol, TimeDerivative};
use motus_mechanics::{Constraint, Coordinate, Placement};

use super::{Item, Reader, entries, span, symbol_name};
use crate::error::ModelError;
use crate::{Model, ModelSpans};

const CONSTRAINT_KEYS: [&str; 2] = ["expr", "multiplier"];

impl Reader<'_> {
    /// Read `[constraints]` (the table `item`): each constraint and its multiplier, added to
    /// the unknowns (`unknowns`, with its description, and the spans).
    pub(super) fn read_constraints(
        &mut self,
        item: &Item<'_>,
        placements: &[Placement],
        unknowns: &mut Vec<(Symbol, String)>,
        spans: &mut ModelSpans,
    ) -> Result<Vec<Constraint>, ModelError> {
        let mut out = Vec::new();
        for (k, v) in entries(self.table("constraints", item)?) {
            let name = k.get_ref().to_string();
            let (expr_item, multiplier) = match v.get_ref().as_table() {
                Some(t) => {
                    let mut expr_item = None;
                    let mut multiplier = None;
                    for (ck, cv) in entries(t) {
                        match ck.get_ref().as_ref() {
                            "expr" => expr_item = Some(cv),
                            "multiplier" => {
                                let text = self.string(&format!("{name}.multiplier"), cv)?;
                                multiplier = Some((text.to_owned(), span(cv)));
                            }
                            _ => {
                                return Err(self.unknown_key(
                                    "key",
                                    ck,
                                    &format!("in constraint `{name}`"),
                                    &CONSTRAINT_KEYS,
                                ));
                            }
                        }
                    }
                    let expr_item = expr_item.ok_or_else(|| ModelError::MissingKey {
                        file: self.file.clone(),
                        key: "expr",
                        place: format!("in constraint `{name}`"),
                        span: span(v),
                        hint: format!(
                            "give the expression that stays 0: `{name} = {{ expr = \"x^2 + y^2 - l^2\" }}`"
                        ),
                    })?;
                    (expr_item, multiplier)
                }
                None => (v, None),
            };
            let (text, at) = multiplier.unwrap_or_else(|| (format!("lambda_{name}"), span(k)));
            let symbol = symbol_name(&text, 0).ok_or_else(|| ModelError::InvalidName {
                file: self.file.clone(),
                name: text.clone(),
                span: at,
            })?;
            let ast = self.expr(&name, expr_item)?;
            self.check_constraint_symbols(&ast, &name)?;
            let expr = ast.to_expr();
            self.check_names_free(&expr, &name, span(expr_item), placements)?;
            self.declare(symbol, "a constraint's multiplier", Some(at))?;
            self.unknowns.push(symbol);
            unknowns.push((symbol, format!("multiplier of constraint `{name}`")));
            spans.unknown_entries.push((symbol, at));
            spans.constraints.push((name.clone(), span(expr_item)));
            out.push(Constraint { name, expr, multiplier: symbol });
        }
        Ok(out)
    }

    /// The names of a constraint: parameters, `t` and coordinates (not their rates).
    fn check_constraint_symbols(&self, ast: &Ast, name: &str) -> Result<(), ModelError> {
        for (s, at) in ast.symbols_with_spans() {
            let plain = s.order() == 0;
            let ok = plain
                && (self.parameter_set.contains(&s)
                    || s == Symbol::new("t")
                    || self.all_coordinates().any(|c| c == s));
            if ok {
                continue;
            }
            let mut names: Vec<String> = self.parameters.iter().map(|p| p.name().to_owned()).collect();
            names.extend(self.all_coordinates().map(|c| c.name().to_owned()));
            names.push("t".into());
            let hint = if !plain && self.all_coordinates().any(|c| c == s.base()) {
                "a constraint is holonomic: it names coordinates, not their rates".to_owned()
            } else if let Some(near) = motus_expr::suggest::nearest(&s.to_string(), names) {
                format!("did you mean `{near}`?")
            } else {
                "a constraint is an expression of the coordinates, the parameters (declare it in [parameters]) and `t`"
                    .to_owned()
            };
            return Err(ModelError::UnknownSymbol {
                file: self.file.clone(),
                name: s.to_string(),
                place: format!("constraint `{name}`"),
                span: at,
                hint,
            });
        }
        Ok(())
    }

    /// `phi`, fixed coordinates put in, must name a free coordinate: otherwise it constrains
    /// nothing that moves (a condition on the parameters or a motion prescribed in `t`).
    fn check_names_free(
        &self,
        expr: &Expr,
        name: &str,
        at: Span,
        placements: &[Placement],
    ) -> Result<(), ModelError> {
        let mut phi = expr.clone();
        for p in placements {
            for (q, c) in &p.coordinates {
                if let Coordinate::Fixed(v) = c {
                    phi = phi.subs(*q, v);
                }
            }
        }
        if self.all_free().iter().any(|q| phi.contains(*q)) {
            return Ok(());
        }
        let free: Vec<String> = self.all_free().iter().map(|q| format!("`{q}`")).collect();
        Err(ModelError::Constraint {
            file: self.file.clone(),
            name: name.to_owned(),
            message: "it names no free coordinate".into(),
            span: at,
            label: "no free coordinate here (fixed ones put in)",
            hint: if free.is_empty() {
                "no coordinate is free: a constraint needs a coordinate that moves".into()
            } else {
                format!(
                    "a constraint restricts the free coordinates ({}); remove it, or free a coordinate it names",
                    free.join(", ")
                )
            },
        })
    }
}

/// The initial state as `(coordinate, value)` and `(rate, value)`, when every free coordinate
/// has a value; `None` otherwise (nothing to check yet: `simulate` asks for them).
fn initial_state(model: &Model, free: &[Symbol]) -> Option<Vec<(Symbol, f64)>> {
    free.iter().map(|q| model.initial_value(*q).map(|v| (*q, v))).collect()
}

/// At the initial state (every free coordinate given in `[initial]`; `t = t0`): each
/// constraint's gradient with respect to the free coordinates is nonzero, and the gradients
/// are independent (the multipliers are determined). The message gives the state.
pub(crate) fn check_at_start(model: &Model) -> Result<(), ModelError> {
    let problem = &model.problem;
    if problem.constraints.is_empty() {
        return Ok(());
    }
    let free: Vec<Symbol> = problem.particles.iter().flat_map(|p| p.placement.free_coordinates()).collect();
    let Some(state) = initial_state(model, &free) else { return Ok(()) };
    let t0 = model.simulate.t0.as_ref().map_or(0.0, |s| s.value);
    let env = |s: Symbol| {
        if s == problem.time {
            return Some(t0);
        }
        state.iter().find(|(q, _)| *q == s).map(|(_, v)| *v).or_else(|| model.parameter(s).map(|p| p.value))
    };
    let td = TimeDerivative { time: problem.time, coordinates: &free };
    let where_ = |name: &str| {
        model.spans.constraints.iter().find(|(n, _)| n == name).map(|(_, s)| *s).unwrap_or_default()
    };
    let described: Vec<String> = state.iter().map(|(q, v)| format!("{q} = {v}")).collect();
    let described = format!("{}, t = {t0}", described.join(", "));
    let error = |name: &str, message: String, label: &'static str, hint: String| ModelError::Constraint {
        file: model.file.clone(),
        name: name.to_owned(),
        message,
        span: where_(name),
        label,
        hint,
    };
    let mut rows: Vec<(String, Vec<f64>)> = Vec::new();
    for c in &problem.constraints {
        let phi = motus_mechanics::constraints::on_free_coordinates(c, &problem.particles, &td)
            .map_err(|e| error(&c.name, e.to_string(), "here", String::new()))?;
        let mut row = Vec::with_capacity(free.len());
        for q in &free {
            let value = phi.diff(*q).ok().and_then(|d| d.eval(&env).ok());
            let Some(value) = value else {
                return Err(error(
                    &c.name,
                    format!("its gradient has no value at the initial state ({described})"),
                    "no gradient here",
                    "start the motion where the constraint's surface is smooth".into(),
                ));
            };
            row.push(value);
        }
        let scale = row.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if scale <= 1e-12 {
            return Err(error(
                &c.name,
                format!("its gradient vanishes at the initial state ({described})"),
                "gradient 0 there",
                "the reaction acts along the gradient: start where it is nonzero, or write the constraint so that it is (`sqrt(x^2 + y^2) - l` has a gradient where `(x^2 + y^2 - l^2)^2` has none)".into(),
            ));
        }
        rows.push((c.name.clone(), row.iter().map(|v| v / scale).collect()));
    }
    // rank by elimination with partial pivoting on the normalised gradients
    let n = free.len();
    let mut reduced: Vec<Vec<f64>> = Vec::new();
    for (name, row) in &rows {
        let mut r = row.clone();
        for b in &reduced {
            let pivot = (0..n).max_by(|&i, &j| b[i].abs().total_cmp(&b[j].abs())).unwrap_or(0);
            let f = r[pivot] / b[pivot];
            for (x, y) in r.iter_mut().zip(b) {
                *x -= f * y;
            }
        }
        if r.iter().all(|v| v.abs() <= 1e-9) {
            return Err(error(
                name,
                format!("it is dependent on the constraints before it at the initial state ({described})"),
                "dependent here",
                "its gradient is a combination of the others' there, so the multipliers are not determined: remove it, or combine the constraints into independent ones".into(),
            ));
        }
        reduced.push(r);
    }
    Ok(())
}
