//! The rewrite rules, one table, with guards as small named functions over the class facts.
//!
//! Every rule is an identity *with the same domain on both sides* (the e-graph uses each rule
//! in both directions): `x/x => 1` is absent because `x/x` is undefined at `0`, and a rule
//! that drops a subterm asks for that subterm to be defined everywhere (`total`). Guards are
//! proofs from the analysis (constants, signs, assumptions), never syntactic tests.

use egg::{Id, Rewrite, Subst, Var, rewrite};
use motus_expr::BigRational;
use num_traits::{One, Signed, Zero};

use super::analysis::{ClassFacts, Facts, MathGraph, is_even, odd_denominator};
use super::language::Math;

/// The rule table.
#[rustfmt::skip]
pub fn rules() -> Vec<Rewrite<Math, Facts>> {
    vec![
        // ----- algebra: commutativity and associativity (the scheduler keeps them in check),
        // identities, collection, distribution and factoring
        rewrite!("comm-add";     "(+ ?a ?b)"               => "(+ ?b ?a)"),
        rewrite!("comm-mul";     "(* ?a ?b)"               => "(* ?b ?a)"),
        rewrite!("assoc-add";    "(+ ?a (+ ?b ?c))"        => "(+ (+ ?a ?b) ?c)"),
        rewrite!("assoc-mul";    "(* ?a (* ?b ?c))"        => "(* (* ?a ?b) ?c)"),
        rewrite!("add-zero";     "(+ ?a 0)"                => "?a"),
        rewrite!("mul-one";      "(* ?a 1)"                => "?a"),
        rewrite!("add-self";     "(+ ?a ?a)"               => "(* 2 ?a)"),
        rewrite!("distribute";   "(* ?a (+ ?b ?c))"        => "(+ (* ?a ?b) (* ?a ?c))"),
        rewrite!("factor";       "(+ (* ?a ?b) (* ?a ?c))" => "(* ?a (+ ?b ?c))"),
        rewrite!("factor-one";   "(+ ?a (* ?a ?b))"        => "(* ?a (+ 1 ?b))"),
        // `-2*x = 2*(-x)`, so that `2*a - 2*b` factors as `2*(a - b)`
        rewrite!("neg-split";    "(* ?c ?a)"               => "(* (* -1 ?c) (* -1 ?a))"
                 if negative_non_unit("?c")),

        // ----- powers
        rewrite!("mul-self";     "(* ?a ?a)"                   => "(pow ?a 2)"),
        rewrite!("pow-one";      "(pow ?a 1)"                  => "?a"),
        // `x^3 = x*x^2`, so that `x^3 + x^2*y` factors as `x^2*(x + y)`
        rewrite!("pow-split";    "(pow ?a ?n)"                 => "(* ?a (pow ?a (+ ?n -1)))"
                 if small_power("?n")),
        rewrite!("pow-zero";     "(pow ?a 0)"                  => "1" if total_nonzero("?a")),
        rewrite!("pow-mul";      "(* (pow ?a ?m) (pow ?a ?n))" => "(pow ?a (+ ?m ?n))"
                 if exponents_add("?a", "?m", "?n")),
        rewrite!("pow-mul-base"; "(* ?a (pow ?a ?n))"          => "(pow ?a (+ ?n 1))"
                 if exponent_adds_one("?a", "?n")),
        rewrite!("pow-pow";      "(pow (pow ?a ?b) ?c)"        => "(pow ?a (* ?b ?c))"
                 if powers_compose("?a", "?b", "?c")),
        rewrite!("pow-pow-even"; "(pow (pow ?a ?b) ?c)"        => "(pow (abs ?a) (* ?b ?c))"
                 if even_powers_compose("?b", "?c")),
        rewrite!("abs-even-pow"; "(pow (abs ?a) ?n)"           => "(pow ?a ?n)" if even_integer("?n")),
        // `sqrt(a*b) <=> sqrt(a)*sqrt(b)` and other roots. Not integer powers: motus itself
        // distributes those over products, and `l = l^2*l^-1` would make `l^2` a power of a
        // product, and so on without end.
        rewrite!("root-split";   "(pow (* ?a ?b) ?e)"          => "(* (pow ?a ?e) (pow ?b ?e))"
                 if not_integer("?e") if power_distributes("?a", "?b", "?e")),
        rewrite!("root-mul";     "(* (pow ?a ?e) (pow ?b ?e))" => "(pow (* ?a ?b) ?e)"
                 if not_integer("?e") if power_distributes("?a", "?b", "?e")),
        rewrite!("sqrt-square";  "(pow (pow ?a 2) 1/2)"        => "(abs ?a)"),
        rewrite!("square-sqrt";  "(pow (pow ?a 1/2) 2)"        => "?a" if nonnegative("?a")),

        // ----- absolute value
        rewrite!("abs-nonneg";   "(abs ?a)"       => "?a" if nonnegative("?a")),
        rewrite!("abs-neg";      "(abs ?a)"       => "(* -1 ?a)" if negative("?a")),
        rewrite!("abs-mul";      "(abs (* ?a ?b))" => "(* (abs ?a) (abs ?b))"),

        // ----- trigonometric
        rewrite!("pythagoras";   "(+ (pow (sin ?x) 2) (pow (cos ?x) 2))" => "1" if total("?x")),
        rewrite!("pythagoras-scaled";
                 "(+ (* ?a (pow (sin ?x) 2)) (* ?a (pow (cos ?x) 2)))" => "?a" if total("?x")),
        rewrite!("cos-squared";  "(+ 1 (* -1 (pow (sin ?x) 2)))" => "(pow (cos ?x) 2)"),
        rewrite!("sin-squared";  "(+ 1 (* -1 (pow (cos ?x) 2)))" => "(pow (sin ?x) 2)"),
        rewrite!("sin-double";   "(* 2 (* (sin ?x) (cos ?x)))"   => "(sin (* 2 ?x))"),
        rewrite!("cos-double";   "(+ (pow (cos ?x) 2) (* -1 (pow (sin ?x) 2)))" => "(cos (* 2 ?x))"),
        rewrite!("cos-double-cos"; "(+ (* 2 (pow (cos ?x) 2)) -1)" => "(cos (* 2 ?x))"),
        rewrite!("cos-double-sin"; "(+ 1 (* -2 (pow (sin ?x) 2)))" => "(cos (* 2 ?x))"),
        rewrite!("sin-triple";   "(+ (* 3 (sin ?x)) (* -4 (pow (sin ?x) 3)))" => "(sin (* 3 ?x))"),
        rewrite!("sin-sum";      "(+ (* (sin ?a) (cos ?b)) (* (cos ?a) (sin ?b)))" => "(sin (+ ?a ?b))"),
        // for `b` other than `a`: `cos(u - u)` is a poor way to write `1`
        rewrite!("sin-diff";     "(+ (* (sin ?a) (cos ?b)) (* -1 (* (cos ?a) (sin ?b))))"
                 => "(sin (+ ?a (* -1 ?b)))" if distinct("?a", "?b")),
        rewrite!("cos-sum";      "(+ (* (cos ?a) (cos ?b)) (* -1 (* (sin ?a) (sin ?b))))"
                 => "(cos (+ ?a ?b))"),
        rewrite!("cos-diff";     "(+ (* (cos ?a) (cos ?b)) (* (sin ?a) (sin ?b)))" => "(cos (+ ?a (* -1 ?b)))"
                 if distinct("?a", "?b")),
        rewrite!("tan-quotient"; "(* (sin ?x) (pow (cos ?x) -1))" => "(tan ?x)"),
        rewrite!("sin-odd";      "(sin (* -1 ?x))" => "(* -1 (sin ?x))"),
        rewrite!("cos-even";     "(cos (* -1 ?x))" => "(cos ?x)"),
        rewrite!("tan-odd";      "(tan (* -1 ?x))" => "(* -1 (tan ?x))"),

        // ----- hyperbolic
        rewrite!("cosh-sinh";    "(+ (pow (cosh ?u) 2) (* -1 (pow (sinh ?u) 2)))" => "1" if total("?u")),
        rewrite!("cosh-squared"; "(+ 1 (pow (sinh ?u) 2))"        => "(pow (cosh ?u) 2)"),
        rewrite!("sinh-squared"; "(+ (pow (cosh ?u) 2) -1)"       => "(pow (sinh ?u) 2)"),
        rewrite!("sinh-double";  "(* 2 (* (sinh ?u) (cosh ?u)))"  => "(sinh (* 2 ?u))"),
        rewrite!("cosh-double";  "(+ (pow (cosh ?u) 2) (pow (sinh ?u) 2))" => "(cosh (* 2 ?u))"),
        rewrite!("cosh-double-sinh"; "(+ 1 (* 2 (pow (sinh ?u) 2)))" => "(cosh (* 2 ?u))"),
        rewrite!("cosh-double-cosh"; "(+ (* 2 (pow (cosh ?u) 2)) -1)" => "(cosh (* 2 ?u))"),
        rewrite!("tanh-quotient"; "(* (sinh ?u) (pow (cosh ?u) -1))" => "(tanh ?u)"),
        rewrite!("sinh-odd";     "(sinh (* -1 ?u))" => "(* -1 (sinh ?u))"),
        rewrite!("cosh-even";    "(cosh (* -1 ?u))" => "(cosh ?u)"),
        rewrite!("tanh-odd";     "(tanh (* -1 ?u))" => "(* -1 (tanh ?u))"),

        // ----- exponential and logarithm
        rewrite!("exp-log";      "(exp (log ?x))"          => "?x" if positive("?x")),
        rewrite!("log-exp";      "(log (exp ?x))"          => "?x"),
        rewrite!("exp-add";      "(* (exp ?a) (exp ?b))"   => "(exp (+ ?a ?b))"),
        // with `exp-add`, `exp(a)/exp(b) => exp(a - b)`
        rewrite!("exp-pow";      "(pow (exp ?a) ?n)"       => "(exp (* ?n ?a))"),
        rewrite!("log-add";      "(+ (log ?a) (log ?b))"   => "(log (* ?a ?b))"
                 if positive("?a") if positive("?b")),
        rewrite!("log-pow";      "(log (pow ?a ?n))"       => "(* ?n (log ?a))" if positive("?a")),
    ]
}

