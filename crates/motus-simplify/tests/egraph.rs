//! Goal tests of the e-graph simplifier: one line each, `check(input, expected)`. Every goal
//! is also checked numerically: input and output are evaluated at random points and must be
//! defined at the same points and agree there.

use motus_expr::{Assumptions, Expr, Symbol, parse};
use motus_simplify::egraph::{EgraphConfig, EgraphOutcome, StopReason, cost, egraph_simplify};

fn read(src: &str) -> Expr {
    parse(src).unwrap_or_else(|e| panic!("cannot parse {src:?}: {e:?}"))
}

fn config(positive: &[&str]) -> EgraphConfig {
    EgraphConfig {
        assumptions: Assumptions::positive(positive.iter().map(|s| Symbol::new(s))),
        ..EgraphConfig::default()
    }
}

/// `input` simplifies to `expected` with every symbol real.
#[track_caller]
fn check(input: &str, expected: &str) {
    check_with(&[], input, expected);
}

/// `input` simplifies to `expected` with the `positive` symbols positive.
#[track_caller]
fn check_with(positive: &[&str], input: &str, expected: &str) {
    let (input, expected) = (read(input), read(expected));
    let cfg = config(positive);
    let out = egraph_simplify(&input, &cfg);
    assert!(
        out.expr == expected,
        "{input}\n  gave     {}\n  expected {expected}\n  ({:?}, {} iterations, {} nodes, cost {} -> {})",
        out.expr,
        out.stop,
        out.iterations,
        out.nodes,
        out.cost_before,
        out.cost_after,
    );
    assert!(out.cost_after <= out.cost_before);
    assert_eq!(out.cost_after, cost(&out.expr));
    assert_same_function(&input, &out.expr, &cfg.assumptions);
}

/// A small deterministic generator (xorshift64*), so that failures reproduce.
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `a` and `b` are defined at the same random points, agree there to 1e-9 relative, and the
/// points are not all outside their domain.
#[track_caller]
fn assert_same_function(a: &Expr, b: &Expr, assumptions: &Assumptions) {
    let agreed = compare_at_random_points(a, b, assumptions, 1e-9, false);
    let vector = |e: &Expr| {
        let mut any = false;
        e.visit(&mut |n| any |= matches!(n.kind(), motus_expr::Kind::Call(f, _) if f.is_vector()));
        any
    };
    assert!(agreed > 0 || vector(a), "{a} is defined at none of the points");
}

/// Whether a sum inside `e` lands on an integer up to rounding (`u - u`, or
/// `sin(u)^2 + cos(u)^2`): where it matters (`(u - u)/(u - u)` is 1 in floating point,
/// `sqrt(log(sin(u)^2 + cos(u)^2))` undefined) the point proves nothing either way. At a
/// random point a sum that is not an identity lands that close to an integer with
/// probability about 1e-12.
fn cancels(e: &Expr, env: &dyn Fn(Symbol) -> Option<f64>) -> bool {
    let mut found = false;
    e.visit(&mut |n| {
        if let motus_expr::Kind::Add(terms) = n.kind() {
            let values: Vec<f64> = terms.iter().filter_map(|t| t.eval(env).ok()).collect();
            let largest = values.iter().fold(1f64, |m, v| m.max(v.abs()));
            let sum: f64 = values.iter().sum();
            let integral = values.iter().all(|v| v.fract() == 0.0);
            found |= values.len() == terms.len() && !integral && (sum - sum.round()).abs() <= 1e-12 * largest;
        }
    });
    found
}

/// The random points of [`compare_at_random_points`].
const POINTS: usize = 64;

