//! The canonical normal form: the algebra of motus.
//!
//! An expression is brought to a quotient `num/den` of polynomials over exact rationals in
//! *kernels*: symbols, `pi`, and the calls and roots that are not polynomial (`sin(u)`,
//! `cos(u)`, `exp(u)`, `sqrt(u)`, …) with arguments in normal form themselves. On the way:
//!
//! - sums and products are expanded and like terms collected;
//! - powers with integer exponents are multiplied out, those with rational exponents become
//!   roots `b^(1/q)` raised to an integer, with factors known positive (or even powers) taken
//!   out of the root;
//! - `sin`, `cos`, `sinh`, `cosh` of sums and of integer multiples are expanded by the
//!   addition theorems, shifts by multiples of `pi/2` are exact, `tan = sin/cos`,
//!   `tanh = sinh/cosh`, `exp` of a sum is a product;
//! - the relations `cos(u)^2 = 1 - sin(u)^2`, `cosh(u)^2 = 1 + sinh(u)^2`,
//!   `(b^(1/q))^q = b` and `abs(u)^2 = u^2` are applied until no monomial can be reduced.
//!
//! Kernels that take part in a relation (`cos`, `cosh`, roots, `abs`) occur with nonnegative
//! exponents only; others may have negative exponents (a Laurent polynomial), so a monomial
//! denominator never needs a separate polynomial. The reduced polynomials are canonical (the
//! relations have pairwise coprime leading monomials, so they form a Gröbner basis), and
//! `a/b = c/d` is decided by `a*d - b*c` reducing to zero. Every step is an identity wherever
//! the expression is defined; identities that need a sign (`sqrt(l^2) = l`) are used only
//! when [`Assumptions`] prove it.
//!
//! Numerator and denominator are cancelled by their gcd in the free polynomial ring (kernels
//! as independent variables; a heuristic gcd, verified by exact division, within size limits).
//!
//! Known incompleteness (equal expressions that may get different normal forms): rational
//! multiples of one angle (`sin(x/2)` and `sin(x)` are independent kernels), products of
//! roots (`sqrt(x)*sqrt(y)` and `sqrt(x*y)` for real `x`, `y`), and common factors of
//! numerator and denominator that only the relations reveal (`b^2 - y` and `b + sqrt(y)`), or
//! that are beyond the limits of the gcd.

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::cmp::Ordering;
use std::collections::BTreeMap;

use crate::hash::FxHashMap as HashMap;

use crate::coeff::Q;
use crate::{Assumptions, Expr, Func, Kind, Symbol};

/// A monomial: kernels with nonzero exponents, sorted by kernel.
type Mono = Vec<(Expr, i32)>;

/// A (Laurent) polynomial in kernels with exact rational coefficients.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct Poly {
    terms: Terms,
}

/// The terms of a polynomial: `(monomial, coefficient)` sorted by monomial, each monomial
/// once, no zero coefficient. What a `BTreeMap<Mono, Q>` would hold, in one vector: most
/// polynomials are built whole (products, sums by merging, sorted runs) and then only read.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
struct Terms(Vec<(Mono, Q)>);

impl Terms {
    /// From terms already sorted by monomial, each once, none zero.
    fn from_sorted(v: Vec<(Mono, Q)>) -> Terms {
        debug_assert!(v.windows(2).all(|w| w[0].0 < w[1].0), "sorted, distinct monomials");
        debug_assert!(v.iter().all(|(_, c)| !c.is_zero()), "no zero coefficient");
        Terms(v)
    }

    /// The sum of terms in any order (like terms added, zeros dropped).
    fn from_sum(mut v: Vec<(Mono, Q)>) -> Terms {
        if !v.windows(2).all(|w| w[0].0 < w[1].0) {
            v.sort_by(|a, b| a.0.cmp(&b.0));
            let mut out: Vec<(Mono, Q)> = Vec::with_capacity(v.len());
            for (m, c) in v {
                match out.last_mut() {
                    Some((last, sum)) if *last == m => *sum = sum.add(&c),
                    _ => out.push((m, c)),
                }
            }
            v = out;
        }
        v.retain(|(_, c)| !c.is_zero());
        Terms(v)
    }

    fn len(&self) -> usize {
        self.0.len()
    }

    fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    fn iter(&self) -> std::slice::Iter<'_, (Mono, Q)> {
        self.0.iter()
    }

    fn keys(&self) -> impl Iterator<Item = &Mono> {
        self.0.iter().map(|(m, _)| m)
    }

    fn values(&self) -> impl Iterator<Item = &Q> {
        self.0.iter().map(|(_, c)| c)
    }

    fn get(&self, m: &Mono) -> Option<&Q> {
        self.0.binary_search_by(|(k, _)| k.cmp(m)).ok().map(|i| &self.0[i].1)
    }
}

impl<'a> IntoIterator for &'a Terms {
    type Item = &'a (Mono, Q);
    type IntoIter = std::slice::Iter<'a, (Mono, Q)>;
    fn into_iter(self) -> Self::IntoIter {
        self.0.iter()
    }
}

impl IntoIterator for Terms {
    type Item = (Mono, Q);
    type IntoIter = std::vec::IntoIter<(Mono, Q)>;
    fn into_iter(self) -> Self::IntoIter {
        self.0.into_iter()
    }
}

impl FromIterator<(Mono, Q)> for Terms {
    /// Distinct monomials (as collecting into a map whose keys do not repeat), any order.
    fn from_iter<I: IntoIterator<Item = (Mono, Q)>>(iter: I) -> Terms {
        let mut v: Vec<(Mono, Q)> = iter.into_iter().collect();
        if !v.windows(2).all(|w| w[0].0 < w[1].0) {
            v.sort_by(|a, b| a.0.cmp(&b.0));
            debug_assert!(v.windows(2).all(|w| w[0].0 < w[1].0), "distinct monomials");
        }
        Terms(v)
    }
}

/// An expression in normal form: `num/den`, `den` with leading coefficient one and no
/// monomial factor in free kernels.
#[derive(Clone, Debug)]
pub struct NormalForm {
    num: Poly,
    den: Poly,
    /// Made by the last round of `canonical` within its round limit, so that `canonical` of
    /// `num, den` gives it back unchanged (the same tests fail the same way): arithmetic
    /// that would only repeat those tests (adding zero, multiplying by a monomial of free
    /// kernels that leaves the shifted numerator as it is) returns the result directly.
    settled: bool,
}

impl PartialEq for NormalForm {
    fn eq(&self, other: &NormalForm) -> bool {
        self.num == other.num && self.den == other.den
    }
}
impl Eq for NormalForm {}

/// Bounds that keep the normal form from exploding on adversarial input; beyond them a
/// subexpression stays an opaque kernel (still sound, just less reduced).
const MAX_EXPAND_POWER: u32 = 64;
const MAX_TERMS: usize = 20_000;
const MAX_PRODUCTS: usize = 250_000;
const MAX_ROOT_TERMS: usize = 500;
const MAX_MULTIPLE_ANGLE: u32 = 24;

fn mono_mul(a: &Mono, b: &Mono) -> Mono {
    let mut out = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        match a[i].0.cmp(&b[j].0) {
            Ordering::Less => {
                out.push(a[i].clone());
                i += 1;
            }
            Ordering::Greater => {
                out.push(b[j].clone());
                j += 1;
            }
            Ordering::Equal => {
                let e = a[i].1 + b[j].1;
                if e != 0 {
                    out.push((a[i].0.clone(), e));
                }
                i += 1;
                j += 1;
            }
        }
    }
    out.extend_from_slice(&a[i..]);
    out.extend_from_slice(&b[j..]);
    out
}

fn mono_inv(a: &Mono) -> Mono {
    a.iter().map(|(k, e)| (k.clone(), -e)).collect()
}

fn degree(m: &Mono) -> i64 {
    m.iter().map(|(_, e)| i64::from(*e)).sum()
}

/// Graded order with ties broken lexicographically from the largest kernel: a monomial order.
fn grlex(a: &Mono, b: &Mono) -> Ordering {
    degree(a).cmp(&degree(b)).then_with(|| {
        let (mut i, mut j) = (a.len(), b.len());
        while i > 0 && j > 0 {
            let (ka, ea) = &a[i - 1];
            let (kb, eb) = &b[j - 1];
            match ka.cmp(kb) {
                Ordering::Equal => match ea.cmp(eb) {
                    Ordering::Equal => {
                        i -= 1;
                        j -= 1;
                    }
                    o => return o,
                },
                // `a` has the larger kernel with a positive exponent (or `b` lacks it)
                Ordering::Greater => return ea.cmp(&0),
                Ordering::Less => return 0.cmp(eb),
            }
        }
        if i > 0 {
            a[i - 1].1.cmp(&0)
        } else if j > 0 {
            0.cmp(&b[j - 1].1)
        } else {
            Ordering::Equal
        }
    })
}

/// `a` divides `b` as ordinary monomials (both with nonnegative exponents).
fn mono_divides(a: &Mono, b: &Mono) -> bool {
    a.iter().all(|(k, e)| b.iter().find(|(kb, _)| kb == k).is_some_and(|(_, eb)| eb >= e))
}

impl Poly {
    pub fn zero() -> Poly {
        Poly::default()
    }

    pub fn constant(c: BigRational) -> Poly {
        Poly::constant_q(Q::from_big(c))
    }

    fn constant_q(c: Q) -> Poly {
        let mut p = Poly::zero();
        if !c.is_zero() {
            p.terms.0.push((Vec::new(), c));
        }
        p
    }

    pub fn one() -> Poly {
        Poly::constant_q(Q::one())
    }

    fn monomial(m: Mono, c: Q) -> Poly {
        let mut p = Poly::zero();
        if !c.is_zero() {
            p.terms.0.push((m, c));
        }
        p
    }

    fn kernel(k: Expr) -> Poly {
        Poly::monomial(vec![(k, 1)], Q::one())
    }

    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    pub fn len(&self) -> usize {
        self.terms.len()
    }

    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    /// The constant, if the polynomial is one.
    pub fn as_constant(&self) -> Option<BigRational> {
        self.as_constant_q().map(|c| c.to_big())
    }

    fn as_constant_q(&self) -> Option<Q> {
        match self.terms.len() {
            0 => Some(Q::zero()),
            1 => self.terms.get(&Vec::new()).cloned(),
            _ => None,
        }
    }

    pub fn is_one(&self) -> bool {
        self.terms.len() == 1 && self.terms.get(&Vec::new()).is_some_and(Q::is_one)
    }

    fn add_term(&mut self, m: Mono, c: Q) {
        if c.is_zero() {
            return;
        }
        let terms = &mut self.terms.0;
        match terms.binary_search_by(|(k, _)| k.cmp(&m)) {
            Err(i) => terms.insert(i, (m, c)),
            Ok(i) => {
                let sum = terms[i].1.add(&c);
                if sum.is_zero() {
                    terms.remove(i);
                } else {
                    terms[i].1 = sum;
                }
            }
        }
    }

    fn add(&self, other: &Poly) -> Poly {
        let (mut out, other) =
            if self.len() >= other.len() { (self.clone(), other) } else { (other.clone(), self) };
        out.add_assign(other);
        out
    }

    fn add_assign(&mut self, other: &Poly) {
        if other.len() <= 4 {
            for (m, c) in &other.terms {
                self.add_term(m.clone(), c.clone());
            }
            return;
        }
        // one merge of the two sorted term lists
        let mine = std::mem::take(&mut self.terms);
        let mut merged: Vec<(Mono, Q)> = Vec::with_capacity(mine.len() + other.len());
        let mut theirs = other.terms.iter().peekable();
        for (m, c) in mine {
            while let Some((n, d)) = theirs.next_if(|(n, _)| *n < m) {
                merged.push((n.clone(), d.clone()));
            }
            match theirs.next_if(|(n, _)| *n == m) {
                Some((_, d)) => {
                    let sum = c.add(d);
                    if !sum.is_zero() {
                        merged.push((m, sum));
                    }
                }
                None => merged.push((m, c)),
            }
        }
        merged.extend(theirs.map(|(n, d)| (n.clone(), d.clone())));
        self.terms = Terms::from_sorted(merged);
    }

