//! The characteristic roots of a coupled group, by formula, in clusters (see the parent module).

use super::*;

/// The symbol of the characteristic polynomial (a name no model can have).
pub(super) fn lambda() -> Symbol {
    Symbol::new("λ")
}

/// The largest coupled group whose characteristic polynomial is formed symbolically: its
/// degree is twice the group's size, and the root formulas go to degree four (after factors of
/// `λ`), so a larger group rarely has them; above it the class is decided at the values.
pub const MAX_SYMBOLIC_GROUP: usize = 6;

/// The coefficients in `λ` of `det(λ² I - λ P - K)` over the coordinates `comp`, `None` when
/// the group has more than [`MAX_SYMBOLIC_GROUP`] coordinates.
pub(crate) fn characteristic(
    ctx: &mut Ctx<'_>,
    p: &[Vec<Expr>],
    k: &[Vec<Expr>],
    comp: &[usize],
) -> Option<Vec<Expr>> {
    if comp.len() > MAX_SYMBOLIC_GROUP {
        return None;
    }
    let l = Expr::sym(lambda());
    let m: Vec<Vec<NormalForm>> = comp
        .iter()
        .map(|&i| {
            comp.iter()
                .map(|&j| {
                    let diag = if i == j { Expr::powi(l.clone(), 2) } else { Expr::zero() };
                    let e = diag - &l * &p[i][j] - &k[i][j];
                    ctx.nf(&e)
                })
                .collect()
        })
        .collect();
    let det = determinant(&mut ctx.norm, m).to_expr();
    coefficients(ctx, &det, lambda(), 2 * comp.len())
}

/// `sqrt(A + s*sqrt(B))`, denested to `sqrt((A+C)/2) + s*sqrt((A-C)/2)` when `C = sqrt(A^2 - B)`
/// has no root (the frequencies `ω* ± ω` of (6.113j) come out this way).
pub(super) fn denest(ctx: &mut Ctx<'_>, a: &Expr, s: i64, b: &Expr) -> Expr {
    let plain = ctx.normal(&Expr::sqrt(a + Expr::int(s) * Expr::sqrt(b.clone())));
    let c2 = ctx.normal(&(Expr::powi(a.clone(), 2) - b));
    let c = ctx.normal(&Expr::sqrt(c2));
    if has_root(&c) {
        return plain;
    }
    let half = Expr::rational(1, 2);
    let x = ctx.normal(&(&half * (a + &c)));
    let y = ctx.normal(&(&half * (a - &c)));
    let denested = ctx.normal(&(Expr::sqrt(x) + Expr::int(s) * Expr::sqrt(y)));
    // the identity needs A >= C >= 0, which holds where the plain root is real; check at the values
    match (ctx.value(&plain), ctx.value(&denested)) {
        (Some(u), Some(v)) if (u - v).abs() > 1e-9 * (1.0 + u.abs()) => plain,
        _ => denested,
    }
}

/// Decide a sign that chooses a case: proved, at the values (recorded), or fail.
pub(super) fn case_sign(ctx: &mut Ctx<'_>, e: &Expr, cond: &mut Condition) -> Result<Sign, Failure> {
    let d = ctx.decide(e);
    match d {
        Decided::Proved(s) => Ok(s),
        Decided::ByValue(Sign::Zero) => Err(Failure::Degenerate(e.clone())),
        Decided::ByValue(s) => {
            ctx.record(cond, e, d);
            Ok(s)
        }
        Decided::Unknown => Err(Unavailable::Undecided { quantity: ctx.simplify(e).to_string() }.into()),
    }
}

