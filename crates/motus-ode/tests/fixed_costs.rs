//! The solver's fixed costs were cut (issue 16, item 3) without changing what it computes: the
//! evaluation counts, step counts and every bit of the rows of DOP853 and DOPRI5 on a few
//! problems are the ones recorded before the change (a 64-bit FNV-1a hash of the bits of every
//! `t` and `y`, in row order). A change to the stepper that moves any output bit or any count
//! fails here; a deliberate change of the method must record new values and say why.
//!
//! The problems have closed forms, checked too, so that the recorded values are not recorded
//! wrong answers.

use motus_ode::{Event, FnSystem, Method, Options, Output, Solution, solve};

#[path = "common/peer_problems.rs"]
mod peer_problems;

/// FNV-1a over the bits of every time and state, row by row.
fn fingerprint(solution: &Solution) -> u64 {
    peer_problems::fingerprint(&solution.t, &solution.y, solution.dim)
}

/// What is recorded of a solve: rows, accepted and rejected steps, evaluations, fingerprint.
#[derive(Debug, PartialEq, Eq)]
struct Record {
    rows: usize,
    accepted: usize,
    rejected: usize,
    rhs_evaluations: usize,
    fingerprint: u64,
}

fn record(solution: &Solution) -> Record {
    Record {
        rows: solution.len(),
        accepted: solution.stats.accepted,
        rejected: solution.stats.rejected.expect("explicit methods count rejections"),
        rhs_evaluations: solution.stats.rhs_evaluations,
        fingerprint: fingerprint(solution),
    }
}

/// A problem with a closed-form check: the right-hand side, the initial state, the end time, a
/// stop condition, and the check of every row (or of the stop) against the closed form.
struct Problem {
    name: &'static str,
    rhs: fn(f64, &[f64], &mut [f64]),
    y0: &'static [f64],
    t_end: f64,
    /// The stop condition `y[0] < 0`, if the problem has one.
    stops_below_zero: bool,
    check: fn(&Solution, Method),
}

const G: f64 = 9.81;

/// The spherical pendulum's energy `theta'^2 + sin^2(theta) phi'^2 - 2 (g/l) cos(theta)` (halved,
/// per unit m l^2), g/l = 9.81.
fn pendulum_energy(y: &[f64]) -> f64 {
    y[1] * y[1] + y[0].sin().powi(2) * y[3] * y[3] - 2.0 * G * y[0].cos()
}

