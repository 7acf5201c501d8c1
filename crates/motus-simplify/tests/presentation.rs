//! Goal tests of the presentation stage (`motus_simplify::present`, and `simplify` with the
//! configuration of `derive`: no general e-graph, the presentation on): `input => expected`,
//! each checked numerically against the input at random points (the same values wherever the
//! input is defined, and defined exactly there), and never costlier than the input.
//!
//! The inputs are the forms the factoring pass gives on the models of issue 12: a disk on a
//! turntable, a pendulum on a turning table, a bead on a spinning hoop, a charge in a field
//! switched by `sign`.

use motus_expr::{Assumptions, Expr, Normalizer, Symbol, parse};
use motus_simplify::{Config, cost, present, simplify};

mod common;
use common::{Domain, Points, compare_at_random_points};

/// The same value wherever either side is defined, and the same domain; at least 48 of the 64
/// points compared.
fn assert_same_function(input: &Expr, output: &Expr, positive: &[Symbol]) {
    let compared = compare_at_random_points(input, output, positive, 0x9e37, Domain::Same);
    assert!(compared >= 48, "{compared} of 64 points where {input} is defined");
}

fn symbols(names: &[&str]) -> Vec<Symbol> {
    names.iter().map(|s| Symbol::new(s)).collect()
}

/// The derivation's configuration: the factored normal form, then the presentation stage.
fn derive_config(positive: &[Symbol]) -> Config {
    Config {
        iter_limit: 0,
        ties_to_fewer_operations: true,
        ..Config::with_assumptions(Assumptions::positive(positive.iter().copied()))
    }
}

/// `present(input)` is `expected` (as text), the same function, no costlier; and simplifying
/// the input's normal form as `derive` does gives the same text.
fn goal(input: &str, positive: &[&str], expected: &str) {
    let e = parse(input).unwrap_or_else(|err| panic!("{input}: {err:?}"));
    let positive = symbols(positive);
    let cfg = derive_config(&positive);
    let got = present(&e, &cfg);
    assert_same_function(&e, &got, &positive);
    assert_eq!(got.to_string(), expected, "present({input})");
    assert!(cost(&got) <= cost(&e), "{got} ({}) costs more than {input} ({})", cost(&got), cost(&e));
    // equal by the normal form too (an oracle of its own: the algebra, not the rules)
    let mut nz = Normalizer::new(&cfg.assumptions);
    assert!(nz.equivalent(&e, &got), "{input} and {got} have different normal forms");
    // the whole derivation stage, from the normal form, reaches the same form
    let normal = nz.normal_expr(&e);
    assert_eq!(simplify(&normal, &cfg).to_string(), expected, "simplify of the normal form {normal}");
    // presenting again changes nothing
    assert_eq!(present(&got, &cfg), got, "present is not idempotent on {input}");
}

// ----- Pythagorean identities: the cheaper side -------------------------------------------

#[test]
fn one_minus_sine_squared_is_cosine_squared() {
    goal("1 - sin(u)^2", &[], "cos(u)^2");
}

#[test]
fn one_minus_cosine_squared_is_sine_squared() {
    goal("1 - cos(u)^2", &[], "sin(u)^2");
}

#[test]
fn cosh_squared_minus_one_is_sinh_squared() {
    goal("cosh(u)^2 - 1", &[], "sinh(u)^2");
}

#[test]
fn one_plus_sinh_squared_is_cosh_squared() {
    goal("1 + sinh(u)^2", &[], "cosh(u)^2");
}

/// A bead on a hoop spinning about its vertical diameter: the factored form of its radial
/// term, `omega^2*r*(1 - sin(alpha)^2)`, is `omega^2*r*cos(alpha)^2`.
#[test]
fn pythagoras_with_a_common_factor() {
    goal("omega^2*r*(1 - sin(alpha)^2)", &["omega", "r"], "omega^2*r*cos(alpha)^2");
    goal("omega^2*r - omega^2*r*sin(alpha)^2", &["omega", "r"], "omega^2*r*cos(alpha)^2");
}