/// For an undamped group of two coordinates, the discriminant of its quadratic in `μ = λ²`,
/// `tr(K)^2/4 - det(K)`, in two forms whose sign the structure often proves where the
/// expanded normal form leaves it to the parameter values: `(K11 - K22)^2/4 + K12*K21` (a
/// square plus a product of two couplings of one sign: the hanging double pendulum's modes
/// are real for every positive mass and length), and `det(K) = K11*K22 - K12*K21`, whose proved
/// negative sign makes the discriminant positive (a square minus a negative number: one link
/// up).
pub(super) struct PairDiscriminant {
    square_plus_coupling: Expr,
    determinant: Expr,
}

pub(super) fn undamped_pair_discriminant(
    p: &[Vec<Expr>],
    k: &[Vec<Expr>],
    comp: &[usize],
) -> Option<PairDiscriminant> {
    let &[i, j] = comp else { return None };
    if !comp.iter().all(|&a| comp.iter().all(|&b| p[a][b].is_zero())) {
        return None;
    }
    let difference = &k[i][i] - &k[j][j];
    Some(PairDiscriminant {
        square_plus_coupling: Expr::rational(1, 4) * Expr::powi(difference, 2) + &k[i][j] * &k[j][i],
        determinant: &k[i][i] * &k[j][j] - &k[i][j] * &k[j][i],
    })
}

impl PairDiscriminant {
    /// The discriminant's sign when one of the forms proves it.
    fn proved_sign(&self, ctx: &mut Ctx<'_>) -> Option<Sign> {
        if let Decided::Proved(s) = ctx.decide(&self.square_plus_coupling) {
            return Some(s);
        }
        match ctx.decide(&self.determinant) {
            Decided::Proved(Sign::Negative) => Some(Sign::Positive),
            _ => None,
        }
    }
}

/// Clusters of the roots of `sum c_k λ^k`; `pair_discriminant` is
/// [`undamped_pair_discriminant`] of the group when it applies.
pub(super) fn root_clusters(
    ctx: &mut Ctx<'_>,
    c: &[Expr],
    pair_discriminant: Option<&PairDiscriminant>,
    cond: &mut Condition,
) -> Result<Vec<Cluster>, Failure> {
    let zeros = c.iter().take_while(|x| x.is_zero()).count();
    let mut out = Vec::new();
    if zeros > 0 {
        out.push(Cluster::exp(Expr::zero(), zeros));
    }
    let r = &c[zeros..];
    let norm = |ctx: &mut Ctx<'_>, e: Expr| ctx.normal(&e);
    match r.len() {
        0 | 1 => {}
        2 => {
            let a = norm(ctx, -(&r[0] / &r[1]));
            out.push(Cluster::exp(a, 1));
        }
        3 => {
            let m = norm(ctx, -(&r[1] / (Expr::int(2) * &r[2])));
            let disc = norm(ctx, Expr::powi(m.clone(), 2) - &r[0] / &r[2]);
            match case_sign(ctx, &disc, cond)? {
                Sign::Zero => out.push(Cluster::exp(m, 2)),
                Sign::Positive => {
                    let d = norm(ctx, Expr::sqrt(disc));
                    if m.is_zero() {
                        out.push(Cluster { a: m, b: d, shape: Shape::Hyper, mult: 1 });
                    } else {
                        out.push(Cluster::exp(norm(ctx, &m + &d), 1));
                        out.push(Cluster::exp(norm(ctx, &m - &d), 1));
                    }
                }
                Sign::Negative => {
                    let b = norm(ctx, Expr::sqrt(-disc));
                    out.push(Cluster { a: m, b, shape: Shape::Trig, mult: 1 });
                }
            }
        }
        5 if r[1].is_zero() && r[3].is_zero() => {
            // a quadratic in μ = λ²
            let m = norm(ctx, -(&r[2] / (Expr::int(2) * &r[4])));
            let e = norm(ctx, Expr::powi(m.clone(), 2) - &r[0] / &r[4]);
            let e_sign = match pair_discriminant.and_then(|d| d.proved_sign(ctx)) {
                Some(s) => s,
                None => case_sign(ctx, &e, cond)?,
            };
            match e_sign {
                Sign::Positive => {
                    for s in [-1, 1] {
                        let mu = norm(ctx, &m + Expr::int(s) * Expr::sqrt(e.clone()));
                        match case_sign(ctx, &mu, cond)? {
                            Sign::Zero => out.push(Cluster::exp(Expr::zero(), 2)),
                            Sign::Positive => {
                                let b = denest(ctx, &m, s, &e);
                                out.push(Cluster { a: Expr::zero(), b, shape: Shape::Hyper, mult: 1 });
                            }
                            Sign::Negative => {
                                let neg_m = norm(ctx, -&m);
                                let b = denest(ctx, &neg_m, -s, &e);
                                out.push(Cluster { a: Expr::zero(), b, shape: Shape::Trig, mult: 1 });
                            }
                        }
                    }
                }
                Sign::Zero => match case_sign(ctx, &m, cond)? {
                    Sign::Zero => out.push(Cluster::exp(Expr::zero(), 4)),
                    Sign::Positive => {
                        let b = norm(ctx, Expr::sqrt(m));
                        out.push(Cluster { a: Expr::zero(), b, shape: Shape::Hyper, mult: 2 });
                    }
                    Sign::Negative => {
                        let b = norm(ctx, Expr::sqrt(-m));
                        out.push(Cluster { a: Expr::zero(), b, shape: Shape::Trig, mult: 2 });
                    }
                },
                Sign::Negative => {
                    // μ = m ± i sqrt(-e); λ = ±(x + i y), x^2 - y^2 = m, x^2 + y^2 = |μ|
                    let modulus = norm(ctx, Expr::sqrt(&r[0] / &r[4]));
                    let half = Expr::rational(1, 2);
                    let x = norm(ctx, Expr::sqrt(&half * (&modulus + &m)));
                    let y = norm(ctx, Expr::sqrt(&half * (&modulus - &m)));
                    out.push(Cluster { a: x.clone(), b: y.clone(), shape: Shape::Trig, mult: 1 });
                    out.push(Cluster { a: norm(ctx, -x), b: y, shape: Shape::Trig, mult: 1 });
                }
            }
        }
        _ => {
            let poly = crate::poly::polynomial(c, &Expr::sym(lambda()));
            return Err(Unavailable::Roots { polynomial: ctx.simplify(&poly).to_string() }.into());
        }
    }
    Ok(out)
}

