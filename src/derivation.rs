//! Which form a model is derived in: the explicit solve `q'' = ...`, or the mass-matrix form
//! `M q'' = f` with the reactions in terms of `q''` — and `--form auto`'s choice between them,
//! shared by `derive`, `simulate` (the library's runs), `codegen` and `report`.
//!
//! `auto` keeps the explicit solve unless some block of the mass matrix couples at least
//! [`AUTO_COUPLED`] accelerations (each depends on every other through `M`) and its determinant
//! may have [`AUTO_DETERMINANT_TERMS`] terms or more (the product over the rows of `M` of their
//! entries' terms, [`determinant_terms_reach`]): there the exact inverse grows steeply (SymPy's
//! `M^-1 f` for the n-link pendulum: 202 operations at n = 2, 1.7 million at n = 6, issue 13),
//! while `M` and `f` stay a few terms per entry. A coupled `M` of one-term entries (the
//! Cartesian Foucault pendulum's, from its constraint: a bound of 18) is solved explicitly, into
//! short results. Fewer than [`AUTO_COUPLED`] free coordinates never pay for the mass-matrix
//! derivation at all.

use motus_expr::{Assumptions, Expr, Normalizer, Symbol};
use motus_mechanics::{Component, Coordinate, EquationsOfMotion, MassMatrixForm, SystemKind};
use motus_model::{Model, ModelError, derive_model, derive_model_mass_matrix};
use motus_simplify::{Config, readability_key, simplify};
use serde::Serialize;
use std::collections::BTreeMap;

/// The smallest coupled block of `M` for which `--form auto` prints the mass-matrix form.
pub(crate) const AUTO_COUPLED: usize = 3;

/// The smallest bound of [`determinant_terms_reach`] for which `--form auto` prints the mass-matrix form.
pub(crate) const AUTO_DETERMINANT_TERMS: usize = 200;

/// Whether an upper bound of the terms of `det(M)` expanded reaches `limit`: the product over
/// the rows of the sum of their entries' terms (numerator terms of the normal form). The rows
/// are read until the product reaches `limit` (no row is zero then: each row's sum is at least
/// 1, so the product only grows; at 16 links the first rows decide, where normalising every
/// entry was 4 % of the derivation).
pub(crate) fn determinant_terms_reach(form: &MassMatrixForm, limit: usize) -> bool {
    if form.mass_matrix.iter().any(|row| row.iter().all(Expr::is_zero)) {
        return limit == 0;
    }
    let real = Assumptions::real();
    let mut nz = Normalizer::new(&real);
    let mut product = 1usize;
    for row in &form.mass_matrix {
        if product >= limit {
            return true;
        }
        let terms =
            row.iter().filter(|m| !m.is_zero()).map(|m| nz.normalize(m).numerator().len()).sum::<usize>();
        product = product.saturating_mul(terms);
    }
    product >= limit
}

/// A derivation in the form asked for (derive's output, and what a run integrates).
#[derive(Clone, Debug)]
pub(crate) enum Derived {
    Explicit(EquationsOfMotion),
    MassMatrix(MassMatrixForm),
}

impl Derived {
    pub(crate) fn free_coordinates(&self) -> &[Symbol] {
        match self {
            Derived::Explicit(e) => &e.free_coordinates,
            Derived::MassMatrix(m) => &m.free_coordinates,
        }
    }

    pub(crate) fn components(&self) -> &[Component] {
        match self {
            Derived::Explicit(e) => &e.components,
            Derived::MassMatrix(m) => m.components(),
        }
    }
}

/// The size of the largest block of accelerations that `M` couples (rows and columns joined
/// where an entry is not zero).
pub(crate) fn largest_coupled_block(form: &MassMatrixForm) -> usize {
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

/// The forms of one model, each derived at most once: what `--form auto`, the analysis's
/// choice ([`crate::analysis::choose_form_in`]) and a simulation ask for is derived the first
/// time and shared after (`motus report` needs all three). [`Forms::derivations`] counts the
/// derivations done.
pub(crate) struct Forms<'a> {
    model: &'a Model,
    explicit: Option<Result<EquationsOfMotion, ModelError>>,
    mass_matrix: Option<Result<MassMatrixForm, ModelError>>,
    derivations: usize,
}

