//! Common factors, greedily: the presentation the e-graph mostly chose for equations of
//! motion (`m*(l*phi'^2 + g*cos(phi))`, `(F0*cos(t*w) - c*x' - k_s*x)/m`, nested groups such
//! as `phi'*(phi' + 2*Omega*sin(lambda))*cos(theta)`), found directly on the normal form.
//!
//! A sum is a list of terms, each a rational coefficient times powers of bases with rational
//! exponents. [`factor`] takes out the content common to every term (the gcd of the
//! coefficients and every base whose exponents in all terms have one sign, at the exponent
//! nearest zero), then tries each base shared by some of the remaining terms as the factor of
//! a group, recursively, and keeps the cheapest form by [`cost`](crate::cost). A product
//! merges the content of its factored sums with its other factors, so that
//! `(A*sqrt(P) + B*sqrt(P))/P` becomes `(A + B)/sqrt(P)`.
//!
//! Three steps decided by the normal form (a [`Normalizer`] in the context): a quotient's
//! numerator split into the parts that cancel separately against its denominator
//! (`split_numerator`: the Cartesian pendulum), a sum that is a monomial times the radicand
//! of a root joined to it (`merge_with_roots`: `sqrt(U)*(1 - v^2/c^2) = U^(3/2)/c^2`), and
//! a sum that is the square of a sum written as that square (`perfect_square`).
//!
//! Every step is an identity with the same domain on both sides: a base is only taken out at
//! exponents it has in every term of the group (so nothing that was undefined becomes
//! defined), and exponents of one base are added only when the result keeps a negative
//! exponent if either had one (`sqrt(P)/P = 1/sqrt(P)`, both defined only where `P > 0`).

use motus_expr::{Assumptions, BigInt, BigRational, Expr, Kind, NormalForm, Normalizer, Symbol};
use num_traits::{One, Signed, Zero};
use std::cell::RefCell;
use std::collections::HashMap;

use crate::egraph::{Ranked, cost};

/// Sums with more terms than this are grouped by the most frequent base only.
const EXHAUSTIVE_TERMS: usize = 12;

/// Bases tried as the factor of a group at each level of the search.
const CANDIDATES: usize = 3;

/// A term: `coeff * prod(base^exponent)`, bases sorted, exponents non-zero.
#[derive(Clone, Debug, PartialEq, Eq)]
struct Term {
    coeff: BigRational,
    factors: Vec<(Expr, BigRational)>,
}

impl std::hash::Hash for Term {
    fn hash<H: std::hash::Hasher>(&self, h: &mut H) {
        // numerators and denominators (a rational's own hash expands a continued fraction;
        // two equal rationals written apart only miss the memo)
        let rational = |r: &BigRational, h: &mut H| {
            r.numer().hash(h);
            r.denom().hash(h);
        };
        rational(&self.coeff, h);
        for (b, x) in &self.factors {
            b.hash(h);
            rational(x, h);
        }
    }
}

impl Term {
    fn of(cx: &Cx, e: &Expr) -> Term {
        let (coeff, rest) = e.split_coefficient();
        let mut t = Term { coeff, factors: Vec::new() };
        let parts = match rest.kind() {
            Kind::Mul(fs) => fs.to_vec(),
            _ if rest.is_one() => Vec::new(),
            _ => vec![rest.clone()],
        };
        for f in parts {
            let (b, x) = match f.kind() {
                Kind::Pow(b, x) if x.as_num().is_some() => (b.clone(), x.as_num().expect("numeric").clone()),
                _ => (f.clone(), BigRational::one()),
            };
            let y = t.exponent(&b);
            if !y.is_zero() && !merges_in_domain(cx, &b, &x, &y) {
                // `x*a/x`: not a normal form; kept whole rather than cancelled to `a`
                return Term { coeff: t.coeff, factors: vec![(rest, BigRational::one())] };
            }
            t.times(&b, &x);
        }
        t
    }

