//! Simulation benchmarks (issue 4): the cost of a right-hand-side call and of a whole solve,
//! with the derived equations run by the interpreter, by native code (feature `jit`) and as a
//! hand-written Rust closure of the same equations, side by side; and the time to derive and
//! compile a chain of 16 particles joined by springs (96 states).
//!
//! - `rhs::{interpreter, jit, hand}`: ns per call of `dy = f(t, y)` at a generic state;
//! - `solve::{interpreter, jit, hand}`: DOP853, rtol = 1e-10, atol = 1e-12, over
//!   `[t0, t_end]` of the model's `[simulate]` (else `[0, 10]`), uniform output
//!   `dt = (t_end - t0)/200`, no stop conditions (so that every variant, and the SciPy
//!   baseline, integrates the same interval);
//! - `simulate_end_to_end`: `motus::cli::simulate::simulate` with the same settings (derive,
//!   compile, solve with the model's `stop_when`, reactions at every row);
//! - `chain::{parse, derive, compile, jit_compile, total}`: a chain of N = 2, 4, 8, 16
//!   particles in 3D (`6N` states), P1 hung from the origin by a spring, each joined to the
//!   next by one, with gravity; the model file is generated here. The goal of issue 4 is
//!   derive + compile under 50 ms for N = 16.
//!
//! Before the benchmarks, `main` prints a table per model: dimension, tape size, the solver's
//! counts (accepted, rejected, right-hand-side evaluations: compare with SciPy's `nfev` from
//! `benches/baselines/scipy_simulate.py`) and how far apart the three solutions end.
//! Every hand-written closure is checked against the compiled one (to 1e-12, relative, at a
//! few states) when its benchmark is set up, and the native code against the interpreter.
//!
//! Run: `cargo bench --bench simulate` (the default features include the JIT); without it,
//! `cargo bench --bench simulate --no-default-features`.

use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;
use std::time::Instant;

use divan::{Bencher, black_box};
use motus::model::{Initial, Model, derive_model, parse_model};
use motus_compile::FirstOrderSystem;
use motus_ode::{FnSystem, Method, Options, Output, Solution, solve};

fn main() {
    // `--rhs-calls ENGINE MODEL N`: only N calls of one right-hand side, for callgrind
    // (benches/baselines/rhs_instructions.sh)
    let args: Vec<String> = std::env::args().collect();
    if let Some(k) = args.iter().position(|a| a == "--rhs-calls") {
        let (engine, model, calls) = (&args[k + 1], &args[k + 2], args[k + 3].parse().expect("a count"));
        return rhs_calls(engine, model, calls);
    }
    summary();
    divan::main();
}

/// `calls` calls of `model`'s right-hand side by `engine` (interpreter, jit or hand) at the
/// per-call benchmarks' state, in [`rhs_call_loop`], the one function callgrind counts.
fn rhs_calls(engine: &str, model: &str, calls: usize) {
    let c = case(model);
    let f: Rhs = match engine {
        "interpreter" => Box::new(interpreter_fn(&c)),
        #[cfg(feature = "jit")]
        "jit" => Box::new(checked_jit(&c)),
        "hand" => checked_hand(&c),
        other => panic!("no engine {other} (interpreter, jit, hand)"),
    };
    let (y, mut dy) = (bench_state(&c), vec![0.0; c.sys.dimension()]);
    rhs_call_loop(&*f, &y, &mut dy, calls);
    println!("{engine} {model}: {calls} calls, dy[1] = {:e}", dy[1]);
}

#[inline(never)]
fn rhs_call_loop(f: &RhsFn, y: &[f64], dy: &mut [f64], calls: usize) {
    for _ in 0..calls {
        f(black_box(0.1), black_box(y), black_box(&mut *dy));
    }
}

/// The example models (examples/*.toml), then the generated 16-particle chain.
const MODELS: &[&str] = &[
    "pendulum-cylindrical",
    "damped-oscillator",
    "projectile-stokes",
    "charged-particle",
    "spherical-pendulum",
    "foucault",
    "two-charges",
    "slider-spring",
    "chain-16",
];

