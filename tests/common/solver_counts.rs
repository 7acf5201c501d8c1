//! The evaluation counts of DOP853 checked against their formula and against SciPy's, for
//! `solver_statistics` (tests/simulate.rs).

use motus::cli::simulate::{Settings, Trajectory};
use motus::model::Model;
use motus_ode::Method;

/// SciPy's counts, written by benches/baselines/scipy_solver_counts.py (relative to the package
/// root, the tests' working directory).
pub const SCIPY_COUNTS: &str = "tests/data/oracles/scipy_dop853_counts.json";

/// SciPy's DOP853 on one case of `solver_statistics` (tests/simulate.rs), as recorded by
/// benches/baselines/scipy_solver_counts.py (its docstring says how each figure is counted).
pub struct ScipyCounts {
    pub label: String,
    pub accepted: usize,
    pub rejected: usize,
    /// `solve_ivp`'s `nfev` with the same output grid and stop condition.
    pub nfev_solve_ivp: usize,
}

/// The records, in the order of the cases; `rtol` must be the one they were recorded at.
pub fn scipy_counts(rtol: f64) -> Vec<ScipyCounts> {
    let path = SCIPY_COUNTS;
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let v: serde_json::Value = serde_json::from_str(&text).expect("json");
    assert_eq!(v["rtol"].as_f64(), Some(rtol), "{path}: recorded at another rtol");
    let count = |c: &serde_json::Value, key: &str| {
        c[key].as_u64().unwrap_or_else(|| panic!("{path}: {key}")) as usize
    };
    v["cases"]
        .as_array()
        .expect("cases")
        .iter()
        .map(|c| ScipyCounts {
            label: c["label"].as_str().expect("label").to_owned(),
            accepted: count(c, "accepted"),
            rejected: count(c, "rejected"),
            nfev_solve_ivp: count(c, "nfev_solve_ivp"),
        })
        .collect()
}

/// The evaluation count of crates/motus-ode/src/explicit.rs for DOP853 (12 stages, 3 extra for
/// the dense output), and SciPy's step counts.
///
/// motus: `f(t0, y0)` and the probe of `initial_step` (no `h0` is given), 11 stages per attempt
/// (`attempt`: stages 1..12), `f(t + h, y_new)` once per accepted step only (the error estimate
/// does not use it), and the 3 extra stages (`Dense::prepare`) once per accepted step that needs
/// the state strictly inside it: a grid time in `(t, t + h)` (the one at `t + h` is `y_new`), or
/// every step while a stop condition is watched (`Events::detect` samples 7 interior points).
/// So, with `a` accepted, `r` rejected and `d` dense steps: `rhs = 2 + 12 a + 11 r + 3 d`.
/// The same case run with output at the steps gives the step times, hence `d` on the grid, and
/// must take the same steps (output does not steer the step size).
///
/// SciPy (`scipy/integrate/_ivp/rk.py`, the same controller): `rk_step` costs 12 per attempt,
/// rejected or not, and `solve_ivp` adds 3 for every step with an output time in `(t, t + h]`.
/// The step sequences are the same, hence the counts, except where the error estimate of the
/// first steps is rounding noise (a first step below 1e-6 of the interval, from `atol` 1e-22):
/// SciPy sums the stages in NumPy's order, so one step more or less there (measured: damped
/// zeta = 0.1, 1, 1.25 take one step and zeta = 0.1 one rejection more than SciPy's).
///
/// `grid` is the case's run and `at_steps` the same case with `dt: None`.
pub fn dop853_count_invariants(
    label: &str,
    (model, settings): &(Model, Settings),
    grid: &Trajectory,
    at_steps: &Trajectory,
    scipy: &ScipyCounts,
) {
    assert_eq!(settings.method, Method::Dop853, "{label}");
    let st = grid.solution.stats;
    let rejected = st.rejected.expect("DOP853 counts its rejections");
    let watched = !model.stop_when.is_empty();

    assert_eq!(at_steps.settings.dt, None, "{label}: the run at the steps");
    let st_steps = at_steps.solution.stats;
    assert_eq!(
        (st_steps.accepted, st_steps.rejected),
        (st.accepted, st.rejected),
        "{label}: output steered the steps"
    );
    // one row per accepted step after t0 (the last one at the stop, if any)
    let steps: Vec<f64> = at_steps.rows.iter().map(|r| r[0]).collect();
    assert_eq!(steps.len(), st.accepted + 1, "{label}: rows at the steps");
    let base = 2 + 12 * st.accepted + 11 * rejected;
    let dense_if_watched = if watched { st.accepted } else { 0 };
    assert_eq!(st_steps.rhs_evaluations, base + 3 * dense_if_watched, "{label}: evaluations at the steps");

    let dense = if watched {
        st.accepted
    } else {
        let times: Vec<f64> = grid.rows.iter().map(|r| r[0]).collect();
        steps.windows(2).filter(|w| times.iter().any(|&t| w[0] < t && t < w[1])).count()
    };
    assert_eq!(
        st.rhs_evaluations,
        base + 3 * dense,
        "{label}: evaluations on the grid ({dense} dense steps)"
    );

    let noisy_start = steps[1] - steps[0] < 1e-6 * (settings.t_end - settings.t0);
    let slack = usize::from(noisy_start);
    assert!(
        st.accepted.abs_diff(scipy.accepted) <= slack && rejected.abs_diff(scipy.rejected) <= slack,
        "{label}: {} accepted and {rejected} rejected, SciPy {} and {} (first step {:e})",
        st.accepted,
        scipy.accepted,
        scipy.rejected,
        steps[1] - steps[0]
    );
    if (st.accepted, rejected) == (scipy.accepted, scipy.rejected) && !watched {
        // the same steps cost no more than SciPy's: 1 less per rejection, 3 less per step whose
        // output time is its end. Not so with a stop condition: motus samples every step inside
        // (a condition true only between two step ends is seen), SciPy only the step ends.
        assert!(
            st.rhs_evaluations <= scipy.nfev_solve_ivp,
            "{label}: {} evaluations, SciPy {}",
            st.rhs_evaluations,
            scipy.nfev_solve_ivp
        );
    }
}
