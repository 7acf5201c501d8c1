//! `motus analyze --period` (issue 15, item 1): the first integral (6.98c), the turning points
//! and the period (6.99g) for the model's initial state, in text and JSON; one line saying why
//! when there is none.

mod common;
use common::{example, motus, p};

fn agm(mut a: f64, mut b: f64) -> f64 {
    while (a - b).abs() > 1e-16 * a {
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
    }
    a
}

/// The pendulum (6.67b) `phi'' = -p^2*sin(phi)`, `p^2 = g/l`, from rest at `phi = 0.5`:
/// `phi'^2 = 2*p^2*(cos(phi) - cos(0.5))`, turning points `±0.5`,
/// `tau = 4*sqrt(l/g)*K(sin(0.25))`, `K(k) = pi/(2*AGM(1, sqrt(1 - k^2)))`.
#[test]
fn pendulum_period_json_and_text() {
    let (code, out, err) =
        motus(&["analyze", &example("pendulum-cylindrical.toml"), "--period", "--format", "json"]);
    assert_eq!((code, err.as_str()), (0, ""));
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let fi = &v["first_integral"];
    assert_eq!(fi["coordinate"], "phi");
    let v2 = p(fi["v_squared"].as_str().unwrap());
    let want = p("2*(g/l)*(cos(phi) - cos(1/2))");
    let positive = motus_expr::Assumptions::positive(["g", "l"].map(motus_expr::Symbol::new));
    assert!(v2.equivalent(&want, &positive), "{v2}");
    for phi in [-0.4, -0.1, 0.2, 0.45] {
        let env = |s: motus_expr::Symbol| match s.name() {
            "g" => Some(9.81),
            "l" => Some(2.0),
            "phi" => Some(phi),
            _ => None,
        };
        let (a, b) = (v2.eval(&env).unwrap(), want.eval(&env).unwrap());
        assert!((a - b).abs() <= 1e-12 * b.abs(), "{a} vs {b}");
    }
    let tp: Vec<f64> = fi["turning_points"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert!((tp[0] + 0.5).abs() <= 1e-14 && (tp[1] - 0.5).abs() <= 1e-14, "{tp:?}");
    let k = 0.25f64.sin();
    let tau = 4.0 * (2.0f64 / 9.81).sqrt() * std::f64::consts::PI / (2.0 * agm(1.0, (1.0 - k * k).sqrt()));
    let got = fi["period"].as_f64().unwrap();
    assert!((got - tau).abs() <= 1e-12 * tau, "{got} vs {tau}");
    assert!(v.get("no_first_integral").is_none());

    let (code, text, _) = motus(&["analyze", &example("pendulum-cylindrical.toml")]);
    assert_eq!(code, 0);
    assert!(
        text.contains(
            "first integral (6.98c), q(phi)*phi'^2 = p(phi):\n  phi'^2 = 2*g*(cos(phi) - cos(1/2))/l\n"
        ),
        "{text}"
    );
    assert!(text.contains("  turning points: phi = -0.5, phi = 0.5\n"), "{text}");
    assert!(
        text.contains(&format!("  period (6.99g): tau = {}\n", motus_analysis::format_number(tau))),
        "{text}"
    );
}

/// Exercise 6.6 from a model: the bead on the parabola `z = c*r^2/2` turning at `omega`, with
/// `Omega = g*c - omega^2 > 0`: `(1 + c^2*r^2)*r'^2 = Omega*(r0^2 - r^2)` from rest at `r0`.
#[test]
fn parabolic_wire_model() {
    let (code, out, err) =
        motus(&["analyze", "tests/data/integrals/bead-on-slow-wire.toml", "--format", "json"]);
    assert_eq!((code, err.as_str()), (0, ""));
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let fi = &v["first_integral"];
    let positive = motus_expr::Assumptions::positive(["g", "c", "omega"].map(motus_expr::Symbol::new));
    assert!(p(fi["factor"].as_str().unwrap()).equivalent(&p("1 + c^2*r^2"), &positive), "{fi}");
    assert!(p(fi["p"].as_str().unwrap()).equivalent(&p("(g*c - omega^2)*(1/4 - r^2)"), &positive), "{fi}");
    let tp: Vec<f64> = fi["turning_points"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert!((tp[0] + 0.5).abs() <= 1e-14 && (tp[1] - 0.5).abs() <= 1e-14, "{tp:?}");
}

/// Where (6.98a) does not apply `--period` says why in one line; without it nothing is said.
#[test]
fn no_first_integral_one_line() {
    let (code, out, _) = motus(&["analyze", &example("damped-oscillator.toml"), "--period"]);
    assert_eq!(code, 0);
    let lines: Vec<&str> = out.lines().filter(|l| l.starts_with("first integral")).collect();
    assert_eq!(lines, ["first integral: none (x'' depends on `t`: no first integral of (6.98a))"], "{out}");
    let (_, out, _) = motus(&["analyze", &example("damped-oscillator.toml")]);
    assert!(!out.contains("first integral"), "{out}");
    let (_, out, _) = motus(&["analyze", &example("foucault.toml"), "--period", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert!(v["first_integral"].is_null());
    assert!(v["no_first_integral"].as_str().unwrap().contains("this model has 2"), "{out}");
}
