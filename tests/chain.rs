//! A chain of particles joined by springs in 3D, the model `benches/simulate.rs` generates
//! (issue 4: 16 particles, 96 states, derive + compile under 50 ms): the derived equations are
//! the spring law. Each `x_i''`, `y_i''`, `z_i''` is compared with
//! `(F_left + F_right)/m - g*k`, `F = -k_s*(|d| - L)*d/|d|`, at random states, and the
//! system compiles to a right-hand side that agrees. (A test of the result, not of the time:
//! docs/performance.md has the figures.)

use motus::expr::Symbol;
use motus_compile::FirstOrderSystem;
use motus_model::{derive_model, parse_model};

#[path = "common/chain.rs"]
mod chain_file;
use chain_file::chain_model;

/// A small deterministic generator of numbers in [-1, 1).
struct Random(u64);

impl Random {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// The accelerations of the spring law at positions `pos` (the particles in order).
fn spring_law(pos: &[[f64; 3]], m: f64, k_s: f64, l: f64, g: f64) -> Vec<[f64; 3]> {
    let force = |d: [f64; 3]| {
        let norm = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        d.map(|x| -k_s * (norm - l) * x / norm)
    };
    let diff = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    (0..pos.len())
        .map(|i| {
            let left = force(diff(pos[i], if i == 0 { [0.0; 3] } else { pos[i - 1] }));
            let right = if i + 1 < pos.len() { force(diff(pos[i], pos[i + 1])) } else { [0.0; 3] };
            [0, 1, 2].map(|c| (left[c] + right[c]) / m - if c == 2 { g } else { 0.0 })
        })
        .collect()
}

#[test]
fn chain_of_16_particles_follows_the_spring_law() {
    let n = 16;
    let model = parse_model("chain16.toml", &chain_model(n)).expect("the model reads");
    let eom = derive_model(&model).expect("the chain derives");
    assert_eq!(eom.free_coordinates.len(), 3 * n);
    assert_eq!(eom.equations.len(), 3 * n);
    assert!(eom.reactions.is_empty());
    let (m, k_s, l, g) = (0.1, 50.0, 0.1, 9.81);
    let value = |name: &str| match name {
        "m" => Some(m),
        "k_s" => Some(k_s),
        "L" => Some(l),
        "g" => Some(g),
        _ => None,
    };
    let mut random = Random(7);
    for _ in 0..5 {
        // a stretched, bent chain in space, moving (the forces do not depend on the rates)
        let pos: Vec<[f64; 3]> = (1..=n)
            .map(|i| [0.12 * i as f64 + 0.03 * random.next(), 0.05 * random.next(), 0.05 * random.next()])
            .collect();
        let rate = 0.5 * random.next();
        let env = |s: Symbol| {
            value(s.name()).or_else(|| {
                let (axis, i) = s.name().split_at(1);
                let i: usize = i.parse().ok()?;
                let c = ["x", "y", "z"].iter().position(|a| *a == axis)?;
                match s.order() {
                    0 => Some(pos[i - 1][c]),
                    1 => Some(rate),
                    _ => None,
                }
            })
        };
        let want = spring_law(&pos, m, k_s, l, g);
        for (i, c) in (0..n).flat_map(|i| (0..3).map(move |c| (i, c))) {
            let e = &eom.equations[3 * i + c];
            assert_eq!(e.coordinate.to_string(), format!("{}{}", ["x", "y", "z"][c], i + 1));
            let got = e.rhs.eval(&env).expect("evaluates");
            let w = want[i][c];
            assert!(
                (got - w).abs() <= 1e-9 * (1.0 + w.abs()),
                "{}'' = {}: {got} against {w}",
                e.coordinate,
                e.rhs
            );
        }
    }
    // and it compiles: the right-hand side of the first-order system agrees
    let sys = FirstOrderSystem::from_equations(&eom, model.problem.time, &model.parameter_values())
        .expect("compiles");
    assert_eq!(sys.dimension(), 6 * n);
    let pos: Vec<[f64; 3]> = (1..=n).map(|i| [0.12 * i as f64, 0.01 * i as f64, 0.0]).collect();
    let states = sys.states().to_vec();
    let y: Vec<f64> = states
        .iter()
        .map(|s| {
            let (axis, i) = s.name().split_at(1);
            let i: usize = i.parse().expect("x1, y1, …");
            let c = ["x", "y", "z"].iter().position(|a| *a == axis).expect("an axis");
            if s.order() == 0 { pos[i - 1][c] } else { 0.0 }
        })
        .collect();
    let mut dy = vec![0.0; y.len()];
    sys.rhs(0.0, &y, &mut dy);
    let want = spring_law(&pos, m, k_s, l, g);
    for (s, d) in states.iter().zip(&dy) {
        if s.order() == 1 {
            let (axis, i) = s.name().split_at(1);
            let i: usize = i.parse().expect("an index");
            let c = ["x", "y", "z"].iter().position(|a| *a == axis).expect("an axis");
            let w = want[i - 1][c];
            assert!((d - w).abs() <= 1e-9 * (1.0 + w.abs()), "d({s})/dt: {d} against {w}");
        } else {
            assert_eq!(*d, 0.0, "d({s})/dt at rest");
        }
    }
}
