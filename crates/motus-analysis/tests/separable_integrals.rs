//! The separable first integral (§6.13.1's reduction for `x'' = f(x)*g(x')`, issue 15 item 1):
//! `x'' = v*dv/dx` separates into `integral(v/g(v), v) = integral(f(x), x) + C`, i.e.
//! `H(x') = Phi(x) + C`. Each relation is compared with a hand derivation (by the normal form
//! AND at random points, up to the constant of integration), and each period with an
//! independent quadrature of the hand-derived `v(x)`.

mod common;

use common::{Lcg, e, hand_built, sym};
use motus_analysis::{SeparableIntegral, System, first_integral, separable_first_integral};
use motus_expr::{Assumptions, Expr, Symbol};

fn separable(sys: &System) -> SeparableIntegral {
    separable_first_integral(sys).unwrap_or_else(|why| panic!("no separable first integral: {why}"))
}

/// `a - b` is a constant (the two antiderivatives agree up to `C`): `d(a - b)/dz = 0` by the
/// normal form, and `a - b` takes one value at 40 random points of `z` in `[lo, hi)` (the other
/// symbols fixed), at least 20 of them compared.
fn same_up_to_constant(a: &Expr, b: &Expr, z: Symbol, fixed: &[(&str, f64)], lo: f64, hi: f64) {
    let difference = a - b;
    let derivative = difference.diff(z).unwrap();
    let assumptions = Assumptions::positive(fixed.iter().map(|(n, _)| Symbol::new(n)));
    assert!(
        derivative.equivalent(&Expr::zero(), &assumptions),
        "d({a} - ({b}))/d{z} is not 0 by the normal form"
    );
    let mut rng = Lcg::new(5);
    let mut values = Vec::new();
    for _ in 0..40 {
        let at = rng.next(lo, hi);
        let env = |s: Symbol| {
            if s == z { Some(at) } else { fixed.iter().find(|(n, _)| Symbol::new(n) == s).map(|p| p.1) }
        };
        if let Ok(d) = difference.eval(&env) {
            values.push(d);
        }
    }
    assert!(values.len() >= 20, "only {} points compared", values.len());
    for d in &values {
        assert!((d - values[0]).abs() <= 1e-12 * (1.0 + d.abs()), "{a} - ({b}) is not constant: {values:?}");
    }
}

/// `∫_0^{π/2} h(θ) dθ` for a smooth `h` whose even extension about both ends is smooth: the
/// midpoint rule, doubled until it settles to 1e-15 (exponential convergence).
fn smooth_quarter(h: &dyn Fn(f64) -> f64) -> f64 {
    let quarter = std::f64::consts::FRAC_PI_2;
    let rule =
        |n: usize| (0..n).map(|k| h((k as f64 + 0.5) * quarter / n as f64)).sum::<f64>() * quarter / n as f64;
    let (mut n, mut last) = (8, rule(8));
    loop {
        n *= 2;
        let next = rule(n);
        if (next - last).abs() <= 1e-15 * next.abs() || n > 1 << 20 {
            return next;
        }
        last = next;
    }
}

/// `x'' = -x*(1 + x'^2)`: `integral(v/(1 + v^2), v) = log(1 + v^2)/2`, `integral(-x, x) =
/// -x^2/2`, so `log(1 + x'^2)/2 = -x^2/2 + C`. From rest at `x = A`: `C = A^2/2`,
/// `x'^2 = exp(A^2 - x^2) - 1`, turning points `±A`, and with `x = A*sin(θ)` the period is
/// `4*∫_0^{π/2} A*cos(θ)/sqrt(expm1(A^2*cos(θ)^2)) dθ` (a smooth integrand). The equation is also
/// of the form (6.98a) (`F = -x`, `G = -x`): its period from `v(x)^2` agrees.
#[test]
fn log_one_plus_rate_squared() {
    let x = sym("x");
    let w = x.derivative();
    for amplitude in [0.3, 1.0, 2.2] {
        let sys =
            hand_built(&[("x", "-x*(1 + x'^2)")], &[], &[], &[("x", &format!("{amplitude}")), ("x'", "0")]);
        let si = separable(&sys);
        assert!(si.f.equivalent(&e("-x"), &Assumptions::default()), "f = {}", si.f);
        assert!(si.g.equivalent(&e("1 + x'^2"), &Assumptions::default()), "g = {}", si.g);
        same_up_to_constant(&si.h, &e("log(1 + x'^2)/2"), w, &[], -3.0, 3.0);
        same_up_to_constant(&si.phi, &e("-x^2/2"), x, &[], -3.0, 3.0);
        // the printed relation H(x') - Phi(x) = C holds at the initial state
        let at_start =
            (&si.h - &si.phi - &si.constant).subs(x, &e(&format!("{amplitude}"))).subs(w, &Expr::zero());
        assert!(at_start.eval(&|_| None).unwrap().abs() <= 1e-15, "C = {}", si.constant);
        let motion = si.motion.unwrap_or_else(|why| panic!("A = {amplitude}: {why}"));
        let (a, b) = motion.turning_points;
        assert!((a + amplitude).abs() <= 1e-14 && (b - amplitude).abs() <= 1e-14, "{a}, {b}");
        let want = 4.0
            * smooth_quarter(&|t: f64| {
                let c = t.cos();
                if c == 0.0 { 1.0 } else { amplitude * c / (amplitude * amplitude * c * c).exp_m1().sqrt() }
            });
        let rel = (motion.period - want).abs() / want;
        assert!(
            rel <= 1e-11,
            "A = {amplitude}: tau = {} but the quadrature gives {want} ({rel:e})",
            motion.period
        );
        let by_6_98 = first_integral(&sys).unwrap().motion.unwrap().period;
        assert!((by_6_98 - want).abs() <= 1e-11 * want, "(6.98a) gives {by_6_98}, want {want}");
    }
}

