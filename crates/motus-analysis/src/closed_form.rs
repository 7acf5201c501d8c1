//! Closed-form solutions of linear equations with constant coefficients,
//! `q'' = P q' + K q + h(t)`, one coordinate or several coupled.
//!
//! The method is that of undetermined coefficients, done in coefficient space:
//!
//! 1. the characteristic roots of each coupled group, from `det(λ² I - λ P - K) = 0` by
//!    formula (factors of `λ`, quadratic, biquadratic with denesting), grouped in *clusters*:
//!    a real exponent `e^(a t)`, a complex pair `e^(a t) (cos(b t), sin(b t))` ((6.51), (6.86f)),
//!    or a symmetric real pair `cosh(b t), sinh(b t)` ((6.59));
//! 2. the forcing `h(t)` as a sum of `t^j e^(a t) cos/sin(b t)` (constant, polynomial,
//!    exponential, sinusoidal), whose clusters are merged with the roots' — a forcing cluster on
//!    a root raises its multiplicity, which brings the secular terms of resonance (§6.12.1.1);
//! 3. each coordinate as unknown coefficients on the basis `t^j × cluster`, on which `d/dt` is
//!    an exact matrix: the equations and the initial values are linear equations for the
//!    coefficients, solved exactly over normal forms.
//!
//! Signs that choose a case (the discriminant of (6.86c), the `1 - η²` of (6.77b)) are decided
//! as in [`crate::sign`]; a case decided at the parameter values is recorded in the result's
//! condition. When the values sit exactly on a boundary (critical damping, `η = 1`,
//! resonance) one parameter is eliminated by the boundary equation, so that the closed form is
//! the boundary case's ((6.77k), (6.86n)), and the substitution is reported. Every result is
//! checked by substitution into the equations and the initial values.

use std::collections::BTreeMap;
use std::fmt;

use motus_expr::BigRational;
use motus_expr::{Expr, Func, Kind, NormalForm, Symbol};
use num_complex::Complex64;

use crate::linalg::{determinant, solve_unique};
use crate::linear::{Linear, components, linear_part};
use crate::poly::coefficients;
use crate::sign::{Condition, Constraint, Decided, Relation, Sign};
use crate::system::{Ctx, System, has_root};

mod forcing;
mod named;
mod roots;

pub(crate) use forcing::forcing_clusters;
use forcing::{decompose, merge};
pub(crate) use named::Names;
pub use named::{Definition, Named};
pub use roots::MAX_SYMBOLIC_GROUP;
pub(crate) use roots::{characteristic, group_clusters, roots_of};
use roots::{root_clusters, undamped_pair_discriminant};

/// A characteristic root `re + i im`; complex roots come in conjugate pairs, both listed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Root {
    pub re: Expr,
    pub im: Expr,
    pub multiplicity: usize,
}

/// The solution of a linear system with constant coefficients and its initial values.
#[derive(Clone, Debug)]
pub struct ClosedForm {
    /// Each coordinate as an expression of `t`.
    pub solutions: Vec<(Symbol, Expr)>,
    /// The characteristic roots of every coupled group, with multiplicities.
    pub roots: Vec<Root>,
    /// The case the solution is for, where it was decided at the parameter values.
    pub condition: Option<Condition>,
    /// Parameters eliminated to sit on a boundary case the values are on (`k_s = m*omega^2`
    /// for `η = 1`).
    pub substitutions: Vec<(Symbol, Expr)>,
    /// The same solution in the chapter's named quantities with their `where:` list (a damped
    /// oscillator, Foucault's pendulum), when it is one of those ([`Named`]).
    pub named: Option<Named>,
}