    fn exponent(&self, base: &Expr) -> BigRational {
        self.factors.iter().find(|(b, _)| b == base).map(|(_, x)| x.clone()).unwrap_or_else(BigRational::zero)
    }

    /// Multiply by `base^x`.
    fn times(&mut self, base: &Expr, x: &BigRational) {
        match self.factors.binary_search_by(|(b, _)| b.cmp(base)) {
            Ok(i) => {
                let sum = &self.factors[i].1 + x;
                if sum.is_zero() {
                    self.factors.remove(i);
                } else {
                    self.factors[i].1 = sum;
                }
            }
            Err(i) => self.factors.insert(i, (base.clone(), x.clone())),
        }
    }

    fn to_expr(&self) -> Expr {
        let mut fs = Vec::with_capacity(self.factors.len() + 1);
        fs.push(Expr::num(self.coeff.clone()));
        for (b, x) in &self.factors {
            fs.push(Expr::pow(b.clone(), Expr::num(x.clone())));
        }
        Expr::mul(fs)
    }
}

fn gcd(mut a: BigInt, mut b: BigInt) -> BigInt {
    while !b.is_zero() {
        let r = &a % &b;
        a = b;
        b = r;
    }
    a.abs()
}

/// The content of a group of terms: the positive gcd of the coefficients (negative when every
/// coefficient is), and each base with exponents of one sign in every term, at the exponent
/// nearest zero.
fn content(terms: &[Term]) -> Term {
    let (mut n, mut d) = (BigInt::zero(), BigInt::one());
    for t in terms {
        n = gcd(n, t.coeff.numer().clone());
        let g = gcd(d.clone(), t.coeff.denom().clone());
        d = &d / g * t.coeff.denom();
    }
    let mut coeff = if n.is_zero() { BigRational::one() } else { BigRational::new(n, d) };
    if terms.iter().all(|t| t.coeff.is_negative()) {
        coeff = -coeff;
    }
    let mut factors = Vec::new();
    for (base, x) in &terms[0].factors {
        let mut common = x.clone();
        let mut shared = true;
        for t in &terms[1..] {
            let y = t.exponent(base);
            if y.is_zero() || y.is_positive() != x.is_positive() {
                shared = false;
                break;
            }
            if y.abs() < common.abs() {
                common = y;
            }
        }
        if shared {
            factors.push((base.clone(), common));
        }
    }
    Term { coeff, factors }
}

fn divide(t: &Term, by: &Term) -> Term {
    let mut out = Term { coeff: &t.coeff / &by.coeff, factors: t.factors.clone() };
    for (b, x) in &by.factors {
        out.times(b, &-x);
    }
    out
}

/// Like terms summed (a cancellation of powers can make two terms alike), zeros dropped.
fn collect_like(terms: &[Term]) -> Vec<Term> {
    let mut out: Vec<Term> = Vec::with_capacity(terms.len());
    // the index of each distinct product of powers in `out` (a search of `out` per term was
    // quadratic in the number of terms)
    let mut index: HashMap<&[(Expr, BigRational)], usize> = HashMap::with_capacity(terms.len());
    for t in terms {
        match index.get(t.factors.as_slice()) {
            Some(&i) => out[i].coeff += &t.coeff,
            None => {
                index.insert(&t.factors, out.len());
                out.push(t.clone());
            }
        }
    }
    out.retain(|t| !t.coeff.is_zero());
    out
}

/// The cheapest grouping of a sum of terms (by [`cost`]): `content * rest`, returned apart so
/// that a product can merge the content with its other factors.
fn factor_terms(cx: &Cx, terms: &[Term], depth: usize) -> (Term, Expr) {
    let collected = collect_like(terms);
    let terms = collected.as_slice();
    if terms.is_empty() {
        return (Term { coeff: BigRational::one(), factors: Vec::new() }, Expr::zero());
    }
    let c = content(terms);
    let rest: Vec<Term> = terms.iter().map(|t| divide(t, &c)).collect();
    (c, group(cx, &rest, depth))
}