/// The relativistic oscillator `x'' = -(k/m0)*x*(1 - x'^2/c^2)^(3/2)` (the mass of Example 6.8
/// with a spring): `H = integral(v*(1 - v^2/c^2)^(-3/2), v) = c^3/sqrt(c^2 - v^2)` (`= gamma*c^2`),
/// `Phi = -k*x^2/(2*m0)`: the energy `gamma*m0*c^2 + k*x^2/2 = m0*E`. With `omega^2 = k/m0`,
/// `W(x) = E - omega^2*x^2/2`, `v = c*sqrt(1 - c^4/W^2)`; the amplitude is
/// `A = sqrt(2*(E - c^2))/omega` and with `x = A*sin(θ)`,
/// `tau = 4*∫_0^{π/2} A*W/(c*sqrt(E - c^2)*sqrt(W + c^2)) dθ`, `W = c^2 + (E - c^2)*cos(θ)^2`.
#[test]
fn relativistic_oscillator() {
    let x = sym("x");
    let w = x.derivative();
    let mut compared = 0;
    for (k, m0, c, x0, v0) in
        [(4.0, 1.0, 1.0, 0.3, 0.5), (1.0, 2.0, 3.0, 1.0, 0.0), (9.0, 1.0, 1.0, 0.0, -0.9)]
    {
        let sys = hand_built(
            &[("x", "-(k/m0)*x*(1 - x'^2/c^2)^(3/2)")],
            &[("k", k), ("m0", m0), ("c", c)],
            &["k", "m0", "c"],
            &[("x", &format!("{x0}")), ("x'", &format!("{v0}"))],
        );
        let si = separable(&sys);
        let fixed = [("k", k), ("m0", m0), ("c", c)];
        same_up_to_constant(&si.h, &e("c^3/sqrt(c^2 - x'^2)"), w, &fixed, -0.99 * c, 0.99 * c);
        same_up_to_constant(&si.phi, &e("-k*x^2/(2*m0)"), x, &fixed, -3.0, 3.0);
        let motion = si.motion.unwrap_or_else(|why| panic!("{why}"));
        let omega2 = k / m0;
        let gamma0 = 1.0 / (1.0 - v0 * v0 / (c * c)).sqrt();
        let big_e = gamma0 * c * c + omega2 * x0 * x0 / 2.0;
        let amplitude = (2.0 * (big_e - c * c) / omega2).sqrt();
        let (a, b) = motion.turning_points;
        assert!(
            (a + amplitude).abs() <= 1e-12 * amplitude && (b - amplitude).abs() <= 1e-12 * amplitude,
            "{a}, {b}, A = {amplitude}"
        );
        let want = 4.0
            * smooth_quarter(&|t: f64| {
                let cos2 = t.cos().powi(2);
                let big_w = c * c + (big_e - c * c) * cos2;
                amplitude * big_w / (c * (big_e - c * c).sqrt() * (big_w + c * c).sqrt())
            });
        let rel = (motion.period - want).abs() / want;
        assert!(rel <= 1e-11, "tau = {} but the quadrature gives {want} ({rel:e})", motion.period);
        // longer than the Newtonian 2*pi/omega
        assert!(motion.period > 2.0 * std::f64::consts::PI / omega2.sqrt());
        compared += 1;
    }
    assert_eq!(compared, 3);
}

