//! Infinitesimal stability of a relative equilibrium (§6.14): the linearised equations
//! `χ'' = P χ' + K χ` about it (the Jacobian of the first-order system), the chapter's
//! `α = -∂f/∂q'`, `β = -∂f/∂q` of (6.102) for one coordinate and the classification (6.105);
//! for several coordinates the characteristic roots (symbolic where the groups factor,
//! numeric eigenvalues otherwise) classified by the same rule.

use std::fmt;

use motus_expr::{BigRational, Expr, NormalForm, Symbol};
use nalgebra::DMatrix;
use num_complex::Complex64;
use num_traits::Zero;

use crate::AnalysisError;
use crate::closed_form::{Shape, group_clusters};
use crate::linear::{Matrix, components, jacobian};
use crate::sign::{Condition, Decided, Sign};
use crate::spectrum::classify_rational;
use crate::system::Ctx;

mod numeric;
pub(crate) use numeric::linearize_numeric;

/// The classes of (6.105), in the chapter's words.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Class {
    InfinitesimallyStable,
    AsymptoticallyStable,
    NeutrallyStable,
    Unstable,
}

impl Class {
    pub fn as_str(self) -> &'static str {
        match self {
            Class::InfinitesimallyStable => "infinitesimally stable",
            Class::AsymptoticallyStable => "asymptotically stable",
            Class::NeutrallyStable => "neutrally stable",
            Class::Unstable => "unstable",
        }
    }
}

