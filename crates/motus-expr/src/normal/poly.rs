//! Polynomials in kernels: monomials, sorted term vectors, products, exact division.

use super::*;

pub(super) use super::mono::Mono;

/// A (Laurent) polynomial in kernels with exact rational coefficients.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct Poly {
    pub(super) terms: Terms,
}

/// The terms of a polynomial: `(monomial, coefficient)` sorted by monomial, each monomial
/// once, no zero coefficient. What a `BTreeMap<Mono, Q>` would hold, in one vector: most
/// polynomials are built whole (products, sums by merging, sorted runs) and then only read.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub(super) struct Terms(pub(super) Vec<(Mono, Q)>);

impl Terms {
    /// From terms already sorted by monomial, each once, none zero.
    pub(super) fn from_sorted(v: Vec<(Mono, Q)>) -> Terms {
        debug_assert!(v.windows(2).all(|w| w[0].0 < w[1].0), "sorted, distinct monomials");
        debug_assert!(v.iter().all(|(_, c)| !c.is_zero()), "no zero coefficient");
        Terms(v)
    }

    /// The sum of terms in any order (like terms added, zeros dropped).
    pub(super) fn from_sum(mut v: Vec<(Mono, Q)>) -> Terms {
        count_work(v.len() * (1 + v.len().max(1).ilog2() as usize));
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

    pub(super) fn len(&self) -> usize {
        self.0.len()
    }

    pub(super) fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    pub(super) fn iter(&self) -> std::slice::Iter<'_, (Mono, Q)> {
        self.0.iter()
    }

    pub(super) fn keys(&self) -> impl Iterator<Item = &Mono> {
        self.0.iter().map(|(m, _)| m)
    }

    pub(super) fn values(&self) -> impl Iterator<Item = &Q> {
        self.0.iter().map(|(_, c)| c)
    }

