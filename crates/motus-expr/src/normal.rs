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
//! Known incompleteness (equal expressions that may get different normal forms): rational
//! multiples of one angle (`sin(x/2)` and `sin(x)` are independent kernels), products of
//! roots (`sqrt(x)*sqrt(y)` and `sqrt(x*y)` for real `x`, `y`), and common factors of
//! numerator and denominator that are not monomials (only exact division cancels).

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::cmp::Ordering;
use std::collections::BTreeMap;

use crate::hash::FxHashMap as HashMap;

use crate::coeff::Q;
use crate::{Assumptions, Expr, Func, Kind};

/// A monomial: kernels with nonzero exponents, sorted by kernel.
type Mono = Vec<(Expr, i32)>;

/// A (Laurent) polynomial in kernels with exact rational coefficients.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct Poly {
    terms: BTreeMap<Mono, Q>,
}

/// An expression in normal form: `num/den`, `den` with leading coefficient one and no
/// monomial factor in free kernels.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NormalForm {
    num: Poly,
    den: Poly,
}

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
            p.terms.insert(Vec::new(), c);
        }
        p
    }

    pub fn one() -> Poly {
        Poly::constant_q(Q::one())
    }

    fn monomial(m: Mono, c: Q) -> Poly {
        let mut p = Poly::zero();
        if !c.is_zero() {
            p.terms.insert(m, c);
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

    fn is_one(&self) -> bool {
        self.terms.len() == 1 && self.terms.get(&Vec::new()).is_some_and(Q::is_one)
    }

    fn add_term(&mut self, m: Mono, c: Q) {
        if c.is_zero() {
            return;
        }
        match self.terms.entry(m) {
            std::collections::btree_map::Entry::Vacant(v) => {
                v.insert(c);
            }
            std::collections::btree_map::Entry::Occupied(mut o) => {
                let sum = o.get().add(&c);
                *o.get_mut() = sum;
                if o.get().is_zero() {
                    o.remove();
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
        for (m, c) in &other.terms {
            self.add_term(m.clone(), c.clone());
        }
    }

    fn scale(&self, c: &Q) -> Poly {
        if c.is_zero() {
            return Poly::zero();
        }
        Poly { terms: self.terms.iter().map(|(m, d)| (m.clone(), d.mul(c))).collect() }
    }

    fn mul_mono(&self, m: &Mono, c: &Q) -> Poly {
        let mut out = Poly::zero();
        for (n, d) in &self.terms {
            out.add_term(mono_mul(n, m), d.mul(c));
        }
        out
    }

    /// Product without reduction by the relations.
    fn mul_raw(&self, other: &Poly) -> Poly {
        let mut out = Poly::zero();
        for (m, c) in &self.terms {
            for (n, d) in &other.terms {
                out.add_term(mono_mul(m, n), c.mul(d));
            }
        }
        out
    }

    /// The leading term under [`grlex`].
    fn leading(&self) -> Option<(&Mono, &Q)> {
        self.terms.iter().max_by(|a, b| grlex(a.0, b.0))
    }

    /// The monomial of the smallest exponent of each free kernel over all terms (zero where a
    /// term lacks the kernel): the factor that can move between numerator and denominator.
    fn free_content(&self) -> Mono {
        let mut low: BTreeMap<&Expr, i32> = BTreeMap::new();
        for m in self.terms.keys() {
            for (k, e) in m {
                if !has_relation(k) {
                    low.entry(k).and_modify(|l| *l = (*l).min(*e)).or_insert(*e);
                }
            }
        }
        let count = self.terms.len();
        low.into_iter()
            .filter_map(|(k, l)| {
                let everywhere =
                    self.terms.keys().filter(|m| m.iter().any(|(km, _)| km == k)).count() == count;
                let l = if everywhere { l } else { l.min(0) };
                (l != 0).then(|| (k.clone(), l))
            })
            .collect()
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
            r = r.add(&d.mul_mono(&tm, &tc.neg()));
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
                    let mut factors = Vec::with_capacity(m.len() + 1);
                    factors.push(Expr::num(c.to_big()));
                    for (k, e) in m {
                        factors.push(Expr::powi(k.clone(), i64::from(*e)));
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
        NormalForm { num: Poly::constant_q(c), den: Poly::one() }
    }

    fn from_poly(p: Poly) -> NormalForm {
        NormalForm { num: p, den: Poly::one() }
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

    /// The expression `num/den`.
    pub fn to_expr(&self) -> Expr {
        let num = self.num.to_expr();
        if self.den.is_one() { num } else { Expr::div(num, self.den.to_expr()) }
    }
}

/// Brings expressions to normal form, remembering what it has seen (expressions are DAGs).
pub struct Normalizer<'a> {
    assumptions: &'a Assumptions,
    memo: HashMap<Expr, NormalForm>,
    relations: HashMap<Expr, Option<(i32, Poly)>>,
}

impl<'a> Normalizer<'a> {
    pub fn new(assumptions: &'a Assumptions) -> Normalizer<'a> {
        Normalizer { assumptions, memo: HashMap::default(), relations: HashMap::default() }
    }

    /// The normal form of `e`.
    pub fn normalize(&mut self, e: &Expr) -> NormalForm {
        if let Some(n) = self.memo.get(e) {
            return n.clone();
        }
        let n = self.compute(e);
        self.memo.insert(e.clone(), n.clone());
        n
    }

    /// The canonical expression of `e`.
    pub fn normal_expr(&mut self, e: &Expr) -> Expr {
        self.normalize(e).to_expr()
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
                    let nt = self.normalize(t);
                    if nt.den.is_one() {
                        poly.add_assign(&nt.num);
                    } else {
                        quotient = Some(match quotient {
                            None => nt,
                            Some(q) => self.add(&q, &nt),
                        });
                    }
                }
                let poly = NormalForm::from_poly(poly);
                match quotient {
                    None => poly,
                    Some(q) => self.add(&q, &poly),
                }
            }
            Kind::Mul(fs) => {
                let mut acc = NormalForm::q(Q::one());
                for f in fs.iter() {
                    let nf = self.normalize(f);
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
        let num = a.num.mul_raw(&b.den).add(&b.num.mul_raw(&a.den));
        let den = a.den.mul_raw(&b.den);
        self.canonical(num, den)
    }

    pub fn neg(&mut self, a: &NormalForm) -> NormalForm {
        NormalForm { num: a.num.scale(&Q::int(-1)), den: a.den.clone() }
    }

    pub fn sub(&mut self, a: &NormalForm, b: &NormalForm) -> NormalForm {
        let nb = self.neg(b);
        self.add(a, &nb)
    }

    pub fn mul(&mut self, a: &NormalForm, b: &NormalForm) -> NormalForm {
        if too_big(&[(&a.num, &b.num), (&a.den, &b.den)]) {
            return opaque(Expr::mul(vec![a.to_expr(), b.to_expr()]));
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
        let mut k = k as u32;
        while k > 0 {
            if k & 1 == 1 {
                result = self.mul(&result, &base);
            }
            k >>= 1;
            if k > 0 {
                base = self.mul(&base, &base);
            }
            if result.num.len() > MAX_TERMS || base.num.len() > MAX_TERMS {
                return self.opaque_pow(a, &Expr::int(i64::from(k)));
            }
        }
        result
    }

    /// Bring `num/den` to canonical shape: reduced, denominator free of monomial factors in
    /// free kernels and monic, cancelled when the denominator divides the numerator.
    fn canonical(&mut self, num: Poly, den: Poly) -> NormalForm {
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
                return self.canonical(num, den);
            }
        }
        let lead = den.leading().map(|(_, c)| c.clone()).expect("nonzero denominator");
        if !lead.is_one() {
            let r = lead.recip();
            den = den.scale(&r);
            num = num.scale(&r);
        }
        // exact division, with the numerator shifted to nonnegative exponents
        let shift: Mono = num.free_content().into_iter().filter(|(_, e)| *e < 0).collect();
        let shifted = num.mul_mono(&mono_inv(&shift), &Q::one());
        if let Some(q) = shifted.exact_div(&den) {
            let q = q.mul_mono(&shift, &Q::one());
            return NormalForm::from_poly(self.reduce(q));
        }
        NormalForm { num, den }
    }

    /// Apply the relations until no monomial is reducible.
    fn reduce(&mut self, p: Poly) -> Poly {
        if !p.terms.keys().any(|m| m.iter().any(|(k, e)| *e >= 2 && has_relation(k))) {
            return p;
        }
        let mut out = Poly::zero();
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
                _ => out.add_term(m, c),
            }
        }
        out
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
        let (n, unit) = if a.is_integer() && a.numer().to_u32().is_some_and(|n| n <= MAX_MULTIPLE_ANGLE) {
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
}
