//! `abs(u)/u = sign(u)`: an absolute value over its own argument becomes a sign. The identity
//! `abs(u) = u*sign(u)` holds for every real `u`; it is used only where it lets `u` cancel
//! against the denominator, so the result is defined wherever the quotient was (and at
//! `u = 0` too).

use super::*;

impl<'a> Normalizer<'a> {
    /// The numerator `num` of `num/den` with each `abs(u)` whose argument divides the
    /// denominator written `u*sign(u)` (then the gcd cancels `u`), and each `abs(k)*k^e`
    /// (`k` a kernel, `e < 0`) written `sign(k)*k^(e + 1)`. Reduced like `num`.
    pub(super) fn abs_over_argument(&mut self, num: Poly, den: &Poly) -> Poly {
        let mut kernels: Vec<Expr> = Vec::new();
        for (k, _) in num.terms.keys().flatten() {
            if matches!(k.kind(), Kind::Call(Func::Abs, _)) && !kernels.contains(k) {
                kernels.push(k.clone());
            }
        }
        if kernels.is_empty() {
            return num;
        }
        kernels.sort();
        let mut num = num;
        let mut changed = false;
        for abs_k in kernels {
            let Kind::Call(Func::Abs, a) = abs_k.kind() else { continue };
            let u = self.normalize(&a[0]);
            if !u.den.is_one() || u.is_undefined() {
                continue;
            }
            let sign = self.sign(&u);
            if !sign.den.is_one() {
                continue;
            }
            if let Some((k, _)) = single_kernel(&u).filter(|(_, p)| p.is_one()) {
                // abs(k)*k^e = sign(k)*k^(e + 1) for e < 0
                let over_k = |m: &Mono| {
                    m.iter().any(|(kk, e)| *kk == abs_k && *e == 1)
                        && m.iter().any(|(kk, e)| *kk == k && *e < 0)
                };
                if !num.terms.keys().any(over_k) {
                    continue;
                }
                let mut terms: Vec<(Mono, Q)> = Vec::with_capacity(num.len());
                for (m, c) in num.terms {
                    if !over_k(&m) {
                        terms.push((m, c));
                        continue;
                    }
                    let mut rest: Mono = Vec::with_capacity(m.len());
                    for (kk, e) in m {
                        if kk == abs_k {
                            continue;
                        }
                        if kk == k {
                            if e + 1 != 0 {
                                rest.push((kk, e + 1));
                            }
                        } else {
                            rest.push((kk, e));
                        }
                    }
                    for (sm, sc) in &sign.num.terms {
                        terms.push((mono_mul(&rest, sm), c.mul(sc)));
                    }
                }
                num = Poly { terms: Terms::from_sum(terms) };
                changed = true;
            } else if u.num.len() >= 2 && den.len() >= 2 && den.exact_div(&u.num).is_some() {
                // abs(u) = u*sign(u), with u a factor of the denominator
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
                out.add_assign(&Poly { terms: Terms::from_sum(plain) });
                num = out;
                changed = true;
            }
        }
        if changed { self.reduce(num) } else { num }
    }
}

/// Whether a kernel of `p` is an absolute value.
pub(super) fn has_abs_kernel(p: &Poly) -> bool {
    p.terms.keys().flatten().any(|(k, _)| matches!(k.kind(), Kind::Call(Func::Abs, _)))
}
