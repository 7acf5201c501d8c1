//! The n-link pendulum (issue 13; docs/performance.md, "n-link pendulum"), for n = 1, 2, 4, 8,
//! 16, the model of tests/common/n_link.rs: a timing loop, medians of repeated runs.
//!
//! - `derive`: parse the generated model and derive it as `motus derive --form auto` does
//!   (the mass-matrix form from 3 links on, the explicit solve below), tensions included;
//! - `rhs`: one call of the mass-matrix form's right-hand side (`M` and `f` from the tape,
//!   then the LU solve), interpreted and native (feature `jit`), at the initial state;
//! - `solve`: DOP853, rtol = 1e-10, atol = 1e-13, over [0, 10] s from the initial state
//!   (`phi_i = 0.5 - 0.1 i`, at rest), steps only (as SciPy's `solve_ivp` without `t_eval`),
//!   with its number of right-hand-side calls.
//!
//! The baseline is benches/baselines/n_link_sympy.py (SymPy's KanesMethod, PyDy's generated
//! right-hand side, SciPy's DOP853 on it). Run: `cargo bench --bench n_link [N ...]`.

#[path = "../tests/common/n_link.rs"]
mod n_link;

use std::time::Instant;

use motus::model::{derive_model, derive_model_mass_matrix, parse_model};
use motus_compile::{MassMatrixSystem, Op};
use motus_ode::{FnSystem, Method, Options, Output, solve};
use n_link::NLink;

/// The median of `runs` timings of `f`, in seconds.
fn median(runs: usize, mut f: impl FnMut()) -> f64 {
    let mut times: Vec<f64> = (0..runs)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[runs / 2]
}

/// Seconds per call of `system`'s right-hand side at `y0`: the median of 9 batches.
fn per_call(system: &MassMatrixSystem, y0: &[f64]) -> f64 {
    let mut dy = vec![0.0; y0.len()];
    let batch = 20_000;
    median(9, || {
        for _ in 0..batch {
            system.rhs(0.0, std::hint::black_box(y0), &mut dy);
        }
        std::hint::black_box(&dy);
    }) / batch as f64
}

/// The time of a DOP853 solve over [0, 10] s, and its right-hand-side calls.
fn solve_time(system: &MassMatrixSystem, y0: &[f64]) -> (f64, usize) {
    let rhs = FnSystem::new(system.dimension(), |t, y: &[f64], dy: &mut [f64]| system.rhs(t, y, dy));
    let options = Options {
        method: Method::Dop853,
        rtol: 1e-10,
        atol: 1e-13,
        output: Output::Steps,
        max_steps: 10_000_000,
        ..Options::new(0.0, 10.0)
    };
    let mut calls = 0;
    let t = median(5, || {
        let solution = solve(&rhs, y0, &options, &[]).expect("solves");
        calls = solution.stats.rhs_evaluations;
    });
    (t, calls)
}

/// `calls` calls of the n-link pendulum's right-hand side by `engine` (interpreter or jit) at
/// the initial state, in [`rhs_call_loop`], the one function callgrind counts
/// (benches/baselines/n_link_instructions.sh).
fn rhs_calls(engine: &str, n: usize, calls: usize) {
    let chain = NLink::new(n);
    let model = parse_model("n-link.toml", &chain.model()).expect("reads");
    let form = derive_model_mass_matrix(&model).expect("derives");
    let system =
        MassMatrixSystem::from_form(&form, model.problem.time, &model.parameter_values()).expect("compiles");
    let system = match engine {
        "interpreter" => system,
        #[cfg(feature = "jit")]
        "jit" => system.into_native().expect("native code"),
        other => panic!("no engine {other} (interpreter, jit)"),
    };
    let tape = system.tape();
    let count = |op| tape.count(op);
    let (body, prelude) =
        (tape.instructions().len(), tape.all_instructions().count() - tape.instructions().len());
    print!(
        "tape: {body} instructions per call ({} sin, {} cos, {} neg), {prelude} in the prelude",
        count(Op::Sin),
        count(Op::Cos),
        count(Op::Neg)
    );
    #[cfg(feature = "jit")]
    if system.is_native() {
        let jit = tape.jit().expect("native code");
        let (p, b) = jit.code_bytes();
        print!("; machine code: {b} bytes per call, {p} in the prelude");
        if let Some(path) = std::env::var_os("N_LINK_BODY_CODE") {
            std::fs::write(path, jit.body_code()).expect("writes the body's code");
        }
    }
    println!();
    if std::env::var_os("N_LINK_PRINT_TAPE").is_some() {
        println!("{tape}");
    }
    let y0: Vec<f64> = chain.initial_angles().iter().flat_map(|a| [*a, 0.0]).collect();
    let mut dy = vec![0.0; y0.len()];
    rhs_call_loop(&system, &y0, &mut dy, calls);
    println!("{engine} n = {n}: {calls} calls, dy[1] = {:e}", dy[1]);
}