impl<'a> Forms<'a> {
    pub(crate) fn new(model: &'a Model) -> Forms<'a> {
        Forms { model, explicit: None, mass_matrix: None, derivations: 0 }
    }

    pub(crate) fn model(&self) -> &'a Model {
        self.model
    }

    /// The explicit solve (derived on first use).
    pub(crate) fn explicit(&mut self) -> Result<&EquationsOfMotion, ModelError> {
        if self.explicit.is_none() {
            self.derivations += 1;
            self.explicit = Some(derive_model(self.model));
        }
        self.explicit.as_ref().expect("just derived").as_ref().map_err(Clone::clone)
    }

    /// The mass-matrix form (derived on first use).
    pub(crate) fn mass_matrix(&mut self) -> Result<&MassMatrixForm, ModelError> {
        if self.mass_matrix.is_none() {
            self.derivations += 1;
            self.mass_matrix = Some(derive_model_mass_matrix(self.model));
        }
        self.mass_matrix.as_ref().expect("just derived").as_ref().map_err(Clone::clone)
    }

    /// How many derivations (explicit or mass-matrix) were done.
    pub(crate) fn derivations(&self) -> usize {
        self.derivations
    }

    /// `--form auto`: the mass-matrix form when `M` couples [`AUTO_COUPLED`] or more
    /// accelerations and its determinant may be long ([`AUTO_DETERMINANT_TERMS`]), else the
    /// explicit form. The mass-matrix form is derived first only where it can be chosen (it
    /// is the cheaper step): [`AUTO_COUPLED`] free coordinates or more, and `M` not diagonal
    /// by [`mass_matrix_may_couple`].
    pub(crate) fn auto(&mut self) -> Result<Derived, ModelError> {
        if free_coordinate_count(self.model) >= AUTO_COUPLED && mass_matrix_may_couple(self.model) {
            let form = self.mass_matrix()?;
            if largest_coupled_block(form) >= AUTO_COUPLED
                && determinant_terms_reach(form, AUTO_DETERMINANT_TERMS)
            {
                return Ok(Derived::MassMatrix(form.clone()));
            }
        }
        self.explicit().cloned().map(Derived::Explicit)
    }
}

/// `--form auto`'s form of `m` ([`Forms::auto`]).
pub(crate) fn derive_auto(m: &Model) -> Result<Derived, ModelError> {
    Forms::new(m).auto()
}

/// Whether `M` may couple two accelerations, decided from the model before any derivation.
/// `false` is a proof that `M` is diagonal: with fewer than two free coordinates; or when no
/// particle is placed relative to another, none is intrinsic (its path mixes the directions),
/// no fixed coordinate depends on a coordinate and there are no implicit constraints. Then
/// each component of the acceleration on the orthogonal basis names only its own coordinate's
/// `q''` (Cartesian, cylindrical, spherical; frames add terms in `q` and `q'` only), the rows
/// of the fixed coordinates name none, so the reactions, which those rows alone determine (the
/// solve is block triangular), bring no `q''` into the free rows.
pub fn mass_matrix_may_couple(model: &Model) -> bool {
    let problem = &model.problem;
    if free_coordinate_count(model) < 2 {
        return false;
    }
    if !problem.constraints.is_empty() {
        return true;
    }
    let coordinates: Vec<Symbol> =
        problem.particles.iter().flat_map(|p| p.placement.coordinates.iter().map(|(q, _)| *q)).collect();
    problem.particles.iter().any(|p| {
        let placement = &p.placement;
        placement.origin.is_some()
            || placement.system == SystemKind::Intrinsic
            || placement.coordinates.iter().any(|(_, c)| match c {
                Coordinate::Free => false,
                Coordinate::Fixed(e) => e.symbols().iter().any(|s| coordinates.contains(&s.base())),
            })
    })
}

