//! The factoring's unit tests.

use super::*;
use motus_expr::parse;

fn f(s: &str) -> String {
    factor(&parse(s).unwrap()).to_string()
}

#[test]
fn content_of_every_term() {
    assert_eq!(f("l*m*phi'^2 + g*m*cos(phi)"), "m*(l*phi'^2 + g*cos(phi))");
    assert_eq!(f("F0*cos(t*w)/m - c*x'/m - k_s*x/m"), "(F0*cos(t*w) - c*x' - k_s*x)/m");
    assert_eq!(f("a*m*omega^2 - 2*m*omega*x'"), "m*omega*(a*omega - 2*x')");
}

#[test]
fn groups_of_some_terms() {
    assert_eq!(
        f("R/m - 2*Omega*x'*sin(lambda) - 2*Omega*z'*cos(lambda)"),
        "R/m - 2*Omega*(x'*sin(lambda) + z'*cos(lambda))"
    );
    assert_eq!(f("omega^2*x + a*k_s/m - k_s*x/m"), "omega^2*x + k_s*(a - x)/m");
}

#[test]
fn roots_merge_with_the_denominator() {
    assert_eq!(
        f(
            "(c*m*r'^2*sqrt(c^2*r^2 + 1) + c*m*omega^2*r^2*sqrt(c^2*r^2 + 1) + g*m*sqrt(c^2*r^2 + 1))/(c^2*r^2 + 1)"
        ),
        "m*(c*(r'^2 + omega^2*r^2) + g)/sqrt(c^2*r^2 + 1)"
    );
}

/// Ties in cost go the way the e-graph's extraction breaks them (nodes, then text).
#[test]
fn ties_as_the_egraph_breaks_them() {
    assert_eq!(f("c*r'^2 + c*omega^2*r^2 + g + c*r*x"), "c*(r'^2 + omega^2*r^2 + r*x) + g");
}

/// Nothing undefined becomes defined: `x` is not cancelled from `x*a/x` (not a normal
/// form, but `factor` is public), and `x^2*(...)/x` keeps the `1/x`.
#[test]
fn the_domain_is_kept() {
    let e = Expr::mul(vec![Expr::var("x"), Expr::var("a"), Expr::powi(Expr::var("x"), -1)]);
    assert!(factor(&e).to_string().contains('x'), "{}", factor(&e));
    let s = f("(a*x^2 + b*x^2)/(x*(y + 1))");
    assert!(s.contains('x'), "{s}");
}

/// `sqrt(P)/(-P) = -1/sqrt(P)` (Example 6.4's normal reaction).
#[test]
fn a_root_over_the_negated_sum() {
    assert_eq!(f("-c*kappa*m0*s'^2*sqrt(c^2 - s'^2)/(s'^2 - c^2)"), "c*kappa*m0*s'^2/sqrt(c^2 - s'^2)");
}

/// A monomial denominator distributed where that is cheaper (Example 6.3's friction).
#[test]
fn a_denominator_distributed() {
    let s = f("(g*sin(theta)*abs(v) - g*nu*v*cos(theta) - a_T*abs(v))/abs(v)");
    assert_eq!(s, "g*(sin(theta) - nu*v*cos(theta)/abs(v)) - a_T");
    // not when it would cancel from every term: the domain v != 0 stays
    let s = f("(a*abs(v) + b*abs(v)^2)/abs(v)");
    assert!(s.contains("/abs(v)") || s.contains("abs(v)^-1"), "{s}");
}

/// With `l` positive, `sqrt(l)/sqrt(l)` cancels inside a term, and the terms it makes
/// alike are collected (Foucault's closed form had `(5*g - 6*g)`).
#[test]
fn positive_bases_cancel_and_like_terms_collect() {
    let l = Expr::var("l");
    let (x, g) = (Expr::var("x"), Expr::var("g"));
    let root = Expr::sqrt(l.clone());
    let e = Expr::add(vec![
        Expr::mul(vec![
            Expr::int(5),
            g.clone(),
            x.clone(),
            root.clone(),
            Expr::pow(root.clone(), Expr::int(-1)),
        ]),
        Expr::mul(vec![Expr::int(-6), g.clone(), x.clone()]),
        Expr::var("y"),
    ]);
    let positive = Assumptions::positive(vec![l.as_sym().unwrap()]);
    assert_eq!(factor_assuming(&e, &positive).to_string(), "y - g*x");
    // without the assumption the root stays (l = 0 is outside the input's domain)
    assert!(factor(&e).to_string().contains("sqrt(l)"), "{}", factor(&e));
}

#[test]
fn nothing_to_take_out() {
    assert_eq!(f("x + y"), "x + y");
    assert_eq!(f("sin(x)"), "sin(x)");
}
