//! Dynamics: the Newton–Euler components `m a_i = F_i` (or `d(m v)/dt · e_i = F_i` when the
//! mass varies, (6.10)), solved exactly for the second derivatives of the free coordinates and
//! the unknown reaction magnitudes.
//!
//! The output contract: for the free coordinates `q` and reactions `R`,
//! `A(q, q', t) [q''; R] = b(q, q', t)` is solved, and each `q''` and `R` is given as an
//! expression of `q`, `q'`, `t` and the parameters.

use motus_expr::linsolve::{self, Row, Unsolvable};
use motus_expr::{
    Assumptions, Ast, Expr, MapCache, NormalForm, Normalizer, Substitution, Symbol, TimeDerivative,
};
use motus_simplify::{Config, cost, readability_key, simplify};
use std::borrow::Cow;
use std::sync::OnceLock;

use crate::constraints::{CONSTRAINT_ROW, Constraint};
pub use crate::error::{DeriveError, ForceAt, RowAt, ScalarRow};
use crate::forces::{ALL_BASIS_NAMES, Context, force_vector};
use crate::kinematics::{Coordinate, Frame, Kinematics, Placement, kinematics, kinematics_of_particles};
use crate::{MechanicsError, Vector};

/// A named force on a particle.
#[derive(Clone, Debug)]
pub struct Force {
    pub name: String,
    pub expr: Ast,
}

/// A particle: where it is, its mass, the forces on it.
#[derive(Clone, Debug)]
pub struct Particle {
    pub name: String,
    pub placement: Placement,
    pub mass: Expr,
    pub forces: Vec<Force>,
}

/// Everything a derivation needs.
#[derive(Clone, Debug)]
pub struct Problem {
    pub particles: Vec<Particle>,
    pub frame: Frame,
    /// Reaction magnitudes to solve for.
    pub unknowns: Vec<Symbol>,
    pub time: Symbol,
    /// What is known of the parameters (positive physical parameters).
    pub assumptions: Assumptions,
    /// Implicit constraints `phi = 0`; each multiplier is also in `unknowns`.
    pub constraints: Vec<Constraint>,
}

/// `coordinate'' = rhs`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Equation {
    pub coordinate: Symbol,
    pub rhs: Expr,
}

/// A reaction magnitude along the motion.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Reaction {
    pub name: Symbol,
    pub expr: Expr,
}

/// One scalar component `lhs = rhs` of a particle's Newton–Euler law, for the trace.
#[derive(Clone, Debug)]
pub struct Component {
    /// Which row this is (indices into the problem), for locating a failure.
    pub row: ScalarRow,
    pub particle: String,
    /// The basis vector's name (`e_r`, `k`, …).
    pub basis: &'static str,
    /// `m a_i`, or `d(m v)/dt · e_i`.
    pub lhs: Expr,
    /// `F_i`, in normal form; [`Component::rhs`] is its expression (built when first asked
    /// for: the solve rarely needs it, and a large system's are long).
    pub rhs_normal: NormalForm,
    rhs: OnceLock<Expr>,
    /// Force components by name, on this basis vector.
    pub forces: Vec<(String, Expr)>,
    /// The acceleration component `a_i` (including kept fictitious terms).
    pub acceleration: Expr,
    /// `F_i` as the forces are written (fixed coordinates substituted, not expanded): the
    /// source of a readable solution when this component alone determines an unknown.
    pub rhs_as_written: Expr,
    /// Each force component as written (for reading; `forces` holds their normal forms).
    pub forces_as_written: Vec<(String, Expr)>,
    /// Whether the law is `d(m v)/dt = F` (the mass varies, (6.10)) rather than `m a = F`.
    pub varying_mass: bool,
}

impl Component {
    /// The row `phi'' = 0` of an implicit constraint (`particle` is `constraint NAME`).
    fn constraint_row(index: usize, c: &Constraint, phi_ddot: Expr, nz: &mut Normalizer<'_>) -> Component {
        Component {
            row: ScalarRow::Constraint { constraint: index },
            // (a particle's name is a symbol: no particle is called `constraint NAME`)
            particle: format!("constraint {}", c.name),
            basis: CONSTRAINT_ROW,
            lhs: phi_ddot,
            rhs_normal: nz.normalize(&Expr::zero()),
            rhs: OnceLock::new(),
            forces: Vec::new(),
            acceleration: Expr::zero(),
            rhs_as_written: Expr::zero(),
            forces_as_written: Vec::new(),
            varying_mass: false,
        }
    }

