//! Implicit holonomic constraints `phi(q, t) = 0` with their Lagrange multipliers.
//!
//! A constraint is an expression of the coordinates (of any particles), the parameters and `t`
//! that must stay 0. Its reaction on particle `p` is `lambda * grad_p(phi)`, the multiplier
//! `lambda` an unknown solved for with the accelerations, `grad_p` the gradient with respect
//! to `p`'s position (frictionless: the reaction is normal to the surface `phi = const`). The
//! equations it adds are the components of that force on each particle's basis, and the row
//! `phi'' = 0` (`phi` differentiated twice along the motion), linear in the `q''`: the joint
//! solve of the accelerations and reactions then gives the multipliers too.
//!
//! On non-Cartesian coordinates the gradient comes through the chain rule. The Newton–Euler
//! rows are components on the system's unit basis `e_j`; with `r(q)` the position and
//! `dr/dq_j = h_j e_j` (the three systems' bases are orthonormal, `h_j` the scale factors:
//! `1, r, 1` cylindrical, `1, r, r sin(theta)` spherical), `d(phi)/d(q_j) = grad(phi) · dr/dq_j
//! = h_j grad(phi) · e_j`, so the component of the reaction on `e_j` is
//! `lambda * (1/h_j) * d(phi)/d(q_j)`. Multiplying the row by `h_j` gives the generalised-force
//! form (`lambda * d(phi)/d(q_j)` added to the generalised force); the two are the same
//! equation, and the row on `e_j` is what the derivation already writes. The partial
//! derivatives are taken with every coordinate of the particle a symbol (fixed ones too: a
//! reaction along a fixed coordinate is part of the force), and fixed coordinates are put in
//! afterwards.

use motus_expr::{Expr, Symbol, TimeDerivative};

use crate::dynamics::{DeriveError, Particle, fixed_values};
use crate::kinematics::Kinematics;
use crate::system::{Geometry, SystemKind, geometry};
use crate::{MechanicsError, Vector};

/// The basis name of the row `phi'' = 0` of a constraint (its `Component::particle` is
/// `constraint NAME`).
pub const CONSTRAINT_ROW: &str = "phi''";

/// An implicit constraint `expr = 0` with its multiplier.
#[derive(Clone, Debug)]
pub struct Constraint {
    pub name: String,
    /// `phi(q, t)`: coordinates of any particles (their own names), parameters and `t`.
    pub expr: Expr,
    /// The unknown `lambda` of the reaction `lambda * grad(phi)`; also one of
    /// [`Problem::unknowns`](crate::Problem::unknowns).
    pub multiplier: Symbol,
}

fn diff_err(e: motus_expr::DiffError) -> DeriveError {
    MechanicsError::Differentiation(e.to_string()).into()
}

/// The reactions of `constraints` on particle `p` (kinematics `k`), each as its components on
/// the particle's basis, named `constraint NAME`: `lambda * grad(phi)` with respect to `p`'s
/// position. `G_X = sum_j (1/h_j) d(phi)/d(q_j) e_j` over a particle's own coordinates is the
/// gradient with respect to its position plus those of every particle placed relative to it
/// (`origin`: their positions move with it, their own coordinates measured from it), so the
/// force on `p` is `lambda * (G_p - sum over p's children C of G_C)`: a rod written in B's
/// coordinates about A pulls A too. A constraint that names none of the coordinates of `p` or
/// of its children exerts no force on it.
pub(crate) fn reactions_on_basis(
    constraints: &[Constraint],
    (p, k): (&Particle, &Kinematics),
    (particles, kinematics): (&[Particle], &[(String, Kinematics)]),
    td: &TimeDerivative<'_>,
) -> Result<Vec<(String, [Expr; 3])>, DeriveError> {
    let children: Vec<(&Particle, &Kinematics)> = particles
        .iter()
        .zip(kinematics)
        .filter(|(c, _)| c.placement.origin.as_deref() == Some(p.name.as_str()))
        .map(|(c, (_, ck))| (c, ck))
        .collect();
    let mut out = Vec::new();
    for c in constraints {
        let own = own_gradient(c, p, k, td)?;
        let mut from_children = Vec::new();
        for (child, ck) in &children {
            if let Some(g) = own_gradient(c, child, ck, td)? {
                let basis = ck.basis.as_ref().expect("own_gradient needs a basis");
                from_children
                    .push(basis[0].scale(&g[0]).add(&basis[1].scale(&g[1])).add(&basis[2].scale(&g[2])));
            }
        }
        if own.is_none() && from_children.is_empty() {
            continue;
        }
        let Some(basis) = &k.basis else {
            return Err(MechanicsError::ConstraintNeedsPosition(c.name.clone()).into());
        };
        let mut on_basis = own.unwrap_or_else(|| std::array::from_fn(|_| Expr::zero()));
        for g in &from_children {
            for (i, e) in basis.iter().enumerate() {
                on_basis[i] = &on_basis[i] - &g.dot(e);
            }
        }
        out.push((format!("constraint {}", c.name), on_basis));
    }
    Ok(out)
}