const PROBLEMS: [Problem; 4] = [
    // `x'' = -x` from `(1, 0)`: `x = cos t`.
    Problem {
        name: "oscillator",
        rhs: |_t, y, dy| {
            dy[0] = y[1];
            dy[1] = -y[0];
        },
        y0: &[1.0, 0.0],
        t_end: 10.0,
        stops_below_zero: false,
        check: |solution, method| {
            for (k, &t) in solution.t.iter().enumerate() {
                assert!((solution.y[2 * k] - t.cos()).abs() < 1e-8, "{method} at t = {t}");
            }
        },
    },
    // The spherical pendulum (6.5), theta'' = sin(theta) cos(theta) phi'^2 - (g/l) sin(theta),
    // phi'' = -2 phi' theta' cos(theta) / sin(theta), with g/l = 9.81: the energy is conserved.
    Problem {
        name: "spherical pendulum",
        rhs: |_t, y, dy| {
            let (theta, theta_dot, phi_dot) = (y[0], y[1], y[3]);
            let (s, c) = theta.sin_cos();
            dy[0] = theta_dot;
            dy[1] = s * c * phi_dot * phi_dot - G * s;
            dy[2] = phi_dot;
            dy[3] = -2.0 * phi_dot * theta_dot * c / s;
        },
        y0: &[1.0, 0.0, 0.0, 2.0],
        t_end: 5.0,
        stops_below_zero: false,
        check: |solution, method| {
            let e0 = pendulum_energy(&[1.0, 0.0, 0.0, 2.0]);
            for k in 0..solution.len() {
                let e = pendulum_energy(solution.row(k));
                assert!((e - e0).abs() < 1e-6, "{method}: energy {e} at row {k}");
            }
        },
    },
    // A projectile `y'' = -g` from height 0 at 10 m/s, stopped when `y < 0`: at `t = 20 / g`.
    Problem {
        name: "projectile",
        rhs: |_t, y, dy| {
            dy[0] = y[1];
            dy[1] = -G;
        },
        y0: &[0.0, 10.0],
        t_end: 10.0,
        stops_below_zero: true,
        check: |solution, method| {
            let stop = solution.stop.as_ref().expect("it lands");
            assert!((stop.t - 20.0 / G).abs() < 1e-12, "{method}: lands at {}", stop.t);
        },
    },
    // A nine-state system (beyond the specialised sizes): three uncoupled oscillators
    // `x_i'' = -i^2 x_i`, with a time-dependent forcing on the third state pair, `x = cos(i t)`
    // for the first two.
    Problem {
        name: "nine states",
        rhs: |t, y, dy| {
            for i in 0..3 {
                let w = (i + 1) as f64;
                dy[3 * i] = y[3 * i + 1];
                dy[3 * i + 1] = -w * w * y[3 * i];
                dy[3 * i + 2] = if i == 2 { t.sin() } else { 0.0 };
            }
        },
        y0: &[1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0],
        t_end: 3.0,
        stops_below_zero: false,
        check: |solution, method| {
            for (k, &t) in solution.t.iter().enumerate() {
                let y = solution.row(k);
                assert!((y[0] - t.cos()).abs() < 1e-8, "{method} at t = {t}");
                assert!((y[3] - (2.0 * t).cos()).abs() < 1e-8, "{method} at t = {t}");
                assert!((y[8] - (1.0 - t.cos())).abs() < 1e-8, "{method} at t = {t}");
            }
        },
    },
];

/// Solves `problem` and checks it against its closed form.
fn solve_checked(problem: &Problem, method: Method, output: Output) -> Solution {
    let system = FnSystem::new(problem.y0.len(), problem.rhs);
    let options = Options { method, output, ..Options::new(0.0, problem.t_end) };
    let events: Vec<Event> =
        if problem.stops_below_zero { vec![Event::falling("y < 0", |_t, y| y[0])] } else { Vec::new() };
    let solution = solve(&system, problem.y0, &options, &events)
        .unwrap_or_else(|e| panic!("{} ({method}): {e}", problem.name));
    (problem.check)(&solution, method);
    solution
}

