//! The identities of the presentation stage ([`super::presentation`]), on whole sums and
//! products: each function returns the equivalent forms of one subterm, every one with the
//! same domain of definition as the subterm (no factor cancels against another, no root of
//! a square is taken).

use std::collections::HashMap;

use motus_expr::{Assumptions, BigInt, BigRational, Expr, Func, Kind};
use num_traits::{One, Signed, Zero};

/// A term of a sum: `coeff * prod(base^exponent)`, bases sorted and distinct, exponents
/// non-zero.
#[derive(Clone, Debug, PartialEq, Eq)]
struct Monomial {
    coeff: BigRational,
    factors: Vec<(Expr, BigRational)>,
}

impl Monomial {
    fn of(e: &Expr) -> Monomial {
        let (coeff, rest) = e.split_coefficient();
        let parts = match rest.kind() {
            Kind::Mul(fs) => fs.to_vec(),
            _ if rest.is_one() => Vec::new(),
            _ => vec![rest.clone()],
        };
        let mut factors: Vec<(Expr, BigRational)> = Vec::with_capacity(parts.len());
        for f in parts {
            let (b, x) = match f.kind() {
                Kind::Pow(b, x) if x.as_num().is_some() => (b.clone(), x.as_num().expect("numeric").clone()),
                _ => (f.clone(), BigRational::one()),
            };
            match factors.binary_search_by(|(c, _)| c.cmp(&b)) {
                // a base twice (not a normal form): the rest is one opaque factor
                Ok(_) => return Monomial { coeff, factors: vec![(rest, BigRational::one())] },
                Err(i) => factors.insert(i, (b, x)),
            }
        }
        Monomial { coeff, factors }
    }

    fn to_expr(&self) -> Expr {
        let mut fs = Vec::with_capacity(self.factors.len() + 1);
        fs.push(Expr::num(self.coeff.clone()));
        fs.extend(self.factors.iter().map(|(b, x)| Expr::pow(b.clone(), Expr::num(x.clone()))));
        Expr::mul(fs)
    }

    /// The product with `base^x`; `None` when an exponent would reach zero (the factor
    /// would cancel, and with it the points where it is undefined) or change sign.
    fn times(&self, base: &Expr, x: &BigRational) -> Option<Monomial> {
        let mut m = self.clone();
        match m.factors.binary_search_by(|(c, _)| c.cmp(base)) {
            Ok(i) => {
                let sum = &m.factors[i].1 + x;
                if sum.is_zero() || sum.is_negative() != m.factors[i].1.is_negative() {
                    return None;
                }
                m.factors[i].1 = sum;
            }
            Err(i) => m.factors.insert(i, (base.clone(), x.clone())),
        }
        Some(m)
    }

    /// The monomial over `base` once (its exponent a positive integer; the factor goes when
    /// it reaches zero): for reading a term as a product with `base`, not for a new term's
    /// domain.
    fn divided_once(&self, base: &Expr) -> Option<Monomial> {
        let mut m = self.clone();
        let i = m.factors.binary_search_by(|(c, _)| c.cmp(base)).ok()?;
        let x = &m.factors[i].1;
        if !x.is_integer() || !x.is_positive() {
            return None;
        }
        let less = x - BigRational::one();
        if less.is_zero() {
            m.factors.remove(i);
        } else {
            m.factors[i].1 = less;
        }
        Some(m)
    }

    /// The product of two monomials, exponents added and those that reach zero dropped: for
    /// looking a term up only (the cross term of a square, whose domain the squares decide).
    fn product(&self, other: &Monomial) -> Monomial {
        let mut m = Monomial { coeff: &self.coeff * &other.coeff, factors: self.factors.clone() };
        for (b, x) in &other.factors {
            match m.factors.binary_search_by(|(c, _)| c.cmp(b)) {
                Ok(i) => {
                    let sum = &m.factors[i].1 + x;
                    if sum.is_zero() {
                        m.factors.remove(i);
                    } else {
                        m.factors[i].1 = sum;
                    }
                }
                Err(i) => m.factors.insert(i, (b.clone(), x.clone())),
            }
        }
        m
    }

