//! The text printer: motus's own syntax, which [`crate::parse()`] reads back to the same
//! expression (the round trip is property-tested).
//!
//! Quotients are shown as quotients (`m*g/l`, not `m*g*l^-1`), `x^(1/2)` as `sqrt(x)`, and a
//! term with a negative coefficient as a subtraction.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed};
use std::fmt::{self, Write};

use crate::expr::{Expr, Func, Kind};

/// Binding strength of what is printed: a child weaker than its context is parenthesised.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Prec {
    Sum = 0,
    Product = 1,
    Unary = 2,
    Power = 3,
    Atom = 4,
}

/// The parts of a product as it is read: sign, numerator factors, denominator factors.
pub(crate) struct Quotient {
    pub negative: bool,
    pub numer_coeff: BigInt,
    pub denom_coeff: BigInt,
    pub numer: Vec<Expr>,
    pub denom: Vec<Expr>,
}

/// Split a product (or a power with a negative exponent) into a quotient.
pub(crate) fn quotient(e: &Expr) -> Quotient {
    let factors: Vec<Expr> = match e.kind() {
        Kind::Mul(fs) => fs.to_vec(),
        _ => vec![e.clone()],
    };
    let mut q = Quotient {
        negative: false,
        numer_coeff: BigInt::one(),
        denom_coeff: BigInt::one(),
        numer: Vec::new(),
        denom: Vec::new(),
    };
    for f in factors {
        match f.kind() {
            Kind::Num(n) => {
                q.negative = n.is_negative();
                q.numer_coeff = n.numer().abs();
                q.denom_coeff = n.denom().clone();
            }
            // `0^-n` stays a power: its "denominator" `0^n` is the number 0, which would fold
            // into the denominator's coefficient (`x/(2*0)` reads back as `x/0`).
            Kind::Pow(b, x) if x.as_num().is_some_and(Signed::is_negative) && !b.is_zero() => {
                let flipped = x.as_num().map(|n| -n).expect("numeric exponent");
                q.denom.push(Expr::pow(b.clone(), Expr::num(flipped)));
            }
            _ => q.numer.push(f),
        }
    }
    q
}

pub(crate) fn precedence(e: &Expr) -> Prec {
    match e.kind() {
        Kind::Num(n) => {
            if n.is_negative() {
                Prec::Unary
            } else if n.is_integer() {
                Prec::Atom
            } else {
                Prec::Product
            }
        }
        Kind::Pi | Kind::Sym(_) | Kind::Call(..) | Kind::Undefined => Prec::Atom,
        Kind::Add(_) => Prec::Sum,
        Kind::Mul(fs) => {
            // the sign of the quotient's coefficient (`quotient` keeps the last constant's)
            let negative = fs.iter().rev().find_map(Expr::as_num).is_some_and(Signed::is_negative);
            if negative { Prec::Unary } else { Prec::Product }
        }
        Kind::Pow(b, x) => match x.as_num() {
            Some(n) if n.is_negative() && !b.is_zero() => Prec::Product,
            Some(n) if is_half(n) => Prec::Atom,
            _ => Prec::Power,
        },
    }
}

/// The order in which the terms of a sum are shown (the stored order is canonical, not
/// necessarily readable; the parser re-sorts, so any display order reads back the same):
/// highest time derivative first, then highest degree, as the chapter writes `r'' - r*phi'^2`
/// and `x^2 + 2*x + 1`; and a positive term leads when there is one, `1 - zeta^2` rather
/// than `-zeta^2 + 1`.
pub(crate) fn display_order(terms: &[Expr]) -> Vec<Expr> {
    let mut shown: Vec<Expr> = terms.to_vec();
    // (stable, as `sort_by_key`; each key computed once)
    shown.sort_by_cached_key(|t| (std::cmp::Reverse(derivative_order(t)), std::cmp::Reverse(degree(t))));
    let negative = |t: &Expr| negative_coefficient(t);
    if shown.first().is_some_and(negative)
        && let Some(i) = shown.iter().position(|t| !negative(t))
    {
        let t = shown.remove(i);
        shown.insert(0, t);
    }
    shown
}

