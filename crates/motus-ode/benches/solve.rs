//! The harmonic oscillator `y'' = -4 y` on [0, 10] at rtol = 1e-10, atol = 1e-12 with each
//! method, next to a hand-written fixed-step RK4 of comparable accuracy as the baseline.
//!
//! `cargo bench -p motus-ode --bench solve`

use divan::black_box;
use motus_ode::{Event, FnSystem, Method, Options, Output, solve};

fn main() {
    // The baseline must be as accurate as the adaptive methods (DOP853: 1.4e-10).
    let error = (rk4(RK4_STEPS)[0] - (2.0 * T_END).cos()).abs();
    assert!(error < 1e-9, "RK4 error {error:e}");
    divan::main();
}

const T_END: f64 = 10.0;
/// RK4 steps for a final error of 9.5e-11 (h = 2.5e-3), DOP853 has 1.4e-10.
const RK4_STEPS: usize = 4000;

fn rhs(_t: f64, y: &[f64], dy: &mut [f64]) {
    dy[0] = y[1];
    dy[1] = -4.0 * y[0];
}

fn options(method: Method) -> Options {
    Options { method, rtol: 1e-10, atol: 1e-12, ..Options::new(0.0, T_END) }
}

/// Output at every step.
#[divan::bench(args = Method::ALL)]
fn steps(method: Method) -> f64 {
    let system = FnSystem::new(2, rhs);
    let solution = solve(&system, black_box(&[1.0, 0.0]), &options(method), &[]).unwrap();
    solution.last().1[0]
}

/// A grid of 0.01 (1001 rows) from the dense output, and an event watched on every step
/// (it never fires).
#[divan::bench(args = Method::ALL)]
fn grid_and_event(method: Method) -> f64 {
    let system = FnSystem::new(2, rhs);
    let options = Options { output: Output::Grid(0.01), ..options(method) };
    let events = [Event::rising("y > 2", |_t, y| y[0] - 2.0)];
    let solution = solve(&system, black_box(&[1.0, 0.0]), &options, &events).unwrap();
    solution.last().1[0]
}

/// Classical RK4 with `n` fixed steps, no allocation in the loop.
fn rk4(n: usize) -> [f64; 2] {
    let h = T_END / n as f64;
    let mut y = [1.0, 0.0];
    let (mut k1, mut k2, mut k3, mut k4, mut tmp) = ([0.0; 2], [0.0; 2], [0.0; 2], [0.0; 2], [0.0; 2]);
    for i in 0..n {
        let t = i as f64 * h;
        rhs(t, &y, &mut k1);
        for j in 0..2 {
            tmp[j] = y[j] + 0.5 * h * k1[j];
        }
        rhs(t + 0.5 * h, &tmp, &mut k2);
        for j in 0..2 {
            tmp[j] = y[j] + 0.5 * h * k2[j];
        }
        rhs(t + 0.5 * h, &tmp, &mut k3);
        for j in 0..2 {
            tmp[j] = y[j] + h * k3[j];
        }
        rhs(t + h, &tmp, &mut k4);
        for j in 0..2 {
            y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
    }
    y
}

/// The baseline: 4000 fixed RK4 steps (16 000 evaluations) for the same accuracy.
#[divan::bench]
fn rk4_fixed_step() -> f64 {
    rk4(black_box(RK4_STEPS))[0]
}
