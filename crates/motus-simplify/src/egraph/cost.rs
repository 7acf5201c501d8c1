//! The cost of a term: roughly the number of numbers, operators and functions in its printed
//! text, plus twice the number of symbols: a form that names each variable fewer times reads
//! better (`x^2` rather than `x*x`, `2*x` rather than `x + x`, `a*(b + c)` rather than
//! `a*b + a*c`). A subtraction costs what an addition costs, `x/y` what `x*y` costs, `-x` one
//! more than `x`, and `sqrt(x)` is one function. A minus sign inside a function's argument
//! costs one more than outside (`-sin(x)` rather than `sin(-x)`), and so does a power of
//! `exp` (`exp(2*x)` rather than `exp(x)^2`).
//! Grouping parentheses count, two for a pair, and a parenthesised product inside a sum one
//! more: factoring pays only when it saves more than the grouping it needs (`a*(b + c)` over
//! `a*b + a*c`, but `a^2 + 2*a*b + b^2` over `a^2 + b*(2*a + b)`, and
//! `r*theta'' + 2*r'*theta' - r*phi'^2*sin(theta)*cos(theta)` stays one term per
//! contribution).
//!
//! The extractor compares costs by `(total, size, text)`: `size` (the node count) grows
//! strictly from child to parent, which rules out cycles, and the term's text breaks the
//! remaining ties, so the choice does not depend on the order of nodes inside a class.

use std::cmp::Ordering;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};
use std::rc::Rc;

use egg::{CostFunction, Id, Language};
use motus_expr::{BigRational, Expr, Kind};
use num_traits::{One, Signed, ToPrimitive, Zero};

use super::language::{Constant, Math};

/// Added to the cost of terms that the motus constructors would rewrite on the way back
/// (`(a*b)^2`, `sqrt(x)^2`, `0*x`, `x^0`, `1^x`): some of those rewrites are only
/// identities where the term is defined, so such a term is never chosen while the class has
/// any other.
const AVOID: usize = 1 << 20;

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
    /// Prints as a sum: needs parentheses as a factor.
    sum: bool,
    /// A product with a sum among its factors (`a*(b + c)`).
    grouped: bool,
    /// Prints as a power `b^e`: needs no parentheses as a denominator.
    power: bool,
    /// Prints as an atom (symbol, natural number, call, `sqrt(...)`): needs no parentheses
    /// as a base or exponent.
    atomic: bool,
    /// Is a call of `exp`.
    exponential: bool,
    /// The value, when the term is a number.
    number: Option<Rc<BigRational>>,
    /// The numeric exponent, when the term is a power with one.
    exponent: Option<Rc<BigRational>>,
    /// The term as an s-expression (`None` when the cost function was asked not to keep it:
    /// an empty `Rc<str>` would still be an allocation per node).
    text: Option<Rc<str>>,
}

impl Cost {
    fn key(&self) -> (usize, usize, &str) {
        (self.total, self.size, self.text.as_deref().unwrap_or(""))
    }

    /// The extractor's ordering key, owned (what `extraction_key` computes in one pass).
    #[cfg(test)]
    pub(crate) fn owned_key(&self) -> (usize, usize, String) {
        (self.total, self.size, self.text.as_deref().unwrap_or("").to_string())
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
        negative: c.is_negative(),
        reciprocal: !c.is_integer() && c.numer().magnitude().is_one(),
        atomic: c.is_integer() && !c.is_negative(),
        number: Some(Rc::new(c.clone())),
        ..plain(0)
    }
}

fn plain(total: usize) -> Cost {
    Cost {
        total,
        size: 1,
        negative: false,
        reciprocal: false,
        product: false,
        sum: false,
        grouped: false,
        power: false,
        atomic: false,
        exponential: false,
        number: None,
        exponent: None,
        text: None,
    }
}

fn atom(total: usize) -> Cost {
    Cost { atomic: true, ..plain(total) }
}

/// Grouping parentheses around `c` where its context needs them.
fn parens(needed: bool) -> usize {
    if needed { 2 } else { 0 }
}

fn is_unit(c: &Cost) -> bool {
    c.number.as_ref().is_some_and(|n| n.is_integer() && n.numer().magnitude().is_one())
}

fn is_number(c: &Cost, pred: impl Fn(&BigRational) -> bool) -> bool {
    c.number.as_deref().is_some_and(pred)
}

fn mul_cost(x: &Cost, y: &Cost) -> Cost {
    let negative = x.negative != y.negative;
    let grouping = parens(x.sum) + parens(y.sum);
    let magnitude = grouping
        + if is_unit(x) {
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
        negative,
        reciprocal: x.reciprocal && y.reciprocal,
        product: true,
        grouped: x.sum || y.sum || x.grouped || y.grouped,
        ..plain(magnitude + usize::from(negative) + if zero { AVOID } else { 0 })
    }
}

fn add_cost(x: &Cost, y: &Cost) -> Cost {
    // a negative term's minus sign takes the place of the `+`; only when every term is
    // negative does one minus sign stay in front
    let both = x.negative && y.negative;
    // a grouped term nests a sum in a sum: one more, so that factoring out of only some of
    // the terms has to save more than that
    let nesting = usize::from(x.grouped) + usize::from(y.grouped);
    Cost {
        total: x.total + y.total + 1 + usize::from(both) + nesting
            - usize::from(x.negative)
            - usize::from(y.negative),
        negative: both,
        sum: true,
        ..plain(0)
    }
}

