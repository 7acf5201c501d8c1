//! The mass-matrix form of linked particles by projection on the partial velocities (Kane's
//! method, d'Alembert's principle, still the Newton–Euler law of each particle).
//!
//! Every coordinate `u` of every particle, free or fixed, moves the particles by the partial
//! velocities `dv_p/du'` (its own particle's, and those of the particles placed relative to it,
//! down the `origin` tree). The component rows `A_c R = b_c` (`b_c = F_c - m a_c`, the
//! accelerations `q''` kept as symbols) summed with the weights `w_uc = dv_p/du' · e_c` give one
//! row per coordinate: `G_u = sum_c w_uc row_c`. The weights are polynomials (no divisor), so
//! `G_u` is defined wherever the components are. A reaction along a fixed coordinate's basis
//! vector, or a rod's tension acting on both particles it links, does no work on a free
//! coordinate's motion: its coefficient in `G_u` is zero, and `0 = G_u` is row `u` of
//! `M q'' = f` with `M_uv = sum_p m_p (dv_p/du') · (dv_p/dv')` (for the n-link pendulum
//! `M_ij = sum_(k >= max(i,j)) m_k l_i l_j cos(phi_i - phi_j)`: no growth with the number of
//! links). A fixed coordinate's row holds its reaction (the n-link pendulum's `T_i`: the law of
//! the links below rod i along `e_r_i`), read off as in `read_reactions`. When a free row still
//! names a reaction, a fixed row names none but is not `0 = 0`, or the rows leave a reaction
//! undetermined, [`project`] gives `None` and the elimination over the components decides.

use motus_expr::linsolve::Row;
use motus_expr::{Expr, NormalForm, Normalizer, Symbol, TimeDerivative};

use crate::MechanicsError;
use crate::dynamics::{DeriveError, Particle, Problem, fixed_values};
use crate::kinematics::{Coordinate, Placement, kinematics_of_particles};
use crate::system::SystemKind;

/// `M`, `f` and the reactions by projection, with the angle each row and each reaction is best
/// read against (see [`crate::relative_angles::written_relative_to`]).
pub(super) struct Projected {
    pub matrix_and_reactions: super::MatrixAndReactions,
    /// The free azimuths of the cylindrical particles.
    pub angles: Vec<Symbol>,
    /// Per row of `M` (and entry of `f`): the azimuth of its coordinate's particle.
    pub row_references: Vec<Option<Symbol>>,
    /// Per reaction: the azimuth of the particle of the fixed coordinate it is read from.
    pub reaction_references: Vec<Option<Symbol>>,
}