/// `lambda * G_p` on `p`'s basis (`G_p = sum_j (1/h_j) d(phi)/d(q_j) e_j`, fixed coordinates
/// put in after differentiating); `None` when `phi` names none of `p`'s coordinates.
fn own_gradient(
    c: &Constraint,
    p: &Particle,
    k: &Kinematics,
    td: &TimeDerivative<'_>,
) -> Result<Option<[Expr; 3]>, DeriveError> {
    let coordinates: Vec<Symbol> = p.placement.coordinates.iter().map(|(s, _)| *s).collect();
    if !coordinates.iter().any(|q| c.expr.contains(*q)) {
        return Ok(None);
    }
    if p.placement.system == SystemKind::Intrinsic || k.basis.is_none() {
        return Err(MechanicsError::ConstraintNeedsPosition(c.name.clone()).into());
    }
    let scale = scale_factors(p)?;
    let fixed = fixed_values(&p.placement, td)?;
    let at_fixed = |e: Expr| fixed.iter().fold(e, |acc, (s, v)| acc.subs(*s, v));
    let lambda = Expr::sym(c.multiplier);
    let mut on_basis: [Expr; 3] = std::array::from_fn(|_| Expr::zero());
    for (j, q) in coordinates.iter().enumerate() {
        let d = c.expr.diff(*q).map_err(diff_err)?;
        on_basis[j] = at_fixed(&lambda * &d / scale[j].clone());
    }
    Ok(Some(on_basis))
}

/// `h_j = e_j · dr/dq_j` for each coordinate of `p`'s system, with the coordinates as
/// symbols (before fixing any).
fn scale_factors(p: &Particle) -> Result<[Expr; 3], DeriveError> {
    let symbols: Vec<Expr> = p.placement.coordinates.iter().map(|(s, _)| Expr::sym(*s)).collect();
    let s = p.placement.coordinates[0].0;
    let Geometry::Frame { position, basis } = geometry(p.placement.system, &symbols, None, None, s) else {
        return Err(MechanicsError::ConstraintNeedsPosition(p.name.clone()).into());
    };
    let mut h: [Expr; 3] = std::array::from_fn(|_| Expr::one());
    for (j, (q, _)) in p.placement.coordinates.iter().enumerate() {
        let dr: Vector = position.try_map(|e| e.diff(*q)).map_err(diff_err)?;
        h[j] = motus_expr::Normalizer::new(&motus_expr::Assumptions::real()).normal_expr(&dr.dot(&basis[j]));
    }
    Ok(h)
}

/// `phi` with every particle's fixed coordinates put in, and its second time derivative along
/// the motion: the row `phi'' = 0`.
pub(crate) fn second_derivative(
    c: &Constraint,
    particles: &[Particle],
    td: &TimeDerivative<'_>,
) -> Result<Expr, DeriveError> {
    let phi = on_free_coordinates(c, particles, td)?;
    let d1 = phi.time_derivative(td).map_err(diff_err)?;
    d1.time_derivative(td).map_err(diff_err)
}

/// `phi` as a function of the free coordinates and `t` (fixed coordinates put in).
pub fn on_free_coordinates(
    c: &Constraint,
    particles: &[Particle],
    td: &TimeDerivative<'_>,
) -> Result<Expr, DeriveError> {
    let mut phi = c.expr.clone();
    for p in particles {
        for (s, v) in fixed_values(&p.placement, td)? {
            if s.order() == 0 {
                phi = phi.subs(s, &v);
            }
        }
    }
    Ok(phi)
}