fn pow_cost(b: &Cost, e: &Cost) -> Cost {
    // compared without building `1/2`, an allocation per power
    let half = |n: &BigRational| n.numer().is_one() && n.denom().to_u8() == Some(2);
    let mut cost = match e.number.as_deref() {
        Some(n) if half(n) => atom(1 + b.total),
        Some(n) if n.is_negative() => {
            let k = -n;
            let denominator = if k.is_one() {
                b.total + parens(!b.atomic && !b.power)
            } else if half(&k) {
                1 + b.total
            } else {
                let k = number_cost(&k);
                1 + b.total + parens(!b.atomic) + k.total + parens(!k.atomic)
            };
            Cost { reciprocal: true, ..plain(2 + denominator) }
        }
        _ => Cost { power: true, ..plain(1 + b.total + parens(!b.atomic) + e.total + parens(!e.atomic)) },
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
    // a power of an exponential reads better as one exponential: `exp(2*x)`, not `exp(x)^2`
    cost.total += usize::from(b.exponential);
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
            Math::Pi | Math::Sym(_) => atom(2),
            Math::Add([a, b]) => add_cost(&costs(*a), &costs(*b)),
            Math::Mul([a, b]) => mul_cost(&costs(*a), &costs(*b)),
            Math::Pow([a, b]) => pow_cost(&costs(*a), &costs(*b)),
            // a minus sign reads better outside a function: `-sin(x)`, not `sin(-x)`
            _ => Cost {
                exponential: matches!(enode, Math::Exp(_)),
                ..atom(enode.fold(1, |sum, id| {
                    let c = costs(id);
                    sum + c.total + usize::from(c.negative)
                }))
            },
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
                    text.push_str(costs(id).text.as_deref().unwrap_or(""));
                });
                text.push(')');
            }
            cost.text = Some(Rc::from(text));
        }
        cost
    }
}

/// The cost of a motus expression, computed on the expression itself: the value
/// `cost_rec(&to_rec(e))` gives (each sum and product read as the chain `(op a (op b c))` that
/// `to_rec` builds), without building the e-graph term, which took most of the time of a
/// `cost` call (a hash map of nodes and a copy of every number).
pub(super) fn expr_cost(e: &Expr) -> Cost {
    COSTS.with(|memo| {
        // (taken out while in use: nothing here calls back into it)
        let mut m = memo.take();
        if m.len() > COST_MEMO_MAX {
            m.clear();
        }
        let cost = expr_cost_memo(e, &mut m);
        memo.replace(m);
        cost
    })
}

/// Costs of the compound nodes already seen: a node shared by several parents is costed once,
/// so a DAG with much sharing costs its size, not its size as a tree.
type CostMemo = HashMap<Expr, Cost, BuildHasherDefault<NodeHash>>;

/// Entries of [`COSTS`] beyond which it starts again (it keeps its nodes alive).
const COST_MEMO_MAX: usize = 1 << 16;

thread_local! {
    /// The costs of the compound nodes costed on this thread, kept from call to call: a
    /// node's cost depends on the node alone, and the factoring costs thousands of
    /// candidates built of the same parts (most of a double pendulum's derivation was costing
    /// them again).
    static COSTS: std::cell::RefCell<CostMemo> = std::cell::RefCell::new(CostMemo::default());
}

fn expr_cost_memo(e: &Expr, memo: &mut CostMemo) -> Cost {
    let leaf = |node: &Math| node_cost(node, &[]);
    match e.kind() {
        Kind::Num(n) => return leaf(&Math::Num(Constant(n.clone()))),
        Kind::Pi => return leaf(&Math::Pi),
        Kind::Undefined | Kind::Sym(_) => return atom(2),
        _ => {}
    }
    if let Some(c) = memo.get(e) {
        return c.clone();
    }
    let ids = [Id::from(0), Id::from(1), Id::from(2)];
    let cost = match e.kind() {
        Kind::Add(operands) | Kind::Mul(operands) => {
            let op = if matches!(e.kind(), Kind::Add(_)) { Math::Add } else { Math::Mul };
            let (last, rest) = operands.split_last().expect("sums and products have operands");
            let last = expr_cost_memo(last, memo);
            rest.iter().rev().fold(last, |acc, x| {
                let x = expr_cost_memo(x, memo);
                node_cost(&op([ids[0], ids[1]]), &[x, acc])
            })
        }
        Kind::Pow(b, x) => {
            let children = [expr_cost_memo(b, memo), expr_cost_memo(x, memo)];
            node_cost(&Math::Pow([ids[0], ids[1]]), &children)
        }
        Kind::Call(func, args) => {
            let children: Vec<Cost> = args.iter().map(|a| expr_cost_memo(a, memo)).collect();
            node_cost(&Math::call(*func, &ids[..args.len()]), &children)
        }
        Kind::Num(_) | Kind::Pi | Kind::Undefined | Kind::Sym(_) => unreachable!("leaves return above"),
    };
    memo.insert(e.clone(), cost.clone());
    cost
}

/// [`Readable`]'s cost of one node whose children (`Id` k) cost `children[k]`.
fn node_cost(node: &Math, children: &[Cost]) -> Cost {
    Readable { with_text: false }.cost(node, |id| children[usize::from(id)].clone())
}

/// The hash an [`Expr`] carries (it writes one precomputed `u64`), used as it is.
#[derive(Default)]
struct NodeHash(u64);

impl Hasher for NodeHash {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.0 = self.0.rotate_left(8) ^ u64::from(*b);
        }
    }

    fn write_u64(&mut self, n: u64) {
        self.0 = n;
    }
}
