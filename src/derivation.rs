//! Which form a model is derived in: the explicit solve `q'' = ...`, or the mass-matrix form
//! `M q'' = f` with the reactions in terms of `q''` — and `--form auto`'s choice between them,
//! shared by `derive`, `simulate` (the library's runs), `codegen` and `report`.
//!
//! `auto` keeps the explicit solve unless some block of the mass matrix couples at least
//! [`AUTO_COUPLED`] accelerations (each depends on every other through `M`) and its determinant
//! may have [`AUTO_DETERMINANT_TERMS`] terms or more (the product over the rows of `M` of their
//! entries' terms, [`determinant_terms_bound`]): there the exact inverse grows steeply (SymPy's
//! `M^-1 f` for the n-link pendulum: 202 operations at n = 2, 1.7 million at n = 6, issue 13),
//! while `M` and `f` stay a few terms per entry. A coupled `M` of one-term entries (the
//! Cartesian Foucault pendulum's, from its constraint: a bound of 18) is solved explicitly, into
//! short results. Fewer than [`AUTO_COUPLED`] free coordinates never pay for the mass-matrix
//! derivation at all.

use motus_expr::{Assumptions, Normalizer, Symbol};
use motus_mechanics::{Component, Coordinate, EquationsOfMotion, MassMatrixForm};
use motus_model::{Model, ModelError, derive_model, derive_model_mass_matrix};

/// The smallest coupled block of `M` for which `--form auto` prints the mass-matrix form.
pub(crate) const AUTO_COUPLED: usize = 3;

/// The smallest [`determinant_terms_bound`] for which `--form auto` prints the mass-matrix form.
pub(crate) const AUTO_DETERMINANT_TERMS: usize = 200;

/// An upper bound of the terms of `det(M)` expanded: the product over the rows of the sum of
/// their entries' terms (numerator terms of the normal form).
pub(crate) fn determinant_terms_bound(form: &MassMatrixForm) -> usize {
    let real = Assumptions::real();
    let mut nz = Normalizer::new(&real);
    form.mass_matrix
        .iter()
        .map(|row| {
            row.iter().filter(|m| !m.is_zero()).map(|m| nz.normalize(m).numerator().len()).sum::<usize>()
        })
        .fold(1usize, usize::saturating_mul)
}

/// A derivation in the form asked for.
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
            Derived::MassMatrix(m) => &m.components,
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

/// `--form auto`: the mass-matrix form when `M` couples [`AUTO_COUPLED`] or more
/// accelerations and its determinant may be long ([`AUTO_DETERMINANT_TERMS`]), else the
/// explicit form. The mass-matrix form is derived first only where it
/// can be chosen (it is the cheaper step).
pub(crate) fn derive_auto(m: &Model) -> Result<Derived, ModelError> {
    if free_coordinate_count(m) >= AUTO_COUPLED {
        let form = derive_model_mass_matrix(m)?;
        if largest_coupled_block(&form) >= AUTO_COUPLED
            && determinant_terms_bound(&form) >= AUTO_DETERMINANT_TERMS
        {
            return Ok(Derived::MassMatrix(form));
        }
    }
    derive_model(m).map(Derived::Explicit)
}

/// The number of free coordinates of a model, before any derivation.
fn free_coordinate_count(m: &Model) -> usize {
    let particles = &m.problem.particles;
    particles
        .iter()
        .map(|p| p.placement.coordinates.iter().filter(|(_, c)| matches!(c, Coordinate::Free)).count())
        .sum()
}
