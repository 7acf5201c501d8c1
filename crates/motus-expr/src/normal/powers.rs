//! Powers of normal forms: integer, rational (roots), symbolic.

use super::*;

impl<'a> Normalizer<'a> {
    // ----- powers ----------------------------------------------------------------------

    pub(super) fn opaque_pow(&mut self, base: &NormalForm, x: &Expr) -> NormalForm {
        NormalForm::from_poly(Poly::kernel(Expr::pow(base.to_expr(), x.clone())))
    }

    pub(super) fn symbolic_power(&mut self, base: &NormalForm, x: &NormalForm) -> NormalForm {
        if base.is_undefined() || x.is_undefined() {
            return NormalForm::undefined();
        }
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
    pub(super) fn rational_power(&mut self, base: &NormalForm, n: &BigRational, x: &Expr) -> NormalForm {
        let p = n.numer().to_i32();
        let q = n.denom().to_u32();
        let (Some(p), Some(q)) = (p, q) else {
            return self.opaque_pow(base, x);
        };
        if base.num.len() > MAX_ROOT_TERMS || base.den.len() > MAX_ROOT_TERMS {
            return self.opaque_pow(base, x); // a root of a huge polynomial stays whole
        }
        if base.is_undefined() {
            return NormalForm::undefined();
        }
        if base.is_zero() {
            return if p > 0 { NormalForm::q(Q::zero()) } else { NormalForm::undefined() };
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
            // the root `base^(1/q)` is the kernel, raised to `p` (a kernel `base^(-1/2)` would
            // be a second form of `1/sqrt(base)`, which `to_expr` of the quotient builds)
            let root = self.root_kernel(base, &Expr::rational(1, i64::from(q)));
            return self.powi(&root, p);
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
        let mut kept = Mono::new();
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
                    // k^(w + r/d) with 0 < r < d = k^w * (k^(1/d))^r: the kernel is the root
                    // `k^(1/d)` (a power `k^(-1/2)` or `k^(3/4)` as a kernel of its own would
                    // be another form of the same value, and not reduced by the relation)
                    let kn = NormalForm::from_poly(Poly::kernel(k.clone()));
                    let whole = ex.floor();
                    let frac = &ex - &whole;
                    let d = frac.denom().to_i64().unwrap_or(i64::MAX);
                    let r = frac.numer().to_i32().unwrap_or(1);
                    let w = self.powi(&kn, whole.to_i32().unwrap_or(0));
                    let root = self.root_kernel(&kn, &Expr::rational(1, d));
                    let f = self.powi(&root, r);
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
        // a square factor comes out of a square root: sqrt(w^2*v) = abs(w)*sqrt(v)
        // (`sqrt(x'^2 + 2*V*x' + V^2) = abs(x' + V)`), when `v` is known nonnegative: where
        // w = 0 and v < 0 the root has the value 0 and `sqrt(v)` none
        if q == 2
            && let Some((w, v)) = square_factor(&rest)
            && self.assumptions.proves_nonnegative(&v.to_expr())
        {
            let w = NormalForm::from_poly(w);
            let abs_w = self.abs(&w);
            let part = self.powi(&abs_w, p);
            result = self.mul(&result, &part);
            let v = NormalForm::from_poly(v);
            let root_v = self.rational_power(&v, n, x);
            return self.mul(&result, &root_v);
        }
        let rest = NormalForm::from_poly(rest);
        let root = self.root_kernel(&rest, &Expr::rational(1, i64::from(q)));
        let part = self.powi(&root, p);
        self.mul(&result, &part)
    }

    /// The kernel `base^(1/q)`.
    pub(super) fn root_kernel(&mut self, base: &NormalForm, unit: &Expr) -> NormalForm {
        let k = Expr::pow(base.to_expr(), unit.clone());
        if let Kind::Num(_) = k.kind() {
            return self.normalize(&k);
        }
        NormalForm::from_poly(Poly::kernel(k))
    }

    /// `c^(p/q)` for a rational `c`, with perfect powers taken out of the root.
    pub(super) fn constant_root(&mut self, c: &BigRational, p: i32, q: u32) -> NormalForm {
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
}
