//! The shortcuts of the fast paths give what the plain definitions give, on random
//! expressions (`strategy::arb_expr`): substitution that skips subtrees by the symbol mask
//! against the full bottom-up rebuild, the direct negation against `Expr::mul`, the counts and
//! symbol sets read off a normal form against those of its expression, the cached bottom-up
//! map against the plain one, and the normal forms `Normalizer::is_fixed_point` claims to be
//! fixed points (which `Normalizer::normal_expr` relies on when it remembers its result).

use motus_expr::strategy::{arb_expr, symbols};
use motus_expr::{Assumptions, Expr, Kind, MapCache, Normalizer, Symbol};
use proptest::prelude::*;

/// `e` with `s` replaced by `by` the plain way: every node rebuilt (the former `subs`).
fn subs_everywhere(e: &Expr, s: Symbol, by: &Expr) -> Expr {
    if !e.any_symbol(&|x| x == s) {
        return e.clone();
    }
    e.map_bottom_up(&mut |x| if x.as_sym() == Some(s) { by.clone() } else { x })
}

fn symbols_by_walking(e: &Expr) -> Vec<Symbol> {
    let mut out = Vec::new();
    e.visit(&mut |x| {
        if let Kind::Sym(s) = x.kind() {
            out.push(*s);
        }
    });
    out.sort();
    out.dedup();
    out
}

fn atoms_by_walking(e: &Expr) -> usize {
    let mut n = 0;
    e.visit(&mut |x| n += usize::from(matches!(x.kind(), Kind::Sym(_) | Kind::Pi)));
    n
}