    /// Where this row is and its names, for an error about it.
    pub fn at(&self) -> RowAt {
        RowAt { row: self.row, particle: self.particle.clone(), basis: self.basis }
    }

    /// `F_i`: the expression of [`Component::rhs_normal`].
    pub fn rhs(&self) -> &Expr {
        self.rhs.get_or_init(|| self.rhs_normal.to_expr())
    }

    /// [`Component::rhs`], remembered by `nz` as the expression of its normal form (as if
    /// `nz.normal_expr` had made it).
    fn rhs_in(&self, nz: &mut Normalizer<'_>) -> &Expr {
        let e = self.rhs();
        nz.adopt(e, &self.rhs_normal);
        e
    }
}

/// The symbols of a component equation `lhs - rhs` and of its right side.
struct RowSymbols {
    all: Vec<Symbol>,
    of_rhs: Vec<Symbol>,
}

impl RowSymbols {
    fn new(c: &Component) -> RowSymbols {
        // (the symbols of `lhs - rhs` are those of `lhs` and of `rhs`: the constructors of a
        // sum and a negation drop no symbol)
        let of_rhs = c.rhs_normal.symbols();
        let mut all = c.lhs.symbols();
        all.extend(of_rhs.iter().copied());
        all.sort();
        all.dedup();
        RowSymbols { all, of_rhs }
    }
}

/// The result of a derivation.
#[derive(Clone, Debug)]
pub struct EquationsOfMotion {
    pub free_coordinates: Vec<Symbol>,
    pub equations: Vec<Equation>,
    pub reactions: Vec<Reaction>,
    /// The scalar equations before the solve, in particle and basis order.
    pub components: Vec<Component>,
}

/// The vectors a force may name for one particle: the basis vectors, `pos`, `vel`, the
/// positions and velocities of every particle as `pos_<name>`, `vel_<name>`, and the basis
/// vectors of every particle whose basis is known on `i, j, k` as `<basis>_<name>` (`e_r_B`,
/// `i_A`; the particle's own too). The names a force may write that have no vector here
/// (a basis vector of another system, another particle's basis without a relation to
/// `i, j, k`) are the second list: naming one is an error, never a scalar symbol.
fn context_vectors(k: &Kinematics, all: &[(String, Kinematics)]) -> (Vec<(Symbol, Vector)>, Vec<Symbol>) {
    let mut v = Vec::new();
    let names = k.system.basis_names();
    match &k.basis {
        Some(basis) => {
            for (n, axis) in ["i", "j", "k"].iter().zip(0..) {
                v.push((Symbol::new(n), Vector::unit(axis)));
            }
            for (n, b) in names.iter().zip(basis) {
                if !["i", "j", "k"].contains(n) {
                    v.push((Symbol::new(n), b.clone()));
                }
            }
        }
        None => {
            for (n, axis) in names.iter().zip(0..) {
                v.push((Symbol::new(n), Vector::unit(axis)));
            }
        }
    }
    match (&k.position, &k.velocity) {
        (Some(p), Some(vel)) => {
            v.push((Symbol::new("pos"), p.clone()));
            v.push((Symbol::new("vel"), vel.clone()));
        }
        _ => v.push((Symbol::new("vel"), Vector(k.velocity_components.clone()))),
    }
    // the axes of the frames the particle's frame moves in (and its own), `i_earth`, …
    if k.basis.is_some() {
        for (frame, axes) in &k.frame_axes {
            for (n, axis) in ["i", "j", "k"].iter().zip(axes) {
                v.push((Symbol::new(&format!("{n}_{frame}")), axis.clone()));
            }
        }
    }
    let mut foreign: Vec<Symbol> =
        ALL_BASIS_NAMES.iter().map(|n| Symbol::new(n)).filter(|s| !v.iter().any(|(n, _)| n == s)).collect();
    for (name, other) in all {
        if let Some(p) = &other.position {
            v.push((Symbol::new(&format!("pos_{name}")), p.clone()));
        }
        if let Some(vel) = &other.velocity {
            v.push((Symbol::new(&format!("vel_{name}")), vel.clone()));
        }
        let basis_names = other.system.basis_names().map(|b| Symbol::new(&format!("{b}_{name}")));
        match &other.basis {
            Some(basis) => v.extend(basis_names.into_iter().zip(basis.iter().cloned())),
            // the particle itself, on its own basis
            None if std::ptr::eq(other, k) => {
                v.extend(basis_names.into_iter().zip((0..3).map(Vector::unit)));
            }
            None => {}
        }
    }
    for (name, _) in all {
        for b in ALL_BASIS_NAMES {
            let s = Symbol::new(&format!("{b}_{name}"));
            if !v.iter().any(|(n, _)| *n == s) {
                foreign.push(s);
            }
        }
    }
    (v, foreign)
}

