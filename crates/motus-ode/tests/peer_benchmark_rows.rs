//! The rows of the four problems of the peers bench (benches/peers.rs: oscillator, spherical
//! pendulum, Foucault's pendulum, the 16-particle chain) at its settings (DOP853 and DOPRI5,
//! rtol 1e-10, atol 1e-12, a grid of 200 intervals and a row per step) are bit for bit the ones
//! recorded before the dense output's preparation was reworked (issue 16, item 3), with the same
//! counts: a 64-bit FNV-1a hash of the bits of every `t` and `y`, in row order.
//!
//! The recorded values are checked against an oracle that does not share the step sequence: the
//! oscillator `y'' = -4 y` from `(1, 0)` has `y = cos 2t`; the other three are compared, row by
//! row, with a DOPRI5 solve at rtol 1e-13 on the same grid (a different method and step
//! sequence; the chain only up to t = 2, past which its rows are too sensitive), and the
//! energies of the spherical pendulum and of the chain are conserved.

use motus_ode::{FnSystem, Method, Options, Output, Solution, solve};

#[path = "common/peer_problems.rs"]
mod peer_problems;
use peer_problems::*;

const RTOL: f64 = 1e-10;
const ATOL: f64 = 1e-12;
const T_END: f64 = 10.0;
const INTERVALS: f64 = 200.0;

fn fingerprint(solution: &Solution) -> u64 {
    peer_problems::fingerprint(&solution.t, &solution.y, solution.dim)
}

/// The right-hand side of a problem.
type Rhs = Box<dyn Fn(f64, &[f64], &mut [f64])>;

