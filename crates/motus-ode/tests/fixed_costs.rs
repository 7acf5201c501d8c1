//! The solver's fixed costs were cut (issue 16, item 3) without changing what it computes: the
//! evaluation counts, step counts and every bit of the rows of DOP853 and DOPRI5 on a few
//! problems are the ones recorded before the change (a 64-bit FNV-1a hash of the bits of every
//! `t` and `y`, in row order). A change to the stepper that moves any output bit or any count
//! fails here; a deliberate change of the method must record new values and say why.
//!
//! The problems have closed forms, checked too, so that the recorded values are not recorded
//! wrong answers.

use motus_ode::{Event, FnSystem, Method, Options, Output, Solution, solve};

/// FNV-1a over the bits of every time and state, row by row.
fn fingerprint(solution: &Solution) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for (k, t) in solution.t.iter().enumerate() {
        let row = &solution.y[k * solution.dim..(k + 1) * solution.dim];
        for v in std::iter::once(t).chain(row) {
            for byte in v.to_bits().to_le_bytes() {
                hash ^= u64::from(byte);
                hash = hash.wrapping_mul(0x0100_0000_01b3);
            }
        }
    }
    hash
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

/// `x'' = -x` from `(1, 0)`: `x = cos t`.
fn oscillator(method: Method, output: Output) -> Solution {
    let system = FnSystem::new(2, |_t, y: &[f64], dy: &mut [f64]| {
        dy[0] = y[1];
        dy[1] = -y[0];
    });
    let options = Options { method, output, ..Options::new(0.0, 10.0) };
    let solution = solve(&system, &[1.0, 0.0], &options, &[]).expect("the oscillator solves");
    for (k, &t) in solution.t.iter().enumerate() {
        assert!((solution.y[2 * k] - t.cos()).abs() < 1e-8, "{method} at t = {t}");
    }
    solution
}

/// The spherical pendulum (6.5), theta'' = sin(theta) cos(theta) phi'^2 - (g/l) sin(theta),
/// phi'' = -2 phi' theta' cos(theta) / sin(theta), with g/l = 9.81: the energy
/// `theta'^2 + sin^2(theta) phi'^2 - 2 (g/l) cos(theta)` (halved, per unit m l^2) is conserved.
fn spherical_pendulum(method: Method, output: Output) -> Solution {
    let g_over_l = 9.81;
    let system = FnSystem::new(4, move |_t, y: &[f64], dy: &mut [f64]| {
        let (theta, theta_dot, phi_dot) = (y[0], y[1], y[3]);
        let (s, c) = theta.sin_cos();
        dy[0] = theta_dot;
        dy[1] = s * c * phi_dot * phi_dot - g_over_l * s;
        dy[2] = phi_dot;
        dy[3] = -2.0 * phi_dot * theta_dot * c / s;
    });
    let energy = |y: &[f64]| y[1] * y[1] + y[0].sin().powi(2) * y[3] * y[3] - 2.0 * g_over_l * y[0].cos();
    let y0 = [1.0, 0.0, 0.0, 2.0];
    let options = Options { method, output, ..Options::new(0.0, 5.0) };
    let solution = solve(&system, &y0, &options, &[]).expect("the pendulum solves");
    for k in 0..solution.len() {
        let e = energy(&solution.y[4 * k..4 * k + 4]);
        assert!((e - energy(&y0)).abs() < 1e-6, "{method}: energy {e} at row {k}");
    }
    solution
}

/// A projectile `y'' = -g` from height 0 at 10 m/s, stopped when `y < 0`: at `t = 20 / g`.
fn projectile(method: Method, output: Output) -> Solution {
    let g = 9.81;
    let system = FnSystem::new(2, move |_t, y: &[f64], dy: &mut [f64]| {
        dy[0] = y[1];
        dy[1] = -g;
    });
    let ground = Event::falling("y < 0", |_t, y| y[0]);
    let options = Options { method, output, ..Options::new(0.0, 10.0) };
    let solution = solve(&system, &[0.0, 10.0], &options, &[ground]).expect("the projectile solves");
    let stop = solution.stop.as_ref().expect("it lands");
    assert!((stop.t - 20.0 / g).abs() < 1e-12, "{method}: lands at {}", stop.t);
    solution
}

/// A nine-state system (beyond the specialised sizes): three uncoupled oscillators
/// `x_i'' = -i^2 x_i`, with a time-dependent forcing on the third state pair, `x = cos(i t)` for
/// the first two.
fn nine_states(method: Method, output: Output) -> Solution {
    let system = FnSystem::new(9, |t, y: &[f64], dy: &mut [f64]| {
        for i in 0..3 {
            let w = (i + 1) as f64;
            dy[3 * i] = y[3 * i + 1];
            dy[3 * i + 1] = -w * w * y[3 * i];
            dy[3 * i + 2] = if i == 2 { t.sin() } else { 0.0 };
        }
    });
    let y0 = [1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0];
    let options = Options { method, output, ..Options::new(0.0, 3.0) };
    let solution = solve(&system, &y0, &options, &[]).expect("the oscillators solve");
    for (k, &t) in solution.t.iter().enumerate() {
        assert!((solution.y[9 * k] - t.cos()).abs() < 1e-8);
        assert!((solution.y[9 * k + 3] - (2.0 * t).cos()).abs() < 1e-8);
        assert!((solution.y[9 * k + 8] - (1.0 - t.cos())).abs() < 1e-8);
    }
    solution
}

type Problem = fn(Method, Output) -> Solution;

const PROBLEMS: [(&str, Problem); 4] = [
    ("oscillator", oscillator),
    ("spherical pendulum", spherical_pendulum),
    ("projectile", projectile),
    ("nine states", nine_states),
];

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
    for (name, problem) in PROBLEMS {
        for method in [Method::Dop853, Method::Dopri5] {
            for (out_name, output) in outputs() {
                let expected = RECORDED
                    .iter()
                    .find(|(n, m, o, _)| *n == name && *m == method && *o == out_name)
                    .map(|(.., r)| r)
                    .unwrap_or_else(|| panic!("no record for {name}, {method}, {out_name}"));
                assert_eq!(&record(&problem(method, output)), expected, "{name}, {method}, {out_name}");
                compared += 1;
            }
        }
    }
    assert_eq!(compared, RECORDED.len());
}

/// Prints the current records in the form of `RECORDED` (run with `--nocapture` to re-record).
#[test]
fn print_current_records() {
    for (name, problem) in PROBLEMS {
        for method in [Method::Dop853, Method::Dopri5] {
            for (out_name, output) in outputs() {
                let r = record(&problem(method, output));
                println!(
                    "    ({name:?}, Method::{method:?}, {out_name:?}, Record {{ rows: {}, accepted: {}, rejected: {}, rhs_evaluations: {}, fingerprint: {:#018x} }}),",
                    r.rows, r.accepted, r.rejected, r.rhs_evaluations, r.fingerprint
                );
            }
        }
    }
}