/// Panics unless `a` and `b` are defined at the same random points and agree there to
/// `tolerance` relative; returns at how many points both were defined. With `random_input`,
/// points where a sum lands on an integer are skipped (see [`cancels`]).
#[track_caller]
fn compare_at_random_points(
    a: &Expr,
    b: &Expr,
    assumptions: &Assumptions,
    tolerance: f64,
    random_input: bool,
) -> usize {
    let mut symbols = a.symbols();
    symbols.extend(b.symbols());
    symbols.sort();
    symbols.dedup();
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut agreed = 0;
    for _ in 0..POINTS {
        let values: Vec<(Symbol, f64)> = symbols
            .iter()
            .map(|&s| {
                let u = rng.unit();
                (s, if assumptions.is_positive(s) { 0.1 + 2.9 * u } else { 6.0 * u - 3.0 })
            })
            .collect();
        let values = &values;
        let at = |scale: f64| move |s: Symbol| values.iter().find(|(t, _)| *t == s).map(|(_, v)| *v * scale);
        // Rounding decides points near a pole (`1/(sin(x)^2 + cos(x)^2 - 1)` is about 1e16 in
        // floating point) and points where a tiny change of the arguments changes the value a
        // lot (`sin(exp(exp(5)))`): such points prove nothing either way.
        let (ea, eb) = (a.eval(&at(1.0)), b.eval(&at(1.0)));
        let nudged = a.eval(&at(1.0 + 1e-12));
        let ill_conditioned = match (&ea, &nudged) {
            (Ok(x), Ok(y)) => (x - y).abs() > 1e-8 * 1f64.max(x.abs()),
            (Ok(_), Err(_)) | (Err(_), Ok(_)) => true,
            (Err(_), Err(_)) => false,
        };
        let huge = |v: &Result<f64, _>| v.as_ref().is_ok_and(|v| v.abs() > 1e9);
        let rounding_decides = random_input && (cancels(a, &at(1.0)) || cancels(b, &at(1.0)));
        if ill_conditioned || huge(&ea) || huge(&eb) || rounding_decides {
            continue;
        }
        match (ea, eb) {
            (Ok(x), Ok(y)) => {
                let scale = 1f64.max(x.abs()).max(y.abs());
                assert!((x - y).abs() <= tolerance * scale, "{a} = {x} but {b} = {y} at {values:?}");
                agreed += 1;
            }
            (Err(_), Err(_)) => {}
            (x, y) => panic!("{a} is {x:?} but {b} is {y:?} at {values:?}"),
        }
    }
    agreed
}

// ----- trigonometric ---------------------------------------------------------------------------

#[test]
fn double_angle_sine() {
    check("2*sin(x)*cos(x)", "sin(2*x)");
}

#[test]
fn pythagoras() {
    check("sin(x)^2 + cos(x)^2", "1");
}

#[test]
fn pythagoras_scaled() {
    check("m*g*sin(phi)^2 + m*g*cos(phi)^2", "m*g");
}

#[test]
fn pythagoras_among_other_terms() {
    check("a*sin(x)^2 + b + a*cos(x)^2", "a + b");
}

#[test]
fn pythagoras_needs_a_total_argument() {
    // at x = 0 the left side is undefined
    check("sin(1/x)^2 + cos(1/x)^2", "sin(1/x)^2 + cos(1/x)^2");
}

#[test]
fn one_minus_sine_squared() {
    check("1 - sin(x)^2", "cos(x)^2");
}

#[test]
fn one_minus_cosine_squared() {
    check("1 - cos(x)^2", "sin(x)^2");
}

#[test]
fn scaled_one_minus_sine_squared() {
    check("l - l*sin(theta)^2", "l*cos(theta)^2");
}

#[test]
fn double_angle_cosine() {
    check("cos(x)^2 - sin(x)^2", "cos(2*x)");
}

#[test]
fn angle_sum_sine() {
    check("sin(a)*cos(b) + cos(a)*sin(b)", "sin(a + b)");
}

#[test]
fn angle_sum_cosine() {
    check("cos(a)*cos(b) - sin(a)*sin(b)", "cos(a + b)");
}

#[test]
fn angle_difference_sine() {
    check("sin(a)*cos(b) - cos(a)*sin(b)", "sin(a - b)");
}

#[test]
fn triple_angle_sine() {
    check("3*sin(x) - 4*sin(x)^3", "sin(3*x)");
}

#[test]
fn tangent() {
    check("sin(x)/cos(x)", "tan(x)");
}

#[test]
fn sine_is_odd() {
    check("sin(-x)", "-sin(x)");
}

#[test]
fn cosine_is_even() {
    check("cos(-x)", "cos(x)");
}

#[test]
fn cancelling_trigonometric_terms() {
    check("m*x''*cos(t)^2 + m*x''*sin(t)^2 + m*y''*cos(t)*sin(t) - m*y''*sin(t)*cos(t)", "m*x''");
}