/// Among other terms of a sum, with a common factor in a denominator.
#[test]
fn pythagoras_among_other_terms() {
    goal("g*x - k/m + k*cosh(x)^2/m", &["k", "m", "g"], "g*x + k*sinh(x)^2/m");
}

// ----- a constant distributed or collected ------------------------------------------------

/// A charge in a field switched off at `x = l`: `(E*q*(1 - sign(x - l))/m - 2*g)/2`.
#[test]
fn a_constant_distributed_over_a_sum() {
    goal("(E*q*(1 - sign(x - l))/m - 2*g)/2", &["E", "q", "m", "g", "l"], "E*q*(1 - sign(x - l))/(2*m) - g");
}

#[test]
fn a_constant_collected_from_a_sum() {
    goal("2*a*c + 2*b*d + 2*e", &[], "2*(a*c + b*d + e)");
}

// ----- perfect squares --------------------------------------------------------------------

/// A disk on a turntable: `x*(Omega^2 + omega^2 + 2*Omega*omega)`.
#[test]
fn a_perfect_square_inside_a_product() {
    goal("x*(Omega^2 + omega^2 + 2*Omega*omega)", &["Omega", "omega"], "x*(Omega + omega)^2");
}

/// A pendulum on a turning table: `l*(phi'^2 + 2*omega*phi' + omega^2)`.
#[test]
fn a_perfect_square_of_a_rate() {
    goal("l*(phi'^2 + 2*omega*phi' + omega^2)", &["l", "omega"], "l*(phi' + omega)^2");
}

#[test]
fn a_perfect_square_of_a_difference_among_other_terms() {
    goal("a^2 - 2*a*b + b^2 + sin(c)", &[], "(a - b)^2 + sin(c)");
}

/// From the normal form, and in `derive` too: the factoring pass folds the perfect square
/// itself before this stage sees the sum.
#[test]
fn a_perfect_square_of_monomials_with_coefficients() {
    let e = parse("4*x^2*y^2 + 12*x*y*z + 9*z^2").expect("parses");
    let got = present(&e, &derive_config(&[]));
    assert_eq!(got.to_string(), "(2*x*y + 3*z)^2");
    assert_same_function(&e, &got, &[]);
    assert!(Normalizer::new(&Assumptions::real()).equivalent(&e, &got));
    assert_eq!(simplify(&e, &Config::default()), got);
    assert_eq!(simplify(&e, &derive_config(&[])).to_string(), "(2*x*y + 3*z)^2");
}

/// With a negative power, the square keeps the same domain (`x = 0` excluded on both sides).
#[test]
fn a_perfect_square_with_a_reciprocal() {
    goal("x^2 + 2 + x^-2", &[], "(x + 1/x)^2");
}

// ----- what the stage must not do ---------------------------------------------------------

/// Nothing cheaper: the input stands, unchanged.
#[test]
fn a_form_with_nothing_to_present_stands() {
    for input in ["x^2 + y^2", "a*b + c", "sin(u)^2 + 2", "1 - sin(u)^3", "x*(a + b)/3"] {
        let e = parse(input).expect("parses");
        let got = present(&e, &derive_config(&[]));
        assert_eq!(got, e, "{input}");
    }
}

/// Not a square of monomials with integer exponents: `sqrt(x)^2` would widen the domain of
/// `x + 2*sqrt(x*y) + y`, which is undefined for negative `x`.
#[test]
fn no_square_of_roots() {
    let e = parse("x + 2*sqrt(x)*sqrt(y) + y").expect("parses");
    let got = present(&e, &derive_config(&[]));
    assert_eq!(got, e);
}

/// The stage is off when the configuration says so.
#[test]
fn presentation_off_is_the_identity() {
    let e = parse("1 - sin(u)^2").expect("parses");
    let cfg = Config { presentation: false, ..derive_config(&[]) };
    assert_eq!(present(&e, &cfg), e);
}

