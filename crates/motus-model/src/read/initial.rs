//! `[initial]`: the starting value of each free coordinate (`x`) and rate (`x'`), a number or
//! an expression of the parameters in a string (`x = "a"`).

use motus_expr::{Expr, Symbol};

use super::{Item, Key, Reader, Scope, coordinate_dim, entries, span, symbol_name};
use crate::error::ModelError;
use crate::units::Dim;
use crate::{Initial, Parameter, parameter_value};

impl Reader<'_> {
    /// Read `[initial]` (the table `item`): every value at the file's parameter values
    /// (`parameters`), with its expression when it is written as one. Each expression is checked as the rest of the file is: names (parameters
    /// only), divisors, and its dimension (that of the coordinate, over time for a rate).
    pub(super) fn read_initial(
        &mut self,
        item: &Item<'_>,
        parameters: &[Parameter],
    ) -> Result<Vec<Initial>, ModelError> {
        let free = self.all_free();
        let mut out = Vec::new();
        for (k, v) in entries(self.table("initial", item)?) {
            let name = k.get_ref().as_ref();
            let Some(symbol) = symbol_name(name, 1).filter(|s| free.contains(&s.base())) else {
                return Err(ModelError::BadInitial {
                    file: self.file.clone(),
                    name: name.to_owned(),
                    span: span(k),
                    free: free.iter().map(|s| s.name().to_owned()).collect(),
                });
            };
            let at = Some(span(k));
            if v.get_ref().as_str().is_none() {
                out.push(Initial {
                    coordinate: symbol,
                    value: self.number(name, v)?,
                    expression: None,
                    span: at,
                });
                continue;
            }
            let (expr, value) = self.initial_expression(k, v, symbol, parameters)?;
            out.push(Initial { coordinate: symbol, value, expression: Some(expr), span: at });
        }
        Ok(out)
    }

    /// An initial value written as an expression, and its value at `parameters`.
    fn initial_expression(
        &mut self,
        key: &Key<'_>,
        item: &Item<'_>,
        symbol: Symbol,
        parameters: &[Parameter],
    ) -> Result<(Expr, f64), ModelError> {
        let name = key.get_ref().as_ref();
        let ast = self.expr(name, item)?;
        self.check_symbols(&ast, Scope::Initial, &format!("the initial value of `{symbol}`"))?;
        let base = symbol.base();
        let dim = self
            .particles
            .iter()
            .find_map(|p| p.coordinates.iter().position(|c| *c == base).map(|i| coordinate_dim(p.system, i)))
            .unwrap_or(Dim::LENGTH);
        let dim = if symbol.order() == 1 { dim / Dim::TIME } else { dim };
        let what =
            if symbol.order() == 1 { "the dimension of the rate" } else { "the dimension of the coordinate" };
        self.dim_checks.push((ast.clone(), dim, format!("the initial value of `{symbol}`"), what));
        let expr = ast.to_expr();
        let value = expr.eval(&|s| parameter_value(parameters, s)).ok().filter(|v| v.is_finite());
        let Some(value) = value else {
            return Err(ModelError::InitialValue {
                file: self.file.clone(),
                name: symbol.to_string(),
                span: span(item),
            });
        };
        Ok((expr, value))
    }
}