// ----- hyperbolic ------------------------------------------------------------------------------

#[test]
fn hyperbolic_pythagoras() {
    check("cosh(u)^2 - sinh(u)^2", "1");
}

#[test]
fn hyperbolic_tangent() {
    check("sinh(u)/cosh(u)", "tanh(u)");
}

#[test]
fn hyperbolic_double_angle() {
    check("cosh(u)^2 + sinh(u)^2", "cosh(2*u)");
}

#[test]
fn hyperbolic_double_angle_from_the_normal_form() {
    check("2*sinh(u)^2 + 1", "cosh(2*u)");
}

#[test]
fn hyperbolic_cosine_squared() {
    check("1 + sinh(u)^2", "cosh(u)^2");
}

// ----- algebra ---------------------------------------------------------------------------------

#[test]
fn factoring() {
    check("a*b + a*c", "a*(b + c)");
}

#[test]
fn factoring_a_sign_and_a_number() {
    check("2*Omega*y'*sin(lambda) - 2*Omega*z'*cos(lambda)", "2*Omega*(y'*sin(lambda) - z'*cos(lambda))");
}

#[test]
fn factoring_two_ways() {
    check("a*b*c + a*b*d + a*e*c + a*e*d", "a*(b + e)*(c + d)");
}

#[test]
fn factoring_a_power() {
    check("x^3*y + x^2*y^2 + x*y^3 + x*y", "x*y*(x^2 + x*y + y^2 + 1)");
}

#[test]
fn factoring_the_pendulum_tension() {
    check("m*l*theta'^2 + m*g*cos(theta)", "m*(l*theta'^2 + g*cos(theta))");
}

#[test]
fn a_square_of_a_sum_stays_expanded() {
    // a^2 + b*(2*a + b) is shorter by two symbols but reads worse: grouping costs
    check("a^2 + 2*a*b + b^2", "a^2 + 2*a*b + b^2");
}

#[test]
fn one_term_per_acceleration_contribution() {
    check(
        "r*theta'' + 2*r'*theta' - r*phi'^2*sin(theta)*cos(theta)",
        "r*theta'' + 2*r'*theta' - r*phi'^2*sin(theta)*cos(theta)",
    );
}

#[test]
fn a_common_denominator() {
    check("F0*cos(w*t)/m - c*x'/m - k*x/m", "(F0*cos(w*t) - c*x' - k*x)/m");
}

#[test]
fn collecting_a_repeated_term() {
    check("x + x", "2*x");
}

#[test]
fn collecting_coefficients() {
    check("2*x + 3*x", "5*x");
}

#[test]
fn cancelling_terms() {
    check("a*(b + c) - a*b", "a*c");
}

#[test]
fn already_readable_stays() {
    check("-g*sin(phi)/l", "-g*sin(phi)/l");
}

// ----- powers ----------------------------------------------------------------------------------

#[test]
fn square() {
    check("x*x", "x^2");
}

#[test]
fn adding_exponents() {
    check("x^2*x^3", "x^5");
}

#[test]
fn quotient_of_a_real_symbol_stays() {
    // x/x is undefined at 0: replacing it by 1 would be unsound
    check("x/x", "x/x");
}

#[test]
fn quotient_of_a_positive_symbol() {
    check_with(&["l"], "l/l", "1");
}

#[test]
fn lowering_a_power_of_a_real_symbol_stays() {
    check("x^2/x", "x^2/x");
}

#[test]
fn lowering_a_power_of_a_positive_symbol() {
    check_with(&["l"], "l^2/l", "l");
}

#[test]
fn cancelling_a_positive_factor() {
    check_with(&["m", "r"], "(m*r^2*phi'' + 2*m*r*r'*phi')/(m*r^2)", "phi'' + 2*r'*phi'/r");
}

// ----- roots and absolute values ---------------------------------------------------------------

#[test]
fn root_of_a_square_is_the_absolute_value() {
    check("sqrt(x^2)", "abs(x)");
}

#[test]
fn root_of_a_positive_square() {
    check_with(&["l"], "sqrt(l^2)", "l");
}

#[test]
fn root_of_a_fourth_power() {
    check("sqrt(x^4)", "x^2");
}

