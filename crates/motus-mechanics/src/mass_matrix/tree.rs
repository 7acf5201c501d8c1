//! The mass-matrix form of particles placed one relative to another (a chain or a tree of
//! `origin`s: the n-link pendulum) from per-particle pieces, never from whole rows.
//!
//! With `v_p = sum_(a <= p) v~_a` (`v~_a` the particle's own velocity relative to its origin;
//! `a <= p` when `a` is `p` or one of its origins, down the tree) and likewise
//! `a_p = sum_(b <= p) a~_b`, a coordinate `u` of particle `a` moves exactly the particles
//! `p >= a`, all with one partial velocity `w_u = dv~_a/du'`. Kane's row of projection.rs,
//! `G_u = sum_p w_u . (F_p - m_p a_p)`, is then
//! `G_u = w_u . sum_(p >= a) F_p - sum_b mu(a, b) (w_u . a~_b)`, with `mu(a, b)` the mass of
//! the particles at or below the lower of `a` and `b` (zero when neither is below the other):
//! the n-link pendulum's `S_max(a,b) = m_max(a,b) + … + m_n`. Each `w_u . a~_b` is a dot
//! product of two per-particle vectors (`l_a l_b (phi_b'' cos(phi_b - phi_a) - phi_b'^2
//! sin(phi_b - phi_a))`), normalised and simplified alone (where every basis is turned about
//! `k` by one angle, built directly in the angle difference: turning.rs), multiplied by `mu`
//! written as the sum of the masses; the pieces with the same `mu` are summed, their whole
//! common factors taken out, never normalised as one: `O(n^2)` small pieces where a whole row
//! of the n-link pendulum is `O(n^2)` terms (`O(n^3)` for the form). `M_uk = mu(a, b) (w_u . w_k)`, symmetric
//! by construction. A reaction is read off its fixed coordinate's row when that row names it
//! alone with a constant coefficient (a rod's tension along its own `e_r`).
//!
//! It applies to an inertial frame, constant masses, no implicit constraint, no intrinsic
//! coordinates and fixed values that name no coordinate; otherwise (or when a free row names a
//! reaction, or the reactions are not read one per row) [`tree_form`] gives `None` and the
//! projection of whole rows decides. Every step is an identity: the same `M`, `f` and
//! reactions as projection.rs's, as functions.

use std::collections::HashMap;

use motus_expr::{BigRational, Expr, Kind, Normalizer, Symbol, TimeDerivative};

use super::kernels::{common_factors_out, factored_or_simplified, matrix_entry};
use super::turning::{Differences, OnTurnedBasis, Turned, basis_angle, on_turned_basis, turned_dot};
use crate::MechanicsError;
use crate::dynamics::{DeriveError, Problem, fixed_values, particle_loads};
use crate::kinematics::{Coordinate, Kinematics, own_motion};
use crate::relative_angles::written_relative_to;
use crate::system::SystemKind;
use crate::vector::Vector;

/// `M`, `f` and the reactions' values, simplified.
pub(super) struct TreeForm {
    pub mass_matrix: Vec<Vec<Expr>>,
    pub forcing: Vec<Expr>,
    pub reactions: Vec<Expr>,
}

/// A value as pieces: `sum_g mass_g * sum(pieces_g)` plus the pieces with no mass factor.
struct Pieces {
    /// `(lower particle, written pieces)`: the group's factor is the mass at or below it.
    groups: Vec<(usize, Vec<Expr>)>,
    /// Written pieces with no mass factor of their own (the forces').
    loose: Vec<Expr>,
}

fn diff_err(e: impl ToString) -> DeriveError {
    MechanicsError::Differentiation(e.to_string()).into()
}

