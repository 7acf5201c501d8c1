//! Signs proved from the structure of an expression and the assumptions (positive
//! parameters): a sum of nonnegative terms with one positive term is positive (`(1/l1 -
//! 1/l2)^2 + m2/m1 > 0`), a square is nonnegative, a root is nonnegative where it is defined,
//! and a sum linear in one root, `A + B*sqrt(R)`, has the sign of `A^2 - B^2*R` (or of its
//! negation) when `A` and `B` have opposite signs: `A > 0 > B` gives `A + B*sqrt(R) > 0`
//! exactly when `A^2 > B^2*R`, both sides being nonnegative. That last step is what proves a
//! double pendulum's hanging frequencies real, `(l1 + l2)*(m1 + m2) > sqrt(R)`, for every
//! positive length and mass.
//!
//! Every result holds wherever the expression is defined (a root of a negative number, a
//! division by zero are not values); `Unknown` is always a sound answer.

use motus_expr::{Assumptions, BigRational, Expr, Kind};
use num_traits::{Signed, Zero};

/// What is proved of the sign of an expression, wherever it is defined.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Bound {
    Zero,
    Positive,
    Negative,
    Nonnegative,
    Nonpositive,
    Unknown,
}

impl Bound {
    fn at_least_zero(self) -> bool {
        matches!(self, Bound::Zero | Bound::Positive | Bound::Nonnegative)
    }

    fn at_most_zero(self) -> bool {
        matches!(self, Bound::Zero | Bound::Negative | Bound::Nonpositive)
    }

    fn negated(self) -> Bound {
        match self {
            Bound::Positive => Bound::Negative,
            Bound::Negative => Bound::Positive,
            Bound::Nonnegative => Bound::Nonpositive,
            Bound::Nonpositive => Bound::Nonnegative,
            b => b,
        }
    }

    fn times(self, other: Bound) -> Bound {
        use Bound::*;
        match (self, other) {
            (Zero, _) | (_, Zero) => Zero,
            (Unknown, _) | (_, Unknown) => Unknown,
            (Positive, b) => b,
            (Negative, b) => b.negated(),
            (Nonnegative, b) => {
                if b.at_least_zero() {
                    Nonnegative
                } else {
                    Nonpositive
                }
            }
            (Nonpositive, b) => {
                if b.at_least_zero() {
                    Nonpositive
                } else {
                    Nonnegative
                }
            }
        }
    }

    /// The sign of a sum of terms bounded by `self` and `other`.
    fn plus(self, other: Bound) -> Bound {
        use Bound::*;
        match (self, other) {
            (Zero, b) | (b, Zero) => b,
            (Positive, b) | (b, Positive) if b.at_least_zero() => Positive,
            (Negative, b) | (b, Negative) if b.at_most_zero() => Negative,
            (Nonnegative, Nonnegative) => Nonnegative,
            (Nonpositive, Nonpositive) => Nonpositive,
            _ => Unknown,
        }
    }
}

/// How deep the root comparison may nest (`A^2 - B^2*R` may hold a root of its own).
const ROOT_DEPTH: u8 = 2;

/// The sign of `e` proved from its structure and the assumptions. `normal` writes an
/// expression in the normal form (the comparison of a root with the rest of its sum is
/// decided on the normal form of `A^2 - B^2*R`).
pub(crate) fn bound(a: &Assumptions, e: &Expr, normal: &mut dyn FnMut(&Expr) -> Expr) -> Bound {
    bound_at(a, e, normal, ROOT_DEPTH)
}

/// [`bound`], and where it proves nothing, [`bound`] of the normal form (where a root is a
/// factor of the terms of one expanded sum, for the comparison).
pub(crate) fn proved_bound(a: &Assumptions, e: &Expr, normal: &mut dyn FnMut(&Expr) -> Expr) -> Bound {
    match bound(a, e, normal) {
        Bound::Unknown => {
            let n = normal(e);
            bound(a, &n, normal)
        }
        b => b,
    }
}

fn bound_at(a: &Assumptions, e: &Expr, normal: &mut dyn FnMut(&Expr) -> Expr, depth: u8) -> Bound {
    match e.kind() {
        Kind::Num(n) => number_bound(n),
        Kind::Pi => Bound::Positive,
        Kind::Sym(s) if a.is_positive(*s) => Bound::Positive,
        Kind::Sym(_) | Kind::Undefined => Bound::Unknown,
        Kind::Mul(fs) => fs.iter().fold(Bound::Positive, |acc, f| acc.times(bound_at(a, f, normal, depth))),
        Kind::Add(ts) => {
            let plain = ts.iter().fold(Bound::Zero, |acc, t| acc.plus(bound_at(a, t, normal, depth)));
            if plain != Bound::Unknown || depth == 0 {
                return plain;
            }
            root_comparison(a, ts, normal, depth).unwrap_or(Bound::Unknown)
        }
        Kind::Pow(b, x) => power_bound(bound_at(a, b, normal, depth), x),
        Kind::Call(motus_expr::Func::Exp | motus_expr::Func::Cosh, _) => Bound::Positive,
        Kind::Call(motus_expr::Func::Abs, _) => Bound::Nonnegative,
        Kind::Call(..) => Bound::Unknown,
    }
}