/// A sum of terms without common content, its terms grouped by shared bases where cheaper.
fn group(cx: &Cx, terms: &[Term], depth: usize) -> Expr {
    if terms.len() < 3 || depth == 0 {
        return Expr::add(terms.iter().map(Term::to_expr).collect());
    }
    // the search reaches one group of terms by several paths (base b1 then b2, b2 then b1):
    // searched once (the search is a function of the terms and the depth)
    let key = (terms.to_vec(), depth);
    if let Some(e) = cx.groups.borrow().get(&key) {
        return e.clone();
    }
    let e = group_searched(cx, terms, depth);
    cx.groups.borrow_mut().insert(key, e.clone());
    e
}

/// [`group`]'s search, for at least 3 terms and a depth of at least 1.
fn group_searched(cx: &Cx, terms: &[Term], depth: usize) -> Expr {
    let flat = Ranked::new(Expr::add(terms.iter().map(Term::to_expr).collect()));
    if let Some(square) = perfect_square(cx, terms, &flat.expr) {
        let square = Ranked::new(square);
        if square.before(&flat) {
            return square.expr;
        }
    }
    // candidate bases: shared (with one sign) by at least two terms but not all, in the
    // order they first occur, counted in one pass (a term names each base once)
    let mut counts: HashMap<(&Expr, bool), usize> = HashMap::new();
    let mut order: Vec<(&Expr, bool)> = Vec::new();
    for t in terms {
        for (b, x) in &t.factors {
            let key = (b, x.is_positive());
            let n = counts.entry(key).or_insert_with(|| {
                order.push(key);
                0
            });
            *n += 1;
        }
    }
    let mut candidates: Vec<(usize, Expr, bool)> = order
        .into_iter()
        .map(|key| (counts[&key], key.0.clone(), key.1))
        .filter(|(n, _, _)| *n >= 2 && *n < terms.len())
        .collect();
    // the most frequent bases first (ties in term order); a few of them only, since each
    // is tried with two recursive searches: the work stays at most (2 * CANDIDATES)^DEPTH
    // groupings whatever the number of distinct bases
    candidates.sort_by_key(|c| std::cmp::Reverse(c.0));
    candidates.truncate(if terms.len() > EXHAUSTIVE_TERMS { 1 } else { CANDIDATES });
    let mut best = flat;
    for (_, base, positive) in candidates {
        let (inside, outside): (Vec<Term>, Vec<Term>) = terms.iter().cloned().partition(|u| {
            let y = u.exponent(&base);
            !y.is_zero() && y.is_positive() == positive
        });
        let (c, rest) = factor_terms(cx, &inside, depth - 1);
        let grouped = joined(cx, c, rest);
        let others = group(cx, &outside, depth - 1);
        let candidate = Ranked::new(Expr::add(vec![grouped, others]));
        if candidate.before(&best) {
            best = candidate;
        }
    }
    best.expr
}

/// Terms of a sum tried as a perfect square, and terms of its root.
const SQUARE_MAX_TERMS: usize = 10;
const SQUARE_ROOT_TERMS: usize = 4;