// ----- guards ---------------------------------------------------------------------------------

fn var(name: &str) -> Var {
    name.parse().expect("a pattern variable")
}

/// A guard on the facts of one matched class.
fn on(name: &str, test: fn(&ClassFacts) -> bool) -> impl Fn(&mut MathGraph, Id, &Subst) -> bool {
    let v = var(name);
    move |egraph, _, subst| test(&egraph[subst[v]].data)
}

fn total(name: &str) -> impl Fn(&mut MathGraph, Id, &Subst) -> bool {
    on(name, |f| f.total)
}

fn total_nonzero(name: &str) -> impl Fn(&mut MathGraph, Id, &Subst) -> bool {
    on(name, |f| f.total && f.nonzero)
}

fn positive(name: &str) -> impl Fn(&mut MathGraph, Id, &Subst) -> bool {
    on(name, |f| f.positive)
}

fn negative(name: &str) -> impl Fn(&mut MathGraph, Id, &Subst) -> bool {
    on(name, |f| f.negative)
}

fn nonnegative(name: &str) -> impl Fn(&mut MathGraph, Id, &Subst) -> bool {
    on(name, |f| f.nonnegative)
}

/// The two matched classes are not known to be equal.
fn distinct(a: &str, b: &str) -> impl Fn(&mut MathGraph, Id, &Subst) -> bool {
    let (a, b) = (var(a), var(b));
    move |egraph, _, subst| egraph.find(subst[a]) != egraph.find(subst[b])
}

