use super::*;

/// The numerator of the normal form of a polynomial written as text.
fn poly(src: &str) -> Poly {
    let real = Assumptions::real();
    let n = Normalizer::new(&real).normalize(&crate::parse(src).expect("parses"));
    assert!(n.den.is_one(), "{src} is a polynomial");
    n.num
}

fn mul(a: &Poly, b: &Poly) -> Poly {
    a.mul_raw(b)
}

/// The common factor `a/a'` found by [`cancel_common_factor`] (one when none is).
fn common_factor(a: &Poly, b: &Poly) -> Poly {
    match cancel_common_factor(a, b) {
        None => Poly::one(),
        Some((qa, qb)) => {
            let g = a.exact_div(&qa).expect("the cofactor divides");
            assert_eq!(mul(&g, &qa), *a);
            assert_eq!(mul(&g, &qb), *b, "one factor for both");
            g
        }
    }
}

/// `g` divides the found common factor of `a*g` and `b*g`.
fn check_multiple(a: &str, b: &str, g: &str) {
    let (a, b, g) = (poly(a), poly(b), poly(g));
    let found = common_factor(&mul(&a, &g), &mul(&b, &g));
    assert!(
        found.exact_div(&g).is_some(),
        "gcd {:?} is not a multiple of {}",
        found.to_expr().to_string(),
        g.to_expr()
    );
}

#[test]
fn gcd_of_products_is_a_multiple_of_the_common_factor() {
    check_multiple("x + 1", "x - 1", "x + 2");
    check_multiple("x^2 + 1", "x + 3", "x^3 - 2*x + 5");
    check_multiple("x + y", "x - y", "x*y + 1");
    check_multiple("c^2 - v^2", "1", "c^2 - v^2");
    check_multiple("1 + c^2*r^2", "r", "1 + c^2*r^2");
    check_multiple("3*a^2 - b + 7", "a*b - 2", "(a + b + c)^2");
    check_multiple("z^3 - x", "y^2 + z", "x*y*z - 5*x + 1/3");
    check_multiple("(x + y)^3", "(x + y)^2*(x - y)", "1");
    check_multiple("sin(x) + y", "sin(x) - y", "sin(x)^2 + 2*sin(x)*y + 7");
    check_multiple("sqrt(y) + 1", "sqrt(y)*x + 2", "x + sqrt(y)");
    check_multiple("cos(x)*m + 1", "2", "cos(x) + sin(x)");
    // large coefficients: the first evaluation point is too small
    check_multiple("1234567*x^3 - 999999*y", "x*y - 424242", "987654321*x^2 + 123456789*y + 1");
    check_multiple("x^4 + x^3 + x^2 + x + 1", "x - 1", "x^4 - x^3 + x^2 - x + 1");
}

#[test]
fn gcd_of_random_products() {
    // products of small random polynomials in three variables (a fixed linear congruential
    // sequence, so that the test is deterministic)
    let mut state: u64 = 20261213;
    let mut next = |m: u64| {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (state >> 33) % m
    };
    let vars = ["x", "y", "z"];
    let random_poly = |next: &mut dyn FnMut(u64) -> u64| {
        let terms = 1 + next(4);
        let mut s = String::from("0");
        for _ in 0..terms {
            let c = next(11) as i64 - 5;
            s.push_str(&format!(" + ({c})"));
            for v in vars {
                s.push_str(&format!("*{v}^{}", next(3)));
            }
        }
        s.push_str(&format!(" + {}", 1 + next(3)));
        s
    };
    for _ in 0..60 {
        let a = random_poly(&mut next);
        let b = random_poly(&mut next);
        let g = random_poly(&mut next);
        check_multiple(&a, &b, &g);
    }
}