/// Derive the equations of motion of `problem`.
pub fn derive(problem: &Problem) -> Result<EquationsOfMotion, DeriveError> {
    let mut normalizer = Normalizer::new(&problem.assumptions);
    let (free, components) = newton_euler_components(problem, &mut normalizer)?;
    solve_components(problem, free, components, &mut normalizer)
}

/// The free coordinates of `problem` and its Newton–Euler components, in particle and basis
/// order (shared by the explicit solve and the mass-matrix form, crate::mass_matrix).
pub(crate) fn newton_euler_components(
    problem: &Problem,
    normalizer: &mut Normalizer<'_>,
) -> Result<(Vec<Symbol>, Vec<Component>), DeriveError> {
    components_and_kinematics(problem, normalizer).map(|(free, components, _)| (free, components))
}

/// [`newton_euler_components`] with each particle's kinematics (by name, in particle order).
#[allow(clippy::type_complexity)]
pub(crate) fn components_and_kinematics(
    problem: &Problem,
    normalizer: &mut Normalizer<'_>,
) -> Result<(Vec<Symbol>, Vec<Component>, Vec<(String, Kinematics)>), DeriveError> {
    let (free, all) = problem_kinematics(problem, normalizer)?;
    let components = components_of(problem, &free, &all, normalizer)?;
    Ok((free, components, all))
}

/// The free coordinates of `problem` and each particle's kinematics (by name, in particle
/// order).
#[allow(clippy::type_complexity)]
pub(crate) fn problem_kinematics(
    problem: &Problem,
    normalizer: &mut Normalizer<'_>,
) -> Result<(Vec<Symbol>, Vec<(String, Kinematics)>), DeriveError> {
    // (a particle placed relative to another after it: its origin's kinematics first)
    let placements: Vec<(&str, &Placement)> =
        problem.particles.iter().map(|p| (p.name.as_str(), &p.placement)).collect();
    let all: Vec<(String, Kinematics)> =
        kinematics_of_particles(&placements, &problem.frame, problem.time, normalizer)?
            .into_iter()
            .zip(&problem.particles)
            .map(|(k, p)| (p.name.clone(), k))
            .collect();
    let free: Vec<Symbol> = all.iter().flat_map(|(_, k)| k.free.iter().copied()).collect();
    Ok((free, all))
}