fn even_integer(name: &str) -> impl Fn(&mut MathGraph, Id, &Subst) -> bool {
    on(name, |f| f.constant.as_ref().is_some_and(|n| n.is_integer() && is_even(n.numer())))
}

fn negative_non_unit(name: &str) -> impl Fn(&mut MathGraph, Id, &Subst) -> bool {
    on(name, |f| f.constant.as_ref().is_some_and(|n| n.is_negative() && !(-n).is_one()))
}

/// An integer from 2 to 12: powers worth splitting off one factor of.
fn small_power(name: &str) -> impl Fn(&mut MathGraph, Id, &Subst) -> bool {
    on(name, |f| {
        f.constant.as_ref().is_some_and(|n| {
            n.is_integer()
                && *n >= BigRational::from_integer(2.into())
                && *n <= BigRational::from_integer(12.into())
        })
    })
}

fn not_integer(name: &str) -> impl Fn(&mut MathGraph, Id, &Subst) -> bool {
    on(name, |f| f.constant.as_ref().is_some_and(|n| !n.is_integer()))
}

/// `a^m * a^n = a^(m+n)` with the same domain on both sides.
fn exponents_add(a: &str, m: &str, n: &str) -> impl Fn(&mut MathGraph, Id, &Subst) -> bool {
    let (a, m, n) = (var(a), var(m), var(n));
    move |egraph, _, subst| {
        powers_merge(&egraph[subst[a]].data, &egraph[subst[m]].data, &egraph[subst[n]].data)
    }
}

