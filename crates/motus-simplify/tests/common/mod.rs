//! Shared by the goal tests: a numeric oracle independent of the simplifier (the input and the
//! output evaluated at the same random points).

// each test binary that includes this module uses part of it
#![allow(dead_code)]
use motus_expr::{Expr, Symbol};

/// A deterministic stream of points: a linear congruential generator, so failures repeat.
pub struct Points(pub u64);

impl Points {
    pub fn next_unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64) / ((1u64 << 53) as f64)
    }
}

/// What a point where only one side is defined means.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Domain {
    /// A failure: the output must be defined exactly where the input is.
    Same,
    /// Nothing to compare (a goal of the whole simplifier may widen the domain: `exp(log(x))`).
    Skip,
}

/// Evaluates both sides at 64 points (symbols in `positive` drawn from [0.2, 2.2], the others
/// from [-2, 2]), asserts the same value (1e-9 relative) wherever both are defined, and returns
/// how many points were compared.
pub fn compare_at_random_points(
    input: &Expr,
    output: &Expr,
    positive: &[Symbol],
    seed: u64,
    domain: Domain,
) -> usize {
    let mut symbols = input.symbols();
    symbols.extend(output.symbols());
    symbols.sort();
    symbols.dedup();
    let mut points = Points(seed ^ input.size() as u64);
    let mut compared = 0;
    for _ in 0..64 {
        let values: Vec<(Symbol, f64)> = symbols
            .iter()
            .map(|s| {
                let u = points.next_unit();
                (*s, if positive.contains(s) { 0.2 + 2.0 * u } else { -2.0 + 4.0 * u })
            })
            .collect();
        let env = |s: Symbol| values.iter().find(|(x, _)| *x == s).map(|(_, v)| *v);
        match (input.eval(&env), output.eval(&env)) {
            (Ok(a), Ok(b)) => {
                let scale = a.abs().max(b.abs()).max(1.0);
                assert!((a - b).abs() <= 1e-9 * scale, "{input} = {a} but {output} = {b} at {values:?}");
                compared += 1;
            }
            (Err(_), Err(_)) => {}
            (a, b) => assert!(domain == Domain::Skip, "{input} is {a:?} but {output} is {b:?} at {values:?}"),
        }
    }
    compared
}