/// Particle counts of the chain benchmarks.
const CHAIN: &[usize] = &[2, 4, 8, 16];

// ---------------------------------------------------------------------------------------------
// Models

/// A model's compiled system and what a solve needs.
struct Case {
    name: String,
    model: Model,
    sys: FirstOrderSystem,
    y0: Vec<f64>,
    t0: f64,
    t_end: f64,
}

impl Case {
    fn parameter(&self, name: &str) -> f64 {
        let i = self.sys.parameters().iter().position(|p| p.name() == name).expect("a parameter");
        self.sys.parameter_values()[i]
    }

    fn options(&self) -> Options {
        Options {
            method: Method::Dop853,
            rtol: 1e-10,
            atol: 1e-12,
            output: Output::Grid((self.t_end - self.t0) / 200.0),
            max_steps: 1_000_000,
            ..Options::new(self.t0, self.t_end)
        }
    }
}

fn source(name: &str) -> String {
    if let Some(n) = name.strip_prefix("chain-") {
        return chain_model(n.parse().expect("chain-N"));
    }
    std::fs::read_to_string(format!("{}/examples/{name}.toml", env!("CARGO_MANIFEST_DIR"))).expect("example")
}

fn load(name: &str) -> Case {
    let model = parse_model(name, &source(name)).expect("model");
    let eom = derive_model(&model).expect("derivation");
    let sys = FirstOrderSystem::from_equations(&eom, model.problem.time, &model.parameter_values())
        .expect("compiles");
    // a value missing from [initial] is 0 (charged-particle gives x and y' only)
    let y0 = sys.states().iter().map(|s| model.initial_value(*s).unwrap_or(0.0)).collect();
    let t0 = model.simulate.t0.as_ref().map_or(0.0, |s| s.value);
    let t_end = model.simulate.t_end.as_ref().map_or(10.0, |s| s.value);
    Case { name: name.to_owned(), model, sys, y0, t0, t_end }
}

thread_local! {
    /// Derived and compiled once per model (the chain takes a second to derive).
    static CASES: RefCell<HashMap<String, Rc<Case>>> = RefCell::new(HashMap::new());
}

fn case(name: &str) -> Rc<Case> {
    if let Some(c) = CASES.with(|m| m.borrow().get(name).cloned()) {
        return c;
    }
    let c = Rc::new(load(name));
    CASES.with(|m| m.borrow_mut().insert(name.to_owned(), c.clone()));
    c
}

// The model file of a chain of `n` particles (`chain_model`), shared with tests/chain.rs.
#[path = "../tests/common/chain.rs"]
mod chain_file;
use chain_file::chain_model;

// The hand-written chain, shared with motus-ode's peers bench.
#[path = "../crates/motus-ode/tests/common/peer_problems.rs"]
mod peer_problems;

// ---------------------------------------------------------------------------------------------
// Hand-written right-hand sides: the text of `motus derive`, as one would write it in Rust
// (functions of parameters only computed once, outside the closure).

type RhsFn = dyn Fn(f64, &[f64], &mut [f64]);
type Rhs = Box<RhsFn>;

