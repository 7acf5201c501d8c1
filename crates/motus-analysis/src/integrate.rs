//! A small symbolic integrator for the first integrals of §6.13: `∫ f dx` for the forms that
//! occur there — powers of a linear expression, `sin`/`cos`/`sinh`/`cosh`/`exp` of one,
//! polynomials times those (by parts), and `c*u'*h(u)` for any `h` it integrates (the
//! derivative divides: `u'/u → log(u)`, `u'*u^n`, `u'*sin(u)`, …). Every result is checked by
//! differentiating it back, exactly by the normal form and numerically at sample points; `None`
//! means no elementary antiderivative was found by these rules (not a proof that none exists).

use std::collections::BTreeMap;

use motus_expr::{BigRational, Expr, Func, Kind, Normalizer, Symbol};

/// How deep the rules may nest (by parts, substitution): bounds the work on any input.
const MAX_DEPTH: usize = 6;
/// How many rule applications one integral may take (the substitutions branch).
const MAX_STEPS: usize = 400;

/// `∫ f dx`, checked: its derivative is `f` by the normal form, and numerically at the sample
/// points (`values` binds the other symbols; a point where either side is undefined is skipped,
/// but when every symbol has a value at least one must compare).
pub fn antiderivative(
    norm: &mut Normalizer<'_>,
    f: &Expr,
    x: Symbol,
    values: &BTreeMap<Symbol, f64>,
    samples: &[f64],
) -> Option<Expr> {
    let f = norm.normal_expr(f);
    let mut budget = MAX_STEPS;
    let result = integrate(norm, &f, x, MAX_DEPTH, &mut budget)?;
    let back = result.diff(x).ok()?;
    if !norm.normalize(&(&back - &f)).is_zero() {
        return None;
    }
    let mut compared = 0;
    for &at in samples {
        let env = |s: Symbol| if s == x { Some(at) } else { values.get(&s).copied() };
        if let (Ok(a), Ok(b)) = (back.eval(&env), f.eval(&env)) {
            if (a - b).abs() > 1e-9 * (1.0 + b.abs()) {
                return None;
            }
            compared += 1;
        }
    }
    let all_bound = f.symbols().iter().all(|s| *s == x || values.contains_key(s));
    (compared > 0 || !all_bound || samples.is_empty()).then_some(result)
}

fn rational(e: &Expr) -> Option<BigRational> {
    e.as_num().cloned()
}

/// `u = a*x + b` with `a` free of `x` and nonzero: `a`.
fn linear_slope(norm: &mut Normalizer<'_>, u: &Expr, x: Symbol) -> Option<Expr> {
    let a = norm.normal_expr(&u.diff(x).ok()?);
    (!a.contains(x) && !a.is_zero()).then_some(a)
}

fn integrate(
    norm: &mut Normalizer<'_>,
    f: &Expr,
    x: Symbol,
    depth: usize,
    budget: &mut usize,
) -> Option<Expr> {
    if !f.contains(x) {
        return Some(f * &Expr::sym(x));
    }
    if depth == 0 || *budget == 0 {
        return None;
    }
    *budget -= 1;
    if let Kind::Add(terms) = f.kind() {
        let mut parts = Vec::with_capacity(terms.len());
        for t in terms.iter() {
            parts.push(integrate(norm, t, x, depth, budget)?);
        }
        return Some(Expr::add(parts));
    }
    // a constant factor out
    if let Kind::Mul(factors) = f.kind() {
        let (constant, rest): (Vec<Expr>, Vec<Expr>) = factors.iter().cloned().partition(|e| !e.contains(x));
        if !constant.is_empty() {
            return Some(Expr::mul(constant) * integrate(norm, &Expr::mul(rest), x, depth, budget)?);
        }
    }
    if let Some(r) = table(norm, f, x) {
        return Some(r);
    }
    if let Some(single) = combined_powers(norm, f, x)
        && !matches!(single.kind(), Kind::Mul(fs) if fs.iter().filter(|e| e.contains(x)).count() > 1)
    {
        return integrate(norm, &single, x, depth - 1, budget);
    }
    // a fraction whose numerator is a sum: term by term (each term normalised on its own)
    let nf = norm.normalize(f);
    let numerator = nf.numerator().to_expr();
    if !nf.denominator().is_one()
        && let Kind::Add(terms) = numerator.kind()
    {
        let den = nf.denominator().to_expr();
        let mut parts = Vec::with_capacity(terms.len());
        for t in terms.iter() {
            let term = norm.normal_expr(&(t / &den));
            parts.push(integrate(norm, &term, x, depth - 1, budget)?);
        }
        return Some(Expr::add(parts));
    }
    if let Some(r) = by_parts(norm, f, x, depth, budget) {
        return Some(r);
    }
    derivative_divides(norm, f, x, depth, budget)
}