#[test]
fn modular_arithmetic() {
    for a in [1, 2, 3, 12_345, MOD_P - 1, MOD_P / 2] {
        assert_eq!(mod_mul(a, mod_inv(a)), 1, "{a}");
    }
    assert_eq!(mod_q(&Q::Small(-1, 2)), Some(mod_mul(MOD_P - 1, mod_inv(2))));
    assert_eq!(mod_q(&Q::Small(1, MOD_P as i64)), None);
    // (x - 1)(x + 2) and (x - 1)(x - 3): a common factor of degree one
    let m = |c: i64| c.rem_euclid(MOD_P as i64) as u64;
    assert_eq!(mod_gcd_degree(&mut vec![m(-2), 1, 1], &mut vec![3, m(-4), 1]), 1);
    assert_eq!(mod_gcd_degree(&mut vec![m(-2), 1, 1], &mut vec![3, 2, 1]), 0);
}

/// Random small polynomials in `x`, `y`, `sin(z)` (a fixed linear congruential sequence,
/// so that the test is deterministic).
struct Random(u64);

impl Random {
    fn next(&mut self, m: u64) -> u64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 33) % m
    }

    fn poly(&mut self) -> String {
        self.poly_in("x", "y", "sin(z)")
    }

    fn poly_in(&mut self, x: &str, y: &str, z: &str) -> String {
        let mut s = format!("{}", 1 + self.next(3));
        for _ in 0..1 + self.next(3) {
            let c = self.next(9) as i64 - 4;
            s.push_str(&format!(" + ({c})*{x}^{}*{y}^{}*{z}^{}", self.next(3), self.next(2), self.next(3)));
        }
        s
    }
}

#[test]
fn normal_form_of_random_quotients_with_a_common_factor() {
    let real = Assumptions::real();
    let mut rng = Random(7);
    for _ in 0..200 {
        let (p, q, g) = (rng.poly(), rng.poly(), rng.poly());
        if [&q, &g].iter().any(|e| crate::parse(e).expect("parses").normal(&real).is_zero()) {
            continue;
        }
        let reduced = crate::parse(&format!("({p})/({q})")).expect("parses");
        let with_factor = crate::parse(&format!("(({p})*({g}))/(({q})*({g}))")).expect("parses");
        let n = Normalizer::new(&real).normalize(&with_factor);
        assert!(
            with_factor.equivalent(&reduced, &real),
            "({p})*({g}) / ({q})*({g}): {} vs {}",
            with_factor.normal(&real),
            reduced.normal(&real)
        );
        assert_eq!(n, Normalizer::new(&real).normalize(&reduced), "({p})*({g}) / ({q})*({g})");
        // the normal form of the normal form is itself
        assert_eq!(Normalizer::new(&real).normalize(&n.to_expr()), n);
    }
}

#[test]
fn random_quotients_with_relations_stay_equivalent_and_fixed() {
    // with kernels that have relations, a factor may be hidden by the reduction (then it
    // stays), but whatever is cancelled keeps the value, and the result is a fixed point
    let real = Assumptions::real();
    let mut rng = Random(11);
    for _ in 0..150 {
        let [p, q, g] = [0; 3].map(|_| rng.poly_in("x", "sqrt(y)", "cos(z)"));
        if [&q, &g].iter().any(|e| crate::parse(e).expect("parses").normal(&real).is_zero()) {
            continue;
        }
        let reduced = crate::parse(&format!("({p})/({q})")).expect("parses");
        let with_factor = crate::parse(&format!("(({p})*({g}))/(({q})*({g}))")).expect("parses");
        assert!(with_factor.equivalent(&reduced, &real), "({p})*({g}) / ({q})*({g})");
        let n = Normalizer::new(&real).normalize(&with_factor);
        assert_eq!(Normalizer::new(&real).normalize(&n.to_expr()), n, "({p})*({g}) / ({q})*({g})");
    }
}

#[test]
fn coprime_polynomials_have_no_common_factor() {
    for (a, b) in [
        ("x + 1", "x - 1"),
        ("x^2 + y^2", "x + y"),
        ("x*y - 1", "x - y"),
        ("c^4*r^4 + 2*c^2*r^2 + 1", "c^2*r^2 + 2"),
        ("sin(x) + 1", "sin(x) - 1"),
        ("x + 1", "y + 1"),
        ("2*x + 4", "3*x + 9"),
    ] {
        assert!(cancel_common_factor(&poly(a), &poly(b)).is_none(), "{a}, {b}");
    }
}