    /// `r` with `r^2` this monomial, when the coefficient is the square of a positive
    /// rational and every exponent an even integer (so `r` has integer exponents: the same
    /// domain as the square).
    fn square_root(&self) -> Option<Monomial> {
        let coeff = rational_sqrt(&self.coeff)?;
        let two = BigRational::from_integer(BigInt::from(2));
        let factors = self
            .factors
            .iter()
            .map(|(b, x)| {
                let half = x / &two;
                half.is_integer().then(|| (b.clone(), half))
            })
            .collect::<Option<Vec<_>>>()?;
        Some(Monomial { coeff, factors })
    }
}

/// The positive rational whose square is `q`, if there is one.
fn rational_sqrt(q: &BigRational) -> Option<BigRational> {
    if !q.is_positive() {
        return None;
    }
    let root = |n: &BigInt| {
        let r = n.sqrt();
        (&r * &r == *n).then_some(r)
    };
    Some(BigRational::new(root(q.numer())?, root(q.denom())?))
}

/// The sum of `terms` without those at `drop`, plus `added`.
fn replaced(terms: &[Expr], drop: &[usize], added: Expr) -> Expr {
    let mut out: Vec<Expr> =
        terms.iter().enumerate().filter(|(i, _)| !drop.contains(i)).map(|(_, t)| t.clone()).collect();
    out.push(added);
    Expr::add(out)
}

/// The equivalent forms of the sum of `terms` (a sum's operands, at least two); perfect
/// squares only when `squares`.
pub fn sum_forms(terms: &[Expr], squares: bool) -> Vec<Expr> {
    let monomials: Vec<Monomial> = terms.iter().map(Monomial::of).collect();
    // the terms by their factors (without the coefficient), for the searches below
    let mut by_factors: HashMap<&[(Expr, BigRational)], Vec<usize>> = HashMap::new();
    for (i, m) in monomials.iter().enumerate() {
        by_factors.entry(m.factors.as_slice()).or_default().push(i);
    }
    let mut out = Vec::new();
    pythagorean(terms, &monomials, &by_factors, &mut out);
    angle_sums(terms, &monomials, &by_factors, &mut out);
    if squares {
        perfect_squares(terms, &monomials, &by_factors, &mut out);
    }
    if let Some(collected) = content_collected(&monomials) {
        out.push(collected);
    }
    partial_collections(terms, &monomials, &mut out);
    out
}

/// Bases whose partial collection is tried, at most (each gives one form).
const MAX_PARTIAL_BASES: usize = 8;

/// `A*x + B*x + C = x*(A + B) + C`: a base that some terms (at least two, not all) have with
/// exponents of one sign, collected from those terms only, as [`content_collected`] collects
/// from all (`g*sin(theta) - g*nu*cos(theta)*sign(x') - a_T = g*(sin(theta) -
/// nu*cos(theta)*sign(x')) - a_T`, (6.8b)); the same domain, since no exponent reaches zero.
fn partial_collections(terms: &[Expr], monomials: &[Monomial], out: &mut Vec<Expr>) {
    let mut tried: Vec<&Expr> = Vec::new();
    for m in monomials {
        for (base, x) in &m.factors {
            if tried.len() >= MAX_PARTIAL_BASES {
                return;
            }
            if tried.contains(&base) {
                continue;
            }
            tried.push(base);
            let with: Vec<usize> = monomials
                .iter()
                .enumerate()
                .filter(|(_, n)| {
                    n.factors.iter().any(|(b, y)| b == base && y.is_negative() == x.is_negative())
                })
                .map(|(i, _)| i)
                .collect();
            if with.len() < 2 || with.len() == monomials.len() {
                continue;
            }
            let subset: Vec<Monomial> = with.iter().map(|&i| monomials[i].clone()).collect();
            if let Some(collected) = content_collected(&subset) {
                out.push(replaced(terms, &with, collected));
            }
        }
    }
}