/// The table: `x^n`, `(a*x + b)^n`, `log`-free elementary functions of a linear argument.
fn table(norm: &mut Normalizer<'_>, f: &Expr, x: Symbol) -> Option<Expr> {
    match f.kind() {
        Kind::Sym(s) if *s == x => Some(Expr::powi(Expr::sym(x), 2) / Expr::int(2)),
        Kind::Pow(base, n) if !n.contains(x) && matches!(base.kind(), Kind::Call(Func::Exp, _)) => {
            // exp(u)^n = exp(n*u)
            let a = linear_slope(norm, &(n * &base.args()[0]), x)?;
            Some(f / a)
        }
        Kind::Pow(base, n) if !n.contains(x) => {
            let a = linear_slope(norm, base, x)?;
            if rational(n).is_some_and(|n| n == BigRational::from_integer((-1).into())) {
                Some(Expr::call1(Func::Log, base.clone()) / a)
            } else {
                let n1 = n + &Expr::one();
                Some(Expr::pow(base.clone(), n1.clone()) / (a * n1))
            }
        }
        Kind::Pow(base, u) if !base.contains(x) => {
            // c^u = exp(u*log(c)), c a positive constant
            let a = linear_slope(norm, u, x)?;
            Some(f / (a * Expr::call1(Func::Log, base.clone())))
        }
        Kind::Call(func, args) if args.len() == 1 => {
            let u = &args[0];
            let a = linear_slope(norm, u, x)?;
            let r = match func {
                Func::Sin => -Expr::cos(u.clone()),
                Func::Cos => Expr::sin(u.clone()),
                Func::Exp => f.clone(),
                Func::Sinh => Expr::call1(Func::Cosh, u.clone()),
                Func::Cosh => Expr::call1(Func::Sinh, u.clone()),
                _ => return None,
            };
            Some(r / a)
        }
        _ => None,
    }
}

/// A product of powers of one base as a single power times a constant: `sqrt(2*x + 1)/(x + 1/2)`
/// (how the normal form writes `2*(2*x + 1)^(-1/2)`, its bases monic) is `2*(2*x + 1)^(-1/2)`.
/// A base that is `c` times the reference base must carry an integer exponent (`(c*u)^n =
/// c^n*u^n` holds for those only); the reference is the base of a fractional power, if any.
fn combined_powers(norm: &mut Normalizer<'_>, f: &Expr, x: Symbol) -> Option<Expr> {
    let Kind::Mul(factors) = f.kind() else { return None };
    let split = |e: &Expr| match e.kind() {
        Kind::Pow(b, n) if n.as_num().is_some() => (b.clone(), n.clone()),
        _ => (e.clone(), Expr::one()),
    };
    let (constant, varying): (Vec<Expr>, Vec<Expr>) = factors.iter().cloned().partition(|e| !e.contains(x));
    if varying.len() < 2 {
        return None;
    }
    let parts: Vec<(Expr, Expr)> = varying.iter().map(split).collect();
    let fractional = |n: &Expr| n.as_num().is_some_and(|n| !n.is_integer());
    let reference = parts.iter().find(|(_, n)| fractional(n)).unwrap_or(&parts[0]).0.clone();
    let mut scale = constant;
    let mut exponent = Vec::new();
    for (b, n) in &parts {
        if *b != reference {
            let c = norm.normal_expr(&(b / &reference));
            if c.contains(x) || fractional(n) {
                return None;
            }
            scale.push(Expr::pow(c, n.clone()));
        }
        exponent.push(n.clone());
    }
    let single = Expr::pow(reference, Expr::add(exponent));
    Some(Expr::mul(scale) * single)
}

/// The degree of `p` as a polynomial in `x` with coefficients free of `x`, if it is one.
fn polynomial_degree(p: &Expr, x: Symbol) -> Option<u32> {
    match p.kind() {
        _ if !p.contains(x) => Some(0),
        Kind::Sym(s) if *s == x => Some(1),
        Kind::Pow(b, n) if b.as_sym() == Some(x) => {
            let n = rational(n)?;
            (n.is_integer() && n > BigRational::from_integer(0.into()))
                .then(|| n.to_integer().try_into().ok())?
        }
        Kind::Mul(fs) => fs.iter().try_fold(0, |d, f| Some(d + polynomial_degree(f, x)?)),
        Kind::Add(ts) => ts.iter().try_fold(0, |d, t| Some(d.max(polynomial_degree(t, x)?))),
        _ => None,
    }
}