#[test]
fn grouped_root_stays() {
    check("p*sqrt(1 - zeta^2)", "p*sqrt(1 - zeta^2)");
}

#[test]
fn root_of_a_positive_factor_comes_out() {
    check_with(&["p"], "sqrt(p^2 - p^2*zeta^2)", "p*sqrt(1 - zeta^2)");
}

#[test]
fn root_of_a_real_factor_stays_inside() {
    // abs(p)*sqrt(1 - zeta^2) is undefined at p = 0, zeta = 2, where the root is 0
    check("sqrt(p^2 - p^2*zeta^2)", "sqrt(p^2*(1 - zeta^2))");
}

#[test]
fn product_of_roots_of_real_symbols_stays() {
    // sqrt(x)*sqrt(y) is undefined for x, y < 0, where sqrt(x*y) is defined
    check("sqrt(x)*sqrt(y)", "sqrt(x)*sqrt(y)");
}

#[test]
fn product_of_roots_of_positive_symbols() {
    check_with(&["k", "m"], "sqrt(k)*sqrt(m)", "sqrt(k*m)");
}

#[test]
fn root_times_root_of_a_real_symbol_stays() {
    // sqrt(x)*sqrt(x) is undefined for x < 0, where x is defined
    check("sqrt(x)*sqrt(x)", "sqrt(x)*sqrt(x)");
}

#[test]
fn absolute_value_of_a_real_symbol_stays() {
    check("abs(x)", "abs(x)");
}

#[test]
fn absolute_value_of_a_positive_symbol() {
    check_with(&["l"], "abs(l)", "l");
}

#[test]
fn absolute_value_of_a_square() {
    check("abs(x^2)", "x^2");
}

#[test]
fn absolute_value_of_a_product() {
    check_with(&["m"], "abs(-2*m*v)", "2*m*abs(v)");
}

// ----- exponential and logarithm ---------------------------------------------------------------

#[test]
fn exp_of_log_of_a_real_symbol_stays() {
    check("exp(log(x))", "exp(log(x))");
}

#[test]
fn exp_of_log_of_a_positive_symbol() {
    check_with(&["l"], "exp(log(l))", "l");
}

#[test]
fn log_of_exp() {
    check("log(exp(x))", "x");
}

#[test]
fn product_of_exponentials() {
    check("exp(a)*exp(b)", "exp(a + b)");
}

#[test]
fn quotient_of_exponentials() {
    check("exp(a)/exp(b)", "exp(a - b)");
}

#[test]
fn power_of_an_exponential() {
    check("exp(x)^2", "exp(2*x)");
}

#[test]
fn decaying_exponential_stays() {
    check("A*exp(-nu*t)", "A*exp(-nu*t)");
}

#[test]
fn sum_of_logarithms_of_positive_symbols() {
    check_with(&["a", "b"], "log(a) + log(b)", "log(a*b)");
}

// ----- vector functions pass through ------------------------------------------------------------

#[test]
fn vector_functions_are_opaque() {
    check("dot(a, b) + dot(a, b)", "2*dot(a, b)");
}

#[test]
fn vector_functions_in_products() {
    check("m*norm(v)*cross(a, b) + m*norm(v)*unit(w)", "m*norm(v)*(cross(a, b) + unit(w))");
}

// ----- the outcome -----------------------------------------------------------------------------

#[test]
fn cost_reads_like_the_text() {
    let c = |s: &str| cost(&read(s));
    assert_eq!(c("a - b"), c("a + b"));
    assert_eq!(c("a/b"), c("a*b"));
    assert_eq!(c("-a"), c("a") + 1);
    assert_eq!(c("x^2"), c("x") + 2);
    assert!(c("x^2") < c("x*x"));
    assert!(c("a*(b + c)") < c("a*b + a*c"));
    assert!(c("-sin(x)") < c("sin(-x)"));
}

#[test]
fn never_worse_than_the_input() {
    let hard = hard_cases();
    for (positive, src) in hard {
        let e = read(src);
        let out = egraph_simplify(&e, &config(positive));
        assert!(out.cost_after <= out.cost_before, "{src}: {out:?}");
        // egg checks the node limit between rules' applications: one rule may overshoot it
        assert!(out.nodes <= 2 * EgraphConfig::default().node_limit, "{src}: {out:?}");
        assert_same_function(&e, &out.expr, &config(positive).assumptions);
    }
}

