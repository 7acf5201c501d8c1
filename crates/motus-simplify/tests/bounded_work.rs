//! Bounded work (issue 11, item 5), shown by operation counts and sizes, never by wall time:
//! the normal form of a sum of N distinct symbols costs about N log N term operations, a power
//! whose expanded coefficients would be huge stays as written, and the simplifier's peak memory
//! on a 16,384-term sum stays small (it was 1.4 GB: the extraction key's text was built node by
//! node, quadratic on a chain of sums).

use motus_expr::normal::term_work;
use motus_expr::{Assumptions, Expr, Normalizer, parse};

fn sum_of_symbols(n: usize) -> Expr {
    Expr::add((0..n).map(|i| Expr::var(&format!("s{i}"))).collect())
}

/// Term operations of the normal form of `e`.
fn work_of(e: &Expr) -> (u64, Expr) {
    let real = Assumptions::real();
    let before = term_work();
    let normal = Normalizer::new(&real).normal_expr(e);
    (term_work() - before, normal)
}

#[test]
fn normal_form_of_long_sums_is_near_linear() {
    let (small, n_small) = (1_000usize, sum_of_symbols(1_000));
    let (large, n_large) = (100_000usize, sum_of_symbols(100_000));
    let (w_small, e_small) = work_of(&n_small);
    let (w_large, e_large) = work_of(&n_large);
    assert_eq!(e_small, n_small, "a sum of symbols is its own normal form");
    assert_eq!(e_large, n_large);
    // 100 times the terms: N log N is at most 100 * log(10^5)/log(10^3) < 170 times the work;
    // the former insertion into a sorted vector was 10,000 times
    let ratio = w_large as f64 / w_small as f64;
    eprintln!("{small} terms: {w_small}, {large} terms: {w_large} term operations ({ratio:.0}x)");
    assert!(w_small > 0, "work is counted");
    assert!(ratio < 200.0, "{ratio}x the work for 100x the terms");
    assert!(w_large < 100 * large as u64, "{w_large} operations for {large} terms");
}

#[test]
fn powers_with_huge_coefficients_stay_as_written() {
    let e = parse("(1e1000 + x)^64").expect("parses");
    let (w, normal) = work_of(&e);
    // expanded, each of 65 coefficients would have up to 213,000 bits; kept, the power is
    // one kernel
    assert_eq!(normal, e, "kept as written: {normal}");
    assert!(w < 1_000, "{w} term operations");
    // within the bound, powers are expanded as before
    let (_, small) = work_of(&parse("(2 + x)^3").expect("parses"));
    assert_eq!(small.to_string(), "x^3 + 6*x^2 + 12*x + 8");
    // a monomial of free kernels to a power beyond the expansion limit is multiplied out
    let (_, monomial) = work_of(&parse("(pi*x)^100/x^99").expect("parses"));
    assert_eq!(monomial.to_string(), "pi^100*x");
}

/// Peak resident memory of this process, from /proc (Linux): `VmHWM` in kB.
fn peak_rss_kb() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").expect("/proc/self/status");
    let line = status.lines().find(|l| l.starts_with("VmHWM:")).expect("VmHWM");
    line.split_whitespace().nth(1).and_then(|v| v.parse().ok()).expect("a number of kB")
}

#[test]
fn simplify_of_a_long_sum_stays_small_in_memory() {
    let e = sum_of_symbols(16_384);
    let s = motus_simplify::simplify(&e, &motus_simplify::Config::default());
    assert_eq!(s, e, "nothing to simplify");
    let peak = peak_rss_kb();
    // the whole test process, with the other tests of this file: far below the 1.4 GB the
    // quadratic key took
    assert!(peak < 400_000, "peak RSS {peak} kB");
}
