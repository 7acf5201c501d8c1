//! Foucault's small-amplitude equations (6.113e) out of the FULL pendulum (issue 15 item 3):
//! `motus linearize` of the nonlinear model (6.113a)-(6.113c) about the plumb line
//! (tests/data/linearize/foucault-xy.toml: x, y free, the bob on the sphere
//! z = l - sqrt(l^2 - x^2 - y^2), the wire's pull T*n with T an unknown) gives, as the chapter
//! prints them,
//!
//!   x'' - 2*omega*y' + p^2*x = 0,   y'' + 2*omega*x' + p^2*y = 0,                 (6.113e)
//!   p = sqrt(g/l),  omega = Omega*sin(lambda)                                      (6.113f)
//!
//! exactly (normal form and values at random points), and its runs agree with the full
//! model's to third order in the amplitude and with the closed form (6.113o).
//!
//! What the chapter drops and the linearisation does not: the chapter (and the model) keep
//! only the Coriolis term of the rotating Earth, the centripetal one being held in the apparent
//! gravity g; the linearisation then keeps what is linear, and the chapter's "terms of second
//! order" (z/l, z', the change of T) are exactly what it discards, so the two agree. With the
//! centripetal term also kept (foucault-xy-centripetal.toml), the linear equations gain the
//! O(Omega^2) stiffness changes x'' += Omega^2*sin(lambda)^2*x, y'' += Omega^2*y (from
//! -Omega x (Omega x r) = Omega^2*r - (Omega.r)*Omega on i, j with z of second order), which
//! (6.113e) does not have.

mod common;

use common::temp_dir::TempDir;
use common::{assert_equiv, chapter, example, motus, p};
use motus::expr::{Assumptions, Expr, Symbol};

const FULL: &str = "tests/data/linearize/foucault-xy.toml";

/// (6.113f) in the model's parameters.
const SUBS: [(&str, &str); 2] = [("omega", "Omega*sin(lambda)"), ("p", "sqrt(g/l)")];

fn positive() -> Assumptions {
    Assumptions::positive(["m", "g", "l", "Omega"].map(Symbol::new))
}

/// The right sides printed by `motus linearize MODEL --about x=0,y=0 [--model OUT]`.
fn linearised(model: &str, extra: &[&str]) -> (Expr, Expr) {
    let mut args = vec!["linearize", model, "--about", "x=0,y=0"];
    args.extend(extra);
    let (code, out, err) = motus(&args);
    assert_eq!((code, err.as_str()), (0, ""), "{out}");
    let rhs = |q: &str| {
        let prefix = format!("  {q}'' = ");
        p(out.lines().find_map(|l| l.strip_prefix(&prefix)).unwrap_or_else(|| panic!("{q}'' in {out}")))
    };
    (rhs("x"), rhs("y"))
}

/// `left` with `x''` and `y''` replaced by the derived right sides.
fn residual(left: &str, x: &Expr, y: &Expr, subs: &[(&str, &str)]) -> Expr {
    chapter(left, subs)
        .subs(Symbol::new("x").derivative().derivative(), x)
        .subs(Symbol::new("y").derivative().derivative(), y)
}

#[test]
fn small_amplitude_equations_come_out_of_the_full_model() {
    let (x, y) = linearised(FULL, &[]);
    for (left, what) in
        [("x'' - 2*omega*y' + p^2*x", "(6.113e) first"), ("y'' + 2*omega*x' + p^2*y", "(6.113e) second")]
    {
        assert_equiv(&residual(left, &x, &y, &SUBS), &Expr::zero(), &positive(), what);
    }
    // the same as the hand-linearised examples/foucault-small.toml
    let (code, out, err) = motus(&["derive", &example("foucault-small.toml"), "--format", "json"]);
    assert_eq!((code, err.as_str()), (0, ""));
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let eqs = v["equations"].as_array().unwrap();
    assert_equiv(&p(eqs[0]["rhs"].as_str().unwrap()), &x, &positive(), "foucault-small x''");
    assert_equiv(&p(eqs[1]["rhs"].as_str().unwrap()), &y, &positive(), "foucault-small y''");
}