/// `∫ P(x)*g(x) dx = P*G - ∫ P'*G dx` for a polynomial `P` and `g` in the table whose
/// antiderivative `G` is again in it (`sin`, `cos`, `exp`, … of a linear argument).
fn by_parts(
    norm: &mut Normalizer<'_>,
    f: &Expr,
    x: Symbol,
    depth: usize,
    budget: &mut usize,
) -> Option<Expr> {
    let Kind::Mul(factors) = f.kind() else { return None };
    let (poly, rest): (Vec<Expr>, Vec<Expr>) =
        factors.iter().cloned().partition(|e| polynomial_degree(e, x).is_some_and(|d| d > 0));
    if poly.is_empty() || rest.len() != 1 {
        return None;
    }
    let g = &rest[0];
    let exp_power =
        matches!(g.kind(), Kind::Pow(b, n) if !n.contains(x) && matches!(b.kind(), Kind::Call(Func::Exp, _)));
    if !exp_power
        && !matches!(g.kind(), Kind::Call(Func::Sin | Func::Cos | Func::Exp | Func::Sinh | Func::Cosh, _))
    {
        return None;
    }
    let p = Expr::mul(poly);
    let big_g = table(norm, g, x)?;
    let dp = norm.normal_expr(&p.diff(x).ok()?);
    let rest = norm.normal_expr(&(&dp * &big_g));
    Some(&p * &big_g - integrate(norm, &rest, x, depth - 1, budget)?)
}

/// The subexpressions that may be the `u` of a substitution: arguments of functions and bases
/// of powers that depend on `x` (not `x` itself), in a fixed order, each once.
fn candidates(f: &Expr, x: Symbol) -> Vec<Expr> {
    let mut out: Vec<Expr> = Vec::new();
    f.visit(&mut |e| {
        let mut push = |u: &Expr| {
            if u.contains(x) && u.as_sym() != Some(x) && !out.contains(u) {
                out.push(u.clone());
            }
        };
        match e.kind() {
            Kind::Call(_, args) => {
                args.iter().for_each(&mut push);
                push(e);
            }
            Kind::Pow(b, _) => push(b),
            _ => {}
        }
    });
    out
}

/// Every occurrence of `u` in `e` replaced by the symbol `by`.
fn replace(e: &Expr, u: &Expr, by: &Expr) -> Expr {
    if e == u {
        return by.clone();
    }
    match e.kind() {
        Kind::Add(ts) => Expr::add(ts.iter().map(|t| replace(t, u, by)).collect()),
        Kind::Mul(fs) => Expr::mul(fs.iter().map(|t| replace(t, u, by)).collect()),
        Kind::Pow(b, n) => Expr::pow(replace(b, u, by), replace(n, u, by)),
        Kind::Call(func, args) => Expr::call(*func, args.iter().map(|a| replace(a, u, by)).collect()),
        _ => e.clone(),
    }
}

/// `∫ h(u)*u' dx = H(u)`: for each candidate `u`, `f/u'` written in `u` alone.
fn derivative_divides(
    norm: &mut Normalizer<'_>,
    f: &Expr,
    x: Symbol,
    depth: usize,
    budget: &mut usize,
) -> Option<Expr> {
    let fresh = Symbol::new("__motus_integration_u");
    for u in candidates(f, x) {
        let Ok(du) = u.diff(x) else { continue };
        if norm.normalize(&du).is_zero() {
            continue;
        }
        let ratio = norm.normal_expr(&(f / &du));
        let u_normal = norm.normal_expr(&u);
        let minus_u = norm.normal_expr(&-&u);
        let big_u = Expr::sym(fresh);
        let ratio = expanded_powers(norm, &ratio, &u, &big_u, x);
        let in_u = replace(&replace(&replace(&ratio, &u, &big_u), &u_normal, &big_u), &minus_u, &-&big_u);
        let in_u = norm.normal_expr(&in_u);
        if in_u.contains(x) {
            continue;
        }
        if let Some(h) = integrate(norm, &in_u, fresh, depth - 1, budget) {
            return Some(h.subs(fresh, &u));
        }
    }
    None
}

