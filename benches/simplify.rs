//! Benchmarks of the symbolic core, each measured path next to its baseline in one run:
//!
//! - `projection_*`: deriving the acceleration in cylindrical / spherical coordinates and
//!   projecting it onto the basis, (6.4) and (6.5): normal form, full simplifier (normal form
//!   then e-graph), and the baseline of the e-graph alone on the raw projection;
//! - `parse_*`, `print_*`: the text front end on the longest projection.
//!
//! Run: `cargo bench --bench simplify`. Figures: docs/performance.md.

use divan::{Bencher, black_box};
use motus::expr::{Assumptions, Expr, Normalizer, Symbol, TimeDerivative, parse};
use motus::simplify::{Config, EgraphConfig, egraph_simplify, simplify_all};

fn main() {
    divan::main();
}

/// The raw projections `a · e_i` of a position given in Cartesian components.
fn projections(system: &str) -> Vec<Expr> {
    let t = Symbol::new("t");
    let r = Expr::var("r");
    let phi = Expr::var("phi");
    let (c, s) = (Expr::cos(phi.clone()), Expr::sin(phi.clone()));
    let (coords, pos, basis): (Vec<Symbol>, [Expr; 3], Vec<[Expr; 3]>) = match system {
        "cylindrical" => (
            vec![Symbol::new("r"), Symbol::new("phi"), Symbol::new("z")],
            [&r * &c, &r * &s, Expr::var("z")],
            vec![
                [c.clone(), s.clone(), Expr::zero()],
                [-s.clone(), c.clone(), Expr::zero()],
                [Expr::zero(), Expr::zero(), Expr::one()],
            ],
        ),
        _ => {
            let th = Expr::var("theta");
            let (st, ct) = (Expr::sin(th.clone()), Expr::cos(th.clone()));
            (
                vec![Symbol::new("r"), Symbol::new("theta"), Symbol::new("phi")],
                [&r * &st * &c, &r * &st * &s, &r * &ct],
                vec![
                    [&st * &c, &st * &s, ct.clone()],
                    [&ct * &c, &ct * &s, -st.clone()],
                    [-s.clone(), c.clone(), Expr::zero()],
                ],
            )
        }
    };
    let td = TimeDerivative { time: t, coordinates: &coords };
    let a: Vec<Expr> =
        pos.iter().map(|p| p.time_derivative(&td).unwrap().time_derivative(&td).unwrap()).collect();
    basis.iter().map(|e| Expr::add(a.iter().zip(e).map(|(x, y)| x * y).collect())).collect()
}

const SYSTEMS: &[&str] = &["cylindrical", "spherical"];

/// Derivation (differentiation, projection) and the normal form of every component.
#[divan::bench(args = SYSTEMS)]
fn projection_normal_form(system: &str) -> Vec<Expr> {
    let p = projections(black_box(system));
    let real = Assumptions::real();
    let mut n = Normalizer::new(&real);
    p.iter().map(|e| n.normal_expr(e)).collect()
}

/// Derivation and the full simplifier: normal form, then the e-graph for the readable form.
#[divan::bench(args = SYSTEMS)]
fn projection_simplify(system: &str) -> Vec<Expr> {
    let p = projections(black_box(system));
    simplify_all(&p, &Config::default())
}

/// Baseline: the e-graph alone on the raw projections (no normal form first).
#[divan::bench(args = SYSTEMS, sample_count = 10, sample_size = 1)]
fn projection_egraph_alone(system: &str) -> Vec<Expr> {
    let p = projections(black_box(system));
    p.iter().map(|e| egraph_simplify(e, &EgraphConfig::default()).expr).collect()
}

/// Parsing the printed raw spherical projection onto e_theta (about 900 characters).
#[divan::bench]
fn parse_projection(b: Bencher) {
    let text = projections("spherical")[1].to_string();
    b.counter(divan::counter::BytesCount::new(text.len())).bench(|| parse(black_box(&text)).unwrap());
}

/// Printing the same expression as text.
#[divan::bench]
fn print_projection_text(b: Bencher) {
    let e = projections("spherical")[1].clone();
    b.bench(|| black_box(&e).to_string());
}

/// Printing the same expression as LaTeX.
#[divan::bench]
fn print_projection_latex(b: Bencher) {
    let e = projections("spherical")[1].clone();
    b.bench(|| motus::expr::to_latex(black_box(&e)));
}