fn hand_written(c: &Case) -> Rhs {
    let p = |n: &str| c.parameter(n);
    match c.name.as_str() {
        // phi'' = -g*sin(phi)/l
        "pendulum-cylindrical" => {
            let g_l = p("g") / p("l");
            Box::new(move |_t, y, dy| {
                dy[0] = y[1];
                dy[1] = -g_l * y[0].sin();
            })
        }
        // x'' = (F0*cos(t*w) - c*x' - k_s*x)/m
        "damped-oscillator" => {
            let (m, k, cc, f0, w) = (p("m"), p("k_s"), p("c"), p("F0"), p("w"));
            Box::new(move |t, y, dy| {
                dy[0] = y[1];
                dy[1] = (f0 * (t * w).cos() - cc * y[1] - k * y[0]) / m;
            })
        }
        // x'' = -c*x'/m, y'' = -c*y'/m - g
        "projectile-stokes" => {
            let (nu, g) = (p("c") / p("m"), p("g"));
            Box::new(move |_t, y, dy| {
                dy[0] = y[1];
                dy[1] = -nu * y[1];
                dy[2] = y[3];
                dy[3] = -nu * y[3] - g;
            })
        }
        // x'' = -B*q*y'/m, y'' = B*q*x'/m, z'' = E*q/m - g
        "charged-particle" => {
            let (q, m) = (p("q"), p("m"));
            let (om, az) = (p("B") * q / m, p("E") * q / m - p("g"));
            Box::new(move |_t, y, dy| {
                dy[0] = y[1];
                dy[1] = -om * y[3];
                dy[2] = y[3];
                dy[3] = om * y[1];
                dy[4] = y[5];
                dy[5] = az;
            })
        }
        // theta'' = (phi'^2*cos(theta) - g/l)*sin(theta), phi'' = -2*phi'*theta'*cos(theta)/sin(theta)
        "spherical-pendulum" => {
            let g_l = p("g") / p("l");
            Box::new(move |_t, y, dy| {
                let (th, thd, phd) = (y[0], y[1], y[3]);
                let (s, c) = th.sin_cos();
                dy[0] = thd;
                dy[1] = (phd * phd * c - g_l) * s;
                dy[2] = phd;
                dy[3] = -2.0 * phd * thd * c / s;
            })
        }
        // theta'' = (phi'*(phi' + 2*Omega*sin(lambda))*cos(theta)
        //            - 2*Omega*phi'*sin(theta)*cos(lambda)*cos(phi) + g/l)*sin(theta)
        // phi'' = 2*theta'*(Omega*cos(lambda)*cos(phi) - (phi' + Omega*sin(lambda))*cos(theta)/sin(theta))
        "foucault" => {
            let (om, g_l) = (p("Omega"), p("g") / p("l"));
            let (sl, cl) = p("lambda").sin_cos();
            let (osl, ocl) = (om * sl, om * cl);
            Box::new(move |_t, y, dy| {
                let (th, thd, ph, phd) = (y[0], y[1], y[2], y[3]);
                let (s, c) = th.sin_cos();
                let cp = ph.cos();
                dy[0] = thd;
                dy[1] = (phd * (phd + 2.0 * osl) * c - 2.0 * ocl * phd * s * cp + g_l) * s;
                dy[2] = phd;
                dy[3] = 2.0 * thd * (ocl * cp - (phd + osl) * c / s);
            })
        }
        // x1'' = kq*q1*q2*(x1 - x2)/(m1*r^3), …, x2'' = kq*q1*q2*(x2 - x1)/(m2*r^3), …
        "two-charges" => {
            let k = p("kq") * p("q1") * p("q2");
            let (k1, k2) = (k / p("m1"), k / p("m2"));
            Box::new(move |_t, y, dy| {
                let (dx, dyy) = (y[0] - y[4], y[2] - y[6]);
                let r2 = dx * dx + dyy * dyy;
                let r3 = r2 * r2.sqrt();
                dy[0] = y[1];
                dy[1] = k1 * dx / r3;
                dy[2] = y[3];
                dy[3] = k1 * dyy / r3;
                dy[4] = y[5];
                dy[5] = -k2 * dx / r3;
                dy[6] = y[7];
                dy[7] = -k2 * dyy / r3;
            })
        }
        // x'' = omega^2*x + k_s*(a - x)/m
        "slider-spring" => {
            let (w2, p2, a) = (p("omega").powi(2), p("k_s") / p("m"), p("a"));
            Box::new(move |_t, y, dy| {
                dy[0] = y[1];
                dy[1] = w2 * y[0] + p2 * (a - y[0]);
            })
        }
        // each spring's force -k_s*(|d| - L)*d/|d| on one end and its opposite on the other
        name if name.starts_with("chain-") => {
            let n = c.sys.dimension() / 6;
            let (k_m, l, g) = (p("k_s") / p("m"), p("L"), p("g"));
            // crates/motus-ode/tests/common/peer_problems.rs, the peers bench's chain
            Box::new(move |_t, y, dy| peer_problems::chain_rhs(n, (k_m, l, g), y, dy))
        }
        other => panic!("no hand-written right-hand side for {other}"),
    }
}