/// `a * a^n = a^(n+1)` with the same domain on both sides.
fn exponent_adds_one(a: &str, n: &str) -> impl Fn(&mut MathGraph, Id, &Subst) -> bool {
    let (a, n) = (var(a), var(n));
    move |egraph, _, subst| {
        let one = ClassFacts {
            constant: Some(num_traits::One::one()),
            positive: true,
            nonnegative: true,
            nonzero: true,
            total: true,
            negative: false,
        };
        powers_merge(&egraph[subst[a]].data, &one, &egraph[subst[n]].data)
    }
}

/// Whether `a^m * a^n` and `a^(m+n)` are defined at the same points (and then equal).
///
/// `a^m` with a rational `m` is defined where `a` is, except at `a = 0` when `m < 0`, and for
/// `a < 0` when `m` has an even denominator; for an odd denominator other than 1 it depends
/// on the evaluator (`Expr::eval` takes the real odd root, the principal branch is complex),
/// so the domains must agree under either reading. `m + n = 0` gives `a^0`, which the
/// constructors turn into `1`, so then `a^m` must be defined everywhere.
pub(crate) fn powers_merge(a: &ClassFacts, m: &ClassFacts, n: &ClassFacts) -> bool {
    let (Some(m), Some(n)) = (&m.constant, &n.constant) else {
        // symbolic exponents: only for a positive base, defined everywhere
        return a.positive && a.total && m.total && n.total;
    };
    let s = m + n;
    if s.is_zero() {
        return a.total && a.nonzero && (a.nonnegative || m.is_integer());
    }
    // at a = 0: both sides defined (all exponents positive) or both undefined (s < 0)
    let at_zero = a.nonzero || (m.is_positive() && n.is_positive()) || s.is_negative();
    // for a < 0: both sides defined (integer exponents), or both undefined (an even
    // denominator on each side), or real odd roots on both sides and no integer power
    let even = |e: &BigRational| !odd_denominator(e);
    let below_zero = a.nonnegative
        || (m.is_integer() && n.is_integer())
        || ((even(m) || even(n)) && even(&s))
        || (!even(m) && !even(n) && !s.is_integer());
    at_zero && below_zero
}

/// `(a^b)^c = a^(b*c)` with the same domain on both sides.
fn powers_compose(a: &str, b: &str, c: &str) -> impl Fn(&mut MathGraph, Id, &Subst) -> bool {
    let (a, b, c) = (var(a), var(b), var(c));
    move |egraph, _, subst| {
        let fa = &egraph[subst[a]].data;
        let (fb, fc) = (&egraph[subst[b]].data, &egraph[subst[c]].data);
        if fa.positive && fb.total && fc.total {
            return true;
        }
        let (Some(b), Some(c)) = (&fb.constant, &fc.constant) else { return false };
        if b.is_zero() || c.is_zero() {
            return false;
        }
        // at 0: `(0^b)^c` needs b > 0 and c > 0; `0^(bc)` needs bc > 0
        let at_zero = fa.nonzero || !(b.is_negative() && c.is_negative());
        // below 0: `(a^b)^c` and `a^(bc)` both need integer exponents
        let below_zero = fa.nonnegative || (b.is_integer() && c.is_integer());
        at_zero && below_zero
    }
}