fn number_bound(n: &BigRational) -> Bound {
    if n.is_zero() {
        Bound::Zero
    } else if n.is_positive() {
        Bound::Positive
    } else {
        Bound::Negative
    }
}

/// `b^x` from what is known of `b`: a positive base gives a positive power; an even integer
/// power is nonnegative (positive for a base of known sign, which is then nonzero where the
/// power is defined); a root (even denominator) is nonnegative where defined; an odd power
/// keeps the sign of its base.
fn power_bound(base: Bound, x: &Expr) -> Bound {
    if base == Bound::Positive {
        return Bound::Positive;
    }
    let Some(k) = x.as_num() else { return Bound::Unknown };
    let even = |n: &motus_expr::BigInt| (n % 2u32).is_zero();
    if k.is_integer() {
        if even(k.numer()) {
            return if matches!(base, Bound::Negative) { Bound::Positive } else { Bound::Nonnegative };
        }
        // (a negative power of a nonnegative base is defined only where the base is nonzero)
        return match base {
            Bound::Nonnegative if k.is_negative() => Bound::Positive,
            Bound::Nonpositive if k.is_negative() => Bound::Negative,
            b => b,
        };
    }
    if even(k.denom()) {
        // a real root: defined for a nonnegative base only, and nonnegative
        return if k.is_negative() { Bound::Positive } else { Bound::Nonnegative };
    }
    Bound::Unknown
}

/// A sum linear in one square root, `A + B*sqrt(R)` (`A`, `B` free of it): with `A` and `B`
/// of opposite proved signs, its sign is the sign of `A^2 - B^2*R` when `A > 0` (then
/// `A + B*sqrt(R) > 0` iff `A > |B|*sqrt(R)` iff `A^2 > B^2*R`), of `B^2*R - A^2` when `A < 0`;
/// whatever the sign of `A`, the sign of `B` when `A^2 - B^2*R < 0` (the root's term is the
/// larger in magnitude: an eigenvalue `(T + sqrt(T^2 - 4*D))/2` of a negative determinant `D`).
/// `None` when the sum is not of that shape or a sign is not proved.
fn root_comparison(
    a: &Assumptions,
    terms: &[Expr],
    normal: &mut dyn FnMut(&Expr) -> Expr,
    depth: u8,
) -> Option<Bound> {
    let half = BigRational::new(1.into(), 2.into());
    let is_root = |f: &Expr| matches!(f.kind(), Kind::Pow(_, x) if x.as_num() == Some(&half));
    let root = terms.iter().flat_map(factors).find(|f| is_root(f))?;
    let Kind::Pow(radicand, _) = root.kind() else { return None };
    let (mut rest, mut along) = (Vec::new(), Vec::new());
    for t in terms {
        let fs = factors(t);
        let hits = fs.iter().filter(|f| **f == root).count();
        if hits == 1 {
            along.push(Expr::mul(fs.into_iter().filter(|f| *f != root).collect()));
        } else if hits == 0 && !holds(t, &root) {
            rest.push(t.clone());
        } else {
            return None;
        }
    }
    let (rest, along) = (Expr::add(rest), Expr::add(along));
    let (sign_rest, sign_along) =
        (bound_at(a, &rest, normal, depth - 1), bound_at(a, &along, normal, depth - 1));
    let difference = normal(&(Expr::powi(rest, 2) - Expr::powi(along, 2) * radicand.clone()));
    let sign_difference = bound_at(a, &difference, normal, depth - 1);
    // `B^2*R > A^2` puts `|B|*sqrt(R)` above `|A|`: the sum has the sign of `B`, whatever
    // the sign of `A` (a nonnegative `B` is then nonzero)
    if sign_difference == Bound::Negative {
        if sign_along.at_least_zero() && sign_along != Bound::Zero {
            return Some(Bound::Positive);
        }
        if sign_along.at_most_zero() && sign_along != Bound::Zero {
            return Some(Bound::Negative);
        }
    }
    match (sign_rest, sign_along) {
        (Bound::Positive, s) if s.at_most_zero() => strict(sign_difference),
        (Bound::Negative, s) if s.at_least_zero() => strict(sign_difference).map(Bound::negated),
        _ => None,
    }
}

/// Only a strict sign of `A^2 - B^2*R` decides the comparison.
fn strict(b: Bound) -> Option<Bound> {
    matches!(b, Bound::Positive | Bound::Negative).then_some(b)
}

fn factors(t: &Expr) -> Vec<Expr> {
    match t.kind() {
        Kind::Mul(fs) => fs.to_vec(),
        _ => vec![t.clone()],
    }
}

/// Whether `sub` occurs in `e`.
fn holds(e: &Expr, sub: &Expr) -> bool {
    let mut found = false;
    e.visit(&mut |x| found |= x == sub);
    found
}

#[cfg(test)]
mod tests;
