//! The operation count of an expression: one measure of how long a result reads, used to
//! compare motus's results with a textbook's (`tests/readability.rs`, `docs/readability.md`).
//!
//! It counts the operations of the expression **as the text printer writes it**
//! (`Display`, the syntax `parse` reads back):
//!
//! - every binary operator `+`, `-`, `*`, `/`, `^` (a quotient `a*b/(c*d)` counts its two `*`
//!   and its `/`; a negative power is a quotient, `1/x^2` is a `/` and a `^`);
//! - every unary minus (`-x`, a leading `-` of a sum, a negative number `-3`);
//! - every function call (`sin(x)`, `sqrt(x)` — so `x^(1/2)` counts 1, not 2 — `abs`, `dot`, …);
//! - the `/` of a rational number (`3/2` is written with one).
//!
//! Symbols, integers, `pi`, `undefined` and parentheses count nothing. It is exactly the
//! number of the characters `+ - * / ^` plus the number of `name(` in the printed text
//! (property-tested in `tests/operation_count.rs`), computed from the tree without printing.

use num_traits::{One, Signed};

use crate::expr::{Expr, Kind};
use crate::print::text::{Prec, is_half, negative_coefficient, precedence, quotient};

impl Expr {
    /// The operations of the printed form (see the module documentation for what counts):
    /// `-g*sin(theta) - nu*g*cos(theta)*sign(x' + V)` counts 10.
    pub fn operation_count(&self) -> usize {
        count(self)
    }
}

fn count(e: &Expr) -> usize {
    match e.kind() {
        Kind::Undefined | Kind::Pi | Kind::Sym(_) => 0,
        Kind::Num(n) => usize::from(n.is_negative()) + usize::from(!n.is_integer()),
        Kind::Add(terms) => {
            // one `+` or `-` between terms; a negative term is shown negated after its `-`,
            // and the leading term's `-` is a unary minus: every term's sign is one operator
            // except the first term's when it is positive
            let mut total = terms.len() - 1;
            let mut all_negative = true;
            for t in terms.iter() {
                if negative_coefficient(t) {
                    total += count(&Expr::neg(t.clone()));
                } else {
                    all_negative = false;
                    total += count(t);
                }
            }
            // the printer leads with a positive term when there is one
            total + usize::from(all_negative)
        }
        Kind::Mul(_) | Kind::Pow(..) if precedence(e) <= Prec::Unary => {
            let q = quotient(e);
            let sign = usize::from(q.negative);
            let simple_numer = q.numer.len() == 1 && q.numer_coeff.is_one();
            if q.negative && simple_numer && q.denom.is_empty() && q.denom_coeff.is_one() {
                return sign + count(&q.numer[0]);
            }
            let numer_items = q.numer.len() + usize::from(!q.numer_coeff.is_one() || q.numer.is_empty());
            let mut total = sign + numer_items - 1 + q.numer.iter().map(count).sum::<usize>();
            if !q.denom.is_empty() || !q.denom_coeff.is_one() {
                let denom_items = q.denom.len() + usize::from(!q.denom_coeff.is_one());
                total += 1 + denom_items - 1 + q.denom.iter().map(count).sum::<usize>();
            }
            total
        }
        Kind::Mul(_) => unreachable!("a product binds no tighter than a product"),
        Kind::Pow(b, x) => {
            if x.as_num().is_some_and(is_half) {
                1 + count(b)
            } else {
                1 + count(b) + count(x)
            }
        }
        Kind::Call(_, args) => 1 + args.iter().map(count).sum::<usize>(),
    }
}