    fn scale(&self, c: &Q) -> Poly {
        if c.is_zero() {
            return Poly::zero();
        }
        Poly { terms: Terms::from_sorted(self.terms.iter().map(|(m, d)| (m.clone(), d.mul(c))).collect()) }
    }

    fn mul_mono(&self, m: &Mono, c: &Q) -> Poly {
        if c.is_zero() {
            return Poly::zero();
        }
        if m.is_empty() && c.is_one() {
            return self.clone();
        }
        // a (Laurent) monomial is a unit: distinct terms stay distinct, none cancels
        Poly {
            terms: self
                .terms
                .iter()
                .map(|(n, d)| (mono_mul(n, m), if c.is_one() { d.clone() } else { d.mul(c) }))
                .collect(),
        }
    }

    /// Product without reduction by the relations.
    fn mul_raw(&self, other: &Poly) -> Poly {
        if self.len() <= 1 || other.len() <= 1 {
            let (single, many) = if self.len() <= 1 { (self, other) } else { (other, self) };
            return match single.terms.iter().next() {
                Some((m, c)) => many.mul_mono(m, c),
                None => Poly::zero(),
            };
        }
        // The kernels numbered in their order, each monomial a run of (number, exponent) in
        // one buffer: a product is a merge of two runs of integers, like terms are adjacent
        // once the runs are sorted (in the order of the monomials: the numbers are in the
        // kernels' order), and a monomial is built once per term of the result.
        let mut number: HashMap<&Expr, u32> = HashMap::default();
        for (k, _) in self.terms.keys().chain(other.terms.keys()).flatten() {
            number.entry(k).or_insert(0);
        }
        let mut kernels: Vec<&Expr> = number.keys().copied().collect();
        kernels.sort();
        for (i, k) in kernels.iter().enumerate() {
            number.insert(k, i as u32);
        }
        let runs = |p: &Poly| -> (Vec<(u32, i32)>, Vec<usize>) {
            let mut buf = Vec::new();
            let mut ends = Vec::with_capacity(p.len());
            for m in p.terms.keys() {
                buf.extend(m.iter().map(|(k, e)| (number[k], *e)));
                ends.push(buf.len());
            }
            (buf, ends)
        };
        let (abuf, aends) = runs(self);
        let (bbuf, bends) = runs(other);
        let run = |ends: &[usize], t: usize| {
            let start = if t == 0 { 0 } else { ends[t - 1] };
            (start, ends[t])
        };
        let mut buf: Vec<(u32, i32)> = Vec::new();
        let mut products: Vec<(usize, usize, Q)> = Vec::with_capacity(self.len() * other.len());
        for (ta, (_, c)) in self.terms.iter().enumerate() {
            let (sa, ea) = run(&aends, ta);
            let ma = &abuf[sa..ea];
            for (tb, (_, d)) in other.terms.iter().enumerate() {
                let (sb, eb) = run(&bends, tb);
                let mb = &bbuf[sb..eb];
                let start = buf.len();
                let (mut i, mut j) = (0, 0);
                while i < ma.len() && j < mb.len() {
                    match ma[i].0.cmp(&mb[j].0) {
                        Ordering::Less => {
                            buf.push(ma[i]);
                            i += 1;
                        }
                        Ordering::Greater => {
                            buf.push(mb[j]);
                            j += 1;
                        }
                        Ordering::Equal => {
                            let e = ma[i].1 + mb[j].1;
                            if e != 0 {
                                buf.push((ma[i].0, e));
                            }
                            i += 1;
                            j += 1;
                        }
                    }
                }
                buf.extend_from_slice(&ma[i..]);
                buf.extend_from_slice(&mb[j..]);
                products.push((start, buf.len(), c.mul(d)));
            }
        }
        // short monomials sort by a key of their (number, exponent) pairs as bytes, padded
        // with zeros below any pair: the order of the pairs as a list
        let key = |m: &[(u32, i32)]| -> Option<u128> {
            if m.len() > 8 {
                return None;
            }
            let mut k = 0u128;
            for (i, (n, e)) in m.iter().enumerate() {
                let n = u8::try_from(*n).ok().filter(|n| *n < u8::MAX)?;
                let e = i8::try_from(*e).ok().filter(|e| *e > i8::MIN)?;
                let pair = (u128::from(n + 1) << 8) | u128::from((i16::from(e) + 128) as u8);
                k |= pair << (16 * (7 - i));
            }
            Some(k)
        };
        let keys: Option<Vec<u128>> = products.iter().map(|p| key(&buf[p.0..p.1])).collect();
        match keys {
            Some(keys) => {
                let mut order: Vec<usize> = (0..products.len()).collect();
                order.sort_unstable_by_key(|&i| keys[i]);
                let mut sorted = Vec::with_capacity(products.len());
                sorted.extend(order.iter().map(|&i| products[i].clone()));
                products = sorted;
            }
            None => products.sort_by(|x, y| buf[x.0..x.1].cmp(&buf[y.0..y.1])),
        }
        let mut terms: Vec<(Mono, Q)> = Vec::new();
        let mut i = 0;
        while i < products.len() {
            let key = &buf[products[i].0..products[i].1];
            let mut sum = products[i].2.clone();
            let mut j = i + 1;
            while j < products.len() && buf[products[j].0..products[j].1] == *key {
                sum = sum.add(&products[j].2);
                j += 1;
            }
            if !sum.is_zero() {
                terms.push((key.iter().map(|(k, e)| (kernels[*k as usize].clone(), *e)).collect(), sum));
            }
            i = j;
        }
        Poly { terms: Terms::from_sorted(terms) }
    }

    /// The leading term under [`grlex`].
    fn leading(&self) -> Option<(&Mono, &Q)> {
        self.terms.iter().max_by(|a, b| grlex(&a.0, &b.0)).map(|(m, c)| (m, c))
    }

    /// The monomial of the smallest exponent of each free kernel over all terms (zero where a
    /// term lacks the kernel): the factor that can move between numerator and denominator.
    fn free_content(&self) -> Mono {
        // per free kernel: the smallest exponent and the number of terms that have it (a
        // monomial names each kernel once)
        let mut low: HashMap<&Expr, (i32, usize)> = HashMap::default();
        for m in self.terms.keys() {
            for (k, e) in m {
                if !has_relation(k) {
                    low.entry(k).and_modify(|(l, n)| (*l, *n) = ((*l).min(*e), *n + 1)).or_insert((*e, 1));
                }
            }
        }
        let count = self.terms.len();
        let mut out: Mono = low
            .into_iter()
            .filter_map(|(k, (l, n))| {
                let l = if n == count { l } else { l.min(0) };
                (l != 0).then(|| (k.clone(), l))
            })
            .collect();
        out.sort_by(|a, b| a.0.cmp(&b.0));
        out
    }

    /// The positive rational content (gcd of numerators over lcm of denominators).
    fn rational_content(&self) -> BigRational {
        let mut num = BigInt::zero();
        let mut den = BigInt::one();
        for c in self.terms.values() {
            let c = c.to_big();
            num = num_integer::Integer::gcd(&num, c.numer());
            den = num_integer::Integer::lcm(&den, c.denom());
        }
        if num.is_zero() { BigRational::one() } else { BigRational::new(num, den) }
    }

    /// Exact quotient in the free polynomial ring, if `d` divides `self`.
    fn exact_div(&self, d: &Poly) -> Option<Poly> {
        let (dm, dc) = d.leading()?;
        // the first step, before copying `self` (most divisions fail there)
        match self.leading() {
            None => return Some(Poly::zero()),
            Some((rm, _)) if !mono_divides(dm, rm) => return None,
            Some(_) => {}
        }
        let (dm, dc) = (dm.clone(), dc.clone());
        let mut r = self.clone();
        let mut q = Poly::zero();
        let mut steps = 0;
        while let Some((rm, rc)) = r.leading() {
            steps += 1;
            if steps > 4 * MAX_TERMS.min(4096) || !mono_divides(&dm, rm) {
                return None;
            }
            let tm = mono_mul(rm, &mono_inv(&dm));
            let tc = rc.div(&dc);
            r.add_assign(&d.mul_mono(&tm, &tc.neg()));
            q.add_term(tm, tc);
        }
        Some(q)
    }

    /// The expression of the polynomial.
    pub fn to_expr(&self) -> Expr {
        Expr::add(
            self.terms
                .iter()
                .map(|(m, c)| {
                    // (a coefficient one and exponents one are what `Expr::mul` and
                    // `Expr::pow` would drop anyway)
                    let mut factors = Vec::with_capacity(m.len() + 1);
                    match c {
                        Q::Small(1, 1) => {}
                        Q::Small(n, 1) => factors.push(Expr::int(*n)),
                        _ => factors.push(Expr::num(c.to_big())),
                    }
                    for (k, e) in m {
                        factors.push(if *e == 1 { k.clone() } else { Expr::powi(k.clone(), i64::from(*e)) });
                    }
                    Expr::mul(factors)
                })
                .collect(),
        )
    }
}

/// Whether a kernel takes part in a reduction relation (and so never has a negative exponent).
fn has_relation(k: &Expr) -> bool {
    match k.kind() {
        Kind::Call(Func::Cos | Func::Cosh | Func::Abs, _) => true,
        Kind::Pow(_, x) => x.as_num().is_some_and(is_unit_fraction),
        _ => false,
    }
}

/// `q` when the kernel is a root `b^(1/q)`.
fn root_index(k: &Expr) -> Option<i32> {
    match k.kind() {
        Kind::Pow(_, x) => x.as_num().filter(|n| is_unit_fraction(n)).and_then(|n| n.denom().to_i32()),
        _ => None,
    }
}

fn is_unit_fraction(n: &BigRational) -> bool {
    n.numer().is_one() && !n.denom().is_one()
}

impl NormalForm {
    pub fn constant(c: BigRational) -> NormalForm {
        NormalForm::q(Q::from_big(c))
    }

    fn q(c: Q) -> NormalForm {
        NormalForm { num: Poly::constant_q(c), den: Poly::one(), settled: false }
    }

    fn from_poly(p: Poly) -> NormalForm {
        NormalForm { num: p, den: Poly::one(), settled: false }
    }

    pub fn is_zero(&self) -> bool {
        self.num.is_zero()
    }

    /// The constant, if the normal form is one.
    pub fn as_constant(&self) -> Option<BigRational> {
        if self.den.is_one() { self.num.as_constant() } else { None }
    }

    pub fn numerator(&self) -> &Poly {
        &self.num
    }

    pub fn denominator(&self) -> &Poly {
        &self.den
    }

    /// `self.to_expr().atom_occurrences()`, without building the expression: the kernels'
    /// occurrences over the terms of the numerator and (unless it is one) the denominator.
    /// (An integer power of a kernel, a product and a sum in `to_expr` only fold constants,
    /// so they keep every occurrence of a symbol.)
    pub fn atom_occurrences(&self) -> usize {
        let poly = |p: &Poly| -> usize {
            p.terms.keys().map(|m| m.iter().map(|(k, _)| k.atom_occurrences()).sum::<usize>()).sum()
        };
        if self.den.is_one() { poly(&self.num) } else { poly(&self.num) + poly(&self.den) }
    }

    /// `self.to_expr().symbols()` (sorted, deduplicated), from the kernels alone.
    pub fn symbols(&self) -> Vec<Symbol> {
        let mut kernels: crate::hash::FxHashSet<&Expr> = Default::default();
        for p in [&self.num, &self.den] {
            kernels.extend(p.terms.keys().flatten().map(|(k, _)| k));
        }
        let mut out: Vec<Symbol> = kernels.iter().flat_map(|k| k.symbols()).collect();
        out.sort();
        out.dedup();
        out
    }

    /// The expression `num/den`.
    pub fn to_expr(&self) -> Expr {
        let num = self.num.to_expr();
        if self.den.is_one() { num } else { Expr::div(num, self.den.to_expr()) }
    }
}

