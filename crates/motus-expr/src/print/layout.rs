//! The textbook layout the two math printers (`print::latex`, `print::mathml`) share: which
//! functions are operators, which factors of a product stand where, what is bracketed. The
//! printers differ only in the markup they write around these decisions, so both read alike.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed};

use crate::expr::{Expr, Func, Kind};
use crate::print::text::{Prec, display_order, precedence, quotient};

/// The plain names of the functions written like `sin x`: their argument follows without
/// brackets when it is a symbol, so nothing may follow them in a product.
pub(crate) fn operator_name(func: Func) -> Option<&'static str> {
    Some(match func {
        Func::Sin => "sin",
        Func::Cos => "cos",
        Func::Tan => "tan",
        Func::Sinh => "sinh",
        Func::Cosh => "cosh",
        Func::Tanh => "tanh",
        Func::Log => "ln",
        Func::Asin => "arcsin",
        Func::Acos => "arccos",
        Func::Atan => "arctan",
        Func::Sign => "sign",
        _ => return None,
    })
}

/// Operators whose integer powers are written on the name: `sin² x`.
pub(crate) fn power_on_name(func: Func) -> bool {
    matches!(func, Func::Sin | Func::Cos | Func::Tan | Func::Sinh | Func::Cosh | Func::Tanh | Func::Log)
}

pub(crate) fn positive_integer(e: &Expr) -> Option<&BigRational> {
    e.as_num().filter(|n| n.is_integer() && n.is_positive())
}

/// Whether a factor is printed as an operator-style function (possibly with a power on it).
pub(crate) fn is_operator_factor(e: &Expr) -> bool {
    match e.kind() {
        Kind::Call(f, _) => operator_name(*f).is_some(),
        Kind::Pow(b, x) => match b.kind() {
            Kind::Call(f, _) => power_on_name(*f) && positive_integer(x).is_some(),
            _ => false,
        },
        _ => false,
    }
}

pub(crate) fn is_vector_product(e: &Expr) -> bool {
    matches!(e.kind(), Kind::Call(Func::Dot | Func::Cross, _))
}

/// Whether `e` is printed as a product or quotient: a product, or a negative power, except
/// `0^-n`, which [`quotient`] keeps as a power.
pub(crate) fn is_quotient(e: &Expr) -> bool {
    match e.kind() {
        Kind::Mul(_) => true,
        Kind::Pow(b, x) => x.as_num().is_some_and(Signed::is_negative) && !b.is_zero(),
        _ => false,
    }
}

/// Whether the argument of an operator-style function is written bare (`sin φ`, `ln 2`).
pub(crate) fn bare_operator_argument(arg: &Expr) -> bool {
    match arg.kind() {
        Kind::Sym(_) | Kind::Pi => true,
        Kind::Num(n) => n.is_integer() && !n.is_negative(),
        _ => false,
    }
}

/// Whether the base of a power is written without brackets (`x²`, `|x|²`; not `(x + y)²`).
pub(crate) fn bare_power_base(b: &Expr) -> bool {
    match b.kind() {
        Kind::Sym(s) => s.order() < 4,
        Kind::Pi => true,
        Kind::Num(n) => n.is_integer() && !n.is_negative(),
        Kind::Call(f, _) => matches!(f, Func::Abs | Func::Norm | Func::Atan2),
        _ => false,
    }
}

/// One term of a sum as printed: whether it is subtracted, what stands after the sign, and
/// whether that is bracketed (`-(a + b)` is a term whose negation is a sum).
pub(crate) struct SumTerm {
    pub minus: bool,
    pub shown: Expr,
    pub bracketed: bool,
}

/// The terms of a sum in the text printer's order (highest derivative, then degree, a
/// positive term first), each with its sign taken out.
pub(crate) fn sum_terms(terms: &[Expr]) -> Vec<SumTerm> {
    display_order(terms)
        .into_iter()
        .map(|t| {
            if t.split_coefficient().0.is_negative() {
                let shown = Expr::neg(t);
                let bracketed = precedence(&shown) == Prec::Sum;
                SumTerm { minus: true, shown, bracketed }
            } else {
                SumTerm { minus: false, shown: t, bracketed: false }
            }
        })
        .collect()
}

/// A product as printed: its sign, then either the factors alone or a fraction, then the
/// operator-style functions that stand after the fraction. When the numerator has both
/// operator-style functions and other factors, the functions follow the fraction
/// (`-g*sin(phi)/l` is `-g/l sin φ`, while `sin(phi)/l` is `sin φ / l`).
pub(crate) struct Fraction {
    pub negative: bool,
    pub numer_coeff: BigInt,
    /// The numerator's factors, operator-style functions last.
    pub numer: Vec<Expr>,
    /// The denominator's coefficient and factors; `None` for a plain product.
    pub denom: Option<(BigInt, Vec<Expr>)>,
    /// Operator-style functions written after the fraction.
    pub after: Vec<Expr>,
}

pub(crate) fn fraction(e: &Expr) -> Fraction {
    let q = quotient(e);
    let (ops, plain): (Vec<Expr>, Vec<Expr>) = q.numer.into_iter().partition(is_operator_factor);
    let has_denom = !q.denom.is_empty() || !q.denom_coeff.is_one();
    let split = has_denom && !ops.is_empty() && (!plain.is_empty() || !q.numer_coeff.is_one());
    let (numer, after) =
        if split { (plain, ops) } else { (plain.into_iter().chain(ops).collect(), Vec::new()) };
    Fraction {
        negative: q.negative,
        numer_coeff: q.numer_coeff,
        numer,
        denom: has_denom.then_some((q.denom_coeff, q.denom)),
        after,
    }
}

/// A product's pieces, juxtaposed: the coefficient when it is not 1 or there are no factors,
/// then each factor with whether it is bracketed. A lone sum is bracketed only outside a
/// fraction (`-(a + b)`, but `(a + b)/c` as a fraction); a vector product among others is.
pub(crate) struct Product<'a> {
    pub coefficient: Option<&'a BigInt>,
    pub factors: Vec<(&'a Expr, bool)>,
}

pub(crate) fn product<'a>(coeff: &'a BigInt, factors: &'a [Expr], in_fraction: bool) -> Product<'a> {
    let coefficient = (!coeff.is_one() || factors.is_empty()).then_some(coeff);
    let several = factors.len() + usize::from(coefficient.is_some()) > 1;
    let factors = factors
        .iter()
        .map(|f| {
            let sum = precedence(f) == Prec::Sum && (several || !in_fraction);
            (f, sum || (several && is_vector_product(f)))
        })
        .collect();
    Product { coefficient, factors }
}

/// Whether the `index`-th operand of `dot`/`cross` is bracketed: a sum, a vector product, or a
/// negative operand after the first.
pub(crate) fn vector_operand_bracketed(index: usize, operand: &Expr) -> bool {
    let negative = index > 0 && precedence(operand) == Prec::Unary;
    precedence(operand) == Prec::Sum || is_vector_product(operand) || negative
}

/// Whether a side of an `and`/`or` is grouped in parentheses: an `or` under an `and`.
pub(crate) fn condition_side_grouped(func: Func, side: &Expr) -> bool {
    func == Func::And && matches!(side.kind(), Kind::Call(Func::Or, _))
}
