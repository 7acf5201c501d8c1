//! `[outputs]`: quantities the user names, derived from the state: `height = "l*(1 -
//! cos(phi))"`, or `x_bob = { expr = "l*sin(phi)", unit = "m", about = "..." }`. An output is
//! an expression of `t`, the parameters, and any particle's coordinates (free or fixed) and
//! their rates; the fixed coordinates are put in here, so that [`Output::expr`] is a function
//! of the state and `t` alone (`derive` prints it simplified, `simulate` adds it as a column).
//!
//! Checked here: the name (not taken by a parameter, unknown, coordinate or another output),
//! the names in the expression (a higher derivative, a reaction or an unknown name gets a
//! hint), and its dimension against `unit` where the parameters' units decide it.

use motus_expr::{Ast, Expr, Symbol, TimeDerivative};
use motus_mechanics::quantities;
use motus_mechanics::{Coordinate, Placement, Problem};

use super::{Item, Reader, entries, span, symbol_name};
use crate::Output;
use crate::error::ModelError;

const OUTPUT_KEYS: [&str; 3] = ["expr", "unit", "about"];

impl Reader<'_> {
    /// Read `[outputs]` (the table `item`), with the particles' `placements` for the fixed
    /// coordinates.
    pub(super) fn read_outputs(
        &mut self,
        item: &Item<'_>,
        placements: &[Placement],
    ) -> Result<Vec<Output>, ModelError> {
        let mut out = Vec::new();
        for (k, v) in entries(self.table("outputs", item)?) {
            let name = k.get_ref().to_string();
            let (expr_item, unit, about) = match v.get_ref().as_table() {
                Some(t) => {
                    let (mut expr_item, mut unit, mut about) = (None, None, None);
                    for (ok, ov) in entries(t) {
                        match ok.get_ref().as_ref() {
                            "expr" => expr_item = Some(ov),
                            "unit" => {
                                let text = self.string(&format!("{name}.unit"), ov)?;
                                unit = Some((text.to_owned(), self.unit("output", &name, text, ov)?));
                            }
                            "about" => about = Some(self.string(&format!("{name}.about"), ov)?.to_owned()),
                            _ => {
                                return Err(self.unknown_key(
                                    "key",
                                    ok,
                                    &format!("in output `{name}`"),
                                    &OUTPUT_KEYS,
                                ));
                            }
                        }
                    }
                    let expr_item = expr_item.ok_or_else(|| ModelError::MissingKey {
                        file: self.file.clone(),
                        key: "expr",
                        place: format!("in output `{name}`"),
                        span: span(v),
                        hint: format!(
                            "give the quantity's expression: `{name} = {{ expr = \"l*sin(phi)\" }}`"
                        ),
                    })?;
                    (expr_item, unit, about)
                }
                None => (v, None, None),
            };
            let symbol = symbol_name(&name, 0).ok_or_else(|| ModelError::InvalidName {
                file: self.file.clone(),
                name: name.clone(),
                span: span(k),
            })?;
            self.declare(symbol, "an output", Some(span(k)))?;
            let ast = self.expr(&name, expr_item)?;
            self.check_output_symbols(&ast, &name)?;
            // a built-in quantity's dimension is not a parameter's: its unit is not checked
            let builtin = ast.symbols_with_spans().iter().any(|(s, _)| is_builtin_here(self, *s));
            if let (Some((_, dim)), false) = (&unit, builtin) {
                self.dim_checks.push((ast.clone(), *dim, format!("output `{name}`"), "its unit"));
            }
            let expr = with_fixed_coordinates(&ast.to_expr(), placements, &self.all_free()).map_err(|q| {
                ModelError::UnknownSymbol {
                    file: self.file.clone(),
                    name: q.derivative().to_string(),
                    place: format!("output `{name}`"),
                    span: span(expr_item),
                    hint: format!(
                        "the fixed value of `{q}` has no rate to put in (it cannot be differentiated)"
                    ),
                }
            })?;
            out.push(Output { symbol, expr, span: span(expr_item), unit: unit.map(|(text, _)| text), about });
        }
        Ok(out)
    }

    /// The names of an output: `t`, the parameters, the coordinates and their rates.
    fn check_output_symbols(&self, ast: &Ast, name: &str) -> Result<(), ModelError> {
        for (s, at) in ast.symbols_with_spans() {
            let coordinate = self.all_coordinates().any(|c| c == s.base());
            let ok = (s.order() == 0 && (self.parameter_set.contains(&s) || s == Symbol::new("t")))
                || (coordinate && s.order() <= 1)
                || is_builtin_here(self, s);
            if ok {
                continue;
            }
            let mut names: Vec<String> = self.parameters.iter().map(|p| p.name().to_owned()).collect();
            for c in self.all_coordinates() {
                names.push(c.name().to_owned());
                names.push(c.derivative().to_string());
            }
            names.push("t".into());
            names.extend(quantities::names().into_iter().map(str::to_owned));
            let hint = if coordinate {
                format!("an output is a function of the state: `{s}` is a higher derivative than it may use")
            } else if self.unknowns.contains(&s) {
                format!("`{s}` is an unknown reaction: it is printed and simulated already")
            } else if let Some(near) = motus_expr::suggest::nearest(&s.to_string(), names) {
                format!("did you mean `{near}`?")
            } else {
                "an output is an expression of `t`, the parameters (declare it in [parameters]), the coordinates and their rates"
                    .to_owned()
            };
            return Err(ModelError::UnknownSymbol {
                file: self.file.clone(),
                name: s.to_string(),
                place: format!("output `{name}`"),
                span: at,
                hint,
            });
        }
        Ok(())
    }
}

