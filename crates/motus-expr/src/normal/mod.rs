//! The canonical normal form: the algebra of motus.
//!
//! An expression is brought to a quotient `num/den` of polynomials over exact rationals in
//! *kernels*: symbols, `pi`, and the calls and roots that are not polynomial (`sin(u)`,
//! `cos(u)`, `exp(u)`, `sqrt(u)`, …) with arguments in normal form themselves. On the way:
//!
//! - sums and products are expanded and like terms collected;
//! - powers with integer exponents are multiplied out, those with rational exponents become
//!   roots `b^(1/q)` raised to an integer, with factors known positive (or even powers) taken
//!   out of the root;
//! - `sin`, `cos`, `sinh`, `cosh` of sums and of integer multiples are expanded by the
//!   addition theorems, shifts by multiples of `pi/2` are exact, `tan = sin/cos`,
//!   `tanh = sinh/cosh`, `exp` of a sum is a product;
//! - the relations `cos(u)^2 = 1 - sin(u)^2`, `cosh(u)^2 = 1 + sinh(u)^2`,
//!   `(b^(1/q))^q = b` and `abs(u)^2 = u^2` are applied until no monomial can be reduced;
//! - square factors leave square roots, `sqrt(w^2*v) = abs(w)*sqrt(v)` for `v` known
//!   nonnegative (`squares.rs`); `abs(u)/u = sign(u)`, `sign(u)*abs(u) = u`,
//!   `sign(u)^3 = sign(u)` (`signs.rs`); `cos(acos(u)) = u`, `sin(acos(u)) = sqrt(1 - u^2)`,
//!   `sin(atan(u)) = u/sqrt(1 + u^2)`, … (`inverse.rs`).
//!
//! Kernels that take part in a relation (`cos`, `cosh`, roots, `abs`) occur with nonnegative
//! exponents only; others may have negative exponents (a Laurent polynomial), so a monomial
//! denominator never needs a separate polynomial. The reduced polynomials are canonical (the
//! relations have pairwise coprime leading monomials, so they form a Gröbner basis), and
//! `a/b = c/d` is decided by `a*d - b*c` reducing to zero. Every step is an identity wherever
//! the expression is defined; identities that need a sign (`sqrt(l^2) = l`) are used only
//! when [`Assumptions`] prove it.
//!
//! Numerator and denominator are cancelled by their gcd in the free polynomial ring (kernels
//! as independent variables; a heuristic gcd, verified by exact division, within size limits).
//!
//! Known incompleteness (equal expressions that may get different normal forms): rational
//! multiples of one angle (`sin(x/2)` and `sin(x)` are independent kernels), products of
//! roots (`sqrt(x)*sqrt(y)` and `sqrt(x*y)` for real `x`, `y`), and common factors of
//! numerator and denominator that only the relations reveal (`b^2 - y` and `b + sqrt(y)`), or
//! that are beyond the limits of the gcd.

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::cmp::Ordering;
use std::collections::BTreeMap;

use crate::hash::FxHashMap as HashMap;

use crate::coeff::Q;
use crate::{Assumptions, Expr, Func, Kind, Symbol};

/// Bounds that keep the normal form from exploding on adversarial input; beyond them a
/// subexpression stays an opaque kernel (still sound, just less reduced).
const MAX_EXPAND_POWER: u32 = 64;
const MAX_TERMS: usize = 20_000;
const MAX_PRODUCTS: usize = 250_000;
const MAX_ROOT_TERMS: usize = 500;
const MAX_MULTIPLE_ANGLE: u32 = 24;
/// A power `p^k` is expanded only while `k` times the largest coefficient's size (numerator
/// and denominator bits) stays within this many bits: `(10^1000 + x)^64` (213,000-bit
/// coefficients, 31 s of big-integer products) stays the kernel it is written as. The same
/// bound as the folding of constant powers in `Expr::pow`.
const MAX_POWER_BITS: u64 = 1 << 16;
/// A monomial of free kernels raised to an integer beyond [`MAX_EXPAND_POWER`] is still
/// multiplied out (one monomial, exponents multiplied: `pi^65`, `x^-100`) while its exponents
/// stay within this bound, so that a product that makes such an exponent is a normal form.
const MAX_MONOMIAL_EXPONENT: i64 = 1 << 20;

mod coprime;
mod form;
mod functions;
mod gcd;
mod inverse;
mod mono;
mod normalizer;
mod poly;
mod powers;
mod signs;
mod squares;
#[cfg(test)]
mod tests;

pub use form::NormalForm;
use gcd::*;
pub use normalizer::Normalizer;
use normalizer::*;
use poly::*;
pub use poly::{Poly, term_work};
use signs::*;
use squares::*;

impl Expr {
    /// An expression that is itself a kernel (helper for positivity tests on kernels).
    fn sym_or(k: Expr) -> Expr {
        k
    }

    /// The canonical normal form of the expression as an expression (expanded, collected,
    /// reduced; see the module documentation).
    pub fn normal(&self, assumptions: &Assumptions) -> Expr {
        Normalizer::new(assumptions).normal_expr(self)
    }

    /// Whether `self` and `other` are provably equal wherever both are defined.
    pub fn equivalent(&self, other: &Expr, assumptions: &Assumptions) -> bool {
        Normalizer::new(assumptions).equivalent(self, other)
    }

    /// Whether `self` is 0 for every real value of its symbols: its normal form is 0. A value
    /// at one point that its rounding-error bound tells from zero settles "no" first (the
    /// normal form of the norm of a long difference costs as much as a derivation).
    pub fn is_identically_zero(&self) -> bool {
        self.is_identically_zero_under(&Assumptions::real())
    }

    /// [`Self::is_identically_zero`] under `assumptions` (`sqrt(x^2) - x` is 0 for positive
    /// `x`). An undefined expression is not zero: see [`Self::is_undefined_under`].
    pub fn is_identically_zero_under(&self, assumptions: &Assumptions) -> bool {
        if self.is_zero() {
            return true;
        }
        // symbols at fixed values in [1, 2), by their name and order (deterministic)
        let point = |s: Symbol| {
            let h = s.name().bytes().fold(u64::from(s.order()) + 0x9e37, |h, b| {
                (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
            });
            Some(1.0 + (h % 1024) as f64 / 1024.0)
        };
        if let Ok((v, err)) = self.eval_with_error(&point)
            && v.abs() > err
        {
            return false;
        }
        Normalizer::new(assumptions).is_zero(self)
    }

    /// Whether `self` has no value anywhere under `assumptions`: it contains the undefined
    /// value, or its normal form is undefined (`1/(sqrt(x^2) - x)` for positive `x`,
    /// `log(x - x)`).
    pub fn is_undefined_under(&self, assumptions: &Assumptions) -> bool {
        self.contains_undefined() || Normalizer::new(assumptions).is_undefined(self)
    }
}
