//! `motus analyze` prints the separable first integral `H(x') = Phi(x) + C` of
//! `x'' = f(x)*g(x')` (§6.13.1's reduction, issue 15 item 1) for the relativistic particle on a
//! spring (tests/data/integrals/relativistic-spring.toml: `x'' = -(k_s/m0)*x*(1 -
//! x'^2/c^2)^(3/2)`), and the printed relation is a first integral: `H(x') - Phi(x)` stays
//! equal to the printed `C` along `motus simulate`'s run to 1e-9.

mod common;

use common::motus;

const MODEL: &str = "tests/data/integrals/relativistic-spring.toml";

#[test]
fn the_relation_is_printed() {
    let (code, out, err) = motus(&["analyze", MODEL]);
    assert_eq!((code, err.as_str()), (0, ""));
    // hand-derived: H = c^2*gamma = c^3/sqrt(c^2 - x'^2), Phi = -k_s*x^2/(2*m0), and from
    // x0 = 0.3, x0' = 0.5 (c = 1): C = 2*c^3/sqrt(4*c^2 - 1) + 9*k_s/(200*m0)
    for line in [
        "first integral (separable, x'' = f(x)*g(x')): integral(x'/g(x'), x') = integral(f(x), x) + C, H(x') = Phi(x) + C:",
        "  c^3/sqrt(c^2 - x'^2) = -k_s*x^2/(2*m0) + C",
        "  f = -k_s*x/m0, g = (1 - x'^2/c^2)^(3/2), C = 2*c^3/sqrt(4*c^2 - 1) + 9*k_s/(200*m0)",
    ] {
        assert!(out.lines().any(|l| l == line), "no line `{line}` in\n{out}");
    }
    // the amplitude from the energy: c^2 + k_s*A^2/(2*m0) = m0*E with E = 2/sqrt(3) + 0.18
    let amplitude = ((2.0 / 3f64.sqrt() + 0.18 - 1.0) / 2.0).sqrt();
    let tp = out.lines().find_map(|l| l.strip_prefix("  turning points: x = ")).expect("turning points");
    let b: f64 = tp.rsplit_once("x = ").unwrap().1.parse().unwrap();
    assert!((b - amplitude).abs() <= 1e-9, "{b} against {amplitude}");
    assert!(out.contains("  period (6.99g): tau = "), "{out}");
}

#[test]
fn the_relation_is_constant_along_a_run() {
    let (code, json, _) = motus(&["analyze", MODEL, "--format", "json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let si = &v["separable_integral"];
    let parse = |key: &str| motus::expr::parse(si[key].as_str().unwrap()).unwrap();
    let (h, phi, constant) = (parse("h"), parse("phi"), parse("constant"));
    let values = [("k_s", 4.0), ("m0", 1.0), ("c", 1.0)];
    let (code, csv, err) = motus(&["simulate", MODEL]);
    assert_eq!((code, err.as_str()), (0, ""));
    let mut rows = 0;
    let mut largest: f64 = 0.0;
    for line in csv.lines().skip(1) {
        let cols: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
        let env = |s: motus::expr::Symbol| {
            let name = s.to_string();
            match name.as_str() {
                "x" => Some(cols[1]),
                "x'" => Some(cols[2]),
                _ => values.iter().find(|(n, _)| *n == name).map(|(_, v)| *v),
            }
        };
        let drift = h.eval(&env).unwrap() - phi.eval(&env).unwrap() - constant.eval(&env).unwrap();
        largest = largest.max(drift.abs());
        rows += 1;
    }
    assert!(rows >= 200, "{rows} rows");
    assert!(largest <= 1e-9, "H(x') - Phi(x) - C reaches {largest:e} along the run");
}
