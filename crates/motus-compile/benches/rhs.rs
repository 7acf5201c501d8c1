//! ns per right-hand-side call: the interpreter, native code (feature `jit`) and a hand-written
//! Rust closure of the same equations, side by side, for the spherical and Foucault pendulums
//! as derived from their example model files.
//!
//! `cargo bench -p motus-compile --bench rhs [--features jit]`

use std::hint::black_box;

use motus_compile::FirstOrderSystem;

fn main() {
    divan::main();
}

const MODELS: [&str; 2] = ["spherical-pendulum", "foucault"];

/// The model's first-order system, with its parameters' default values.
fn system(model: &str) -> FirstOrderSystem {
    let path = format!("{}/../../examples/{model}.toml", env!("CARGO_MANIFEST_DIR"));
    let m = motus_model::load(&path).expect("loads");
    let eom = motus_model::derive_model(&m).expect("derives");
    FirstOrderSystem::from_equations(&eom, m.problem.time, &m.parameter_values()).expect("compiles")
}

fn parameter(sys: &FirstOrderSystem, name: &str) -> f64 {
    let i = sys.parameters().iter().position(|p| p.name() == name).expect("a parameter");
    sys.parameter_values()[i]
}

type Rhs = dyn Fn(f64, &[f64], &mut [f64]);

/// The derived equations written by hand (the text of `motus derive`), as one would in Rust:
/// `sin_cos`, parameters' functions computed once outside the closure.
fn hand_written(model: &str, sys: &FirstOrderSystem) -> Box<Rhs> {
    let (g, l) = (parameter(sys, "g"), parameter(sys, "l"));
    match model {
        // theta'' = (phi'^2*cos(theta) - g/l)*sin(theta), phi'' = -2*phi'*theta'*cos(theta)/sin(theta)
        "spherical-pendulum" => Box::new(move |_t, y, dy| {
            let (th, thd, phd) = (y[0], y[1], y[3]);
            let (s, c) = th.sin_cos();
            dy[0] = thd;
            dy[1] = (phd * phd * c - g / l) * s;
            dy[2] = phd;
            dy[3] = -2.0 * phd * thd * c / s;
        }),
        // theta'' = (phi'*(phi' + 2*Omega*sin(lambda))*cos(theta)
        //            - 2*Omega*phi'*sin(theta)*cos(lambda)*cos(phi) + g/l)*sin(theta)
        // phi'' = 2*theta'*(Omega*cos(lambda)*cos(phi) - (phi' + Omega*sin(lambda))*cos(theta)/sin(theta))
        "foucault" => {
            let (omega, lambda) = (parameter(sys, "Omega"), parameter(sys, "lambda"));
            let (sl, cl) = lambda.sin_cos();
            Box::new(move |_t, y, dy| {
                let (th, thd, ph, phd) = (y[0], y[1], y[2], y[3]);
                let (s, c) = th.sin_cos();
                let cp = ph.cos();
                dy[0] = thd;
                dy[1] = (phd * (phd + 2.0 * omega * sl) * c - 2.0 * omega * phd * s * cl * cp + g / l) * s;
                dy[2] = phd;
                dy[3] = 2.0 * thd * (omega * cl * cp - (phd + omega * sl) * c / s);
            })
        }
        _ => unreachable!("a model of MODELS"),
    }
}

/// A state where every term matters.
const STATE: [f64; 4] = [2.1, 0.3, 0.7, 1.1];

/// The three agree (checked once per run, so that the figures compare the same work).
fn check(model: &str, sys: &FirstOrderSystem) {
    let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
    sys.rhs(0.0, &STATE, &mut a);
    hand_written(model, sys)(0.0, &STATE, &mut b);
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() <= 1e-12 * y.abs().max(1.0), "{model}: {a:?} vs hand-written {b:?}");
    }
}

#[divan::bench(args = MODELS, sample_count = 200, sample_size = 4000)]
fn hand(bencher: divan::Bencher, model: &str) {
    let sys = system(model);
    let f = hand_written(model, &sys);
    let mut dy = [0.0; 4];
    bencher.bench_local(|| f(black_box(0.0), black_box(&STATE), black_box(&mut dy)));
}

#[divan::bench(args = MODELS, sample_count = 200, sample_size = 4000)]
fn interpreter(bencher: divan::Bencher, model: &str) {
    let sys = system(model);
    check(model, &sys);
    let f = sys.rhs_fn().into_fn();
    let mut dy = [0.0; 4];
    bencher.bench_local(|| f(black_box(0.0), black_box(&STATE), black_box(&mut dy)));
}

#[cfg(feature = "jit")]
#[divan::bench(args = MODELS, sample_count = 200, sample_size = 4000)]
fn jit(bencher: divan::Bencher, model: &str) {
    let sys = system(model);
    let f = sys.jit_rhs().expect("native code").into_fn();
    let (mut a, mut dy) = ([0.0; 4], [0.0; 4]);
    sys.rhs(0.0, &STATE, &mut a);
    f(0.0, &STATE, &mut dy);
    assert_eq!(a, dy, "the jit agrees with the interpreter");
    bencher.bench_local(|| f(black_box(0.0), black_box(&STATE), black_box(&mut dy)));
}

/// Compile time: the model's tape to native code.
#[cfg(feature = "jit")]
#[divan::bench(args = MODELS, sample_count = 20)]
fn jit_compile(bencher: divan::Bencher, model: &str) {
    let sys = system(model);
    bencher.bench_local(|| sys.tape().jit().expect("native code"));
}