    pub(super) fn get(&self, m: &Mono) -> Option<&Q> {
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

pub(super) fn mono_mul(a: &Mono, b: &Mono) -> Mono {
    let mut out = Mono::new();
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

pub(super) fn mono_inv(a: &Mono) -> Mono {
    a.iter().map(|(k, e)| (k.clone(), -e)).collect()
}

pub(super) fn degree(m: &Mono) -> i64 {
    m.iter().map(|(_, e)| i64::from(*e)).sum()
}

/// Graded order with ties broken lexicographically from the largest kernel: a monomial order.
pub(super) fn grlex(a: &Mono, b: &Mono) -> Ordering {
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
pub(super) fn mono_divides(a: &Mono, b: &Mono) -> bool {
    a.iter().all(|(k, e)| b.iter().find(|(kb, _)| kb == k).is_some_and(|(_, eb)| eb >= e))
}

impl Poly {
    pub fn zero() -> Poly {
        Poly::default()
    }

    pub fn constant(c: BigRational) -> Poly {
        Poly::constant_q(Q::from_big(c))
    }

    pub(super) fn constant_q(c: Q) -> Poly {
        let mut p = Poly::zero();
        if !c.is_zero() {
            p.terms.0.push((Mono::new(), c));
        }
        p
    }

    pub fn one() -> Poly {
        Poly::constant_q(Q::one())
    }

    pub(super) fn monomial(m: Mono, c: Q) -> Poly {
        let mut p = Poly::zero();
        if !c.is_zero() {
            p.terms.0.push((m, c));
        }
        p
    }

    pub(super) fn kernel(k: Expr) -> Poly {
        Poly::monomial(Mono::single((k, 1)), Q::one())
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

    pub(super) fn as_constant_q(&self) -> Option<Q> {
        match self.terms.len() {
            0 => Some(Q::zero()),
            1 => self.terms.get(&Mono::new()).cloned(),
            _ => None,
        }
    }

    pub fn is_one(&self) -> bool {
        self.terms.len() == 1 && self.terms.get(&Mono::new()).is_some_and(Q::is_one)
    }

    pub(super) fn add_term(&mut self, m: Mono, c: Q) {
        if c.is_zero() {
            return;
        }
        let terms = &mut self.terms.0;
        match terms.binary_search_by(|(k, _)| k.cmp(&m)) {
            Err(i) => {
                // (the terms after `i` move)
                count_work(terms.len() - i + 1);
                terms.insert(i, (m, c));
            }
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

    pub(super) fn add(&self, other: &Poly) -> Poly {
        let (mut out, other) =
            if self.len() >= other.len() { (self.clone(), other) } else { (other.clone(), self) };
        out.add_assign(other);
        out
    }

    pub(super) fn add_assign(&mut self, other: &Poly) {
        if other.len() <= 4 {
            for (m, c) in &other.terms {
                self.add_term(m.clone(), c.clone());
            }
            return;
        }
        // one merge of the two sorted term lists
        count_work(self.len() + other.len());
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

    pub(super) fn scale(&self, c: &Q) -> Poly {
        if c.is_zero() {
            return Poly::zero();
        }
        Poly { terms: Terms::from_sorted(self.terms.iter().map(|(m, d)| (m.clone(), d.mul(c))).collect()) }
    }

    pub(super) fn mul_mono(&self, m: &Mono, c: &Q) -> Poly {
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
    pub(super) fn mul_raw(&self, other: &Poly) -> Poly {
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
        // (sized once: the buffer holds every product's run, the terms at most one per product)
        let longest = |ends: &[usize]| (0..ends.len()).map(|t| ends[t] - run(ends, t).0).max().unwrap_or(0);
        let mut buf: Vec<(u32, i32)> =
            Vec::with_capacity(self.len() * other.len() * (longest(&aends) + longest(&bends)));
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
                count_work(1);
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
        // the products in the order of their monomials, as indices (like terms adjacent; the
        // order among like terms does not matter: their sum is exact)
        let mut keyed: Vec<(u128, usize)> = Vec::with_capacity(products.len());
        for (i, p) in products.iter().enumerate() {
            match key(&buf[p.0..p.1]) {
                Some(k) => keyed.push((k, i)),
                None => break,
            }
        }
        let order: Vec<usize> = if keyed.len() == products.len() {
            keyed.sort_unstable();
            keyed.into_iter().map(|(_, i)| i).collect()
        } else {
            let mut order: Vec<usize> = (0..products.len()).collect();
            order.sort_by(|&x, &y| buf[products[x].0..products[x].1].cmp(&buf[products[y].0..products[y].1]));
            order
        };
        let monomial = |p: &(usize, usize, Q)| &buf[p.0..p.1];
        let mut terms: Vec<(Mono, Q)> = Vec::with_capacity(products.len());
        let mut i = 0;
        while i < order.len() {
            let first = &products[order[i]];
            let mut sum = first.2.clone();
            let mut j = i + 1;
            while j < order.len() && monomial(&products[order[j]]) == monomial(first) {
                sum = sum.add(&products[order[j]].2);
                j += 1;
            }
            if !sum.is_zero() {
                terms.push((
                    monomial(first).iter().map(|(k, e)| (kernels[*k as usize].clone(), *e)).collect(),
                    sum,
                ));
            }
            i = j;
        }
        Poly { terms: Terms::from_sorted(terms) }
    }

    /// The leading term under [`grlex`].
    pub(super) fn leading(&self) -> Option<(&Mono, &Q)> {
        self.terms.iter().max_by(|a, b| grlex(&a.0, &b.0)).map(|(m, c)| (m, c))
    }

    /// The monomial of the smallest exponent of each free kernel over all terms (zero where a
    /// term lacks the kernel): the factor that can move between numerator and denominator.
    pub(super) fn free_content(&self) -> Mono {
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
    pub(super) fn rational_content(&self) -> BigRational {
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
    pub(super) fn exact_div(&self, d: &Poly) -> Option<Poly> {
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
            count_work(1);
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
pub(super) fn has_relation(k: &Expr) -> bool {
    match k.kind() {
        Kind::Call(Func::Cos | Func::Cosh | Func::Abs, _) => true,
        Kind::Pow(_, x) => x.as_num().is_some_and(is_unit_fraction),
        _ => false,
    }
}

/// `q` when the kernel is a root `b^(1/q)`.
pub(super) fn root_index(k: &Expr) -> Option<i32> {
    match k.kind() {
        Kind::Pow(_, x) => x.as_num().filter(|n| is_unit_fraction(n)).and_then(|n| n.denom().to_i32()),
        _ => None,
    }
}

pub(super) fn is_unit_fraction(n: &BigRational) -> bool {
    n.numer().is_one() && !n.denom().is_one()
}

thread_local! {
    static WORK: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
}

/// Set the count of [`term_work`] back to `n` (a check in debug builds that repeats work
/// leaves the measure of the work as it was).
#[cfg(debug_assertions)]
pub(super) fn restore_term_work(n: u64) {
    WORK.with(|w| w.set(n));
}

/// Count `n` term operations (see [`term_work`]).
pub(super) fn count_work(n: usize) {
    WORK.with(|w| w.set(w.get().saturating_add(n as u64)));
}

/// Term operations of polynomial arithmetic done on this thread so far: terms merged, moved,
/// sorted (times the logarithm of the count) and multiplied. A measure of the normal form's
/// work that does not depend on the machine, for tests of its complexity (a sum of `N`
/// symbols must cost about `N log N`, not `N^2`).
pub fn term_work() -> u64 {
    WORK.with(std::cell::Cell::get)
}
