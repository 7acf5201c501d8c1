//! Polynomials in one symbol with symbolic coefficients: coefficients by Taylor's formula
//! (checked against the normal form), and real roots by formula — linear, quadratic,
//! biquadratic, with factors of the symbol taken out first.

use motus_expr::{Expr, Symbol};

use crate::sign::{Condition, Decided, Sign};
use crate::system::Ctx;

/// The coefficients `c_0 … c_d` (normal forms) of `e` as a polynomial in `s` of degree at
/// most `max_degree`, or `None` when it is not one. Trailing zero coefficients are dropped;
/// the zero polynomial has no coefficients.
pub(crate) fn coefficients(ctx: &mut Ctx<'_>, e: &Expr, s: Symbol, max_degree: usize) -> Option<Vec<Expr>> {
    let mut coeffs = Vec::new();
    let mut d = ctx.normal(e);
    let mut factorial = 1i64;
    for k in 0..=max_degree {
        if k > 0 {
            factorial *= k as i64;
        }
        let at0 = ctx.normal(&d.subs(s, &Expr::zero()));
        if at0.contains(s) {
            return None;
        }
        coeffs.push(ctx.normal(&Expr::div(at0, Expr::int(factorial))));
        d = ctx.normal(&d.diff(s).ok()?);
        if d.is_zero() {
            break;
        }
    }
    let sum =
        Expr::add(coeffs.iter().enumerate().map(|(k, c)| c * Expr::powi(Expr::sym(s), k as i64)).collect());
    if !ctx.equivalent(&sum, e) {
        return None;
    }
    while coeffs.last().is_some_and(Expr::is_zero) {
        coeffs.pop();
    }
    Some(coeffs)
}

/// `sum c_k s^k`.
pub(crate) fn polynomial(coeffs: &[Expr], s: &Expr) -> Expr {
    Expr::add(coeffs.iter().enumerate().map(|(k, c)| c * Expr::powi(s.clone(), k as i64)).collect())
}

/// A real root and the condition under which it is one.
#[derive(Clone, Debug)]
pub(crate) struct RealRoot {
    pub value: Expr,
    pub condition: Condition,
}

/// The real roots of `sum c_k x^k` (not the zero polynomial) by formula, each with the
/// condition it needs; `None` when no formula applies (degree above 2, not biquadratic).
/// Signs are decided as in [`Ctx::decide`]; a root that does not exist at the parameter
/// values is left out, one whose existence cannot be decided carries its condition.
pub(crate) fn real_roots(ctx: &mut Ctx<'_>, coeffs: &[Expr]) -> Option<Vec<RealRoot>> {
    let zeros = coeffs.iter().take_while(|c| c.is_zero()).count();
    let mut out = Vec::new();
    if zeros > 0 {
        out.push(RealRoot { value: Expr::zero(), condition: Condition::default() });
    }
    let rest = &coeffs[zeros.min(coeffs.len())..];
    out.extend(roots_without_zero(ctx, rest, Condition::default())?);
    Some(out)
}

fn roots_without_zero(ctx: &mut Ctx<'_>, c: &[Expr], cond: Condition) -> Option<Vec<RealRoot>> {
    let Some((lead, lower)) = c.split_last() else { return Some(Vec::new()) };
    let mut cond = cond;
    let d = ctx.decide(lead);
    match d {
        Decided::ByValue(Sign::Zero) => {
            let mut cz = cond.clone();
            ctx.record(&mut cz, lead, d);
            return roots_without_zero(ctx, lower, cz);
        }
        Decided::Unknown => {
            let constraint = crate::sign::Constraint {
                expr: ctx.simplify(lead),
                relation: crate::sign::Relation::NotEqual,
            };
            cond.push(constraint);
        }
        _ => {}
    }
    let q = |ctx: &mut Ctx<'_>, e: Expr| ctx.normal(&e);
    match c.len() {
        0 | 1 => Some(Vec::new()),
        2 => {
            let v = q(ctx, -(&c[0] / &c[1]));
            Some(vec![RealRoot { value: v, condition: cond }])
        }
        3 => Some(quadratic(ctx, &c[0], &c[1], &c[2], cond)),
        5 if c[1].is_zero() && c[3].is_zero() => {
            let mut out = Vec::new();
            for mu in quadratic(ctx, &c[0], &c[2], &c[4], cond) {
                let d = ctx.decide(&mu.value);
                match d.sign() {
                    Some(Sign::Negative) => {}
                    Some(Sign::Zero) => {
                        let mut cz = mu.condition.clone();
                        ctx.record(&mut cz, &mu.value, d);
                        out.push(RealRoot { value: Expr::zero(), condition: cz });
                    }
                    sign => {
                        let mut cp = mu.condition.clone();
                        if sign.is_none() {
                            cp.push(crate::sign::Constraint {
                                expr: ctx.simplify(&mu.value),
                                relation: crate::sign::Relation::GreaterOrEqual,
                            });
                        } else {
                            ctx.record(&mut cp, &mu.value, d);
                        }
                        let r = q(ctx, Expr::sqrt(mu.value.clone()));
                        out.push(RealRoot { value: q(ctx, -&r), condition: cp.clone() });
                        out.push(RealRoot { value: r, condition: cp });
                    }
                }
            }
            Some(out)
        }
        _ => None,
    }
}

/// Real roots of `c2 x^2 + c1 x + c0`, `c2` nonzero: `m ± sqrt(m^2 - c0/c2)`, `m = -c1/(2 c2)`.
fn quadratic(ctx: &mut Ctx<'_>, c0: &Expr, c1: &Expr, c2: &Expr, cond: Condition) -> Vec<RealRoot> {
    let m = ctx.normal(&-(c1 / (Expr::int(2) * c2)));
    let disc = ctx.normal(&(Expr::powi(m.clone(), 2) - c0 / c2));
    let d = ctx.decide(&disc);
    let mut cond = cond;
    match d.sign() {
        Some(Sign::Negative) => Vec::new(),
        Some(Sign::Zero) => {
            ctx.record(&mut cond, &disc, d);
            vec![RealRoot { value: m, condition: cond }]
        }
        sign => {
            if sign.is_none() {
                cond.push(crate::sign::Constraint {
                    expr: ctx.simplify(&disc),
                    relation: crate::sign::Relation::GreaterOrEqual,
                });
            } else {
                ctx.record(&mut cond, &disc, d);
            }
            let r = ctx.normal(&Expr::sqrt(disc));
            let lo = ctx.normal(&(&m - &r));
            let hi = ctx.normal(&(&m + &r));
            vec![RealRoot { value: lo, condition: cond.clone() }, RealRoot { value: hi, condition: cond }]
        }
    }
}