/// The highest time-derivative order of a symbol in `e`.
fn derivative_order(e: &Expr) -> u8 {
    let mut order = 0;
    e.visit(&mut |x| {
        if let Kind::Sym(s) = x.kind() {
            order = order.max(s.order());
        }
    });
    order
}

/// The total degree of a term in its symbols (integer exponents only; other factors count 0).
fn degree(e: &Expr) -> i64 {
    use num_traits::ToPrimitive;
    match e.kind() {
        Kind::Sym(_) => 1,
        Kind::Pow(b, x) if matches!(b.kind(), Kind::Sym(_)) => {
            x.as_num().filter(|n| n.is_integer()).and_then(|n| n.to_i64()).unwrap_or(0)
        }
        Kind::Mul(fs) => fs.iter().map(degree).sum(),
        _ => 0,
    }
}

pub(crate) fn half() -> BigRational {
    BigRational::new(1.into(), 2.into())
}

/// `n == 1/2`, without building `1/2`.
pub(crate) fn is_half(n: &BigRational) -> bool {
    use num_traits::ToPrimitive;
    n.numer().is_one() && n.denom().to_u8() == Some(2)
}

/// Whether a term's coefficient (as [`Expr::split_coefficient`] splits it) is negative,
/// without building the rest of the term.
pub(crate) fn negative_coefficient(t: &Expr) -> bool {
    match t.kind() {
        Kind::Num(n) => n.is_negative(),
        Kind::Mul(fs) => fs[0].as_num().is_some_and(Signed::is_negative),
        _ => false,
    }
}

struct Text<'a>(&'a Expr);

impl fmt::Display for Text<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_expr(f, self.0)
    }
}

fn write_at(out: &mut dyn Write, e: &Expr, context: Prec) -> fmt::Result {
    if precedence(e) < context {
        out.write_char('(')?;
        write_expr(out, e)?;
        out.write_char(')')
    } else {
        write_expr(out, e)
    }
}

fn write_product(out: &mut dyn Write, factors: &[Expr], coeff: &BigInt) -> fmt::Result {
    let mut first = true;
    if !coeff.is_one() || factors.is_empty() {
        write!(out, "{coeff}")?;
        first = false;
    }
    for f in factors {
        if !first {
            out.write_char('*')?;
        }
        first = false;
        write_at(out, f, Prec::Product)?;
    }
    Ok(())
}

fn write_expr(out: &mut dyn Write, e: &Expr) -> fmt::Result {
    match e.kind() {
        // (the parser reads the name back as the undefined value)
        Kind::Undefined => out.write_str("undefined"),
        Kind::Num(n) => {
            if n.is_negative() {
                out.write_char('-')?;
            }
            write!(out, "{}", n.numer().abs())?;
            if !n.is_integer() {
                write!(out, "/{}", n.denom())?;
            }
            Ok(())
        }
        Kind::Pi => out.write_str("pi"),
        Kind::Sym(s) => write!(out, "{s}"),
        Kind::Add(terms) => {
            for (i, t) in display_order(terms).iter().enumerate() {
                if negative_coefficient(t) {
                    out.write_str(if i == 0 { "-" } else { " - " })?;
                    write_at(out, &Expr::neg(t.clone()), Prec::Product)?;
                } else {
                    if i > 0 {
                        out.write_str(" + ")?;
                    }
                    write_at(out, t, Prec::Product)?;
                }
            }
            Ok(())
        }
        Kind::Mul(_) | Kind::Pow(..) if precedence(e) <= Prec::Unary => {
            let q = quotient(e);
            if q.negative {
                out.write_char('-')?;
            }
            let simple_numer = q.numer.len() == 1 && q.numer_coeff.is_one();
            if q.negative && simple_numer && q.denom.is_empty() && q.denom_coeff.is_one() {
                // `-x`, `-sin(x)`, `-(a + b)`: the operand binds like a unary operand
                return write_at(out, &q.numer[0], Prec::Unary);
            }
            write_product(out, &q.numer, &q.numer_coeff)?;
            if q.denom.is_empty() && q.denom_coeff.is_one() {
                return Ok(());
            }
            out.write_char('/')?;
            let count = q.denom.len() + usize::from(!q.denom_coeff.is_one());
            if count == 1 && q.denom.len() == 1 {
                write_at(out, &q.denom[0], Prec::Power)
            } else if count == 1 {
                write!(out, "{}", q.denom_coeff)
            } else {
                out.write_char('(')?;
                write_product(out, &q.denom, &q.denom_coeff)?;
                out.write_char(')')
            }
        }
        Kind::Mul(_) => unreachable!("a product binds no tighter than a product"),
        Kind::Pow(b, x) => {
            if x.as_num().is_some_and(is_half) {
                out.write_str("sqrt(")?;
                write_expr(out, b)?;
                return out.write_char(')');
            }
            write_at(out, b, Prec::Atom)?;
            out.write_char('^')?;
            write_at(out, x, Prec::Atom)
        }
        Kind::Call(func, _) if func.is_condition() => write_condition(out, e),
        Kind::Call(func, args) => {
            write!(out, "{func}(")?;
            for (i, a) in args.iter().enumerate() {
                if i > 0 {
                    out.write_str(", ")?;
                }
                write_expr(out, a)?;
            }
            out.write_char(')')
        }
    }
}