/// The Newton–Euler components of `problem`, in particle and basis order, from its kinematics
/// ([`problem_kinematics`]).
pub(crate) fn components_of(
    problem: &Problem,
    free: &[Symbol],
    all: &[(String, Kinematics)],
    normalizer: &mut Normalizer<'_>,
) -> Result<Vec<Component>, DeriveError> {
    let td = TimeDerivative { time: problem.time, coordinates: free };

    let mut components = Vec::new();
    let mut merged = MapCache::default();
    for (index, (p, (_, k))) in problem.particles.iter().zip(all).enumerate() {
        let (mass, loads) = particle_loads((index, p), k, all, &td, &problem.assumptions)?;
        // each force on the system's basis
        let mut raw_on_basis: Vec<(String, [Expr; 3])> = loads
            .iter()
            .map(|(name, v)| {
                let on_basis = match &k.basis {
                    Some(b) => [v.dot(&b[0]), v.dot(&b[1]), v.dot(&b[2])],
                    None => v.0.clone(),
                };
                (name.clone(), on_basis)
            })
            .collect();
        // the implicit constraints' reactions `lambda * grad(phi)` (constraints.rs)
        raw_on_basis.extend(crate::constraints::reactions_on_basis(
            &problem.constraints,
            (p, k),
            (&problem.particles, all),
            &td,
        )?);
        let forces_on_basis: Vec<(String, [Expr; 3])> = raw_on_basis
            .iter()
            .map(|(name, f)| (name.clone(), f.clone().map(|e| normalizer.normal_expr(&e))))
            .collect();
        // the left-hand side: m a_i, or d(m v)/dt . e_i when the mass varies (6.10)
        let varies = mass_varies(&mass, problem.time, free);
        let lhs: [Expr; 3] = if varies {
            let dm = mass.time_derivative(&td).map_err(|e| MechanicsError::Differentiation(e.to_string()))?;
            // d(m v)/dt = m' v + m a: on the basis, m' v_i + m a_i (a_i already includes the
            // rotation of the basis and the kept fictitious terms)
            std::array::from_fn(|i| &dm * &k.velocity_components[i] + &mass * &k.acceleration[i])
        } else {
            std::array::from_fn(|i| &mass * &k.acceleration[i])
        };
        for (i, basis) in k.system.basis_names().into_iter().enumerate() {
            let row = ScalarRow::Component { particle: index, basis: i };
            let forces: Vec<(String, Expr)> =
                forces_on_basis.iter().map(|(n, f)| (n.clone(), f[i].clone())).collect();
            let rhs = Expr::add(forces.iter().map(|(_, f)| f.clone()).collect());
            let rhs_as_written = equal_factors_as_powers(
                &Expr::add(raw_on_basis.iter().map(|(_, f)| f[i].clone()).collect()),
                &mut merged,
            );
            let forces_as_written = raw_on_basis
                .iter()
                .map(|(n, f)| (n.clone(), equal_factors_as_powers(&f[i], &mut merged)))
                .collect();
            components.push(Component {
                row,
                particle: p.name.clone(),
                basis,
                lhs: normalizer.normal_expr(&lhs[i]),
                rhs_normal: normalizer.normalize_once(&rhs),
                rhs: OnceLock::new(),
                forces,
                acceleration: k.acceleration[i].clone(),
                rhs_as_written,
                forces_as_written,
                varying_mass: varies,
            });
        }
    }

    // each implicit constraint's row `phi'' = 0` (constraints.rs)
    for (index, c) in problem.constraints.iter().enumerate() {
        let phi_ddot = crate::constraints::second_derivative(c, &problem.particles, &td)?;
        components.push(Component::constraint_row(index, c, normalizer.normal_expr(&phi_ddot), normalizer));
    }
    Ok(components)
}