/// `Q^2` when the sum `flat` (its terms `terms`, without content) is the square of a sum `Q`:
/// `Omega^2 + 2*Omega*omega + omega^2 = (omega + Omega)^2`. The terms of `Q` are the roots of
/// the terms of `flat` that are squares (a square rational times even integer powers), with
/// the signs that make `Q^2 - flat` vanish in the normal form; the first root is positive
/// (the square is the same for `-Q`). `-Q^2` when every square term is negative.
fn perfect_square(cx: &Cx, terms: &[Term], flat: &Expr) -> Option<Expr> {
    if terms.len() > SQUARE_MAX_TERMS || !Cx::small(&[flat]) {
        return None;
    }
    let negative = terms.iter().filter(|t| is_square(t, true)).count() >= 2;
    let roots: Vec<Expr> = terms
        .iter()
        .filter(|t| is_square(t, negative))
        .map(|t| {
            let coeff = if negative { -t.coeff.clone() } else { t.coeff.clone() };
            let c = BigRational::new(coeff.numer().sqrt(), coeff.denom().sqrt());
            let mut fs = vec![Expr::num(c)];
            for (b, x) in &t.factors {
                fs.push(Expr::pow(b.clone(), Expr::num(x / BigRational::from_integer(2.into()))));
            }
            Expr::mul(fs)
        })
        .collect();
    if roots.len() < 2 || roots.len() > SQUARE_ROOT_TERMS {
        return None;
    }
    let target = cx.normal(&if negative { Expr::neg(flat.clone()) } else { flat.clone() });
    for signs in 0u32..(1 << (roots.len() - 1)) {
        let q = Expr::add(
            roots
                .iter()
                .enumerate()
                .map(
                    |(i, r)| {
                        if i > 0 && signs >> (i - 1) & 1 == 1 { Expr::neg(r.clone()) } else { r.clone() }
                    },
                )
                .collect(),
        );
        if cx.normal(&Expr::pow(q.clone(), Expr::int(2))) == target {
            let square = Expr::pow(factor_with(cx, &q), Expr::int(2));
            return Some(if negative { Expr::neg(square) } else { square });
        }
    }
    None
}

/// Whether `t` (or `-t`, when `negative`) is a square: a positive square rational times
/// even integer powers.
fn is_square(t: &Term, negative: bool) -> bool {
    let c = if negative { -t.coeff.clone() } else { t.coeff.clone() };
    let square = |n: &BigInt| {
        let r = n.sqrt();
        &r * &r == *n
    };
    c.is_positive()
        && square(c.numer())
        && square(c.denom())
        && t.factors.iter().all(|(_, x)| x.is_integer() && !x.to_integer().bit(0))
}

/// Depth of nested groups tried.
const DEPTH: usize = 4;

/// `e` with common factors taken out where that is cheaper by [`cost`]; `e` itself otherwise.
pub fn factor(e: &Expr) -> Expr {
    factor_assuming(e, &Assumptions::real())
}

/// [`factor`], with what is known of the symbols: a power of a base proved positive may cancel
/// (`sqrt(l)/sqrt(l) = 1` for `l > 0`).
pub fn factor_assuming(e: &Expr, assumptions: &Assumptions) -> Expr {
    let cx = Cx { assumptions, nz: RefCell::new(Normalizer::new(assumptions)), groups: RefCell::default() };
    factor_with(&cx, e)
}

/// What the factoring knows of the symbols, and the normal form that decides the identities
/// it tries (a part of a numerator over the denominator, a sum over a radicand, a square).
struct Cx<'a> {
    assumptions: &'a Assumptions,
    nz: RefCell<Normalizer<'a>>,
    /// [`group`]'s results by terms and depth.
    groups: RefCell<HashMap<(Vec<Term>, usize), Expr>>,
}

/// The largest cost of an expression whose normal form the factoring takes (the normal form
/// of a large or nested power can be far longer than its input: `factor` is public, and its
/// input need not be a normal form).
const NORMAL_MAX_COST: usize = 200;

impl Cx<'_> {
    fn normal(&self, e: &Expr) -> NormalForm {
        self.nz.borrow_mut().normalize(e)
    }

    /// Whether the expressions are small enough for [`NORMAL_MAX_COST`].
    fn small(es: &[&Expr]) -> bool {
        es.iter().map(|e| cost(e)).sum::<usize>() <= NORMAL_MAX_COST
    }

    /// `a/b` when it is a monomial (a rational times powers of kernels: `-1`, `1/c^2`).
    fn monomial_ratio(&self, a: &Expr, b: &Expr) -> Option<Expr> {
        if !Cx::small(&[a, b]) {
            return None;
        }
        let q = self.normal(&Expr::mul(vec![a.clone(), Expr::pow(b.clone(), Expr::int(-1))]));
        (!q.is_undefined() && q.denominator().is_one() && q.numerator().len() == 1).then(|| q.to_expr())
    }
}