/// `k*M - k*M*sin(u)^2 = k*M*cos(u)^2`, `k*M - k*M*cos(u)^2 = k*M*sin(u)^2`,
/// `k*M*cosh(u)^2 - k*M = k*M*sinh(u)^2`, `k*M + k*M*sinh(u)^2 = k*M*cosh(u)^2`: the two
/// terms replaced by one (the functions are defined wherever `u` is).
fn pythagorean(
    terms: &[Expr],
    monomials: &[Monomial],
    by_factors: &HashMap<&[(Expr, BigRational)], Vec<usize>>,
    out: &mut Vec<Expr>,
) {
    let two = BigRational::from_integer(BigInt::from(2));
    for (j, m) in monomials.iter().enumerate() {
        for (base, x) in &m.factors {
            let Kind::Call(func, args) = base.kind() else { continue };
            if !x.is_integer() || *x < two {
                continue;
            }
            // the partner's coefficient, the new function and the result's coefficient
            let (partner, other, coeff) = match func {
                Func::Sin => (-&m.coeff, Func::Cos, -&m.coeff),
                Func::Cos => (-&m.coeff, Func::Sin, -&m.coeff),
                Func::Cosh => (-&m.coeff, Func::Sinh, m.coeff.clone()),
                Func::Sinh => (m.coeff.clone(), Func::Cosh, m.coeff.clone()),
                _ => continue,
            };
            let Some(rest) = m.times(base, &-&two).or_else(|| {
                // `sin(u)^2` itself: the rest is the coefficient alone
                (*x == two).then(|| Monomial {
                    coeff: m.coeff.clone(),
                    factors: m.factors.iter().filter(|(b, _)| b != base).cloned().collect(),
                })
            }) else {
                continue;
            };
            let Some(partners) = by_factors.get(rest.factors.as_slice()) else { continue };
            let Some(&i) = partners.iter().find(|&&i| i != j && monomials[i].coeff == partner) else {
                continue;
            };
            let replacement = Expr::call(other, args.to_vec());
            let Some(new) = (Monomial { coeff, factors: rest.factors.clone() }).times(&replacement, &two)
            else {
                continue;
            };
            out.push(replaced(terms, &[i, j], new.to_expr()));
        }
    }
}

/// `k*R*sin(a)*sin(b) + k*R*cos(a)*cos(b) = k*R*cos(a - b)` (`cos(a + b)` with the sine term
/// negated) and `k*R*sin(a)*cos(b) - k*R*cos(a)*sin(b) = k*R*sin(a - b)` (`sin(a + b)` with
/// both signs alike): the normal form expands the sine and cosine of a sum, and a linked
/// particle's projections are full of them (the double pendulum's `cos(phi1 - phi2)`). The
/// functions are defined wherever their arguments are: the same domain.
fn angle_sums(
    terms: &[Expr],
    monomials: &[Monomial],
    by_factors: &HashMap<&[(Expr, BigRational)], Vec<usize>>,
    out: &mut Vec<Expr>,
) {
    let call = |f: Func, a: &Expr| Expr::call(f, vec![a.clone()]);
    for (j, m) in monomials.iter().enumerate() {
        // the arguments of the term's sines and cosines (to the first power or more)
        let of = |func: Func| -> Vec<&Expr> {
            m.factors
                .iter()
                .filter_map(|(b, x)| match b.kind() {
                    Kind::Call(f, args)
                        if *f == func && args.len() == 1 && x.is_integer() && x.is_positive() =>
                    {
                        Some(&args[0])
                    }
                    _ => None,
                })
                .collect()
        };
        let (sines, cosines) = (of(Func::Sin), of(Func::Cos));
        // (first factor, second factor, partner's first, partner's second, whether the result
        // is a cosine)
        let mut pairs: Vec<(&Expr, &Expr, bool)> = Vec::new();
        for (k, a) in sines.iter().enumerate() {
            for b in &sines[k + 1..] {
                pairs.push((a, b, true));
            }
            for b in &cosines {
                if a != b {
                    pairs.push((a, b, false));
                }
            }
        }
        for (a, b, cosine) in pairs {
            let (first, second) = if cosine { (Func::Sin, Func::Sin) } else { (Func::Sin, Func::Cos) };
            let (partner_first, partner_second) =
                if cosine { (Func::Cos, Func::Cos) } else { (Func::Cos, Func::Sin) };
            let Some(rest) = m.divided_once(&call(first, a)).and_then(|r| r.divided_once(&call(second, b)))
            else {
                continue;
            };
            let partner = rest.product(&Monomial {
                coeff: BigRational::one(),
                factors: sorted_factors(vec![call(partner_first, a), call(partner_second, b)]),
            });
            let Some(partners) = by_factors.get(partner.factors.as_slice()) else { continue };
            for &i in partners {
                if i == j {
                    continue;
                }
                let alike = monomials[i].coeff == m.coeff;
                if !alike && monomials[i].coeff != -&m.coeff {
                    continue;
                }
                let (func, arg, coeff) = match (cosine, alike) {
                    // sin a sin b + cos a cos b = cos(a - b); cos a cos b - sin a sin b = cos(a + b)
                    (true, true) => {
                        (Func::Cos, Expr::add(vec![a.clone(), Expr::neg(b.clone())]), m.coeff.clone())
                    }
                    (true, false) => (Func::Cos, Expr::add(vec![a.clone(), b.clone()]), -&m.coeff),
                    // sin a cos b - cos a sin b = sin(a - b); sin a cos b + cos a sin b = sin(a + b)
                    (false, false) => {
                        (Func::Sin, Expr::add(vec![a.clone(), Expr::neg(b.clone())]), m.coeff.clone())
                    }
                    (false, true) => (Func::Sin, Expr::add(vec![a.clone(), b.clone()]), m.coeff.clone()),
                };
                let cofactor = Monomial { coeff, factors: rest.factors.clone() };
                let new = Expr::mul(vec![cofactor.to_expr(), Expr::call(func, vec![arg])]);
                out.push(replaced(terms, &[i, j], new));
            }
        }
    }
}