/// A problem: its name, right-hand side and initial state.
type Problem = (&'static str, Rhs, Vec<f64>);

fn problems() -> [Problem; 4] {
    let chain_y0: [f64; 6 * CHAIN_PARTICLES] = chain_y0();
    [
        ("oscillator", Box::new(oscillator()), OSCILLATOR_Y0.to_vec()),
        ("spherical", Box::new(spherical()), SPHERICAL_Y0.to_vec()),
        ("foucault", Box::new(foucault()), FOUCAULT_Y0.to_vec()),
        ("chain", Box::new(chain::<CHAIN_PARTICLES>()), chain_y0.to_vec()),
    ]
}

fn run(rhs: &Rhs, y0: &[f64], method: Method, grid: bool, rtol: f64) -> Solution {
    let output = if grid { Output::Grid(T_END / INTERVALS) } else { Output::Steps };
    let options =
        Options { method, rtol, atol: ATOL, output, max_steps: 1_000_000, ..Options::new(0.0, T_END) };
    solve(&FnSystem::new(y0.len(), rhs), y0, &options, &[]).expect("solves")
}

/// `(problem, method, grid, rows, accepted, rejected, evaluations, fingerprint)`, recorded with
/// the stepper of commit 626bfdd (before the dense output's preparation was reworked).
type Recorded = (&'static str, Method, bool, usize, usize, usize, usize, u64);

const RECORDED: [Recorded; 16] = [
    ("oscillator", Method::Dop853, true, 201, 65, 0, 968, 0x81446822e8cb3950),
    ("oscillator", Method::Dop853, false, 66, 65, 0, 782, 0x60681ea14a9d8f0b),
    ("oscillator", Method::Dopri5, true, 201, 634, 12, 3878, 0x808bb2c2f59a0ec9),
    ("oscillator", Method::Dopri5, false, 635, 634, 12, 3878, 0xa5d48d93dab4902e),
    ("spherical", Method::Dop853, true, 201, 222, 49, 3694, 0x0f67160b640275dd),
    ("spherical", Method::Dop853, false, 223, 222, 49, 3205, 0x84c430724e0d0d3e),
    ("spherical", Method::Dopri5, true, 201, 1211, 13, 7346, 0x1755bf73b66304b9),
    ("spherical", Method::Dopri5, false, 1212, 1211, 13, 7346, 0xcfb867436df3fd9f),
    ("foucault", Method::Dop853, true, 201, 190, 54, 3038, 0xa91c56f4f35d0625),
    ("foucault", Method::Dop853, false, 191, 190, 54, 2876, 0xf0b429d805d964e2),
    ("foucault", Method::Dopri5, true, 201, 820, 0, 4922, 0x4bd04dd364fc45ac),
    ("foucault", Method::Dopri5, false, 821, 820, 0, 4922, 0x48c5a9c4ba1eb8d7),
    ("chain", Method::Dop853, true, 201, 1527, 275, 21948, 0xd1c4767f7687ccbc),
    ("chain", Method::Dop853, false, 1528, 1527, 275, 21351, 0xbbe7529140883714),
    ("chain", Method::Dopri5, true, 201, 9824, 247, 60428, 0x85072c6e18a43938),
    ("chain", Method::Dopri5, false, 9825, 9824, 247, 60428, 0x2d4bf4d72583d24c),
];

fn current() -> Vec<Recorded> {
    let mut out = Vec::new();
    for (name, rhs, y0) in problems() {
        for method in [Method::Dop853, Method::Dopri5] {
            for grid in [true, false] {
                let s = run(&rhs, &y0, method, grid, RTOL);
                let rejected = s.stats.rejected.expect("explicit methods count rejections");
                out.push((
                    name,
                    method,
                    grid,
                    s.len(),
                    s.stats.accepted,
                    rejected,
                    s.stats.rhs_evaluations,
                    fingerprint(&s),
                ));
            }
        }
    }
    out
}

#[test]
fn rows_and_counts_are_the_recorded_ones() {
    let now = current();
    assert_eq!(now.len(), RECORDED.len());
    for (now, recorded) in now.iter().zip(&RECORDED) {
        assert_eq!(now, recorded, "{} {:?} grid={}", recorded.0, recorded.1, recorded.2);
    }
}

/// The recorded rows are right: the oscillator against `cos 2t`, the others against a DOPRI5
/// solve at rtol 1e-13 on the same grid, the spherical pendulum's energy conserved.
#[test]
fn recorded_rows_agree_with_independent_solves() {
    let mut compared = 0;
    for (name, rhs, y0) in problems() {
        let reference = run(&rhs, &y0, Method::Dopri5, true, 1e-13);
        for method in [Method::Dop853, Method::Dopri5] {
            let s = run(&rhs, &y0, method, true, RTOL);
            assert_eq!(s.t, reference.t, "{name} {method}: the grid");
            for (k, &t) in s.t.iter().enumerate() {
                let row = &s.y[k * s.dim..(k + 1) * s.dim];
                let expected = &reference.y[k * s.dim..(k + 1) * s.dim];
                // The chain is too sensitive for a row-by-row comparison over the whole interval
                // (differences of 1e-9 grow to 1e-5 by t = 9); its energy is conserved instead.
                let compare_rows = name != "chain" || t <= 2.0;
                for (m, (a, b)) in row.iter().zip(expected).enumerate().filter(|_| compare_rows) {
                    assert!(
                        (a - b).abs() < 1e-5 * (1.0 + b.abs()),
                        "{name} {method}: y[{m}] at t = {t}: {a} against {b}"
                    );
                }
                if name == "oscillator" {
                    assert!((row[0] - (2.0 * t).cos()).abs() < 1e-8, "{method} at t = {t}");
                    assert!((row[1] + 2.0 * (2.0 * t).sin()).abs() < 1e-8, "{method} at t = {t}");
                }
                if name == "spherical" {
                    let drift = spherical_energy(row) - spherical_energy(&y0);
                    assert!(drift.abs() < 1e-7, "{method}: energy drift {drift} at t = {t}");
                }
                if name == "chain" {
                    let (e, e0) = (chain_energy(row), chain_energy(&y0));
                    assert!(
                        (e - e0).abs() < 1e-6 * e0.abs(),
                        "{method}: chain energy {e} against {e0} at t = {t}"
                    );
                }
                compared += 1;
            }
        }
    }
    assert_eq!(compared, 4 * 2 * 201);
}

/// Prints the current values in `RECORDED`'s form: `cargo test -p motus-ode --test
/// peer_benchmark_rows -- --ignored --nocapture print`.
#[test]
#[ignore = "prints the values to record"]
fn print_current_records() {
    for (name, method, grid, rows, accepted, rejected, evaluations, fingerprint) in current() {
        println!(
            "    ({name:?}, Method::{method:?}, {grid}, {rows}, {accepted}, {rejected}, {evaluations}, {fingerprint:#018x}),"
        );
    }
}