fn factor_with(cx: &Cx, e: &Expr) -> Expr {
    let candidate = factor_rec(cx, e);
    if cost(&candidate) < cost(e) { candidate } else { e.clone() }
}

fn factor_rec(cx: &Cx, e: &Expr) -> Expr {
    match e.kind() {
        Kind::Add(ts) => {
            let terms: Vec<Term> = ts.iter().map(|t| Term::of(cx, &factor_inside(cx, t))).collect();
            let (c, rest) = factor_terms(cx, &terms, DEPTH);
            joined(cx, c, rest)
        }
        Kind::Mul(fs) => {
            let mut best = Ranked::new(factor_product(cx, fs));
            for candidate in [distribute_denominator(cx, fs), split_numerator(cx, fs)].into_iter().flatten() {
                let candidate = Ranked::new(candidate);
                if candidate.before(&best) {
                    best = candidate;
                }
            }
            best.expr
        }
        _ => factor_inside(cx, e),
    }
}

/// A product: its sums factored, their content merged with the other factors.
fn factor_product(cx: &Cx, fs: &[Expr]) -> Expr {
    let mut whole = Term { coeff: BigRational::one(), factors: Vec::new() };
    let mut sums = Vec::new();
    let mut apart = Vec::new();
    for f in fs {
        match f.kind() {
            Kind::Add(ts) => {
                let ts: Vec<Term> = ts.iter().map(|t| Term::of(cx, &factor_inside(cx, t))).collect();
                let (c, rest) = factor_terms(cx, &ts, DEPTH);
                whole = times_term(cx, &whole, &c, &mut apart);
                sums.push(rest);
            }
            // a sum to an integer power (a denominator): its content, to that power, joins
            // the other factors (`(k_s/25 - m)^-1 = -25*(25*m - k_s)^-1`)
            Kind::Pow(b, k)
                if matches!(b.kind(), Kind::Add(_)) && k.as_num().is_some_and(|k| k.is_integer()) =>
            {
                let Kind::Add(ts) = b.kind() else { unreachable!() };
                let k = k.as_num().expect("integer").clone();
                let ts: Vec<Term> = ts.iter().map(|t| Term::of(cx, &factor_inside(cx, t))).collect();
                let (c, rest) = factor_terms(cx, &ts, DEPTH);
                let power = Term {
                    coeff: num_traits::pow::Pow::pow(&c.coeff, k.to_integer()),
                    factors: c.factors.iter().map(|(b, x)| (b.clone(), x * &k)).collect(),
                };
                whole = times_term(cx, &whole, &power, &mut apart);
                if matches!(rest.kind(), Kind::Add(_)) {
                    // a base of its own, so that it can meet a root of itself (`align_signs`)
                    let t = Term { coeff: BigRational::one(), factors: vec![(rest, k)] };
                    whole = times_term(cx, &whole, &t, &mut apart);
                } else {
                    sums.push(Expr::pow(rest, Expr::num(k)));
                }
            }
            _ => {
                let t = Term::of(cx, &factor_inside(cx, f));
                whole = times_term(cx, &whole, &t, &mut apart);
            }
        }
    }
    merge_with_roots(cx, &mut whole, &mut sums);
    align_signs(cx, &mut whole);
    let mut out = vec![whole.to_expr()];
    out.extend(apart);
    out.extend(sums);
    Expr::mul(out)
}