#[test]
fn a_node_limit_is_an_outcome() {
    let cfg = EgraphConfig { node_limit: 500, ..EgraphConfig::default() };
    let e = read("a1*x1 + a1*x2 + a1*x3 + a1*x4 + a2*x1 + a2*x2 + a2*x3 + a2*x4 + a3*x5 + a3*x6 + b");
    let out = egraph_simplify(&e, &cfg);
    assert_eq!(out.stop, StopReason::NodeLimit);
    assert!(out.cost_after <= out.cost_before);
    assert_same_function(&e, &out.expr, &cfg.assumptions);
}

#[test]
fn an_iteration_limit_is_an_outcome() {
    let cfg = EgraphConfig { iter_limit: 1, ..EgraphConfig::default() };
    let out = egraph_simplify(&read("2*sin(x)*cos(x) + a*b + a*c"), &cfg);
    assert_eq!((out.stop, out.iterations), (StopReason::IterationLimit, 1));
}

#[test]
fn small_inputs_saturate() {
    let out = egraph_simplify(&read("2*sin(x)*cos(x)"), &EgraphConfig::default());
    assert_eq!(out.stop, StopReason::Saturated);
}

/// Inputs that grow the e-graph to its limits: (positive symbols, expression).
fn hard_cases() -> Vec<(&'static [&'static str], &'static str)> {
    vec![
        (
            &[],
            "m*r''*sin(a)^2 + m*r''*cos(a)^2 - m*r*phi'^2*sin(a)^2 - m*r*phi'^2*cos(a)^2 + k*r - k*l + c*r' - F",
        ),
        (&[], "a1*x1 + a1*x2 + a1*x3 + a1*x4 + a2*x1 + a2*x2 + a2*x3 + a2*x4 + a3*x5 + a3*x6 + b"),
        (&["m", "r"], "(m*r^2*phi'' + 2*m*r*r'*phi')/(m*r^2)"),
        (&["r"], "r*phi''*sin(theta) + 2*r'*phi'*sin(theta) + 2*r*phi'*theta'*cos(theta)"),
        (&["p"], "sqrt(p^2 - p^2*zeta^2)*exp(-zeta*p*t)*(A*cos(p*t) + B*sin(p*t))"),
    ]
}

fn summary(out: &EgraphOutcome) -> String {
    format!(
        "{} {:?} {} {} {} {}",
        out.expr, out.stop, out.iterations, out.nodes, out.cost_before, out.cost_after
    )
}

#[test]
fn deterministic_in_one_process() {
    for (positive, src) in hard_cases() {
        let e = read(src);
        let first = summary(&egraph_simplify(&e, &config(positive)));
        let second = summary(&egraph_simplify(&e, &config(positive)));
        assert_eq!(first, second);
    }
}

/// Prints the outcomes of the hard cases when asked to by `deterministic_across_processes`.
#[test]
fn print_hard_cases() {
    let Some(order) = std::env::var_os("MOTUS_EGG_PRINT") else { return };
    // Create the symbols in a different order in each process: their interned ids differ,
    // and nothing in the output may depend on them.
    let text: String = hard_cases().iter().map(|(_, s)| *s).collect::<Vec<_>>().join(" ");
    let mut names: Vec<&str> =
        text.split(|c: char| !(c.is_alphanumeric() || c == '_')).filter(|w| !w.is_empty()).collect();
    if order == "reversed" {
        names.reverse();
    }
    for n in names {
        Symbol::new(n);
    }
    for (positive, src) in hard_cases() {
        println!("EGG: {}", summary(&egraph_simplify(&read(src), &config(positive))));
    }
}

#[test]
fn deterministic_across_processes() {
    let run = |order: &str| {
        let out = std::process::Command::new(std::env::current_exe().expect("the test binary"))
            .args(["--exact", "print_hard_cases", "--nocapture", "--test-threads=1"])
            .env("MOTUS_EGG_PRINT", order)
            .output()
            .expect("the test binary runs");
        let text = String::from_utf8_lossy(&out.stdout).into_owned();
        // the harness may print its "test … " prefix on the same line
        text.lines().filter_map(|l| l.split_once("EGG: ")).map(|(_, r)| r.to_owned()).collect::<Vec<_>>()
    };
    let (a, b) = (run("forward"), run("reversed"));
    assert_eq!(a.len(), hard_cases().len());
    assert_eq!(a, b);
}

