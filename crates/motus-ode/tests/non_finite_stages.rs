//! A non-finite derivative at any stage of an explicit step is reported with the same diagnostic
//! since the finiteness test of the stages that enter the error estimate moved from every
//! evaluation to the error norm (issue 16, item 3): the right-hand side of `x'' = -x` turns NaN,
//! `+inf` or `-inf` in one component (or leaves it unwritten) for every `t > T`, the attempts
//! shrink towards `T` until the step underflows, and the error names the last attempt's first
//! non-finite evaluation. The messages are the ones recorded with the per-evaluation test
//! (commit 2751d51); independently of the recording, the reported time is just past `T`
//! (the stages of a step of a few ulps) and the component is the one made non-finite.

use motus_ode::{FnSystem, Method, Options, SolveError, solve};

/// What the right-hand side puts in the bad component past `T`.
#[derive(Clone, Copy, Debug)]
enum Bad {
    Value(f64),
    /// The component is not written at all (the solver's NaN fill shows it).
    Unwritten,
}

const BAD: [Bad; 4] =
    [Bad::Value(f64::NAN), Bad::Value(f64::INFINITY), Bad::Value(f64::NEG_INFINITY), Bad::Unwritten];
const TIMES: [f64; 4] = [0.3, 1.7, 2.0, 5.55];

fn failure(method: Method, component: usize, t_bad: f64, bad: Bad) -> SolveError {
    let rhs = move |t: f64, y: &[f64], dy: &mut [f64]| {
        let derivative = [y[1], -y[0]];
        for (m, d) in derivative.into_iter().enumerate() {
            match bad {
                _ if m != component || t <= t_bad => dy[m] = d,
                Bad::Value(v) => dy[m] = v,
                Bad::Unwritten => {}
            }
        }
    };
    let options = Options { method, rtol: 1e-10, atol: 1e-12, ..Options::new(0.0, 10.0) };
    solve(&FnSystem::new(2, rhs), &[1.0, 0.0], &options, &[])
        .expect_err("the derivative is not finite past T")
}

fn cases() -> Vec<(Method, usize, f64, Bad)> {
    let mut cases = Vec::new();
    for method in [Method::Dop853, Method::Dopri5] {
        for component in 0..2 {
            for t_bad in TIMES {
                for bad in BAD {
                    cases.push((method, component, t_bad, bad));
                }
            }
        }
    }
    cases
}