/// Brings expressions to normal form, remembering what it has seen (expressions are DAGs).
pub struct Normalizer<'a> {
    assumptions: &'a Assumptions,
    /// Shared, so that a hit costs no copy of a large normal form.
    memo: HashMap<Expr, std::rc::Rc<NormalForm>>,
    relations: HashMap<Expr, Option<(i32, Poly)>>,
    /// Kernels whose own normal form is the kernel (see [`Self::is_fixed_point`]).
    stable: HashMap<Expr, bool>,
}

impl<'a> Normalizer<'a> {
    pub fn new(assumptions: &'a Assumptions) -> Normalizer<'a> {
        Normalizer {
            assumptions,
            memo: HashMap::default(),
            relations: HashMap::default(),
            stable: HashMap::default(),
        }
    }

    /// The normal form of `e`.
    pub fn normalize(&mut self, e: &Expr) -> NormalForm {
        NormalForm::clone(&self.normalize_shared(e))
    }

    /// [`Self::normalize`] of an expression that will not be normalised again (a sum built
    /// for the occasion): its operands are remembered, the result itself is not (no copy).
    pub fn normalize_once(&mut self, e: &Expr) -> NormalForm {
        match self.memo.get(e) {
            Some(n) => NormalForm::clone(n),
            None => self.compute(e),
        }
    }

    /// [`Self::normalize`], shared with the memo.
    fn normalize_shared(&mut self, e: &Expr) -> std::rc::Rc<NormalForm> {
        if let Some(n) = self.memo.get(e) {
            return n.clone();
        }
        let n = std::rc::Rc::new(self.compute(e));
        self.memo.insert(e.clone(), n.clone());
        n
    }

    /// The canonical expression of `e`.
    ///
    /// When the normal form is settled (below), the result is remembered as its own normal
    /// form, so that normalising it again, or an expression built from it, does not redo the
    /// work.
    pub fn normal_expr(&mut self, e: &Expr) -> Expr {
        let n = self.normalize_shared(e);
        let x = n.to_expr();
        if self.is_fixed_point(&n) {
            self.memo.entry(x.clone()).or_insert(n);
        }
        x
    }

    /// Whether the normal form of `n.to_expr()` is known to be `n`, without computing it.
    /// Normal forms are meant to be fixed points, but a few are not (kernels kept whole beyond
    /// the size limits, roots of constants and nested roots, powers that `to_expr` merges,
    /// quotients that a second `canonical` cancels further: `sqrt(-z/3)` normalises again to
    /// `sqrt(3)*sqrt(-z)/3`). Known here: a polynomial, or a quotient settled by `canonical`
    /// with a numerator of several terms, with exponents that normalising expands (at most
    /// 64), whose every kernel is a
    /// symbol, `pi`, a call of a polynomial, or a root `b^(1/q)` of a polynomial without
    /// roots, each its own normal form (checked once per kernel), and a root, a cosine or an
    /// absolute value only to the power one.
    pub fn is_fixed_point(&mut self, n: &NormalForm) -> bool {
        // a quotient `num/den` is rebuilt as `num * den^-1`, whose normal form is `canonical`
        // of the same two polynomials: `n` itself when its last round of `canonical` settled
        // it (a monomial numerator is multiplied in factor by factor: not known)
        if !(n.den.is_one() || n.settled && n.num.len() >= 2) {
            return false;
        }
        let kernels: Vec<(Expr, i32, i32)> = {
            // each kernel that is not a symbol, with its lowest and highest exponent; powers
            // beyond what normalising expands stay whole (`exp(1)^75` a kernel of its own)
            let mut range: HashMap<&Expr, (i32, i32)> = HashMap::default();
            for p in [&n.num, &n.den] {
                for (k, e) in p.terms.keys().flatten() {
                    if e.unsigned_abs() > MAX_EXPAND_POWER {
                        return false;
                    }
                    if !matches!(k.kind(), Kind::Sym(_) | Kind::Pi) {
                        let r = range.entry(k).or_insert((*e, *e));
                        *r = (r.0.min(*e), r.1.max(*e));
                    }
                }
            }
            range.into_iter().map(|(k, (lo, hi))| (k.clone(), lo, hi)).collect()
        };
        kernels.iter().all(|(k, lo, hi)| {
            // (a root to another power is rebuilt as a power `b^(e/q)`, which may normalise to
            // another root: `((x + y)^(1/4))^2` to `sqrt(x + y)`)
            let exponents = if has_relation(k) { *lo == 1 && *hi == 1 } else { true };
            exponents && self.kernel_is_stable(k)
        })
    }

    fn kernel_is_stable(&mut self, k: &Expr) -> bool {
        if let Some(&known) = self.stable.get(k) {
            return known;
        }
        let stable = match k.kind() {
            Kind::Sym(_) | Kind::Pi => true,
            // a root `b^(1/q)` of a polynomial `b` in kernels that are not roots
            Kind::Pow(b, _) if root_index(k).is_some() && b.as_num().is_none() => {
                let nb = self.normalize(b);
                let plain =
                    nb.den.is_one() && nb.num.terms.keys().flatten().all(|(kb, _)| root_index(kb).is_none());
                plain && nb.to_expr() == *b && self.is_fixed_point(&nb) && self.is_own_kernel(k)
            }
            // a function of polynomials
            Kind::Call(_, args) => {
                args.iter().all(|a| {
                    let na = self.normalize(a);
                    na.den.is_one() && na.to_expr() == *a && self.is_fixed_point(&na)
                }) && self.is_own_kernel(k)
            }
            // other powers (of constants, symbolic), and sums, products or numbers kept whole
            _ => false,
        };
        self.stable.insert(k.clone(), stable);
        stable
    }

    /// Whether the normal form of the kernel `k` is `k` itself.
    fn is_own_kernel(&mut self, k: &Expr) -> bool {
        let n = self.normalize(k);
        n.den.is_one()
            && n.num.len() == 1
            && n.num
                .terms
                .iter()
                .next()
                .is_some_and(|(m, c)| c.is_one() && m.len() == 1 && m[0] == (k.clone(), 1))
    }

    /// Record `n`, a normal form this normaliser made, as the normal form of its expression
    /// `e = n.to_expr()` (what [`Self::normal_expr`] does for the normal forms it makes).
    /// Nothing is recorded unless `n` is settled ([`Self::is_fixed_point`]).
    pub fn adopt(&mut self, e: &Expr, n: &NormalForm) {
        debug_assert!(*e == n.to_expr(), "the expression of the normal form");
        if self.is_fixed_point(n) {
            self.memo.entry(e.clone()).or_insert_with(|| std::rc::Rc::new(n.clone()));
        }
    }

    /// Whether `a - b` normalises to zero: a proof that `a = b` wherever both are defined.
    pub fn equivalent(&mut self, a: &Expr, b: &Expr) -> bool {
        let na = self.normalize(a);
        let nb = self.normalize(b);
        if na == nb {
            return true;
        }
        self.sub(&na, &nb).is_zero()
    }

    fn compute(&mut self, e: &Expr) -> NormalForm {
        match e.kind() {
            Kind::Num(n) => NormalForm::q(Q::from(n)),
            Kind::Pi | Kind::Sym(_) => NormalForm::from_poly(Poly::kernel(e.clone())),
            Kind::Add(ts) => {
                // polynomial terms are summed in place; quotients pairwise
                let mut poly = Poly::zero();
                let mut quotient: Option<NormalForm> = None;
                for t in ts.iter() {
                    let nt = self.normalize_shared(t);
                    if nt.den.is_one() {
                        poly.add_assign(&nt.num);
                    } else {
                        quotient = Some(match quotient {
                            None => NormalForm::clone(&nt),
                            Some(q) => self.add_owned(q, &nt),
                        });
                    }
                }
                let poly = NormalForm::from_poly(poly);
                match quotient {
                    None => poly,
                    Some(q) => self.add_owned(q, &poly),
                }
            }
            Kind::Mul(fs) => {
                let mut acc = NormalForm::q(Q::one());
                for f in fs.iter() {
                    let nf = self.normalize_shared(f);
                    acc = self.mul(&acc, &nf);
                }
                acc
            }
            Kind::Pow(b, x) => {
                let nb = self.normalize(b);
                match x.as_num() {
                    Some(n) if n.is_integer() => match n.to_i32() {
                        Some(k) if k.unsigned_abs() <= MAX_EXPAND_POWER => self.powi(&nb, k),
                        _ => self.opaque_pow(&nb, x),
                    },
                    Some(n) => self.rational_power(&nb, n, x),
                    None => {
                        let nx = self.normalize(x);
                        self.symbolic_power(&nb, &nx)
                    }
                }
            }
            Kind::Call(func, args) => {
                let nargs: Vec<NormalForm> = args.iter().map(|a| self.normalize(a)).collect();
                self.call(*func, &nargs)
            }
        }
    }

    // ----- arithmetic ------------------------------------------------------------------

    pub fn add(&mut self, a: &NormalForm, b: &NormalForm) -> NormalForm {
        if a.den.is_one() && b.den.is_one() {
            // sums of reduced polynomials are reduced
            return NormalForm::from_poly(a.num.add(&b.num));
        }
        if a.den == b.den {
            return self.canonical(a.num.add(&b.num), a.den.clone());
        }
        if too_big(&[(&a.num, &b.den), (&b.num, &a.den), (&a.den, &b.den)]) {
            return opaque(Expr::add(vec![a.to_expr(), b.to_expr()]));
        }
        // `canonical` of a settled quotient plus zero is the quotient
        if b.is_zero() && a.settled {
            return a.clone();
        }
        if a.is_zero() && b.settled {
            return b.clone();
        }
        let mut num = a.num.mul_raw(&b.den);
        num.add_assign(&b.num.mul_raw(&a.den));
        let den = a.den.mul_raw(&b.den);
        self.canonical(num, den)
    }

    /// [`Self::add`] of an owned `a`: its polynomials are moved where `add` would copy them.
    fn add_owned(&mut self, a: NormalForm, b: &NormalForm) -> NormalForm {
        if !b.den.is_one() {
            return self.add(&a, b);
        }
        if a.den.is_one() {
            let mut num = a.num;
            num.add_assign(&b.num);
            return NormalForm::from_poly(num);
        }
        if too_big(&[(&a.num, &b.den), (&b.num, &a.den), (&a.den, &b.den)]) {
            return opaque(Expr::add(vec![a.to_expr(), b.to_expr()]));
        }
        if b.is_zero() && a.settled {
            return a;
        }
        // (`a` is not zero: its denominator is not one)
        let mut num = a.num;
        num.add_assign(&b.num.mul_raw(&a.den));
        self.canonical(num, a.den)
    }

    pub fn neg(&mut self, a: &NormalForm) -> NormalForm {
        NormalForm { num: a.num.scale(&Q::int(-1)), den: a.den.clone(), settled: false }
    }

    pub fn sub(&mut self, a: &NormalForm, b: &NormalForm) -> NormalForm {
        let nb = self.neg(b);
        self.add(a, &nb)
    }

    pub fn mul(&mut self, a: &NormalForm, b: &NormalForm) -> NormalForm {
        if too_big(&[(&a.num, &b.num), (&a.den, &b.den)]) {
            return opaque(Expr::mul(vec![a.to_expr(), b.to_expr()]));
        }
        for (q, m) in [(a, b), (b, a)] {
            if let Some(settled) = times_unit_monomial(q, m) {
                return settled;
            }
        }
        let num = a.num.mul_raw(&b.num);
        if a.den.as_constant().is_some() && b.den.as_constant().is_some() {
            let num = self.reduce(num);
            return NormalForm::from_poly(num);
        }
        self.canonical(num, a.den.mul_raw(&b.den))
    }

    /// `1/a`, or `None` when `a` is zero.
    pub fn inv(&mut self, a: &NormalForm) -> Option<NormalForm> {
        if a.is_zero() {
            return None;
        }
        Some(self.canonical(a.den.clone(), a.num.clone()))
    }

    pub fn powi(&mut self, a: &NormalForm, k: i32) -> NormalForm {
        if k < 0 {
            return match self.inv(a) {
                Some(inv) => self.powi(&inv, -k),
                None => self.opaque_pow(a, &Expr::int(i64::from(k))),
            };
        }
        let mut result = NormalForm::q(Q::one());
        let mut base = a.clone();
        // the bits of `k` still to multiply in; beyond the size limit the whole power `a^k`
        // stays a kernel (not `a` to the remaining bits)
        let mut bits = k as u32;
        while bits > 0 {
            if bits & 1 == 1 {
                result = self.mul(&result, &base);
            }
            bits >>= 1;
            if bits > 0 {
                base = self.mul(&base, &base);
            }
            if result.num.len() > MAX_TERMS || base.num.len() > MAX_TERMS {
                return self.opaque_pow(a, &Expr::int(i64::from(k)));
            }
        }
        result
    }

    /// Bring `num/den` to canonical shape: reduced, denominator free of monomial factors in
    /// free kernels and monic, cancelled by the gcd of numerator and denominator (exact
    /// division first, then [`cancel_common_factor`]).
    fn canonical(&mut self, num: Poly, den: Poly) -> NormalForm {
        self.canonical_at(num, den, 0)
    }

    /// [`Self::canonical`] after `depth` rounds of cancellation or rationalisation.
    fn canonical_at(&mut self, num: Poly, den: Poly, depth: u32) -> NormalForm {
        let mut num = self.reduce(num);
        let mut den = self.reduce(den);
        if num.is_zero() {
            return NormalForm::q(Q::zero());
        }
        if den.is_zero() {
            // cannot happen for a nonzero denominator built from nonzero parts; stay sound
            return NormalForm::from_poly(Poly::kernel(Expr::div(num.to_expr(), den.to_expr())));
        }
        if let Some(c) = den.as_constant_q() {
            return NormalForm::from_poly(num.scale(&c.recip()));
        }
        let content = den.free_content();
        if !content.is_empty() {
            let inv = mono_inv(&content);
            den = den.mul_mono(&inv, &Q::one());
            num = num.mul_mono(&inv, &Q::one());
        }
        if let Some(c) = den.as_constant_q() {
            return NormalForm::from_poly(num.scale(&c.recip()));
        }
        // a monomial denominator with roots is made rational: 1/sqrt(b) = sqrt(b)/b
        if den.len() == 1 {
            let (m, _) = den.terms.iter().next().expect("one term");
            let conjugate: Mono = m
                .iter()
                .filter_map(|(k, e)| {
                    let q = root_index(k)?;
                    let missing = (q - e % q) % q;
                    (missing != 0).then(|| (k.clone(), missing))
                })
                .collect();
            if !conjugate.is_empty() {
                let num = num.mul_mono(&conjugate, &Q::one());
                let den = den.mul_mono(&conjugate, &Q::one());
                return self.canonical_at(num, den, depth + 1);
            }
        }
        let lead = den.leading().map(|(_, c)| c.clone()).expect("nonzero denominator");
        if !lead.is_one() {
            let r = lead.recip();
            den = den.scale(&r);
            num = num.scale(&r);
        }
        // exact division, with the numerator shifted to nonnegative exponents
        // (multiplying by the empty monomial changes nothing: no copy then)
        let shift: Mono = num.free_content().into_iter().filter(|(_, e)| *e < 0).collect();
        let unshift = |p: Poly| if shift.is_empty() { p } else { p.mul_mono(&shift, &Q::one()) };
        let shifted_owned;
        let shifted = if shift.is_empty() {
            &num
        } else {
            shifted_owned = num.mul_mono(&mono_inv(&shift), &Q::one());
            &shifted_owned
        };
        if let Some(q) = shifted.exact_div(&den) {
            return NormalForm::from_poly(self.reduce(unshift(q)));
        }
        // a common factor that is not the whole denominator; the cofactors are reduced (their
        // degree in a kernel with a relation is at most that of `num` or `den`), and the
        // round repeats until no factor is found, so that the result is a fixed point
        if depth < MAX_CANCEL_DEPTH
            && let Some((a, b)) = cancel_common_factor(shifted, &den)
        {
            return self.canonical_at(unshift(a), b, depth + 1);
        }
        NormalForm { num, den, settled: depth < MAX_CANCEL_DEPTH }
    }

    /// Apply the relations until no monomial is reducible.
    fn reduce(&mut self, p: Poly) -> Poly {
        if !p.terms.keys().any(|m| m.iter().any(|(k, e)| *e >= 2 && has_relation(k))) {
            return p;
        }
        let mut out: Vec<(Mono, Q)> = Vec::new();
        let mut work: Vec<(Mono, Q)> = p.terms.into_iter().collect();
        let mut steps = 0usize;
        while let Some((m, c)) = work.pop() {
            steps += 1;
            let hit = m.iter().enumerate().find_map(|(i, (k, e))| {
                if *e < 2 || !has_relation(k) {
                    return None;
                }
                let (power, _) = self.relation(k).as_ref()?;
                (*e >= *power).then_some((i, *power))
            });
            match hit {
                Some((i, power)) if steps < 50 * MAX_TERMS => {
                    let k = m[i].0.clone();
                    let mut rest = m.clone();
                    rest[i].1 -= power;
                    if rest[i].1 == 0 {
                        rest.remove(i);
                    }
                    let replacement = self.relation(&k).as_ref().expect("relation").1.clone();
                    for (n, d) in &replacement.terms {
                        work.push((mono_mul(&rest, n), c.mul(d)));
                    }
                }
                _ => out.push((m, c)),
            }
        }
        Poly { terms: Terms::from_sum(out) }
    }

    /// The relation `k^power = replacement` of a kernel, if it has one.
    fn relation(&mut self, k: &Expr) -> &Option<(i32, Poly)> {
        if !self.relations.contains_key(k) {
            let rel = match k.kind() {
                Kind::Call(Func::Cos, a) => {
                    // cos(u)^2 = 1 - sin(u)^2
                    let s = Expr::sin(a[0].clone());
                    let mut p = Poly::one();
                    p.add_term(vec![(s, 2)], Q::int(-1));
                    Some((2, p))
                }
                Kind::Call(Func::Cosh, a) => {
                    let s = Expr::call1(Func::Sinh, a[0].clone());
                    let mut p = Poly::one();
                    p.add_term(vec![(s, 2)], Q::one());
                    Some((2, p))
                }
                Kind::Call(Func::Abs, a) => {
                    let u = self.normalize(&a[0]);
                    let sq = self.mul(&u, &u);
                    sq.den.as_constant().is_some().then_some((2, sq.num))
                }
                Kind::Pow(b, x) => {
                    let q = x.as_num().and_then(|n| n.denom().to_i32()).unwrap_or(0);
                    let nb = self.normalize(b);
                    (q >= 2 && nb.den.as_constant().is_some()).then_some((q, nb.num))
                }
                _ => None,
            };
            self.relations.insert(k.clone(), rel);
        }
        &self.relations[k]
    }

    // ----- powers ----------------------------------------------------------------------

    fn opaque_pow(&mut self, base: &NormalForm, x: &Expr) -> NormalForm {
        NormalForm::from_poly(Poly::kernel(Expr::pow(base.to_expr(), x.clone())))
    }

    fn symbolic_power(&mut self, base: &NormalForm, x: &NormalForm) -> NormalForm {
        // exp(u)^x = exp(u*x)
        if let Some((k, c)) = single_kernel(base)
            && let Kind::Call(Func::Exp, a) = k.kind()
        {
            let u = self.normalize(&a[0]);
            let cx = self.mul(x, &NormalForm::constant(c));
            let ux = self.mul(&u, &cx);
            return self.exp(&ux);
        }
        NormalForm::from_poly(Poly::kernel(Expr::pow(base.to_expr(), x.to_expr())))
    }

    /// `base^(p/q)` for a non-integer rational exponent.
    fn rational_power(&mut self, base: &NormalForm, n: &BigRational, x: &Expr) -> NormalForm {
        let p = n.numer().to_i32();
        let q = n.denom().to_u32();
        let (Some(p), Some(q)) = (p, q) else {
            return self.opaque_pow(base, x);
        };
        if base.num.len() > MAX_ROOT_TERMS || base.den.len() > MAX_ROOT_TERMS {
            return self.opaque_pow(base, x); // a root of a huge polynomial stays whole
        }
        if base.is_zero() {
            return if p > 0 { NormalForm::q(Q::zero()) } else { self.opaque_pow(base, x) };
        }
        if base.den.as_constant().is_none() {
            // a quotient under a root: split it only when the denominator is known positive
            let den_expr = base.den.to_expr();
            if self.assumptions.proves_positive(&den_expr) {
                let num = NormalForm::from_poly(base.num.clone());
                let den = NormalForm::from_poly(base.den.clone());
                let a = self.rational_power(&num, n, x);
                let b = self.rational_power(&den, &-n, &Expr::num(-n));
                return self.mul(&a, &b);
            }
            return self.opaque_pow(base, x);
        }
        // base = c * m * rest, with c a positive rational and m the monomial content
        let poly = &base.num;
        let mut c = poly.rational_content();
        let lead_negative = poly.leading().is_some_and(|(_, lc)| lc.is_negative());
        if lead_negative && q % 2 == 1 {
            c = -c; // odd roots of negatives are real: (-a)^(1/3) = -(a^(1/3))
        }
        let content = poly.free_content();
        let mut rest = poly.scale(&Q::from_big(c.recip())).mul_mono(&mono_inv(&content), &Q::one());
        let mut result = self.constant_root(&c, p, q);
        let mut kept: Mono = Vec::new();
        for (k, e) in content {
            let ke = Expr::sym_or(k.clone());
            let positive = self.assumptions.proves_positive(&ke);
            let qe = i32::try_from(q).unwrap_or(i32::MAX);
            if positive {
                // (k^e)^(p/q) = k^(e*p/q) for k > 0
                let ex = BigRational::new(BigInt::from(e) * p, BigInt::from(q));
                let part = if ex.is_integer() {
                    let kp = NormalForm::from_poly(Poly::kernel(k.clone()));
                    self.powi(&kp, ex.to_i32().unwrap_or(1))
                } else {
                    let kn = NormalForm::from_poly(Poly::kernel(k.clone()));
                    let frac = Expr::num(ex.fract());
                    let whole = ex.trunc().to_i32().unwrap_or(0);
                    let w = self.powi(&kn, whole);
                    let f = self.root_kernel(&kn, &frac);
                    self.mul(&w, &f)
                };
                result = self.mul(&result, &part);
            } else if e % qe == 0 {
                // (k^(j*q))^(1/q) = k^j for odd q, |k|^j for even q
                let j = e / qe;
                let kn = NormalForm::from_poly(Poly::kernel(k.clone()));
                let root = if q % 2 == 1 { kn } else { self.abs(&kn) };
                let part = self.powi(&root, j.saturating_mul(p));
                result = self.mul(&result, &part);
            } else {
                kept.push((k, e));
            }
        }
        if !kept.is_empty() {
            rest = rest.mul_mono(&kept, &Q::one());
        }
        if rest.as_constant().is_some_and(|r| r.is_one()) {
            return result;
        }
        let rest = NormalForm::from_poly(rest);
        let root = self.root_kernel(&rest, &Expr::rational(1, i64::from(q)));
        let part = self.powi(&root, p);
        self.mul(&result, &part)
    }

    /// The kernel `base^(1/q)`.
    fn root_kernel(&mut self, base: &NormalForm, unit: &Expr) -> NormalForm {
        let k = Expr::pow(base.to_expr(), unit.clone());
        if let Kind::Num(_) = k.kind() {
            return self.normalize(&k);
        }
        NormalForm::from_poly(Poly::kernel(k))
    }

    /// `c^(p/q)` for a rational `c`, with perfect powers taken out of the root.
    fn constant_root(&mut self, c: &BigRational, p: i32, q: u32) -> NormalForm {
        if c.is_one() {
            return NormalForm::q(Q::one());
        }
        let negative = c.is_negative();
        if negative && q.is_multiple_of(2) {
            let k = Expr::pow(Expr::num(c.clone()), Expr::num(BigRational::new(p.into(), q.into())));
            return NormalForm::from_poly(Poly::kernel(k));
        }
        let a = c.abs();
        // c^(1/q) = (n * d^(q-1))^(1/q) / d: the root of an integer
        let n = a.numer().clone() * num_traits::pow::Pow::pow(a.denom(), q - 1);
        let (outside, inside) = split_perfect_power(&n, q);
        let mut value = BigRational::new(outside, a.denom().clone());
        if negative {
            value = -value;
        }
        let outer = NormalForm::constant(value);
        let root = if inside.is_one() {
            NormalForm::q(Q::one())
        } else {
            let k = Expr::pow(Expr::num(BigRational::from_integer(inside)), Expr::rational(1, i64::from(q)));
            NormalForm::from_poly(Poly::kernel(k))
        };
        let r = self.mul(&outer, &root);
        self.powi(&r, p)
    }

    // ----- functions -------------------------------------------------------------------

    fn kernel_call(&mut self, func: Func, args: &[NormalForm]) -> NormalForm {
        let args: Vec<Expr> = args.iter().map(NormalForm::to_expr).collect();
        let e = Expr::call(func, args);
        // a call may fold to a constant (sin(0))
        if matches!(e.kind(), Kind::Call(..)) {
            NormalForm::from_poly(Poly::kernel(e))
        } else {
            self.normalize(&e)
        }
    }

    fn call(&mut self, func: Func, args: &[NormalForm]) -> NormalForm {
        match func {
            Func::Sin => self.trig(&args[0], false, false),
            Func::Cos => self.trig(&args[0], true, false),
            Func::Sinh => self.trig(&args[0], false, true),
            Func::Cosh => self.trig(&args[0], true, true),
            Func::Tan | Func::Tanh => {
                let hyper = func == Func::Tanh;
                let s = self.trig(&args[0], false, hyper);
                let c = self.trig(&args[0], true, hyper);
                match self.inv(&c) {
                    Some(ic) => self.mul(&s, &ic),
                    None => self.kernel_call(func, args),
                }
            }
            Func::Exp => self.exp(&args[0]),
            Func::Log => self.log(&args[0]),
            Func::Abs => self.abs(&args[0]),
            Func::Sign => self.sign(&args[0]),
            Func::Asin | Func::Atan => {
                // odd functions: pull out the sign
                if leading_negative(&args[0]) {
                    let n = self.neg(&args[0]);
                    let k = self.kernel_call(func, &[n]);
                    self.neg(&k)
                } else {
                    self.kernel_call(func, args)
                }
            }
            Func::Dot => {
                let mut sorted = args.to_vec();
                sorted.sort_by_key(|a| a.to_expr());
                self.kernel_call(func, &sorted)
            }
            _ => self.kernel_call(func, args),
        }
    }

    /// `sin`, `cos` (or `sinh`, `cosh`) of `u`, expanded over the terms of `u`.
    fn trig(&mut self, u: &NormalForm, cosine: bool, hyper: bool) -> NormalForm {
        let whole = |s: &mut Self| {
            let f = match (cosine, hyper) {
                (false, false) => Func::Sin,
                (true, false) => Func::Cos,
                (false, true) => Func::Sinh,
                (true, true) => Func::Cosh,
            };
            s.kernel_call(f, std::slice::from_ref(u))
        };
        if u.den.as_constant().is_none() || u.num.len() > 8 {
            return whole(self);
        }
        // sin(a + b) = sin a cos b + cos a sin b, cos(a + b) = cos a cos b - sin a sin b
        // (sinh, cosh: the same with + in the cosine)
        let mut sin_acc = NormalForm::q(Q::zero());
        let mut cos_acc = NormalForm::q(Q::one());
        for (m, c) in &u.num.terms {
            let (s, co) = self.trig_term(m, &c.to_big(), hyper);
            let s_new_a = self.mul(&sin_acc, &co);
            let s_new_b = self.mul(&cos_acc, &s);
            let c_new_a = self.mul(&cos_acc, &co);
            let c_new_b = self.mul(&sin_acc, &s);
            sin_acc = self.add(&s_new_a, &s_new_b);
            cos_acc = if hyper { self.add(&c_new_a, &c_new_b) } else { self.sub(&c_new_a, &c_new_b) };
        }
        if cosine { cos_acc } else { sin_acc }
    }

    /// `(sin(c*m), cos(c*m))` (or hyperbolic) of one term.
    fn trig_term(&mut self, m: &Mono, c: &BigRational, hyper: bool) -> (NormalForm, NormalForm) {
        let zero = NormalForm::q(Q::zero());
        let one = NormalForm::q(Q::one());
        // multiples of pi/2 are exact
        if !hyper && m.len() == 1 && m[0].1 == 1 && matches!(m[0].0.kind(), Kind::Pi) {
            let twice = c * BigRational::from_integer(2.into());
            if twice.is_integer() {
                let k = (twice.numer() % 4u32 + 4u32) % 4u32;
                let k = k.to_u32().unwrap_or(0);
                let neg_one = NormalForm::q(Q::int(-1));
                return match k {
                    0 => (zero, one),
                    1 => (one, zero),
                    2 => (zero, neg_one),
                    _ => (neg_one, zero),
                };
            }
        }
        let negative = c.is_negative();
        let a = c.abs();
        // a constant angle is a kernel of its own (`sin(5)`): as the multiple 5 of the angle 1 it
        // would be a polynomial of degree 5 in sin(1), cos(1), and a function of it (`tanh(sinh(pi
        // - 5))`) multiplies that out, for seconds, to prove only identities between constants
        let (n, unit) =
            if !m.is_empty() && a.is_integer() && a.numer().to_u32().is_some_and(|n| n <= MAX_MULTIPLE_ANGLE)
            {
                (a.numer().to_u32().unwrap_or(1), BigRational::one())
            } else {
                (1, a)
            };
        let arg = NormalForm::from_poly(Poly::monomial(m.clone(), Q::from_big(unit)));
        let (sf, cf) = if hyper { (Func::Sinh, Func::Cosh) } else { (Func::Sin, Func::Cos) };
        let s1 = self.kernel_call(sf, std::slice::from_ref(&arg));
        let c1 = self.kernel_call(cf, std::slice::from_ref(&arg));
        // multiple angles by repeated addition
        let (mut s, mut co) = (s1.clone(), c1.clone());
        for _ in 1..n {
            let sa = self.mul(&s, &c1);
            let sb = self.mul(&co, &s1);
            let ca = self.mul(&co, &c1);
            let cb = self.mul(&s, &s1);
            s = self.add(&sa, &sb);
            co = if hyper { self.add(&ca, &cb) } else { self.sub(&ca, &cb) };
        }
        if negative {
            s = self.neg(&s);
        }
        (s, co)
    }

    fn exp(&mut self, u: &NormalForm) -> NormalForm {
        if u.den.as_constant().is_none() {
            return self.kernel_call(Func::Exp, std::slice::from_ref(u));
        }
        let mut acc = NormalForm::q(Q::one());
        for (m, c) in &u.num.terms {
            let c = &c.to_big();
            // exp(c*log(x)) = x^c
            if m.len() == 1
                && m[0].1 == 1
                && let Kind::Call(Func::Log, a) = m[0].0.kind()
            {
                let x = Expr::pow(a[0].clone(), Expr::num(c.clone()));
                let part = self.normalize(&x);
                acc = self.mul(&acc, &part);
                continue;
            }
            let part = if c.is_integer()
                && c.numer().to_i32().is_some_and(|n| n.unsigned_abs() <= MAX_EXPAND_POWER)
            {
                let arg = NormalForm::from_poly(Poly::monomial(m.clone(), Q::one()));
                let k = self.kernel_call(Func::Exp, &[arg]);
                self.powi(&k, c.numer().to_i32().unwrap_or(1))
            } else {
                let arg = NormalForm::from_poly(Poly::monomial(m.clone(), Q::from_big(c.abs())));
                let k = self.kernel_call(Func::Exp, &[arg]);
                if c.is_negative() { self.powi(&k, -1) } else { k }
            };
            acc = self.mul(&acc, &part);
        }
        acc
    }

    fn log(&mut self, u: &NormalForm) -> NormalForm {
        if let Some((k, c)) = single_kernel(u) {
            // log(exp(v)^c) = c*v
            if let Kind::Call(Func::Exp, a) = k.kind()
                && c.is_one()
            {
                let v = self.normalize(&a[0]);
                return v;
            }
        }
        if u.den.as_constant().is_some() && u.num.len() == 1 {
            let (m, c) = u.num.terms.iter().next().expect("one term");
            let all_positive = !c.is_negative()
                && !c.is_zero()
                && m.iter().all(|(k, _)| self.assumptions.proves_positive(k));
            if all_positive && !m.is_empty() {
                // log of a product of positive factors is the sum of the logs
                let mut acc = if c.is_one() {
                    NormalForm::q(Q::zero())
                } else {
                    self.kernel_call(Func::Log, &[NormalForm::q(c.clone())])
                };
                for (k, e) in m {
                    let kn = NormalForm::from_poly(Poly::kernel(k.clone()));
                    let lk = self.log_kernel(&kn);
                    let term = self.mul(&lk, &NormalForm::constant(BigRational::from_integer((*e).into())));
                    acc = self.add(&acc, &term);
                }
                return acc;
            }
        }
        self.kernel_call(Func::Log, std::slice::from_ref(u))
    }

    fn log_kernel(&mut self, k: &NormalForm) -> NormalForm {
        if let Some((ke, _)) = single_kernel(k)
            && let Kind::Call(Func::Exp, a) = ke.kind()
        {
            return self.normalize(&a[0]);
        }
        self.kernel_call(Func::Log, std::slice::from_ref(k))
    }

    fn abs(&mut self, u: &NormalForm) -> NormalForm {
        let e = u.to_expr();
        if self.assumptions.proves_nonnegative(&e) {
            return u.clone();
        }
        if self.assumptions.proves_negative(&e) {
            return self.neg(u);
        }
        if u.den.as_constant().is_some() && u.num.len() == 1 {
            // abs is multiplicative: |c * k1^e1 * …| = |c| * |k1|^e1 * …
            let (m, c) = u.num.terms.iter().next().expect("one term");
            let mut acc = NormalForm::q(c.abs());
            for (k, ex) in m {
                let kn = NormalForm::from_poly(Poly::kernel(k.clone()));
                let part = if ex % 2 == 0 || self.assumptions.proves_positive(k) {
                    self.powi(&kn, *ex)
                } else {
                    let ak = self.kernel_call(Func::Abs, &[kn]);
                    self.powi(&ak, *ex)
                };
                acc = self.mul(&acc, &part);
            }
            return acc;
        }
        let u = if leading_negative(u) { self.neg(u) } else { u.clone() };
        self.kernel_call(Func::Abs, &[u])
    }

    fn sign(&mut self, u: &NormalForm) -> NormalForm {
        let e = u.to_expr();
        if self.assumptions.proves_positive(&e) {
            return NormalForm::q(Q::one());
        }
        if self.assumptions.proves_negative(&e) {
            return NormalForm::q(Q::int(-1));
        }
        if leading_negative(u) {
            let n = self.neg(u);
            let k = self.kernel_call(Func::Sign, &[n]);
            return self.neg(&k);
        }
        self.kernel_call(Func::Sign, std::slice::from_ref(u))
    }
}

/// `q * m` when `q` is settled and `m` a monomial of free kernels with coefficient one that
/// leaves the numerator `canonical` divides by (shifted to nonnegative exponents) unchanged:
/// then `canonical(q.num * m, q.den)` repeats the tests of `q`'s last round on the same
/// polynomials and returns `q.num * m` over `q.den`. `None` when that does not hold.
///
/// The shift is the negative part of the free content (the smallest exponent of each free
/// kernel over the terms, zero where a term lacks it), which `m` moves by its exponents: the
/// shifted numerator is unchanged when, for each kernel `k^e` of `m` with content `c`,
/// `max(c + e, 0) = max(c, 0)`.
fn times_unit_monomial(q: &NormalForm, m: &NormalForm) -> Option<NormalForm> {
    if !q.settled || !m.den.is_one() || m.num.len() != 1 {
        return None;
    }
    let (mono, c) = m.num.terms.iter().next()?;
    if !c.is_one() || mono.is_empty() || mono.iter().any(|(k, _)| has_relation(k)) {
        return None;
    }
    for (k, e) in mono {
        let low = q
            .num
            .terms
            .keys()
            .map(|t| t.iter().find(|(kt, _)| kt == k).map_or(0, |(_, x)| *x))
            .min()
            .unwrap_or(0);
        if (low + e).max(0) != low.max(0) {
            return None;
        }
    }
    Some(NormalForm { num: q.num.mul_mono(mono, c), den: q.den.clone(), settled: true })
}

/// Whether multiplying out any of the pairs would make more than [`MAX_PRODUCTS`] term
/// products: beyond that the result stays an opaque kernel (sound, only less reduced), so that
/// adversarial input such as `((1 + x + y + z)^4)^4 * …` cannot take minutes.
fn too_big(pairs: &[(&Poly, &Poly)]) -> bool {
    pairs.iter().any(|(a, b)| a.len().saturating_mul(b.len()) > MAX_PRODUCTS)
}

/// An expression kept whole as a kernel of the normal form.
fn opaque(e: Expr) -> NormalForm {
    match e.kind() {
        Kind::Num(n) => NormalForm::q(Q::from(n)),
        _ => NormalForm::from_poly(Poly::kernel(e)),
    }
}

/// `Some((k, c))` when the normal form is `k^c` for one kernel `k`, coefficient one.
fn single_kernel(n: &NormalForm) -> Option<(Expr, BigRational)> {
    if n.den.as_constant().is_none() || n.num.len() != 1 {
        return None;
    }
    let (m, c) = n.num.terms.iter().next()?;
    if !c.is_one() || m.len() != 1 {
        return None;
    }
    Some((m[0].0.clone(), BigRational::from_integer(m[0].1.into())))
}

fn leading_negative(n: &NormalForm) -> bool {
    n.num.leading().is_some_and(|(_, c)| c.is_negative())
}

/// `n = outside^q * inside` with `outside` as large as trial division by small primes finds.
fn split_perfect_power(n: &BigInt, q: u32) -> (BigInt, BigInt) {
    let mut outside = BigInt::one();
    let mut inside = n.clone();
    let mut p = 2u32;
    while p < 1000 {
        let pq = num_traits::pow::Pow::pow(BigInt::from(p), q);
        if pq > inside {
            break;
        }
        while (&inside % &pq).is_zero() {
            inside /= &pq;
            outside *= p;
        }
        p += if p == 2 { 1 } else { 2 };
    }
    let r = inside.nth_root(q);
    if num_traits::pow::Pow::pow(&r, q) == inside {
        outside *= r;
        inside = BigInt::one();
    }
    (outside, inside)
}

// ----- polynomial gcd ------------------------------------------------------------------------
//
// The heuristic gcd (GCDHEU, Char, Geddes and Gonnet 1989) in the free ring, kernels as
// independent variables: the polynomials are made primitive over the integers, the variables
// that both contain are replaced one after the other by integers xi (twice the smaller
// coefficient bound plus two), the gcd g of the two images is taken, and the gcd is read back
// from g by symmetric xi-adic expansion, variable by variable. The candidate is only ever
// used once it divides both polynomials exactly, so a failed heuristic costs reduction,
// never soundness. Before that, the common case of coprime polynomials is recognised cheaply
// by univariate gcds of images modulo a prime (`certainly_coprime`), and a gcd whose
// evaluation would be too large is not started (`images_fit`). Everything is bounded and
// deterministic: beyond the limits below the quotient simply stays uncancelled.

/// Terms of either polynomial above which no gcd is attempted.
const GCD_MAX_TERMS: usize = 1_000;
/// Bits of an integer of the evaluation (each evaluated variable multiplies the size of the
/// images by its degree plus one: this bounds the number and degrees of shared variables).
const GCD_MAX_BITS: u64 = 8_192;
/// Evaluation points tried, each `73794/27011` times the last (the constant of the literature,
/// chosen to avoid the resonance of integer ratios), before giving up.
const GCD_ATTEMPTS: u32 = 6;
/// Term operations (quotient terms times divisor terms) of one verifying division.
const GCD_MAX_DIV_WORK: usize = 100_000;
/// Rounds of cancellation (or rationalisation) in one canonical call: each cancels a factor
/// of the denominator or takes a root out of it, so the bound is only a guard.
const MAX_CANCEL_DEPTH: u32 = 16;

/// An integer polynomial over numbered variables: exponent vectors (all of one length) to
/// nonzero coefficients. The key order is lexicographic, a monomial order, so the leading
/// term is the last.
type ZPoly = BTreeMap<Vec<u32>, BigInt>;

/// The terms of a polynomial as exponent vectors over numbered variables, stored flat, with
/// its monomial content divided out.
struct Rows<'p> {
    n: usize,
    /// `exps[t*n + i]`: the exponent of variable `i` in term `t`, less the content.
    exps: Vec<u32>,
    coefs: Vec<&'p Q>,
    /// The monomial content (smallest exponent of each variable).
    low: Vec<u32>,
    /// The degree in each variable (after the content).
    degree: Vec<u32>,
}

