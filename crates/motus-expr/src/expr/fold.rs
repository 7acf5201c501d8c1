//! Exact values of calls and powers of constants.

use super::*;

pub(super) fn fold_call(func: Func, args: &[Expr]) -> Option<Expr> {
    let n = args[0].as_num()?;
    let zero = n.is_zero();
    Some(match func {
        Func::Sin | Func::Tan | Func::Asin | Func::Atan | Func::Sinh | Func::Tanh if zero => Expr::zero(),
        Func::Cos | Func::Cosh | Func::Exp if zero => Expr::one(),
        Func::Log if n.is_one() => Expr::zero(),
        Func::Abs => Expr::num(n.abs()),
        Func::Sign => Expr::int(if zero {
            0
        } else if n.is_positive() {
            1
        } else {
            -1
        }),
        _ => return None,
    })
}

/// `b^e` for rationals, when the result is rational: integer exponents always (except `0^-n`),
/// rational exponents when numerator and denominator are perfect powers and `b >= 0`.
pub(crate) fn fold_rational_power(b: &BigRational, e: &BigRational) -> Option<BigRational> {
    if b.is_zero() {
        return if e.is_positive() { Some(BigRational::zero()) } else { None };
    }
    let p = e.numer().to_i32()?;
    let q = e.denom().to_u32()?;
    let base = if q == 1 {
        b.clone()
    } else {
        if b.is_negative() {
            return None;
        }
        let n = exact_root(b.numer(), q)?;
        let d = exact_root(b.denom(), q)?;
        BigRational::new(n, d)
    };
    // Keep constants small; the expression stays symbolic. Both the exponent and the size of
    // the result are bounded: `((2^4096)^4096)^4096` must not try to allocate gigabytes.
    let base_bits = base.numer().bits() + base.denom().bits();
    let result_bits = base_bits.saturating_mul(u64::from(p.unsigned_abs()));
    if p.unsigned_abs() > 4096 || result_bits > 1 << 16 {
        return None;
    }
    let v = num_traits::pow::Pow::pow(&base, p);
    Some(v)
}

pub(super) fn exact_root(n: &BigInt, q: u32) -> Option<BigInt> {
    let r = n.nth_root(q);
    if num_traits::pow::Pow::pow(&r, q) == *n { Some(r) } else { None }
}
