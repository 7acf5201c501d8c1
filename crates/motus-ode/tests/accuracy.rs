//! Trajectories against closed forms, for every method; conservation; cost of stiffness;
//! evaluation counts.

mod common;

use common::{Model, W, decay, exp_sin, logistic, oscillator, stiff};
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
// DOP853 1.4e-10 / 2.1e-10, DOPRI5 2.2e-10 / 2.2e-10, Radau5 2.7e-8 / 1.6e-7, BDF 2.2e-8 / 2.2e-8.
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

/// The dense output is as accurate as the steps. (With differential-equations 0.7's own DOP853
/// and DOPRI5 interpolants, used before motus-ode had its own stepper, the grid errors were 4300
/// and 20 times the step errors; without motus-ode's repair of its BDF interpolant they are 3e5
/// times, measured.) Radau5's collocation polynomial is 6 times, by design.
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
    // Measured relative drift over [0, 10]: DOP853 3.4e-11, DOPRI5 4.8e-10.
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
    // Measured: DOP853 1720 accepted + 654 rejected, 27836 evaluations, error 1.0e-6;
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
/// | DOP853 |       65 |        0 |       782 (974) |         0 |  0 |
/// | DOPRI5 |      634 |       12 |            3878 |         0 |  0 |
/// | Radau5 |      206 |        8 |            1469 |       170 | 213|
/// | BDF    |      889 |        — |            1790 |         1 |  — |
///
/// DOP853 costs 12 evaluations per accepted step (11 stages and the derivative at the new
/// point, the first stage of the next step), 11 per rejected one, 3 more for the dense output
/// of a step that needs it (974: with a grid of 0.01, every step but one), and 2 to start
/// (`f(t0, y0)` and the initial step estimate's probe); DOPRI5 costs 6 per attempt (its error
/// estimate uses the derivative at the new point) and no more for its dense output. These are
/// the counts SciPy's `solve_ivp` reports as `nfev`, less SciPy's evaluation of the derivative
/// at the new point of a rejected DOP853 step.
#[test]
fn evaluation_counts_follow_the_methods() {
    let model = oscillator();
    for output in [Output::Steps, Output::Grid(0.01)] {
        let options = |method| Options { output, ..model.options(method, 1e-10, 1e-12) };
        let s = model.solve(&options(Method::Dop853)).stats;
        let dense = if output == Output::Steps { 0 } else { 3 * (s.accepted - 1) };
        assert_eq!(s.rhs_evaluations, 2 + 12 * s.accepted + 11 * s.rejected.unwrap() + dense, "{s:?}");
        assert!((50..=80).contains(&s.accepted) && s.rejected.unwrap() <= 5, "{s:?}");

        let s = model.solve(&options(Method::Dopri5)).stats;
        assert_eq!(s.rhs_evaluations, 2 + 6 * s.steps().unwrap(), "{s:?}");
        assert!((500..=800).contains(&s.accepted), "{s:?}");

        let s = model.solve(&options(Method::Radau5)).stats;
        assert!((150..=300).contains(&s.accepted) && s.jacobian_evaluations > 0, "{s:?}");
        // Per step at least one Newton iteration (3 stage evaluations) and the new derivative.
        assert!(s.rhs_evaluations >= 4 * s.accepted + 3 * s.jacobian_evaluations, "{s:?}");

        let s = model.solve(&options(Method::Bdf)).stats;
        assert!((600..=1200).contains(&s.accepted) && s.rhs_evaluations >= s.accepted, "{s:?}");
    }
    // With h0 given, the initial estimate's probe goes.
    let s = model.solve(&Options { h0: Some(0.01), ..model.options(Method::Dop853, 1e-10, 1e-12) }).stats;
    assert_eq!(s.rhs_evaluations, 1 + 12 * s.accepted + 11 * s.rejected.unwrap(), "{s:?}");
}

/// Fixed steps `h` (a tolerance so loose that every step is accepted, `max_step = h0 = h`):
/// halving `h` divides the global error by `2^p` for a method of order `p`, at the steps and
/// on a grid between them from the dense output. A wrong coefficient lowers the order (the
/// order conditions on the tableaus are checked in `src/tableau.rs`; this checks the stepper
/// that uses them, the stage times included, on a time-dependent and a nonlinear problem).
///
/// Measured orders (steps / grid): DOP853 8.0–8.4 / 8.0–8.1 for 40 → 80 steps over [0, 10];
/// DOPRI5 5.0 / 5.0 for 80 → 160.
#[test]
fn fixed_steps_converge_at_the_order_of_the_method() {
    for model in [exp_sin(), logistic()] {
        for (method, order, n) in [(Method::Dop853, 8.0, 40), (Method::Dopri5, 5.0, 80)] {
            let errors = |n: usize| {
                let h = model.t_end / n as f64;
                let options = Options { h0: Some(h), max_step: Some(h), ..model.options(method, 0.5, 1e6) };
                let steps = model.solve(&options);
                assert_eq!(
                    (steps.stats.accepted, steps.stats.rejected),
                    (n, Some(0)),
                    "{method}: fixed steps"
                );
                let grid = model.solve(&Options { output: Output::Grid(h / 7.0), ..options });
                (model.max_error(&steps), model.max_error(&grid))
            };
            let (coarse, fine) = (errors(n), errors(2 * n));
            let observed = |(a, b): (f64, f64)| (a / b).log2();
            let (at_steps, on_grid) = (observed((coarse.0, fine.0)), observed((coarse.1, fine.1)));
            assert!(
                (at_steps - order).abs() < 0.6 && (on_grid - order).abs() < 0.6,
                "{} {method}: order {at_steps:.2} at the steps, {on_grid:.2} on the grid (errors {coarse:?} → {fine:?})",
                model.name
            );
        }
    }
}

/// At rtol = 1e-12 the explicit methods follow the closed forms to about that at the steps,
/// and to a few times 1e-11 on the grid. Measured (steps / grid of 0.01), the worst of the four
/// problems: DOP853 3.2e-12 / 4.2e-11 (e^{sin t}, whose 75 steps are long for an order-7
/// interpolant; SciPy's DOP853 takes the same steps, to 3.2e-12 / 4.2e-11), DOPRI5 3.2e-12 /
/// 1.6e-11.
#[test]
fn tight_tolerances_match_closed_forms() {
    for model in [oscillator(), decay(), logistic(), exp_sin()] {
        for method in [Method::Dop853, Method::Dopri5] {
            check(&model, method, (1e-12, 1e-14), 1e-11, 1e-10);
        }
    }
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