/// Factors `base^1`, sorted by base as a [`Monomial`] keeps them (bases distinct).
fn sorted_factors(bases: Vec<Expr>) -> Vec<(Expr, BigRational)> {
    let mut fs: Vec<(Expr, BigRational)> = bases.into_iter().map(|b| (b, BigRational::one())).collect();
    fs.sort_by(|x, y| x.0.cmp(&y.0));
    fs
}

/// `A^2 + 2*A*B + B^2 = (A + B)^2` and `A^2 - 2*A*B + B^2 = (A - B)^2` among the terms of a
/// sum (and the same with every sign flipped), `A` and `B` monomials with integer exponents.
fn perfect_squares(
    terms: &[Expr],
    monomials: &[Monomial],
    by_factors: &HashMap<&[(Expr, BigRational)], Vec<usize>>,
    out: &mut Vec<Expr>,
) {
    // (index, sign, root) of every term that is a square up to its sign
    let squares: Vec<(usize, bool, Monomial)> = monomials
        .iter()
        .enumerate()
        .filter_map(|(i, m)| {
            let negative = m.coeff.is_negative();
            let positive = Monomial { coeff: m.coeff.abs(), factors: m.factors.clone() };
            positive.square_root().map(|r| (i, negative, r))
        })
        .collect();
    let two = BigRational::from_integer(BigInt::from(2));
    for (a, (i, negative, ra)) in squares.iter().enumerate() {
        for (j, negative_j, rb) in &squares[a + 1..] {
            if negative != negative_j {
                continue;
            }
            // (the domain of `(A + B)^2` is that of `A^2` and `B^2`: the cross term's bases
            // are theirs, and a cancelled one, `x*(1/x)`, excludes no point that `x^-2` does not)
            let mut cross = ra.product(rb);
            cross.coeff *= &two;
            let Some(candidates) = by_factors.get(cross.factors.as_slice()) else { continue };
            let sign = if *negative { -BigRational::one() } else { BigRational::one() };
            for &k in candidates {
                if k == *i || k == *j {
                    continue;
                }
                let c = &monomials[k].coeff;
                let plus = *c == &sign * &cross.coeff;
                if !plus && *c != -&sign * &cross.coeff {
                    continue;
                }
                let b = if plus { rb.to_expr() } else { Expr::neg(rb.to_expr()) };
                let square = Expr::powi(Expr::add(vec![ra.to_expr(), b]), 2);
                out.push(replaced(terms, &[*i, *j, k], Expr::mul(vec![Expr::num(sign.clone()), square])));
            }
        }
    }
}

