//! motus-ode's explicit methods next to the other Rust DOP853s, in one run and on the same
//! hand-written right-hand sides (issue 16, "the solver's fixed costs"): motus-ode DOP853 and
//! DOPRI5, `ode_solvers` 0.6 DOP853 (a port of Hairer's code) and `differential-equations`
//! 0.7.0 DOP853 (array state), at rtol 1e-10, atol 1e-12, with output on a grid of 200
//! intervals and at the steps.
//!
//! `cargo bench -p motus-ode --bench peers` (`PEERS_ROUNDS=N` for N rounds, default 41).
//!
//! For instruction counts (`valgrind --tool=callgrind`, which the machine's load does not move),
//! `PEERS_REPEAT=PROBLEM/SOLVER/OUTPUT/COUNT` runs only `COUNT` solves of one solver on the
//! problem whose name starts with `PROBLEM`, without timing: `SOLVER` is one of `motus-dop853`,
//! `motus-dopri5`, `ode_solvers`, `diffeq`, or `rhs` (`COUNT` calls of the right-hand side
//! alone), `OUTPUT` is `grid` or `steps`; e.g. `PEERS_REPEAT=harmonic/motus-dop853/grid/200`.
//!
//! Every round times every solver once on a problem, one after the other (interleaved, so that
//! the machine's load falls on all of them alike); a sample is the mean of enough solves to
//! take about 0.3 ms. The table gives the fastest of the rounds (on a loaded machine the median
//! measures the load; the median of the grid solves is given too), the counts of one solve, and the
//! fixed costs derived from them with the right-hand side's own time per call (timed in the
//! same rounds): the solver's own time per step attempt, `(t_steps - evals * t_rhs) / attempts`
//! from the solve with a row per step, and per output row, `(t_grid - evals * t_rhs - attempts *
//! per_step) / rows` from the solve on the grid. The largest difference of a grid row from
//! motus-ode DOP853's row at the same time checks that the solvers solved the same problem.

use std::hint::black_box;
use std::time::Instant;

use differential_equations::prelude::{ExplicitRungeKutta, IVP, ODE};
use motus_ode::{FnSystem, Method, Options, Output, solve};
use ode_solvers::{Dop853, OutputType, SVector, System};

#[path = "../tests/common/peer_problems.rs"]
mod peer_problems;
use peer_problems::*;

const RTOL: f64 = 1e-10;
const ATOL: f64 = 1e-12;
const INTERVALS: usize = 200;
/// The time a sample takes, about: enough solves of a small problem to dwarf the clock's cost,
/// short enough that many samples escape the other processes of a loaded machine.
const SAMPLE_NS: f64 = 3e5;

/// What one solve gave: counts and the rows.
struct Outcome {
    accepted: usize,
    rejected: usize,
    evaluations: usize,
    t: Vec<f64>,
    y: Vec<Vec<f64>>,
}

impl Outcome {
    fn attempts(&self) -> usize {
        self.accepted + self.rejected
    }
}

/// A right-hand side on slices, the same closure for every solver.
trait Rhs: Fn(f64, &[f64], &mut [f64]) + Copy {}
impl<F: Fn(f64, &[f64], &mut [f64]) + Copy> Rhs for F {}

/// The problem as `ode_solvers` wants it.
struct OdeSolvers<F>(F);

impl<F: Rhs, const N: usize> System<f64, SVector<f64, N>> for OdeSolvers<F> {
    fn system(&self, t: f64, y: &SVector<f64, N>, dy: &mut SVector<f64, N>) {
        (self.0)(t, y.as_slice(), dy.as_mut_slice());
    }
}

/// The problem as `differential-equations` wants it (array state).
struct DiffEq<F>(F);

impl<F: Rhs, const N: usize> ODE<f64, [f64; N]> for DiffEq<F> {
    fn diff(&self, t: f64, y: &[f64; N], dy: &mut [f64; N]) {
        (self.0)(t, y, dy);
    }
}

/// The solvers, with output on the grid (`grid`) or at the steps.
#[derive(Clone, Copy, PartialEq)]
enum Solver {
    Motus(Method),
    OdeSolvers,
    DiffEq,
}

