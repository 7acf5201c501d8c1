//! Deriving every bundled model: reading the model file and `derive` (kinematics, forces,
//! Newton–Euler components, exact solve, simplification). Run: `cargo bench --bench derive`.
//! Figures: docs/performance.md.

use divan::black_box;
use motus::model::{derive_model, parse_model};

fn main() {
    divan::main();
}

const EXAMPLES: &[&str] = &[
    "pendulum-cylindrical",
    "pendulum-intrinsic",
    "earth-relative",
    "damped-oscillator",
    "projectile-drag",
    "charged-particle",
    "slider-rotating",
];

fn source(name: &str) -> String {
    std::fs::read_to_string(format!("{}/examples/{name}.toml", env!("CARGO_MANIFEST_DIR"))).expect("example")
}

/// Model file to equations of motion.
#[divan::bench(args = EXAMPLES)]
fn derive(bencher: divan::Bencher, name: &str) {
    let src = source(name);
    bencher.bench(|| {
        let model = parse_model(name, black_box(&src)).expect("model");
        derive_model(&model).expect("derivation")
    });
}