/// `c*(t1/c + t2/c + ...)` for the content `c` of the terms: the gcd of the coefficients over
/// the lcm of their denominators (negative when every coefficient is), times every base whose
/// exponents in all terms have one sign, at the exponent nearest zero (so no term's factor
/// cancels: `x^2*a + x^3*b = x^2*(a + x*b)`, `a/x + b/x^2 = (a + b/x)/x`, the same domain);
/// `None` when the content is 1.
fn content_collected(monomials: &[Monomial]) -> Option<Expr> {
    let mut numer = BigInt::zero();
    let mut denom = BigInt::one();
    for m in monomials {
        numer = gcd(numer, m.coeff.numer().clone());
        let g = gcd(denom.clone(), m.coeff.denom().clone());
        denom = &denom / &g * m.coeff.denom();
    }
    if numer.is_zero() {
        return None;
    }
    let mut content = Monomial { coeff: BigRational::new(numer, denom), factors: Vec::new() };
    if monomials.iter().all(|m| m.coeff.is_negative()) {
        content.coeff = -content.coeff;
    }
    let (first, rest) = monomials.split_first()?;
    for (base, x) in &first.factors {
        let mut common = x.clone();
        for m in rest {
            let Some((_, y)) = m.factors.iter().find(|(b, _)| b == base) else {
                common = BigRational::zero();
                break;
            };
            if y.is_negative() != x.is_negative() {
                common = BigRational::zero();
                break;
            }
            if y.abs() < common.abs() {
                common = y.clone();
            }
        }
        if !common.is_zero() {
            content.factors.push((base.clone(), common));
        }
    }
    if content.coeff.is_one() && content.factors.is_empty() {
        return None;
    }
    let inner = monomials
        .iter()
        .map(|m| {
            let mut q = Monomial { coeff: &m.coeff / &content.coeff, factors: m.factors.clone() };
            for (b, x) in &content.factors {
                let i = q.factors.binary_search_by(|(c, _)| c.cmp(b)).expect("a common base");
                q.factors[i].1 -= x;
                if q.factors[i].1.is_zero() {
                    q.factors.remove(i);
                }
            }
            q.to_expr()
        })
        .collect();
    Some(Expr::mul(vec![content.to_expr(), Expr::add(inner)]))
}

/// The nonnegative gcd of two integers (Euclid).
fn gcd(mut a: BigInt, mut b: BigInt) -> BigInt {
    while !b.is_zero() {
        let r = &a % &b;
        a = b;
        b = r;
    }
    a.abs()
}

/// The equivalent forms of the product of `factors`: its constant distributed over each sum
/// factor (`(2*a - 4*g)/2 = a - 2*g`), and a positive symbol's reciprocal taken into a
/// fractional power of a sum ([`into_power`]).
pub fn product_forms(factors: &[Expr], assumptions: &Assumptions) -> Vec<Expr> {
    let mut out = into_power(factors, assumptions);
    let Some(c) = factors.first().and_then(Expr::as_num) else { return out };
    let rest = &factors[1..];
    for (i, f) in rest.iter().enumerate() {
        let Kind::Add(terms) = f.kind() else { continue };
        let spread =
            Expr::add(terms.iter().map(|t| Expr::mul(vec![Expr::num(c.clone()), t.clone()])).collect());
        let mut fs: Vec<Expr> =
            rest.iter().enumerate().filter(|(k, _)| *k != i).map(|(_, g)| g.clone()).collect();
        fs.push(spread);
        out.push(Expr::mul(fs));
    }
    out
}

/// `S^e * s^-n = (S * s^-(n/e))^e` for a symbol `s` known positive, a sum `S`, a fractional
/// exponent `e > 0` and `n/e` a positive integer, with the reciprocal spread over the terms of
/// `S`: `(c^2 - v^2)^(3/2)/c^3 = (1 - v^2/c^2)^(3/2)` (the relativistic factor of (6.25a)).
/// The same domain: `s` is nonzero, and `s^-(n/e)` positive, so the sign of the base is kept.
fn into_power(factors: &[Expr], assumptions: &Assumptions) -> Vec<Expr> {
    let mut out = Vec::new();
    for (i, f) in factors.iter().enumerate() {
        let Kind::Pow(base, e) = f.kind() else { continue };
        let (Kind::Add(terms), Some(e)) = (base.kind(), e.as_num()) else { continue };
        if e.is_integer() || !e.is_positive() {
            continue;
        }
        for (j, g) in factors.iter().enumerate() {
            let Kind::Pow(s, n) = g.kind() else { continue };
            let Some(n) = n.as_num() else { continue };
            if s.as_sym().is_none_or(|s| !assumptions.is_positive(s)) || !n.is_integer() || !n.is_negative() {
                continue;
            }
            let m = -n / e;
            if !m.is_integer() {
                continue;
            }
            let reciprocal = Monomial { coeff: BigRational::one(), factors: vec![(s.clone(), -m)] };
            let inner =
                Expr::add(terms.iter().map(|t| Monomial::of(t).product(&reciprocal).to_expr()).collect());
            let mut fs: Vec<Expr> = factors
                .iter()
                .enumerate()
                .filter(|(k, _)| *k != i && *k != j)
                .map(|(_, h)| h.clone())
                .collect();
            fs.push(Expr::pow(inner, Expr::num(e.clone())));
            out.push(Expr::mul(fs));
        }
    }
    out
}
