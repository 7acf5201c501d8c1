//! Sums that cancel nothing: `a/b + c/d` with `gcd(a, b) = gcd(c, d) = gcd(b, d) = 1` in the
//! free ring is `(a*d + c*b)/(b*d)` with `gcd(a*d + c*b, b*d) = 1` (an irreducible factor of
//! `b` that divided the numerator would divide `a*d`, so `a` or `d`), and `a/b + p` is
//! `(a + p*b)/b` with `gcd(a + p*b, b) = gcd(a, b) = 1`. When that is proved cheaply on the
//! operands (small polynomials: the modular test of `certainly_coprime`), the sum skips the
//! cancellation round of `canonical` on the large product, whose every test would fail: the
//! result is the quotient `canonical` returns, the same polynomials. Where a relation,
//! an absolute value or a sign could change the product (`reduce`, `sign_products`), or a
//! denominator is not already in canonical shape, nothing is known and `canonical` runs.
//!
//! The x, y and z components of a sum of forces share their denominators (the springs'
//! squared lengths): the product of the two denominators and their coprimality are
//! remembered for the last few pairs (`denominator_product`).
//!
//! The root of a base written two ways is shared the same way (`shared_root`).
//!
//! On the spring chain (each component a sum of two springs `k (|d| - L) d/|d|` over their
//! squared lengths, plus the weight) this was a quarter of the derivation.

use super::*;

