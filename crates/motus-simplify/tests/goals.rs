//! One-line goal tests of the whole simplifier (normal form, then e-graph), in the style of
//! egg's `tests/math.rs`: `input => expected`, each also checked numerically against the
//! input at random points (skipping points where either side is undefined).

use motus_expr::{Assumptions, Expr, Symbol, parse};
use motus_simplify::{Config, simplify};

mod common;
use common::{Domain, compare_at_random_points};

/// The same value wherever both sides are defined (a goal may widen the domain).
fn assert_same_values(input: &Expr, output: &Expr, positive: &[Symbol]) {
    let compared = compare_at_random_points(input, output, positive, 0x5eed, Domain::Skip);
    // a goal's domain may be half the box (`exp(log(x))`: 32 of the 64 points, the fewest of
    // the table), not less: a quarter compared, or a constant (one point, 64 times)
    let constant = input.symbols().is_empty() && output.symbols().is_empty();
    assert!(
        compared >= 16 || (constant && compared > 0),
        "{compared} of 64 points where both {input} and {output} are defined"
    );
}

fn run(input: &str, positive: &[&str], expected: &str) {
    let e = parse(input).unwrap_or_else(|err| panic!("{input}: {err:?}"));
    let positive: Vec<Symbol> = positive.iter().map(|s| Symbol::new(s)).collect();
    let cfg = Config::with_assumptions(Assumptions::positive(positive.iter().copied()));
    let got = simplify(&e, &cfg);
    assert_eq!(got.to_string(), expected, "simplify({input})");
    assert_same_values(&e, &got, &positive);
    // the expected text reads back to the result
    assert_eq!(parse(expected).ok(), Some(got.clone()), "{expected} does not read back");
    // simplifying again changes nothing
    assert_eq!(simplify(&got, &cfg), got, "simplify is not idempotent on {input}");
}