impl<'p> Rows<'p> {
    /// The terms of `p` over `vars` (sorted). `None` when a term has a negative exponent.
    fn new(p: &'p Poly, vars: &[&Expr]) -> Option<Rows<'p>> {
        let n = vars.len();
        let mut exps = vec![0u32; n * p.len()];
        let mut coefs = Vec::with_capacity(p.len());
        for (t, (m, c)) in p.terms.iter().enumerate() {
            // both sorted: walk the variables along the monomial
            let row = &mut exps[t * n..(t + 1) * n];
            let mut i = 0;
            for (k, x) in m {
                while vars[i] != k {
                    i += 1;
                }
                row[i] = u32::try_from(*x).ok()?;
            }
            coefs.push(c);
        }
        let mut low = vec![u32::MAX; n];
        let mut degree = vec![0u32; n];
        for row in exps.chunks(n.max(1)) {
            for i in 0..n {
                low[i] = low[i].min(row[i]);
                degree[i] = degree[i].max(row[i]);
            }
        }
        for row in exps.chunks_mut(n.max(1)) {
            for i in 0..n {
                row[i] -= low[i];
            }
        }
        for i in 0..n {
            degree[i] -= low[i];
        }
        Some(Rows { n, exps, coefs, low, degree })
    }

    fn row(&self, t: usize) -> &[u32] {
        &self.exps[t * self.n..(t + 1) * self.n]
    }

    /// `c * z` with `c` a positive rational and `z` primitive with integer coefficients.
    fn to_zpoly(&self) -> (BigRational, ZPoly) {
        let mut num = BigInt::zero();
        let mut den = BigInt::one();
        let big: Vec<BigRational> = self.coefs.iter().map(|c| c.to_big()).collect();
        for c in &big {
            num = num.gcd(c.numer());
            den = den.lcm(c.denom());
        }
        let z = big
            .into_iter()
            .enumerate()
            .map(|(t, c)| (self.row(t).to_vec(), c.numer() * (&den / c.denom()) / &num))
            .collect();
        (BigRational::new(num, den), z)
    }
}

/// The prime of the modular coprimality test.
const MOD_P: u64 = 2_147_483_647;

fn mod_mul(a: u64, b: u64) -> u64 {
    a * b % MOD_P
}

/// The inverse of a nonzero residue (extended Euclid).
fn mod_inv(a: u64) -> u64 {
    let (mut r0, mut r1) = (MOD_P as i64, a as i64);
    let (mut t0, mut t1) = (0i64, 1i64);
    while r1 != 0 {
        let q = r0 / r1;
        (r0, r1) = (r1, r0 - q * r1);
        (t0, t1) = (t1, t0 - q * t1);
    }
    t0.rem_euclid(MOD_P as i64) as u64
}

/// A coefficient modulo [`MOD_P`], `None` when its denominator is a multiple of it.
fn mod_q(c: &Q) -> Option<u64> {
    let (n, d) = match c {
        Q::Small(n, d) => (n.rem_euclid(MOD_P as i64) as u64, d.rem_euclid(MOD_P as i64) as u64),
        Q::Big(b) => {
            let p = BigInt::from(MOD_P);
            (b.numer().mod_floor(&p).to_u64()?, b.denom().mod_floor(&p).to_u64()?)
        }
    };
    match d {
        0 => None,
        1 => Some(n),
        _ => Some(mod_mul(n, mod_inv(d))),
    }
}

/// The degree of the gcd of two univariate polynomials modulo [`MOD_P`], not both zero
/// (coefficients from the constant term up; both vectors are used as scratch).
fn mod_gcd_degree(a: &mut Vec<u64>, b: &mut Vec<u64>) -> usize {
    let trim = |v: &mut Vec<u64>| {
        while v.last() == Some(&0) {
            v.pop();
        }
    };
    trim(a);
    trim(b);
    if a.len() < b.len() {
        std::mem::swap(a, b);
    }
    while !b.is_empty() {
        // a mod b
        let inv = mod_inv(*b.last().expect("nonempty"));
        while a.len() >= b.len() {
            let f = mod_mul(*a.last().expect("nonempty"), inv);
            let shift = a.len() - b.len();
            for (i, c) in b.iter().enumerate() {
                a[shift + i] = (a[shift + i] + MOD_P - mod_mul(f, *c)) % MOD_P;
            }
            trim(a);
        }
        std::mem::swap(a, b);
    }
    a.len().saturating_sub(1)
}

/// Whether the polynomials (without their monomial contents) are certainly coprime: for each
/// shared variable `x`, the other variables are set to fixed residues modulo a prime; when the
/// leading coefficient of `a` or `b` in `x` stays nonzero, a common factor of positive degree
/// in `x` would survive as a common factor of the univariate images, so a constant gcd of the
/// images rules it out. `false` means "not known" (the images share a factor or the leading
/// coefficients vanish), never a wrong "coprime".
fn certainly_coprime(a: &Rows, b: &Rows, shared: &[usize]) -> bool {
    let n = a.n;
    // fixed residues, distinct per variable (a deterministic sequence), and their powers up to
    // the largest degree
    let top = a.degree.iter().chain(&b.degree).copied().max().unwrap_or(0) as usize + 1;
    let mut powers = vec![1u64; n * top];
    for i in 0..n {
        let r = 1 + (i as u64).wrapping_mul(0x9E37_79B9).wrapping_add(12_345) % (MOD_P - 1);
        for d in 1..top {
            powers[i * top + d] = mod_mul(powers[i * top + d - 1], r);
        }
    }
    let (Some(ca), Some(cb)) = (
        a.coefs.iter().map(|c| mod_q(c)).collect::<Option<Vec<u64>>>(),
        b.coefs.iter().map(|c| mod_q(c)).collect::<Option<Vec<u64>>>(),
    ) else {
        return false;
    };
    // the univariate image in variable `i`: the other variables at their residues
    let image = |p: &Rows, coef: &[u64], i: usize, u: &mut Vec<u64>| {
        u.clear();
        u.resize(p.degree[i] as usize + 1, 0);
        for (t, c) in coef.iter().enumerate() {
            let row = p.row(t);
            let mut v = *c;
            for (j, x) in row.iter().enumerate() {
                if j != i && *x > 0 {
                    v = mod_mul(v, powers[j * top + *x as usize]);
                }
            }
            let d = row[i] as usize;
            u[d] = (u[d] + v) % MOD_P;
        }
    };
    let (mut ua, mut ub) = (Vec::new(), Vec::new());
    shared.iter().all(|&i| {
        image(a, &ca, i, &mut ua);
        image(b, &cb, i, &mut ub);
        let leading = ua.last().is_some_and(|c| *c != 0) || ub.last().is_some_and(|c| *c != 0);
        leading && mod_gcd_degree(&mut ua, &mut ub) == 0
    })
}

/// Whether the evaluation of the heuristic gcd can stay within [`GCD_MAX_BITS`], estimated from
/// the degrees and coefficient sizes alone, before any work.
fn images_fit(a: &Rows, b: &Rows, shared: &[usize]) -> bool {
    let bits = |p: &Rows| {
        p.coefs
            .iter()
            .map(|c| match c {
                Q::Small(n, d) => u64::from(64 - n.unsigned_abs().leading_zeros() + 64 - d.leading_zeros()),
                Q::Big(r) => r.numer().bits() + r.denom().bits(),
            })
            .max()
            .unwrap_or(0)
    };
    // the sizes of the two images, variable after variable, as in `zgcd_cofactors`
    let (mut na, mut nb) = (bits(a), bits(b));
    for &i in shared {
        let xi = na.min(nb) + 2;
        na = na.saturating_add(xi.saturating_mul(u64::from(a.degree[i])));
        nb = nb.saturating_add(xi.saturating_mul(u64::from(b.degree[i])));
        if na.max(nb) > GCD_MAX_BITS {
            return false;
        }
    }
    true
}

/// `c * x^m * z` as a polynomial in the kernels `vars`.
fn from_zpoly(c: &BigRational, m: &[u32], z: &ZPoly, vars: &[&Expr]) -> Poly {
    let mut terms = Vec::with_capacity(z.len());
    for (e, v) in z {
        let mono: Mono = vars
            .iter()
            .zip(e.iter().zip(m))
            .filter_map(|(k, (a, b))| {
                let x = a + b;
                (x != 0).then(|| ((*k).clone(), i32::try_from(x).unwrap_or(i32::MAX)))
            })
            .collect();
        terms.push((mono, Q::from_big(c * BigRational::from_integer(v.clone()))));
    }
    Poly { terms: Terms::from_sum(terms) }
}

fn zdegree(z: &ZPoly, i: usize) -> u32 {
    z.keys().map(|e| e[i]).max().unwrap_or(0)
}

/// The largest absolute value of a coefficient.
fn znorm(z: &ZPoly) -> BigInt {
    z.values().map(|c| c.abs()).max().unwrap_or_default()
}

/// The gcd of the coefficients (positive).
fn zcontent(z: &ZPoly) -> BigInt {
    z.values().fold(BigInt::zero(), |g, c| g.gcd(c))
}

/// `z` with variable `i` replaced by the integer whose powers are `pows`.
fn zeval(z: &ZPoly, i: usize, pows: &[BigInt]) -> ZPoly {
    let mut out = ZPoly::new();
    for (e, c) in z {
        let mut k = e.clone();
        let d = std::mem::take(&mut k[i]) as usize;
        let v = c * &pows[d];
        match out.entry(k) {
            std::collections::btree_map::Entry::Vacant(slot) => {
                slot.insert(v);
            }
            std::collections::btree_map::Entry::Occupied(mut slot) => {
                *slot.get_mut() += v;
                if slot.get().is_zero() {
                    slot.remove();
                }
            }
        }
    }
    out
}

/// `z` divided by its content, with a positive leading coefficient.
fn zprimitive(mut z: ZPoly) -> ZPoly {
    let g = zcontent(&z);
    let negative = z.values().next_back().is_some_and(|c| c.is_negative());
    let g = if negative { -g } else { g };
    if !g.is_one() {
        z.values_mut().for_each(|c| *c = &*c / &g);
    }
    z
}

/// The exact quotient `a/g`, or `None` when `g` does not divide `a` (or the division would
/// exceed the limits).
fn zdiv(a: &ZPoly, g: &ZPoly) -> Option<ZPoly> {
    let (gm, gc) = g.iter().next_back()?;
    let mut r = a.clone();
    let mut q = ZPoly::new();
    while let Some((rm, rc)) = r.iter().next_back() {
        if (q.len() + 1) * g.len() > GCD_MAX_DIV_WORK || rm.iter().zip(gm).any(|(x, y)| x < y) {
            return None;
        }
        let (qc, rem) = rc.div_rem(gc);
        if !rem.is_zero() || qc.bits() > 2 * GCD_MAX_BITS {
            return None;
        }
        let tm: Vec<u32> = rm.iter().zip(gm).map(|(x, y)| x - y).collect();
        for (m, c) in g {
            let k: Vec<u32> = m.iter().zip(&tm).map(|(x, y)| x + y).collect();
            let v = &qc * c;
            match r.entry(k) {
                std::collections::btree_map::Entry::Vacant(slot) => {
                    slot.insert(-v);
                }
                std::collections::btree_map::Entry::Occupied(mut slot) => {
                    *slot.get_mut() -= v;
                    if slot.get().is_zero() {
                        slot.remove();
                    }
                }
            }
        }
        q.insert(tm, qc);
    }
    Some(q)
}

/// The polynomial whose value at `xis` (for the variables `shared`, in order) is `gamma`, read
/// by symmetric `xi`-adic expansion from the last variable to the first; `None` when a
/// degree would exceed `bound`.
fn zreconstruct(gamma: BigInt, n: usize, shared: &[usize], xis: &[BigInt], bound: &[u32]) -> Option<ZPoly> {
    let mut g = ZPoly::new();
    g.insert(vec![0; n], gamma);
    for (&i, xi) in shared.iter().zip(xis).rev() {
        let half: BigInt = xi >> 1u32;
        let mut out = ZPoly::new();
        for (e, mut c) in g {
            let mut k = 0u32;
            while !c.is_zero() {
                if k > bound[i] {
                    return None;
                }
                let mut d = c.mod_floor(xi);
                if d > half {
                    d -= xi;
                }
                c = (c - &d) / xi;
                if !d.is_zero() {
                    let mut key = e.clone();
                    key[i] = k;
                    out.insert(key, d);
                }
                k += 1;
            }
        }
        g = out;
    }
    Some(g)
}

/// The cofactors `(a/g, b/g)` of a non-constant gcd `g` of the primitive polynomials `a` and
/// `b` (free of monomial content) in `n` variables; `None` when they are coprime or the
/// heuristic fails within the limits.
fn zgcd_cofactors(a: &ZPoly, b: &ZPoly, n: usize) -> Option<(ZPoly, ZPoly)> {
    let bound: Vec<u32> = (0..n).map(|i| zdegree(a, i).min(zdegree(b, i))).collect();
    // a common factor lives in the shared variables; after they are evaluated, the images are
    // polynomials in disjoint variables, whose gcd is the gcd of their contents
    let shared: Vec<usize> = (0..n).filter(|&i| bound[i] > 0).collect();
    if shared.is_empty() {
        return None;
    }
    let (mut grow_num, mut grow_den) = (BigInt::one(), BigInt::one());
    'attempt: for _ in 0..GCD_ATTEMPTS {
        let (mut ea, mut eb) = (a.clone(), b.clone());
        let mut xis = Vec::with_capacity(shared.len());
        for &i in &shared {
            let (na, nb) = (znorm(&ea), znorm(&eb));
            let xi: BigInt = (BigInt::from(2) * (&na).min(&nb) + 2) * &grow_num / &grow_den;
            // the images are below norm * terms * xi^degree
            let degree = u64::from(zdegree(&ea, i).max(zdegree(&eb, i)));
            let bits = na.bits().max(nb.bits()) + xi.bits() * degree + 64;
            if bits > GCD_MAX_BITS {
                return None;
            }
            let mut pows = Vec::with_capacity(degree as usize + 1);
            pows.push(BigInt::one());
            for d in 0..degree as usize {
                pows.push(&pows[d] * &xi);
            }
            ea = zeval(&ea, i, &pows);
            eb = zeval(&eb, i, &pows);
            xis.push(xi);
            if ea.is_empty() || eb.is_empty() {
                // xi is a root (impossible above the coefficient bound; stay safe)
                grow_num *= 73794;
                grow_den *= 27011;
                continue 'attempt;
            }
        }
        let gamma = zcontent(&ea).gcd(&zcontent(&eb));
        if let Some(g) = zreconstruct(gamma, n, &shared, &xis, &bound) {
            let g = zprimitive(g);
            if g.keys().all(|e| e.iter().all(|x| *x == 0)) {
                return None; // coprime (a constant gcd)
            }
            if let Some(qa) = zdiv(a, &g)
                && let Some(qb) = zdiv(b, &g)
            {
                return Some((qa, qb));
            }
        }
        grow_num *= 73794;
        grow_den *= 27011;
    }
    None
}