impl Normalizer<'_> {
    /// `base^x` (`x` the rational `n`, not an integer) by [`Self::rational_power`], remembered
    /// under the power of `base`'s expression when `base` is a fixed point: a base written
    /// another way with the same normal form (a spring's squared length `(x1 - x2)^2 + …`
    /// seen from its other end, `(x2 - x1)^2 + …`) finds it there. The entry is what
    /// normalising that power computes (its base normalises to `base`), so the memo keeps
    /// meaning "the normal form of the expression".
    pub(super) fn shared_root(&mut self, base: &NormalForm, n: &BigRational, x: &Expr) -> NormalForm {
        if !self.is_fixed_point(base) {
            return self.rational_power(base, n, x);
        }
        let written = base.to_expr();
        let key = Expr::pow(written.clone(), x.clone());
        if !matches!(key.kind(), Kind::Pow(b, e) if *b == written && e == x) {
            return self.rational_power(base, n, x);
        }
        if let Some(known) = self.memo.get(&key) {
            return NormalForm::clone(known);
        }
        let root = self.rational_power(base, n, x);
        self.memo.insert(key, std::rc::Rc::new(root.clone()));
        root
    }

    /// Whether `canonical` of the sum `a + b` (multiplied out over the product of the
    /// denominators, not both one) would cancel nothing and only return it, settled: see the
    /// module documentation. `false` means "not known".
    pub(super) fn sum_cancels_nothing(&mut self, a: &NormalForm, b: &NormalForm) -> bool {
        let (ap, bp) = (a.den.is_one(), b.den.is_one());
        if ap && bp || a.is_undefined() || b.is_undefined() {
            return false;
        }
        let operand = |x: &NormalForm, polynomial: bool| {
            plain_numerator(&x.num)
                && (polynomial || plain_denominator(&x.den) && (x.coprime || known_coprime(&x.num, &x.den)))
        };
        operand(a, ap) && operand(b, bp) && (ap || bp || self.denominators_coprime(&a.den, &b.den))
    }

    /// `a*b` for the denominators of a sum (`mul_raw`), remembered with the pair.
    pub(super) fn denominator_product(&mut self, a: &Poly, b: &Poly) -> Poly {
        let i = self.denominator_pair(a, b);
        if let Some(product) = &self.denominator_pairs[i].product {
            // debug builds check the remembered product against the product
            #[cfg(debug_assertions)]
            {
                let work = term_work();
                assert!(*product == a.mul_raw(b), "the remembered product of two denominators");
                restore_term_work(work);
            }
            return product.clone();
        }
        let product = a.mul_raw(b);
        self.denominator_pairs[i].product = Some(product.clone());
        product
    }

    /// `known_coprime(a, b)` for the denominators of a sum, remembered with the pair.
    fn denominators_coprime(&mut self, a: &Poly, b: &Poly) -> bool {
        let i = self.denominator_pair(a, b);
        if let Some(coprime) = self.denominator_pairs[i].coprime {
            return coprime;
        }
        let coprime = known_coprime(a, b);
        self.denominator_pairs[i].coprime = Some(coprime);
        coprime
    }

    /// The entry of the pair `{a, b}` (in either order: the product and the test are
    /// symmetric) in [`Normalizer::denominator_pairs`], made when new; the oldest of
    /// [`DENOMINATOR_PAIRS`] is forgotten.
    fn denominator_pair(&mut self, a: &Poly, b: &Poly) -> usize {
        let known = self.denominator_pairs.iter().position(|p| {
            (p.first.len(), p.second.len()) == (a.len(), b.len()) && p.first == *a && p.second == *b
                || (p.first.len(), p.second.len()) == (b.len(), a.len()) && p.first == *b && p.second == *a
        });
        if let Some(i) = known {
            return i;
        }
        if self.denominator_pairs.len() == DENOMINATOR_PAIRS {
            self.denominator_pairs.remove(0);
        }
        self.denominator_pairs.push(DenominatorPair {
            first: a.clone(),
            second: b.clone(),
            product: None,
            coprime: None,
        });
        self.denominator_pairs.len() - 1
    }

    /// The settled quotient `num/den` of a sum that [`Self::sum_cancels_nothing`] proved
    /// needs no cancellation; `canonical` when the product is not in the shape it returns
    /// (a denominator with a monomial factor or a leading coefficient other than one).
    pub(super) fn uncancelled_sum(&mut self, num: Poly, den: Poly) -> NormalForm {
        if num.is_zero() {
            return NormalForm::q(Q::zero());
        }
        let monic = den.leading().is_some_and(|(_, c)| c.is_one());
        if den.len() < 2 || !monic || !den.free_content().is_empty() {
            return self.canonical(num, den);
        }
        // (the sum of a proved quotient and a polynomial, or of two: proved in turn, so that a
        // long sum's partial sums are never tested again)
        let sum = NormalForm { num, den, settled: true, coprime: true };
        // debug builds (the workspace's tests) check every shortcut against the long way,
        // without counting that work
        #[cfg(debug_assertions)]
        {
            let work = term_work();
            let long = self.canonical(sum.num.clone(), sum.den.clone());
            assert!(
                long == sum && long.settled,
                "a coprime sum is what `canonical` returns: {}",
                sum.to_expr()
            );
            restore_term_work(work);
        }
        sum
    }
}

/// Pairs of denominators remembered: the components of a vector sum (a force's x, y and z
/// over the same squared lengths) come one after the other.
const DENOMINATOR_PAIRS: usize = 4;

/// Two denominators of a sum, with their product and coprimality once computed.
pub(super) struct DenominatorPair {
    first: Poly,
    second: Poly,
    product: Option<Poly>,
    coprime: Option<bool>,
}

/// A numerator that `reduce` and `sign_products` leave as it is, also once multiplied by a
/// polynomial in free kernels: no kernel with a relation to a power two or more, no
/// absolute value or sign, no negative exponent (no shift before the division).
fn plain_numerator(p: &Poly) -> bool {
    p.terms.keys().flatten().all(|(k, e)| {
        *e >= 0 && !(*e >= 2 && has_relation(k)) && !matches!(k.kind(), Kind::Call(Func::Abs | Func::Sign, _))
    })
}

