//! Exact values of calls and powers of constants.

use super::*;

/// The value of a call at constant arguments, where it is exact: rational, a rational
/// multiple of `pi`, or undefined (outside the real domain). `None` leaves the call as it is.
///
/// - `sin`, `cos`, `tan` at multiples of `pi/2` (`tan` undefined at odd ones), and at 0;
/// - `asin`, `acos` at -1, 0, 1 (undefined beyond), `atan` at -1, 0, 1;
/// - `atan2(y, x)` when one of them is 0: undefined at `(0, 0)` (the angle of the zero
///   vector; IEEE's `atan2(0, 0) = 0` would hide the division by zero of its derivative);
/// - `sinh`, `tanh` at 0 (0), `cosh`, `exp` at 0 (1), `log` at 1 (0), undefined at `c <= 0`;
/// - `abs`, `sign`, `step` of every constant, `min`, `max` of two (and of an argument with
///   itself), `if` whose condition compares constants (its value is the branch chosen).
pub(super) fn fold_call(func: Func, args: &[Expr]) -> Option<Expr> {
    match func {
        // the same value either way (where the condition has no value, the input has none:
        // only an undefined point becomes defined)
        Func::If if args[1] == args[2] => return Some(args[1].clone()),
        Func::If => {
            return decided(&args[0]).map(|holds| if holds { args[1].clone() } else { args[2].clone() });
        }
        Func::Min | Func::Max if args[0] == args[1] => return Some(args[0].clone()),
        Func::Min | Func::Max => {
            let (a, b) = (args[0].as_num()?, args[1].as_num()?);
            let first = (a <= b) == (func == Func::Min);
            return Some(if first { args[0].clone() } else { args[1].clone() });
        }
        _ if func.is_condition() => return None,
        _ => {}
    }
    let pi_times = |c: BigRational| Expr::mul(vec![Expr::num(c), Expr::pi()]);
    let half = || BigRational::new(1.into(), 2.into());
    if matches!(func, Func::Sin | Func::Cos | Func::Tan)
        && let Some(c) = pi_multiple(&args[0])
    {
        // the quarter turn k of `c*pi = k*pi/2`
        let twice = &c * BigRational::from_integer(2.into());
        if !twice.is_integer() {
            return None;
        }
        let k: BigInt = (twice.numer() % 4 + 4) % 4;
        let k = k.to_u32().unwrap_or(0);
        return Some(match (func, k) {
            (Func::Sin, 0 | 2) | (Func::Cos, 1 | 3) | (Func::Tan, 0 | 2) => Expr::zero(),
            (Func::Sin, 1) | (Func::Cos, 0) => Expr::one(),
            (Func::Sin, _) | (Func::Cos, _) => Expr::int(-1),
            _ => Expr::undefined(),
        });
    }
    if func == Func::Atan2 {
        let (y, x) = (args[0].as_num()?, args[1].as_num()?);
        return Some(match (y.is_zero(), x.is_zero()) {
            (true, true) => Expr::undefined(),
            (true, false) if x.is_positive() => Expr::zero(),
            (true, false) => Expr::pi(),
            (false, true) if y.is_positive() => pi_times(half()),
            (false, true) => pi_times(-half()),
            (false, false) => return None,
        });
    }
    let n = args[0].as_num()?;
    let zero = n.is_zero();
    let one = n.is_one();
    let minus_one = (-n).is_one();
    Some(match func {
        Func::Sin | Func::Tan | Func::Asin | Func::Atan | Func::Sinh | Func::Tanh if zero => Expr::zero(),
        Func::Cos | Func::Cosh | Func::Exp if zero => Expr::one(),
        Func::Asin | Func::Acos if n.abs() > BigRational::one() => Expr::undefined(),
        Func::Asin if one => pi_times(half()),
        Func::Asin if minus_one => pi_times(-half()),
        Func::Acos if one => Expr::zero(),
        Func::Acos if zero => pi_times(half()),
        Func::Acos if minus_one => Expr::pi(),
        Func::Atan if one => pi_times(BigRational::new(1.into(), 4.into())),
        Func::Atan if minus_one => pi_times(BigRational::new((-1).into(), 4.into())),
        Func::Log if one => Expr::zero(),
        Func::Log if !n.is_positive() => Expr::undefined(),
        Func::Abs => Expr::num(n.abs()),
        Func::Step if zero => Expr::num(half()),
        Func::Step => Expr::int(i64::from(n.is_positive())),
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

/// Whether a condition holds, when it compares rational constants only.
fn decided(condition: &Expr) -> Option<bool> {
    let Kind::Call(func, args) = condition.kind() else { return None };
    Some(match func {
        Func::Less => args[0].as_num()? < args[1].as_num()?,
        Func::LessEq => args[0].as_num()? <= args[1].as_num()?,
        // `and`/`or` decided only when both sides are: a side with no value at a point makes
        // the condition have none there
        Func::And => decided(&args[0])? && decided(&args[1])?,
        Func::Or => {
            let (a, b) = (decided(&args[0])?, decided(&args[1])?);
            a || b
        }
        _ => return None,
    })
}

/// `c` when `e` is `c*pi` for a rational `c` (`pi` itself, `pi/2`, `-3*pi`; `0` is `0*pi`).
fn pi_multiple(e: &Expr) -> Option<BigRational> {
    match e.kind() {
        Kind::Num(n) if n.is_zero() => Some(BigRational::zero()),
        Kind::Pi => Some(BigRational::one()),
        Kind::Mul(fs) if fs.len() == 2 && matches!(fs[1].kind(), Kind::Pi) => fs[0].as_num().cloned(),
        _ => None,
    }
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
