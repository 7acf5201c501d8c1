//! `Normalizer`: the memo, the fixed-point test, arithmetic of normal forms, the canonical
//! shape of a quotient and the reduction by the relations.

use super::*;

/// Brings expressions to normal form, remembering what it has seen (expressions are DAGs).
pub struct Normalizer<'a> {
    pub(super) assumptions: &'a Assumptions,
    /// Shared, so that a hit costs no copy of a large normal form.
    pub(super) memo: HashMap<Expr, std::rc::Rc<NormalForm>>,
    pub(super) relations: HashMap<Expr, Option<(i32, Poly)>>,
    /// Kernels whose own normal form is the kernel (see [`Self::is_fixed_point`]).
    pub(super) stable: HashMap<Expr, bool>,
    /// The last denominators of sums, with their product and coprimality (coprime.rs).
    pub(super) denominator_pairs: Vec<super::coprime::DenominatorPair>,
}

impl<'a> Normalizer<'a> {
    pub fn new(assumptions: &'a Assumptions) -> Normalizer<'a> {
        Normalizer {
            assumptions,
            memo: HashMap::default(),
            relations: HashMap::default(),
            stable: HashMap::default(),
            denominator_pairs: Vec::new(),
        }
    }

    /// What the normaliser assumes of the symbols.
    pub fn assumptions(&self) -> &'a Assumptions {
        self.assumptions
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
    pub(super) fn normalize_shared(&mut self, e: &Expr) -> std::rc::Rc<NormalForm> {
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

    pub(super) fn kernel_is_stable(&mut self, k: &Expr) -> bool {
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
    pub(super) fn is_own_kernel(&mut self, k: &Expr) -> bool {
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
        // an undefined value equals nothing (not even itself: `0/0 = 0/0` proves nothing)
        if na.is_undefined() || nb.is_undefined() {
            return false;
        }
        if na == nb {
            return true;
        }
        self.sub(&na, &nb).is_zero()
    }

    /// Whether the normal form of `e` is 0 (under this normaliser's assumptions): `e` is 0
    /// wherever it is defined. An undefined `e` is not zero.
    pub fn is_zero(&mut self, e: &Expr) -> bool {
        self.normalize_shared(e).is_zero()
    }

    /// Whether the normal form of `e` is undefined (under this normaliser's assumptions): `e`
    /// divides by something whose normal form is 0, or applies a function outside its domain
    /// (`log(0)`), so it has no value anywhere.
    pub fn is_undefined(&mut self, e: &Expr) -> bool {
        e.contains_undefined() || self.normalize_shared(e).is_undefined()
    }

    pub(super) fn compute(&mut self, e: &Expr) -> NormalForm {
        match e.kind() {
            Kind::Undefined => NormalForm::undefined(),
            Kind::Num(n) => NormalForm::q(Q::from(n)),
            Kind::Pi | Kind::Sym(_) => NormalForm::from_poly(Poly::kernel(e.clone())),
            Kind::Add(ts) => {
                // polynomial terms are collected and summed once (sorted, like terms added: no
                // insertion into a sorted vector per term, which made a sum of N symbols N^2);
                // quotients pairwise
                let mut terms: Vec<(Mono, Q)> = Vec::new();
                let mut quotient: Option<NormalForm> = None;
                for t in ts.iter() {
                    let nt = self.normalize_shared(t);
                    if nt.is_undefined() {
                        return NormalForm::undefined();
                    }
                    if nt.den.is_one() {
                        terms.extend(nt.num.terms.iter().cloned());
                    } else {
                        quotient = Some(match quotient {
                            None => NormalForm::clone(&nt),
                            Some(q) => self.add_owned(q, &nt),
                        });
                    }
                }
                let poly = NormalForm::from_poly(Poly { terms: Terms::from_sum(terms) });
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
                        Some(k) if k.unsigned_abs() <= MAX_EXPAND_POWER || free_monomial_power(&nb, k) => {
                            self.powi(&nb, k)
                        }
                        _ => self.opaque_pow(&nb, x),
                    },
                    Some(n) => self.shared_root(&nb, n, x),
                    None => {
                        let nx = self.normalize(x);
                        self.symbolic_power(&nb, &nx)
                    }
                }
            }
            Kind::Call(func, args) => {
                let nargs: Vec<NormalForm> = args.iter().map(|a| self.normalize(a)).collect();
                if nargs.iter().any(NormalForm::is_undefined) {
                    return NormalForm::undefined();
                }
                self.call(*func, &nargs)
            }
        }
    }

    // ----- arithmetic ------------------------------------------------------------------

    pub fn add(&mut self, a: &NormalForm, b: &NormalForm) -> NormalForm {
        if a.is_undefined() || b.is_undefined() {
            return NormalForm::undefined();
        }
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
        let den = self.denominator_product(&a.den, &b.den);
        if self.sum_cancels_nothing(a, b) {
            return self.uncancelled_sum(num, den);
        }
        self.canonical(num, den)
    }

    /// [`Self::add`] of an owned `a`: its polynomials are moved where `add` would copy them.
    pub(super) fn add_owned(&mut self, a: NormalForm, b: &NormalForm) -> NormalForm {
        if a.is_undefined() || b.is_undefined() {
            return NormalForm::undefined();
        }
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
        let cancels_nothing = self.sum_cancels_nothing(&a, b);
        let mut num = a.num;
        num.add_assign(&b.num.mul_raw(&a.den));
        if cancels_nothing {
            return self.uncancelled_sum(num, a.den);
        }
        self.canonical(num, a.den)
    }

    pub fn neg(&mut self, a: &NormalForm) -> NormalForm {
        if a.is_undefined() {
            return NormalForm::undefined();
        }
        NormalForm { num: a.num.scale(&Q::int(-1)), den: a.den.clone(), settled: false, coprime: a.coprime }
    }

    pub fn sub(&mut self, a: &NormalForm, b: &NormalForm) -> NormalForm {
        let nb = self.neg(b);
        self.add(a, &nb)
    }

    pub fn mul(&mut self, a: &NormalForm, b: &NormalForm) -> NormalForm {
        // before anything that would see a zero factor: `0 * (1/0)` is undefined
        if a.is_undefined() || b.is_undefined() {
            return NormalForm::undefined();
        }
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
            let num = self.sign_products(num);
            return NormalForm::from_poly(num);
        }
        self.canonical(num, a.den.mul_raw(&b.den))
    }

