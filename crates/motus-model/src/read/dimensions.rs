//! The dimension check of every recorded expression, once every unit is known.

use std::collections::BTreeMap;
use std::ops::Div;

use motus_expr::{AstKind, Symbol};
use motus_mechanics::forces::ALL_BASIS_NAMES;

use super::{Reader, coordinate_dim};
use crate::Parameter;
use crate::error::ModelError;
use crate::units::{self, Dim};

impl Reader<'_> {
    /// Check the dimension of every expression recorded in `dim_checks`.
    pub(super) fn check_dimensions(&self, parameters: &[Parameter]) -> Result<(), ModelError> {
        let velocity = Dim::LENGTH.div(Dim::TIME);
        let coordinates: Vec<(Symbol, Dim)> = self
            .particles
            .iter()
            .flat_map(|p| p.coordinates.iter().enumerate().map(|(i, c)| (*c, coordinate_dim(p.system, i))))
            .collect();
        let particle_vectors = self.particle_names();
        let parameter_dims: BTreeMap<Symbol, Option<Dim>> =
            parameters.iter().map(|p| (p.symbol, p.dimension)).collect();
        let dim_of = |kind: &AstKind| -> Option<Dim> {
            let AstKind::Sym(s) = kind else { return None };
            let base = s.base();
            if let Some((_, d)) = coordinates.iter().find(|(c, _)| *c == base) {
                return (0..s.order()).try_fold(*d, |d, _| Some(d.div(Dim::TIME)));
            }
            if s.order() > 0 {
                return None;
            }
            if let Some(d) = parameter_dims.get(s) {
                return *d;
            }
            let name = s.name();
            if name == "t" {
                Some(Dim::TIME)
            } else if ALL_BASIS_NAMES.contains(&name) {
                Some(Dim::NONE)
            } else if name == "speed"
                || name == "vel"
                || name.starts_with("vel_") && particle_vectors.iter().any(|n| n == name)
            {
                Some(velocity)
            } else if name == "pos" || name.starts_with("pos_") && particle_vectors.iter().any(|n| n == name)
            {
                Some(Dim::LENGTH)
            } else {
                None // an unknown reaction: any dimension
            }
        };
        for (ast, expected, place, what) in &self.dim_checks {
            // a plain `0` fits every place
            if ast.to_expr().is_zero() {
                continue;
            }
            if let Err(m) = units::check(ast, *expected, what, &dim_of) {
                return Err(ModelError::Dimension {
                    file: self.file.clone(),
                    place: place.clone(),
                    found: m.found,
                    expected: m.expected,
                    what: m.what,
                    span: m.span,
                });
            }
        }
        Ok(())
    }
}