impl Solver {
    const ALL: [Solver; 4] =
        [Solver::Motus(Method::Dop853), Solver::Motus(Method::Dopri5), Solver::OdeSolvers, Solver::DiffEq];

    fn name(self) -> &'static str {
        match self {
            Solver::Motus(Method::Dop853) => "motus-ode DOP853",
            Solver::Motus(_) => "motus-ode DOPRI5",
            Solver::OdeSolvers => "ode_solvers 0.6 DOP853",
            Solver::DiffEq => "differential-equations 0.7 DOP853",
        }
    }

    /// The name `PEERS_REPEAT` gives the solver.
    fn key(self) -> &'static str {
        match self {
            Solver::Motus(Method::Dop853) => "motus-dop853",
            Solver::Motus(_) => "motus-dopri5",
            Solver::OdeSolvers => "ode_solvers",
            Solver::DiffEq => "diffeq",
        }
    }

    /// One solve, and what it gave.
    fn solve<F: Rhs, const N: usize>(self, f: F, y0: [f64; N], t_end: f64, grid: bool) -> Outcome {
        self.run(f, y0, t_end, grid, true).expect("kept")
    }

    /// One solve; its outcome copied out of the solver's own result only if `keep` (the timed
    /// solves leave the solver's result as it is: copying every row into a `Vec` of its own
    /// would add an allocation per row to every solver's time).
    fn run<F: Rhs, const N: usize>(
        self,
        f: F,
        y0: [f64; N],
        t_end: f64,
        grid: bool,
        keep: bool,
    ) -> Option<Outcome> {
        let dt = t_end / INTERVALS as f64;
        match self {
            Solver::Motus(method) => {
                let system = FnSystem::new(N, f);
                let output = if grid { Output::Grid(dt) } else { Output::Steps };
                let options = Options {
                    method,
                    rtol: RTOL,
                    atol: ATOL,
                    output,
                    max_steps: 1_000_000,
                    ..Options::new(0.0, t_end)
                };
                let s = solve(&system, &y0, &options, &[]).expect("motus-ode solves");
                if !keep {
                    black_box(&s);
                    return None;
                }
                Some(Outcome {
                    accepted: s.stats.accepted,
                    rejected: s.stats.rejected.unwrap_or(0),
                    evaluations: s.stats.rhs_evaluations,
                    y: s.rows().map(|(_, y)| y.to_vec()).collect(),
                    t: s.t,
                })
            }
            Solver::OdeSolvers => {
                let mut solver = Dop853::new(OdeSolvers(f), 0.0, t_end, dt, SVector::from(y0), RTOL, ATOL);
                if !grid {
                    solver.set_output(OutputType::Sparse);
                }
                let stats = solver.integrate().expect("ode_solvers solves");
                if !keep {
                    black_box((&stats, solver.x_out(), solver.y_out()));
                    return None;
                }
                Some(Outcome {
                    accepted: stats.accepted_steps as usize,
                    rejected: stats.rejected_steps as usize,
                    evaluations: stats.num_eval as usize,
                    t: solver.x_out().clone(),
                    y: solver.y_out().iter().map(|y| y.as_slice().to_vec()).collect(),
                })
            }
            Solver::DiffEq => {
                let method = ExplicitRungeKutta::dop853().rtol(RTOL).atol(ATOL);
                let ode = DiffEq(f);
                let problem = IVP::ode(&ode, 0.0, t_end, y0).method(method);
                let s = if grid { problem.even(dt).solve() } else { problem.solve() }
                    .expect("differential-equations solves");
                if !keep {
                    black_box(&s);
                    return None;
                }
                Some(Outcome {
                    accepted: s.steps.accepted,
                    rejected: s.steps.rejected,
                    evaluations: s.evals.function,
                    y: s.y.iter().map(|y| y.to_vec()).collect(),
                    t: s.t,
                })
            }
        }
    }
}

