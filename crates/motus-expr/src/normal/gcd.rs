//! Cancellation of numerator and denominator by their gcd in the free polynomial ring.

use super::*;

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
pub(super) const GCD_MAX_TERMS: usize = 1_000;
/// Bits of an integer of the evaluation (each evaluated variable multiplies the size of the
/// images by its degree plus one: this bounds the number and degrees of shared variables).
pub(super) const GCD_MAX_BITS: u64 = 8_192;
/// Evaluation points tried, each `73794/27011` times the last (the constant of the literature,
/// chosen to avoid the resonance of integer ratios), before giving up.
pub(super) const GCD_ATTEMPTS: u32 = 6;
/// Term operations (quotient terms times divisor terms) of one verifying division.
pub(super) const GCD_MAX_DIV_WORK: usize = 100_000;
/// Rounds of cancellation (or rationalisation) in one canonical call: each cancels a factor
/// of the denominator or takes a root out of it, so the bound is only a guard.
pub(super) const MAX_CANCEL_DEPTH: u32 = 16;
/// Terms of a denominator above which no conjugate is tried (its product with the conjugate
/// has up to the square of this many terms).
pub(super) const GCD_MAX_CONJUGATE_TERMS: usize = 64;

/// An integer polynomial over numbered variables: exponent vectors (all of one length) to
/// nonzero coefficients. The key order is lexicographic, a monomial order, so the leading
/// term is the last.
pub(super) type ZPoly = BTreeMap<Vec<u32>, BigInt>;

/// The terms of a polynomial as exponent vectors over numbered variables, stored flat, with
/// its monomial content divided out.
pub(super) struct Rows<'p> {
    pub(super) n: usize,
    /// `exps[t*n + i]`: the exponent of variable `i` in term `t`, less the content.
    pub(super) exps: Vec<u32>,
    pub(super) coefs: Vec<&'p Q>,
    /// The monomial content (smallest exponent of each variable).
    pub(super) low: Vec<u32>,
    /// The degree in each variable (after the content).
    pub(super) degree: Vec<u32>,
}