/// `input => expected` with every symbol real.
macro_rules! goals {
    ($($name:ident: $input:literal => $expected:literal;)*) => {
        $(#[test] fn $name() { run($input, &[], $expected); })*
    };
}

/// `input [positive symbols] => expected`.
macro_rules! goals_positive {
    ($($name:ident: $input:literal [$($p:literal),*] => $expected:literal;)*) => {
        $(#[test] fn $name() { run($input, &[$($p),*], $expected); })*
    };
}

// ----- collection and expansion (the normal form) -----------------------------------------
goals! {
    add_like_terms: "x + x" => "2*x";
    add_three: "x + 2*x + 3*x" => "6*x";
    cancel_terms: "x - x" => "0";
    mul_like_factors: "x*x" => "x^2";
    mul_powers: "x^2*x^3" => "x^5";
    power_of_power: "(x^2)^3" => "x^6";
    constants_fold: "2 + 3*4 - 1/2" => "27/2";
    decimal_exact: "0.1 + 0.2" => "3/10";
    rational_arith: "1/3 + 1/6" => "1/2";
    zero_times: "0*sin(x)" => "0";
    one_times: "1*x" => "x";
    minus_minus: "-(-x)" => "x";
    sub_sub: "a - (b - a)" => "2*a - b";
    expand_square_cancels: "(x + 1)^2 - x^2 - 2*x" => "1";
    expand_product_cancels: "(x + y)*(x - y) - x^2" => "-y^2";
    difference_of_cubes: "(a - b)*(a^2 + a*b + b^2)" => "a^3 - b^3";
    collect_coefficients: "a*x + b*x - a*x" => "b*x";
    distribute_constant: "2*(x + y) - 2*x" => "2*y";
    divide_by_monomial: "(x^2 + x)/x" => "x + 1";
    cancel_common_factor: "(x^2 - 1)/(x - 1)" => "x + 1";
    quotient_of_powers: "x^5/x^2" => "x^3";
    // as short as (x + y)/(x*y): the input is kept
    fraction_sum: "1/x + 1/y" => "1/x + 1/y";
    fraction_difference: "1/(x - 1) - 1/(x + 1)" => "2/(x^2 - 1)";
    nested_fraction: "1/(1/x)" => "x";
    negative_power: "x^-2*x^3" => "x";
    reciprocal_square: "1/x^2 * x^2" => "1";
    sum_over_denominator: "(a + b)/c - a/c" => "b/c";
    mixed_denominators: "x/2 + x/3" => "5*x/6";
    time_derivative_symbols: "phi'' + phi'' - 2*phi''" => "0";
    primes_are_symbols: "x'*x' - x'^2" => "0";
    product_of_sums_cancel: "(a + b)^2 - (a - b)^2" => "4*a*b";
    cube_expansion: "(x + 1)^3 - x^3 - 1" => "3*x^2 + 3*x";
    integer_powers_of_half: "(1/2)^3" => "1/8";
    pi_collects: "pi + pi" => "2*pi";
    pi_fraction: "pi/2 + pi/2" => "pi";
}

// ----- factoring and grouping (the e-graph) -------------------------------------------------
goals! {
    factor_common: "a*b + a*c" => "a*(b + c)";
    factor_common_three: "a*x + a*y + a*z" => "a*(x + y + z)";
    factor_product: "m*g*x + m*g*y" => "g*m*(x + y)";
    factor_out_of_quotient: "g*x/l + g*y/l" => "g*(x + y)/l";
    factor_power: "x^2*y + x^2*z" => "x^2*(y + z)";
    keep_factored: "a*(b + c)" => "a*(b + c)";
    keep_square: "(x + 1)^2" => "(x + 1)^2";
    keep_cube: "(a + b)^3" => "(a + b)^3";
    keep_quotient: "g/l" => "g/l";
    keep_short_sum: "x + y" => "x + y";
    keep_difference: "x - y" => "x - y";
    stiffness_damping: "-k*x/m - c*x'/m" => "-(c*x' + k*x)/m";
}

// ----- trigonometry -------------------------------------------------------------------------
goals! {
    pythagoras: "sin(x)^2 + cos(x)^2" => "1";
    pythagoras_scaled: "3*sin(x)^2 + 3*cos(x)^2" => "3";
    pythagoras_of_sum: "sin(a + b)^2 + cos(a + b)^2" => "1";
    pythagoras_in_sum: "y + sin(x)^2 + cos(x)^2" => "y + 1";
    one_minus_sin2: "1 - sin(x)^2" => "cos(x)^2";
    one_minus_cos2: "1 - cos(x)^2" => "sin(x)^2";
    double_angle_sin: "2*sin(x)*cos(x)" => "sin(2*x)";
    double_angle_sin_kept: "sin(2*x)" => "sin(2*x)";
    double_angle_cos: "cos(x)^2 - sin(x)^2" => "cos(2*x)";
    double_angle_cos_kept: "cos(2*x)" => "cos(2*x)";
    // shorter than sin(2*x)/2
    half_product: "sin(x)*cos(x)" => "sin(x)*cos(x)";
    sin_odd: "sin(-x)" => "-sin(x)";
    cos_even: "cos(-x)" => "cos(x)";
    sin_odd_sum: "sin(x) + sin(-x)" => "0";
    tan_quotient: "sin(x)/cos(x)" => "tan(x)";
    tan_times_cos: "tan(x)*cos(x)" => "sin(x)";
    sin_pi: "sin(pi)" => "0";
    cos_pi: "cos(pi)" => "-1";
    sin_half_pi: "sin(pi/2)" => "1";
    sin_shift_pi: "sin(x + pi)" => "-sin(x)";
    cos_shift_half_pi: "cos(pi/2 - x)" => "sin(x)";
    sin_shift_two_pi: "sin(x + 2*pi)" => "sin(x)";
    cos_shift_three_half_pi: "cos(x + 3*pi/2)" => "sin(x)";
    sin_addition_contracted: "sin(a)*cos(b) + cos(a)*sin(b)" => "sin(a + b)";
    cos_addition_contracted: "cos(a)*cos(b) - sin(a)*sin(b)" => "cos(a + b)";
    sin_addition_kept: "sin(a + b)" => "sin(a + b)";
    triple_angle: "3*sin(x) - 4*sin(x)^3" => "sin(3*x)";
    sin_squared_kept: "sin(x)^2" => "sin(x)^2";
    sec_identity: "1/cos(x)^2 - tan(x)^2" => "1";
    cot_like: "cos(x)/sin(x)*tan(x)" => "1";
    sin_zero: "sin(0)" => "0";
    cos_zero: "cos(0)" => "1";
    asin_odd: "asin(-x)" => "-asin(x)";
    atan_odd: "atan(-x) + atan(x)" => "0";
    sin_cos_product_sum: "sin(x)^4 + 2*sin(x)^2*cos(x)^2 + cos(x)^4" => "1";
    cos_fourth_minus_sin_fourth: "cos(x)^4 - sin(x)^4" => "cos(2*x)";
    pendulum_tension_form: "m*g*cos(phi) + m*l*phi'^2" => "m*(l*phi'^2 + g*cos(phi))";
}

// ----- hyperbolic, exponential, logarithm ------------------------------------------------
goals! {
    hyperbolic_pythagoras: "cosh(u)^2 - sinh(u)^2" => "1";
    hyperbolic_pythagoras_scaled: "a*cosh(u)^2 - a*sinh(u)^2" => "a";
    sinh_odd: "sinh(-u)" => "-sinh(u)";
    cosh_even: "cosh(-u)" => "cosh(u)";
    tanh_quotient: "sinh(u)/cosh(u)" => "tanh(u)";
    sinh_double: "2*sinh(u)*cosh(u)" => "sinh(2*u)";
    cosh_double: "cosh(u)^2 + sinh(u)^2" => "cosh(2*u)";
    one_plus_sinh2: "1 + sinh(u)^2" => "cosh(u)^2";
    exp_sum: "exp(a)*exp(b)" => "exp(a + b)";
    exp_sum_kept: "exp(a + b)" => "exp(a + b)";
    exp_difference: "exp(a)/exp(b)" => "exp(a - b)";
    exp_zero: "exp(0)" => "1";
    exp_log: "exp(log(x))" => "x";
    exp_log_power: "exp(2*log(x))" => "x^2";
    log_exp: "log(exp(x))" => "x";
    log_one: "log(1)" => "0";
    damping_factor: "exp(-nu*t)*exp(nu*t)" => "1";
    exp_square: "exp(x)^2" => "exp(2*x)";
}

// ----- roots and absolute values ----------------------------------------------------------
goals! {
    sqrt_square_real: "sqrt(x^2)" => "abs(x)";
    sqrt_of_square_kept: "sqrt(x)^2" => "x";
    sqrt_four: "sqrt(4)" => "2";
    // 2*sqrt(2) is the normal form, but longer
    sqrt_eight: "sqrt(8)" => "sqrt(8)";
    sqrt_quarter: "sqrt(1/4)" => "1/2";
    sqrt_half: "sqrt(1/2)" => "sqrt(1/2)";
    cube_root_exact: "(-8)^(1/3)" => "-2";
    three_halves: "(R^2 + z^2)^(3/2)" => "(R^2 + z^2)^(3/2)";
    three_halves_product: "(R^2 + z^2)*sqrt(R^2 + z^2)" => "(R^2 + z^2)^(3/2)";
    root_quotient: "(R^2 + z^2)/sqrt(R^2 + z^2)" => "sqrt(R^2 + z^2)";
    inverse_root_squared: "1/sqrt(x)^2" => "1/x";
    abs_square: "abs(x)^2" => "x^2";
    abs_of_square: "abs(x^2)" => "x^2";
    abs_of_negative: "abs(-x)" => "abs(x)";
    abs_constant: "abs(-3/2)" => "3/2";
    abs_product: "abs(2*x)" => "2*abs(x)";
    sign_constant: "sign(-5)" => "-1";
    sqrt_fourth_power: "sqrt(x^4)" => "x^2";
    sqrt_times_sqrt_same: "sqrt(x + 1)*sqrt(x + 1)" => "x + 1";
    sqrt_content: "sqrt(4*x + 4)" => "2*sqrt(x + 1)";
    sqrt_cos_identity: "sqrt(1 - cos(x)^2)" => "abs(sin(x))";
}

goals_positive! {
    sqrt_square_positive: "sqrt(l^2)" ["l"] => "l";
    abs_positive: "abs(m)" ["m"] => "m";
    abs_positive_product: "abs(m*g)" ["m", "g"] => "g*m";
    abs_negative_product: "abs(-m*g)" ["m", "g"] => "g*m";
    cancel_positive: "l/l" ["l"] => "1";
    sqrt_positive_product: "sqrt(g/l)^2" ["g", "l"] => "g/l";
    grouping_6_86e: "sqrt(p^2 - p^2*zeta^2)" ["p"] => "p*sqrt(1 - zeta^2)";
    grouping_6_86e_kept: "p*sqrt(1 - zeta^2)" ["p"] => "p*sqrt(1 - zeta^2)";
    damped_frequency: "sqrt(k/m - c^2/(4*m^2))" ["k", "m", "c"] => "sqrt(4*k*m - c^2)/(2*m)";
    frequency_squared: "sqrt(g/l)*sqrt(g/l)" ["g", "l"] => "g/l";
    sqrt_product_positive: "sqrt(a)*sqrt(b)" ["a", "b"] => "sqrt(a*b)";
    sqrt_of_positive_product: "sqrt(a^2*b)" ["a", "b"] => "a*sqrt(b)";
    log_product_positive: "log(a*b) - log(a)" ["a", "b"] => "log(b)";
    log_power_positive: "log(a^3)" ["a"] => "3*log(a)";
    exp_log_positive: "exp(log(a) + log(b))" ["a", "b"] => "a*b";
    sign_positive: "sign(m*g)" ["m", "g"] => "1";
    sign_negative: "sign(-m)" ["m"] => "-1";
    // the normal form takes the root of the perfect square (a, b positive)
    sqrt_square_sum_positive: "sqrt(a^2 + 2*a*b + b^2)" ["a", "b"] => "a + b";
    natural_frequency: "sqrt(k/m)*sqrt(m/k)" ["k", "m"] => "1";
    // the rationalised c*m0/sqrt(c^2 - v^2) is no shorter
    relativistic_factor: "m0/sqrt(1 - v^2/c^2)" ["c", "m0"] => "m0/sqrt(1 - v^2/c^2)";
    harmonic_energy: "(m*v^2 + k*x^2)/2 - m*v^2/2" ["m", "k"] => "k*x^2/2";
    pendulum_frequency: "sqrt(g/l)" ["g", "l"] => "sqrt(g/l)";
    magnification: "1/sqrt((1 - r^2)^2 + (2*zeta*r)^2)" ["zeta"] => "1/sqrt(4*r^2*zeta^2 + (1 - r^2)^2)";
}

// ----- equations of the chapter --------------------------------------------------------------
goals! {
    cylindrical_transverse_6_4: "(2*r*r'*phi' + r^2*phi'')/r" => "r*phi'' + 2*phi'*r'";
    cylindrical_radial_6_4: "r'' - r*phi'^2" => "r'' - r*phi'^2";
    spherical_azimuth_6_5: "(2*r*r'*phi'*sin(theta) + r^2*phi''*sin(theta) + r^2*phi'*theta'*cos(theta))/r + r*phi'*theta'*cos(theta)" => "r*phi''*sin(theta) + 2*phi'*(r*theta'*cos(theta) + r'*sin(theta))";
    simple_pendulum_6_67b: "-m*g*sin(phi)/(m*l)" => "-g*sin(phi)/l";
    damped_oscillator_6_82: "(-c*x' - k*x + F0*cos(w*t))/m" => "(F0*cos(t*w) - c*x' - k*x)/m";
    coriolis_cross_term: "2*Omega*sin(lambda)*y' - 2*Omega*sin(lambda)*y'" => "0";
    centripetal: "r*omega^2*cos(phi)^2 + r*omega^2*sin(phi)^2" => "omega^2*r";
    energy_conservation_pendulum: "m*l^2*phi'^2/2 - m*g*l*cos(phi) - (m*l^2*phi'^2/2 - m*g*l*cos(phi))" => "0";
    projectile_range: "2*v^2*sin(a)*cos(a)/g" => "v^2*sin(2*a)/g";
    cartesian_to_polar_speed: "(r'*cos(phi) - r*phi'*sin(phi))^2 + (r'*sin(phi) + r*phi'*cos(phi))^2" => "r^2*phi'^2 + r'^2";
    spherical_speed: "(r'*sin(theta))^2 + (r*theta'*cos(theta))^2 + (r'*cos(theta))^2 + (r*theta'*sin(theta))^2" => "r^2*theta'^2 + r'^2";
    kinetic_energy_cylindrical: "m*((r'*cos(phi) - r*phi'*sin(phi))^2 + (r'*sin(phi) + r*phi'*cos(phi))^2 + z'^2)/2" => "m*(r^2*phi'^2 + r'^2 + z'^2)/2";
}