// ----- soundness on random expressions ---------------------------------------------------------

/// A random expression over the real `x`, `y` and the positive `l`, of about `depth` levels.
/// Subterms repeat often (`pool`), as the rules look for repeated subterms (`u/u`, `u - u`).
fn random_expr(rng: &mut Rng, depth: u32, pool: &mut Vec<Expr>) -> Expr {
    let e = fresh_expr(rng, depth, pool);
    pool.push(e.clone());
    e
}

fn fresh_expr(rng: &mut Rng, depth: u32, pool: &mut Vec<Expr>) -> Expr {
    let pick = |rng: &mut Rng, n: usize| ((rng.unit() * n as f64) as usize).min(n - 1);
    if !pool.is_empty() && rng.unit() < 0.25 {
        return pool[pick(rng, pool.len())].clone();
    }
    if depth == 0 || rng.unit() < 0.2 {
        return match pick(rng, 6) {
            0 => Expr::var("x"),
            1 => Expr::var("y"),
            2 => Expr::var("l"),
            3 => Expr::int(pick(rng, 4) as i64 - 1),
            4 => Expr::rational(1, 2),
            _ => Expr::var("x"),
        };
    }
    let mut sub = |rng: &mut Rng| random_expr(rng, depth - 1, pool);
    match pick(rng, 14) {
        0 | 1 => Expr::add(vec![sub(rng), sub(rng)]),
        2 | 3 => Expr::mul(vec![sub(rng), sub(rng)]),
        4 => Expr::sub(sub(rng), sub(rng)),
        5 => Expr::div(sub(rng), sub(rng)),
        6 => {
            let exps = [
                Expr::int(2),
                Expr::int(3),
                Expr::int(-1),
                Expr::int(-2),
                Expr::rational(1, 2),
                Expr::rational(-1, 2),
                Expr::rational(1, 3),
                Expr::rational(1, 6),
            ];
            Expr::pow(sub(rng), exps[pick(rng, exps.len())].clone())
        }
        7 => Expr::sin(sub(rng)),
        8 => Expr::cos(sub(rng)),
        // of a leaf only: exp(1/x^2) overflows near 0, which would read as undefined
        9 => Expr::call1(motus_expr::Func::Exp, random_expr(rng, 0, &mut Vec::new())),
        10 => Expr::call1(motus_expr::Func::Log, sub(rng)),
        11 => Expr::call1(motus_expr::Func::Abs, sub(rng)),
        12 => Expr::powi(Expr::sin(sub(rng)), 2) + Expr::powi(Expr::cos(sub(rng)), 2),
        _ => Expr::neg(sub(rng)),
    }
}

/// 300 random expressions by default; `MOTUS_EGG_FUZZ_CASES` and `MOTUS_EGG_FUZZ_SEED` run
/// more, or others.
#[test]
fn random_expressions_keep_their_values_and_domains() {
    let env =
        |name: &str, default: u64| std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default);
    let cfg = EgraphConfig { iter_limit: 8, node_limit: 5_000, ..config(&["l"]) };
    let mut rng = Rng(env("MOTUS_EGG_FUZZ_SEED", 0x0123_4567_89AB_CDEF));
    let cases = env("MOTUS_EGG_FUZZ_CASES", 300);
    let mut agreed = 0;
    for _ in 0..cases {
        let e = random_expr(&mut rng, 4, &mut Vec::new());
        let out = egraph_simplify(&e, &cfg);
        assert!(out.cost_after <= out.cost_before);
        // looser: random nestings such as cos(exp(exp(x))) are badly conditioned
        agreed += compare_at_random_points(&e, &out.expr, &cfg.assumptions, 1e-6, true);
    }
    // the skips (undefined, ill-conditioned, huge, rounding-decided points) leave most points
    // compared (measured: 85% with the default seed)
    let total = cases as usize * POINTS;
    eprintln!("{agreed} of {total} points compared");
    assert!(agreed * 10 >= total * 6, "only {agreed} of {total} points compared");
}