/// Nanoseconds per call of `f` (the same state every call, kept opaque).
fn rhs_ns<F: Rhs, const N: usize>(f: F, y0: [f64; N], calls: usize) -> f64 {
    let mut dy = [0.0; N];
    let start = Instant::now();
    for k in 0..calls {
        f(black_box(k as f64 * 1e-9), black_box(&y0), black_box(&mut dy));
    }
    start.elapsed().as_nanos() as f64 / calls as f64
}

/// Nanoseconds per solve, the mean of `iterations` solves.
fn solve_ns<F: Rhs, const N: usize>(
    solver: Solver,
    f: F,
    y0: [f64; N],
    t_end: f64,
    grid: bool,
    iterations: usize,
) -> f64 {
    let start = Instant::now();
    for _ in 0..iterations {
        solver.run(f, black_box(y0), t_end, grid, false);
    }
    start.elapsed().as_nanos() as f64 / iterations as f64
}

/// The fastest and the median sample.
fn fastest_and_median(mut v: Vec<f64>) -> (f64, f64) {
    v.sort_by(f64::total_cmp);
    (v[0], v[v.len() / 2])
}

/// The largest difference of `rows` from `reference` at rows of the same time (to 1e-9): over
/// the rows before the last, and at the last.
fn max_difference(rows: &Outcome, reference: &Outcome) -> (f64, f64) {
    let last = rows.t.len() - 1;
    (
        difference(&rows.t[..last], &rows.y[..last], reference),
        difference(&rows.t[last..], &rows.y[last..], reference),
    )
}

fn difference(times: &[f64], states: &[Vec<f64>], reference: &Outcome) -> f64 {
    let mut worst: f64 = 0.0;
    for (t, y) in times.iter().zip(states) {
        let Some(k) = reference.t.iter().position(|r| (r - t).abs() <= 1e-9 * t.abs().max(1.0)) else {
            continue;
        };
        for (a, b) in y.iter().zip(&reference.y[k]) {
            worst = worst.max((a - b).abs());
        }
    }
    worst
}

/// What `PEERS_REPEAT` asks for: the problem's name prefix, the solver (`None`: the right-hand
/// side alone), grid output or not, and the number of solves (or calls).
struct Repeat {
    problem: String,
    solver: Option<Solver>,
    grid: bool,
    count: usize,
}

impl Repeat {
    fn from_env() -> Option<Repeat> {
        let spec = std::env::var("PEERS_REPEAT").ok()?;
        let parts: Vec<&str> = spec.split('/').collect();
        let usage = "PEERS_REPEAT=PROBLEM/SOLVER/grid|steps/COUNT";
        let [problem, solver, output, count] = parts[..] else { panic!("{usage}, not {spec:?}") };
        let solver = match solver {
            "rhs" => None,
            key => Some(
                *Solver::ALL
                    .iter()
                    .find(|s| s.key() == key)
                    .unwrap_or_else(|| panic!("{usage}: no solver {key:?}")),
            ),
        };
        let grid = match output {
            "grid" => true,
            "steps" => false,
            other => panic!("{usage}: no output {other:?}"),
        };
        let count = count.parse().unwrap_or_else(|_| panic!("{usage}: count {count:?}"));
        Some(Repeat { problem: problem.to_owned(), solver, grid, count })
    }

    /// Runs the repetition if it is for the problem `name`.
    fn run<F: Rhs, const N: usize>(&self, name: &str, f: F, y0: [f64; N], t_end: f64) {
        if !name.starts_with(&self.problem) {
            return;
        }
        match self.solver {
            None => {
                rhs_ns(f, y0, self.count);
                println!("{name}: {} calls of the right-hand side", self.count);
            }
            Some(solver) => {
                let outcome = solver.solve(f, y0, t_end, self.grid);
                solve_ns(solver, f, y0, t_end, self.grid, self.count - 1);
                println!(
                    "{name}, {}: {} solves, each {} + {} attempts, {} evaluations, {} rows",
                    solver.name(),
                    self.count,
                    outcome.accepted,
                    outcome.rejected,
                    outcome.evaluations,
                    outcome.t.len()
                );
            }
        }
    }
}