/// `Some((a/g, b/g))` for a non-constant common factor `g` of `a` and `b`, polynomials with
/// nonnegative exponents, in the free ring (kernels as independent variables): the monomial
/// gcd times the heuristic gcd of the rest, always verified by exact division. `None` when
/// they are coprime or no factor is found within the limits.
fn cancel_common_factor(a: &Poly, b: &Poly) -> Option<(Poly, Poly)> {
    if a.len() > GCD_MAX_TERMS || b.len() > GCD_MAX_TERMS || a.is_zero() || b.is_zero() {
        return None;
    }
    // with a single term, the common factor is a monomial: a kernel of that term in every
    // term of the other polynomial
    for (one, other) in [(a, b), (b, a)] {
        if one.len() == 1 {
            let (m, _) = one.terms.iter().next().expect("one term");
            let everywhere = |k: &Expr| other.terms.keys().all(|t| t.iter().any(|(kt, _)| kt == k));
            if !m.iter().any(|(k, _)| everywhere(k)) {
                return None;
            }
        }
    }
    // the kernels, sorted (few distinct ones: equality is cheap, comparison less so)
    let mut seen: crate::hash::FxHashSet<&Expr> = Default::default();
    let mut vars: Vec<&Expr> = Vec::new();
    for (k, _) in a.terms.keys().chain(b.terms.keys()).flatten() {
        if seen.insert(k) {
            vars.push(k);
        }
    }
    vars.sort();
    let n = vars.len();
    let ra = Rows::new(a, &vars)?;
    let rb = Rows::new(b, &vars)?;
    let lg: Vec<u32> = ra.low.iter().zip(&rb.low).map(|(x, y)| *x.min(y)).collect();
    let monomial = lg.iter().any(|x| *x != 0);
    // the variables of positive degree in both without their monomial contents (a single
    // term is a monomial: then only the monomial gcd is left to find)
    let shared: Vec<usize> = (0..n).filter(|&i| ra.degree[i] > 0 && rb.degree[i] > 0).collect();
    let maybe = !shared.is_empty() && images_fit(&ra, &rb, &shared) && !certainly_coprime(&ra, &rb, &shared);
    if !monomial && !maybe {
        return None;
    }
    let (ca, za) = ra.to_zpoly();
    let (cb, zb) = rb.to_zpoly();
    let found = if maybe { zgcd_cofactors(&za, &zb, n) } else { None };
    if !monomial && found.is_none() {
        return None;
    }
    let (qa, qb) = found.unwrap_or((za, zb));
    let ma: Vec<u32> = ra.low.iter().zip(&lg).map(|(x, y)| x - y).collect();
    let mb: Vec<u32> = rb.low.iter().zip(&lg).map(|(x, y)| x - y).collect();
    Some((from_zpoly(&ca, &ma, &qa, &vars), from_zpoly(&cb, &mb, &qb, &vars)))
}