impl fmt::Display for Class {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The table after (6.105): (a) `α = 0, β > 0` infinitesimally stable, (b) `α > 0, β > 0`
/// asymptotically stable, (c) `α > 0, β = 0` neutrally stable, (d) unstable otherwise.
pub fn classify(alpha: Sign, beta: Sign) -> Class {
    match (alpha, beta) {
        (Sign::Zero, Sign::Positive) => Class::InfinitesimallyStable,
        (Sign::Positive, Sign::Positive) => Class::AsymptoticallyStable,
        (Sign::Positive, Sign::Zero) => Class::NeutrallyStable,
        _ => Class::Unstable,
    }
}

/// What the linearisation about one point tells.
#[derive(Clone, Debug, Default)]
pub struct Linearization {
    /// `α` and `β` of (6.102), one coordinate.
    pub alpha: Option<Expr>,
    pub beta: Option<Expr>,
    /// `∂f_i/∂q_j` and `∂f_i/∂q_j'` at the point.
    pub stiffness: Vec<Vec<Expr>>,
    pub damping: Vec<Vec<Expr>>,
    pub class: Option<Class>,
    /// The signs decided at the parameter values that the class rests on.
    pub condition: Condition,
    /// One coordinate, the class resting on one sign taken at the values: the class with that
    /// sign reversed, and its condition (`unstable when k_s/m - omega^2 < 0`).
    pub otherwise: Option<(Class, Condition)>,
    /// The eigenvalues of the first-order Jacobian at the parameter values.
    pub eigenvalues: Vec<Complex64>,
    /// Circular frequencies of small oscillations (the imaginary parts of the roots).
    pub frequencies: Vec<Expr>,
    /// Where the frequencies are real, when that was decided at the parameter values.
    pub frequency_condition: Condition,
    pub notes: Vec<String>,
    /// Linearised in floating point (an equilibrium found numerically): the entries, `α`, `β`
    /// and the frequencies are numbers rounded to 10 significant digits.
    pub numeric: bool,
}

/// The signs' constraints that decide the class of the table, minimal for "unstable".
fn table_condition(ctx: &mut Ctx<'_>, alpha: &Expr, da: Decided, beta: &Expr, db: Decided) -> Condition {
    let mut cond = Condition::default();
    let (Some(sa), Some(sb)) = (da.sign(), db.sign()) else { return cond };
    if classify(sa, sb) == Class::Unstable {
        // one negative coefficient decides alone
        if sb == Sign::Negative {
            ctx.record(&mut cond, beta, db);
            return cond;
        }
        if sa == Sign::Negative {
            ctx.record(&mut cond, alpha, da);
            return cond;
        }
    }
    ctx.record(&mut cond, alpha, da);
    ctx.record(&mut cond, beta, db);
    cond
}

/// When exactly one of `α`, `β` has its sign taken at the values (nonzero) and the other is
/// proved: the class with that sign reversed, and the reversed constraint.
fn reversed(
    ctx: &mut Ctx<'_>,
    alpha: &Expr,
    da: Decided,
    beta: &Expr,
    db: Decided,
) -> Option<(Class, Condition)> {
    let flip = |s: Sign| match s {
        Sign::Positive => Some(Sign::Negative),
        Sign::Negative => Some(Sign::Positive),
        Sign::Zero => None,
    };
    let (class, e, s) = match (da, db) {
        (Decided::ByValue(a), Decided::Proved(b)) => (classify(flip(a)?, b), alpha, flip(a)?),
        (Decided::Proved(a), Decided::ByValue(b)) => (classify(a, flip(b)?), beta, flip(b)?),
        _ => return None,
    };
    let mut cond = Condition::default();
    cond.push(ctx.constraint(e, s));
    Some((class, cond))
}

fn rounded(v: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let digits = 10 - v.abs().log10().ceil() as i32;
    let f = 10f64.powi(digits.clamp(-300, 300));
    let r = (v * f).round() / f;
    if r == 0.0 { 0.0 } else { r }
}

/// Eigenvalues rounded to 10 significant digits and sorted, for stable output.
pub(crate) fn tidy(mut ev: Vec<Complex64>) -> Vec<Complex64> {
    for z in ev.iter_mut() {
        let scale = z.norm();
        let small = |x: f64| if x.abs() <= 1e-12 * scale.max(1e-300) { 0.0 } else { x };
        *z = Complex64::new(rounded(small(z.re)), rounded(small(z.im)));
    }
    ev.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    ev
}

/// The first-order Jacobian `[[0, I], [K, P]]` at the values.
fn numeric_jacobian(ctx: &Ctx<'_>, k: &[Vec<Expr>], p: &[Vec<Expr>]) -> Option<DMatrix<f64>> {
    let n = k.len();
    let mut j = DMatrix::<f64>::zeros(2 * n, 2 * n);
    for i in 0..n {
        j[(i, n + i)] = 1.0;
        for c in 0..n {
            j[(n + i, c)] = ctx.value(&k[i][c])?;
            j[(n + i, n + c)] = ctx.value(&p[i][c])?;
        }
    }
    Some(j)
}

/// Whether the expression holds `0^(-n)`, what substituting a point into `1/sin(theta)` leaves.
fn divides_by_zero(e: &Expr) -> bool {
    // a division by zero is the undefined value (motus-expr), no longer a power `0^-n`
    if e.contains_undefined() {
        return true;
    }
    let mut found = false;
    e.visit(&mut |x| {
        if let motus_expr::Kind::Pow(b, p) = x.kind()
            && b.is_zero()
            && p.as_num().is_some_and(|n| n < &motus_expr::BigRational::from_integer(0.into()))
        {
            found = true;
        }
    });
    found
}

/// Linearise the equations about the rest point `point` (coordinates not listed stay
/// symbolic) and classify it.
pub(crate) fn linearize(ctx: &mut Ctx<'_>, point: &[(Symbol, Expr)]) -> Result<Linearization, AnalysisError> {
    let sys = ctx.sys;
    let coords = sys.coordinates.clone();
    let at = |e: &Expr| {
        let mut out = e.clone();
        for q in &coords {
            out = out.subs(q.derivative(), &Expr::zero());
        }
        for (q, v) in point {
            out = out.subs(*q, v);
        }
        out
    };
    let mut lin = Linearization::default();
    // a division by zero there: the coordinates are singular at the point
    for f in &sys.rhs {
        let nf = ctx.nf(f);
        let mut d = nf.denominator().to_expr();
        let mut whole = f.clone();
        for (q, v) in point {
            d = d.subs(*q, v);
            whole = whole.subs(*q, v);
        }
        let whole = ctx.normal(&whole);
        if ctx.is_zero(&d) || divides_by_zero(&whole) {
            lin.notes.push("the equations are singular here (a division by zero): not classified".to_owned());
            return Ok(lin);
        }
    }
    let (k, p) = jacobian(ctx, &sys.rhs, &coords)?;
    let at_all =
        |m: &[Vec<Expr>]| -> Vec<Vec<Expr>> { m.iter().map(|r| r.iter().map(&at).collect()).collect() };
    let (k, p) = match &sys.mass_matrix {
        None => (at_all(&k), at_all(&p)),
        Some(m) => match mass_inverse_times(ctx, &at_all(m), &at_all(&k), &at_all(&p)) {
            Some(pair) => pair,
            None => {
                lin.notes.push("the mass matrix M is singular here: not classified".to_owned());
                return Ok(lin);
            }
        },
    };
    let k: Vec<Vec<Expr>> = k.iter().map(|r| r.iter().map(|e| ctx.simplify(e)).collect()).collect();
    let p: Vec<Vec<Expr>> = p.iter().map(|r| r.iter().map(|e| ctx.simplify(e)).collect()).collect();
    if k.iter().chain(p.iter()).flatten().any(divides_by_zero) {
        lin.notes.push("the equations are singular here (a division by zero): not classified".to_owned());
        return Ok(lin);
    }
    let jac = numeric_jacobian(ctx, &k, &p);
    if let Some(j) = &jac {
        lin.eigenvalues = tidy(j.complex_eigenvalues().iter().copied().collect());
    }
    if coords.len() == 1 {
        let alpha = ctx.simplify(&-&p[0][0]);
        let beta = ctx.simplify(&-&k[0][0]);
        let (da, db) = (ctx.decide(&alpha), ctx.decide(&beta));
        if let (Some(sa), Some(sb)) = (da.sign(), db.sign()) {
            lin.class = Some(classify(sa, sb));
            lin.condition = table_condition(ctx, &alpha, da, &beta, db);
            lin.otherwise = reversed(ctx, &alpha, da, &beta, db);
        }
        // small oscillations: β - α²/4 > 0, the damped frequency (6.86e), (6.104d)
        let r2 = ctx.normal(&(&beta - Expr::rational(1, 4) * Expr::powi(alpha.clone(), 2)));
        let d2 = ctx.decide(&r2);
        if d2.sign() == Some(Sign::Positive) {
            ctx.record(&mut lin.frequency_condition, &r2, d2);
            let r = ctx.simplify(&Expr::sqrt(r2));
            lin.frequencies.push(r);
        }
        lin.alpha = Some(alpha);
        lin.beta = Some(beta);
    } else if let Some((class, notes)) = classify_without_cyclic(ctx, &coords, &k, &p) {
        lin.class = class;
        lin.notes.extend(notes);
    } else {
        classify_several(ctx, &k, &p, jac.as_ref(), &mut lin);
    }
    lin.stiffness = k;
    lin.damping = p;
    Ok(lin)
}

/// The class when some coordinates are cyclic (their columns of `K` and `P` are zero: no
/// linearised equation depends on them or their rates, as the cart's `y`): the equilibria are
/// a family along them, and the class is that of the other coordinates about it, whose
/// equations (rows and columns of the cyclic ones dropped) stand alone. Along the family the
/// cyclic coordinate drifts, `y = a + b*t` (a double root 0, case (d) of the table after
/// (6.105) alone): said in a note. `None` when no coordinate, or every one, is cyclic.
fn classify_without_cyclic(
    ctx: &mut Ctx<'_>,
    coords: &[Symbol],
    k: &[Vec<Expr>],
    p: &[Vec<Expr>],
) -> Option<(Option<Class>, Vec<String>)> {
    let n = k.len();
    let cyclic: Vec<usize> =
        (0..n).filter(|&c| (0..n).all(|i| k[i][c].is_zero() && p[i][c].is_zero())).collect();
    if cyclic.is_empty() || cyclic.len() == n {
        return None;
    }
    let rest: Vec<usize> = (0..n).filter(|i| !cyclic.contains(i)).collect();
    let pick = |m: &[Vec<Expr>]| -> Vec<Vec<Expr>> {
        rest.iter().map(|&i| rest.iter().map(|&j| m[i][j].clone()).collect()).collect()
    };
    let (kr, pr) = (pick(k), pick(p));
    let names: Vec<String> = cyclic.iter().map(|&c| format!("`{}`", coords[c])).collect();
    let others: Vec<String> = rest.iter().map(|&c| format!("`{}`", coords[c])).collect();
    let mut notes = vec![format!(
        "{} cyclic (no linearised equation depends on it or its rate): the equilibria are a family along it, and the class is that of {} about it; along the family {} drifts as a + b*t (a double root 0, alone case (d) of the table after (6.105))",
        if names.len() == 1 { format!("{} is", names[0]) } else { format!("{} are", names.join(", ")) },
        others.join(", "),
        names.join(", ")
    )];
    let class = if rest.len() == 1 {
        let alpha = ctx.simplify(&-&pr[0][0]);
        let beta = ctx.simplify(&-&kr[0][0]);
        let (da, db) = (ctx.decide(&alpha), ctx.decide(&beta));
        match (da.sign(), db.sign()) {
            (Some(sa), Some(sb)) => {
                let cond = table_condition(ctx, &alpha, da, &beta, db);
                let how = if cond.is_empty() {
                    "signs proved".to_owned()
                } else {
                    format!("signs at the parameter values: {cond}")
                };
                notes.push(format!("alpha = {alpha}, beta = {beta} of (6.102) for {} ({how})", others[0]));
                Some(classify(sa, sb))
            }
            _ => None,
        }
    } else {
        let mut sub = Linearization::default();
        let jac = numeric_jacobian(ctx, &kr, &pr);
        if let Some(j) = &jac {
            sub.eigenvalues = tidy(j.complex_eigenvalues().iter().copied().collect());
        }
        classify_several(ctx, &kr, &pr, jac.as_ref(), &mut sub);
        notes.extend(sub.notes);
        sub.class
    };
    Some((class, notes))
}

/// `(M0^-1 Kf, M0^-1 Pf)` for the mass matrix `M0` at an equilibrium of `M q'' = f` and
/// `f`'s derivatives `Kf`, `Pf` there: at `f(q_E, 0) = 0` the derivative of `M^-1 f` is
/// `M^-1` times `f`'s (the term of `M^-1`'s own derivative is multiplied by `f = 0`). Exact
/// (Gauss–Jordan over normal forms, one right side per column); `None` when `M0` is singular.
fn mass_inverse_times(
    ctx: &mut Ctx<'_>,
    m0: &[Vec<Expr>],
    kf: &[Vec<Expr>],
    pf: &[Vec<Expr>],
) -> Option<(Matrix, Matrix)> {
    let n = m0.len();
    let a: Vec<Vec<NormalForm>> = m0.iter().map(|r| r.iter().map(|e| ctx.nf(e)).collect()).collect();
    let solve = |ctx: &mut Ctx<'_>, b: &[Vec<Expr>]| -> Option<Vec<Vec<Expr>>> {
        let mut out = vec![vec![Expr::zero(); n]; n];
        for c in 0..n {
            let col: Vec<NormalForm> = (0..n).map(|i| ctx.nf(&b[i][c])).collect();
            let assumptions = &ctx.sys.assumptions;
            let x = crate::linalg::solve_unique(&mut ctx.norm, assumptions, a.clone(), col, n)?;
            for (i, v) in x.iter().enumerate() {
                out[i][c] = v.to_expr();
            }
        }
        Some(out)
    };
    Some((solve(ctx, kf)?, solve(ctx, pf)?))
}