    /// `1/a`, or `None` when `a` is zero (see [`Self::recip`]).
    pub fn inv(&mut self, a: &NormalForm) -> Option<NormalForm> {
        if a.is_zero() {
            return None;
        }
        if a.is_undefined() {
            return Some(NormalForm::undefined());
        }
        Some(self.canonical(a.den.clone(), a.num.clone()))
    }

    /// `1/a`: undefined when `a` is 0 or undefined.
    pub fn recip(&mut self, a: &NormalForm) -> NormalForm {
        self.inv(a).unwrap_or_else(NormalForm::undefined)
    }

    /// `a/b`: undefined when `b` is 0 (whatever `a` is) or either is undefined.
    pub fn div(&mut self, a: &NormalForm, b: &NormalForm) -> NormalForm {
        let ib = self.recip(b);
        self.mul(a, &ib)
    }

    pub fn powi(&mut self, a: &NormalForm, k: i32) -> NormalForm {
        if a.is_undefined() {
            return NormalForm::undefined();
        }
        if k < 0 {
            let inv = self.recip(a);
            return self.powi(&inv, -k);
        }
        // coefficients that would grow beyond the bound: the power stays as written
        let largest = a.num.terms.values().chain(a.den.terms.values()).map(Q::bits).max().unwrap_or(0);
        if k > 1 && largest.saturating_mul(k as u64) > MAX_POWER_BITS {
            return self.opaque_pow(a, &Expr::int(i64::from(k)));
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
    pub(super) fn canonical(&mut self, num: Poly, den: Poly) -> NormalForm {
        self.canonical_at(num, den, 0)
    }

    /// [`Self::canonical`] after `depth` rounds of cancellation or rationalisation.
    pub(super) fn canonical_at(&mut self, num: Poly, den: Poly, depth: u32) -> NormalForm {
        let mut num = self.reduce(num);
        let mut den = self.reduce(den);
        if num.is_zero() {
            return NormalForm::q(Q::zero());
        }
        if den.is_zero() {
            // a denominator that reduces to zero (not from `inv`, which tests first): no value
            return NormalForm::undefined();
        }
        if let Some(c) = den.as_constant_q() {
            let num = self.sign_products(num);
            return NormalForm::from_poly(num.scale(&c.recip()));
        }
        let content = den.free_content();
        if !content.is_empty() {
            let inv = mono_inv(&content);
            den = den.mul_mono(&inv, &Q::one());
            num = num.mul_mono(&inv, &Q::one());
        }
        // abs(k)/k = sign(k), sign(u)*abs(u) = u
        num = self.sign_products(num);
        if num.is_zero() {
            return NormalForm::q(Q::zero());
        }
        if let Some(c) = den.as_constant_q() {
            return NormalForm::from_poly(num.scale(&c.recip()));
        }
        // a monomial denominator with roots is made rational: 1/sqrt(b) = sqrt(b)/b. Only roots
        // with a relation (`b` a polynomial): `sqrt(b)^2` of a quotient `b` is not reduced, and
        // `sqrt(b)/sqrt(b)^2` would stay as it is (not canonical, not cancelled). An absolute
        // value likewise, by `abs(u)^2 = u^2`: `u/abs(u) = u*abs(u)/u^2`, then `sign(u)`
        if den.len() == 1 {
            let (m, _) = den.terms.iter().next().expect("one term");
            let roots: Vec<(Expr, i32, i32)> = m
                .iter()
                .filter_map(|(k, e)| {
                    let q =
                        root_index(k).or_else(|| matches!(k.kind(), Kind::Call(Func::Abs, _)).then_some(2));
                    Some((k.clone(), *e, q?))
                })
                .collect();
            let conjugate: Mono = roots
                .into_iter()
                .filter_map(|(k, e, q)| {
                    let missing = (q - e % q) % q;
                    (missing != 0 && self.relation(&k).is_some()).then_some((k, missing))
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
            let q = self.reduce(unshift(q));
            return NormalForm::from_poly(self.sign_products(q));
        }
        // abs(u)/u = sign(u) for a factor u of the denominator: abs(u) = u*sign(u), then divide
        if depth < MAX_CANCEL_DEPTH
            && let Some(with_signs) = self.abs_over_factor(&num, &den)
        {
            return self.canonical_at(with_signs, den, depth + 1);
        }
        // a common factor that is not the whole denominator; the cofactors are reduced (their
        // degree in a kernel with a relation is at most that of `num` or `den`), and the
        // round repeats until no factor is found, so that the result is a fixed point
        let mut proved_coprime = false;
        if depth < MAX_CANCEL_DEPTH {
            match common_factor(shifted, &den) {
                CommonFactor::Found(a, b) => return self.canonical_at(unshift(a), b, depth + 1),
                // (recorded below for a numerator without negative exponents, as
                // `known_coprime` of coprime.rs would prove it: a sum need not prove it again)
                CommonFactor::Coprime => proved_coprime = shift.is_empty(),
                CommonFactor::Unknown => {}
            }
        }
        // a common factor that only a relation reveals (`(1 - sin(x)^2)/cos(x)`)
        if depth < MAX_CANCEL_DEPTH
            && let Some((a, b)) = self.cancel_through_conjugate(shifted, &den)
        {
            return self.canonical_at(unshift(a), b, depth + 1);
        }
        NormalForm { num, den, settled: depth < MAX_CANCEL_DEPTH, coprime: proved_coprime }
    }

    /// Apply the relations until no monomial is reducible.
    pub(super) fn reduce(&mut self, p: Poly) -> Poly {
        if !p.terms.keys().any(|m| m.iter().any(|(k, e)| *e >= 2 && has_relation(k))) {
            return p;
        }
        let mut out: Vec<(Mono, Q)> = Vec::new();
        let mut work: Vec<(Mono, Q)> = p.terms.into_iter().collect();
        let mut steps = 0usize;
        while let Some((m, c)) = work.pop() {
            steps += 1;
            count_work(1);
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
    pub(super) fn relation(&mut self, k: &Expr) -> &Option<(i32, Poly)> {
        if !self.relations.contains_key(k) {
            let rel = match k.kind() {
                Kind::Call(Func::Cos, a) => {
                    // cos(u)^2 = 1 - sin(u)^2
                    let s = Expr::sin(a[0].clone());
                    let mut p = Poly::one();
                    p.add_term(Mono::single((s, 2)), Q::int(-1));
                    Some((2, p))
                }
                Kind::Call(Func::Cosh, a) => {
                    let s = Expr::call1(Func::Sinh, a[0].clone());
                    let mut p = Poly::one();
                    p.add_term(Mono::single((s, 2)), Q::one());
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
pub(super) fn times_unit_monomial(q: &NormalForm, m: &NormalForm) -> Option<NormalForm> {
    if !q.settled || !m.den.is_one() || m.num.len() != 1 {
        return None;
    }
    let (mono, c) = m.num.terms.iter().next()?;
    if !c.is_one() || mono.is_empty() || mono.iter().any(|(k, _)| has_relation(k)) {
        return None;
    }
    // an `abs(k)` of the numerator may meet a power of `k` (`abs(u)/u = sign(u)`), a sign
    // another (`sign(u)^3 = sign(u)`)
    if has_abs_kernel(&q.num) || mono.iter().any(|(k, _)| matches!(k.kind(), Kind::Call(Func::Sign, _))) {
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
    Some(NormalForm { num: q.num.mul_mono(mono, c), den: q.den.clone(), settled: true, coprime: false })
}

/// Whether multiplying out any of the pairs would make more than [`MAX_PRODUCTS`] term
/// products: beyond that the result stays an opaque kernel (sound, only less reduced), so that
/// adversarial input such as `((1 + x + y + z)^4)^4 * …` cannot take minutes.
pub(super) fn too_big(pairs: &[(&Poly, &Poly)]) -> bool {
    pairs.iter().any(|(a, b)| a.len().saturating_mul(b.len()) > MAX_PRODUCTS)
}

/// Whether `n^k` is a monomial of free kernels, coefficient ±1, whose exponents times `k` stay
/// within [`MAX_MONOMIAL_EXPONENT`]: then it is multiplied out at any `k` (no expansion).
fn free_monomial_power(n: &NormalForm, k: i32) -> bool {
    let [(m, c)] = n.num.terms.0.as_slice() else { return false };
    n.den.is_one()
        && (c.is_one() || c.neg().is_one())
        && m.iter().all(|(kernel, e)| {
            !has_relation(kernel)
                && !kernel.is_undefined()
                && (i64::from(*e) * i64::from(k)).abs() <= MAX_MONOMIAL_EXPONENT
        })
}

/// An expression kept whole as a kernel of the normal form.
pub(super) fn opaque(e: Expr) -> NormalForm {
    match e.kind() {
        Kind::Undefined => NormalForm::undefined(),
        Kind::Num(n) => NormalForm::q(Q::from(n)),
        _ => NormalForm::from_poly(Poly::kernel(e)),
    }
}

/// `Some((k, c))` when the normal form is `k^c` for one kernel `k`, coefficient one.
pub(super) fn single_kernel(n: &NormalForm) -> Option<(Expr, BigRational)> {
    if n.den.as_constant().is_none() || n.num.len() != 1 {
        return None;
    }
    let (m, c) = n.num.terms.iter().next()?;
    if !c.is_one() || m.len() != 1 {
        return None;
    }
    Some((m[0].0.clone(), BigRational::from_integer(m[0].1.into())))
}

pub(super) fn leading_negative(n: &NormalForm) -> bool {
    n.num.leading().is_some_and(|(_, c)| c.is_negative())
}

/// `n = outside^q * inside` with `outside` as large as trial division by small primes finds.
pub(super) fn split_perfect_power(n: &BigInt, q: u32) -> (BigInt, BigInt) {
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
