//! The cost of a term: roughly the number of numbers, operators and functions in its printed
//! text, plus twice the number of symbols: a form that names each variable fewer times reads
//! better (`x^2` rather than `x*x`, `2*x` rather than `x + x`, `a*(b + c)` rather than
//! `a*b + a*c`). A subtraction costs what an addition costs, `x/y` what `x*y` costs, `-x` one
//! more than `x`, and `sqrt(x)` is one function. Parentheses are free. A minus sign inside a
//! function's argument costs one more than outside (`-sin(x)` rather than `sin(-x)`).
//!
//! The extractor compares costs by `(total, size, text)`: `size` (the node count) grows
//! strictly from child to parent, which rules out cycles, and the term's text breaks the
//! remaining ties, so the choice does not depend on the order of nodes inside a class.

use std::cmp::Ordering;
use std::rc::Rc;

use egg::{CostFunction, Id, Language};
use motus_expr::BigRational;
use num_traits::{One, Signed, Zero};

use super::language::Math;

/// Added to the cost of terms that the motus constructors would rewrite on the way back
/// (`(a*b)^2`, `sqrt(x)^2`, `0*x`, `x^0`, `1^x`): some of those rewrites are only
/// identities where the term is defined, so such a term is never chosen while the class has
/// any other.
const AVOID: usize = 1 << 32;

/// The cost of a term, with what a parent needs to know of how the term prints.
#[derive(Clone, Debug)]
pub struct Cost {
    /// Printed operations and operands.
    pub total: usize,
    /// Nodes of the term.
    pub size: usize,
    /// Prints with a leading minus sign (a negative coefficient or number).
    negative: bool,
    /// Prints as `1/...`, so that a product absorbs the `1`.
    reciprocal: bool,
    /// Prints as a product.
    product: bool,
    /// The value, when the term is a number.
    number: Option<Rc<BigRational>>,
    /// The numeric exponent, when the term is a power with one.
    exponent: Option<Rc<BigRational>>,
    /// The term as an s-expression (empty when the cost function was asked not to keep it).
    text: Rc<str>,
}

impl Cost {
    fn key(&self) -> (usize, usize, &str) {
        (self.total, self.size, &self.text)
    }

    /// The cost without the leading minus sign.
    fn magnitude(&self) -> usize {
        self.total - usize::from(self.negative)
    }
}

impl PartialEq for Cost {
    fn eq(&self, other: &Cost) -> bool {
        self.key() == other.key()
    }
}

impl PartialOrd for Cost {
    fn partial_cmp(&self, other: &Cost) -> Option<Ordering> {
        Some(self.key().cmp(&other.key()))
    }
}

/// The cost function of the simplifier.
pub struct Readable {
    /// Keep the text of each term for tie-breaking (needed for extraction only).
    pub with_text: bool,
}

fn number_cost(c: &BigRational) -> Cost {
    Cost {
        total: if c.is_integer() { 1 } else { 3 } + usize::from(c.is_negative()),
        size: 1,
        negative: c.is_negative(),
        reciprocal: !c.is_integer() && c.numer().abs().is_one(),
        product: false,
        number: Some(Rc::new(c.clone())),
        exponent: None,
        text: Rc::from(""),
    }
}

fn plain(total: usize) -> Cost {
    Cost {
        total,
        size: 1,
        negative: false,
        reciprocal: false,
        product: false,
        number: None,
        exponent: None,
        text: Rc::from(""),
    }
}

fn is_unit(c: &Cost) -> bool {
    c.number.as_ref().is_some_and(|n| n.abs().is_one())
}

fn is_number(c: &Cost, pred: impl Fn(&BigRational) -> bool) -> bool {
    c.number.as_deref().is_some_and(pred)
}

fn mul_cost(x: &Cost, y: &Cost) -> Cost {
    let negative = x.negative != y.negative;
    let magnitude = if is_unit(x) {
        y.magnitude()
    } else if is_unit(y) {
        x.magnitude()
    } else if x.reciprocal || y.reciprocal {
        // `a * 1/b` prints `a/b`: the `1` goes, the `/` takes the place of the `*`
        x.magnitude() + y.magnitude() - 1
    } else {
        x.magnitude() + y.magnitude() + 1
    };
    let zero = is_number(x, Zero::is_zero) || is_number(y, Zero::is_zero);
    Cost {
        total: magnitude + usize::from(negative) + if zero { AVOID } else { 0 },
        size: 0,
        negative,
        reciprocal: x.reciprocal && y.reciprocal,
        product: true,
        number: None,
        exponent: None,
        text: Rc::from(""),
    }
}

fn add_cost(x: &Cost, y: &Cost) -> Cost {
    // a negative term's minus sign takes the place of the `+`; only when every term is
    // negative does one minus sign stay in front
    let both = x.negative && y.negative;
    Cost {
        total: x.total + y.total + 1 + usize::from(both) - usize::from(x.negative) - usize::from(y.negative),
        negative: both,
        ..plain(0)
    }
}

fn pow_cost(b: &Cost, e: &Cost) -> Cost {
    let half = || BigRational::new(1.into(), 2.into());
    let mut cost = match e.number.as_deref() {
        Some(n) if *n == half() => plain(1 + b.total),
        Some(n) if n.is_negative() => {
            let k = -n;
            let denominator = if k.is_one() {
                b.total
            } else if k == half() {
                1 + b.total
            } else {
                1 + b.total + number_cost(&k).total
            };
            Cost { reciprocal: true, ..plain(2 + denominator) }
        }
        _ => plain(1 + b.total + e.total),
    };
    if let Some(n) = e.number.as_deref()
        && n.is_integer()
    {
        // the constructors fold `x^0`, distribute integer powers over products and multiply
        // numeric exponents: `(x^(1/2))^2 -> x` is not an identity for negative `x`
        if n.is_zero() || b.product || b.exponent.is_some() {
            cost.total += AVOID;
        }
    }
    if is_number(b, One::is_one) {
        cost.total += AVOID;
    }
    cost.exponent = e.number.clone();
    cost
}

impl CostFunction<Math> for Readable {
    type Cost = Cost;

    fn cost<C>(&mut self, enode: &Math, mut costs: C) -> Cost
    where
        C: FnMut(Id) -> Cost,
    {
        let mut cost = match enode {
            Math::Num(c) => number_cost(&c.0),
            Math::Pi | Math::Sym(_) => plain(2),
            Math::Add([a, b]) => add_cost(&costs(*a), &costs(*b)),
            Math::Mul([a, b]) => mul_cost(&costs(*a), &costs(*b)),
            Math::Pow([a, b]) => pow_cost(&costs(*a), &costs(*b)),
            // a minus sign reads better outside a function: `-sin(x)`, not `sin(-x)`
            _ => plain(enode.fold(1, |sum, id| {
                let c = costs(id);
                sum + c.total + usize::from(c.negative)
            })),
        };
        // Never cheaper than a child: extraction relies on costs growing towards the root.
        let (max_total, size) = enode.fold((0, 1), |(t, s), id| {
            let c = costs(id);
            (t.max(c.total), s + c.size)
        });
        cost.total = cost.total.max(max_total);
        cost.size = size;
        if self.with_text {
            let mut text = String::new();
            if enode.is_leaf() {
                text.push_str(&enode.to_string());
            } else {
                text.push('(');
                text.push_str(&enode.to_string());
                enode.for_each(|id| {
                    text.push(' ');
                    text.push_str(&costs(id).text);
                });
                text.push(')');
            }
            cost.text = Rc::from(text);
        }
        cost
    }
}