/// Powers of constants sort among the constants of a product (`0^x*2`, `2*(-3)^x`): the
/// direct negation must not assume the constant leads.
#[test]
fn negation_of_products_with_powers_of_constants() {
    let (x, y) = (Expr::var("x"), Expr::var("y"));
    let cases = [
        Expr::int(2) * Expr::pow(Expr::zero(), x.clone()),
        Expr::pow(Expr::zero(), x.clone()),
        Expr::pow(Expr::int(-3), x.clone()) * y.clone(),
        Expr::int(-1) * Expr::pow(Expr::int(2), x.clone()) * y.clone(),
        Expr::pow(Expr::int(2), x.clone()),
        Expr::int(-1) * y.clone(),
        Expr::rational(-1, 2) * y.clone() * x.clone(),
        Expr::pi() * x.clone(),
        Expr::int(3),
        Expr::zero(),
    ];
    for e in cases {
        assert_eq!(Expr::neg(e.clone()), Expr::mul(vec![Expr::int(-1), e.clone()]), "-({e})");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn substitution_skipping_subtrees_is_the_full_rebuild(
        e in arb_expr(),
        by in arb_expr(),
        i in 0usize..5,
    ) {
        let s = symbols()[i];
        prop_assert_eq!(e.subs(s, &by), subs_everywhere(&e, s, &by));
        // by itself naming s: a rebuilt node that is `s` is replaced again, as before
        let by_s = Expr::sym(s) * Expr::int(2) + by.clone();
        prop_assert_eq!(e.subs(s, &by_s), subs_everywhere(&e, s, &by_s));
        prop_assert_eq!(e.subs(s, &Expr::zero()), subs_everywhere(&e, s, &Expr::zero()));
    }

    #[test]
    fn masks_and_counts_are_the_walks(e in arb_expr(), i in 0usize..5) {
        let s = symbols()[i];
        prop_assert_eq!(e.contains(s), e.any_symbol(&|x| x == s));
        if e.contains(s) {
            prop_assert!(e.may_contain(s));
        }
        prop_assert_eq!(e.symbols(), symbols_by_walking(&e));
        prop_assert_eq!(e.atom_occurrences(), atoms_by_walking(&e));
    }

    #[test]
    fn negation_is_the_product_with_minus_one(e in arb_expr()) {
        prop_assert_eq!(Expr::neg(e.clone()), Expr::mul(vec![Expr::int(-1), e.clone()]));
        prop_assert_eq!(Expr::neg(Expr::neg(e.clone())), Expr::mul(vec![Expr::int(-1), Expr::neg(e)]));
    }

    #[test]
    fn normal_form_counts_and_symbols_are_its_expressions(e in arb_expr()) {
        let real = Assumptions::real();
        let n = Normalizer::new(&real).normalize(&e);
        let x = n.to_expr();
        prop_assert_eq!(n.atom_occurrences(), x.atom_occurrences());
        prop_assert_eq!(n.symbols(), x.symbols());
    }

    #[test]
    fn cached_bottom_up_map_is_the_plain_one(a in arb_expr(), b in arb_expr()) {
        // a pure map: products of a symbol with itself squared
        let mut square = |x: Expr| match x.kind() {
            Kind::Sym(_) => Expr::powi(x, 2),
            _ => x,
        };
        let mut cache = MapCache::default();
        for e in [&a, &b, &(&a * &b), &a] {
            prop_assert_eq!(e.map_bottom_up_cached(&mut square, &mut cache), e.map_bottom_up(&mut square));
        }
    }
}
/// An undefined power of zero stays undefined under a further power: `1/(0^-1*x)` is not `0`
/// (it was: `(0^-1)^-1` multiplied its exponents into `0^1`), and the normal form's counts are
/// those of the expression it prints (the property test found `1/sqrt(0^(-1)*x)`).
#[test]
fn powers_of_an_undefined_power_of_zero_stay_undefined() {
    let real = Assumptions::real();
    for s in ["1/sqrt(0^(-1)*x)", "1/(0^(-1)*x)", "(0^(-1))^(-1)", "(0^(-2))^(-3)"] {
        let e = motus_expr::parse::parse(s).unwrap();
        let n = Normalizer::new(&real).normalize(&e);
        let x = n.to_expr();
        assert!(!x.is_zero(), "{s} normalised to 0");
        assert_eq!(n.atom_occurrences(), x.atom_occurrences(), "{s}");
        assert_eq!(n.symbols(), x.symbols(), "{s}");
        assert_eq!(Normalizer::new(&real).normalize(&x), n, "{s}: {x}");
    }
}

/// A normal form that `is_fixed_point` claims is one normalises to itself. Run as `proptest!`
/// would (seeds of shortcuts.proptest-regressions replayed), counting the claims checked: the
/// check only applies where the claim is made, and most normal forms must make it.
#[test]
fn claimed_fixed_points_are_fixed_points() {
    use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};
    let (claimed, not_claimed) = (AtomicUsize::new(0), AtomicUsize::new(0));
    let config = ProptestConfig { source_file: Some(file!()), ..ProptestConfig::with_cases(400) };
    let result = proptest::test_runner::TestRunner::new(config).run(&arb_expr(), |e| {
        let positive = Assumptions::positive([Symbol::new("x"), Symbol::new("a")]);
        for a in [&Assumptions::real(), &positive] {
            let mut nz = Normalizer::new(a);
            let n = nz.normalize(&e);
            // no claim (roots of constants, nested roots): nothing to check
            if nz.is_fixed_point(&n) {
                prop_assert_eq!(Normalizer::new(a).normalize(&n.to_expr()), n.clone(), "{}", n.to_expr());
                claimed.fetch_add(1, Relaxed);
            } else {
                not_claimed.fetch_add(1, Relaxed);
            }
            // what `normal_expr` remembers never changes a later normal form
            let x = nz.normal_expr(&e);
            prop_assert_eq!(nz.normalize(&x), Normalizer::new(a).normalize(&x), "{}", x);
        }
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    let (c, n) = (claimed.load(Relaxed), not_claimed.load(Relaxed));
    eprintln!("fixed points: {c} claimed and checked, {n} not claimed");
    assert!(c * 10 >= (c + n) * 6, "only {c} of {} normal forms claimed to be fixed points", c + n);
}
