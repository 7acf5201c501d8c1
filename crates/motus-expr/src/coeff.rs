//! Exact rational coefficients with a fast path: a reduced `i64/i64` when it fits, a
//! `BigRational` otherwise. The normal form does almost all of its arithmetic on tiny
//! coefficients, where the gcd and the allocation of `BigRational` dominate.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::cmp::Ordering;

/// An exact rational. Canonical: `Small` whenever the reduced value fits, so derived equality
/// and hashing are value equality.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Q {
    /// `n/d` reduced, `d > 0`.
    Small(i64, i64),
    Big(BigRational),
}

fn gcd(mut a: i128, mut b: i128) -> i128 {
    a = a.abs();
    b = b.abs();
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

impl Q {
    pub fn zero() -> Q {
        Q::Small(0, 1)
    }

    pub fn one() -> Q {
        Q::Small(1, 1)
    }

    pub fn int(n: i64) -> Q {
        Q::Small(n, 1)
    }

    fn from_i128(n: i128, d: i128) -> Q {
        debug_assert!(d != 0);
        let g = gcd(n, d);
        let (mut n, mut d) = if g > 1 { (n / g, d / g) } else { (n, d) };
        if d < 0 {
            n = -n;
            d = -d;
        }
        match (i64::try_from(n), i64::try_from(d)) {
            (Ok(n), Ok(d)) => Q::Small(n, d),
            _ => Q::Big(BigRational::new(BigInt::from(n), BigInt::from(d))),
        }
    }

    /// An integer (what [`Q::from_i128`] gives for `n/1`, without the gcd).
    fn from_integer(n: i128) -> Q {
        match i64::try_from(n) {
            Ok(n) => Q::Small(n, 1),
            Err(_) => Q::Big(BigRational::from_integer(BigInt::from(n))),
        }
    }

    pub fn from_big(b: BigRational) -> Q {
        match (b.numer().to_i64(), b.denom().to_i64()) {
            (Some(n), Some(d)) => Q::Small(n, d),
            _ => Q::Big(b),
        }
    }

    pub fn to_big(&self) -> BigRational {
        match self {
            Q::Small(n, d) => BigRational::new_raw(BigInt::from(*n), BigInt::from(*d)),
            Q::Big(b) => b.clone(),
        }
    }

    /// Bits of numerator plus denominator: the size of the coefficient.
    pub fn bits(&self) -> u64 {
        match self {
            Q::Small(n, d) => {
                u64::from(64 - n.unsigned_abs().leading_zeros()) + u64::from(64 - d.leading_zeros())
            }
            Q::Big(b) => b.numer().bits() + b.denom().bits(),
        }
    }

    pub fn is_zero(&self) -> bool {
        matches!(self, Q::Small(0, _))
    }

    pub fn is_one(&self) -> bool {
        matches!(self, Q::Small(1, 1))
    }

    pub fn is_negative(&self) -> bool {
        match self {
            Q::Small(n, _) => *n < 0,
            Q::Big(b) => b.is_negative(),
        }
    }

    pub fn abs(&self) -> Q {
        if self.is_negative() { self.neg() } else { self.clone() }
    }

    pub fn neg(&self) -> Q {
        match self {
            Q::Small(n, d) => Q::from_i128(-i128::from(*n), i128::from(*d)),
            Q::Big(b) => Q::from_big(-b),
        }
    }

    /// `1/self`; the caller guarantees `self != 0`.
    pub fn recip(&self) -> Q {
        match self {
            Q::Small(n, d) => Q::from_i128(i128::from(*d), i128::from(*n)),
            Q::Big(b) => Q::from_big(b.recip()),
        }
    }

    pub fn add(&self, o: &Q) -> Q {
        match (self, o) {
            (Q::Small(a, 1), Q::Small(c, 1)) => Q::from_integer(i128::from(*a) + i128::from(*c)),
            (Q::Small(a, b), Q::Small(c, d)) => {
                let (a, b, c, d) = (i128::from(*a), i128::from(*b), i128::from(*c), i128::from(*d));
                if b == d { Q::from_i128(a + c, b) } else { Q::from_i128(a * d + c * b, b * d) }
            }
            _ => Q::from_big(self.to_big() + o.to_big()),
        }
    }

    pub fn mul(&self, o: &Q) -> Q {
        match (self, o) {
            (Q::Small(a, 1), Q::Small(c, 1)) => Q::from_integer(i128::from(*a) * i128::from(*c)),
            (Q::Small(a, b), Q::Small(c, d)) => {
                Q::from_i128(i128::from(*a) * i128::from(*c), i128::from(*b) * i128::from(*d))
            }
            _ => Q::from_big(self.to_big() * o.to_big()),
        }
    }

    pub fn div(&self, o: &Q) -> Q {
        self.mul(&o.recip())
    }
}

impl Ord for Q {
    fn cmp(&self, o: &Q) -> Ordering {
        match (self, o) {
            (Q::Small(a, b), Q::Small(c, d)) => {
                (i128::from(*a) * i128::from(*d)).cmp(&(i128::from(*c) * i128::from(*b)))
            }
            _ => self.to_big().cmp(&o.to_big()),
        }
    }
}

impl PartialOrd for Q {
    fn partial_cmp(&self, o: &Q) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

impl From<&BigRational> for Q {
    fn from(b: &BigRational) -> Q {
        Q::from_big(b.clone())
    }
}

impl Zero for Q {
    fn zero() -> Q {
        Q::zero()
    }
    fn is_zero(&self) -> bool {
        Q::is_zero(self)
    }
}

impl std::ops::Add for Q {
    type Output = Q;
    fn add(self, o: Q) -> Q {
        Q::add(&self, &o)
    }
}

impl One for Q {
    fn one() -> Q {
        Q::one()
    }
}

impl std::ops::Mul for Q {
    type Output = Q;
    fn mul(self, o: Q) -> Q {
        Q::mul(&self, &o)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_and_big_agree() {
        let a = Q::Small(i64::MAX, 3);
        let b = Q::Small(i64::MAX - 1, 7);
        let sum = a.add(&b);
        assert_eq!(sum.to_big(), a.to_big() + b.to_big());
        assert!(matches!(sum, Q::Big(_)));
        let back = sum.add(&b.neg());
        assert_eq!(back, a, "a big result that fits again is small again");
        assert_eq!(Q::int(2).mul(&Q::Small(1, 2)), Q::one());
        assert_eq!(Q::Small(i64::MIN, 1).neg().to_big(), -Q::Small(i64::MIN, 1).to_big());
        assert!(Q::Small(-1, 2) < Q::Small(1, 3));
    }
}