/// `K` and `P` at the parameter values as exact rationals (the values as the decimals they
/// print as), when every entry is a rational there.
fn rational_matrices(ctx: &mut Ctx<'_>, k: &[Vec<Expr>], p: &[Vec<Expr>]) -> Option<RationalPair> {
    let values: Vec<(Symbol, Expr)> =
        ctx.values.iter().map(|(s, v)| (*s, crate::system::number(*v))).collect();
    let mut at = |e: &Expr| -> Option<BigRational> {
        if e.is_zero() {
            return Some(BigRational::zero());
        }
        let mut x = e.clone();
        for s in e.symbols() {
            let (_, v) = values.iter().find(|(q, _)| *q == s)?;
            x = x.subs(s, v);
        }
        ctx.normal(&x).as_num().cloned()
    };
    let mut convert = |m: &[Vec<Expr>]| -> Option<Vec<Vec<BigRational>>> {
        m.iter().map(|row| row.iter().map(&mut at).collect()).collect()
    };
    Some((convert(k)?, convert(p)?))
}

type RationalPair = (Vec<Vec<BigRational>>, Vec<Vec<BigRational>>);

/// The class at the parameter values: exactly ([`crate::spectrum`]) when the matrices are
/// rational there and the method applies; else from the floating-point eigenvalues only when
/// they are clearly off the imaginary axis (an eigenvalue on it, or near it, is a question of
/// exact arithmetic: not decided).
fn decide_at_values(
    ctx: &mut Ctx<'_>,
    k: &[Vec<Expr>],
    p: &[Vec<Expr>],
    jac: Option<&DMatrix<f64>>,
    eigenvalues: &[Complex64],
    notes: &mut Vec<String>,
) -> Option<Class> {
    let mut reason = None;
    if let Some((kq, pq)) = rational_matrices(ctx, k, p) {
        let exact = classify_rational(&kq, &pq);
        if exact.class.is_some() {
            notes.push(exact.reason);
            return exact.class;
        }
        reason = Some(exact.reason);
    }
    jac?;
    let class = off_the_axis(eigenvalues, eigenvalue_margin(eigenvalues));
    match class {
        Some(_) => notes.push("classified by the eigenvalues at the parameter values (floating point, clear of the imaginary axis)".to_owned()),
        None => notes.push(format!(
            "not decided: eigenvalues on or near the imaginary axis at the parameter values{}",
            reason.map(|r| format!(" ({r})")).unwrap_or_default()
        )),
    }
    class
}

