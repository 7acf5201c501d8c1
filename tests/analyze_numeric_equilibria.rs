//! `motus analyze` at equilibria found numerically (issue 13 item 4): the linearisation there
//! is taken in floating point, its matrices printed as numbers. Before, the root's decimal was
//! substituted into `sin`/`cos` symbolically: entries with 60-digit rationals, seconds per
//! equilibrium, and with a long force no class at all.
//!
//! The model: examples/double-pendulum.toml with a twisting force on B,
//! `-m2*g*P(phi2)*e_phi`, `P` a polynomial; its tilted equilibria solve transcendental
//! equations. The oracle is the textbook double pendulum written by hand (Lagrange's
//! equations, `M q'' = Q`):
//!   M = [[(m1 + m2)*l1^2, m2*l1*l2*cos(phi1 - phi2)], [m2*l1*l2*cos(phi1 - phi2), m2*l2^2]],
//!   Q1 = -(m1 + m2)*g*l1*sin(phi1) - l1*m2*g*P*cos(phi2 - phi1),
//!   Q2 = -m2*g*l2*sin(phi2) - l2*m2*g*P   (at rest: the terms in the rates vanish),
//! and the stiffness at rest `K = M^-1 dQ/dq` (Q = 0 there), by central differences.

mod common;

use common::{example, motus};
use serde_json::Value;

const M1: f64 = 1.0;
const M2: f64 = 0.5;
const L1: f64 = 1.0;
const L2: f64 = 0.7;
const G: f64 = 9.81;

/// The twisted double pendulum, `P(phi2) = phi2 + phi2^2/2 + … + phi2^terms/terms`.
fn twisted(dir: &common::temp_dir::TempDir, terms: usize) -> String {
    let source = std::fs::read_to_string(example("double-pendulum.toml")).expect("the example");
    let plain = "forces = { weight = \"m2*g*i\", rod2 = \"-T2*e_r\" }";
    assert!(source.contains(plain));
    let p: Vec<String> =
        (1..=terms).map(|k| if k == 1 { "phi2".to_owned() } else { format!("phi2^{k}/{k}") }).collect();
    let model = source.replace(
        plain,
        &format!(
            "forces = {{ weight = \"m2*g*i\", rod2 = \"-T2*e_r\", twist = \"-m2*g*({})*e_phi\" }}",
            p.join(" + ")
        ),
    );
    dir.write(&format!("twist{terms}.toml"), &model)
}

fn poly(p2: f64, terms: usize) -> f64 {
    (1..=terms).map(|k| p2.powi(k as i32) / k as f64).sum()
}

/// Q at rest, by hand.
fn q(p1: f64, p2: f64, terms: usize) -> [f64; 2] {
    let p = poly(p2, terms);
    [
        -(M1 + M2) * G * L1 * p1.sin() - L1 * M2 * G * p * (p2 - p1).cos(),
        -M2 * G * L2 * p2.sin() - L2 * M2 * G * p,
    ]
}

/// `M^-1 dQ/dq` at rest, by hand and central differences.
fn stiffness(p1: f64, p2: f64, terms: usize) -> [[f64; 2]; 2] {
    let h = 1e-6;
    let d = |j: usize| {
        let (a, b) = if j == 0 {
            (q(p1 + h, p2, terms), q(p1 - h, p2, terms))
        } else {
            (q(p1, p2 + h, terms), q(p1, p2 - h, terms))
        };
        [(a[0] - b[0]) / (2.0 * h), (a[1] - b[1]) / (2.0 * h)]
    };
    let (c0, c1) = (d(0), d(1));
    let dq = [[c0[0], c1[0]], [c0[1], c1[1]]];
    let c = (p1 - p2).cos();
    let m = [[(M1 + M2) * L1 * L1, M2 * L1 * L2 * c], [M2 * L1 * L2 * c, M2 * L2 * L2]];
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let inv = [[m[1][1] / det, -m[0][1] / det], [-m[1][0] / det, m[0][0] / det]];
    let mut k = [[0.0; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            k[i][j] = inv[i][0] * dq[0][j] + inv[i][1] * dq[1][j];
        }
    }
    k
}

fn number(v: &Value) -> f64 {
    let text = v.as_str().expect("text");
    text.parse().unwrap_or_else(|_| panic!("a decimal, not {text}"))
}

/// Every numeric equilibrium is an equilibrium of the hand equations; its stiffness is the hand
/// one to the 10 digits printed, its damping exactly 0; its class follows from the hand
/// stiffness's eigenvalues `μ` (the roots are `±sqrt(μ)`: unstable when one `μ` is positive);
/// with 4 and with 40 terms (40: each entry of the old exact path was hundreds of digits).
#[test]
fn numeric_equilibria_are_linearised_in_floating_point() {
    let dir = common::temp_dir::TempDir::new("analyze-numeric", "twist");
    for terms in [4, 40] {
        let path = twisted(&dir, terms);
        let (code, out, err) = motus(&["analyze", &path, "--format", "json"]);
        assert_eq!((code, err.as_str()), (0, ""));
        let a: Value = serde_json::from_str(&out).expect("json");
        let mut numeric = 0;
        for eq in a["equilibria"].as_array().expect("equilibria") {
            let values = eq["values"].as_object().expect("values");
            let texts: Vec<&str> = values.values().map(|v| v.as_str().expect("value")).collect();
            if texts.iter().any(|t| t.contains("pi")) || texts.contains(&"0") {
                continue; // the exact families at phi2 = 0, analysed symbolically elsewhere
            }
            numeric += 1;
            let (p1, p2) = (number(&values["phi1"]), number(&values["phi2"]));
            let residual = q(p1, p2, terms);
            let scale = (M1 + M2) * G * L1 * (1.0 + poly(p2, terms).abs());
            assert!(
                residual.iter().all(|r| r.abs() < 1e-8 * scale),
                "not at rest: {residual:?} at ({p1}, {p2})"
            );
            let k = stiffness(p1, p2, terms);
            let kmax = k.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
            for i in 0..2 {
                for j in 0..2 {
                    let got = number(&eq["stiffness"][i][j]);
                    assert!(
                        (got - k[i][j]).abs() < 1e-7 * kmax,
                        "K[{i}][{j}] = {got}, by hand {} ({terms} terms)",
                        k[i][j]
                    );
                    assert_eq!(eq["damping"][i][j].as_str(), Some("0"));
                }
            }
            let (tr, det) = (k[0][0] + k[1][1], k[0][0] * k[1][1] - k[0][1] * k[1][0]);
            let disc = tr * tr / 4.0 - det;
            let unstable = disc < 0.0 || tr / 2.0 + disc.sqrt() > 0.0;
            assert!(unstable, "the tilted states of this model are unstable by hand: {k:?}");
            assert_eq!(eq["class"].as_str(), Some("unstable"), "{eq:#}");
            let notes = eq["class_notes"].as_array().expect("notes");
            assert!(
                notes.iter().any(|n| n.as_str().is_some_and(|n| n.contains("linearised numerically"))),
                "{notes:?}"
            );
        }
        assert_eq!(numeric, 2, "two tilted equilibria with {terms} terms: {a:#}");
    }
}