/// Deterministic: the same text every run, also for a sum where several rules apply.
#[test]
fn presentation_is_deterministic() {
    let e = parse("4*(1 - sin(u)^2)*(a^2 + 2*a*b + b^2) + 4*c - 4*c*cos(w)^2").expect("parses");
    let cfg = derive_config(&[]);
    let first = present(&e, &cfg);
    assert!(cost(&first) < cost(&e), "{first}");
    assert_same_function(&e, &first, &[]);
    for _ in 0..5 {
        assert_eq!(present(&e, &cfg).to_string(), first.to_string());
    }
}

/// A sum under a root keeps its terms: `sqrt((a + b)^2)` is the normal form's to reduce (to
/// `abs(a + b)`), not a presentation.
#[test]
fn no_perfect_square_under_a_root() {
    let e = parse("sqrt(a^2 + 2*a*b + b^2) + x*(c^2 + 2*c*d + d^2)").expect("parses");
    let got = present(&e, &derive_config(&[]));
    assert_eq!(got.to_string(), "x*(c + d)^2 + sqrt(a^2 + b^2 + 2*a*b)");
    assert_same_function(&e, &got, &[]);
}

/// The common factor of a sum's terms, symbols too, each at the exponent nearest zero: from
/// the normal form's numerator `F0*k_s - F0*m*w^2` of a forced oscillator's response.
#[test]
fn a_common_factor_collected_from_a_sum() {
    goal("F0*k_s*x^-2 - F0*m*w^2*x^-3", &[], "F0*(k_s - m*w^2/x)/x^2");
}

/// Not `-Q*cos(u)^2/cos(u)`: inside a quotient by `cos(u)` the identity leaves a factor that
/// cannot cancel (the input is undefined where `cos(u) = 0`); the form stands.
#[test]
fn no_base_above_and_below_the_line() {
    let e = parse("Q*(sin(u)^2 - 1)/cos(u)").expect("parses");
    let got = present(&e, &derive_config(&[]));
    assert_eq!(got, e, "{got}");
}

/// Friction against the sliding crate (6.8b), `m*a_CT = W*(sin(theta) - nu*cos(theta)) - m*a_T`
/// with `W = m*g` and the friction's direction `sign(x')`: the factor `g*m` that two of the
/// three terms share is collected: `m` from all, then `g` from the two only. With `g` alone
/// shared the two forms cost the same, and derive's tie-break by printed operations (8 against
/// 9) collects it too.
#[test]
fn a_factor_of_some_terms_collected() {
    goal(
        "g*m*sin(theta) - g*m*nu*cos(theta)*sign(x') - m*a_T",
        &["g", "m", "nu"],
        "m*(g*(sin(theta) - nu*cos(theta)*sign(x')) - a_T)",
    );
    goal(
        "g*sin(theta) - g*nu*cos(theta)*sign(x') - a_T",
        &["g", "nu"],
        "g*(sin(theta) - nu*cos(theta)*sign(x')) - a_T",
    );
}

/// A collection that costs what it saves is taken by derive's tie-break (fewer printed
/// operations) and not by the calculator's configuration, which keeps the sum as written
/// (the kinematic components of (6.5), `r'' - r*theta'^2 - r*phi'^2*sin(theta)^2`).
#[test]
fn a_partial_collection_that_only_ties() {
    goal("a*b + a*c + d", &[], "d + a*(b + c)");
    goal("a*b + a*c + d*e", &[], "d*e + a*(b + c)");
    let calculator = Config { iter_limit: 0, ..Config::default() };
    for input in ["a*b + a*c + d", "a*b + a*c + d*e", "r'' - r*theta'^2 - r*phi'^2*sin(theta)^2"] {
        let e = parse(input).expect("parses");
        assert_eq!(present(&e, &calculator), e, "{input}");
    }
}

// ----- a positive factor taken into a fractional power ------------------------------------