#[inline(never)]
fn rhs_call_loop(system: &MassMatrixSystem, y: &[f64], dy: &mut [f64], calls: usize) {
    for _ in 0..calls {
        system.rhs(0.0, std::hint::black_box(y), std::hint::black_box(&mut *dy));
    }
}

fn main() {
    // `--rhs-calls ENGINE N CALLS`: only CALLS calls of one right-hand side, for callgrind
    let args: Vec<String> = std::env::args().collect();
    if let Some(k) = args.iter().position(|a| a == "--rhs-calls") {
        let (n, calls) = (args[k + 2].parse().expect("a link count"), args[k + 3].parse().expect("a count"));
        return rhs_calls(&args[k + 1], n, calls);
    }
    let ns: Vec<usize> = std::env::args().skip(1).filter_map(|a| a.parse().ok()).collect();
    let ns = if ns.is_empty() { vec![1, 2, 4, 8, 16] } else { ns };
    println!(
        "n-link pendulum (medians): derive (auto form) | rhs per call interp / jit | DOP853 10 s interp / jit (rhs calls)"
    );
    for n in ns {
        let chain = NLink::new(n);
        let text = chain.model();
        let runs = if n <= 8 { 21 } else { 7 };
        let derive = median(runs, || {
            let model = parse_model("n-link.toml", &text).expect("reads");
            if n >= 3 {
                std::hint::black_box(derive_model_mass_matrix(&model).expect("derives"));
            } else {
                std::hint::black_box(derive_model(&model).expect("derives"));
            }
        });
        let model = parse_model("n-link.toml", &text).expect("reads");
        let form = derive_model_mass_matrix(&model).expect("derives");
        let interpreted = MassMatrixSystem::from_form(&form, model.problem.time, &model.parameter_values())
            .expect("compiles");
        let y0: Vec<f64> = chain.initial_angles().iter().flat_map(|a| [*a, 0.0]).collect();
        let rhs_interp = per_call(&interpreted, &y0);
        let (solve_interp, calls) = solve_time(&interpreted, &y0);
        #[cfg(feature = "jit")]
        let (rhs_jit, solve_jit) = {
            let native = MassMatrixSystem::from_form(&form, model.problem.time, &model.parameter_values())
                .and_then(MassMatrixSystem::into_native)
                .expect("native code");
            let mut dy_i = vec![0.0; y0.len()];
            let mut dy_n = vec![0.0; y0.len()];
            interpreted.rhs(0.0, &y0, &mut dy_i);
            native.rhs(0.0, &y0, &mut dy_n);
            for (a, b) in dy_i.iter().zip(&dy_n) {
                assert!((a - b).abs() <= 1e-12 * (1.0 + a.abs()), "native {b} against interpreted {a}");
            }
            (per_call(&native, &y0), solve_time(&native, &y0).0)
        };
        #[cfg(not(feature = "jit"))]
        let (rhs_jit, solve_jit) = (f64::NAN, f64::NAN);
        println!(
            "n = {n:2}: derive {:9.3} ms | rhs {:8.3} / {:8.3} us | solve {:9.2} / {:9.2} ms ({calls} calls)",
            derive * 1e3,
            rhs_interp * 1e6,
            rhs_jit * 1e6,
            solve_interp * 1e3,
            solve_jit * 1e3,
        );
    }
}
