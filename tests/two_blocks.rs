//! The wrong analysis of issue 12, fixed: two blocks on a rod turning at omega in a horizontal
//! plane, joined by a spring written `-k_s*(norm(pos_A - pos_B) - L)*unit(pos_A - pos_B)`
//! (examples/two-blocks-rod.toml).
//!
//! Hand derivation, from the Newton-Euler law in cylindrical components (6.4),
//! `F_r = m*(r'' - r*phi'^2)`: with phi' = omega and d = r1 + r2 the distance between the
//! blocks (on opposite sides of the axis), the spring pulls each block toward the other with
//! `k_s*(|d| - L)`, so for d > 0
//!   m*r1'' = m*omega^2*r1 - k_s*(r1 + r2 - L),   m*r2'' = m*omega^2*r2 - k_s*(r1 + r2 - L).
//! At rest: omega^2*m*r1 = omega^2*m*r2 = k_s*(2*r - L), so r1 = r2 = r = k_s*L/(2*k_s - m*omega^2)
//! (d = 2r > 0 needs 2*k_s > m*omega^2). Linearised, K = [[w - c, -c], [-c, w - c]] with
//! w = omega^2, c = k_s/m: eigenvalues of K are omega^2 (r1 - r2: the pair slides along the rod,
//! lambda = ±omega, unstable) and omega^2 - 2*k_s/m (r1 + r2 oscillates at
//! p = sqrt(2*k_s/m - omega^2)). The mirror state r1 = r2 = -r (d < 0) is the same.

mod common;
use common::{example, motus, p};
use motus::expr::{Assumptions, Expr, Symbol};

fn positive() -> Assumptions {
    Assumptions::positive(["m", "k_s", "L", "omega"].map(Symbol::new))
}

/// The parameter values of the example, and two more sets with 2*k_s > m*omega^2.
const VALUES: [[f64; 4]; 3] = [[0.5, 40.0, 0.3, 5.0], [1.0, 3.0, 2.0, 1.5], [2.0, 7.0, 0.5, 0.4]];

fn at(e: &Expr, v: [f64; 4]) -> f64 {
    let names = ["m", "k_s", "L", "omega"];
    e.eval(&|s| names.iter().position(|n| *n == s.name()).map(|i| v[i])).expect("a value")
}

/// `got` equals `want`: the same normal form under the assumptions, and the same value at
/// each set of values.
fn same(got: &Expr, want: &Expr) {
    assert!(got.equivalent(want, &positive()), "{got} is not {want}");
    for v in VALUES {
        let (a, b) = (at(got, v), at(want, v));
        assert!((a - b).abs() <= 1e-9 * b.abs().max(1.0), "{got} = {a}, {want} = {b} at {v:?}");
    }
}

#[test]
fn the_spring_by_norm_and_unit_derives_without_a_root() {
    let (code, out, err) = motus(&["derive", &example("two-blocks-rod.toml")]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert!(!out.contains("sqrt"), "{out}");
    let line = out.lines().find(|l| l.trim_start().starts_with("r1'' =")).expect("r1''");
    let rhs = p(line.split_once('=').unwrap().1.trim());
    // the hand derivation, with the direction of the spring force sign(r1 + r2)
    let want = p("omega^2*r1 - k_s*(abs(r1 + r2) - L)*sign(r1 + r2)/m");
    assert!(rhs.equivalent(&want, &positive()), "{rhs}");
    // and numerically on both sides of r1 + r2 = 0
    for (r1, r2) in [(0.3, 0.1), (-0.4, 0.1), (0.2, -0.5), (-0.1, -0.2)] {
        let env = |s: Symbol| match s.name() {
            "r1" => Some(r1),
            "r2" => Some(r2),
            n => ["m", "k_s", "L", "omega"].iter().position(|x| *x == n).map(|i| VALUES[0][i]),
        };
        let (a, b) = (rhs.eval(&env).unwrap(), want.eval(&env).unwrap());
        assert!((a - b).abs() <= 1e-9 * b.abs().max(1.0), "{rhs} = {a}, {want} = {b} at {r1}, {r2}");
    }
}

#[test]
fn analyze_finds_the_equilibrium_its_class_and_frequency() {
    let (code, out, err) = motus(&["analyze", &example("two-blocks-rod.toml"), "--format", "json"]);
    assert_eq!((code, err.as_str()), (0, ""));
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let eq = v["equilibria"].as_array().expect("equilibria");
    let r = p("k_s*L/(2*k_s - m*omega^2)");
    let value = |e: &serde_json::Value, q: &str| p(e["values"][q].as_str().expect("a value"));
    // r1 = r2 = r (d > 0), and its mirror r1 = r2 = -r (d < 0)
    let outward = eq
        .iter()
        .find(|e| value(e, "r1").equivalent(&r, &positive()))
        .unwrap_or_else(|| panic!("no equilibrium r1 = {r}: {out}"));
    same(&value(outward, "r1"), &r);
    same(&value(outward, "r2"), &r);
    let mirror = eq.iter().find(|e| value(e, "r1").equivalent(&-r.clone(), &positive())).expect("mirror");
    same(&value(mirror, "r2"), &-r.clone());
    for e in [outward, mirror] {
        assert_eq!(e["class"].as_str(), Some("unstable"), "{e}");
        let frequency = p(e["frequency"].as_str().expect("a frequency"));
        same(&frequency, &p("sqrt(2*k_s/m - omega^2)"));
        // eigenvalues of the first-order system: ±omega and ±i*p at the example's values
        let mut re: Vec<f64> =
            e["eigenvalues"].as_array().unwrap().iter().map(|z| z[0].as_f64().unwrap()).collect();
        re.sort_by(f64::total_cmp);
        assert_eq!(re, [-5.0, 0.0, 0.0, 5.0], "{e}");
        // the case's condition: d = 2*r of the right sign
        let condition = e["condition"].as_str().expect("a condition");
        assert!(condition.contains("2*L*k_s/(m*omega^2 - 2*k_s)"), "{condition}");
    }
    // the state where the blocks meet (d = 0, where sign(d) = 0) is the third, with a note
    assert_eq!(eq.len(), 3, "{out}");
    let (code, text, _) = motus(&["analyze", &example("two-blocks-rod.toml")]);
    assert_eq!(code, 0);
    assert!(text.contains("at r1 = 0, r2 = 0: r1 + r2 = 0, where sign(r1 + r2) jumps"), "{text}");
}