/// States at which the variants are compared: `y0` and two generic perturbations of it (every
/// component moved, so no term is zero by the symmetry of the initial state).
fn states(c: &Case) -> Vec<Vec<f64>> {
    let shift = |a: f64| c.y0.iter().enumerate().map(|(i, v)| v + a * (0.3 + 0.1 * (i % 7) as f64)).collect();
    vec![c.y0.clone(), shift(0.05), shift(-0.11)]
}

/// The state the per-call benchmarks run at.
fn bench_state(c: &Case) -> Vec<f64> {
    states(c).swap_remove(1)
}

/// `f` and `g` agree to a relative 1e-12 (absolute below 1) at every state of [`states`].
fn agree(c: &Case, what: &str, f: &RhsFn, g: &RhsFn) {
    let n = c.sys.dimension();
    for (k, y) in states(c).iter().enumerate() {
        let t = 0.37 * k as f64;
        let (mut a, mut b) = (vec![f64::NAN; n], vec![f64::NAN; n]);
        f(t, y, &mut a);
        g(t, y, &mut b);
        for (i, (x, z)) in a.iter().zip(&b).enumerate() {
            assert!(
                (x - z).abs() <= 1e-12 * x.abs().max(z.abs()).max(1.0),
                "{}: {what} disagree in component {i} at state {k}: {x:e} vs {z:e}",
                c.name
            );
        }
    }
}

fn interpreter_fn(c: &Case) -> impl Fn(f64, &[f64], &mut [f64]) + use<> {
    let f = c.sys.rhs_fn();
    move |t, y, dy| f.call(t, y, dy)
}

fn checked_hand(c: &Case) -> Rhs {
    let h = hand_written(c);
    agree(c, "hand-written and compiled", &*h, &interpreter_fn(c));
    h
}

#[cfg(feature = "jit")]
fn checked_jit(c: &Case) -> impl Fn(f64, &[f64], &mut [f64]) + use<> {
    let f = c.sys.jit_rhs().expect("native code");
    let j = move |t: f64, y: &[f64], dy: &mut [f64]| f.call(t, y, dy);
    agree(c, "native code and interpreter", &j, &interpreter_fn(c));
    j
}

fn solve_with(c: &Case, f: impl Fn(f64, &[f64], &mut [f64])) -> Solution {
    let system = FnSystem::new(c.sys.dimension(), f);
    solve(&system, &c.y0, &c.options(), &[]).unwrap_or_else(|e| panic!("{}: {e}", c.name))
}

// ---------------------------------------------------------------------------------------------
// (a) ns per right-hand-side call

#[divan::bench_group(sample_count = 200, sample_size = 2000)]
mod rhs {
    use super::*;

    #[divan::bench(args = MODELS)]
    fn interpreter(bencher: Bencher, model: &str) {
        let c = case(model);
        let f = interpreter_fn(&c);
        let (y, mut dy) = (bench_state(&c), vec![0.0; c.sys.dimension()]);
        bencher.bench_local(|| f(black_box(0.1), black_box(&y), black_box(&mut dy)));
    }

    #[cfg(feature = "jit")]
    #[divan::bench(args = MODELS)]
    fn jit(bencher: Bencher, model: &str) {
        let c = case(model);
        let f = checked_jit(&c);
        let (y, mut dy) = (bench_state(&c), vec![0.0; c.sys.dimension()]);
        bencher.bench_local(|| f(black_box(0.1), black_box(&y), black_box(&mut dy)));
    }