/// The relativistic constant force (6.25a): `F0*(c^2 - x'^2)^(3/2)/(c^3*m0)` is
/// `F0*(1 - x'^2/c^2)^(3/2)/m0` for `c > 0`; the same with a square root (the Cartesian
/// pendulum's `g*sqrt(l^2 - x^2)/l = g*sqrt(1 - x^2/l^2)`, the cosine of its angle).
#[test]
fn a_positive_reciprocal_into_a_power() {
    for (input, positive, expected) in [
        ("F0*(c^2 - v^2)^(3/2)/(c^3*m0)", &["F0", "c", "m0"][..], "F0*(1 - v^2/c^2)^(3/2)/m0"),
        ("g*sqrt(l^2 - x^2)/l", &["g", "l"][..], "g*sqrt(1 - x^2/l^2)"),
    ] {
        let e = parse(input).expect("parses");
        let positive = symbols(positive);
        let cfg = derive_config(&positive);
        let got = present(&e, &cfg);
        assert_eq!(got.to_string(), expected, "present({input})");
        assert!(cost(&got) < cost(&e), "{got} is not cheaper than {input}");
        assert!(Normalizer::new(&cfg.assumptions).equivalent(&e, &got), "{input} and {got}");
        assert_inside_the_root_agree(&e, &got);
    }
}

/// The same values at points where the root's radicand is positive (`v`, `x` below `c`, `l`:
/// the forms above are defined on half the usual sample box).
fn assert_inside_the_root_agree(input: &Expr, output: &Expr) {
    let mut points = Points(0x5eed);
    for _ in 0..64 {
        let radius = 0.2 + 2.0 * points.next_unit();
        let inside = radius * (2.0 * points.next_unit() - 1.0);
        let scale = 0.2 + 2.0 * points.next_unit();
        let env = |s: Symbol| match s.name() {
            "c" | "l" => Some(radius),
            "v" | "x" => Some(inside),
            _ => Some(scale),
        };
        let (a, b) = (input.eval(&env).expect("defined"), output.eval(&env).expect("defined"));
        assert!((a - b).abs() <= 1e-9 * a.abs().max(1.0), "{input} = {a} but {output} = {b}");
    }
}

/// Not for a symbol that may be negative (`(c^2 - v^2)^(3/2)/c^3` changes sign with `c`, the
/// power does not), nor when the exponent does not divide the reciprocal's (`c^-1` into a
/// `3/2` power would need `c^(-2/3)`).
#[test]
fn no_reciprocal_into_a_power_without_its_sign() {
    for (input, positive) in
        [("F0*(c^2 - v^2)^(3/2)/(c^3*m0)", &["F0", "m0"][..]), ("(c^2 - v^2)^(3/2)/c", &["c"][..])]
    {
        let e = parse(input).expect("parses");
        let got = present(&e, &derive_config(&symbols(positive)));
        assert_eq!(got, e, "{input} gave {got}");
    }
}

// ----- sines and cosines of sums and differences -------------------------------------------

/// A linked particle's projections (the double pendulum, issue 13): the normal form expands
/// `cos(phi1 - phi2)` into `sin(phi1)*sin(phi2) + cos(phi1)*cos(phi2)`; the presentation
/// contracts it again, with any common factor and among other terms.
#[test]
fn an_angle_difference_contracted() {
    goal("l2*m2*(sin(phi1)*sin(phi2) + cos(phi1)*cos(phi2))", &["l2", "m2"], "l2*m2*cos(phi1 - phi2)");
    goal("a*sin(x)*cos(y) - a*cos(x)*sin(y) + z", &[], "z + a*sin(x - y)");
    goal("cos(x)*cos(y) - sin(x)*sin(y)", &[], "cos(x + y)");
    goal("2*sin(x)*cos(y) + 2*cos(x)*sin(y)", &[], "2*sin(x + y)");
}

/// No contraction of unlike products (`sin(x)*sin(y) + cos(x)*cos(z)`), nor of a sine and
/// cosine of one angle (that is `sin(2*x)/2`, the e-graph's, not a sum's).
#[test]
fn no_angle_sum_without_its_partner() {
    for input in ["sin(x)*sin(y) + cos(x)*cos(z)", "sin(x)*sin(y) + 2*cos(x)*cos(y)"] {
        let e = parse(input).expect("parses");
        let got = present(&e, &derive_config(&[]));
        assert_eq!(got, e, "{input} gave {got}");
        assert_same_function(&e, &got, &[]);
    }
}