/// Times every solver on one problem, interleaved over `rounds` rounds, and prints its table
/// (or only runs what `PEERS_REPEAT` asks for).
fn problem<F: Rhs, const N: usize>(name: &str, f: F, y0: [f64; N], t_end: f64, rounds: usize) {
    if let Some(repeat) = Repeat::from_env() {
        repeat.run(name, f, y0, t_end);
        return;
    }
    let variants: Vec<(Solver, bool)> = Solver::ALL.iter().flat_map(|&s| [(s, true), (s, false)]).collect();
    let outcomes: Vec<Outcome> = variants.iter().map(|&(s, grid)| s.solve(f, y0, t_end, grid)).collect();
    // As many solves per sample as take about SAMPLE_NS (one timed solve to know).
    let iterations: Vec<usize> = variants
        .iter()
        .map(|&(s, grid)| (SAMPLE_NS / solve_ns(s, f, y0, t_end, grid, 1)).clamp(1.0, 1e5) as usize)
        .collect();
    let rhs_calls = (SAMPLE_NS / rhs_ns(f, y0, 1000).max(0.1)) as usize;
    let mut samples = vec![Vec::with_capacity(rounds); variants.len()];
    let mut rhs_samples = Vec::with_capacity(rounds);
    for _ in 0..rounds {
        rhs_samples.push(rhs_ns(f, y0, rhs_calls));
        for (i, &(s, grid)) in variants.iter().enumerate() {
            samples[i].push(solve_ns(s, f, y0, t_end, grid, iterations[i]));
        }
    }
    let t_rhs = fastest_and_median(rhs_samples).0;
    let (times, medians): (Vec<f64>, Vec<f64>) = samples.into_iter().map(fastest_and_median).unzip();

    println!("\n### {name} ({N} states, t in [0, {t_end}]): the right-hand side {t_rhs:.1} ns a call\n");
    println!(
        "| solver | grid µs (median) | steps µs | accepted + rejected | evaluations (grid / steps) | rows | per step ns | per row ns | grid / motus DOP853 | max abs. difference from motus DOP853 (last row) |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    let reference = &outcomes[0];
    for (j, solver) in Solver::ALL.iter().enumerate() {
        let (g, s) = (2 * j, 2 * j + 1);
        let (grid, steps) = (&outcomes[g], &outcomes[s]);
        let difference = max_difference(grid, reference);
        let per_step = (times[s] - steps.evaluations as f64 * t_rhs) / steps.attempts() as f64;
        let per_row = (times[g] - grid.evaluations as f64 * t_rhs - per_step * grid.attempts() as f64)
            / grid.t.len() as f64;
        println!(
            "| {} | {:.2} ({:.2}) | {:.2} | {} + {} | {} / {} | {} | {:.0} | {:.0} | {:.2} | {:.1e} ({:.1e}) |",
            solver.name(),
            times[g] / 1e3,
            medians[g] / 1e3,
            times[s] / 1e3,
            steps.accepted,
            steps.rejected,
            grid.evaluations,
            steps.evaluations,
            grid.t.len(),
            per_step,
            per_row,
            times[g] / times[0],
            difference.0,
            difference.1,
        );
    }
}

fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg").map_or_else(|_| "unknown".into(), |s| s.trim().to_owned())
}

fn main() {
    // `cargo bench` passes `--bench`; nothing else is read from the command line.
    let rounds = std::env::var("PEERS_ROUNDS").ok().and_then(|r| r.parse().ok()).unwrap_or(41);
    println!(
        "rtol {RTOL:e}, atol {ATOL:e}, {INTERVALS} output intervals, {rounds} rounds; load average at the start: {}",
        load_average()
    );

    // The problems are tests/common/peer_problems.rs's (their equations there).
    problem("harmonic oscillator", oscillator(), OSCILLATOR_Y0, 10.0, rounds);
    problem("spherical pendulum", spherical(), SPHERICAL_Y0, 10.0, rounds);
    problem("Foucault's pendulum", foucault(), FOUCAULT_Y0, 10.0, rounds);
    let chain_y0: [f64; 6 * CHAIN_PARTICLES] = chain_y0();
    problem("chain of 16 particles", chain::<CHAIN_PARTICLES>(), chain_y0, 10.0, rounds);

    println!("\nload average at the end: {}", load_average());
}