#[test]
fn monomial_common_factor_of_kernels_with_relations() {
    // cos(x) has no negative powers, so it is not monomial content of a denominator
    let a = poly("cos(x)*z + cos(x)*w");
    let b = poly("cos(x)*abs(y) + cos(x)");
    let g = common_factor(&a, &b);
    assert_eq!(g.to_expr().to_string(), "cos(x)");
}

#[test]
fn gcd_gives_up_within_limits() {
    // (1 + x1 + ... + x12)^2 and (1 + x1 + ... + x12)*(1 - x1): 12 shared variables
    let s: Vec<String> = (1..=12).map(|i| format!("x{i}")).collect();
    let sum = format!("1 + {}", s.join(" + "));
    let a = poly(&format!("({sum})^2"));
    let b = poly(&format!("({sum})*(1 - x1)"));
    let start = std::time::Instant::now();
    let _ = cancel_common_factor(&a, &b);
    assert!(start.elapsed().as_secs_f64() < 2.0, "bounded");
}

fn normal(src: &str) -> String {
    let real = Assumptions::real();
    crate::parse(src).expect("parses").normal(&real).to_string()
}

#[test]
fn normal_form_cancels_common_factors() {
    let short = normal("((c^2 - v^2)^4*F0)/((c^2 - v^2)^2*sqrt(c^2 - v^2))");
    assert_eq!(short, normal("F0*(c^2 - v^2)*sqrt(c^2 - v^2)"));
    assert_eq!(normal("(1 + c^2*r^2)*r/(c^4*r^4 + 2*c^2*r^2 + 1)"), normal("r/(1 + c^2*r^2)"));
    assert_eq!(normal("(x^2 - y^2)/(x^2 + 2*x*y + y^2)"), normal("(x - y)/(x + y)"));
    // expanded, as the solve of the relativistic equation of motion leaves it
    let expanded = "(6*F0*c*x'^4/m0 + F0*((x'^8/c^3 + c^5)/m0 - 4*(x'^6/c + c^3*x'^2)/m0))\
                    /(sqrt(c^2 - x'^2)*(x'^4 - 2*c^2*x'^2 + c^4))";
    assert_eq!(normal(expanded), "F0*sqrt(c^2 - x'^2)/(c*m0) - F0*x'^2*sqrt(c^2 - x'^2)/(c^3*m0)");
    assert_eq!(normal(expanded), normal("F0*(c^2 - x'^2)^(3/2)/(c^3*m0)"));
    let bead =
        "(r^3*(c^2*omega^2 - c^4*r'^2 - c^3*g) + r*(omega^2 - c^2*r'^2 - c*g))/(c^4*r^4 + 2*c^2*r^2 + 1)";
    assert_eq!(normal(bead), normal("r*(omega^2 - c^2*r'^2 - c*g)/(c^2*r^2 + 1)"));
    assert_eq!(normal("(sin(x)^2 - 1/4)/(2*sin(x) + 1)"), normal("sin(x)/2 - 1/4"));
    assert_eq!(normal("(a*sqrt(y) + a*x)/(sqrt(y)*z + x*z + sqrt(y) + x)"), normal("a/(z + 1)"));
    // factors that need the relations are not found: b^2 - y = (b - sqrt(y))*(b + sqrt(y))
    // only with sqrt(y)^2 = y
    assert_eq!(normal("(a*b + a*sqrt(y))/(b^2 - y)"), "(a*b + a*sqrt(y))/(b^2 - y)");
}

#[test]
fn cancelled_normal_form_is_a_fixed_point() {
    let real = Assumptions::real();
    for src in [
        "((c^2 - v^2)^4*F0)/((c^2 - v^2)^2*sqrt(c^2 - v^2))",
        "(1 + c^2*r^2)*r/(c^4*r^4 + 2*c^2*r^2 + 1)",
        "(x^3 - 1)/((x - 1)*sqrt(x^2 + x + 1))",
        "(a + sqrt(a^2 + 1))/(a^2 + 1 + a*sqrt(a^2 + 1))",
    ] {
        let once = crate::parse(src).expect("parses").normal(&real);
        let twice = once.normal(&real);
        assert_eq!(once, twice, "{src}");
    }
}