    #[divan::bench(args = MODELS)]
    fn hand(bencher: Bencher, model: &str) {
        let c = case(model);
        let f = checked_hand(&c);
        let (y, mut dy) = (bench_state(&c), vec![0.0; c.sys.dimension()]);
        bencher.bench_local(|| f(black_box(0.1), black_box(&y), black_box(&mut dy)));
    }
}

// ---------------------------------------------------------------------------------------------
// (b) a whole solve: DOP853, rtol 1e-10, atol 1e-12, 200 grid intervals

#[divan::bench_group(sample_count = 15, sample_size = 1)]
mod solve {
    use super::*;

    #[divan::bench(args = MODELS)]
    fn interpreter(bencher: Bencher, model: &str) {
        let c = case(model);
        bencher.bench_local(|| solve_with(&c, interpreter_fn(&c)));
    }

    #[cfg(feature = "jit")]
    #[divan::bench(args = MODELS)]
    fn jit(bencher: Bencher, model: &str) {
        let c = case(model);
        let f = checked_jit(&c);
        bencher.bench_local(|| solve_with(&c, &f));
    }

    #[divan::bench(args = MODELS)]
    fn hand(bencher: Bencher, model: &str) {
        let c = case(model);
        let f = checked_hand(&c);
        bencher.bench_local(|| solve_with(&c, &f));
    }
}

/// `motus simulate` as a library call: derive, compile, solve (with the model's stop
/// conditions: projectile-stokes stops at y = 0, t = 6.5), reactions at every row.
#[divan::bench(args = &MODELS[..MODELS.len() - 1], sample_count = 10, sample_size = 1)]
fn simulate_end_to_end(bencher: Bencher, model: &str) {
    use motus::cli::simulate::{Settings, simulate};
    let c = case(model);
    let settings = Settings {
        t0: c.t0,
        t_end: c.t_end,
        dt: Some((c.t_end - c.t0) / 200.0),
        method: Method::Dop853,
        rtol: 1e-10,
        atol: 1e-12,
        max_steps: 1_000_000,
        max_step: None,
        jit: false,
    };
    let mut m = c.model.clone();
    // simulate requires every initial value
    for (s, v) in c.sys.states().iter().zip(&c.y0) {
        if m.initial_value(*s).is_none() {
            m.initial.push(Initial { coordinate: *s, value: *v, expression: None, span: None });
        }
    }
    bencher.bench_local(|| simulate(black_box(&m), &settings).expect("simulates"));
}

// ---------------------------------------------------------------------------------------------
// (c) derive + compile of a chain of N particles (6N states)

#[divan::bench_group(sample_count = 10, sample_size = 1)]
mod chain {
    use super::*;

    #[divan::bench(args = CHAIN)]
    fn parse(bencher: Bencher, n: usize) {
        let src = chain_model(n);
        bencher.bench_local(|| parse_model("chain", black_box(&src)).expect("model"));
    }

    #[divan::bench(args = CHAIN)]
    fn derive(bencher: Bencher, n: usize) {
        let model = parse_model("chain", &chain_model(n)).expect("model");
        bencher.bench_local(|| derive_model(black_box(&model)).expect("derivation"));
    }

    /// The equations of motion to the first-order system's tapes (interpreter ready).
    #[divan::bench(args = CHAIN)]
    fn compile(bencher: Bencher, n: usize) {
        let model = parse_model("chain", &chain_model(n)).expect("model");
        let eom = derive_model(&model).expect("derivation");
        bencher.bench_local(|| {
            FirstOrderSystem::from_equations(black_box(&eom), model.problem.time, &model.parameter_values())
                .expect("compiles")
        });
    }