pub(crate) fn roots_of(clusters: &[Cluster]) -> Vec<Root> {
    let mut out = Vec::new();
    for c in clusters {
        match c.shape {
            Shape::Exp => out.push(Root { re: c.a.clone(), im: Expr::zero(), multiplicity: c.mult }),
            Shape::Trig => {
                out.push(Root { re: c.a.clone(), im: c.b.clone(), multiplicity: c.mult });
                out.push(Root { re: c.a.clone(), im: -&c.b, multiplicity: c.mult });
            }
            Shape::Hyper => {
                out.push(Root { re: c.b.clone(), im: Expr::zero(), multiplicity: c.mult });
                out.push(Root { re: -&c.b, im: Expr::zero(), multiplicity: c.mult });
            }
        }
    }
    out
}

/// The characteristic-root clusters of a coupled group (also used for stability).
pub(crate) fn group_clusters(
    ctx: &mut Ctx<'_>,
    p: &[Vec<Expr>],
    k: &[Vec<Expr>],
    comp: &[usize],
    cond: &mut Condition,
) -> Result<Vec<Cluster>, Option<Expr>> {
    let Some(c) = characteristic(ctx, p, k, comp) else { return Err(None) };
    let pair = undamped_pair_discriminant(p, k, comp);
    match root_clusters(ctx, &c, pair.as_ref(), cond) {
        Ok(cl) => Ok(cl),
        Err(Failure::Degenerate(e)) => Err(Some(e)),
        Err(Failure::Unavailable(_)) => Err(None),
    }
}
