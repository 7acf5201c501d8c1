//! Analysis that scales (issue 11): the class of an N-particle spring chain decided exactly for
//! N up to 128 with work linear in N (operation counts, never time), and determinants by
//! fraction-free elimination with polynomially many products (quadratic for the chain's band) (the 2^n table is gone: N = 32
//! asked for 240 GB, N = 63 overflowed the capacity, N >= 64 wrapped `1 << n`).
//!
//! Oracles: the chain's eigenvalues in closed form, `μ_j = -4 (k/m) sin²(j π / (2 (N + 1)))`
//! with both ends fixed (all negative: infinitesimally stable), `μ_j = -4 (k/m) sin²(j π /
//! (2 N))`, `j = 0 … N-1`, with both ends free (`μ_0 = 0`: the free translation, a double root
//! λ = 0 with one eigenvector: unstable); the determinant of a tridiagonal matrix by its
//! three-term recurrence.

use motus_analysis::Class;
use motus_analysis::spectrum::classify_rational;
use motus_expr::linsolve::determinant;
use motus_expr::{Assumptions, BigRational, Expr, NormalForm, Normalizer};

const SIZES: [usize; 9] = [4, 12, 22, 32, 63, 64, 65, 66, 128];

fn q(n: i64) -> BigRational {
    BigRational::from_integer(n.into())
}

/// `K` of a line of `n` equal masses joined by springs, `k/m = w2`: each end fixed to a wall
/// or free.
fn chain(n: usize, w2: i64, fixed_ends: bool) -> Vec<Vec<BigRational>> {
    let mut k = vec![vec![q(0); n]; n];
    for i in 0..n {
        let springs = if fixed_ends { 2 } else { i64::from(i > 0) + i64::from(i + 1 < n) };
        k[i][i] = q(-springs * w2);
        if i + 1 < n {
            k[i][i + 1] = q(w2);
            k[i + 1][i] = q(w2);
        }
    }
    k
}

/// The class the closed-form eigenvalues give: all `μ < 0` and distinct (the sines are distinct
/// on `(0, π/2]`) is infinitesimally stable; a `μ = 0` is a double root λ = 0 with one
/// eigenvector (unstable); a `μ > 0` a real root λ > 0 (unstable).
fn oracle(n: usize, w2: f64, fixed_ends: bool) -> Class {
    let mu: Vec<f64> = if fixed_ends {
        (1..=n)
            .map(|j| -4.0 * w2 * (j as f64 * std::f64::consts::PI / (2.0 * (n as f64 + 1.0))).sin().powi(2))
            .collect()
    } else {
        (0..n)
            .map(|j| -4.0 * w2 * (j as f64 * std::f64::consts::PI / (2.0 * n as f64)).sin().powi(2))
            .collect()
    };
    // the closed form's zero is exact (j = 0, sin 0); the others are far from zero
    if mu.iter().any(|m| *m >= -1e-9 * w2.abs()) { Class::Unstable } else { Class::InfinitesimallyStable }
}

#[test]
fn chain_classes_are_exact_with_linear_work() {
    let mut compared = 0;
    for n in SIZES {
        let p = vec![vec![q(0); n]; n];
        for fixed_ends in [true, false] {
            let exact = classify_rational(&chain(n, 500, fixed_ends), &p);
            assert_eq!(
                exact.class,
                Some(oracle(n, 500.0, fixed_ends)),
                "N = {n}, fixed ends {fixed_ends}: {exact:?}"
            );
            // bounded work: a few rational operations per particle (symmetriser, K W, one
            // elimination step per coordinate), whatever N
            assert!(exact.operations <= 12 * n, "N = {n}: {} operations", exact.operations);
            compared += 1;
        }
        // springs of negative stiffness: every μ > 0, real roots λ > 0
        let exact = classify_rational(&chain(n, -500, true), &p);
        assert_eq!(exact.class, Some(Class::Unstable), "N = {n}: {exact:?}");
        assert!(exact.reason.contains("λ > 0"), "{}", exact.reason);
        compared += 1;
    }
    assert_eq!(compared, 3 * SIZES.len());
}