/// `(v - 1)*e^v + 1`, `H(v) - H(0)` of `g = exp(-v)`, by its series near 0 (no cancellation).
fn rise(v: f64) -> f64 {
    if v.abs() > 0.5 {
        return (v - 1.0) * v.exp() + 1.0;
    }
    // sum_{n >= 2} (n - 1)*v^n/n!
    let (mut sum, mut power, mut factorial) = (0.0, v, 1.0);
    for n in 2..40 {
        power *= v;
        factorial *= n as f64;
        sum += (n - 1) as f64 * power / factorial;
    }
    sum
}

/// The `v` on the side `sign` with `rise(v) = e`, by Newton from `±sqrt(2*e)` (`rise' = v*e^v`).
fn rate(e: f64, sign: f64) -> f64 {
    let mut v = sign * (2.0 * e).sqrt();
    for _ in 0..100 {
        let step = (rise(v) - e) / (v * v.exp());
        v -= step;
        if step.abs() <= 1e-17 * v.abs() {
            break;
        }
    }
    v
}

/// `x'' = -x*exp(-x')`, a `g` that is not even: `H = integral(v*e^v, v) = (v - 1)*e^v`, so the
/// branches `x' > 0` and `x' < 0` differ, and `H(v) - H(0)` is bounded by 1 for `v < 0`. From
/// rest at `x = A`, `H(x') - H(0) = (A^2 - x^2)/2`: turning points `±A` and a closed orbit while
/// `A^2/2 < 1`; then `tau = ∫ dx/v₊ + ∫ dx/|v₋|`, computed here with `x = A*sin(θ)` from the
/// series and Newton's method. For `A^2/2 >= 1` the rate is unbounded: no period, said plainly.
#[test]
fn exponential_rate_factor_two_branches() {
    let x = sym("x");
    let w = x.derivative();
    for amplitude in [0.4, 1.0, 1.3] {
        let sys =
            hand_built(&[("x", "-x*exp(-x')")], &[], &[], &[("x", &format!("{amplitude}")), ("x'", "0")]);
        assert!(first_integral(&sys).is_err(), "not of the form (6.98a)");
        let si = separable(&sys);
        same_up_to_constant(&si.h, &e("(x' - 1)*exp(x')"), w, &[], -3.0, 3.0);
        let motion = si.motion.unwrap_or_else(|why| panic!("A = {amplitude}: {why}"));
        let (a, b) = motion.turning_points;
        assert!((a + amplitude).abs() <= 1e-14 && (b - amplitude).abs() <= 1e-14, "{a}, {b}");
        let want = 2.0
            * smooth_quarter(&|t: f64| {
                let c = t.cos();
                let e = amplitude * amplitude * c * c / 2.0;
                if e == 0.0 {
                    return 2.0; // A*cos/|v±| → 1 on each branch
                }
                amplitude * c * (1.0 / rate(e, 1.0) - 1.0 / rate(e, -1.0))
            });
        let rel = (motion.period - want).abs() / want;
        assert!(
            rel <= 1e-10,
            "A = {amplitude}: tau = {} but the quadrature gives {want} ({rel:e})",
            motion.period
        );
    }
    let escapes = hand_built(&[("x", "-x*exp(-x')")], &[], &[], &[("x", "1.5"), ("x'", "0")]);
    let why = separable(&escapes).motion.unwrap_err();
    assert!(why.contains("cannot be solved") && why.contains("does not apply"), "{why}");
}

/// Where `g(0) = 0` the rate never reaches 0: the relation is printed, the period said not to
/// apply. Mixed forms that are neither a product nor (6.98a) say so.
#[test]
fn no_turning_point_or_no_product() {
    let cubic_drag = hand_built(&[("x", "-k*x'^3")], &[("k", 0.5)], &["k"], &[("x", "0"), ("x'", "2")]);
    let si = separable(&cubic_drag);
    same_up_to_constant(&si.h, &e("-1/x'"), sym("x").derivative(), &[("k", 0.5)], 0.1, 3.0);
    let why = si.motion.unwrap_err();
    assert!(why.contains("not positive at x' = 0") && why.contains("does not apply"), "{why}");
    let damped = hand_built(&[("x", "-k*x - c*x'")], &[("k", 1.0), ("c", 0.1)], &["k", "c"], &[("x", "1")]);
    assert!(separable_first_integral(&damped).unwrap_err().contains("not a product"));
    let analysis = motus_analysis::analyze_system(
        &damped,
        &motus_analysis::Options { period: true, ..Default::default() },
    )
    .unwrap();
    let text = analysis.to_text();
    assert!(
        text.contains("; x'' is not a product f(x)*g(x'): no first integral of these forms found)"),
        "{text}"
    );
}
