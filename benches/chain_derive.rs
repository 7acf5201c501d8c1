//! The spring chain's derivation at growing sizes (issue 16, item 4): `derive_model` of the
//! chain of tests/common/chain.rs (N particles in 3D, `6N` states: the kinematics, the forces,
//! the exact solve for the `3N` accelerations, the simplification of each result), for N = 4, 8,
//! 16, 32, 64, with the growth exponent (least-squares fit of log t against log N) and the
//! output length (operations of the printed accelerations, `Expr::operation_count`). The
//! Symbolica route of the issue is `benches/baselines/chain_symbolica.py`.
//!
//! `cargo bench --bench chain_derive` (`CHAIN_SIZES=4,8` for other sizes). A figure is the
//! median of several runs (11 up to N = 16, 5 at 32, 3 beyond), the fastest beside it.

use std::hint::black_box;
use std::time::Instant;

use motus::model::{derive_model, parse_model};

// The model file of a chain of `n` particles (`chain_model`), shared with tests/chain.rs.
#[path = "../tests/common/chain.rs"]
mod chain_file;
use chain_file::chain_model;

fn main() {
    // `cargo bench` passes `--bench`; `--list` and `--test` runs measure nothing
    if std::env::args().any(|a| a == "--list" || a == "--test") {
        return;
    }
    let sizes: Vec<usize> = std::env::var("CHAIN_SIZES").map_or_else(
        |_| vec![4, 8, 16, 32, 64],
        |s| s.split(',').map(|n| n.trim().parse().expect("CHAIN_SIZES=4,8,...")).collect(),
    );
    let load = || std::fs::read_to_string("/proc/loadavg").unwrap_or_default().trim().to_owned();
    println!("load average at the start: {}", load());
    println!("\n| N | states | derive ms (median) | fastest | runs | operations of the 3N accelerations |");
    println!("|---:|---:|---:|---:|---:|---:|");
    let mut points = Vec::new();
    for &n in &sizes {
        let model = parse_model("chain", &chain_model(n)).expect("the chain's model file reads");
        let runs = match n {
            0..=16 => 11,
            17..=32 => 5,
            _ => 3,
        };
        let mut times = Vec::with_capacity(runs);
        let mut operations = 0;
        for _ in 0..runs {
            let start = Instant::now();
            let eom = derive_model(black_box(&model)).expect("the chain derives");
            times.push(start.elapsed().as_secs_f64() * 1e3);
            operations = eom.equations.iter().map(|e| e.rhs.operation_count()).sum::<usize>();
            assert_eq!(eom.equations.len(), 3 * n, "one equation per coordinate");
        }
        times.sort_by(f64::total_cmp);
        let median = times[runs / 2];
        println!("| {n} | {} | {median:.2} | {:.2} | {runs} | {operations} |", 6 * n, times[0]);
        points.push((n as f64, median));
    }
    if points.len() > 1 {
        println!("\ngrowth exponent (least-squares fit of log t against log N): {:.2}", exponent(&points));
    }
    println!("load average at the end: {}", load());
}

/// The slope of the least-squares line through `(log x, log y)`.
fn exponent(points: &[(f64, f64)]) -> f64 {
    let logs: Vec<(f64, f64)> = points.iter().map(|&(x, y)| (x.ln(), y.ln())).collect();
    let k = logs.len() as f64;
    let (mx, my) = (logs.iter().map(|p| p.0).sum::<f64>() / k, logs.iter().map(|p| p.1).sum::<f64>() / k);
    let sxy: f64 = logs.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = logs.iter().map(|(x, _)| (x - mx).powi(2)).sum();
    sxy / sxx
}