/// Why no closed form is given.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Unavailable {
    /// The equations are not linear with constant coefficients.
    NotLinear,
    /// The forcing of a coordinate is not a sum of `t^j e^(a t) cos/sin(b t)`.
    Forcing { coordinate: Symbol, forcing: String },
    /// The characteristic polynomial has no root formula here.
    Roots { polynomial: String },
    /// A sign that chooses the case is neither proved nor known at parameter values.
    Undecided { quantity: String },
    /// The solution failed its check (a limitation of the normal form).
    Unverified,
    /// A coupled group larger than the symbolic characteristic polynomial is formed for.
    TooLarge { coordinates: usize, limit: usize },
}

impl fmt::Display for Unavailable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Unavailable::NotLinear => f.write_str("the equations are not linear with constant coefficients"),
            Unavailable::Forcing { coordinate, forcing } => {
                write!(
                    f,
                    "the forcing `{forcing}` of `{coordinate}` is not a sum of t^j*exp(a*t)*cos/sin(b*t)"
                )
            }
            Unavailable::Roots { polynomial } => {
                write!(f, "no root formula for the characteristic polynomial `{polynomial}`")
            }
            Unavailable::Undecided { quantity } => {
                write!(f, "the sign of `{quantity}` decides the case and is not known")
            }
            Unavailable::Unverified => f.write_str("the solution could not be verified"),
            Unavailable::TooLarge { coordinates, limit } => write!(
                f,
                "{coordinates} coupled coordinates: characteristic roots by formula are sought for at most {limit}"
            ),
        }
    }
}

enum Failure {
    Unavailable(Unavailable),
    /// The values sit on a boundary where this quantity vanishes.
    Degenerate(Expr),
}

