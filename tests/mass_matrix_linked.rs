//! The mass-matrix form of linked particles (issue 13, items 1 and 3): the n-link pendulum's
//! `M q'' = f`, solved numerically, gives the hand-derived accelerations and tensions of
//! tests/common/n_link.rs (`M_jk = S_max(j,k) l_j l_k cos(phi_j - phi_k)`,
//! `f_j = -sum_k S_max(j,k) l_j l_k sin(phi_j - phi_k) phi_k'^2 - S_j g l_j sin(phi_j)`, with
//! `S_i = m_i + … + m_n`; the tensions from each bob's law along its `e_r`), and the double
//! pendulum's explicit form agrees with it.

#[path = "common/n_link.rs"]
mod n_link;

#[path = "common/dense.rs"]
mod dense;

use motus::expr::{Expr, Symbol};
use motus::mechanics::derive_mass_matrix;
use motus::model::{derive_model, load, parse_model};
use n_link::NLink;

/// `x` solving `m x = f` (M is regular at every state these tests draw).
fn solve(m: Vec<Vec<f64>>, f: Vec<f64>) -> Vec<f64> {
    dense::solve(m, f).expect("a regular mass matrix")
}

fn next(seed: &mut u64) -> f64 {
    *seed ^= *seed >> 12;
    *seed ^= *seed << 25;
    *seed ^= *seed >> 27;
    (seed.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
}

fn eval(e: &Expr, values: &[(Symbol, f64)]) -> f64 {
    e.eval(&|s| values.iter().find(|(v, _)| *v == s).map(|(_, x)| *x))
        .unwrap_or_else(|err| panic!("{e}: {err:?}"))
}

#[test]
fn the_n_link_pendulum_in_mass_matrix_form_gives_the_hand_accelerations_and_tensions() {
    let mut seed = 0x9e37_79b9_7f4a_7c15u64;
    let mut compared = 0;
    for n in 1..=6 {
        let chain = NLink::new(n);
        let model = parse_model("n-link.toml", &chain.model()).expect("the generated model reads");
        let form = derive_mass_matrix(&model.problem).unwrap_or_else(|e| panic!("n = {n}: {e}"));
        assert_eq!(form.mass_matrix.len(), n);
        for _ in 0..10 {
            let phi: Vec<f64> = (0..n).map(|_| 6.0 * next(&mut seed) - 3.0).collect();
            let rate: Vec<f64> = (0..n).map(|_| 4.0 * next(&mut seed) - 2.0).collect();
            let mut values = model.parameter_values();
            for (i, q) in form.free_coordinates.iter().enumerate() {
                values.push((*q, phi[i]));
                values.push((q.derivative(), rate[i]));
            }
            let m: Vec<Vec<f64>> =
                form.mass_matrix.iter().map(|r| r.iter().map(|e| eval(e, &values)).collect()).collect();
            let f: Vec<f64> = form.forcing.iter().map(|e| eval(e, &values)).collect();
            let got = solve(m, f);
            let want = chain.accelerations(&phi, &rate);
            for (g, w) in got.iter().zip(&want) {
                assert!((g - w).abs() <= 1e-9 * (1.0 + w.abs()), "n = {n}: {got:?} vs {want:?}");
            }
            values.extend(form.accelerations().into_iter().zip(want.iter().copied()));
            let tensions = chain.tensions(&phi, &rate, &want);
            for (r, w) in form.reactions.iter().zip(&tensions) {
                let g = eval(&r.expr, &values);
                assert!((g - w).abs() <= 1e-9 * (1.0 + w.abs()), "n = {n}: {} = {g} vs {w}", r.name);
            }
            compared += 1;
        }
    }
    assert_eq!(compared, 60);
}

#[test]
fn the_tensions_have_no_divisor_that_vanishes_on_a_straight_chain() {
    // the explicit solve's tensions are defined at phi1 = phi2 (the chain hanging straight);
    // a reaction read off by dividing by sin(phi1 - phi2) would not be
    let model = load("examples/double-pendulum.toml").expect("loads");
    let form = derive_mass_matrix(&model.problem).expect("derives");
    let mut values = model.parameter_values();
    for q in &form.free_coordinates {
        values.extend([(*q, 0.4), (q.derivative(), 0.3), (q.derivative().derivative(), -0.2)]);
    }
    for r in &form.reactions {
        assert!(eval(&r.expr, &values).is_finite(), "{} = {}", r.name, r.expr);
    }
    // and the explicit form agrees with the mass-matrix form at random states
    let explicit = derive_model(&model).expect("derives");
    let mut seed = 7u64;
    for _ in 0..20 {
        let mut values = model.parameter_values();
        for q in &form.free_coordinates {
            values.extend([(*q, 6.0 * next(&mut seed) - 3.0), (q.derivative(), 4.0 * next(&mut seed) - 2.0)]);
        }
        let m: Vec<Vec<f64>> =
            form.mass_matrix.iter().map(|r| r.iter().map(|e| eval(e, &values)).collect()).collect();
        let f: Vec<f64> = form.forcing.iter().map(|e| eval(e, &values)).collect();
        let got = solve(m, f);
        for (g, eq) in got.iter().zip(&explicit.equations) {
            let w = eval(&eq.rhs, &values);
            assert!((g - w).abs() <= 1e-9 * (1.0 + w.abs()), "{}'' = {g} vs {w}", eq.coordinate);
        }
    }
}