/// `c * rest`, the sum `rest` merged with a root of the content where it is a multiple of
/// the radicand ([`merge_with_roots`]).
fn joined(cx: &Cx, mut c: Term, rest: Expr) -> Expr {
    let mut sums = vec![rest];
    merge_with_roots(cx, &mut c, &mut sums);
    let mut out = vec![c.to_expr()];
    out.extend(sums);
    Expr::mul(out)
}

/// A sum that is a monomial `r` times the radicand `U` of a root in the product joins the
/// root: `U^p*sqrt(U) = U^(p + 1/2)` (`sqrt(c^2 - v^2)*(1 - v^2/c^2)` is
/// `(c^2 - v^2)^(3/2)/c^2`), for a sum factor (`p = 1`) and a sum to an integer power. `r`
/// holds only powers the sum had (`1 - v^2/c^2` already divides by `c^2`), and the exponents
/// of `U` merge only where the domain is kept.
fn merge_with_roots(cx: &Cx, whole: &mut Term, sums: &mut Vec<Expr>) {
    let radicands: Vec<Expr> = whole
        .factors
        .iter()
        .filter(|(b, x)| !x.is_integer() && matches!(b.kind(), Kind::Add(_)))
        .map(|(b, _)| b.clone())
        .collect();
    for u in &radicands {
        let mut i = 0;
        while i < sums.len() {
            let ratio =
                if matches!(sums[i].kind(), Kind::Add(_)) { cx.monomial_ratio(&sums[i], u) } else { None };
            match ratio {
                Some(r) => {
                    let mut t = Term::of(cx, &r);
                    t.times(u, &BigRational::one());
                    // only where every exponent merges (nothing set apart: `c^3*c^-2` is
                    // no presentation)
                    let mut unmerged = Vec::new();
                    let merged = times_term(cx, whole, &t, &mut unmerged);
                    if unmerged.is_empty() {
                        *whole = merged;
                        sums.remove(i);
                    } else {
                        i += 1;
                    }
                }
                _ => i += 1,
            }
        }
        let powers: Vec<(Expr, BigRational)> = whole
            .factors
            .iter()
            .filter(|(b, x)| x.is_integer() && b != u && matches!(b.kind(), Kind::Add(_)))
            .cloned()
            .collect();
        for (b, k) in powers {
            if let Some(r) = cx.monomial_ratio(&b, u) {
                let r = Term::of(cx, &r);
                let mut t = Term {
                    coeff: num_traits::pow::Pow::pow(&r.coeff, k.to_integer()),
                    factors: r.factors.iter().map(|(b, x)| (b.clone(), x * &k)).collect(),
                };
                t.times(u, &k);
                let mut without = whole.clone();
                without.times(&b, &-k.clone());
                let mut unmerged = Vec::new();
                let merged = times_term(cx, &without, &t, &mut unmerged);
                if unmerged.is_empty() {
                    *whole = merged;
                }
            }
        }
    }
}