/// The number of free coordinates of a model, before any derivation.
fn free_coordinate_count(m: &Model) -> usize {
    let particles = &m.problem.particles;
    particles
        .iter()
        .map(|p| p.placement.coordinates.iter().filter(|(_, c)| matches!(c, Coordinate::Free)).count())
        .sum()
}

// ----- the derivation's JSON document (`motus derive --format json`) ------------------------

/// Each `[outputs]` quantity of `m` and its expression, in the order of the file: simplified
/// as the equations are (the factored normal form and the presentation stage), or as written
/// when that reads shorter (derive's text, LaTeX and JSON, and the report).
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

/// One model's derivation as a JSON document (`motus derive --format json`); field order is
/// key order, expressions in motus's text syntax.
#[derive(Serialize)]
pub(crate) struct DerivedJson {
    model: String,
    source: String,
    system: String,
    free_coordinates: Vec<String>,
    /// `"mass-matrix"` for that form (absent for the explicit one, whose output is unchanged).
    #[serde(skip_serializing_if = "Option::is_none")]
    form: Option<&'static str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    equations: Option<Vec<EquationJson>>,
    /// The mass-matrix form: the columns' accelerations, `M` row by row, and `f`.
    #[serde(skip_serializing_if = "Option::is_none")]
    accelerations: Option<Vec<String>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    mass_matrix: Option<Vec<Vec<String>>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    forcing: Option<Vec<String>>,
    reactions: Vec<NamedExprJson>,
    /// `[outputs]`, by name (absent without them, so that other models' output is unchanged).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    outputs: Vec<NamedExprJson>,
    parameters: BTreeMap<String, f64>,
}

#[derive(Serialize)]
struct EquationJson {
    coordinate: String,
    lhs: String,
    rhs: String,
}

#[derive(Serialize)]
struct NamedExprJson {
    name: String,
    expr: String,
}

impl DerivedJson {
    pub(crate) fn new(m: &Model, derived: &Derived) -> DerivedJson {
        let named = |name: Symbol, e: &Expr| NamedExprJson { name: name.to_string(), expr: e.to_string() };
        let (equations, form, reactions) = match derived {
            Derived::Explicit(eom) => (Some(eom), None, &eom.reactions),
            Derived::MassMatrix(form) => (None, Some(form), &form.reactions),
        };
        let mut systems: Vec<&str> = Vec::new();
        for p in &m.problem.particles {
            if !systems.contains(&p.placement.system.name()) {
                systems.push(p.placement.system.name());
            }
        }
        DerivedJson {
            model: m.name.clone(),
            source: m.source.clone(),
            system: systems.join(", "),
            free_coordinates: derived.free_coordinates().iter().map(|s| s.to_string()).collect(),
            form: form.map(|_| "mass-matrix"),
            equations: equations.map(|eom| {
                eom.equations
                    .iter()
                    .map(|e| EquationJson {
                        coordinate: e.coordinate.to_string(),
                        lhs: e.coordinate.derivative().derivative().to_string(),
                        rhs: e.rhs.to_string(),
                    })
                    .collect()
            }),
            accelerations: form.map(|f| f.accelerations().iter().map(Symbol::to_string).collect()),
            mass_matrix: form
                .map(|f| f.mass_matrix.iter().map(|row| row.iter().map(Expr::to_string).collect()).collect()),
            forcing: form.map(|f| f.forcing.iter().map(Expr::to_string).collect()),
            reactions: reactions.iter().map(|r| named(r.name, &r.expr)).collect(),
            outputs: outputs(m).iter().map(|(name, e)| named(*name, e)).collect(),
            parameters: m.parameters.iter().map(|p| (p.symbol.to_string(), p.value)).collect(),
        }
    }
}
