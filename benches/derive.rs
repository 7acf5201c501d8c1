//! Deriving every bundled model: reading the model file and `derive` (kinematics, forces,
//! Newton–Euler components, exact solve, simplification). Run: `cargo bench --bench derive`.
//! Figures: docs/performance.md.

use divan::black_box;
use motus::model::{derive_model, parse_model};

fn main() {
    divan::main();
}

/// Every bundled model (examples/*.toml).
const EXAMPLES: &[&str] = &[
    "amusement-ride",
    "bead-on-wire",
    "charged-particle",
    "crate-no-slip",
    "crate-sliding",
    "damped-oscillator",
    "earth-relative",
    "falling-stokes",
    "foucault",
    "pendulum-cylindrical",
    "pendulum-intrinsic",
    "pendulum-moving-support",
    "projectile-drag",
    "projectile-stokes",
    "relativistic-constant-force",
    "relativistic-tube",
    "rocket-sled",
    "slider-rotating",
    "slider-spring",
    "spherical-pendulum",
    "time-force",
    "two-charges",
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
