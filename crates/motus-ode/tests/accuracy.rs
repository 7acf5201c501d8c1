//! Trajectories against closed forms, for every method; conservation; cost of stiffness;
//! evaluation counts.

mod common;

use common::{Model, W, decay, logistic, oscillator, stiff};
use motus_ode::{Method, Options, Output};

/// Solves `model` with `method` at `rtol`, `atol` and checks the relative error of every row
/// (at the steps, then on a grid from the dense output) against the closed form.
fn check(model: &Model, method: Method, (rtol, atol): (f64, f64), steps_bound: f64, grid_bound: f64) {
    let options = model.options(method, rtol, atol);
    let at_steps = model.max_error(&model.solve(&options));
    assert!(
        at_steps <= steps_bound,
        "{} {method}: error {at_steps:e} at the steps > {steps_bound:e}",
        model.name
    );
    let grid = Options { output: Output::Grid(0.01), ..options };
    let on_grid = model.max_error(&model.solve(&grid));
    assert!(on_grid <= grid_bound, "{} {method}: error {on_grid:e} on the grid > {grid_bound:e}", model.name);
}

// Errors measured at rtol = 1e-10, atol = 1e-12 (steps / grid of 0.01):
// DOP853 1.4e-10 / 2.0e-10, DOPRI5 2.3e-10 / 2.3e-10, Radau5 2.7e-8 / 1.6e-7, BDF 2.2e-8 / 2.2e-8.
// Radau5 is looser because it maps rtol to 0.1 rtol^(2/3) (as Hairer's code does) and its dense
// output is the collocation polynomial (order 3); BDF's order is at most 5.
#[test]
fn harmonic_oscillator_matches_cos_and_sin() {
    let model = oscillator();
    let tol = (1e-10, 1e-12);
    check(&model, Method::Dop853, tol, 1e-8, 1e-8);
    check(&model, Method::Dopri5, tol, 1e-8, 1e-8);
    check(&model, Method::Radau5, tol, 1e-6, 1e-6);
    check(&model, Method::Bdf, tol, 1e-6, 1e-6);
}

/// The dense output is as accurate as the steps. Without motus-ode's repairs of
/// differential-equations 0.7 the grid errors are 4300 (DOP853), 20 (DOPRI5) and 3e5 (BDF)
/// times the step errors (measured); Radau5's collocation polynomial is 6 times, by design.
#[test]
fn dense_output_is_as_accurate_as_the_steps() {
    let model = oscillator();
    for (method, factor) in
        [(Method::Dop853, 3.0), (Method::Dopri5, 3.0), (Method::Radau5, 10.0), (Method::Bdf, 3.0)]
    {
        let options = model.options(method, 1e-10, 1e-12);
        let at_steps = model.max_error(&model.solve(&options));
        let on_grid = model.max_error(&model.solve(&Options { output: Output::Grid(0.01), ..options }));
        assert!(on_grid <= factor * at_steps, "{method}: grid error {on_grid:e}, step error {at_steps:e}");
    }
}

#[test]
fn harmonic_oscillator_conserves_energy() {
    let model = oscillator();
    let energy = |y: &[f64]| 0.5 * (y[1] * y[1] + W * W * y[0] * y[0]);
    // Measured relative drift over [0, 10]: DOP853 1.3e-10, DOPRI5 1.2e-10.
    for method in [Method::Dop853, Method::Dopri5] {
        let solution = model.solve(&model.options(method, 1e-10, 1e-12));
        let e0 = energy(solution.row(0));
        let drift = solution.rows().map(|(_, y)| (energy(y) - e0).abs() / e0).fold(0.0, f64::max);
        assert!(drift <= 1e-9, "{method}: energy drift {drift:e}");
    }
}

#[test]
fn decay_and_logistic_match_closed_forms() {
    for model in [decay(), logistic()] {
        for method in Method::ALL {
            let bound = if method.is_implicit() { 1e-6 } else { 1e-8 };
            check(&model, method, (1e-10, 1e-12), bound, bound);
        }
    }
}

#[test]
fn stiff_methods_take_far_fewer_steps_on_a_stiff_problem() {
    let model = stiff();
    let tol = (1e-6, 1e-9);
    let solve = |method| {
        let solution = model.solve(&model.options(method, tol.0, tol.1));
        let error = model.max_error(&solution);
        assert!(error <= 1e-4, "{method}: error {error:e}");
        solution.stats
    };
    // Measured: DOP853 1720 accepted + 654 rejected, 32997 evaluations, error 1.0e-6;
    // Radau5 47 + 5, 321, 1.4e-5 (in the initial layer); BDF 225 accepted, 499, 1.0e-6.
    let (dop853, radau5, bdf) = (solve(Method::Dop853), solve(Method::Radau5), solve(Method::Bdf));
    let explicit_steps = dop853.steps().unwrap();
    assert!(radau5.steps().unwrap() * 20 < explicit_steps, "{radau5:?} vs {dop853:?}");
    assert!(bdf.accepted * 5 < explicit_steps, "{bdf:?} vs {dop853:?}");
    assert!(radau5.rhs_evaluations * 20 < dop853.rhs_evaluations);
    assert!(bdf.rhs_evaluations * 20 < dop853.rhs_evaluations);
    assert!(radau5.jacobian_evaluations > 0 && radau5.lu_decompositions.unwrap() > 0);
    assert_eq!(bdf.rejected, None);
    assert_eq!(dop853.jacobian_evaluations, 0);
}