/// The mass-matrix form of `problem` from per-particle pieces (see the module's comment), or
/// `None` when it does not apply. `all` are the particles' kinematics (by name, in particle
/// order), `free` the free coordinates in particle order; `factored` and `simplified` write a
/// normal form (the factoring pass; the whole simplifier).
pub(super) fn tree_form(
    problem: &Problem,
    all: &[(String, Kinematics)],
    nz: &mut Normalizer<'_>,
    free: &[Symbol],
    factored: &dyn Fn(&mut Normalizer<'_>, &Expr) -> Expr,
    simplified: &dyn Fn(&mut Normalizer<'_>, &Expr) -> Expr,
) -> Result<Option<TreeForm>, DeriveError> {
    let particles = &problem.particles;
    let frame = &problem.frame;
    if !problem.constraints.is_empty()
        || !frame.is_inertial()
        || frame.name.is_some()
        || frame.parent.is_some()
        || particles.iter().any(|p| p.placement.system == SystemKind::Intrinsic)
    {
        return Ok(None);
    }
    let coordinates: Vec<Symbol> =
        particles.iter().flat_map(|p| p.placement.coordinates.iter().map(|(q, _)| *q)).collect();
    let names_a_coordinate = |e: &Expr| e.symbols().iter().any(|s| coordinates.contains(&s.base()));
    let fixed_names_a_coordinate = particles.iter().any(|p| {
        p.placement
            .coordinates
            .iter()
            .any(|(_, c)| matches!(c, Coordinate::Fixed(e) if names_a_coordinate(e)))
    });
    if fixed_names_a_coordinate {
        return Ok(None);
    }
    let origins: Vec<Option<usize>> = particles
        .iter()
        .map(|p| p.placement.origin.as_ref().and_then(|o| particles.iter().position(|q| &q.name == o)))
        .collect();
    if particles.iter().zip(&origins).any(|(p, o)| p.placement.origin.is_some() && o.is_none()) {
        return Ok(None);
    }
    // each particle's own velocity with every coordinate free (the partial velocities along
    // the fixed ones too) and its own acceleration, the parts the kinematics sum down the tree
    // (each used through a normal form: the same as the difference of the sums')
    let relaxed = super::projection::relaxed_placements(particles);
    let n = particles.len();
    let mut own_velocity = Vec::with_capacity(n);
    let mut own_acceleration = Vec::with_capacity(n);
    for (p, r) in particles.iter().zip(&relaxed) {
        let (Some((v, _)), Some((_, a))) =
            (own_motion(r, problem.time)?, own_motion(&p.placement, problem.time)?)
        else {
            return Ok(None);
        };
        own_velocity.push(v);
        own_acceleration.push(a.map(|c| nz.normal_expr(c)));
    }
    // every basis turned about `k` by one angle (planar chains, a cart): the pieces from the
    // vectors on their own bases, in the angle differences (turning.rs); otherwise on `i, j, k`
    let angles: Vec<Symbol> = particles.iter().filter_map(|p| basis_angle(&p.placement).flatten()).collect();
    let turned_accelerations: Option<Vec<OnTurnedBasis>> = particles
        .iter()
        .zip(&own_acceleration)
        .map(|(p, a)| {
            let t = on_turned_basis(nz, a, basis_angle(&p.placement)?);
            (!t.names_an_angle(&angles)).then_some(t)
        })
        .collect();
    let mut differences = Differences::default();
    let td = TimeDerivative { time: problem.time, coordinates: free };
    let mut fixed: Vec<(Symbol, Expr)> = Vec::new();
    for p in particles {
        fixed.extend(fixed_values(&p.placement, &td)?);
    }
    let mut masses = Vec::with_capacity(n);
    let mut forces: Vec<Vec<Vector>> = Vec::with_capacity(n);
    for (index, p) in particles.iter().enumerate() {
        let (mass, loads) = particle_loads((index, p), &all[index].1, all, &td, &problem.assumptions)?;
        if names_a_coordinate(&mass) || mass.symbols().contains(&problem.time) {
            return Ok(None);
        }
        masses.push(mass);
        forces.push(loads.into_iter().map(|(_, v)| v).collect());
    }
    // `at_or_above[p]`: p and its origins, up the tree
    let at_or_above: Vec<Vec<usize>> = (0..n)
        .map(|p| {
            let mut up = vec![p];
            while let Some(o) = origins[*up.last().expect("p")] {
                if up.contains(&o) {
                    break;
                }
                up.push(o);
            }
            up
        })
        .collect();
    let at_or_below: Vec<Vec<usize>> =
        (0..n).map(|a| (0..n).filter(|p| at_or_above[*p].contains(&a)).collect()).collect();
    // the mass at or below each particle, written as the sum of the masses
    let mass_below: Vec<Expr> =
        at_or_below.iter().map(|ps| Expr::add(ps.iter().map(|p| masses[*p].clone()).collect())).collect();
    let mass_below_normal: Vec<Expr> = mass_below.iter().map(|m| nz.normal_expr(m)).collect();

    let reactions = &problem.unknowns;
    let accelerations: Vec<Symbol> = free.iter().map(|q| q.derivative().derivative()).collect();
    let at_rest_in_accelerations = |nz: &mut Normalizer<'_>, e: &Expr| {
        nz.normal_expr(&accelerations.iter().fold(e.clone(), |e, a| e.subs(*a, &Expr::zero())))
    };
    // a small piece against its row's link: factored, the whole simplifier only for a sum
    let small = |nz: &mut Normalizer<'_>, x: &Expr| factored_or_simplified(nz, x, factored, simplified);
    let write = |nz: &mut Normalizer<'_>, e: &Expr, reference: Option<Symbol>| match reference {
        Some(r) => written_relative_to(nz, e, r, &angles, &small),
        None => small(nz, e),
    };
    // a piece: written against its row's link already (turned), or by shifting its angles
    let write_piece = |nz: &mut Normalizer<'_>, piece: &Piece, reference: Option<Symbol>| match piece {
        Piece::Turned(t) => t.written(nz, &small),
        Piece::OnAxes(e) => write(nz, e, reference),
    };
    let owner_of =
        |q: Symbol| particles.iter().position(|p| p.placement.coordinates.iter().any(|(c, _)| *c == q));

    let mut entries: HashMap<(usize, Expr), Expr> = HashMap::new();
    let mut mass_matrix = Vec::with_capacity(free.len());
    let mut forcing = Vec::with_capacity(free.len());
    let mut reaction_values: Vec<Option<Expr>> = vec![None; reactions.len()];
    for (a, p) in particles.iter().enumerate() {
        let azimuth = match (p.placement.system, p.placement.coordinates.get(1)) {
            (SystemKind::Cylindrical, Some((phi, Coordinate::Free))) => Some(*phi),
            _ => None,
        };
        for (u, c) in &p.placement.coordinates {
            let is_free = matches!(c, Coordinate::Free);
            let rate = u.derivative();
            let w = own_velocity[a].try_map(|v| {
                let d = v.diff(rate).map_err(diff_err)?;
                Ok::<Expr, DeriveError>(
                    nz.normal_expr(&fixed.iter().fold(d, |d, (q, value)| d.subs(*q, value))),
                )
            })?;
            if w.is_zero() {
                if is_free {
                    return Ok(None);
                }
                continue;
            }
            // w_u . (the forces on the particles it moves), the reactions' coefficients read off
            let force = nz.normal_expr(&Expr::add(
                at_or_below[a].iter().flat_map(|q| forces[*q].iter().map(|f| w.dot(f))).collect(),
            ));
            let mut coefficients = Vec::new();
            let force_symbols = force.symbols();
            for (k, r) in reactions.iter().enumerate() {
                if force_symbols.binary_search(r).is_err() {
                    continue;
                }
                let d = force.diff(*r).map_err(diff_err)?;
                let d = nz.normal_expr(&d);
                if !d.is_zero() {
                    coefficients.push((k, d));
                }
            }
            let rest =
                nz.normal_expr(&reactions.iter().fold(force.clone(), |e, r| e.subs(*r, &Expr::zero())));
            let rest_symbols = rest.symbols();
            if coefficients.iter().any(|(_, d)| names_a_reaction_or(d, reactions, &accelerations))
                || rest_symbols.iter().any(|s| accelerations.contains(s))
            {
                return Ok(None);
            }
            // w_u . a~_b for the particles b above and below a, with their mass
            let turned_w = turned_accelerations.as_ref().and_then(|_| {
                let t = on_turned_basis(nz, &w, basis_angle(&p.placement)?);
                (!t.names_an_angle(&angles)).then_some(t)
            });
            let mut inertia: Vec<(usize, usize, Piece)> = Vec::new();
            let below = at_or_below[a].iter().filter(|b| **b != a);
            for &b in at_or_above[a].iter().chain(below) {
                let lower = if at_or_above[a].contains(&b) { a } else { b };
                let d = match (&turned_w, &turned_accelerations) {
                    (Some(tw), Some(ta)) => {
                        let t = turned_dot(nz, &mut differences, tw, &ta[b], azimuth);
                        debug_assert_eq!(
                            nz.normal_expr(&t.in_angles()),
                            nz.normal_expr(&w.dot(&own_acceleration[b])),
                            "the turned piece w . a~_{b} is the dot product on i, j, k"
                        );
                        Piece::Turned(t)
                    }
                    _ => Piece::OnAxes(nz.normal_expr(&w.dot(&own_acceleration[b]))),
                };
                if !d.form().is_zero() {
                    inertia.push((lower, b, d));
                }
            }
            if is_free {
                if !coefficients.is_empty() {
                    return Ok(None);
                }
                let mut row = Vec::with_capacity(free.len());
                for (q, acc) in free.iter().zip(&accelerations) {
                    let Some(b) = owner_of(*q) else { return Ok(None) };
                    let entry = match inertia.iter().find(|(_, c, _)| *c == b) {
                        None => Expr::zero(),
                        Some((lower, _, d)) => {
                            // a turned entry against the angle with the last name (matrix_entry's)
                            let d = match (d, &turned_w, &turned_accelerations) {
                                (Piece::Turned(t), Some(tw), Some(ta)) => {
                                    let reference = entry_reference(tw.angle, ta[b].angle);
                                    if reference == azimuth {
                                        Piece::Turned(t.clone())
                                    } else {
                                        Piece::Turned(turned_dot(nz, &mut differences, tw, &ta[b], reference))
                                    }
                                }
                                (d, _, _) => d.clone(),
                            };
                            let inner = nz.normal_expr(&d.form().diff(*acc).map_err(diff_err)?);
                            if inner.is_zero() {
                                Expr::zero()
                            } else if let Some(e) = entries.get(&(*lower, inner.clone())) {
                                e.clone()
                            } else {
                                let written = match &d {
                                    Piece::Turned(t) => t.with_form(inner.clone()).written(nz, &small),
                                    Piece::OnAxes(_) => {
                                        matrix_entry(nz, &inner, &angles, factored, simplified)
                                    }
                                };
                                let e = times(&mass_below[*lower], written);
                                entries.insert((*lower, inner), e.clone());
                                e
                            }
                        }
                    };
                    row.push(entry);
                }
                if row.iter().all(Expr::is_zero) {
                    return Ok(None);
                }
                mass_matrix.push(row);
                // f_u = w_u . F - sum mu (w_u . a~_b), at q'' = 0
                let mut pieces = Pieces { groups: Vec::new(), loose: Vec::new() };
                if !rest.is_zero() {
                    pieces.loose.push(write(nz, &rest, azimuth));
                }
                for (lower, _, d) in &inertia {
                    let d0 = d.with_form(at_rest_in_accelerations(nz, &-d.form().clone()));
                    if !d0.form().is_zero() {
                        let x = write_piece(nz, &d0, azimuth);
                        pieces.push(*lower, x);
                    }
                }
                forcing.push(pieces.joined(nz, &mass_below, &mass_below_normal));
                continue;
            }
            // a fixed coordinate's row: `0 = c T + rest - sum mu d` names its reaction alone
            match coefficients.as_slice() {
                [] => {
                    if !rest.is_zero() || !inertia.is_empty() {
                        return Ok(None);
                    }
                }
                [(k, c)] => {
                    let Some(c) = c.as_num().cloned() else { return Ok(None) };
                    if reaction_values[*k].is_some() {
                        return Ok(None);
                    }
                    // T = (sum mu d - rest) / c
                    let scale = Expr::num(BigRational::from_integer(1.into()) / c);
                    let mut pieces = Pieces { groups: Vec::new(), loose: Vec::new() };
                    if !rest.is_zero() {
                        let x = nz.normal_expr(&(-(scale.clone() * rest.clone())));
                        pieces.loose.push(write(nz, &x, azimuth));
                    }
                    for (lower, _, d) in &inertia {
                        let x = d.with_form(nz.normal_expr(&(scale.clone() * d.form().clone())));
                        let x = write_piece(nz, &x, azimuth);
                        pieces.push(*lower, x);
                    }
                    reaction_values[*k] = Some(pieces.joined(nz, &mass_below, &mass_below_normal));
                }
                _ => return Ok(None),
            }
        }
    }
    let Some(reactions) = reaction_values.into_iter().collect::<Option<Vec<Expr>>>() else { return Ok(None) };
    if mass_matrix.len() != free.len() {
        return Ok(None);
    }
    Ok(Some(TreeForm { mass_matrix, forcing, reactions }))
}

