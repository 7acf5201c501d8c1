//! `abs(u)/u = sign(u)`: an absolute value over its own argument becomes a sign. The identity
//! `abs(u) = u*sign(u)` holds for every real `u`; it is used only where it lets `u` cancel
//! against the denominator, so the result is defined wherever the quotient was (and at
//! `u = 0` too). Products of a sign and an absolute value of one argument are reduced by
//! identities that hold everywhere (`sign(u)*abs(u) = u`).

use super::*;

impl<'a> Normalizer<'a> {
    /// `num` with the products of signs and absolute values of one argument reduced, each an
    /// identity for every real `u`: `sign(u)*abs(u) = u`, `sign(u)^3 = sign(u)`, and
    /// `abs(k)*k^e = sign(k)*k^(e + 1)` for a kernel `k` and `e < 0` (`abs(x)/x = sign(x)`).
    /// Reduced like `num`.
    pub(super) fn sign_products(&mut self, num: Poly) -> Poly {
        if !num.terms.keys().flatten().any(|(k, _)| matches!(k.kind(), Kind::Call(Func::Abs | Func::Sign, _)))
        {
            return num;
        }
        let mut terms: Vec<(Mono, Q)> = Vec::with_capacity(num.len());
        let mut changed = false;
        for (m, c) in num.terms {
            match self.sign_product(&m) {
                Some(p) => {
                    changed = true;
                    terms.extend(p.terms.into_iter().map(|(pm, pc)| (pm, pc.mul(&c))));
                }
                None => terms.push((m, c)),
            }
        }
        if !changed {
            return Poly { terms: Terms::from_sorted(terms) };
        }
        let p = Poly { terms: Terms::from_sum(terms) };
        let p = self.reduce(p);
        // a product may meet another (u contains a sign of its own): until none is left
        self.sign_products(p)
    }

    /// The monomial `m` rewritten by one of the rules of [`Self::sign_products`], if one applies.
    fn sign_product(&mut self, m: &Mono) -> Option<Poly> {
        for (i, (k, e)) in m.iter().enumerate() {
            match k.kind() {
                Kind::Call(Func::Sign, _) if *e >= 3 => {
                    let mut rest = m.clone();
                    rest[i].1 -= 2;
                    return Some(Poly::monomial(rest, Q::one()));
                }
                Kind::Call(Func::Sign, a) if *e >= 1 => {
                    let abs = Expr::call1(Func::Abs, a[0].clone());
                    let Some(j) = m.iter().position(|(kk, ee)| *kk == abs && *ee >= 1) else { continue };
                    // sign(u)^e*abs(u) = sign(u)^(e - 1)*u
                    let u = self.normalize(&a[0]);
                    if !u.den.is_one() {
                        continue;
                    }
                    let mut rest = m.clone();
                    rest[i].1 -= 1;
                    rest[j].1 -= 1;
                    rest.retain(|(_, ee)| *ee != 0);
                    return Some(u.num.mul_mono(&rest, &Q::one()));
                }
                Kind::Call(Func::Abs, a) if *e == 1 => {
                    // abs(k)*k^e = sign(k)*k^(e + 1) for e < 0
                    let Some(j) = m.iter().position(|(kk, ee)| *kk == a[0] && *ee < 0) else { continue };
                    let sign = self.sign(&NormalForm::from_poly(Poly::kernel(a[0].clone())));
                    if !sign.den.is_one() {
                        continue;
                    }
                    let mut rest = m.clone();
                    rest[j].1 += 1;
                    rest.remove(i);
                    rest.retain(|(_, ee)| *ee != 0);
                    return Some(sign.num.mul_mono(&rest, &Q::one()));
                }
                _ => {}
            }
        }
        None
    }

    /// `num` with each `abs(u)` whose argument `u` (several terms) divides `den` written
    /// `u*sign(u)`, so that `u` cancels: `None` when there is none. Used after exact division
    /// failed, so `sign(u)*u` is not made where `u` cancels without it.
    pub(super) fn abs_over_factor(&mut self, num: &Poly, den: &Poly) -> Option<Poly> {
        if den.len() < 2 || !has_abs_kernel(num) {
            return None;
        }
        let mut kernels: Vec<Expr> = Vec::new();
        for (k, _) in num.terms.keys().flatten() {
            if matches!(k.kind(), Kind::Call(Func::Abs, _)) && !kernels.contains(k) {
                kernels.push(k.clone());
            }
        }
        kernels.sort();
        let mut num = num.clone();
        let mut changed = false;
        for abs_k in kernels {
            let Kind::Call(Func::Abs, a) = abs_k.kind() else { continue };
            let u = self.normalize(&a[0]);
            if !u.den.is_one() || u.num.len() < 2 || den.exact_div(&u.num).is_none() {
                continue;
            }
            let sign = self.sign(&u);
            if !sign.den.is_one() {
                continue;
            }
            let u_sign = u.num.mul_raw(&sign.num);
            let mut out = Poly::zero();
            let mut plain: Vec<(Mono, Q)> = Vec::new();
            for (m, c) in num.terms {
                match m.iter().position(|(kk, e)| *kk == abs_k && *e == 1) {
                    Some(i) => {
                        let mut rest = m;
                        rest.remove(i);
                        out.add_assign(&u_sign.mul_mono(&rest, &c));
                    }
                    None => plain.push((m, c)),
                }
            }
            out.add_assign(&Poly { terms: Terms::from_sorted(plain) });
            num = out;
            changed = true;
        }
        changed.then(|| self.reduce(num))
    }
}

/// Whether a kernel of `p` is an absolute value.
pub(super) fn has_abs_kernel(p: &Poly) -> bool {
    p.terms.keys().flatten().any(|(k, _)| matches!(k.kind(), Kind::Call(Func::Abs, _)))
}