/// `e` with each factor that is a constant times an integer power of `u`, `(c*u^m)^n` with a
/// polynomial base of `m` times `u`'s degree, written `c^n*U^(m*n)`: the normal form expands
/// `u^m` (`(c^2 - v^2)^(-3/2)` is `sqrt(c^2 - v^2)/(c^4 - 2*c^2*v^2 + v^4)`), which the
/// substitution `U = u` must see as a power of `U`.
fn expanded_powers(norm: &mut Normalizer<'_>, e: &Expr, u: &Expr, big_u: &Expr, x: Symbol) -> Expr {
    let Some(du) = polynomial_degree(u, x).filter(|d| *d > 0) else { return e.clone() };
    let factors: Vec<Expr> = match e.kind() {
        Kind::Mul(fs) => fs.to_vec(),
        _ => vec![e.clone()],
    };
    let mapped = factors
        .into_iter()
        .map(|factor| {
            let (base, n) = match factor.kind() {
                Kind::Pow(b, n) => (b.clone(), rational(n)),
                _ => (factor.clone(), Some(BigRational::from_integer(1.into()))),
            };
            let Some(n) = n.filter(|n| n.is_integer()).and_then(|n| i64::try_from(n.to_integer()).ok())
            else {
                return factor;
            };
            let Some(db) = polynomial_degree(&base, x) else { return factor };
            if base == *u || db == 0 || db % du != 0 {
                return factor;
            }
            let m = db / du;
            let c = norm.normal_expr(&(&base / Expr::powi(u.clone(), m as i64)));
            if c.contains(x) {
                return factor;
            }
            Expr::powi(c, n) * Expr::powi(big_u.clone(), m as i64 * n)
        })
        .collect();
    Expr::mul(mapped)
}

/// An integrating factor `exp(∫h dx)` as a product `Π u_i^c_i` of the pieces of `h` (`x`, the
/// bases of its powers, its function calls): `h = Σ c_i u_i'/u_i` is linear in the rational
/// exponents `c_i`, solved at sample points by least squares, rounded (denominators up to 12)
/// and then checked exactly by the normal form and numerically. This finds the factors whose
/// `∫h` needs partial fractions or a `log` of a `log` (the rubber tube's `x^2*log(1 + mu/x^2)`).
pub fn log_derivative_factor(
    norm: &mut Normalizer<'_>,
    h: &Expr,
    readable: &Expr,
    x: Symbol,
    values: &BTreeMap<Symbol, f64>,
    samples: &[f64],
) -> Option<Expr> {
    let mut atoms = vec![Expr::sym(x)];
    for u in candidates(readable, x) {
        if !matches!(u.kind(), Kind::Call(Func::Exp, _)) && !atoms.contains(&u) {
            atoms.push(u);
        }
    }
    let logs: Vec<Expr> =
        atoms.iter().map(|u| Some(norm.normal_expr(&(u.diff(x).ok()? / u)))).collect::<Option<_>>()?;
    let env = |at: f64| move |s: Symbol| if s == x { Some(at) } else { values.get(&s).copied() };
    let rows: Vec<(Vec<f64>, f64)> = samples
        .iter()
        .filter_map(|&at| {
            let row: Vec<f64> = logs.iter().map(|l| l.eval(&env(at)).ok()).collect::<Option<_>>()?;
            Some((row, h.eval(&env(at)).ok()?))
        })
        .collect();
    if rows.len() < atoms.len() + 2 {
        return None;
    }
    let a = nalgebra::DMatrix::from_fn(rows.len(), atoms.len(), |i, j| rows[i].0[j]);
    let b = nalgebra::DVector::from_fn(rows.len(), |i, _| rows[i].1);
    let c = a.svd(true, true).solve(&b, 1e-12).ok()?;
    let mut factors = Vec::new();
    let mut sum = Vec::new();
    for (j, u) in atoms.iter().enumerate() {
        let scaled = (c[j] * 12.0).round();
        if (c[j] * 12.0 - scaled).abs() > 1e-6 {
            return None;
        }
        if scaled != 0.0 {
            let cj = Expr::rational(scaled as i64, 12);
            sum.push(&cj * &logs[j]);
            factors.push(Expr::pow(u.clone(), cj));
        }
    }
    norm.normalize(&(Expr::add(sum) - h)).is_zero().then(|| Expr::mul(factors))
}
