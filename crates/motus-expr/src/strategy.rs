//! Random expressions for property tests (feature `proptest`; always on in this crate's own
//! tests). Shared by the property tests of motus-expr and motus-simplify.
//!
//! Every expression is built through the light-canonicalising constructors, so it is a value
//! that those constructors can produce: exactly what the printer and the parser must agree on.

use proptest::prelude::*;

use crate::{Expr, Func, Symbol};

/// The symbols random expressions are made of: `x`, `y`, `z`, `a` and `x'`.
pub fn symbols() -> Vec<Symbol> {
    vec![Symbol::new("x"), Symbol::new("y"), Symbol::new("z"), Symbol::new("a"), Symbol::with_order("x", 1)]
}

/// The functions of scalars (every [`Func`] but the vector ones and the conditions).
pub fn scalar_funcs() -> Vec<Func> {
    Func::ALL.into_iter().filter(|f| !f.is_vector() && !f.is_condition()).collect()
}

/// A small rational: `n/d` with `-6 <= n <= 6`, `1 <= d <= 4` (zero included).
pub fn arb_rational() -> impl Strategy<Value = Expr> {
    (-6i64..=6, 1i64..=4).prop_map(|(n, d)| Expr::rational(n, d))
}

/// A leaf: a symbol, a small rational or `pi`.
pub fn arb_leaf() -> impl Strategy<Value = Expr> {
    prop_oneof![
        5 => prop::sample::select(symbols()).prop_map(Expr::sym),
        3 => arb_rational(),
        1 => Just(Expr::pi()),
    ]
}

/// A random scalar expression over [`symbols`]: sums, differences, products, quotients,
/// negations, integer, rational and symbolic powers, and calls of every scalar function,
/// nested up to 4 levels.
pub fn arb_expr() -> impl Strategy<Value = Expr> {
    arb_expr_with(4, 40)
}

/// Like [`arb_expr`], nested up to `depth` levels, with about `nodes` nodes at most.
pub fn arb_expr_with(depth: u32, nodes: u32) -> impl Strategy<Value = Expr> {
    arb_leaf().prop_recursive(depth, nodes, 3, |inner| {
        // (the switching functions have their own strategy, `arb_switched_expr`)
        let unary_funcs: Vec<Func> =
            scalar_funcs().into_iter().filter(|f| f.arity() == 1 && *f != Func::Step).collect();
        prop_oneof![
            3 => prop::collection::vec(inner.clone(), 2..=3).prop_map(Expr::add),
            3 => prop::collection::vec(inner.clone(), 2..=3).prop_map(Expr::mul),
            2 => (inner.clone(), inner.clone()).prop_map(|(a, b)| Expr::sub(a, b)),
            2 => (inner.clone(), inner.clone()).prop_map(|(a, b)| Expr::div(a, b)),
            1 => inner.clone().prop_map(Expr::neg),
            2 => (inner.clone(), -3i64..=4).prop_map(|(b, n)| Expr::powi(b, n)),
            1 => (inner.clone(), -3i64..=3, 2i64..=3)
                .prop_map(|(b, n, d)| Expr::pow(b, Expr::rational(n, d))),
            1 => inner.clone().prop_map(Expr::sqrt),
            1 => (inner.clone(), inner.clone()).prop_map(|(b, e)| Expr::pow(b, e)),
            3 => (prop::sample::select(unary_funcs), inner.clone())
                .prop_map(|(f, a)| Expr::call1(f, a)),
            1 => (inner.clone(), inner).prop_map(|(y, x)| Expr::call(Func::Atan2, vec![y, x])),
        ]
    })
}

/// A random condition of `if` over `inner` values: a comparison, or `and`/`or` of two.
pub fn arb_condition(inner: impl Strategy<Value = Expr> + Clone + 'static) -> impl Strategy<Value = Expr> {
    let comparison = (prop::sample::select(vec![Func::Less, Func::LessEq]), inner.clone(), inner)
        .prop_map(|(f, a, b)| Expr::call(f, vec![a, b]));
    comparison.prop_recursive(2, 6, 2, |c| {
        (prop::sample::select(vec![Func::And, Func::Or]), c.clone(), c)
            .prop_map(|(f, a, b)| Expr::call(f, vec![a, b]))
    })
}

/// Like [`arb_expr_with`], with the switching functions too: `step`, `min`, `max` and `if`
/// of a random [`arb_condition`].
pub fn arb_switched_expr(depth: u32, nodes: u32) -> impl Strategy<Value = Expr> {
    arb_leaf().prop_recursive(depth, nodes, 3, |inner| {
        prop_oneof![
            3 => prop::collection::vec(inner.clone(), 2..=3).prop_map(Expr::add),
            3 => prop::collection::vec(inner.clone(), 2..=3).prop_map(Expr::mul),
            2 => (inner.clone(), inner.clone()).prop_map(|(a, b)| Expr::sub(a, b)),
            2 => (inner.clone(), inner.clone()).prop_map(|(a, b)| Expr::div(a, b)),
            1 => inner.clone().prop_map(Expr::neg),
            2 => (inner.clone(), -3i64..=4).prop_map(|(b, n)| Expr::powi(b, n)),
            1 => inner.clone().prop_map(Expr::sqrt),
            2 => (prop::sample::select(vec![Func::Sin, Func::Cos, Func::Exp, Func::Abs, Func::Sign]), inner.clone())
                .prop_map(|(f, a)| Expr::call1(f, a)),
            3 => inner.clone().prop_map(|a| Expr::call1(Func::Step, a)),
            2 => (prop::sample::select(vec![Func::Min, Func::Max]), inner.clone(), inner.clone())
                .prop_map(|(f, a, b)| Expr::call(f, vec![a, b])),
            3 => (arb_condition(inner.clone()), inner.clone(), inner)
                .prop_map(|(c, a, b)| Expr::call(Func::If, vec![c, a, b])),
        ]
    })
}