/// The explicit solve of the components for the accelerations and the reactions.
fn solve_components(
    problem: &Problem,
    free: Vec<Symbol>,
    components: Vec<Component>,
    normalizer: &mut Normalizer<'_>,
) -> Result<EquationsOfMotion, DeriveError> {
    let accelerations: Vec<Symbol> = free.iter().map(|q| q.derivative().derivative()).collect();
    let unknowns: Vec<Symbol> =
        accelerations.iter().copied().chain(problem.unknowns.iter().copied()).collect();
    // the symbols of each component equation, once (a large system has many rows and unknowns)
    let row_symbols: Vec<RowSymbols> = components.iter().map(RowSymbols::new).collect();
    let solution = solve_linear(&components, &row_symbols, &unknowns, normalizer)?;
    // No general e-graph (stage 2 of motus_simplify): the normal form with its common factors
    // taken out (motus_simplify::factor) is what it chose on 53 of 57 bundled results, at
    // 20-100x less time (it was 95 % of a derivation, docs/performance.md). The presentation
    // stage (motus_simplify::present: `1 - sin(u)^2 = cos(u)^2`, `(a + b)^2`, a constant
    // distributed) runs on the simplified solution (inside `simplify`), not on a form as
    // written: on no bundled or readability result did it shorten one, and on the 16-particle
    // chain (whose results are all as written) it was half of the derivation.
    let cfg = Config {
        iter_limit: 0,
        ties_to_fewer_operations: true,
        ..Config::with_assumptions(problem.assumptions.clone())
    };
    let linked = crate::relative_angles::linked_pairs(problem);
    // one normaliser for the written forms (its memo is only a cache: the same results)
    let mut written_nz = Normalizer::new(&problem.assumptions);
    let mut value = |u: Symbol| {
        let normal = &solution.iter().find(|(s, _)| *s == u).expect("solved").1;
        // the written form has the same normal form as the solution: when it is at most half
        // as long, the normal form is not simplified at all; otherwise the shorter of the two
        // is kept
        let candidate = as_written(&components, &row_symbols, u, &unknowns, &mut written_nz);
        let mut built = None;
        if let Some(c) = &candidate {
            // a lower bound of the normal form's cost decides without building it when it is
            // large (a chain's normal forms have hundreds of terms)
            let twice = 2 * cost(c);
            if twice <= cost_lower_bound(normal) {
                return c.clone();
            }
            let e = normal.to_expr();
            if twice <= cost(&e) {
                return c.clone();
            }
            built = Some(e);
        }
        let normal_e = built.unwrap_or_else(|| normal.to_expr());
        let mut solved = simplify(&normal_e, &cfg);
        // a linked particle's angles: the same result in the angle between the links, when
        // that reads shorter (relative_angles.rs)
        for (a, b) in &linked {
            if let Some(alt) =
                crate::relative_angles::with_difference(&normal_e, *a, *b, &cfg, &mut written_nz)
                && readability_key(&alt) < readability_key(&solved)
            {
                solved = alt;
            }
        }
        match candidate {
            Some(c) if readability_key(&c) < readability_key(&solved) => c,
            _ => solved,
        }
    };
    Ok(EquationsOfMotion {
        equations: free
            .iter()
            .zip(&accelerations)
            .map(|(q, a)| Equation { coordinate: *q, rhs: value(*a) })
            .collect(),
        reactions: problem.unknowns.iter().map(|r| Reaction { name: *r, expr: value(*r) }).collect(),
        free_coordinates: free,
        components,
    })
}

/// A lower bound of `cost(n.to_expr())` from the normal form alone: every occurrence of a
/// symbol (or `pi`) costs 2, and no operator of the cost ([`motus_simplify::cost`]) costs
/// less than its operands' magnitudes (the `1` that a reciprocal drops in a product is paid
/// for by the `1/`): so the cost of an expression is at least twice its symbol occurrences.
/// The test `cost_is_at_least_twice_the_symbol_occurrences` checks this on random expressions.
pub fn cost_lower_bound(n: &NormalForm) -> usize {
    2 * n.atom_occurrences()
}

/// Whether a mass (fixed coordinates already substituted) changes along the motion: it names
/// the time, a rate, or a free coordinate.
fn mass_varies(mass: &Expr, time: Symbol, free: &[Symbol]) -> bool {
    mass.any_symbol(&|s| s == time || s.order() > 0 || free.contains(&s.base()))
}

/// The solution for `u` from the forces as written, when one component equation involves
/// `u` and no other unknown: `u = -rest/coefficient` of `lhs - F_i` (as written) `=
/// coefficient*u + rest`. The expanded normal form of a force like Coulomb's
/// `q1*q2*unit(x)/norm(x)^2` is much longer than its written form; the caller keeps the
/// shorter of the two (they are equal: the row determines `u` alone).
fn as_written(
    components: &[Component],
    row_symbols: &[RowSymbols],
    u: Symbol,
    unknowns: &[Symbol],
    nz: &mut Normalizer<'_>,
) -> Option<Expr> {
    for (c, symbols) in components.iter().zip(row_symbols) {
        // the row (normal forms) must contain u and no other unknown: a syntactic test
        let symbols_all = &symbols.all;
        if !symbols_all.contains(&u) || unknowns.iter().any(|v| *v != u && symbols_all.contains(v)) {
            continue;
        }
        let d = if symbols.of_rhs.binary_search(&u).is_ok() {
            (&c.lhs - c.rhs_in(nz)).diff(u)
        } else {
            // the derivative of `lhs - rhs` by a symbol `rhs` lacks is that of `lhs` (the same
            // expression: a sum's derivative drops the zero terms)
            c.lhs.diff(u)
        };
        let coefficient = nz.normalize(&d.ok()?);
        // the coefficient must not involve u (the row is linear in it)
        if coefficient.is_zero() || coefficient.to_expr().contains(u) {
            continue;
        }
        let written = &c.lhs - &c.rhs_as_written;
        let rest = unknowns.iter().fold(written, |acc, v| acc.subs(*v, &Expr::zero()));
        return Some(equal_factors_as_powers(&(-rest / coefficient.to_expr()), &mut MapCache::default()));
    }
    None
}