/// A denominator of free kernels only (no relation: nothing to reduce, rationalise or
/// conjugate; no sign), nonnegative exponents, at least two terms.
fn plain_denominator(p: &Poly) -> bool {
    p.len() >= 2
        && p.terms
            .keys()
            .flatten()
            .all(|(k, e)| *e >= 0 && !has_relation(k) && !matches!(k.kind(), Kind::Call(Func::Sign, _)))
}

/// Whether `a` and `b` are proved coprime in the free ring: no common monomial factor, and no
/// shared variable, or a constant gcd of the modular images in each ([`certainly_coprime`]).
/// `false` means "not known".
fn known_coprime(a: &Poly, b: &Poly) -> bool {
    if a.len() > GCD_MAX_TERMS || b.len() > GCD_MAX_TERMS || a.is_zero() || b.is_zero() {
        return false;
    }
    let vars = sorted_kernels(a, b);
    let (Some(ra), Some(rb)) = (Rows::new(a, &vars), Rows::new(b, &vars)) else {
        return false;
    };
    if ra.low.iter().zip(&rb.low).any(|(x, y)| *x.min(y) != 0) {
        return false;
    }
    // a common factor that is not a monomial has positive degree in some variable in both
    let shared: Vec<usize> = (0..vars.len()).filter(|&i| ra.degree[i] > 0 && rb.degree[i] > 0).collect();
    shared.is_empty() || certainly_coprime(&ra, &rb, &shared)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn form(nz: &mut Normalizer<'_>, src: &str) -> NormalForm {
        nz.normalize(&crate::parse(src).expect("parses"))
    }

    /// The sum the long way: `canonical` of the same product `add` makes.
    fn canonical_sum(nz: &mut Normalizer<'_>, a: &NormalForm, b: &NormalForm) -> NormalForm {
        let mut num = a.num.mul_raw(&b.den);
        num.add_assign(&b.num.mul_raw(&a.den));
        nz.canonical(num, a.den.mul_raw(&b.den))
    }

    /// `e` at three points (symbols at values hashed from their names), against `reference`.
    fn same_values(e: &Expr, reference: &Expr) {
        for seed in [0x9e37_u64, 0x51ed, 0x2545] {
            // scattered values in [1, 3) (evenly spaced ones put a spring's ends at a point
            // where the sum cancels to 0 and its rounding shows)
            let point = |s: Symbol| {
                let h = s.name().bytes().fold(seed, |h, b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3));
                Some(1.0 + (h % 2048) as f64 / 1024.0)
            };
            let (v, r) = (e.eval(&point).expect("defined"), reference.eval(&point).expect("defined"));
            assert!((v - r).abs() <= 1e-9 * (1.0 + r.abs()), "{e} = {v}, {reference} = {r}");
        }
    }

    // Two springs on one particle, `k (|d| - L) d/|d|` for its two neighbours, and other
    // quotients whose denominators are coprime: the shortcut applies and gives exactly what
    // `canonical` gives (the same polynomials), and the values of the operands' sum.
    #[test]
    fn coprime_sums_are_what_canonical_returns() {
        let real = Assumptions::real();
        let mut nz = Normalizer::new(&real);
        let spring = |d: [&str; 3], i: usize| {
            let n = format!("sqrt(({})^2 + ({})^2 + ({})^2)", d[0], d[1], d[2]);
            format!("-k*({n} - L)*({})/{n}", d[i])
        };
        let left = ["x2 - x1", "y2 - y1", "z2 - z1"];
        let right = ["x2 - x3", "y2 - y3", "z2 - z3"];
        let mut pairs: Vec<(String, String)> = (0..3).map(|i| (spring(left, i), spring(right, i))).collect();
        pairs.extend(
            [
                ("(x + 1)/(x^2 + y)", "y/(x + y^2 + 3)"),
                ("1/(x + y)", "1/(x - y)"),
                ("(a*b + 1)/(a^2 + b^2 + 1)", "-m*g"),
                ("sqrt(x^2 + 1)/(x + y)", "2/(y^2 + 2)"),
                ("(x + z)/(x*y + 1)", "(y - z)/(x*z + 2)"),
            ]
            .map(|(a, b)| (a.to_owned(), b.to_owned())),
        );
        let mut shortcuts = 0;
        for (a_src, b_src) in &pairs {
            let (a, b) = (form(&mut nz, a_src), form(&mut nz, b_src));
            let long = canonical_sum(&mut nz, &a, &b);
            if nz.sum_cancels_nothing(&a, &b) {
                shortcuts += 1;
            }
            let sum = nz.add(&a, &b);
            assert_eq!(sum, long, "{a_src} + {b_src}");
            assert_eq!(sum.settled, long.settled, "{a_src} + {b_src}");
            // the sum with a third quotient (the first's flag: no test again)
            let c = form(&mut nz, "1/(w^2 + 5)");
            assert_eq!(
                nz.add(&sum, &c),
                canonical_sum(&mut nz, &sum, &c),
                "({a_src} + {b_src}) + 1/(w^2 + 5)"
            );
            let written = crate::parse(&format!("({a_src}) + ({b_src})")).expect("parses");
            same_values(&sum.to_expr(), &written);
        }
        // every pair has coprime denominators, and a known coprime numerator over each
        assert_eq!(shortcuts, pairs.len(), "the shortcut applied to every pair");
    }

    // Sums whose cancellation is not trivial are left to `canonical`: a shared factor of the
    // denominators, a numerator with a factor of the other denominator, an absolute value.
    #[test]
    fn sums_with_common_factors_take_the_long_way() {
        let real = Assumptions::real();
        let mut nz = Normalizer::new(&real);
        let mut refused = 0;
        for (a_src, b_src) in [
            ("1/(x + y)", "1/((x + y)*(x - y))"),
            ("x/(x^2 + 1)", "-x/(x^2 + 1) + 1/(y + 2)"),
            ("(x - y)/(x + 1)", "(x + 1)/(x - y + 3)"),
            ("abs(x - y)/(x + 2)", "1/(x - y)"),
            ("(x^2 - 1)/(y + 1)", "1/(x + 1)"),
        ] {
            let (a, b) = (form(&mut nz, a_src), form(&mut nz, b_src));
            let long = canonical_sum(&mut nz, &a, &b);
            if !nz.sum_cancels_nothing(&a, &b) {
                refused += 1;
            }
            assert_eq!(nz.add(&a, &b), long, "{a_src} + {b_src}");
            let written = crate::parse(&format!("({a_src}) + ({b_src})")).expect("parses");
            same_values(&nz.add(&a, &b).to_expr(), &written);
        }
        // the first and the fourth share a factor or hold an absolute value; the others are
        // coprime sums the shortcut may take (and then gave what `canonical` gives, above)
        assert!(refused >= 2, "{refused} refused");
    }

    // A root of a base written two ways is computed once, and is the root of either.
    #[test]
    fn a_root_of_a_base_written_two_ways_is_shared() {
        let real = Assumptions::real();
        let mut nz = Normalizer::new(&real);
        let one = crate::parse("sqrt((x1 - x2)^2 + (y1 - y2)^2)").expect("parses");
        let other = crate::parse("sqrt((x2 - x1)^2 + (y2 - y1)^2)").expect("parses");
        let first = nz.normalize(&one);
        // remembered under the root of the base's normal expression, which the other base has
        let base = nz.normalize(&crate::parse("(x2 - x1)^2 + (y2 - y1)^2").expect("parses"));
        let key = Expr::pow(base.to_expr(), Expr::rational(1, 2));
        assert!(nz.memo.contains_key(&key), "the root under its base's normal expression");
        let second = nz.normalize(&other);
        assert_eq!(first, second);
        let fresh = Normalizer::new(&real).normalize(&other);
        assert_eq!(second, fresh, "the same normal form as without the shared root");
        same_values(&second.to_expr(), &other);
    }
}
