//! Per-symbol assumptions. Every symbol is real; a caller may declare some positive (physical
//! parameters such as a length or a mass), which licenses identities like `sqrt(l^2) = l`
//! that are false for a negative `l`.

use std::collections::BTreeSet;

use crate::{Expr, Kind, Symbol};

/// What is known about the symbols of an expression. Real by default.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Assumptions {
    positive: BTreeSet<Symbol>,
}

impl Assumptions {
    /// Every symbol real, none known positive.
    pub fn real() -> Assumptions {
        Assumptions::default()
    }

    /// The given symbols positive, the rest real.
    pub fn positive<I: IntoIterator<Item = Symbol>>(symbols: I) -> Assumptions {
        Assumptions { positive: symbols.into_iter().collect() }
    }

    /// Declare one more symbol positive.
    pub fn assume_positive(&mut self, s: Symbol) {
        self.positive.insert(s);
    }

    /// Whether `s` was declared positive.
    pub fn is_positive(&self, s: Symbol) -> bool {
        self.positive.contains(&s)
    }

    /// The symbols declared positive, in order.
    pub fn positive_symbols(&self) -> impl Iterator<Item = Symbol> + '_ {
        self.positive.iter().copied()
    }

    /// A sound, incomplete sign test: `true` only if `e > 0` wherever it is defined.
    /// Positive constants, `pi`, positive symbols, and sums, products and real powers of
    /// positive things, `exp`, `cosh` and `abs` of something nonzero.
    pub fn proves_positive(&self, e: &Expr) -> bool {
        match e.kind() {
            Kind::Num(n) => n > &num_traits::Zero::zero(),
            Kind::Undefined => false,
            Kind::Pi => true,
            Kind::Sym(s) => self.is_positive(*s),
            Kind::Add(ts) => ts.iter().all(|t| self.proves_positive(t)),
            Kind::Mul(fs) => fs.iter().all(|f| self.proves_positive(f)),
            Kind::Pow(b, x) => {
                self.proves_positive(b) || (x.as_num().is_some_and(is_even) && self.proves_nonzero(b))
            }
            Kind::Call(crate::Func::Exp | crate::Func::Cosh, _) => true,
            Kind::Call(crate::Func::Abs, a) => self.proves_nonzero(&a[0]),
            Kind::Call(..) => false,
        }
    }

    /// A sound, incomplete test that `e >= 0` wherever it is defined.
    pub fn proves_nonnegative(&self, e: &Expr) -> bool {
        match e.kind() {
            Kind::Num(n) => n >= &num_traits::Zero::zero(),
            Kind::Add(ts) => ts.iter().all(|t| self.proves_nonnegative(t)),
            Kind::Mul(fs) => fs.iter().all(|f| self.proves_nonnegative(f)),
            Kind::Pow(b, x) => self.proves_nonnegative(b) || x.as_num().is_some_and(is_even),
            Kind::Call(crate::Func::Abs, _) => true,
            _ => self.proves_positive(e),
        }
    }

    /// A sound, incomplete test that `e != 0` wherever it is defined.
    pub fn proves_nonzero(&self, e: &Expr) -> bool {
        match e.kind() {
            Kind::Num(n) => !num_traits::Zero::is_zero(n),
            Kind::Mul(fs) => fs.iter().all(|f| self.proves_nonzero(f)),
            Kind::Pow(b, _) => self.proves_nonzero(b),
            _ => self.proves_positive(e) || self.proves_negative(e),
        }
    }

    /// A sound, incomplete test that `e < 0` wherever it is defined.
    pub fn proves_negative(&self, e: &Expr) -> bool {
        match e.kind() {
            Kind::Num(n) => n < &num_traits::Zero::zero(),
            Kind::Mul(fs) => {
                let negatives = fs.iter().filter(|f| self.proves_negative(f)).count();
                negatives % 2 == 1 && fs.iter().all(|f| self.proves_negative(f) || self.proves_positive(f))
            }
            Kind::Add(ts) => ts.iter().all(|t| self.proves_negative(t)),
            _ => false,
        }
    }
}

fn is_even(n: &crate::BigRational) -> bool {
    n.is_integer() && (n.numer() % 2u32) == 0.into()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sign_tests_are_sound() {
        let l = Symbol::new("l");
        let x = Expr::var("x");
        let a = Assumptions::positive([l]);
        assert!(a.proves_positive(&(Expr::sym(l) * Expr::int(2))));
        assert!(!a.proves_positive(&x));
        assert!(a.proves_nonnegative(&Expr::powi(x.clone(), 2)));
        assert!(!a.proves_positive(&Expr::powi(x.clone(), 2)));
        assert!(a.proves_negative(&(Expr::sym(l) * Expr::int(-3))));
        assert!(!a.proves_nonzero(&(Expr::sym(l) - Expr::int(1))));
    }
}