/// `M*N/D^k` with the numerator `N` split into the parts that cancel separately against the
/// denominator: the terms of `N` grouped by their factors free of the symbols of `D` (the
/// Cartesian pendulum's `x*(x'^2 + g*sqrt(l^2 - x^2)*(1 - x^2/l^2))/(x^2 - l^2)` has the
/// groups `x*x'^2` and `g*sqrt(l^2 - x^2)*(x - x^3/l^2)`), each group over `D^k` brought to
/// its normal form (cancelled by the polynomial gcd: `-g*x*sqrt(l^2 - x^2)/l^2`), the groups
/// that do not cancel kept together over `D^k`, and the sum factored again. `None` when no
/// group cancels. The domain stays: what remains over `D^k` keeps `D != 0` wherever some
/// group does not cancel, and a cancelled group's denominator divides `D^k`.
fn split_numerator(cx: &Cx, fs: &[Expr]) -> Option<Expr> {
    let mut num = None;
    let mut den = None;
    let mut others = Vec::new();
    for f in fs {
        match f.kind() {
            Kind::Add(_) if num.is_none() => num = Some(f),
            Kind::Pow(b, k)
                if den.is_none()
                    && matches!(b.kind(), Kind::Add(_))
                    && k.as_num().is_some_and(|k| k.is_integer() && k.is_negative()) =>
            {
                den = Some(f)
            }
            _ => others.push(f.clone()),
        }
    }
    let (Some(num), Some(den)) = (num, den) else { return None };
    let (Kind::Add(ts), Kind::Pow(d, _)) = (num.kind(), den.kind()) else { return None };
    if ts.len() < 2 || ts.len() > SPLIT_MAX_TERMS || !Cx::small(&[num, den]) {
        return None;
    }
    let inner: Vec<Symbol> = d.symbols();
    let outer_part = |t: &Expr| -> Expr {
        let (_, rest) = t.split_coefficient();
        let parts = match rest.kind() {
            Kind::Mul(fs) => fs.to_vec(),
            _ => vec![rest.clone()],
        };
        Expr::mul(parts.into_iter().filter(|f| !inner.iter().any(|s| f.contains(*s))).collect())
    };
    let mut groups: Vec<(Expr, Vec<Expr>)> = Vec::new();
    for t in ts.iter() {
        let key = outer_part(t);
        match groups.iter_mut().find(|(k, _)| *k == key) {
            Some((_, g)) => g.push(t.clone()),
            None => groups.push((key, vec![t.clone()])),
        }
    }
    if groups.len() < 2 {
        return None;
    }
    let over_den = cx.normal(den);
    let mut kept = Vec::new();
    let mut cancelled = Vec::new();
    for (_, g) in groups {
        let part = Expr::add(g);
        let q = cx.normal(&Expr::mul(vec![part.clone(), den.clone()]));
        if q.is_undefined() || q.denominator() == over_den.denominator() {
            kept.push(part);
        } else {
            cancelled.push(q.to_expr());
        }
    }
    if cancelled.is_empty() {
        return None;
    }
    let mut pieces = Vec::with_capacity(cancelled.len() + 1);
    if !kept.is_empty() {
        pieces.push(Expr::mul(vec![Expr::add(kept), den.clone()]));
    }
    pieces.extend(cancelled);
    let m = Expr::mul(others);
    let sum = Expr::add(pieces.into_iter().map(|p| Expr::mul(vec![m.clone(), p])).collect());
    Some(factor_rec(cx, &sum))
}

/// Terms of a numerator above which it is not split (each group costs a normal form).
const SPLIT_MAX_TERMS: usize = 24;

/// `-P` with every term of the sum `P` negated.
fn negated_sum(e: &Expr) -> Option<Expr> {
    match e.kind() {
        Kind::Add(ts) => Some(Expr::add(ts.iter().map(|t| Expr::neg(t.clone())).collect())),
        _ => None,
    }
}

/// A sum raised to an integer power next to a root of its negation, `sqrt(P)/(-P)`, becomes
/// `-sqrt(P)/P = -1/sqrt(P)`: `(-P)^k = (-1)^k P^k` for an integer `k`, and the exponents of
/// `P` then merge (where the domain allows).
fn align_signs(cx: &Cx, t: &mut Term) {
    let mut i = 0;
    while i < t.factors.len() {
        let (base, k) = t.factors[i].clone();
        if k.is_integer()
            && let Some(neg) = negated_sum(&base)
            && t.factors.iter().any(|(b, x)| *b == neg && !x.is_integer())
        {
            let x = t.exponent(&neg);
            if merges_in_domain(cx, &neg, &k, &x) {
                t.factors.remove(i);
                if k.to_integer().bit(0) {
                    t.coeff = -t.coeff.clone();
                }
                t.times(&neg, &k);
                continue;
            }
        }
        i += 1;
    }
}

