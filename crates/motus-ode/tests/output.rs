//! Rows: the uniform grid, the exact final time, and determinism.

mod common;

use common::{decay, oscillator};
use motus_ode::{Event, Method, Options, Output, Solution, solve};

#[test]
fn steps_end_exactly_at_t_end() {
    for t_end in [10.0, 0.3, 1e-3, 7.123456789] {
        for method in Method::ALL {
            let model = oscillator();
            let solution = model.solve(&Options { method, ..Options::new(0.0, t_end) });
            assert_eq!(solution.t[0], 0.0);
            assert_eq!(solution.last().0, t_end, "{method}");
            assert!(solution.t.windows(2).all(|w| w[0] < w[1]));
            assert_eq!(solution.y.len(), solution.len() * 2);
        }
    }
}

#[test]
fn a_grid_has_t0_uniform_points_and_exactly_t_end() {
    let model = decay();
    let check = |t0: f64, t_end: f64, dt: f64, expected_rows: usize| {
        for method in Method::ALL {
            let options = Options { method, output: Output::Grid(dt), ..model.options(method, 1e-10, 1e-12) };
            let options = Options { t0, t_end, ..options };
            let solution = model.solve(&options);
            assert_eq!(solution.len(), expected_rows, "{method} on [{t0}, {t_end}] by {dt}");
            assert_eq!(solution.t[0], t0);
            assert_eq!(solution.last().0, t_end);
            for (k, &t) in solution.t[..expected_rows - 1].iter().enumerate() {
                assert_eq!(t, t0 + k as f64 * dt);
            }
        }
    };
    check(0.0, 5.0, 0.1, 51); // 5 / 0.1 = 50 intervals, ending on a full one
    check(0.0, 1.0, 0.3, 5); // 0, 0.3, 0.6, 0.9, then 1
    check(0.0, 0.05, 0.1, 2); // dt larger than the interval: t0 and t_end
    check(2.5, 3.5, 0.25, 5);
}

/// Grid rows agree with the step rows: both are within the tolerance of the closed form,
/// and a grid point that falls on a step end (t_end) has the step's state to the bit.
#[test]
fn grid_rows_match_step_rows() {
    let model = oscillator();
    for method in Method::ALL {
        let options = model.options(method, 1e-8, 1e-10);
        let steps = model.solve(&options);
        let grid = model.solve(&Options { output: Output::Grid(0.1), ..options });
        let bound = if method.is_implicit() { 1e-5 } else { 1e-7 };
        assert!(model.max_error(&steps) <= bound && model.max_error(&grid) <= bound, "{method}");
        assert_eq!(steps.last(), grid.last(), "{method}");
    }
}

fn bits(solution: &Solution) -> Vec<u64> {
    solution.t.iter().chain(&solution.y).map(|v| v.to_bits()).collect()
}

#[test]
fn solving_twice_gives_identical_bits() {
    let model = oscillator();
    for method in Method::ALL {
        for output in [Output::Steps, Output::Grid(0.05)] {
            let options = Options { output, ..model.options(method, 1e-9, 1e-12) };
            let run = || {
                let events = [Event::falling("x < -0.9", |_t, y: &[f64]| y[0] + 0.9)];
                solve(&*model.system, &model.y0, &options, &events).unwrap()
            };
            let (first, second) = (run(), run());
            assert_eq!(bits(&first), bits(&second), "{method} {output:?}");
            assert_eq!(first.stop, second.stop);
            assert_eq!(first.stats, second.stats);
        }
    }
}