/// `x*x` as `x^2`, `x^2*x^-3` as `x^-1`, `D*sqrt(D)` as `D^(3/2)`: equal factors of a product
/// merged. The written form of `dot(v, v)` is a product of equal sums; Coulomb's force
/// divides by `norm(r)^2*norm(r)`. A rational exponent merges only where the domain is kept
/// (both exponents of one sign, or a negative sum: `D^-1*D^(1/2)` is not `D^(-1/2)` at
/// `D < 0`, but `D*D^(-1/2) = D^(1/2)` is left alone too, as it loses `D != 0`). `cache`
/// remembers the subexpressions already merged (the forces as written share many).
fn equal_factors_as_powers(e: &Expr, cache: &mut MapCache) -> Expr {
    use motus_expr::{BigInt, BigRational, Kind};
    let zero = BigRational::from_integer(BigInt::from(0));
    e.map_bottom_up_cached(
        &mut |e| {
            let Kind::Mul(factors) = e.kind() else { return e };
            let mut merged: Vec<(Expr, BigRational)> = Vec::with_capacity(factors.len());
            for f in factors.iter() {
                let (base, n) = match f.kind() {
                    Kind::Pow(b, x) if x.as_num().is_some() => {
                        (b.clone(), x.as_num().expect("numeric").clone())
                    }
                    _ => (f.clone(), BigRational::from_integer(BigInt::from(1))),
                };
                let keeps_domain = |m: &BigRational| {
                    (m.is_integer() && n.is_integer()) || (*m < zero) == (n < zero) || (m + &n) < zero
                };
                match merged.iter_mut().find(|(b, m)| *b == base && keeps_domain(m)) {
                    Some((_, m)) => *m = &*m + &n,
                    None => merged.push((base, n)),
                }
            }
            if merged.len() == factors.len() {
                return e;
            }
            Expr::mul(merged.into_iter().map(|(b, n)| Expr::pow(b, Expr::num(n))).collect())
        },
        cache,
    )
}

/// A particle's mass and its forces as vectors on the working basis (`i, j, k`, or the
/// system's own basis for intrinsic coordinates without a path), with fixed coordinates and
/// their rates replaced by their values and `speed` in the mass by the speed.
pub(crate) fn particle_loads(
    (index, p): (usize, &Particle),
    k: &Kinematics,
    all: &[(String, Kinematics)],
    td: &TimeDerivative<'_>,
    assumptions: &Assumptions,
) -> Result<(Expr, Vec<(String, Vector)>), DeriveError> {
    let fixed = fixed_values(&p.placement, td)?;
    let at_fixed = |e: &Expr| fixed.iter().fold(e.clone(), |acc, (s, v)| acc.subs(*s, v));
    // put in where the forces name them, so that every divisor is tested with them in
    let fixed_in_forces = Substitution::new(fixed.iter().cloned());
    let (vectors, foreign) = context_vectors(k, all);
    let speed = match &k.velocity {
        Some(v) => v.norm(),
        None => {
            Expr::sqrt(Expr::add(k.velocity_components.iter().map(|c| Expr::powi(c.clone(), 2)).collect()))
        }
    };
    let scalars = [(Symbol::new("speed"), speed.clone())];
    // the mass may depend on the speed (6.9) and on fixed coordinates
    let mass = at_fixed(&p.mass.subs(Symbol::new("speed"), &speed));
    let cx = Context {
        system: k.system.name(),
        vectors: &vectors,
        foreign_vectors: &foreign,
        scalars: &scalars,
        fixed: &fixed_in_forces,
        assumptions,
    };
    let mut loads = Vec::with_capacity(p.forces.len());
    for (i, f) in p.forces.iter().enumerate() {
        let v = force_vector(&f.expr, &cx).map_err(|error| DeriveError::Force {
            at: ForceAt { particle: index, force: i },
            names: Box::new((p.name.clone(), f.name.clone())),
            error,
        })?;
        loads.push((f.name.clone(), v.map(at_fixed)));
    }
    Ok((mass, loads))
}