/// `(a + b + ...)*d` with `d` a product of powers, some negative (a denominator), written as
/// the sum `a*d + b*d + ...` with each term's powers merged — `(A*abs(v) - B*v)/abs(v)` as
/// `A - B*v/abs(v)` — then factored again. A base of the denominator may cancel in a term only
/// while another term keeps it in its denominator, so the domain stays.
fn distribute_denominator(cx: &Cx, fs: &[Expr]) -> Option<Expr> {
    let mut sums = fs.iter().filter(|f| matches!(f.kind(), Kind::Add(_)));
    let sum = sums.next()?;
    if sums.next().is_some() {
        return None;
    }
    let mut rest = Term { coeff: BigRational::one(), factors: Vec::new() };
    let mut apart = Vec::new();
    for f in fs.iter().filter(|f| !matches!(f.kind(), Kind::Add(_))) {
        rest = times_term(cx, &rest, &Term::of(cx, &factor_inside(cx, f)), &mut apart);
    }
    align_signs(cx, &mut rest);
    if !apart.is_empty() || !rest.factors.iter().any(|(_, x)| x.is_negative()) {
        return None;
    }
    let Kind::Add(ts) = sum.kind() else { return None };
    let terms: Vec<Term> = ts
        .iter()
        .map(|t| {
            let mut m = Term::of(cx, &factor_inside(cx, t));
            m.coeff *= &rest.coeff;
            for (b, x) in &rest.factors {
                m.times(b, x);
            }
            m
        })
        .collect();
    for (b, x) in &rest.factors {
        if x.is_negative() && !terms.iter().any(|t| t.exponent(b).is_negative()) {
            return None;
        }
        // a root may not be cancelled into a power of its base with another sign
        if !x.is_integer() && terms.iter().any(|t| !t.exponent(b).is_zero() && t.exponent(b).is_integer()) {
            return None;
        }
    }
    let (c, grouped) = factor_terms(cx, &terms, DEPTH);
    Some(joined(cx, c, grouped))
}

/// Whether `b^x * b^y = b^(x + y)` keeps the domain: a negative exponent (the base must not
/// vanish) may only grow into another negative one, unless the base is proved positive.
fn merges_in_domain(cx: &Cx, base: &Expr, x: &BigRational, y: &BigRational) -> bool {
    x.is_negative() == y.is_negative() || (x + y).is_negative() || cx.assumptions.proves_positive(base)
}

/// `a * b`, with the exponents of a base added only where that keeps the domain: a negative
/// exponent (the base must not vanish) may only grow into another negative one
/// (`sqrt(P)/P = P^(-1/2)`); otherwise the two powers stay apart in `apart`.
fn times_term(cx: &Cx, a: &Term, b: &Term, apart: &mut Vec<Expr>) -> Term {
    let mut out = Term { coeff: &a.coeff * &b.coeff, factors: a.factors.clone() };
    for (base, x) in &b.factors {
        let y = out.exponent(base);
        if y.is_zero() || merges_in_domain(cx, base, x, &y) {
            out.times(base, x);
        } else {
            apart.push(Expr::pow(base.clone(), Expr::num(x.clone())));
        }
    }
    out
}

/// Factor inside the arguments of a call and the base of a power (`sqrt(a*x + a*y)`).
fn factor_inside(cx: &Cx, e: &Expr) -> Expr {
    match e.kind() {
        Kind::Pow(b, x) if matches!(b.kind(), Kind::Add(_)) => {
            let fb = factor_with(cx, b);
            if fb == *b { e.clone() } else { Expr::pow(fb, x.clone()) }
        }
        Kind::Call(f, args) if args.iter().any(|a| matches!(a.kind(), Kind::Add(_) | Kind::Mul(_))) => {
            Expr::call(*f, args.iter().map(|a| factor_with(cx, a)).collect())
        }
        Kind::Mul(_) => factor_rec(cx, e),
        _ => e.clone(),
    }
}

#[cfg(test)]
mod tests;