impl From<Unavailable> for Failure {
    fn from(u: Unavailable) -> Failure {
        Failure::Unavailable(u)
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Shape {
    /// `e^(a t)`.
    Exp,
    /// `e^(a t) cos(b t)`, `e^(a t) sin(b t)`.
    Trig,
    /// `cosh(b t)`, `sinh(b t)` (`a = 0`).
    Hyper,
}

#[derive(Clone, Debug)]
pub(crate) struct Cluster {
    pub a: Expr,
    pub b: Expr,
    pub shape: Shape,
    pub mult: usize,
}

impl Cluster {
    fn exp(a: Expr, mult: usize) -> Cluster {
        Cluster { a, b: Expr::zero(), shape: Shape::Exp, mult }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Part {
    Exp,
    Cos,
    Sin,
    Cosh,
    Sinh,
}

/// `t^j` times one part of a cluster.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct BasisFn {
    cluster: usize,
    j: usize,
    part: Part,
}

fn parts(shape: Shape) -> &'static [Part] {
    match shape {
        Shape::Exp => &[Part::Exp],
        Shape::Trig => &[Part::Cos, Part::Sin],
        Shape::Hyper => &[Part::Cosh, Part::Sinh],
    }
}

fn basis(clusters: &[Cluster]) -> Vec<BasisFn> {
    let mut out = Vec::new();
    for (c, cl) in clusters.iter().enumerate() {
        for j in 0..cl.mult {
            for part in parts(cl.shape) {
                out.push(BasisFn { cluster: c, j, part: *part });
            }
        }
    }
    out
}

fn q_int(n: i64) -> NormalForm {
    NormalForm::constant(BigRational::from_integer(n.into()))
}

/// `d/dt` on the span of the basis: column `b` holds the coefficients of `d φ_b / dt`.
fn derivative_matrix(ctx: &mut Ctx<'_>, clusters: &[Cluster], basis: &[BasisFn]) -> Vec<Vec<NormalForm>> {
    let n = basis.len();
    let index =
        |c: usize, j: usize, part: Part| basis.iter().position(|f| *f == BasisFn { cluster: c, j, part });
    let mut d = vec![vec![q_int(0); n]; n];
    for (col, f) in basis.iter().enumerate() {
        let cl = &clusters[f.cluster];
        let a = ctx.nf(&cl.a);
        let b = ctx.nf(&cl.b);
        if f.j > 0 {
            let row = index(f.cluster, f.j - 1, f.part).expect("lower power in basis");
            d[row][col] = q_int(f.j as i64);
        }
        let mut put = |ctx: &mut Ctx<'_>, part: Part, v: &NormalForm| {
            let row = index(f.cluster, f.j, part).expect("same power in basis");
            d[row][col] = ctx.norm.add(&d[row][col], v);
        };
        match f.part {
            Part::Exp => put(ctx, Part::Exp, &a),
            Part::Cos => {
                put(ctx, Part::Cos, &a);
                let nb = ctx.norm.neg(&b);
                put(ctx, Part::Sin, &nb);
            }
            Part::Sin => {
                put(ctx, Part::Sin, &a);
                put(ctx, Part::Cos, &b);
            }
            Part::Cosh => put(ctx, Part::Sinh, &b),
            Part::Sinh => put(ctx, Part::Cosh, &b),
        }
    }
    d
}

/// `φ_b(0)`.
fn at_zero(f: &BasisFn) -> NormalForm {
    q_int(i64::from(f.j == 0 && matches!(f.part, Part::Exp | Part::Cos | Part::Cosh)))
}

fn mat_mul(ctx: &mut Ctx<'_>, a: &[Vec<NormalForm>], b: &[Vec<NormalForm>]) -> Vec<Vec<NormalForm>> {
    let n = b.first().map_or(0, Vec::len);
    a.iter()
        .map(|row| {
            (0..n)
                .map(|j| {
                    let mut acc = q_int(0);
                    for (k, x) in row.iter().enumerate() {
                        if !x.is_zero() && !b[k][j].is_zero() {
                            let p = ctx.norm.mul(x, &b[k][j]);
                            acc = ctx.norm.add(&acc, &p);
                        }
                    }
                    acc
                })
                .collect()
        })
        .collect()
}

/// The expression of a basis function.
fn basis_expr(cl: &Cluster, f: &BasisFn, t: &Expr) -> Expr {
    let bt = Expr::mul(vec![cl.b.clone(), t.clone()]);
    let part = match f.part {
        Part::Exp => Expr::one(),
        Part::Cos => Expr::cos(bt),
        Part::Sin => Expr::sin(bt),
        Part::Cosh => Expr::call1(Func::Cosh, bt),
        Part::Sinh => Expr::call1(Func::Sinh, bt),
    };
    let exp = if cl.a.is_zero() {
        Expr::one()
    } else {
        Expr::call1(Func::Exp, Expr::mul(vec![cl.a.clone(), t.clone()]))
    };
    Expr::mul(vec![Expr::powi(t.clone(), f.j as i64), exp, part])
}

// ----- the solve ---------------------------------------------------------------------------

struct Group {
    coords: Vec<usize>,
    /// The roots of the characteristic polynomial (what is reported), before the forcing's
    /// exponents are merged in.
    characteristic: Vec<Cluster>,
    clusters: Vec<Cluster>,
    coefficients: Vec<Vec<NormalForm>>,
}

fn solve_group(
    ctx: &mut Ctx<'_>,
    lin: &Linear,
    comp: &[usize],
    cond: &mut Condition,
) -> Result<Group, Failure> {
    let sys = ctx.sys;
    let t = sys.time;
    if comp.len() > MAX_SYMBOLIC_GROUP {
        return Err(Unavailable::TooLarge { coordinates: comp.len(), limit: MAX_SYMBOLIC_GROUP }.into());
    }
    let Some(c) = characteristic(ctx, &lin.p, &lin.k, comp) else {
        return Err(Unavailable::NotLinear.into());
    };
    let pair = undamped_pair_discriminant(&lin.p, &lin.k, comp);
    let mut clusters = root_clusters(ctx, &c, pair.as_ref(), cond)?;
    let characteristic = clusters.clone();
    for &i in comp {
        let fc = forcing_clusters(ctx, &lin.h[i], t).ok_or_else(|| Unavailable::Forcing {
            coordinate: sys.coordinates[i],
            forcing: lin.h[i].to_string(),
        })?;
        merge(ctx, &mut clusters, &fc, cond)?;
    }
    let basis = basis(&clusters);
    let nb = basis.len();
    let d = derivative_matrix(ctx, &clusters, &basis);
    let d2 = mat_mul(ctx, &d, &d);
    // forcing coefficients on the full basis
    let mut hc = Vec::new();
    for &i in comp {
        let c = decompose(ctx, &lin.h[i], &clusters, t).ok_or_else(|| Unavailable::Forcing {
            coordinate: sys.coordinates[i],
            forcing: lin.h[i].to_string(),
        })?;
        hc.push(c);
    }
    let n = comp.len();
    let unknowns = n * nb;
    let mut rows = Vec::new();
    let mut rhs = Vec::new();
    let nf_p: Vec<Vec<NormalForm>> =
        comp.iter().map(|&i| comp.iter().map(|&j| ctx.nf(&lin.p[i][j])).collect()).collect();
    let nf_k: Vec<Vec<NormalForm>> =
        comp.iter().map(|&i| comp.iter().map(|&j| ctx.nf(&lin.k[i][j])).collect()).collect();
    for (ii, hci) in hc.iter().enumerate() {
        for b in 0..nb {
            let mut row = vec![q_int(0); unknowns];
            for jj in 0..n {
                for b2 in 0..nb {
                    let mut v = q_int(0);
                    if ii == jj {
                        v = d2[b][b2].clone();
                    }
                    if !nf_p[ii][jj].is_zero() && !d[b][b2].is_zero() {
                        let t1 = ctx.norm.mul(&nf_p[ii][jj], &d[b][b2]);
                        v = ctx.norm.sub(&v, &t1);
                    }
                    if b == b2 && !nf_k[ii][jj].is_zero() {
                        v = ctx.norm.sub(&v, &nf_k[ii][jj]);
                    }
                    row[jj * nb + b2] = v;
                }
            }
            rows.push(row);
            rhs.push(hci[b].clone());
        }
    }
    // initial values
    let e0: Vec<NormalForm> = basis.iter().map(at_zero).collect();
    let d0: Vec<NormalForm> = (0..nb)
        .map(|col| {
            let mut acc = q_int(0);
            for (r, x) in e0.iter().enumerate() {
                if !x.is_zero() && !d[r][col].is_zero() {
                    acc = ctx.norm.add(&acc, &d[r][col]);
                }
            }
            acc
        })
        .collect();
    for (ii, &i) in comp.iter().enumerate() {
        let q = sys.coordinates[i];
        for (vec, s) in [(&e0, q), (&d0, q.derivative())] {
            let mut row = vec![q_int(0); unknowns];
            for b in 0..nb {
                row[ii * nb + b] = vec[b].clone();
            }
            rows.push(row);
            rhs.push(ctx.nf(&sys.initial_value(s)));
        }
    }
    let sol = solve_unique(&mut ctx.norm, &ctx.sys.assumptions, rows, rhs, unknowns)
        .ok_or(Unavailable::Unverified)?;
    let coefficients = (0..n).map(|ii| sol[ii * nb..(ii + 1) * nb].to_vec()).collect();
    Ok(Group { coords: comp.to_vec(), characteristic, clusters, coefficients })
}

/// The readable solution of one coordinate: `sum over clusters e^(a t) (sum_j t^j (A cos + B sin))`.
fn assemble(ctx: &mut Ctx<'_>, clusters: &[Cluster], coeffs: &[NormalForm]) -> Expr {
    let t = Expr::sym(ctx.sys.time);
    let basis = basis(clusters);
    let mut by_cluster: BTreeMap<usize, Vec<Expr>> = BTreeMap::new();
    for (f, c) in basis.iter().zip(coeffs) {
        if c.is_zero() {
            continue;
        }
        let cl = &clusters[f.cluster];
        let coefficient = ctx.simplify(&c.to_expr());
        let mut plain = cl.clone();
        plain.a = Expr::zero();
        by_cluster.entry(f.cluster).or_default().push(coefficient * basis_expr(&plain, f, &t));
    }
    let mut terms = Vec::new();
    for (c, inner) in by_cluster {
        let cl = &clusters[c];
        let sum = Expr::add(inner);
        if cl.a.is_zero() {
            terms.push(sum);
        } else {
            let a = ctx.simplify(&cl.a);
            terms.push(Expr::call1(Func::Exp, Expr::mul(vec![a, t.clone()])) * sum);
        }
    }
    Expr::add(terms)
}

/// Bindings for a numeric check: the parameter values, and a fixed spread of values for the
/// symbols that have none (symbolic initial values, parameters of hand-built equations).
fn check_env(ctx: &Ctx<'_>, symbols: &[Symbol]) -> BTreeMap<Symbol, Complex64> {
    let mut env = BTreeMap::new();
    for (i, s) in symbols.iter().enumerate() {
        let v = ctx.values.get(s).copied().unwrap_or(0.37 + 0.29 * i as f64);
        env.insert(*s, Complex64::new(v, 0.0));
    }
    env
}

/// Whether `e` vanishes identically: by the normal form, or else numerically at several times
/// (complex arithmetic, so that a case condition the check values violate does not matter).
pub(crate) fn vanishes(ctx: &mut Ctx<'_>, e: &Expr, scale: &Expr) -> bool {
    if ctx.is_zero(e) {
        return true;
    }
    let t = ctx.sys.time;
    let symbols: Vec<Symbol> = e.symbols().into_iter().filter(|s| *s != t).collect();
    let mut env = check_env(ctx, &symbols);
    for tv in [0.0, 0.3, 0.71, 1.3] {
        env.insert(t, Complex64::new(tv, 0.0));
        let look = |s: Symbol| env.get(&s).copied();
        let (Ok(v), Ok(sc)) = (e.eval_complex(&look), scale.eval_complex(&look)) else { return false };
        if !v.is_finite() || v.norm() > 1e-7 * (1.0 + sc.norm()) {
            return false;
        }
    }
    true
}

fn solve_once(sys: &System) -> Result<ClosedForm, Failure> {
    let mut ctx = Ctx::new(sys);
    if sys.rhs.is_empty() {
        return Err(Unavailable::NotLinear.into());
    }
    let lin = linear_part(&mut ctx, &sys.rhs, &sys.coordinates)
        .map_err(|_| Unavailable::NotLinear)?
        .ok_or(Unavailable::NotLinear)?;
    let mut cond = Condition::default();
    let mut solutions: Vec<Option<Expr>> = vec![None; sys.coordinates.len()];
    let mut roots = Vec::new();
    for comp in components(&lin.p, &lin.k) {
        let group = solve_group(&mut ctx, &lin, &comp, &mut cond)?;
        // report the characteristic roots only (not the forcing's exponents)
        for r in roots_of(&group.characteristic) {
            match roots
                .iter_mut()
                .find(|x: &&mut Root| ctx.equivalent(&x.re, &r.re) && ctx.equivalent(&x.im, &r.im))
            {
                Some(x) => x.multiplicity += r.multiplicity,
                None => roots.push(r),
            }
        }
        for (ii, &i) in group.coords.iter().enumerate() {
            solutions[i] = Some(assemble(&mut ctx, &group.clusters, &group.coefficients[ii]));
        }
    }
    let solutions: Vec<(Symbol, Expr)> =
        sys.coordinates.iter().zip(solutions).map(|(q, s)| (*q, s.unwrap_or_else(Expr::zero))).collect();
    // check: the equations and the initial values
    let t = sys.time;
    let rates: Vec<Expr> =
        solutions.iter().map(|(_, x)| x.diff(t).unwrap_or_else(|_| Expr::zero())).collect();
    for (i, (q, x)) in solutions.iter().enumerate() {
        let acc = rates[i].diff(t).map_err(|_| Unavailable::Unverified)?;
        let mut f = Vec::new();
        for (j, (_, y)) in solutions.iter().enumerate() {
            f.push(&lin.k[i][j] * y);
            f.push(&lin.p[i][j] * &rates[j]);
        }
        f.push(lin.h[i].clone());
        let f = Expr::add(f);
        if !vanishes(&mut ctx, &(&acc - &f), &(Expr::powi(acc.clone(), 2) + Expr::powi(f.clone(), 2))) {
            return Err(Unavailable::Unverified.into());
        }
        let x0 = x.subs(t, &Expr::zero());
        let v0 = rates[i].subs(t, &Expr::zero());
        for (val, s) in [(x0, *q), (v0, q.derivative())] {
            let init = sys.initial_value(s);
            if !vanishes(&mut ctx, &(&val - &init), &(Expr::powi(init.clone(), 2) + Expr::one())) {
                return Err(Unavailable::Unverified.into());
            }
        }
    }
    let named = named::named(&mut ctx, &solutions);
    Ok(ClosedForm { solutions, roots, condition: cond.into_option(), substitutions: Vec::new(), named })
}

/// Solve `eq = 0` for one parameter, to sit exactly on a boundary case the values are on:
/// a parameter in which the equation is linear, or quadratic without linear term for a
/// positive one; later parameters first. The solution must reproduce the parameter's value.
pub(crate) fn eliminate(ctx: &mut Ctx<'_>, eq: &Expr) -> Option<(Symbol, Expr)> {
    let nf = ctx.nf(eq);
    let num = nf.numerator().to_expr();
    let params: Vec<Symbol> =
        ctx.sys.parameters.iter().rev().map(|(s, _)| *s).filter(|s| num.contains(*s)).collect();
    for s in params {
        let Some(c) = coefficients(ctx, &num, s, 2) else { continue };
        if c.iter().any(|x| x.contains(s)) {
            continue;
        }
        let value = match c.len() {
            2 => ctx.normal(&-(&c[0] / &c[1])),
            3 if c[1].is_zero() && ctx.sys.assumptions.is_positive(s) => {
                ctx.normal(&Expr::sqrt(-(&c[0] / &c[2])))
            }
            _ => continue,
        };
        let (Some(v), Some(&want)) = (ctx.value(&value), ctx.values.get(&s)) else { continue };
        if (v - want).abs() <= 1e-6 * (1.0 + want.abs()) {
            return Some((s, value));
        }
    }
    None
}

/// The closed-form solution of `system` with its initial values, when its equations are linear
/// with constant coefficients (see the module documentation).
pub fn closed_form(system: &System) -> Result<ClosedForm, Unavailable> {
    let mut substitutions: Vec<(Symbol, Expr)> = Vec::new();
    let mut boundary = Condition::default();
    let mut sys = system.clone();
    for _ in 0..4 {
        match solve_once(&sys) {
            Ok(mut cf) => {
                let mut cond = boundary.clone();
                if let Some(c) = &cf.condition {
                    cond.extend(c);
                }
                cf.condition = cond.into_option();
                cf.substitutions = substitutions;
                return Ok(cf);
            }
            Err(Failure::Unavailable(u)) => return Err(u),
            Err(Failure::Degenerate(eq)) => {
                let mut ctx = Ctx::new(&sys);
                let Some((s, value)) = eliminate(&mut ctx, &eq) else {
                    return Err(Unavailable::Undecided { quantity: ctx.simplify(&eq).to_string() });
                };
                let c = ctx.constraint(&eq, crate::sign::Sign::Zero);
                boundary.push(c);
                let value = ctx.simplify(&value);
                substitutions.push((s, value.clone()));
                sys.rhs = sys.rhs.iter().map(|e| e.subs(s, &value)).collect();
                sys.initial = sys.initial.iter().map(|(q, e)| (*q, e.subs(s, &value))).collect();
            }
        }
    }
    Err(Unavailable::Unverified)
}