/// A piece `w_u . a~_b`: a normal form in its row's angle difference (turning.rs), or on
/// `i, j, k` (written by shifting its angles).
#[derive(Clone)]
enum Piece {
    Turned(Turned),
    OnAxes(Expr),
}

impl Piece {
    fn form(&self) -> &Expr {
        match self {
            Piece::Turned(t) => &t.form,
            Piece::OnAxes(e) => e,
        }
    }

    /// Another normal form in the same angles (the same difference when turned).
    fn with_form(&self, form: Expr) -> Piece {
        match self {
            Piece::Turned(t) => Piece::Turned(t.with_form(form)),
            Piece::OnAxes(_) => Piece::OnAxes(form),
        }
    }
}

/// The angle an entry of `M` between bases turned by `a` and `b` is written against: the one
/// with the last name when both are turned by different angles (`cos(phi1 - phi3)`,
/// `cos(phi10 - phi3)`, as [`matrix_entry`] chooses), else none.
fn entry_reference(a: Option<Symbol>, b: Option<Symbol>) -> Option<Symbol> {
    match (a, b) {
        (Some(a), Some(b)) if a != b => Some(if b.name() > a.name() { b } else { a }),
        _ => None,
    }
}

/// Whether `e` names one of `reactions` or `others`.
fn names_a_reaction_or(e: &Expr, reactions: &[Symbol], others: &[Symbol]) -> bool {
    e.symbols().iter().any(|s| reactions.contains(s) || others.contains(s))
}