/// The moment-of-momentum route (6.79): `d/dt (x × m v) = x × F` about the frame's origin, a
/// fixed point, for one particle in an inertial frame, solved for the free coordinates'
/// second derivatives. Reactions whose line passes through the origin (a pendulum's rod)
/// drop out; any other unknown makes the equations underdetermined.
///
/// In a frame whose origin `O` moves without turning (`origin_acceleration = a_O`), the
/// moment centre is the moving point `O` and the principle is (6.80),
/// `M_O = dh_O/dt + v_O × p` with `h_O = x × p`, `p = m (v_O + v_rel)`. Expanding both
/// sides, the terms in `v_O` cancel (`v_rel × m v_O + v_O × m v_rel = 0`), which leaves the
/// form used here, free of `v_O` (which the model does not give, only its rate):
/// `d/dt (x × m v_rel) + x × m a_O = x × F` (the mass constant).
pub fn moment_of_momentum(problem: &Problem) -> Result<Vec<Equation>, DeriveError> {
    let [p] = problem.particles.as_slice() else {
        return Err(MechanicsError::MomentOfMomentum("one particle").into());
    };
    if !problem.constraints.is_empty() {
        // the route has no rows for `phi'' = 0` nor columns for the multipliers
        return Err(MechanicsError::MomentOfMomentum("a model without [constraints]").into());
    }
    let frame = &problem.frame;
    if !frame.angular_velocity.is_zero() || frame.parent.is_some() {
        return Err(MechanicsError::MomentOfMomentum("a frame that does not turn").into());
    }
    let mut normalizer = Normalizer::new(&problem.assumptions);
    let k = kinematics(&p.placement, &problem.frame, problem.time, &mut normalizer)?;
    let (Some(x), Some(v)) = (k.position.clone(), k.velocity.clone()) else {
        return Err(MechanicsError::MomentOfMomentum("the relation to i, j, k").into());
    };
    let all = [(p.name.clone(), k.clone())];
    let td = TimeDerivative { time: problem.time, coordinates: &k.free };
    let (mass, loads) = particle_loads((0, p), &k, &all, &td, &problem.assumptions)?;
    let h = x.cross(&v.scale(&mass));
    let mut h_dot =
        h.try_map(|e| e.time_derivative(&td)).map_err(|e| MechanicsError::Differentiation(e.to_string()))?;
    let a_o = &frame.origin_acceleration;
    if frame.keep.translation && !a_o.is_zero() {
        // (6.80) about the moving origin, in its v_O-free form
        if mass_varies(&mass, problem.time, &k.free) {
            return Err(MechanicsError::MomentOfMomentum("a constant mass about a moving point").into());
        }
        h_dot = h_dot.add(&x.cross(&a_o.scale(&mass)));
    }
    let force = loads.iter().fold(Vector::zero(), |acc, (_, f)| acc.add(f));
    let moment = x.cross(&force);
    let components: Vec<Component> = ["i", "j", "k"]
        .into_iter()
        .enumerate()
        .map(|(i, basis)| Component {
            row: ScalarRow::Moment { particle: 0, axis: i },
            particle: p.name.clone(),
            basis,
            lhs: normalizer.normal_expr(&h_dot.0[i]),
            rhs_normal: normalizer.normalize(&moment.0[i]),
            rhs: OnceLock::new(),
            forces: Vec::new(),
            acceleration: Expr::zero(),
            rhs_as_written: normalizer.normal_expr(&moment.0[i]),
            forces_as_written: Vec::new(),
            varying_mass: false,
        })
        .collect();
    let accelerations: Vec<Symbol> = k.free.iter().map(|q| q.derivative().derivative()).collect();
    let row_symbols: Vec<RowSymbols> = components.iter().map(RowSymbols::new).collect();
    let solution = solve_linear(&components, &row_symbols, &accelerations, &mut normalizer)?;
    let cfg = Config::with_assumptions(problem.assumptions.clone());
    Ok(k.free
        .iter()
        .zip(solution)
        .map(|(q, (_, rhs))| Equation { coordinate: *q, rhs: simplify(&rhs.to_expr(), &cfg) })
        .collect())
}