#[test]
fn what_the_exact_method_does_not_decide_is_said() {
    let n = 5;
    // damping
    let mut p = vec![vec![q(0); n]; n];
    p[0][0] = q(-1);
    let exact = classify_rational(&chain(n, 500, true), &p);
    assert_eq!(exact.class, None);
    // a circulatory (non-symmetrisable) coupling: K_01 K_10 < 0
    let mut k = chain(n, 500, true);
    k[0][1] = q(-500);
    let exact = classify_rational(&k, &vec![vec![q(0); n]; n]);
    assert_eq!(exact.class, None, "{exact:?}");
    assert!(exact.reason.contains("not decided"), "{}", exact.reason);
}

/// Unequal masses: `K = -M^-1 S` is not symmetric, `K W` is for `W = M^-1`.
#[test]
fn unequal_masses_are_symmetrised() {
    let n = 40;
    let mut k = chain(n, 1, true);
    for (i, row) in k.iter_mut().enumerate() {
        let m = q(1 + (i as i64 % 7));
        for x in row.iter_mut() {
            *x = &*x / &m;
        }
    }
    let exact = classify_rational(&k, &vec![vec![q(0); n]; n]);
    assert_eq!(exact.class, Some(Class::InfinitesimallyStable), "{exact:?}");
}

/// `det` of the tridiagonal `(a, b)` matrix of size `n` by fraction-free elimination, against
/// the recurrence `D_n = a D_(n-1) - b² D_(n-2)`, with products quadratic in `n` (Bareiss
/// scales every nonzero entry below the pivot at each step: `O(n^3)` dense, `O(n^2)` for a band).
#[test]
fn tridiagonal_determinants_take_linear_work() {
    let assumptions = Assumptions::default();
    for n in SIZES {
        let (a, b) = (q(-2) + BigRational::new(1.into(), 3.into()), q(1));
        let mut nz = Normalizer::new(&assumptions);
        let entry = |x: &BigRational| NormalForm::constant(x.clone());
        let m: Vec<Vec<NormalForm>> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| match i.abs_diff(j) {
                        0 => entry(&a),
                        1 => entry(&b),
                        _ => entry(&q(0)),
                    })
                    .collect()
            })
            .collect();
        let (det, products) = determinant(&mut nz, m);
        let (mut d0, mut d1) = (q(1), a.clone());
        for _ in 1..n {
            let d2 = &a * &d1 - &b * &b * &d0;
            d0 = d1;
            d1 = d2;
        }
        assert_eq!(det.as_constant(), Some(d1), "N = {n}");
        assert!(products <= 3 * n * n, "N = {n}: {products} products");
    }
}

/// A symbolic determinant (the characteristic polynomial of a chain of 3 in `λ`, `k`, `m`)
/// against its expansion by hand.
#[test]
fn symbolic_determinant_of_a_chain_of_three() {
    let assumptions = Assumptions::default();
    let mut nz = Normalizer::new(&assumptions);
    let e = |s: &str| motus_expr::parse(s).unwrap();
    let text = [["l^2 + 2*k/m", "-k/m", "0"], ["-k/m", "l^2 + 2*k/m", "-k/m"], ["0", "-k/m", "l^2 + 2*k/m"]];
    let m: Vec<Vec<NormalForm>> =
        text.iter().map(|r| r.iter().map(|x| nz.normalize(&e(x))).collect()).collect();
    let (det, _) = determinant(&mut nz, m);
    // a^3 - 2 a b^2 with a = l^2 + 2k/m, b = k/m
    let want = e("(l^2 + 2*k/m)^3 - 2*(l^2 + 2*k/m)*(k/m)^2");
    let diff = Expr::add(vec![det.to_expr(), -want]);
    assert!(nz.normalize(&diff).is_zero(), "{}", det.to_expr());
    // and at a point, numerically (an oracle apart from the normal form)
    let at = |s: motus_expr::Symbol| match s.name() {
        "l" => Some(0.7),
        "k" => Some(3.0),
        "m" => Some(0.4),
        _ => None,
    };
    let (a, b) = (0.49 + 2.0 * 3.0 / 0.4, 3.0 / 0.4);
    let v = det.to_expr().eval(&at).unwrap();
    assert!((v - (a * a * a - 2.0 * a * b * b)).abs() < 1e-9 * v.abs());
}
