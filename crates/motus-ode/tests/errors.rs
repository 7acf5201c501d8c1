//! Failures: bad options and inputs, non-finite right-hand sides, singularities, limits.

use motus_ode::{FnSystem, Method, Options, Output, SolveError, solve};

fn oscillator() -> FnSystem<impl Fn(f64, &[f64], &mut [f64])> {
    FnSystem::new(2, |_t, y: &[f64], dy: &mut [f64]| {
        dy[0] = y[1];
        dy[1] = -y[0];
    })
}

/// Solves the oscillator with `options` and returns the error.
fn error_of(options: Options) -> SolveError {
    solve(&oscillator(), &[1.0, 0.0], &options, &[]).expect_err("invalid")
}

/// Checks that `options` is rejected as `option = value`, with the requirement in the message.
fn check_invalid(options: Options, option: &str, requirement: &str) {
    match error_of(options) {
        SolveError::InvalidOption { option: o, requirement: r, .. } if o == option => {
            assert!(r.contains(requirement), "{r}");
        }
        other => panic!("expected invalid `{option}`, got {other:?}"),
    }
}

#[test]
fn invalid_options_are_errors() {
    let base = || Options::new(0.0, 10.0);
    check_invalid(Options { rtol: 0.0, ..base() }, "rtol", "between");
    check_invalid(Options { rtol: -1e-6, ..base() }, "rtol", "between");
    check_invalid(Options { rtol: f64::NAN, ..base() }, "rtol", "between");
    check_invalid(Options { rtol: 1e-16, ..base() }, "rtol", "between");
    check_invalid(Options { atol: 0.0, ..base() }, "atol", "positive");
    check_invalid(Options { atol: f64::INFINITY, ..base() }, "atol", "positive");
    check_invalid(Options::new(0.0, -1.0), "t_end", "greater than t0");
    check_invalid(Options::new(1.0, 1.0), "t_end", "greater than t0");
    check_invalid(Options::new(0.0, f64::INFINITY), "t_end", "finite");
    check_invalid(Options::new(f64::NAN, 1.0), "t0", "finite");
    check_invalid(Options { output: Output::Grid(0.0), ..base() }, "dt", "positive");
    check_invalid(Options { output: Output::Grid(-0.1), ..base() }, "dt", "positive");
    check_invalid(Options { output: Output::Grid(1e-12), ..base() }, "dt", "1e9");
    check_invalid(Options { h0: Some(0.0), ..base() }, "h0", "positive");
    check_invalid(Options { h0: Some(11.0), ..base() }, "h0", "at most");
    check_invalid(Options { max_step: Some(0.0), ..base() }, "max_step", "positive");
    assert_eq!(error_of(Options { max_steps: 0, ..base() }), SolveError::ZeroMaxSteps);
    let message = error_of(Options { rtol: 0.0, ..base() }).to_string();
    assert_eq!(message, "invalid option `rtol` = 0: must be between 10 * f64::EPSILON (2.2e-15) and 1");
}

#[test]
fn invalid_initial_states_are_errors() {
    let options = Options::new(0.0, 1.0);
    let system = oscillator();
    assert_eq!(
        solve(&system, &[1.0], &options, &[]).unwrap_err(),
        SolveError::InitialStateLength { expected: 2, found: 1 }
    );
    assert!(matches!(
        solve(&system, &[1.0, f64::NAN], &options, &[]).unwrap_err(),
        SolveError::NonFiniteInitialState { component: 1, .. }
    ));
    let empty = FnSystem::new(0, |_t, _y: &[f64], _dy: &mut [f64]| {});
    assert_eq!(
        solve(&empty, &[1.0], &options, &[]).unwrap_err(),
        SolveError::InitialStateLength { expected: 0, found: 1 }
    );
}

#[test]
fn method_names_parse_and_unknown_ones_list_the_valid_names() {
    for method in Method::ALL {
        assert_eq!(method.name().parse::<Method>().unwrap(), method);
        assert_eq!(method.to_string().to_uppercase().parse::<Method>().unwrap(), method);
    }
    assert_eq!(Method::default(), Method::Dop853);
    let error = "rk45".parse::<Method>().unwrap_err();
    assert_eq!(error, SolveError::UnknownMethod { name: "rk45".to_string() });
    assert_eq!(error.to_string(), "unknown ODE method `rk45`: expected one of dop853, dopri5, radau5, bdf");
}

#[test]
fn a_nan_right_hand_side_names_the_time_and_component() {
    // y'' = 1 until t = 0.5, NaN after.
    let system = FnSystem::new(2, |t, y: &[f64], dy: &mut [f64]| {
        dy[0] = y[1];
        dy[1] = if t > 0.5 { f64::NAN } else { 1.0 };
    });
    for method in Method::ALL {
        let options = Options { method, ..Options::new(0.0, 2.0) };
        match solve(&system, &[0.0, 0.0], &options, &[]) {
            Err(SolveError::NonFiniteRhs { t, component: 1, value }) => {
                assert!(value.is_nan());
                // Explicit methods and BDF creep up to 0.5; Radau5's Newton iteration accepts
                // NaN stages, so the first bad evaluation is a stage of a full step past 0.5.
                let reach = if method == Method::Radau5 { 0.5 } else { 1e-9 };
                assert!(t > 0.5 && t < 0.5 + reach, "{method}: t = {t}");
            }
            other => panic!("{method}: {other:?}"),
        }
    }
}

#[test]
fn an_unwritten_derivative_is_reported_as_non_finite() {
    let system = FnSystem::new(2, |_t, y: &[f64], dy: &mut [f64]| dy[0] = y[1]);
    let error = solve(&system, &[0.0, 1.0], &Options::new(0.0, 1.0), &[]).unwrap_err();
    assert!(matches!(error, SolveError::NonFiniteRhs { t: 0.0, component: 1, .. }), "{error:?}");
    assert_eq!(error.to_string(), "the right-hand side is not finite at t = 0: component 1 is NaN");
}

#[test]
fn a_singularity_is_a_step_size_underflow_at_its_time() {
    // y' = 1/(1 - t) is singular at t = 1.
    let system = FnSystem::new(1, |t, _y: &[f64], dy: &mut [f64]| dy[0] = 1.0 / (1.0 - t));
    for method in Method::ALL {
        let options = Options { method, ..Options::new(0.0, 2.0) };
        match solve(&system, &[0.0], &options, &[]) {
            Err(SolveError::StepSizeUnderflow { t }) => assert!((t - 1.0).abs() < 1e-8, "{method}: t = {t}"),
            other => panic!("{method}: {other:?}"),
        }
    }
    // y' = y², y(0) = 1 blows up at t = 1.
    let system = FnSystem::new(1, |_t, y: &[f64], dy: &mut [f64]| dy[0] = y[0] * y[0]);
    let error = solve(&system, &[1.0], &Options::new(0.0, 2.0), &[]).unwrap_err();
    assert!(matches!(error, SolveError::StepSizeUnderflow { t } if (t - 1.0).abs() < 1e-8), "{error:?}");
}

#[test]
fn too_many_steps_is_an_error() {
    let error = error_of(Options { max_steps: 10, ..Options::new(0.0, 100.0) });
    assert!(
        matches!(error, SolveError::TooManySteps { max_steps: 10, t } if t > 0.0 && t < 100.0),
        "{error:?}"
    );
}