/// `(a^b)^c = |a|^(b*c)` for an even integer `b`, with the same domain on both sides.
fn even_powers_compose(b: &str, c: &str) -> impl Fn(&mut MathGraph, Id, &Subst) -> bool {
    let (b, c) = (var(b), var(c));
    move |egraph, _, subst| {
        let (Some(b), Some(c)) = (&egraph[subst[b]].data.constant, &egraph[subst[c]].data.constant) else {
            return false;
        };
        // at 0: `(0^b)^c` needs b, c > 0 and `|0|^(bc)` needs bc > 0; below 0 both are defined
        b.is_integer() && is_even(b.numer()) && !c.is_zero() && !(b.is_negative() && c.is_negative())
    }
}

/// `(a*b)^e = a^e * b^e` with the same domain on both sides.
fn power_distributes(a: &str, b: &str, e: &str) -> impl Fn(&mut MathGraph, Id, &Subst) -> bool {
    let (a, b, e) = (var(a), var(b), var(e));
    move |egraph, _, subst| {
        let (fa, fb) = (&egraph[subst[a]].data, &egraph[subst[b]].data);
        // a positive factor: both sides are defined exactly where the other factor's power is;
        // two nonnegative factors: both are defined where `a`, `b` and `e` are (and not at 0
        // for e < 0); an integer power: as for any product
        fa.positive
            || fb.positive
            || (fa.nonnegative && fb.nonnegative)
            || egraph[subst[e]].data.constant.as_ref().is_some_and(BigRational::is_integer)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn constant(n: i64, d: i64) -> ClassFacts {
        ClassFacts::of_constant(BigRational::new(n.into(), d.into()))
    }

    #[test]
    fn exponent_merging_keeps_the_domain() {
        let real = ClassFacts { total: true, ..ClassFacts::default() };
        let positive = ClassFacts {
            total: true,
            positive: true,
            nonnegative: true,
            nonzero: true,
            ..ClassFacts::default()
        };
        // x^2 * x^3 = x^5 everywhere
        assert!(powers_merge(&real, &constant(2, 1), &constant(3, 1)));
        // x * x^-1 is undefined at 0, 1 is not
        assert!(!powers_merge(&real, &constant(1, 1), &constant(-1, 1)));
        assert!(powers_merge(&positive, &constant(1, 1), &constant(-1, 1)));
        // x^2 * x^-1 is undefined at 0, x is not
        assert!(!powers_merge(&real, &constant(2, 1), &constant(-1, 1)));
        // x^-2 * x = x^-1: both undefined at 0
        assert!(powers_merge(&real, &constant(-2, 1), &constant(1, 1)));
        // sqrt(x) * sqrt(x) is undefined below 0, x is not
        assert!(!powers_merge(&real, &constant(1, 2), &constant(1, 2)));
        // sqrt(x) * x = x^(3/2): both undefined below 0
        assert!(powers_merge(&real, &constant(1, 2), &constant(1, 1)));
        // x^(1/6) * x^(1/6) is undefined below 0, the real cube root x^(1/3) is not
        assert!(!powers_merge(&real, &constant(1, 6), &constant(1, 6)));
        // cube roots: x^(1/3) * x^(1/3) = x^(2/3) in either reading of odd roots
        assert!(powers_merge(&real, &constant(1, 3), &constant(1, 3)));
        // but x^(1/3) * x^(2/3) = x only with real odd roots
        assert!(!powers_merge(&real, &constant(1, 3), &constant(2, 3)));
    }

    #[test]
    fn every_guard_names_bound_variables() {
        // Rewrite::new (inside `rewrite!`) checks the right-hand sides; this builds them all.
        let rules = rules();
        let mut names: Vec<_> = rules.iter().map(|r| r.name.as_str()).collect();
        let n = names.len();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), n, "rule names are unique");
    }
}
