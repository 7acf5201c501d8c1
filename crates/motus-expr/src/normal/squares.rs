//! Square factors of polynomials (kernels as independent variables), for roots of perfect
//! squares: `sqrt(w^2*v) = abs(w)*sqrt(v)` for real `w`, an identity wherever the root is
//! defined. Every factor found is verified by exact multiplication or division in the free
//! ring, so the identity holds for any values of the kernels.

use super::*;

/// Polynomials longer than this are not searched for square factors (the search is a few gcds
/// of the polynomial and its derivatives: cheap at these sizes, not beyond).
const MAX_SQUARE_TERMS: usize = 64;

/// `w` with `w^2 = f` exactly, when `f` (nonnegative exponents, at least two terms) is the
/// square of a polynomial: term by term from the leading one, `f - w^2` tracked as `w` grows
/// (each new term is the leading term of the remainder over twice the leading term of `w`, so
/// it is strictly smaller than the terms before it and the search ends).
pub(super) fn perfect_square_root(f: &Poly) -> Option<Poly> {
    if f.len() < 2 || f.len() > MAX_SQUARE_TERMS {
        return None;
    }
    let (lm, lc) = f.leading()?;
    if lc.is_negative() || lm.iter().any(|(_, e)| *e < 0 || e % 2 != 0) {
        return None;
    }
    let root_c = rational_sqrt(lc)?;
    let lead_m: Mono = lm.iter().map(|(k, e)| (k.clone(), e / 2)).collect();
    let twice_lead = root_c.mul(&Q::int(2));
    let mut w = Poly::monomial(lead_m.clone(), root_c.clone());
    let mut last = lead_m.clone();
    let mut r = f.clone();
    r.add_term(mono_mul(&lead_m, &lead_m), root_c.mul(&root_c).neg());
    // a bound on the terms of `w` (a longer one is not searched for: `None`, still sound)
    for _ in 0..=2 * f.len() {
        let Some((rm, rc)) = r.leading() else { return Some(w) };
        if !mono_divides(&lead_m, rm) {
            return None;
        }
        let tm = mono_mul(rm, &mono_inv(&lead_m));
        if tm.iter().any(|(_, e)| *e < 0) || grlex(&tm, &last) != Ordering::Less {
            return None;
        }
        let tc = rc.div(&twice_lead);
        // r -= 2*w*t + t^2
        r.add_assign(&w.mul_mono(&tm, &tc.mul(&Q::int(-2))));
        r.add_term(mono_mul(&tm, &tm), tc.mul(&tc).neg());
        w.add_term(tm.clone(), tc);
        last = tm;
        count_work(w.len());
    }
    None
}

/// `(w, v)` with `f = w^2 * v` and `w` not constant, found from the common factors of `f` and
/// its partial derivatives (a square factor of `f` divides `gcd(f, df/dx)`): `None` when none
/// is found within the limits (then `f` may still have one).
pub(super) fn square_factor(f: &Poly) -> Option<(Poly, Poly)> {
    square_factor_with(f, true)
}

/// [`square_factor`]; with `stop_when_square_free`, the search ends at the first derivative
/// proved coprime with `f` (debug builds check that the whole search finds nothing then).
fn square_factor_with(f: &Poly, stop_when_square_free: bool) -> Option<(Poly, Poly)> {
    if f.len() < 2 || f.len() > MAX_SQUARE_TERMS {
        return None;
    }
    if let Some(w) = perfect_square_root(f) {
        return Some((w, Poly::one()));
    }
    // the kernels of degree at least 2 in f, in their order (deterministic)
    let mut kernels: Vec<(&Expr, i32)> = Vec::new();
    for (k, e) in f.terms.keys().flatten() {
        if *e < 0 {
            return None;
        }
        match kernels.iter_mut().find(|(kk, _)| *kk == k) {
            Some((_, d)) => *d = (*d).max(*e),
            None => kernels.push((k, *e)),
        }
    }
    kernels.sort();
    for (x, degree) in kernels {
        if degree < 2 {
            continue;
        }
        // a = gcd(f, df/dx) holds every repeated factor in x, and the factors of f free of x:
        // for f = w^2*v (v square-free) a = w*v1, v1 | v, so w is a or gcd(a, f/a). Any
        // square factor w^2 (w in x or not) leaves w in df/dx = w*(2*v*dw/dx + w*dv/dx): when
        // f and df/dx are proved coprime, f is square-free and no other kernel can find one
        // (a spring's squared length, six kernels of degree 2: one gcd, not six)
        let a = match super::gcd::common_factor(f, &derivative(f, x)) {
            CommonFactor::Coprime if stop_when_square_free => {
                #[cfg(debug_assertions)]
                {
                    let work = term_work();
                    assert!(
                        square_factor_with(f, false).is_none(),
                        "a square factor of a square-free polynomial"
                    );
                    restore_term_work(work);
                }
                return None;
            }
            CommonFactor::Coprime | CommonFactor::Unknown => continue,
            CommonFactor::Found(f_over_a, _) => match factor_of_cofactor(f, &f_over_a) {
                Some(a) => a,
                None => continue,
            },
        };
        let mut candidates = vec![a.clone()];
        if let Some(rest) = f.exact_div(&a)
            && let Some(b) = shared_factor(&a, &rest)
        {
            candidates.push(b);
        }
        for g in candidates {
            let square = g.mul_raw(&g);
            if let Some(v) = f.exact_div(&square) {
                // the rest may hold another square factor
                return Some(match square_factor(&v) {
                    Some((w2, v2)) => (g.mul_raw(&w2), v2),
                    None => (g, v),
                });
            }
        }
    }
    None
}

/// A non-constant common factor of `a` and `b` (verified: it divides `a` exactly), if the gcd
/// finds one.
fn shared_factor(a: &Poly, b: &Poly) -> Option<Poly> {
    if b.is_zero() {
        return None;
    }
    let (a_over_g, _) = cancel_common_factor(a, b)?;
    factor_of_cofactor(a, &a_over_g)
}

/// `g = a/a_over_g` when it divides exactly and is not constant.
fn factor_of_cofactor(a: &Poly, a_over_g: &Poly) -> Option<Poly> {
    let g = a.exact_div(a_over_g)?;
    (g.as_constant().is_none()).then_some(g)
}

/// `df/dx` with the kernel `x` as an independent variable.
fn derivative(f: &Poly, x: &Expr) -> Poly {
    let terms: Vec<(Mono, Q)> = f
        .terms
        .iter()
        .filter_map(|(m, c)| {
            let i = m.iter().position(|(k, _)| k == x)?;
            let e = m[i].1;
            let mut dm = m.clone();
            dm[i].1 -= 1;
            if dm[i].1 == 0 {
                dm.remove(i);
            }
            Some((dm, c.mul(&Q::int(i64::from(e)))))
        })
        .collect();
    Poly { terms: Terms::from_sum(terms) }
}

/// The rational square root of a nonnegative rational, if it is one.
fn rational_sqrt(c: &Q) -> Option<Q> {
    let c = c.to_big();
    let (n, d) = (c.numer(), c.denom());
    let (rn, rd) = (n.sqrt(), d.sqrt());
    (&rn * &rn == *n && &rd * &rd == *d).then(|| Q::from_big(BigRational::new(rn, rd)))
}