impl Reader<'_> {
    /// Each built-in quantity an output names (`kinetic_energy`, …, motus_mechanics::quantities)
    /// put in, derived from `problem`; a quantity the model does not have (a force without a
    /// potential) is an error at the output's expression.
    pub(super) fn put_in_builtin_quantities(
        &self,
        outputs: &mut [Output],
        problem: &Problem,
    ) -> Result<(), ModelError> {
        let mut derived: Vec<(Symbol, Expr)> = Vec::new();
        for o in outputs.iter_mut() {
            for s in o.expr.symbols() {
                if !is_builtin_here(self, s) {
                    continue;
                }
                if !derived.iter().any(|(d, _)| *d == s) {
                    let value = quantities::builtin(problem, s.name()).expect("a built-in name").map_err(|e| {
                        ModelError::Mechanics {
                            file: self.file.clone(),
                            message: format!("output `{}`: {e}", o.symbol),
                            span: o.span,
                            hint: Some(
                                "kinetic_energy, the angular momentum and, where the forces have one, potential_energy are derived from the model; write this output as an expression instead".into(),
                            ),
                        }
                    })?;
                    derived.push((s, value));
                }
                let value = &derived.iter().find(|(d, _)| *d == s).expect("derived").1;
                o.expr = o.expr.subs(s, value);
            }
        }
        Ok(())
    }
}

/// Whether `s` names a built-in quantity here: not declared by the model (a parameter, a
/// coordinate or an output of that name is the model's own).
fn is_builtin_here(r: &Reader<'_>, s: Symbol) -> bool {
    s.order() == 0
        && quantities::is_builtin(s.name())
        && !r.parameter_set.contains(&s)
        && !r.all_coordinates().any(|c| c == s)
}

/// `e` with every fixed coordinate and its rate replaced by its value (`r -> l`, `r' -> l'`),
/// over the free coordinates `free`; the fixed coordinate whose rate is named but cannot be
/// differentiated, if one is.
fn with_fixed_coordinates(e: &Expr, placements: &[Placement], free: &[Symbol]) -> Result<Expr, Symbol> {
    let td = TimeDerivative { time: Symbol::new("t"), coordinates: free };
    let mut out = e.clone();
    for p in placements {
        for (q, c) in &p.coordinates {
            if let Coordinate::Fixed(v) = c {
                if out.contains(q.derivative()) {
                    let rate = v.time_derivative(&td).map_err(|_| *q)?;
                    out = out.subs(q.derivative(), &rate);
                }
                out = out.subs(*q, v);
            }
        }
    }
    Ok(out)
}