    /// The right-hand side's tape to native code.
    #[cfg(feature = "jit")]
    #[divan::bench(args = CHAIN)]
    fn jit_compile(bencher: Bencher, n: usize) {
        let model = parse_model("chain", &chain_model(n)).expect("model");
        let eom = derive_model(&model).expect("derivation");
        let sys = FirstOrderSystem::from_equations(&eom, model.problem.time, &model.parameter_values())
            .expect("compiles");
        bencher.bench_local(|| sys.jit_rhs().expect("native code"));
    }

    /// Model text to a callable right-hand side: parse, derive, compile.
    #[divan::bench(args = CHAIN)]
    fn total(bencher: Bencher, n: usize) {
        let src = chain_model(n);
        bencher.bench_local(|| {
            let model = parse_model("chain", black_box(&src)).expect("model");
            let eom = derive_model(&model).expect("derivation");
            FirstOrderSystem::from_equations(&eom, model.problem.time, &model.parameter_values())
                .expect("compiles")
        });
    }
}

// ---------------------------------------------------------------------------------------------

/// One line per model: sizes, the solver's counts and the agreement of the three solutions;
/// then one timing of each stage of the chains.
fn summary() {
    // `--list` and `--test` runs need no table
    if std::env::args().any(|a| a == "--list" || a == "--test") {
        return;
    }
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!("load average at start: {}", load.split_whitespace().take(3).collect::<Vec<_>>().join(" "));
    println!("jit: {}", if cfg!(feature = "jit") { "on" } else { "off (built with --no-default-features)" });
    println!(
        "\n| model | states | tape instr (prelude) | accepted | rejected | rhs evaluations | norm(y_end) | max diff y_end, hand vs interp | jit vs interp |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|");
    for name in MODELS {
        let c = case(name);
        let tape = c.sys.tape();
        let interp = solve_with(&c, interpreter_fn(&c));
        let hand = solve_with(&c, checked_hand(&c));
        let diff = |s: &Solution| {
            let (a, b) = (interp.last().1, s.last().1);
            a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
        };
        #[cfg(feature = "jit")]
        let jit = {
            let s = solve_with(&c, checked_jit(&c));
            assert_eq!(s.stats, interp.stats, "{name}: the jit solve takes the interpreter's steps");
            format!("{:.1e}", diff(&s))
        };
        #[cfg(not(feature = "jit"))]
        let jit = "-".to_owned();
        let st = &interp.stats;
        println!(
            "| {name} | {} | {} ({}) | {} | {} | {} | {:.9} | {:.1e} | {jit} |",
            c.sys.dimension(),
            tape.instructions().len(),
            tape.prelude().len(),
            st.accepted,
            st.rejected.unwrap_or(0),
            st.rhs_evaluations,
            interp.last().1.iter().map(|v| v * v).sum::<f64>().sqrt(),
            diff(&hand),
        );
        if hand.stats != interp.stats {
            println!(
                "|   (hand-written: {} accepted, {} rhs evaluations) |",
                hand.stats.accepted, hand.stats.rhs_evaluations
            );
        }
    }
    println!(
        "\none run of each stage of the chain (ms):\n\n| N | states | parse | derive | compile | total | tape instr |"
    );
    println!("|---:|---:|---:|---:|---:|---:|---:|");
    for &n in CHAIN {
        let src = chain_model(n);
        let t0 = Instant::now();
        let model = parse_model("chain", &src).expect("model");
        let t1 = Instant::now();
        let eom = derive_model(&model).expect("derivation");
        let t2 = Instant::now();
        let sys = FirstOrderSystem::from_equations(&eom, model.problem.time, &model.parameter_values())
            .expect("compiles");
        let t3 = Instant::now();
        let ms = |a: Instant, b: Instant| (b - a).as_secs_f64() * 1e3;
        println!(
            "| {n} | {} | {:.2} | {:.1} | {:.2} | {:.1} | {} |",
            sys.dimension(),
            ms(t0, t1),
            ms(t1, t2),
            ms(t2, t3),
            ms(t0, t3),
            sys.tape().instructions().len()
        );
    }
    println!();
}