/// Harmonic oscillator, rtol = 1e-10, atol = 1e-12, on [0, 10] (measured):
///
/// | method | accepted | rejected | RHS evaluations | Jacobians | LU |
/// |--------|---------:|---------:|----------------:|----------:|---:|
/// | DOP853 |       65 |        0 |             978 |         0 |  0 |
/// | DOPRI5 |      634 |       11 |            4507 |         0 |  0 |
/// | Radau5 |      206 |        8 |            1469 |       170 | 213|
/// | BDF    |      889 |        — |            1790 |         1 |  — |
///
/// DOP853 costs 12 evaluations per accepted step (11 stages and the derivative at the new
/// point) plus 3 for its dense output, 11 per rejected step, and 3 to start (2 for the initial
/// step estimate, 1 at t0); DOPRI5 costs 7 (this implementation re-evaluates its FSAL stage),
/// 6 per rejection and 3 to start. The counts are motus-ode's own, and hold with dense output.
#[test]
fn evaluation_counts_follow_the_methods() {
    let model = oscillator();
    for output in [Output::Steps, Output::Grid(0.01)] {
        let options = |method| Options { output, ..model.options(method, 1e-10, 1e-12) };
        let s = model.solve(&options(Method::Dop853)).stats;
        assert_eq!(s.rhs_evaluations, 3 + 15 * s.accepted + 11 * s.rejected.unwrap(), "{s:?}");
        assert!((50..=80).contains(&s.accepted) && s.rejected.unwrap() <= 5, "{s:?}");

        let s = model.solve(&options(Method::Dopri5)).stats;
        assert_eq!(s.rhs_evaluations, 3 + 7 * s.accepted + 6 * s.rejected.unwrap(), "{s:?}");
        assert!((500..=800).contains(&s.accepted), "{s:?}");

        let s = model.solve(&options(Method::Radau5)).stats;
        assert!((150..=300).contains(&s.accepted) && s.jacobian_evaluations > 0, "{s:?}");
        // Per step at least one Newton iteration (3 stage evaluations) and the new derivative.
        assert!(s.rhs_evaluations >= 4 * s.accepted + 3 * s.jacobian_evaluations, "{s:?}");

        let s = model.solve(&options(Method::Bdf)).stats;
        assert!((600..=1200).contains(&s.accepted) && s.rhs_evaluations >= s.accepted, "{s:?}");
    }
    // With h0 given, the initial estimate's 2 evaluations go.
    let s = model.solve(&Options { h0: Some(0.01), ..model.options(Method::Dop853, 1e-10, 1e-12) }).stats;
    assert_eq!(s.rhs_evaluations, 1 + 15 * s.accepted + 11 * s.rejected.unwrap(), "{s:?}");
}

#[test]
fn max_step_bounds_the_steps() {
    let model = oscillator();
    // 0.0501 does not divide 10: the last step must not be stretched beyond it.
    let options = Options { max_step: Some(0.0501), ..model.options(Method::Dop853, 1e-10, 1e-12) };
    let solution = model.solve(&options);
    assert!(
        solution.t.windows(2).all(|w| w[1] - w[0] <= 0.0501 + 1e-12),
        "{:?}",
        &solution.t[solution.len() - 3..]
    );
    assert!(solution.stats.accepted >= 200);
}

/// A right-hand side may itself solve an ODE (the state-size guard of the adapter nests).
#[test]
fn a_solve_inside_a_right_hand_side_works() {
    use motus_ode::{FnSystem, solve};
    // y' = z(1) where z' = -y z, z(0) = 1 over [0, 1]: z(1) = e^{-y}, so y' = e^{-y}, y = ln(1 + t).
    let outer = FnSystem::new(1, |_t, y: &[f64], dy: &mut [f64]| {
        let k = y[0];
        let inner = FnSystem::new(1, move |_s, z: &[f64], dz: &mut [f64]| dz[0] = -k * z[0]);
        let options = Options { method: Method::Radau5, rtol: 1e-8, atol: 1e-10, ..Options::new(0.0, 1.0) };
        dy[0] = solve(&inner, &[1.0], &options, &[]).unwrap().last().1[0];
    });
    let options = Options { method: Method::Radau5, rtol: 1e-6, atol: 1e-9, ..Options::new(0.0, 1.0) };
    let solution = solve(&outer, &[0.0], &options, &[]).unwrap();
    let (t, y) = solution.last();
    assert_eq!(t, 1.0);
    assert!((y[0] - 2f64.ln()).abs() < 1e-6, "{}", y[0]);
}
