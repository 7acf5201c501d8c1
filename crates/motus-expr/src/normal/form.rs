//! `NormalForm`: a reduced quotient of polynomials.

use super::*;

/// An expression in normal form: `num/den`, `den` with leading coefficient one and no
/// monomial factor in free kernels.
#[derive(Clone, Debug)]
pub struct NormalForm {
    pub(super) num: Poly,
    pub(super) den: Poly,
    /// Made by the last round of `canonical` within its round limit, so that `canonical` of
    /// `num, den` gives it back unchanged (the same tests fail the same way): arithmetic
    /// that would only repeat those tests (adding zero, multiplying by a monomial of free
    /// kernels that leaves the shifted numerator as it is) returns the result directly.
    pub(super) settled: bool,
    /// `num` and `den` are proved coprime in the free ring (coprime.rs); `false` when not
    /// known (the heuristic gcd of `canonical` may have stopped at its limits).
    pub(super) coprime: bool,
}

impl PartialEq for NormalForm {
    fn eq(&self, other: &NormalForm) -> bool {
        self.num == other.num && self.den == other.den
    }
}
impl Eq for NormalForm {}

impl NormalForm {
    pub fn constant(c: BigRational) -> NormalForm {
        NormalForm::q(Q::from_big(c))
    }

    pub(super) fn q(c: Q) -> NormalForm {
        NormalForm { num: Poly::constant_q(c), den: Poly::one(), settled: false, coprime: false }
    }

    pub(super) fn from_poly(p: Poly) -> NormalForm {
        NormalForm { num: p, den: Poly::one(), settled: false, coprime: false }
    }

    /// Whether the normal form is 0 (an undefined one is not).
    pub fn is_zero(&self) -> bool {
        self.num.is_zero()
    }

    /// The undefined value: the kernel [`Expr::undefined`] alone. Every operation of the
    /// [`Normalizer`] returns it when an operand is undefined, so it is never part of a sum
    /// or a product.
    pub fn undefined() -> NormalForm {
        NormalForm::from_poly(Poly::kernel(Expr::undefined()))
    }

    /// Whether this is the undefined value (`0/0`, `log(0)`, a division by an expression whose
    /// normal form is 0).
    pub fn is_undefined(&self) -> bool {
        match self.num.terms.0.as_slice() {
            [(m, _)] => m.len() == 1 && m[0].0.is_undefined(),
            _ => false,
        }
    }

    /// The constant, if the normal form is one.
    pub fn as_constant(&self) -> Option<BigRational> {
        if self.den.is_one() { self.num.as_constant() } else { None }
    }

    pub fn numerator(&self) -> &Poly {
        &self.num
    }

    pub fn denominator(&self) -> &Poly {
        &self.den
    }

    /// `self.to_expr().atom_occurrences()`, without building the expression: the kernels'
    /// occurrences over the terms of the numerator and (unless it is one) the denominator.
    /// (An integer power of a kernel, a product and a sum in `to_expr` only fold constants,
    /// so they keep every occurrence of a symbol.)
    pub fn atom_occurrences(&self) -> usize {
        let poly = |p: &Poly| -> usize {
            p.terms.keys().map(|m| m.iter().map(|(k, _)| k.atom_occurrences()).sum::<usize>()).sum()
        };
        if self.den.is_one() { poly(&self.num) } else { poly(&self.num) + poly(&self.den) }
    }

    /// `self.to_expr().symbols()` (sorted, deduplicated), from the kernels alone.
    pub fn symbols(&self) -> Vec<Symbol> {
        let mut kernels: crate::hash::FxHashSet<&Expr> = Default::default();
        for p in [&self.num, &self.den] {
            kernels.extend(p.terms.keys().flatten().map(|(k, _)| k));
        }
        let mut out: Vec<Symbol> = kernels.iter().flat_map(|k| k.symbols()).collect();
        out.sort();
        out.dedup();
        out
    }

    /// The expression `num/den`.
    pub fn to_expr(&self) -> Expr {
        let num = self.num.to_expr();
        if self.den.is_one() { num } else { Expr::div(num, self.den.to_expr()) }
    }
}
