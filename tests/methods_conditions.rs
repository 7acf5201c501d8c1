//! Stop conditions joined by `and`/`or` (issue 15, item 5): precedence (`and` binds tighter)
//! and parentheses, the run stopped where the compound condition becomes true (against the
//! pendulum's half period by the complete elliptic integral), and the located mistakes.

use motus::{Model, Settings};
use motus_expr::parse::{Ast, AstKind, Callee, comparison_sides, condition_inclusive, parse_condition};
use motus_model::{ModelError, parse_model};

mod common;
use common::motus;

const STOPS: &str = "tests/data/methods/pendulum-stops.toml";

/// The complete elliptic integral of the first kind K(k), by the arithmetic-geometric mean:
/// K(k) = pi/(2*AGM(1, sqrt(1 - k^2))).
fn elliptic_k(k: f64) -> f64 {
    let (mut a, mut b) = (1.0f64, (1.0 - k * k).sqrt());
    for _ in 0..40 {
        let (a1, b1) = ((a + b) / 2.0, (a * b).sqrt());
        (a, b) = (a1, b1);
    }
    std::f64::consts::PI / (2.0 * a)
}

/// The pendulum's period from amplitude theta0: tau = 4*sqrt(l/g)*K(sin(theta0/2)).
fn period(l: f64, g: f64, theta0: f64) -> f64 {
    4.0 * (l / g).sqrt() * elliptic_k((theta0 / 2.0).sin())
}

/// The comparisons' texts of a parsed condition, with its shape: `or(a<1, and(b>2, c<=3))`.
fn shape(text: &str, c: &Ast) -> String {
    if let Some((lhs, rhs, below, inclusive)) = comparison_sides(c) {
        let op = [[">", ">="], ["<", "<="]][usize::from(below)][usize::from(inclusive)];
        return format!("{}{op}{}", &text[lhs.span.start..lhs.span.end], &text[rhs.span.start..rhs.span.end]);
    }
    match &c.kind {
        AstKind::Call { func: Callee::Func(join), args } => {
            format!("{}({}, {})", join.name(), shape(text, &args[0]), shape(text, &args[1]))
        }
        other => panic!("not a condition: {other:?}"),
    }
}

#[test]
fn precedence_and_parentheses() {
    let cases = [
        ("y < 0", "y<0"),
        ("a < 1 or b > 2 and c <= 3", "or(a<1, and(b>2, c<=3))"),
        ("(a < 1 or b > 2) and c >= 3", "and(or(a<1, b>2), c>=3)"),
        ("((a < 1))", "a<1"),
        ("l*(1 - cos(phi)) > h or t > 2", "or(l*(1 - cos(phi))>h, t>2)"),
        // words that contain `and`/`or` are names, not joins
        ("x_or < 1 and band > 0", "and(x_or<1, band>0)"),
    ];
    for (text, want) in cases {
        let t = parse_condition(text).unwrap_or_else(|e| panic!("{text}: {e:?}"));
        assert_eq!(shape(text, &t), want, "{text}");
    }
    assert!(condition_inclusive(&parse_condition("a <= 1 and b >= 2").unwrap()));
    assert!(!condition_inclusive(&parse_condition("a <= 1 and b > 2").unwrap()));
}

/// Released from rest at phi = 0.5, `phi < 0 and phi' > 0` first holds at the far turning
/// point, half a period later: tau/2 = 2*sqrt(l/g)*K(sin(0.25)); phi there is -0.5.
#[test]
fn and_stops_at_the_far_turning_point() {
    let model = Model::load(STOPS).expect("model");
    let run = model.simulate(&Settings::default()).expect("run");
    let stop = run.stop.as_ref().expect("it stops");
    assert_eq!(stop.condition, "phi < 0 and phi' > 0");
    let half = period(2.0, 9.81, 0.5) / 2.0;
    assert!((stop.t - half).abs() < 1e-9, "stopped at {} vs tau/2 = {half}", stop.t);
    let phi = run.column("phi").expect("phi");
    assert!((phi[phi.len() - 1] + 0.5).abs() < 1e-9, "{}", phi[phi.len() - 1]);
    // `phi < 0` alone would have stopped a quarter period after release
    let early = model.simulate(&Settings::default().stop_when("phi < 0")).expect("run");
    assert!((early.stop.as_ref().expect("stops").t - half / 2.0).abs() < 1e-9);
}

/// `or`: whichever holds first; the flag reads as the file does.
#[test]
fn or_stops_at_the_first() {
    let model = Model::load(STOPS).expect("model");
    let run = model.simulate(&Settings::default().stop_when("t > 100 or phi < -0.4")).expect("run");
    let phi = run.column("phi").expect("phi");
    assert!((phi[phi.len() - 1] + 0.4).abs() < 1e-9, "{}", phi[phi.len() - 1]);
    let run =
        model.simulate(&Settings::default().stop_when("(t > 0.1 or phi > 9) and phi > 0.45")).expect("run");
    // t > 0.1 holds from 0.1 on; phi > 0.45 holds at the start, so the conjunction becomes
    // true at t = 0.1
    assert!((run.stop.as_ref().expect("stops").t - 0.1).abs() < 1e-9);
    let (code, _, err) = motus(&["simulate", STOPS, "--stop-when", "phi < 0 and phi' > 0", "--dt", "0.5"]);
    assert_eq!(code, 0);
    assert!(common::stop_note(&err, "phi < 0 and phi' > 0").is_some(), "{err}");
}

/// A model whose `[simulate] stop_when` is `condition`: its error and the text at its span.
fn file_error(condition: &str) -> (ModelError, String) {
    let src = std::fs::read_to_string(STOPS)
        .expect("model")
        .replace("stop_when = \"phi < 0 and phi' > 0\"", &format!("stop_when = \"{condition}\""));
    let e = parse_model("bad.toml", &src).expect_err("a bad condition");
    let (l, c) = e.line_column().expect("located");
    assert!(e.report().contains(&format!("bad.toml:{l}:{c}")), "{}", e.report());
    let at = e.span().map(|s| src[s.start..s.end].to_owned()).unwrap_or_default();
    (e, at)
}

#[test]
fn mistakes_are_located() {
    let cases = [
        ("phi < 0 and", "and", "a comparison on each side of `and`, found none after it"),
        ("or phi < 0", "or", "a comparison on each side of `or`, found none before it"),
        ("(phi < 0 or phi' > 0", "(", "unclosed parenthesis"),
        // the comparison is due at the end
        ("phi < 0 and t", "", "expected a comparison (`<`, `<=`, `>`, `>=`), found end of input"),
        ("phi < 0 < 1", "<", "`and` or `or` between comparisons"),
        ("sin(phi < 0)", "phi < 0", "a comparison (`<`) is not a value"),
    ];
    for (condition, at_want, message) in cases {
        let (e, at) = file_error(condition);
        assert!(e.to_string().contains(message), "{condition}: {e}");
        assert_eq!(at, at_want, "{condition}");
    }
    // an unknown name in one comparison: at the name, with the nearest
    let (e, at) = file_error("phi < 0 and phu' > 0");
    assert_eq!(at, "phu'");
    assert!(matches!(e, ModelError::UnknownSymbol { .. }), "{e:?}");
    // the flag names the piece
    let (code, _, err) = motus(&["simulate", STOPS, "--stop-when", "phi < 0 or"]);
    assert_eq!(code, 1);
    assert!(err.contains("a comparison on each side of `or`, found none after it (at `or`)"), "{err}");
}