/// How far from the imaginary axis a floating-point eigenvalue must be to decide a class: this
/// times the largest modulus (at least 1).
const EIGENVALUE_MARGIN: f64 = 1e-6;

fn eigenvalue_margin(eigenvalues: &[Complex64]) -> f64 {
    EIGENVALUE_MARGIN * eigenvalues.iter().map(|z| z.norm()).fold(1.0f64, f64::max)
}

/// The class the eigenvalues decide when they are clear of the imaginary axis by `margin`:
/// one to its right, unstable; all to its left, asymptotically stable; otherwise `None`.
fn off_the_axis(eigenvalues: &[Complex64], margin: f64) -> Option<Class> {
    if eigenvalues.iter().any(|z| z.re > margin) {
        Some(Class::Unstable)
    } else if eigenvalues.iter().all(|z| z.re < -margin) {
        Some(Class::AsymptoticallyStable)
    } else {
        None
    }
}

/// The largest total operation count of `K` and `P` for which the characteristic roots are
/// sought symbolically (the bundled linear models' are below 40).
pub(crate) const SYMBOLIC_ROOTS_MAX_OPERATIONS: usize = 60;

fn classify_several(
    ctx: &mut Ctx<'_>,
    k: &[Vec<Expr>],
    p: &[Vec<Expr>],
    jac: Option<&DMatrix<f64>>,
    lin: &mut Linearization,
) {
    // symbolic roots, group by group
    let mut cond = Condition::default();
    // the shape conditions of each group: an unstable class rests on its own group's only
    let mut group_conds: Vec<Condition> = Vec::new();
    let mut real_parts: Vec<(Expr, usize, bool, usize)> = Vec::new(); // (re, multiplicity, on a real root, group)
    let mut frequencies: Vec<Expr> = Vec::new();
    // the symbolic roots of a group take its characteristic polynomial's discriminants and
    // their signs through the simplifier: bounded by the size of the entries (the explicit
    // double pendulum's took minutes); above it the class is decided at the values
    let size: usize = k.iter().chain(p).flatten().map(Expr::operation_count).sum();
    if size > SYMBOLIC_ROOTS_MAX_OPERATIONS {
        lin.notes.push(format!(
            "symbolic roots not attempted: the linearisation's entries have {size} operations (more than {SYMBOLIC_ROOTS_MAX_OPERATIONS})"
        ));
        lin.class = decide_at_values(ctx, k, p, jac, &lin.eigenvalues, &mut lin.notes);
        return;
    }
    let mut symbolic = true;
    for comp in components(p, k) {
        let mut group_cond = Condition::default();
        let group = group_conds.len();
        let clusters = group_clusters(ctx, p, k, &comp, &mut group_cond);
        cond.extend(&group_cond);
        group_conds.push(group_cond);
        match clusters {
            Ok(clusters) => {
                for c in clusters {
                    match c.shape {
                        Shape::Exp => real_parts.push((c.a, c.mult, true, group)),
                        Shape::Trig => {
                            real_parts.push((c.a.clone(), c.mult, false, group));
                            if !frequencies.iter().any(|f| ctx.equivalent(f, &c.b)) {
                                frequencies.push(ctx.simplify(&c.b));
                            }
                        }
                        Shape::Hyper => {
                            real_parts.push((c.b.clone(), c.mult, true, group));
                            real_parts.push((ctx.normal(&-&c.b), c.mult, true, group));
                        }
                    }
                }
            }
            Err(_) => {
                symbolic = false;
                break;
            }
        }
    }
    if symbolic {
        let mut signs = Vec::new();
        for (re, m, real, group) in &real_parts {
            let d = ctx.decide(re);
            let Some(s) = d.sign() else {
                symbolic = false;
                break;
            };
            signs.push((s, d, re.clone(), *m, *real, *group));
        }
        if symbolic {
            let mut c2 = cond.clone();
            // a root with a positive real part decides alone: one proved positive is there for
            // every value of the parameters whatever the shape of its cluster (a ± i b or a ± b
            // with a > 0, ±b with b > 0), so the class needs no condition; else the condition
            // of its own group and its sign at the values
            let positive = |x: &&(Sign, Decided, Expr, usize, bool, usize)| x.0 == Sign::Positive;
            let proved = signs.iter().filter(positive).find(|x| matches!(x.1, Decided::Proved(_)));
            let class = if let Some((_, d, re, _, _, group)) = proved.or_else(|| signs.iter().find(positive))
            {
                c2 = if proved.is_some() { Condition::default() } else { group_conds[*group].clone() };
                ctx.record(&mut c2, re, *d);
                Some(Class::Unstable)
            } else {
                for (_, d, re, _, _, _) in &signs {
                    ctx.record(&mut c2, re, *d);
                }
                let axis: Vec<_> = signs.iter().filter(|x| x.0 == Sign::Zero).collect();
                if axis.is_empty() {
                    Some(Class::AsymptoticallyStable)
                } else if axis.iter().any(|x| x.3 > 1) {
                    // a repeated root on the axis: unstable unless it has all its eigenvectors
                    decide_at_values(ctx, k, p, jac, &lin.eigenvalues, &mut lin.notes)
                } else if axis.iter().any(|x| x.4) {
                    Some(Class::NeutrallyStable)
                } else {
                    Some(Class::InfinitesimallyStable)
                }
            };
            if class.is_some() {
                lin.class = class;
                lin.condition = c2;
                if !frequencies.is_empty() {
                    lin.frequency_condition = cond.clone();
                }
                lin.frequencies = frequencies;
            }
            return;
        }
    }
    lin.class = decide_at_values(ctx, k, p, jac, &lin.eigenvalues, &mut lin.notes);
}