/// Each fixed coordinate `q = v` with its rates: `q -> v`, `q' -> v'`, `q'' -> v''`.
pub(crate) fn fixed_values(
    placement: &Placement,
    td: &TimeDerivative<'_>,
) -> Result<Vec<(Symbol, Expr)>, DeriveError> {
    let mut out = Vec::new();
    for (q, c) in &placement.coordinates {
        if let Coordinate::Fixed(v) = c {
            let mut value = v.clone();
            let mut symbol = *q;
            for _ in 0..3 {
                out.push((symbol, value.clone()));
                value =
                    value.time_derivative(td).map_err(|e| MechanicsError::Differentiation(e.to_string()))?;
                symbol = symbol.derivative();
            }
        }
    }
    Ok(out)
}

/// Solve `lhs_i - rhs_i = 0` for `unknowns` by exact Gauss–Jordan elimination over normal
/// forms ([`motus_expr::linsolve`], shared with the analysis). `row_symbols` are the symbols
/// of each `lhs_i - rhs_i`.
fn solve_linear(
    components: &[Component],
    row_symbols: &[RowSymbols],
    unknowns: &[Symbol],
    nz: &mut Normalizer<'_>,
) -> Result<Vec<(Symbol, NormalForm)>, DeriveError> {
    // rows: coefficients of the unknowns (`None`: zero, which most are in a large system), and
    // the right side b in A u = b (a row's right side is often a component's, unchanged);
    // row i is component i
    let mut rows: Vec<Row<'_>> = Vec::new();
    for (c, symbols) in components.iter().zip(row_symbols) {
        // the unknowns this row names (a row of a large system names few of them)
        let present: Vec<Symbol> =
            unknowns.iter().copied().filter(|u| symbols.all.binary_search(u).is_ok()).collect();
        // When `rhs` names no unknown (no reaction acts along the component), the row is read
        // off `lhs` without building `rhs`: the derivatives of `e = lhs - rhs` by the unknowns
        // are those of `lhs` (the same expressions), and `e` with the unknowns set to zero is
        // `lhs0 - rhs` (the constructors flatten `e` and `lhs0 - rhs` alike), so `b` is the
        // normal form of `rhs` when `lhs0 = 0` (`-(-rhs)` is `rhs` again).
        let rhs_free = !present.iter().any(|u| symbols.of_rhs.binary_search(u).is_ok());
        let e = if rhs_free { c.lhs.clone() } else { &c.lhs - c.rhs_in(nz) };
        let mut coeffs = Vec::with_capacity(unknowns.len());
        for u in unknowns {
            if !present.contains(u) {
                coeffs.push(None);
                continue;
            }
            let d = e.diff(*u).map_err(|err| MechanicsError::Differentiation(err.to_string()))?;
            for v in &present {
                let dd = d.diff(*v).map_err(|err| MechanicsError::Differentiation(err.to_string()))?;
                if !nz.normalize(&dd).is_zero() {
                    return Err(DeriveError::NotLinear {
                        unknown: *v,
                        at: c.at(),
                        equation: format!("{} = {}", c.lhs, c.rhs()),
                    });
                }
            }
            coeffs.push(Some(nz.normalize(&d)));
        }
        // (substituting an unknown the row does not name changes nothing)
        let mut rest = e;
        for u in &present {
            rest = rest.subs(*u, &Expr::zero());
        }
        let b = match rhs_free {
            // (`rhs` normalised again is its normal form when that is a fixed point)
            true if rest.is_zero() && nz.is_fixed_point(&c.rhs_normal) => Cow::Borrowed(&c.rhs_normal),
            true if rest.is_zero() => Cow::Owned(nz.normalize(c.rhs())),
            true => {
                let e = -(rest - c.rhs_in(nz));
                Cow::Owned(nz.normalize(&e))
            }
            false => Cow::Owned(nz.normalize(&-rest)),
        };
        rows.push(Row { coeffs, rhs: b });
    }
    // the first nonzero pivot of each column (deterministic)
    let echelon = linsolve::reduce(nz, rows, unknowns.len(), |_| (0, 0));
    echelon.solution().map(|values| unknowns.iter().copied().zip(values).collect()).map_err(|why| match why {
        Unsolvable::Inconsistent { row, residual } => {
            DeriveError::Inconsistent { at: components[row].at(), residual: residual.to_expr().to_string() }
        }
        Unsolvable::Underdetermined { column } => DeriveError::Underdetermined { unknown: unknowns[column] },
    })
}
