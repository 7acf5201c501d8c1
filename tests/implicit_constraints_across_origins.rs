//! A constraint on coordinates measured from another particle (issue 13: items 1 and 2
//! together): the rod between two bobs written as `x2^2 + y2^2 - l2^2 = 0` in B's Cartesian
//! coordinates about A pulls both bobs (`lambda*grad(phi)` on B and its opposite on A). The
//! motion must be the double pendulum's with the rod as a fixed coordinate and an unknown
//! tension (examples/double-pendulum.toml), at random states on the constraint.

use motus::expr::{Expr, Symbol};
use motus::model::{derive_model, load, parse_model};

mod common;

/// The double pendulum of examples/double-pendulum.toml, with B in Cartesian
/// coordinates about A and the second rod a constraint of multiplier `lambda2`.
const IMPLICIT: &str = r#"
[parameters]
m1 = 1.0
m2 = 0.5
l1 = 1.0
l2 = 0.7
g = 9.81
[unknowns]
T1 = "tension of the rod from the pin to A"
[particles.A]
mass = "m1"
coordinates = { system = "cylindrical", names = ["r1", "phi1", "z1"], fixed = { r1 = "l1", z1 = "0" } }
forces = { weight = "m1*g*i", rod1 = "-T1*e_r" }
[particles.B]
mass = "m2"
coordinates = { system = "cartesian", origin = "A", names = ["x2", "y2", "z2"], fixed = { z2 = "0" } }
forces = { weight = "m2*g*i" }
[constraints]
rod2 = { expr = "x2^2 + y2^2 - l2^2", multiplier = "lambda2" }
[initial]
phi1 = 1.0
"phi1'" = 0.0
x2 = 0.7
"x2'" = 0.0
y2 = 0.0
"y2'" = 0.0
"#;

fn value(e: &Expr, values: &[(&str, f64)]) -> f64 {
    let env = |s: Symbol| values.iter().find(|(n, _)| s.to_string() == *n).map(|(_, v)| *v);
    e.eval(&env).unwrap_or_else(|err| panic!("{e}: {err:?}"))
}

#[test]
fn a_rod_written_as_a_constraint_about_another_bob_pulls_both() {
    let implicit = derive_model(&parse_model("implicit.toml", IMPLICIT).expect("reads")).expect("derives");
    let fixed = derive_model(&load("examples/double-pendulum.toml").expect("reads")).expect("derives");
    let rhs = |eom: &motus::mechanics::EquationsOfMotion, q: &str| {
        eom.equations.iter().find(|e| e.coordinate.to_string() == q).expect(q).rhs.clone()
    };
    let reaction = |eom: &motus::mechanics::EquationsOfMotion, r: &str| {
        eom.reactions.iter().find(|x| x.name.to_string() == r).expect(r).expr.clone()
    };
    let parameters = [("m1", 1.0), ("m2", 0.5), ("l1", 1.0), ("l2", 0.7), ("g", 9.81)];
    let mut rng = common::xorshift::XorShift::new(0x2545f4914f6cdd1du64);
    let mut unit = || rng.unit();
    let mut compared = 0;
    for _ in 0..40 {
        let (phi1, phi2) = (6.0 * unit() - 3.0, 6.0 * unit() - 3.0);
        let (w1, w2) = (4.0 * unit() - 2.0, 4.0 * unit() - 2.0);
        // B about A on the circle of radius l2 (cylindrical: x = r*cos(phi), y = r*sin(phi))
        let l2 = 0.7;
        let state_fixed = [("phi1", phi1), ("phi1'", w1), ("phi2", phi2), ("phi2'", w2)];
        let state_implicit = [
            ("phi1", phi1),
            ("phi1'", w1),
            ("x2", l2 * phi2.cos()),
            ("y2", l2 * phi2.sin()),
            ("x2'", -l2 * phi2.sin() * w2),
            ("y2'", l2 * phi2.cos() * w2),
        ];
        let at = |s: &[(&'static str, f64)]| parameters.iter().chain(s).copied().collect::<Vec<_>>();
        let (vf, vi) = (at(&state_fixed), at(&state_implicit));
        let close = |a: f64, b: f64, what: &str| {
            assert!(
                (a - b).abs() <= 1e-9 * a.abs().max(1.0),
                "{what}: {a} (fixed rod) against {b} (constraint)"
            );
        };
        close(value(&rhs(&fixed, "phi1"), &vf), value(&rhs(&implicit, "phi1"), &vi), "phi1''");
        close(value(&reaction(&fixed, "T1"), &vf), value(&reaction(&implicit, "T1"), &vi), "T1");
        // B's acceleration about A on its own radial line: x2'' cos + y2'' sin = -l2*phi2'^2
        let radial =
            value(&rhs(&implicit, "x2"), &vi) * phi2.cos() + value(&rhs(&implicit, "y2"), &vi) * phi2.sin();
        close(-l2 * w2 * w2, radial, "B's radial acceleration about A");
        // phi2'' from B's tangential acceleration: -x2'' sin + y2'' cos = l2*phi2''
        let tangential =
            -value(&rhs(&implicit, "x2"), &vi) * phi2.sin() + value(&rhs(&implicit, "y2"), &vi) * phi2.cos();
        close(value(&rhs(&fixed, "phi2"), &vf), tangential / l2, "phi2''");
        // the force on B: lambda2*(2*x2, 2*y2) = -T2*e_r, so T2 = -2*l2*lambda2
        close(
            value(&reaction(&fixed, "T2"), &vf),
            -2.0 * l2 * value(&reaction(&implicit, "lambda2"), &vi),
            "T2",
        );
        compared += 1;
    }
    assert_eq!(compared, 40);
}