impl Expr {
    /// An expression that is itself a kernel (helper for positivity tests on kernels).
    fn sym_or(k: Expr) -> Expr {
        k
    }

    /// The canonical normal form of the expression as an expression (expanded, collected,
    /// reduced; see the module documentation).
    pub fn normal(&self, assumptions: &Assumptions) -> Expr {
        Normalizer::new(assumptions).normal_expr(self)
    }

    /// Whether `self` and `other` are provably equal wherever both are defined.
    pub fn equivalent(&self, other: &Expr, assumptions: &Assumptions) -> bool {
        Normalizer::new(assumptions).equivalent(self, other)
    }

    /// Whether `self` is 0 for every real value of its symbols: its normal form is 0. A value
    /// at one point that its rounding-error bound tells from zero settles "no" first (the
    /// normal form of the norm of a long difference costs as much as a derivation).
    pub fn is_identically_zero(&self) -> bool {
        if self.is_zero() {
            return true;
        }
        // symbols at fixed values in [1, 2), by their name and order (deterministic)
        let point = |s: Symbol| {
            let h = s.name().bytes().fold(u64::from(s.order()) + 0x9e37, |h, b| {
                (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
            });
            Some(1.0 + (h % 1024) as f64 / 1024.0)
        };
        if let Ok((v, err)) = self.eval_with_error(&point)
            && v.abs() > err
        {
            return false;
        }
        Normalizer::new(&Assumptions::real()).normalize(self).is_zero()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The numerator of the normal form of a polynomial written as text.
    fn poly(src: &str) -> Poly {
        let real = Assumptions::real();
        let n = Normalizer::new(&real).normalize(&crate::parse(src).expect("parses"));
        assert!(n.den.is_one(), "{src} is a polynomial");
        n.num
    }

    fn mul(a: &Poly, b: &Poly) -> Poly {
        a.mul_raw(b)
    }

    /// The common factor `a/a'` found by [`cancel_common_factor`] (one when none is).
    fn common_factor(a: &Poly, b: &Poly) -> Poly {
        match cancel_common_factor(a, b) {
            None => Poly::one(),
            Some((qa, qb)) => {
                let g = a.exact_div(&qa).expect("the cofactor divides");
                assert_eq!(mul(&g, &qa), *a);
                assert_eq!(mul(&g, &qb), *b, "one factor for both");
                g
            }
        }
    }

    /// `g` divides the found common factor of `a*g` and `b*g`.
    fn check_multiple(a: &str, b: &str, g: &str) {
        let (a, b, g) = (poly(a), poly(b), poly(g));
        let found = common_factor(&mul(&a, &g), &mul(&b, &g));
        assert!(
            found.exact_div(&g).is_some(),
            "gcd {:?} is not a multiple of {}",
            found.to_expr().to_string(),
            g.to_expr()
        );
    }

    #[test]
    fn gcd_of_products_is_a_multiple_of_the_common_factor() {
        check_multiple("x + 1", "x - 1", "x + 2");
        check_multiple("x^2 + 1", "x + 3", "x^3 - 2*x + 5");
        check_multiple("x + y", "x - y", "x*y + 1");
        check_multiple("c^2 - v^2", "1", "c^2 - v^2");
        check_multiple("1 + c^2*r^2", "r", "1 + c^2*r^2");
        check_multiple("3*a^2 - b + 7", "a*b - 2", "(a + b + c)^2");
        check_multiple("z^3 - x", "y^2 + z", "x*y*z - 5*x + 1/3");
        check_multiple("(x + y)^3", "(x + y)^2*(x - y)", "1");
        check_multiple("sin(x) + y", "sin(x) - y", "sin(x)^2 + 2*sin(x)*y + 7");
        check_multiple("sqrt(y) + 1", "sqrt(y)*x + 2", "x + sqrt(y)");
        check_multiple("cos(x)*m + 1", "2", "cos(x) + sin(x)");
        // large coefficients: the first evaluation point is too small
        check_multiple("1234567*x^3 - 999999*y", "x*y - 424242", "987654321*x^2 + 123456789*y + 1");
        check_multiple("x^4 + x^3 + x^2 + x + 1", "x - 1", "x^4 - x^3 + x^2 - x + 1");
    }

    #[test]
    fn gcd_of_random_products() {
        // products of small random polynomials in three variables (a fixed linear congruential
        // sequence, so that the test is deterministic)
        let mut state: u64 = 20261213;
        let mut next = |m: u64| {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 33) % m
        };
        let vars = ["x", "y", "z"];
        let random_poly = |next: &mut dyn FnMut(u64) -> u64| {
            let terms = 1 + next(4);
            let mut s = String::from("0");
            for _ in 0..terms {
                let c = next(11) as i64 - 5;
                s.push_str(&format!(" + ({c})"));
                for v in vars {
                    s.push_str(&format!("*{v}^{}", next(3)));
                }
            }
            s.push_str(&format!(" + {}", 1 + next(3)));
            s
        };
        for _ in 0..60 {
            let a = random_poly(&mut next);
            let b = random_poly(&mut next);
            let g = random_poly(&mut next);
            check_multiple(&a, &b, &g);
        }
    }

    #[test]
    fn modular_arithmetic() {
        for a in [1, 2, 3, 12_345, MOD_P - 1, MOD_P / 2] {
            assert_eq!(mod_mul(a, mod_inv(a)), 1, "{a}");
        }
        assert_eq!(mod_q(&Q::Small(-1, 2)), Some(mod_mul(MOD_P - 1, mod_inv(2))));
        assert_eq!(mod_q(&Q::Small(1, MOD_P as i64)), None);
        // (x - 1)(x + 2) and (x - 1)(x - 3): a common factor of degree one
        let m = |c: i64| c.rem_euclid(MOD_P as i64) as u64;
        assert_eq!(mod_gcd_degree(&mut vec![m(-2), 1, 1], &mut vec![3, m(-4), 1]), 1);
        assert_eq!(mod_gcd_degree(&mut vec![m(-2), 1, 1], &mut vec![3, 2, 1]), 0);
    }

    /// Random small polynomials in `x`, `y`, `sin(z)` (a fixed linear congruential sequence,
    /// so that the test is deterministic).
    struct Random(u64);

    impl Random {
        fn next(&mut self, m: u64) -> u64 {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (self.0 >> 33) % m
        }

        fn poly(&mut self) -> String {
            self.poly_in("x", "y", "sin(z)")
        }

        fn poly_in(&mut self, x: &str, y: &str, z: &str) -> String {
            let mut s = format!("{}", 1 + self.next(3));
            for _ in 0..1 + self.next(3) {
                let c = self.next(9) as i64 - 4;
                s.push_str(&format!(
                    " + ({c})*{x}^{}*{y}^{}*{z}^{}",
                    self.next(3),
                    self.next(2),
                    self.next(3)
                ));
            }
            s
        }
    }

    #[test]
    fn normal_form_of_random_quotients_with_a_common_factor() {
        let real = Assumptions::real();
        let mut rng = Random(7);
        for _ in 0..200 {
            let (p, q, g) = (rng.poly(), rng.poly(), rng.poly());
            if [&q, &g].iter().any(|e| crate::parse(e).expect("parses").normal(&real).is_zero()) {
                continue;
            }
            let reduced = crate::parse(&format!("({p})/({q})")).expect("parses");
            let with_factor = crate::parse(&format!("(({p})*({g}))/(({q})*({g}))")).expect("parses");
            let n = Normalizer::new(&real).normalize(&with_factor);
            assert!(
                with_factor.equivalent(&reduced, &real),
                "({p})*({g}) / ({q})*({g}): {} vs {}",
                with_factor.normal(&real),
                reduced.normal(&real)
            );
            assert_eq!(n, Normalizer::new(&real).normalize(&reduced), "({p})*({g}) / ({q})*({g})");
            // the normal form of the normal form is itself
            assert_eq!(Normalizer::new(&real).normalize(&n.to_expr()), n);
        }
    }

    #[test]
    fn random_quotients_with_relations_stay_equivalent_and_fixed() {
        // with kernels that have relations, a factor may be hidden by the reduction (then it
        // stays), but whatever is cancelled keeps the value, and the result is a fixed point
        let real = Assumptions::real();
        let mut rng = Random(11);
        for _ in 0..150 {
            let [p, q, g] = [0; 3].map(|_| rng.poly_in("x", "sqrt(y)", "cos(z)"));
            if [&q, &g].iter().any(|e| crate::parse(e).expect("parses").normal(&real).is_zero()) {
                continue;
            }
            let reduced = crate::parse(&format!("({p})/({q})")).expect("parses");
            let with_factor = crate::parse(&format!("(({p})*({g}))/(({q})*({g}))")).expect("parses");
            assert!(with_factor.equivalent(&reduced, &real), "({p})*({g}) / ({q})*({g})");
            let n = Normalizer::new(&real).normalize(&with_factor);
            assert_eq!(Normalizer::new(&real).normalize(&n.to_expr()), n, "({p})*({g}) / ({q})*({g})");
        }
    }

    #[test]
    fn coprime_polynomials_have_no_common_factor() {
        for (a, b) in [
            ("x + 1", "x - 1"),
            ("x^2 + y^2", "x + y"),
            ("x*y - 1", "x - y"),
            ("c^4*r^4 + 2*c^2*r^2 + 1", "c^2*r^2 + 2"),
            ("sin(x) + 1", "sin(x) - 1"),
            ("x + 1", "y + 1"),
            ("2*x + 4", "3*x + 9"),
        ] {
            assert!(cancel_common_factor(&poly(a), &poly(b)).is_none(), "{a}, {b}");
        }
    }

    #[test]
    fn monomial_common_factor_of_kernels_with_relations() {
        // cos(x) has no negative powers, so it is not monomial content of a denominator
        let a = poly("cos(x)*z + cos(x)*w");
        let b = poly("cos(x)*abs(y) + cos(x)");
        let g = common_factor(&a, &b);
        assert_eq!(g.to_expr().to_string(), "cos(x)");
    }

    #[test]
    fn gcd_gives_up_within_limits() {
        // (1 + x1 + ... + x12)^2 and (1 + x1 + ... + x12)*(1 - x1): 12 shared variables
        let s: Vec<String> = (1..=12).map(|i| format!("x{i}")).collect();
        let sum = format!("1 + {}", s.join(" + "));
        let a = poly(&format!("({sum})^2"));
        let b = poly(&format!("({sum})*(1 - x1)"));
        let start = std::time::Instant::now();
        let _ = cancel_common_factor(&a, &b);
        assert!(start.elapsed().as_secs_f64() < 2.0, "bounded");
    }

    fn normal(src: &str) -> String {
        let real = Assumptions::real();
        crate::parse(src).expect("parses").normal(&real).to_string()
    }

    #[test]
    fn normal_form_cancels_common_factors() {
        let short = normal("((c^2 - v^2)^4*F0)/((c^2 - v^2)^2*sqrt(c^2 - v^2))");
        assert_eq!(short, normal("F0*(c^2 - v^2)*sqrt(c^2 - v^2)"));
        assert_eq!(normal("(1 + c^2*r^2)*r/(c^4*r^4 + 2*c^2*r^2 + 1)"), normal("r/(1 + c^2*r^2)"));
        assert_eq!(normal("(x^2 - y^2)/(x^2 + 2*x*y + y^2)"), normal("(x - y)/(x + y)"));
        // expanded, as the solve of the relativistic equation of motion leaves it
        let expanded = "(6*F0*c*x'^4/m0 + F0*((x'^8/c^3 + c^5)/m0 - 4*(x'^6/c + c^3*x'^2)/m0))\
                        /(sqrt(c^2 - x'^2)*(x'^4 - 2*c^2*x'^2 + c^4))";
        assert_eq!(normal(expanded), "F0*sqrt(c^2 - x'^2)/(c*m0) - F0*x'^2*sqrt(c^2 - x'^2)/(c^3*m0)");
        assert_eq!(normal(expanded), normal("F0*(c^2 - x'^2)^(3/2)/(c^3*m0)"));
        let bead =
            "(r^3*(c^2*omega^2 - c^4*r'^2 - c^3*g) + r*(omega^2 - c^2*r'^2 - c*g))/(c^4*r^4 + 2*c^2*r^2 + 1)";
        assert_eq!(normal(bead), normal("r*(omega^2 - c^2*r'^2 - c*g)/(c^2*r^2 + 1)"));
        assert_eq!(normal("(sin(x)^2 - 1/4)/(2*sin(x) + 1)"), normal("sin(x)/2 - 1/4"));
        assert_eq!(normal("(a*sqrt(y) + a*x)/(sqrt(y)*z + x*z + sqrt(y) + x)"), normal("a/(z + 1)"));
        // factors that need the relations are not found: b^2 - y = (b - sqrt(y))*(b + sqrt(y))
        // only with sqrt(y)^2 = y
        assert_eq!(normal("(a*b + a*sqrt(y))/(b^2 - y)"), "(a*b + a*sqrt(y))/(b^2 - y)");
    }

    #[test]
    fn cancelled_normal_form_is_a_fixed_point() {
        let real = Assumptions::real();
        for src in [
            "((c^2 - v^2)^4*F0)/((c^2 - v^2)^2*sqrt(c^2 - v^2))",
            "(1 + c^2*r^2)*r/(c^4*r^4 + 2*c^2*r^2 + 1)",
            "(x^3 - 1)/((x - 1)*sqrt(x^2 + x + 1))",
            "(a + sqrt(a^2 + 1))/(a^2 + 1 + a*sqrt(a^2 + 1))",
        ] {
            let once = crate::parse(src).expect("parses").normal(&real);
            let twice = once.normal(&real);
            assert_eq!(once, twice, "{src}");
        }
    }
}