/// A condition as the parser reads it: `a < b`, `a <= b`, `and` binding tighter than `or`,
/// both left-associative (a right operand of the same kind, and an `or` under an `and`, in
/// parentheses).
fn write_condition(out: &mut dyn Write, e: &Expr) -> fmt::Result {
    let Kind::Call(func, args) = e.kind() else { return write_expr(out, e) };
    match func {
        Func::Less | Func::LessEq => {
            write_expr(out, &args[0])?;
            write!(out, " {func} ")?;
            write_expr(out, &args[1])
        }
        Func::And | Func::Or => {
            let grouped = |side: &Expr, right: bool| match side.kind() {
                Kind::Call(Func::Or, _) => *func == Func::And || right,
                Kind::Call(Func::And, _) => *func == Func::And && right,
                _ => false,
            };
            for (i, side) in args.iter().enumerate() {
                if i > 0 {
                    write!(out, " {func} ")?;
                }
                if grouped(side, i > 0) {
                    out.write_char('(')?;
                    write_condition(out, side)?;
                    out.write_char(')')?;
                } else {
                    write_condition(out, side)?;
                }
            }
            Ok(())
        }
        _ => write_expr(out, e),
    }
}

impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", Text(self))
    }
}

#[cfg(test)]
mod tests {
    use crate::Expr;

    #[test]
    fn quotients_and_signs() {
        let (x, y, m, g, l) =
            (Expr::var("x"), Expr::var("y"), Expr::var("m"), Expr::var("g"), Expr::var("l"));
        assert_eq!((&m * &g / l.clone()).to_string(), "g*m/l");
        assert_eq!((&x - &y).to_string(), "x - y");
        assert_eq!((-&x).to_string(), "-x");
        assert_eq!(Expr::div(Expr::int(-1), Expr::int(2) * x.clone()).to_string(), "-1/(2*x)");
        assert_eq!(Expr::sqrt(&x + &y).to_string(), "sqrt(x + y)");
        assert_eq!(Expr::powi(-&x, 2).to_string(), "x^2");
        assert_eq!(Expr::powi(&x + &y, 2).to_string(), "(x + y)^2");
        assert_eq!(Expr::pow(-&x, y.clone()).to_string(), "(-x)^y");
        assert_eq!(Expr::div(Expr::one(), Expr::powi(x.clone(), 2)).to_string(), "1/x^2");
        assert_eq!((Expr::rational(3, 2) * x.clone()).to_string(), "3*x/2");
        assert_eq!(Expr::neg(&x + &y).to_string(), "-(x + y)");
    }
}
