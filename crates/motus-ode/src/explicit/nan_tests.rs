//! The report of a non-finite derivative at each stage of an attempt, tested at its evaluation
//! or by the error norm (`Stepper::attempt`): the first non-finite evaluation in order, with its
//! time `t + c_j h` and component, whatever the stage, the value and the pair.

use super::stepper::{Dop853Tableau, Dopri5Tableau, Rhs, Stepper, Tableau};
use crate::FnSystem;
use crate::adapter::NonFinite;

const T: f64 = 0.5;
const H: f64 = 0.1;

/// The attempt `(T, H)` from `(1, 0)` of `x'' = -x` whose right-hand side gives `value` in
/// `component` at the evaluation `bad` of the attempt (0: stage 1), and the evaluations made.
fn attempt<P: Tableau>(bad: usize, component: usize, value: f64) -> (Result<f64, NonFinite>, usize) {
    let calls = std::cell::Cell::new(0);
    let rhs = |_t: f64, y: &[f64], dy: &mut [f64]| {
        dy[0] = y[1];
        dy[1] = -y[0];
        // the call before the attempt is f(T, y0), stage 0
        if calls.get() == bad + 1 {
            dy[component] = value;
        }
        calls.set(calls.get() + 1);
    };
    let system = FnSystem::new(2, rhs);
    let mut rhs = Rhs { system: &system, evaluations: 0 };
    let mut stepper = Stepper::<P, 2>::new(&[1.0, 0.0]);
    let y0 = stepper.y.clone();
    rhs.eval(T, &y0, stepper.stage_mut(0)).expect("finite at the start");
    let result = stepper.attempt(&mut rhs, T, H, (1e-10, 1e-12));
    (result, rhs.evaluations - 1)
}

/// Every stage `j` of an attempt of pair `P` with its time, in evaluation order (the last is
/// `f(t + h, y_new)` for DOPRI5), and the evaluations of a whole attempt.
fn stages<P: Tableau>() -> (Vec<f64>, usize) {
    let p = P::PAIR;
    let mut times: Vec<f64> = (1..p.stages).map(|j| T + p.c[j] * H).collect();
    if let crate::tableau::ErrorEstimate::Single { .. } = p.error {
        times.push(T + H);
    }
    let whole = times.len();
    (times, whole)
}

fn reports_the_stage<P: Tableau>(tested_at_evaluation: usize) {
    let (times, whole) = stages::<P>();
    let mut compared = 0;
    for (j, &tj) in times.iter().enumerate() {
        for component in 0..2 {
            for value in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let (result, evaluations) = attempt::<P>(j, component, value);
                let nf = result.expect_err("a non-finite derivative is reported");
                assert_eq!((nf.t, nf.component), (tj, component), "stage {}", j + 1);
                assert!(nf.value.is_nan() == value.is_nan() && (value.is_nan() || nf.value == value));
                // stages tested at their evaluation stop the attempt there
                let expected = if j < tested_at_evaluation { j + 1 } else { whole };
                assert_eq!(evaluations, expected, "stage {}", j + 1);
                compared += 1;
            }
        }
    }
    assert_eq!(compared, times.len() * 2 * 3);
}

#[test]
fn dop853_reports_the_first_non_finite_stage() {
    // stages 1 to 4 tested at their evaluation, 5 to 11 by the norm
    reports_the_stage::<Dop853Tableau>(4);
}

#[test]
fn dopri5_reports_the_first_non_finite_stage() {
    // stage 1 tested at its evaluation, 2 to 6 (and f(t + h, y_new)) by the norm
    reports_the_stage::<Dopri5Tableau>(1);
}