/// The messages of `cases()` in order, recorded with the per-evaluation finiteness test.
const RECORDED: [&str; 64] = [
    "the right-hand side is not finite at t = 0.3000000000000001: component 0 is NaN",
    "the right-hand side is not finite at t = 0.3000000000000001: component 0 is inf",
    "the right-hand side is not finite at t = 0.3000000000000001: component 0 is -inf",
    "the right-hand side is not finite at t = 0.3000000000000001: component 0 is NaN",
    "the right-hand side is not finite at t = 1.7000000000000028: component 0 is NaN",
    "the right-hand side is not finite at t = 1.7000000000000028: component 0 is inf",
    "the right-hand side is not finite at t = 1.7000000000000028: component 0 is -inf",
    "the right-hand side is not finite at t = 1.7000000000000028: component 0 is NaN",
    "the right-hand side is not finite at t = 2.0000000000000018: component 0 is NaN",
    "the right-hand side is not finite at t = 2.0000000000000018: component 0 is inf",
    "the right-hand side is not finite at t = 2.0000000000000018: component 0 is -inf",
    "the right-hand side is not finite at t = 2.0000000000000018: component 0 is NaN",
    "the right-hand side is not finite at t = 5.550000000000011: component 0 is NaN",
    "the right-hand side is not finite at t = 5.550000000000011: component 0 is inf",
    "the right-hand side is not finite at t = 5.550000000000011: component 0 is -inf",
    "the right-hand side is not finite at t = 5.550000000000011: component 0 is NaN",
    "the right-hand side is not finite at t = 0.3000000000000001: component 1 is NaN",
    "the right-hand side is not finite at t = 0.3000000000000001: component 1 is inf",
    "the right-hand side is not finite at t = 0.3000000000000001: component 1 is -inf",
    "the right-hand side is not finite at t = 0.3000000000000001: component 1 is NaN",
    "the right-hand side is not finite at t = 1.7000000000000028: component 1 is NaN",
    "the right-hand side is not finite at t = 1.7000000000000028: component 1 is inf",
    "the right-hand side is not finite at t = 1.7000000000000028: component 1 is -inf",
    "the right-hand side is not finite at t = 1.7000000000000028: component 1 is NaN",
    "the right-hand side is not finite at t = 2.0000000000000018: component 1 is NaN",
    "the right-hand side is not finite at t = 2.0000000000000018: component 1 is inf",
    "the right-hand side is not finite at t = 2.0000000000000018: component 1 is -inf",
    "the right-hand side is not finite at t = 2.0000000000000018: component 1 is NaN",
    "the right-hand side is not finite at t = 5.550000000000011: component 1 is NaN",
    "the right-hand side is not finite at t = 5.550000000000011: component 1 is inf",
    "the right-hand side is not finite at t = 5.550000000000011: component 1 is -inf",
    "the right-hand side is not finite at t = 5.550000000000011: component 1 is NaN",
    "the right-hand side is not finite at t = 0.3000000000000001: component 0 is NaN",
    "the right-hand side is not finite at t = 0.3000000000000001: component 0 is inf",
    "the right-hand side is not finite at t = 0.3000000000000001: component 0 is -inf",
    "the right-hand side is not finite at t = 0.3000000000000001: component 0 is NaN",
    "the right-hand side is not finite at t = 1.7000000000000057: component 0 is NaN",
    "the right-hand side is not finite at t = 1.7000000000000057: component 0 is inf",
    "the right-hand side is not finite at t = 1.7000000000000057: component 0 is -inf",
    "the right-hand side is not finite at t = 1.7000000000000057: component 0 is NaN",
    "the right-hand side is not finite at t = 2.0000000000000004: component 0 is NaN",
    "the right-hand side is not finite at t = 2.0000000000000004: component 0 is inf",
    "the right-hand side is not finite at t = 2.0000000000000004: component 0 is -inf",
    "the right-hand side is not finite at t = 2.0000000000000004: component 0 is NaN",
    "the right-hand side is not finite at t = 5.550000000000006: component 0 is NaN",
    "the right-hand side is not finite at t = 5.550000000000006: component 0 is inf",
    "the right-hand side is not finite at t = 5.550000000000006: component 0 is -inf",
    "the right-hand side is not finite at t = 5.550000000000006: component 0 is NaN",
    "the right-hand side is not finite at t = 0.3000000000000001: component 1 is NaN",
    "the right-hand side is not finite at t = 0.3000000000000001: component 1 is inf",
    "the right-hand side is not finite at t = 0.3000000000000001: component 1 is -inf",
    "the right-hand side is not finite at t = 0.3000000000000001: component 1 is NaN",
    "the right-hand side is not finite at t = 1.7000000000000057: component 1 is NaN",
    "the right-hand side is not finite at t = 1.7000000000000057: component 1 is inf",
    "the right-hand side is not finite at t = 1.7000000000000057: component 1 is -inf",
    "the right-hand side is not finite at t = 1.7000000000000057: component 1 is NaN",
    "the right-hand side is not finite at t = 2.0000000000000004: component 1 is NaN",
    "the right-hand side is not finite at t = 2.0000000000000004: component 1 is inf",
    "the right-hand side is not finite at t = 2.0000000000000004: component 1 is -inf",
    "the right-hand side is not finite at t = 2.0000000000000004: component 1 is NaN",
    "the right-hand side is not finite at t = 5.550000000000006: component 1 is NaN",
    "the right-hand side is not finite at t = 5.550000000000006: component 1 is inf",
    "the right-hand side is not finite at t = 5.550000000000006: component 1 is -inf",
    "the right-hand side is not finite at t = 5.550000000000006: component 1 is NaN",
];

#[test]
fn a_non_finite_stage_is_reported_as_before() {
    let cases = cases();
    assert_eq!(cases.len(), RECORDED.len());
    for ((method, component, t_bad, bad), recorded) in cases.into_iter().zip(RECORDED) {
        let error = failure(method, component, t_bad, bad);
        let SolveError::NonFiniteRhs { t, component: reported, value } = error else {
            panic!("{method} {bad:?} past {t_bad}: {error}")
        };
        assert_eq!(reported, component, "{method} {bad:?} past {t_bad}");
        assert!(t > t_bad && t - t_bad < 1e-13, "{method} {bad:?} past {t_bad}: at t = {t}");
        match bad {
            Bad::Value(v) if v.is_nan() => assert!(value.is_nan()),
            Bad::Value(v) => assert_eq!(value, v),
            Bad::Unwritten => assert!(value.is_nan()),
        }
        assert_eq!(error.to_string(), recorded, "{method} {bad:?} past {t_bad}");
    }
}

/// Prints the current messages in `RECORDED`'s form: `cargo test -p motus-ode --test
/// non_finite_stages -- --ignored --nocapture print`.
#[test]
#[ignore = "prints the values to record"]
fn print_current_messages() {
    for (method, component, t_bad, bad) in cases() {
        println!("    {:?},", failure(method, component, t_bad, bad).to_string());
    }
}