/// `mass * x`, the mass a whole factor (`(m2 + m3)*l1*l2*cos(phi1 - phi2)`).
fn times(mass: &Expr, x: Expr) -> Expr {
    Expr::mul(vec![mass.clone(), x])
}

impl Pieces {
    fn push(&mut self, lower: usize, x: Expr) {
        match self.groups.iter_mut().find(|(l, _)| *l == lower) {
            Some((_, xs)) => xs.push(x),
            None => self.groups.push((lower, vec![x])),
        }
    }

    /// The value: a loose piece with a group's mass as a whole factor joins that group (the
    /// gravity on the links below `a`: `(m2 + m3)*g*l2*sin(phi2)`), each group is its mass
    /// times the sum of its pieces, common factors out, and the groups summed, common factors
    /// out.
    fn joined(mut self, nz: &mut Normalizer<'_>, mass_below: &[Expr], mass_below_normal: &[Expr]) -> Expr {
        let mut loose = Vec::new();
        for x in std::mem::take(&mut self.loose) {
            let joined = self.groups.iter().position(|(lower, _)| {
                factors(&x).iter().any(|f| {
                    matches!(f.kind(), Kind::Add(_)) && nz.normal_expr(f) == mass_below_normal[*lower]
                })
            });
            match joined {
                Some(g) => {
                    let target = mass_below_normal[self.groups[g].0].clone();
                    let mut taken = false;
                    let rest: Vec<Expr> = factors(&x)
                        .into_iter()
                        .filter(|f| {
                            if !taken && matches!(f.kind(), Kind::Add(_)) && nz.normal_expr(f) == target {
                                taken = true;
                                false
                            } else {
                                true
                            }
                        })
                        .collect();
                    self.groups[g].1.insert(0, Expr::mul(rest));
                }
                None => loose.push(x),
            }
        }
        let mut terms = loose;
        for (lower, xs) in self.groups {
            terms.push(times(&mass_below[lower], sum_common_out(xs)));
        }
        sum_common_out(terms)
    }
}

/// The factors of a product (a non-product is its own factor).
fn factors(e: &Expr) -> Vec<Expr> {
    match e.kind() {
        Kind::Mul(fs) => fs.to_vec(),
        _ => vec![e.clone()],
    }
}

/// `sum xs`, the whole factors every term has taken out.
fn sum_common_out(xs: Vec<Expr>) -> Expr {
    match xs.len() {
        0 => Expr::zero(),
        1 => xs.into_iter().next().expect("one"),
        _ => common_factors_out(xs),
    }
}