/// The mass-matrix form of `problem` by projection on the partial velocities, from its
/// component rows `rows` (three per particle, in particle and basis order: the caller passes
/// them only when there is no implicit constraint). `None` when the projection does not apply
/// (see the module's comment).
pub(super) fn project(
    problem: &Problem,
    nz: &mut Normalizer<'_>,
    rows: &[Row<'static>],
    free: &[Symbol],
    reactions: &[Symbol],
) -> Result<Option<Projected>, DeriveError> {
    let particles = &problem.particles;
    if !problem.constraints.is_empty()
        || rows.len() != 3 * particles.len()
        || particles.iter().any(|p| p.placement.system == SystemKind::Intrinsic)
    {
        return Ok(None);
    }
    // every coordinate free: the partial velocities along the fixed ones too
    let relaxed = relaxed_placements(particles);
    let named: Vec<(&str, &Placement)> = particles.iter().map(|p| p.name.as_str()).zip(&relaxed).collect();
    let kinematics = kinematics_of_particles(&named, &problem.frame, problem.time, nz)?;
    // the fixed coordinates' values (their rates do not enter: a velocity is linear in the rates)
    let mut fixed: Vec<(Symbol, Expr)> = Vec::new();
    // each coordinate, whether it is free, and its particle's free azimuth
    let mut coordinates: Vec<(Symbol, bool, Option<Symbol>)> = Vec::new();
    let td = TimeDerivative { time: problem.time, coordinates: free };
    for p in particles {
        fixed.extend(fixed_values(&p.placement, &td)?);
        let azimuth = match (p.placement.system, p.placement.coordinates.get(1)) {
            (SystemKind::Cylindrical, Some((phi, Coordinate::Free))) => Some(*phi),
            _ => None,
        };
        coordinates.extend(
            p.placement.coordinates.iter().map(|(q, c)| (*q, matches!(c, Coordinate::Free), azimuth)),
        );
    }
    let angles: Vec<Symbol> = coordinates.iter().filter_map(|(_, _, a)| *a).fold(Vec::new(), |mut v, a| {
        if !v.contains(&a) {
            v.push(a);
        }
        v
    });
    let mut row_references = Vec::with_capacity(free.len());
    let mut reaction_references: Vec<Option<Symbol>> = vec![None; reactions.len()];
    let zero = nz.normalize(&Expr::zero());
    let mut matrix_rows = Vec::with_capacity(free.len());
    let mut reaction_rows: Vec<Row<'static>> = Vec::new();
    for (u, is_free, azimuth) in &coordinates {
        let rate = u.derivative();
        let mut coeffs: Vec<Option<NormalForm>> = vec![None; reactions.len()];
        let mut rhs = zero.clone();
        for (p, k) in kinematics.iter().enumerate() {
            for (c, v) in k.velocity_components.iter().enumerate() {
                let w = v.diff(rate).map_err(|e| MechanicsError::Differentiation(e.to_string()))?;
                if w.is_zero() {
                    continue;
                }
                let w = nz.normalize(&fixed.iter().fold(w, |w, (q, value)| w.subs(*q, value)));
                if w.is_zero() {
                    continue;
                }
                let row = &rows[3 * p + c];
                for (acc, a) in coeffs.iter_mut().zip(&row.coeffs) {
                    if let Some(a) = a {
                        let t = nz.mul(&w, a);
                        *acc = Some(match acc.take() {
                            Some(x) => nz.add(&x, &t),
                            None => t,
                        });
                    }
                }
                let t = nz.mul(&w, &row.rhs);
                rhs = nz.add(&rhs, &t);
            }
        }
        for x in &mut coeffs {
            if x.as_ref().is_some_and(NormalForm::is_zero) {
                *x = None;
            }
        }
        let names_a_reaction = coeffs.iter().any(Option::is_some);
        match (is_free, names_a_reaction) {
            // a reaction that works on a free coordinate's motion: not this route
            (true, true) => return Ok(None),
            (true, false) => {
                matrix_rows.push(rhs);
                row_references.push(*azimuth);
            }
            (false, true) => {
                for (reference, c) in reaction_references.iter_mut().zip(&coeffs) {
                    if reference.is_none() && c.is_some() {
                        *reference = *azimuth;
                    }
                }
                reaction_rows.push(Row { coeffs, rhs: std::borrow::Cow::Owned(rhs) });
            }
            // a fixed direction with nothing to hold it, unless nothing pushes along it either
            (false, false) if rhs.is_zero() => {}
            (false, false) => return Ok(None),
        }
    }
    let accelerations: Vec<Symbol> = free.iter().map(|q| q.derivative().derivative()).collect();
    let mut out = Vec::with_capacity(matrix_rows.len());
    for g in matrix_rows {
        let g_expr = g.to_expr();
        let mut m_row = Vec::with_capacity(accelerations.len());
        for a in &accelerations {
            let d = g_expr.diff(*a).map_err(|e| MechanicsError::Differentiation(e.to_string()))?;
            m_row.push(nz.normalize(&-d));
        }
        if m_row.iter().all(NormalForm::is_zero) {
            return Ok(None);
        }
        let f = accelerations.iter().fold(g_expr, |acc, a| acc.subs(*a, &Expr::zero()));
        out.push((m_row, nz.normalize(&f)));
    }
    match super::read_reactions(nz, &reaction_rows, reactions) {
        Ok(values) => Ok(Some(Projected {
            matrix_and_reactions: (out, values),
            angles,
            row_references,
            reaction_references,
        })),
        Err(DeriveError::Underdetermined { .. }) => Ok(None),
        Err(e) => Err(e),
    }
}

/// Each particle's placement with every coordinate free: its partial velocities are then
/// along the fixed coordinates too (the directions of the reactions).
pub(super) fn relaxed_placements(particles: &[Particle]) -> Vec<Placement> {
    particles
        .iter()
        .map(|p| {
            let mut r = p.placement.clone();
            for (_, c) in &mut r.coordinates {
                *c = Coordinate::Free;
            }
            r
        })
        .collect()
}