/// With the centripetal term kept too, what differs from (6.113e) is O(Omega^2), as derived
/// by hand in the header.
#[test]
fn the_centripetal_term_adds_order_omega_squared() {
    let (x, y) = linearised("tests/data/linearize/foucault-xy-centripetal.toml", &[]);
    let cases = [
        ("x'' - 2*omega*y' + p^2*x - Omega^2*sin(lambda)^2*x", "x''"),
        ("y'' + 2*omega*x' + p^2*y - Omega^2*y", "y''"),
    ];
    for (left, what) in cases {
        assert_equiv(&residual(left, &x, &y, &SUBS), &Expr::zero(), &positive(), what);
    }
    // and it is not (6.113e)
    let first = residual("x'' - 2*omega*y' + p^2*x", &x, &y, &SUBS);
    assert!(!first.equivalent(&Expr::zero(), &positive()), "{first}");
}

/// `x` and `y` of a run from rest at `x = x0`, every second for 600 s.
fn run(model: &str, x0: f64) -> Vec<(f64, f64, f64)> {
    let x0 = format!("x={x0}");
    let args = ["simulate", model, "--t-end", "600", "--dt", "1", "--set", x0.as_str()];
    let (code, out, err) = motus(&args);
    assert_eq!((code, err.as_str()), (0, ""), "{args:?}");
    let mut lines = out.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let (t, x, y) = (col("t"), col("x"), col("y"));
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|s| s.parse().unwrap()).collect();
            (v[t], v[x], v[y])
        })
        .collect()
}

/// The linear model written by `--model` follows (6.113o) (evaluated here), and the full
/// model's runs differ from it by O(x0^3/l^2) (times p*t): halving x0 divides the gap by about 8.
#[test]
fn runs_follow_the_closed_form_and_the_full_model() {
    let dir = TempDir::new("foucault-linear", "runs");
    let linear = dir.path("foucault-linear.toml");
    linearised(FULL, &["--model", &linear]);
    let (g, l, big_omega, lambda) = (9.81_f64, 67.0_f64, 7.292e-5_f64, 0.8527_f64);
    let (omega, p2) = (big_omega * lambda.sin(), g / l);
    let star = (omega * omega + p2).sqrt();
    let closed = |x0: f64, t: f64| {
        let (c, s, cs, ss) = ((omega * t).cos(), (omega * t).sin(), (star * t).cos(), (star * t).sin());
        (x0 * (cs * c + omega / star * ss * s), x0 * (-cs * s + omega / star * ss * c))
    };
    let mut gaps = Vec::new();
    for x0 in [2.0, 1.0] {
        let lin = run(&linear, x0);
        let full = run(FULL, x0);
        assert_eq!(lin.len(), 601);
        assert_eq!(full.len(), 601);
        let mut worst: f64 = 0.0;
        let mut gap: f64 = 0.0;
        for ((t, x, y), (_, xf, yf)) in lin.iter().zip(&full) {
            let (xc, yc) = closed(x0, *t);
            worst = worst.max((x - xc).abs()).max((y - yc).abs());
            gap = gap.max((x - xf).abs()).max((y - yf).abs());
        }
        assert!(worst <= 1e-7 * x0, "x0 = {x0}: the linear run is {worst:e} from (6.113o)");
        gaps.push(gap);
    }
    let ratio = gaps[0] / gaps[1];
    assert!((6.0..10.0).contains(&ratio), "gaps {gaps:?}, ratio {ratio}");
    // the full pendulum's frequency is lower by x0^2/(16*l^2) relative (the period's amplitude
    // correction), so the runs drift apart like x0^3*p*t/(16*l^2): 0.026 at x0 = 2, t = 600 s
    let drift = 2.0_f64.powi(3) * p2.sqrt() * 600.0 / (16.0 * l * l);
    assert!(gaps[0] <= 2.0 * drift, "gap {:e} at x0 = 2, drift estimate {drift:e}", gaps[0]);
}
