//! Issue 15 item 1's leftovers in the report's text: the relativistic tube (Example 6.4,
//! s'' = 0 along the tube) has the first integral s'^2 = s'(0)^2 = (1e8)^2, printed as
//! `10^16` (not `10000000000000000`, the same number: the JSON keeps the exact digits), and
//! no turning point because v^2 does not depend on s (not "no turning point below the
//! initial state ... up to -100.0045976", a search range).

mod common;

use common::{example, motus};

#[test]
fn relativistic_tube_first_integral_is_readable() {
    let (code, out, err) = motus(&["analyze", &example("relativistic-tube.toml")]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert!(out.contains("\n  s'^2 = 10^16\n"), "{out}");
    assert!(
        out.contains(
            "  period: none (v^2 does not depend on the coordinate: the speed is constant, no turning point anywhere (uniform motion, not an oscillation))"
        ),
        "{out}"
    );
    assert!(!out.contains("up to"), "{out}");
    let (code, json, _) = motus(&["analyze", &example("relativistic-tube.toml"), "--format", "json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["first_integral"]["v_squared"], "10000000000000000");
    assert!(v["first_integral"]["turning_points"].is_null());
}

/// A bounded motion still has its turning points (the change above only applies when v^2 is
/// a constant): the pendulum of examples/pendulum-cylindrical.toml from phi = 0.5 at rest.
#[test]
fn a_pendulum_still_turns() {
    let (code, out, err) = motus(&["analyze", &example("pendulum-cylindrical.toml")]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert!(out.contains("  turning points: phi = -0.5, phi = 0.5\n"), "{out}");
}

/// `Si(A) - Si(B)` over `A - B` (Si the sine integral, `Si(z) = sum (-1)^n z^(2n+1) /
/// ((2n+1)*(2n+1)!)`), each power difference divided out exactly, so no cancellation.
fn sine_integral_slope(big_a: f64, big_b: f64) -> f64 {
    let mut sum = 0.0;
    let mut factorial = 1.0; // (2n+1)!
    for n in 0..40 {
        let m = 2 * n + 1;
        if n > 0 {
            factorial *= ((m - 1) * m) as f64;
        }
        // (A^m - B^m)/(A - B) = sum_k A^k B^(m-1-k)
        let ratio: f64 = (0..m).map(|k| big_a.powi(k) * big_b.powi(m - 1 - k)).sum();
        let term = ratio / (m as f64 * factorial);
        sum += if n % 2 == 0 { term } else { -term };
        if term < 1e-20 * sum.abs() {
            break;
        }
    }
    sum
}

/// The period of x'' = -sin(x^2)/x from rest at x = a: v^2 = Si(a^2) - Si(x^2), and with
/// x = a*sin(theta), tau = 4*int_0^(pi/2) dtheta/sqrt(S(theta)), S the slope above at
/// (a^2, a^2*sin(theta)^2) (v^2 = a^2*cos(theta)^2*S): a smooth integrand, by Simpson's rule
/// on 2^14 intervals (error ~1e-16).
fn sine_spring_period(a: f64) -> f64 {
    let n = 1 << 14;
    let h = std::f64::consts::FRAC_PI_2 / n as f64;
    let f = |theta: f64| 1.0 / sine_integral_slope(a * a, (a * theta.sin()).powi(2)).sqrt();
    let mut sum = f(0.0) + f(std::f64::consts::FRAC_PI_2);
    for k in 1..n {
        sum += f(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    4.0 * sum * h / 3.0
}

/// Item 1's numeric fallback: when 2*q*F has no elementary antiderivative (here the sine
/// integral), the turning points and the period come from the energy relation by
/// quadrature, to 1e-12 of the oracle above, for amplitudes 0.3 to 1.7.
#[test]
fn period_by_quadrature_without_an_elementary_antiderivative() {
    let model = "tests/data/linearize/sine-spring.toml";
    let (code, out, err) = motus(&["analyze", model, "--period"]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert!(out.contains("first integral: none (no elementary antiderivative found for 2*q*F"), "{out}");
    assert!(out.contains("period by quadrature of (6.98c) (2*q*F has no elementary antiderivative):\n  turning points: x = -0.8, x = 0.8\n  period (6.99g): tau = "), "{out}");
    let mut compared = 0;
    for a in [0.3, 0.6, 0.8, 1.0, 1.2, 1.4, 1.7] {
        let set = format!("a={a}");
        let (code, json, err) = motus(&["analyze", model, "--set", &set, "--format", "json"]);
        assert_eq!((code, err.as_str()), (0, ""), "{a}");
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        let q = &v["period_by_quadrature"];
        let tau = q["period"].as_f64().unwrap_or_else(|| panic!("a = {a}: {q}"));
        let want = sine_spring_period(a);
        assert!((tau - want).abs() <= 1e-12 * want, "a = {a}: {tau} vs {want} ({:e})", (tau - want) / want);
        let tp = q["turning_points"].as_array().unwrap();
        assert!((tp[0].as_f64().unwrap() + a).abs() <= 1e-12 && (tp[1].as_f64().unwrap() - a).abs() <= 1e-12);
        compared += 1;
    }
    assert_eq!(compared, 7);
    // small amplitude: the linear spring's 2*pi
    assert!((sine_spring_period(1e-3) - 2.0 * std::f64::consts::PI).abs() < 1e-9);
}
