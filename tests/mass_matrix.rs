//! The mass-matrix form `M(q, t) q'' = f(q, q', t)` (issue 13, item 3) against the explicit
//! solve: for every bundled model, `q''` from a numeric solve of `M q'' = f` (Gaussian
//! elimination written here, independent of motus-compile's LU) equals the explicit `q''`
//! at random states, and each reaction, with those `q''` put in, equals the explicit reaction.

mod common;

#[path = "common/dense.rs"]
mod dense;
use dense::solve;

use motus::expr::{Expr, Symbol};
use motus::mechanics::{EquationsOfMotion, MassMatrixForm, derive_mass_matrix};
use motus::model::{Model, derive_model, load};

/// A small deterministic generator (xorshift64*), so that the points are the same every run.
struct Points(u64);

impl Points {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let bits = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11;
        bits as f64 / (1u64 << 53) as f64
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}

/// How many points of `model` were compared (both forms finite there); panics on a
/// disagreement.
fn compare(model: &Model, explicit: &EquationsOfMotion, mm: &MassMatrixForm, points: &mut Points) -> usize {
    assert_eq!(explicit.free_coordinates, mm.free_coordinates, "{}", model.name);
    let n = mm.free_coordinates.len();
    assert_eq!(mm.mass_matrix.len(), n, "{}: M is square", model.name);
    assert!(mm.mass_matrix.iter().all(|r| r.len() == n));
    let mut compared = 0;
    for _ in 0..40 {
        let mut values: Vec<(Symbol, f64)> = model.parameter_values();
        values.push((model.problem.time, 0.3 + 2.0 * points.next()));
        for q in &mm.free_coordinates {
            values.push((*q, 0.2 + 1.3 * points.next()));
            values.push((q.derivative(), 2.0 * points.next() - 1.0));
        }
        let at = |vals: &[(Symbol, f64)], e: &Expr| {
            e.eval(&|s| vals.iter().find(|(v, _)| *v == s).map(|(_, x)| *x)).ok().filter(|x| x.is_finite())
        };
        let m: Option<Vec<Vec<f64>>> =
            mm.mass_matrix.iter().map(|row| row.iter().map(|e| at(&values, e)).collect()).collect();
        let f: Option<Vec<f64>> = mm.forcing.iter().map(|e| at(&values, e)).collect();
        let want: Option<Vec<f64>> = explicit.equations.iter().map(|e| at(&values, &e.rhs)).collect();
        let (Some(m), Some(f), Some(want)) = (m, f, want) else { continue };
        let got = solve(m, f).unwrap_or_else(|| panic!("{}: M singular at {values:?}", model.name));
        for ((eq, g), w) in explicit.equations.iter().zip(&got).zip(&want) {
            assert!(
                close(*g, *w),
                "{}: {}'' = {g} (mass matrix) vs {w} (explicit) at {values:?}",
                model.name,
                eq.coordinate
            );
        }
        let mut with_accel = values.clone();
        with_accel.extend(mm.accelerations().into_iter().zip(got));
        for (r, e) in mm.reactions.iter().zip(&explicit.reactions) {
            assert_eq!(r.name, e.name);
            let (Some(g), Some(w)) = (at(&with_accel, &r.expr), at(&values, &e.expr)) else {
                panic!("{}: reaction {} has no value at {values:?}", model.name, r.name)
            };
            assert!(close(g, w), "{}: {} = {g} (mass matrix) vs {w} (explicit)", model.name, r.name);
        }
        compared += 1;
    }
    compared
}

#[test]
fn every_bundled_model_gives_the_explicit_accelerations_and_reactions() {
    let mut points = Points(0x9e37_79b9_7f4a_7c15);
    let mut models = 0;
    let paths = common::bundled_models();
    for path in &paths {
        let model = load(path).expect("a bundled model loads");
        let explicit = derive_model(&model).expect("derives");
        let mm = derive_mass_matrix(&model.problem).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let compared = compare(&model, &explicit, &mm, &mut points);
        // a few points may fall outside a model's domain (a square root, a denominator)
        assert!(compared >= 20, "{}: only {compared} of 40 points compared", path.display());
        models += 1;
    }
    assert_eq!(models, paths.len());
    assert!(models >= 27, "{models} bundled models");
}

#[test]
fn the_cartesian_pendulum_keeps_the_bottom_of_its_swing() {
    // (6.67b) in Cartesian coordinates, y = -sqrt(l^2 - x^2): the tension acts along
    // -(x*i + y*j)/l in both components. Dividing the x component by its coefficient x/l
    // would make M, f and T undefined at x = 0 (the bottom); the fraction-free elimination and
    // the projection on the rod keep them defined there, and T is the explicit (6.67c) form
    // T = m*(l*x'^2/(l^2 - x^2) + g*sqrt(l^2 - x^2)/l) (at x = 0: m*(x'^2/l + g)).
    let model = load(common::example("pendulum-cartesian.toml")).expect("loads");
    let mm = derive_mass_matrix(&model.problem).expect("derives");
    let (m, g, l) = (1.0, 9.81, 2.0);
    let rate = 0.7;
    let env = |s: Symbol| match s.to_string().as_str() {
        "m" => Some(m),
        "g" => Some(g),
        "l" => Some(l),
        "x" => Some(0.0),
        "x'" => Some(rate),
        "x''" => Some(0.0),
        _ => None,
    };
    let value = |e: &Expr| e.eval(&env).unwrap_or_else(|err| panic!("{e} at x = 0: {err:?}"));
    assert!(value(&mm.mass_matrix[0][0]).abs() > 0.1, "M is regular at the bottom: {}", mm.mass_matrix[0][0]);
    assert_eq!(value(&mm.forcing[0]), 0.0, "no tangential force at the bottom: {}", mm.forcing[0]);
    let t = value(&mm.reactions[0].expr);
    let want = m * (rate * rate / l + g);
    assert!((t - want).abs() <= 1e-12 * want, "T = {t}, want {want}: {}", mm.reactions[0].expr);
}