fn outputs() -> [(&'static str, Output); 2] {
    [("steps", Output::Steps), ("grid", Output::Grid(0.05))]
}

/// Recorded before the fixed costs were cut (commit 114a944's stepper), on this machine's libm
/// (the pendulum and the forcing call `sin` and `cos`).
const RECORDED: [(&str, Method, &str, Record); 16] = [
    (
        "oscillator",
        Method::Dop853,
        "steps",
        Record { rows: 34, accepted: 33, rejected: 0, rhs_evaluations: 398, fingerprint: 0x92fbe3b83a645d4c },
    ),
    (
        "oscillator",
        Method::Dop853,
        "grid",
        Record {
            rows: 201,
            accepted: 33,
            rejected: 0,
            rhs_evaluations: 494,
            fingerprint: 0x889bc9ac5d09e2d4,
        },
    ),
    (
        "oscillator",
        Method::Dopri5,
        "steps",
        Record {
            rows: 319,
            accepted: 318,
            rejected: 4,
            rhs_evaluations: 1934,
            fingerprint: 0xf1ef8e0674286498,
        },
    ),
    (
        "oscillator",
        Method::Dopri5,
        "grid",
        Record {
            rows: 201,
            accepted: 318,
            rejected: 4,
            rhs_evaluations: 1934,
            fingerprint: 0x6e1d3acb9ffe50bd,
        },
    ),
    (
        "spherical pendulum",
        Method::Dop853,
        "steps",
        Record {
            rows: 141,
            accepted: 140,
            rejected: 31,
            rhs_evaluations: 2023,
            fingerprint: 0xaa7a9ee8bd0dce13,
        },
    ),
    (
        "spherical pendulum",
        Method::Dop853,
        "grid",
        Record {
            rows: 101,
            accepted: 140,
            rejected: 31,
            rhs_evaluations: 2284,
            fingerprint: 0xd8125daa67c4718c,
        },
    ),
    (
        "spherical pendulum",
        Method::Dopri5,
        "steps",
        Record {
            rows: 811,
            accepted: 810,
            rejected: 10,
            rhs_evaluations: 4922,
            fingerprint: 0xd97194f8499ef15f,
        },
    ),
    (
        "spherical pendulum",
        Method::Dopri5,
        "grid",
        Record {
            rows: 101,
            accepted: 810,
            rejected: 10,
            rhs_evaluations: 4922,
            fingerprint: 0xb62c7c186f637200,
        },
    ),
    (
        "projectile",
        Method::Dop853,
        "steps",
        Record { rows: 7, accepted: 6, rejected: 0, rhs_evaluations: 92, fingerprint: 0x3b99f7a7e292f3b9 },
    ),
    (
        "projectile",
        Method::Dop853,
        "grid",
        Record { rows: 42, accepted: 6, rejected: 0, rhs_evaluations: 92, fingerprint: 0x119f003d3cfdd344 },
    ),
    (
        "projectile",
        Method::Dopri5,
        "steps",
        Record { rows: 6, accepted: 5, rejected: 0, rhs_evaluations: 32, fingerprint: 0x3bf4928a036aafc0 },
    ),
    (
        "projectile",
        Method::Dopri5,
        "grid",
        Record { rows: 42, accepted: 5, rejected: 0, rhs_evaluations: 32, fingerprint: 0xf18543e23c540fc1 },
    ),
    (
        "nine states",
        Method::Dop853,
        "steps",
        Record { rows: 29, accepted: 28, rejected: 0, rhs_evaluations: 338, fingerprint: 0x81a225c810e3cfa2 },
    ),
    (
        "nine states",
        Method::Dop853,
        "grid",
        Record { rows: 61, accepted: 28, rejected: 0, rhs_evaluations: 413, fingerprint: 0x252900ccc938e35b },
    ),
    (
        "nine states",
        Method::Dopri5,
        "steps",
        Record {
            rows: 249,
            accepted: 248,
            rejected: 6,
            rhs_evaluations: 1526,
            fingerprint: 0x710d3ff52b58c63b,
        },
    ),
    (
        "nine states",
        Method::Dopri5,
        "grid",
        Record {
            rows: 61,
            accepted: 248,
            rejected: 6,
            rhs_evaluations: 1526,
            fingerprint: 0x099184ce018381c7,
        },
    ),
];

/// Every problem, method and output gives the recorded counts and bits.
#[test]
fn counts_and_bits_are_the_recorded_ones() {
    let mut compared = 0;
    for problem in &PROBLEMS {
        let name = problem.name;
        for method in [Method::Dop853, Method::Dopri5] {
            for (out_name, output) in outputs() {
                let expected = RECORDED
                    .iter()
                    .find(|(n, m, o, _)| *n == name && *m == method && *o == out_name)
                    .map(|(.., r)| r)
                    .unwrap_or_else(|| panic!("no record for {name}, {method}, {out_name}"));
                let solution = solve_checked(problem, method, output);
                assert_eq!(&record(&solution), expected, "{name}, {method}, {out_name}");
                compared += 1;
            }
        }
    }
    assert_eq!(compared, RECORDED.len());
}

/// Prints the current records in the form of `RECORDED` (run with `--nocapture` to re-record).
#[test]
fn print_current_records() {
    for problem in &PROBLEMS {
        let name = problem.name;
        for method in [Method::Dop853, Method::Dopri5] {
            for (out_name, output) in outputs() {
                let r = record(&solve_checked(problem, method, output));
                println!(
                    "    ({name:?}, Method::{method:?}, {out_name:?}, Record {{ rows: {}, accepted: {}, rejected: {}, rhs_evaluations: {}, fingerprint: {:#018x} }}),",
                    r.rows, r.accepted, r.rejected, r.rhs_evaluations, r.fingerprint
                );
            }
        }
    }
}