impl<'p> Rows<'p> {
    /// The terms of `p` over `vars` (sorted). `None` when a term has a negative exponent.
    pub(super) fn new(p: &'p Poly, vars: &[&Expr]) -> Option<Rows<'p>> {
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

    pub(super) fn row(&self, t: usize) -> &[u32] {
        &self.exps[t * self.n..(t + 1) * self.n]
    }

    /// `c * z` with `c` a positive rational and `z` primitive with integer coefficients.
    pub(super) fn to_zpoly(&self) -> (BigRational, ZPoly) {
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
pub(super) const MOD_P: u64 = 2_147_483_647;

pub(super) fn mod_mul(a: u64, b: u64) -> u64 {
    a * b % MOD_P
}

/// The inverse of a nonzero residue (extended Euclid).
pub(super) fn mod_inv(a: u64) -> u64 {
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
pub(super) fn mod_q(c: &Q) -> Option<u64> {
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
pub(super) fn mod_gcd_degree(a: &mut Vec<u64>, b: &mut Vec<u64>) -> usize {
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
pub(super) fn certainly_coprime(a: &Rows, b: &Rows, shared: &[usize]) -> bool {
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
pub(super) fn images_fit(a: &Rows, b: &Rows, shared: &[usize]) -> bool {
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
pub(super) fn from_zpoly(c: &BigRational, m: &[u32], z: &ZPoly, vars: &[&Expr]) -> Poly {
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

pub(super) fn zdegree(z: &ZPoly, i: usize) -> u32 {
    z.keys().map(|e| e[i]).max().unwrap_or(0)
}

/// The largest absolute value of a coefficient.
pub(super) fn znorm(z: &ZPoly) -> BigInt {
    z.values().map(|c| c.abs()).max().unwrap_or_default()
}

/// The gcd of the coefficients (positive).
pub(super) fn zcontent(z: &ZPoly) -> BigInt {
    z.values().fold(BigInt::zero(), |g, c| g.gcd(c))
}

/// `z` with variable `i` replaced by the integer whose powers are `pows`.
pub(super) fn zeval(z: &ZPoly, i: usize, pows: &[BigInt]) -> ZPoly {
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
pub(super) fn zprimitive(mut z: ZPoly) -> ZPoly {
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
pub(super) fn zdiv(a: &ZPoly, g: &ZPoly) -> Option<ZPoly> {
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
pub(super) fn zreconstruct(
    gamma: BigInt,
    n: usize,
    shared: &[usize],
    xis: &[BigInt],
    bound: &[u32],
) -> Option<ZPoly> {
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
pub(super) fn zgcd_cofactors(a: &ZPoly, b: &ZPoly, n: usize) -> Option<(ZPoly, ZPoly)> {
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

/// The distinct kernels of `a` and `b`, sorted: the variables of their rows ([`Rows`]).
/// (Few distinct ones: hashing finds them, the sort compares only those.)
pub(super) fn sorted_kernels<'a>(a: &'a Poly, b: &'a Poly) -> Vec<&'a Expr> {
    let mut seen: crate::hash::FxHashSet<&Expr> = Default::default();
    let mut vars: Vec<&Expr> = Vec::new();
    for (k, _) in a.terms.keys().chain(b.terms.keys()).flatten() {
        if seen.insert(k) {
            vars.push(k);
        }
    }
    vars.sort();
    vars
}

/// `Some((a/g, b/g))` for a non-constant common factor `g` of `a` and `b`, polynomials with
/// nonnegative exponents, in the free ring (kernels as independent variables): the monomial
/// gcd times the heuristic gcd of the rest, always verified by exact division. `None` when
/// they are coprime or no factor is found within the limits.
pub(super) fn cancel_common_factor(a: &Poly, b: &Poly) -> Option<(Poly, Poly)> {
    match common_factor(a, b) {
        CommonFactor::Found(a, b) => Some((a, b)),
        CommonFactor::Coprime | CommonFactor::Unknown => None,
    }
}

/// What [`common_factor`] finds.
pub(super) enum CommonFactor {
    /// `a/g` and `b/g` for a non-constant common factor `g`.
    Found(Poly, Poly),
    /// Proved coprime in the free ring (what `known_coprime` of coprime.rs would prove).
    Coprime,
    /// No factor found within the limits, none proved absent.
    Unknown,
}

/// [`cancel_common_factor`], telling a proof of coprimality from a search that gave up (so
/// that `canonical` can record it, and a later sum need not prove it again).
pub(super) fn common_factor(a: &Poly, b: &Poly) -> CommonFactor {
    if a.len() > GCD_MAX_TERMS || b.len() > GCD_MAX_TERMS || a.is_zero() || b.is_zero() {
        return CommonFactor::Unknown;
    }
    // with a single term, the common factor is a monomial: a kernel of that term in every
    // term of the other polynomial
    for (one, other) in [(a, b), (b, a)] {
        if one.len() == 1 {
            let (m, _) = one.terms.iter().next().expect("one term");
            let everywhere = |k: &Expr| other.terms.keys().all(|t| t.iter().any(|(kt, _)| kt == k));
            if !m.iter().any(|(k, _)| everywhere(k)) {
                return CommonFactor::Coprime;
            }
        }
    }
    let vars = sorted_kernels(a, b);
    let n = vars.len();
    let (Some(ra), Some(rb)) = (Rows::new(a, &vars), Rows::new(b, &vars)) else {
        return CommonFactor::Unknown;
    };
    let lg: Vec<u32> = ra.low.iter().zip(&rb.low).map(|(x, y)| *x.min(y)).collect();
    let monomial = lg.iter().any(|x| *x != 0);
    // the variables of positive degree in both without their monomial contents (a single
    // term is a monomial: then only the monomial gcd is left to find)
    let shared: Vec<usize> = (0..n).filter(|&i| ra.degree[i] > 0 && rb.degree[i] > 0).collect();
    let fits = !shared.is_empty() && images_fit(&ra, &rb, &shared);
    let coprime_rest = shared.is_empty() || fits && certainly_coprime(&ra, &rb, &shared);
    let maybe = fits && !coprime_rest;
    if !monomial && !maybe {
        return if coprime_rest { CommonFactor::Coprime } else { CommonFactor::Unknown };
    }
    let (ca, za) = ra.to_zpoly();
    let (cb, zb) = rb.to_zpoly();
    let found = if maybe { zgcd_cofactors(&za, &zb, n) } else { None };
    if !monomial && found.is_none() {
        return CommonFactor::Unknown;
    }
    let (qa, qb) = found.unwrap_or((za, zb));
    let ma: Vec<u32> = ra.low.iter().zip(&lg).map(|(x, y)| x - y).collect();
    let mb: Vec<u32> = rb.low.iter().zip(&lg).map(|(x, y)| x - y).collect();
    CommonFactor::Found(from_zpoly(&ca, &ma, &qa, &vars), from_zpoly(&cb, &mb, &qb, &vars))
}

// ----- factors that a relation reveals ------------------------------------------------------
//
// The free ring does not see `cos(x)^2 = 1 - sin(x)^2` or `sqrt(c)^2 = c`: `(1 - sin(x)^2)/cos(x)`
// and `(c - a^2)/(sqrt(c) - a)` share a factor that no gcd of the reduced polynomials finds.
// With the denominator `A + B*k` of degree one in a kernel `k` whose relation is `k^2 = r`,
// both sides are multiplied by the conjugate `A - B*k`: the denominator becomes
// `A^2 - B^2*r`, free of `k`. The conjugate is kept only when that divides the numerator
// times the conjugate exactly: the quotient is a polynomial, which every path to it reaches
// (a partial cancellation could leave two forms of one quotient, one per path, when the
// heuristic gcd meets its limits on one and not the other). A quotient without such a factor
// (`sin(x)/cos(x)`, `1/(sqrt(c) - a)`) keeps its form.

impl Normalizer<'_> {
    /// `Some((q, 1))` with `q = num/den` a polynomial, when `den` divides `num` through the
    /// relation of one of its kernels (see above); `None` otherwise. `num` has nonnegative
    /// exponents, both are reduced.
    pub(super) fn cancel_through_conjugate(&mut self, num: &Poly, den: &Poly) -> Option<(Poly, Poly)> {
        if num.len() > GCD_MAX_TERMS || den.len() > GCD_MAX_TERMS || den.len() > GCD_MAX_CONJUGATE_TERMS {
            return None;
        }
        let mut kernels: Vec<&Expr> =
            den.terms.keys().flatten().filter(|(k, e)| *e == 1 && has_relation(k)).map(|(k, _)| k).collect();
        kernels.sort();
        kernels.dedup();
        for k in kernels {
            // degree one in `k` (a reduced denominator may hold a cube root squared)
            if den.terms.keys().flatten().any(|(j, e)| j == k && *e != 1) {
                continue;
            }
            if !matches!(self.relation(k), Some((2, _))) {
                continue;
            }
            let conjugate = Poly {
                terms: Terms::from_sorted(
                    den.terms
                        .iter()
                        .map(|(m, c)| {
                            (m.clone(), if m.iter().any(|(j, _)| j == k) { c.neg() } else { c.clone() })
                        })
                        .collect(),
                ),
            };
            let rational = self.reduce(den.mul_raw(&conjugate));
            if rational.is_zero() || rational.terms.keys().flatten().any(|(j, _)| j == k) {
                continue;
            }
            let times = self.reduce(num.mul_raw(&conjugate));
            if times.is_zero() {
                continue;
            }
            if let Some(q) = times.exact_div(&rational) {
                return Some((q, Poly::one()));
            }
        }
        None
    }
}
