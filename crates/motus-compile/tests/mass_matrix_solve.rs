//! The dense solves of `M x = f` (issue 13): LDLᵀ for a symmetric `M`, LU for the rest.
//!
//! The oracles are independent of either algorithm: the residual `f - M x` against the
//! backward-error scale `n eps (|M| |x| + |f|)` in maximum norms (what a backward-stable solve
//! guarantees, whatever the conditioning), and exact integer systems `M = A Aᵀ + n I`, `f = M x` (every
//! entry an integer below 2^53, so `f` is exact), whose `x` is known. Then the dispatch of
//! [`MassMatrixSystem`]: a symmetric `M` (the n-link pendulum's) goes to LDLᵀ, the same bits
//! in the interpreter and in native code; a symmetric `M` that is not positive definite at a
//! state falls back to LU (the same bits as LU), and a singular or NaN one is the same error.

use motus_compile::{MassMatrixSystem, NotPositiveDefinite, ldlt_solve_in_place, lu_solve_in_place};
use motus_expr::{Expr, Symbol, parse};

const EPS: f64 = f64::EPSILON;

/// Deterministic uniform numbers in `[0, 1)` (xorshift64*).
struct Random(u64);

impl Random {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// An integer in `[-k, k]`.
    fn int(&mut self, k: i64) -> f64 {
        ((self.next() * (2 * k + 1) as f64).floor() as i64 - k) as f64
    }
}

/// `A Aᵀ` (row-major) of an `n × cols` matrix `a` (row-major).
fn gram(n: usize, cols: usize, a: &[f64]) -> Vec<f64> {
    let mut m = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            m[i * n + j] = (0..cols).map(|k| a[i * cols + k] * a[j * cols + k]).sum();
        }
    }
    m
}

fn norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

/// `|f - M x| / (|M| |x| + |f|)` (maximum norms), in units of `n eps`: the normwise backward
/// error, which a stable solve keeps to a small multiple of 1 at any condition number.
fn backward_error(n: usize, m: &[f64], x: &[f64], f: &[f64]) -> f64 {
    let residual: Vec<f64> =
        (0..n).map(|i| f[i] - m[i * n..(i + 1) * n].iter().zip(x).map(|(a, b)| a * b).sum::<f64>()).collect();
    let size_m =
        (0..n).map(|i| m[i * n..(i + 1) * n].iter().map(|a| a.abs()).sum::<f64>()).fold(0.0, f64::max);
    norm(&residual) / (size_m * norm(x) + norm(f)) / (n as f64 * EPS)
}

/// LDLᵀ's `x` of `M x = f` (copies).
fn ldlt(n: usize, m: &[f64], f: &[f64]) -> Result<Vec<f64>, NotPositiveDefinite> {
    let (mut m, mut x) = (m.to_vec(), f.to_vec());
    ldlt_solve_in_place(n, &mut m, &mut x).map(|()| x)
}

/// LU's `x` of `M x = f` (copies).
fn lu(n: usize, m: &[f64], f: &[f64]) -> Vec<f64> {
    let (mut m, mut x, mut perm) = (m.to_vec(), f.to_vec(), vec![0; n]);
    lu_solve_in_place(n, &mut m, &mut x, &mut perm, 0.0).expect("regular");
    x
}

#[test]
fn ldlt_solves_exact_integer_systems() {
    let mut rng = Random(0x9e37_79b9_7f4a_7c15);
    let mut worst = 0.0f64;
    for n in (1..=16).chain(17..=20) {
        for _ in 0..20 {
            let a: Vec<f64> = (0..n * n).map(|_| rng.int(3)).collect();
            let mut m = gram(n, n, &a);
            for k in 0..n {
                m[k * n + k] += n as f64; // eigenvalues in [n, n + 9 n^2]: well conditioned
            }
            let want: Vec<f64> = (0..n).map(|_| rng.int(5)).collect();
            let f: Vec<f64> = (0..n).map(|i| (0..n).map(|j| m[i * n + j] * want[j]).sum()).collect();
            let x = ldlt(n, &m, &f).expect("positive definite");
            let error = x.iter().zip(&want).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            // condition number at most 1 + 9n: the forward error a few hundred eps at n = 16
            assert!(error <= 1e-12 * norm(&want).max(1.0), "n = {n}: x = {x:?}, want {want:?}");
            worst = worst.max(backward_error(n, &m, &x, &f));
        }
    }
    assert!(worst <= 2.0, "backward error {worst} n eps");
}

#[test]
fn ldlt_is_backward_stable_on_ill_conditioned_matrices() {
    let mut rng = Random(0x0123_4567_89ab_cdef);
    for n in 2..=16 {
        for condition in [1e4, 1e8, 1e11] {
            // A Aᵀ of an n × (n - 1) matrix is singular; plus delta I its condition number is
            // about |A Aᵀ| / delta
            let a: Vec<f64> = (0..n * (n - 1)).map(|_| rng.next() * 2.0 - 1.0).collect();
            let mut m = gram(n, n - 1, &a);
            let delta = norm(&m) / condition;
            for k in 0..n {
                m[k * n + k] += delta;
            }
            let f: Vec<f64> = (0..n).map(|_| rng.next() * 2.0 - 1.0).collect();
            let x = ldlt(n, &m, &f).unwrap_or_else(|e| panic!("n = {n}, condition {condition:e}: {e}"));
            let error = backward_error(n, &m, &x, &f);
            assert!(error <= 2.0, "n = {n}, condition {condition:e}: backward error {error} n eps");
            // LU's x is another backward-stable answer: the two differ by the conditioning
            let by_lu = lu(n, &m, &f);
            let gap = x.iter().zip(&by_lu).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            assert!(gap <= 100.0 * condition * n as f64 * EPS * norm(&by_lu), "n = {n}: {x:?} vs {by_lu:?}");
        }
    }
}

/// LDLᵀ as the plain right-looking loop, scalar: at pivot k every entry `(i, j)`, `j >= i > k`,
/// less `l_ik u_kj` with `l_ik = u_ki (1 / d_k)`, and `y_i` less `(y_k (1 / d_k)) u_ki`; then
/// `x = D⁻¹ y` less `x_i l_ij` for i from the last. [`ldlt_solve_in_place`]'s recurrence
/// (its documented products, in this order), so its bits, however its loops are arranged.
fn plain_ldlt(n: usize, m: &[f64], f: &[f64]) -> Vec<f64> {
    let (mut a, mut y) = (m.to_vec(), f.to_vec());
    let (mut r, mut l) = (vec![0.0; n], vec![0.0; n * n]);
    for k in 0..n {
        r[k] = 1.0 / a[k * n + k];
        let g = y[k] * r[k];
        for i in k + 1..n {
            let u = a[k * n + i];
            y[i] -= g * u;
            l[i * n + k] = u * r[k];
            for j in i..n {
                a[i * n + j] -= l[i * n + k] * a[k * n + j];
            }
        }
    }
    let mut x: Vec<f64> = (0..n).map(|k| y[k] * r[k]).collect();
    for i in (1..n).rev() {
        for j in 0..i {
            x[j] -= x[i] * l[i * n + j];
        }
    }
    x
}

#[test]
fn ldlt_has_the_bits_of_the_plain_loop_at_every_size() {
    // the sizes up to 16 have their own code (row by row, constant bounds), the rest the
    // general loop: both the plain loop's bits, odd and even sizes, any conditioning
    let mut rng = Random(0x3c6e_f372_fe94_f82b);
    for n in 1..=20 {
        for condition in [1e1, 1e4, 1e8, 1e11] {
            let a: Vec<f64> = (0..n * n).map(|_| rng.next() * 2.0 - 1.0).collect();
            let mut m = gram(n, n, &a);
            let delta = norm(&m) / condition;
            for k in 0..n {
                m[k * n + k] += delta;
            }
            let f: Vec<f64> = (0..n).map(|_| rng.next() * 2.0 - 1.0).collect();
            let x = ldlt(n, &m, &f).unwrap_or_else(|e| panic!("n = {n}, condition {condition:e}: {e}"));
            let want = plain_ldlt(n, &m, &f);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
            assert_eq!(bits(&x), bits(&want), "n = {n}, condition {condition:e}: {x:?} vs {want:?}");
        }
    }
}

#[test]
fn ldlt_refuses_what_is_not_positive_definite() {
    let refused = |n: usize, m: &[f64]| ldlt(n, m, &vec![1.0; n]).expect_err("not positive definite");
    // indefinite: a negative pivot, or a zero one before a positive
    let e = refused(2, &[1.0, 2.0, 2.0, 1.0]);
    assert_eq!((e.column, e.pivot), (1, -3.0));
    assert_eq!(refused(2, &[0.0, 1.0, 1.0, 0.0]).column, 0);
    assert_eq!(refused(1, &[-2.0]).pivot, -2.0);
    // singular: the second pivot cancels exactly; and a pivot 1e-14 of the scale
    assert_eq!(refused(2, &[1.0, 1.0, 1.0, 1.0]).column, 1);
    assert_eq!(refused(2, &[1.0, 0.0, 0.0, 1e-14]).column, 1);
    assert!(ldlt(2, &[1.0, 0.0, 0.0, 1e-12], &[1.0, 1.0]).is_ok(), "1e-12 of the scale is a pivot");
    // NaN on the diagonal or off it, an infinite entry
    assert!(refused(2, &[f64::NAN, 0.0, 0.0, 1.0]).pivot.is_nan());
    assert!(refused(3, &[1.0, 0.0, f64::NAN, 0.0, 1.0, 0.0, f64::NAN, 0.0, 1.0]).column == 2);
    assert_eq!(refused(2, &[f64::INFINITY, 0.0, 0.0, 1.0]).column, 0);
    assert_eq!(refused(2, &[1.0, f64::INFINITY, f64::INFINITY, 1.0]).column, 1);
    // and every n takes the same path (the sizes without a compiled copy too)
    for n in 1..=20 {
        for bad in 0..n {
            let mut m = vec![0.0; n * n];
            for k in 0..n {
                m[k * n + k] = if k == bad { -1.0 } else { 2.0 };
                if k + 1 < n {
                    (m[k * n + k + 1], m[(k + 1) * n + k]) = (0.5, 0.5);
                }
            }
            let e = refused(n, &m);
            assert_eq!(e.column, bad, "n = {n}: {e:?}");
            assert!(e.pivot < 0.0, "n = {n}: {e:?}");
        }
    }
}

fn s(name: &str) -> Symbol {
    Symbol::new(name)
}

fn p(text: &str) -> Expr {
    parse(text).unwrap_or_else(|e| panic!("{text}: {e:?}"))
}

/// The n-link pendulum's `M_jk = S_max(j,k) l_j l_k cos(phi_j - phi_k)` (tests/common/n_link.rs:
/// `m_i = 1 + 0.1 i`, `l_i = 1 - 0.05 i`, `S_i = m_i + … + m_n`), each entry and its mirror
/// one expression, with a forcing of its size.
fn n_link(n: usize) -> MassMatrixSystem {
    let mass = |i: usize| 1.0 + 0.1 * i as f64;
    let length = |i: usize| 1.0 - 0.05 * i as f64;
    let tail = |i: usize| (i..=n).map(mass).sum::<f64>();
    let m: Vec<Vec<Expr>> = (1..=n)
        .map(|j| {
            (1..=n)
                .map(|k| {
                    let (a, b) = (j.min(k), j.max(k));
                    p(&format!("{:?}*cos(phi{a} - phi{b})", tail(b) * length(a) * length(b)))
                })
                .collect()
        })
        .collect();
    let f: Vec<Expr> = (1..=n)
        .map(|j| p(&format!("-{:?}*sin(phi{j}) + phi{j}'^2*sin(phi{j} - phi{})", 9.81 * tail(j), j % n + 1)))
        .collect();
    let coordinates: Vec<Symbol> = (1..=n).map(|i| s(&format!("phi{i}"))).collect();
    MassMatrixSystem::new(&coordinates, &m, &f, &[], s("t"), &[]).expect("compiles")
}

fn n_link_states(n: usize, count: usize, rng: &mut Random) -> Vec<Vec<f64>> {
    (0..count).map(|_| (0..2 * n).map(|_| rng.next() * 6.0 - 3.0).collect()).collect()
}

#[test]
fn the_n_link_mass_matrix_is_solved_by_ldlt() {
    let mut rng = Random(0x5851_f42d_4c95_7f2d);
    for n in [1, 2, 3, 5, 8, 16] {
        let system = n_link(n);
        assert!(system.is_symmetric(), "n = {n}");
        let mut mf = vec![0.0; n * n + n];
        let mut dy = vec![0.0; 2 * n];
        for y in n_link_states(n, 30, &mut rng) {
            system.try_rhs(0.0, &y, &mut dy).expect("positive definite");
            let x: Vec<f64> = (0..n).map(|i| dy[2 * i + 1]).collect();
            system.mass_matrix_and_forcing(0.0, &y, &mut mf);
            let (m, f) = mf.split_at(n * n);
            let error = backward_error(n, m, &x, f);
            assert!(error <= 2.0, "n = {n}: backward error {error} n eps at {y:?}");
            let mut by_ldlt = f.to_vec();
            ldlt_solve_in_place(n, &mut m.to_vec(), &mut by_ldlt).expect("positive definite");
            assert_eq!(x, by_ldlt, "n = {n}: the system's solve is LDLᵀ");
            let by_lu = lu(n, m, f);
            let gap = x.iter().zip(&by_lu).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            assert!(gap <= 1e-9 * norm(&by_lu).max(1.0), "n = {n}: {x:?} vs LU {by_lu:?}");
        }
    }
}

#[cfg(feature = "jit")]
#[test]
fn native_and_interpreted_agree_on_the_n_link() {
    let mut rng = Random(0x2545_f491_4f6c_dd1d);
    for n in [3, 16] {
        let interpreted = n_link(n);
        let native = n_link(n).into_native().expect("native code");
        let (mut a, mut b) = (vec![0.0; 2 * n], vec![0.0; 2 * n]);
        for y in n_link_states(n, 50, &mut rng) {
            interpreted.try_rhs(0.0, &y, &mut a).expect("positive definite");
            native.try_rhs(0.0, &y, &mut b).expect("positive definite");
            assert_eq!(a, b, "n = {n} at {y:?}");
        }
    }
}

/// A system over `x`, `z` with `M` and `f` given as text.
fn two_by_two(m: [[&str; 2]; 2], f: [&str; 2]) -> MassMatrixSystem {
    let m: Vec<Vec<Expr>> = m.iter().map(|row| row.iter().map(|e| p(e)).collect()).collect();
    let f: Vec<Expr> = f.iter().map(|e| p(e)).collect();
    MassMatrixSystem::new(&[s("x"), s("z")], &m, &f, &[], s("t"), &[]).expect("compiles")
}

/// The system's `q''` at `y`, and LU's on the system's own `M` and `f` there.
fn with_lu(system: &MassMatrixSystem, y: &[f64]) -> ([f64; 2], [f64; 2]) {
    let mut dy = [0.0; 4];
    system.try_rhs(0.0, y, &mut dy).expect("regular");
    let mut mf = [0.0; 6];
    system.mass_matrix_and_forcing(0.0, y, &mut mf);
    let (m, f) = mf.split_at(4);
    let x = lu(2, m, f);
    ([dy[1], dy[3]], [x[0], x[1]])
}

#[test]
fn a_symmetric_matrix_that_is_not_positive_definite_is_solved_by_lu() {
    // indefinite where x > 1 (det = 1 - x^2), zero pivot at x = 0: LU's bits exactly
    let system = two_by_two([["1", "x"], ["x", "1"]], ["sin(x) + 2", "3"]);
    assert!(system.is_symmetric());
    for x in [0.5, 1.5, -3.0] {
        let (got, by_lu) = with_lu(&system, &[x, 0.0, 0.0, 0.0]);
        if x.abs() > 1.0 {
            assert_eq!(got, by_lu, "x = {x}: LU after LDLᵀ refused");
        } else {
            let gap = (got[0] - by_lu[0]).abs().max((got[1] - by_lu[1]).abs());
            assert!(gap <= 1e-14 * 10.0, "x = {x}: {got:?} vs {by_lu:?}");
        }
    }
    let zero = two_by_two([["x", "1"], ["1", "x"]], ["1", "2"]);
    let (got, by_lu) = with_lu(&zero, &[0.0, 0.0, 0.0, 0.0]);
    assert_eq!((got, by_lu), ([2.0, 1.0], [2.0, 1.0]));
    // and singular or NaN there: LU's error
    let mut dy = [0.0; 4];
    let err = system.try_rhs(0.5, &[1.0, 0.0, 0.0, 0.0], &mut dy).expect_err("singular at x = 1");
    assert_eq!((err.t, err.column, err.pivot), (0.5, 1, 0.0));
    let root = two_by_two([["sqrt(x)", "0"], ["0", "1"]], ["1", "1"]);
    assert!(root.is_symmetric());
    let err = root.try_rhs(0.0, &[-1.0, 0.0, 0.0, 0.0], &mut dy).expect_err("NaN");
    assert!(err.pivot.is_nan() && err.column == 0, "{err:?}");
    root.try_rhs(0.0, &[4.0, 0.0, 0.0, 0.0], &mut dy).expect("regular");
    assert_eq!(dy, [0.0, 0.5, 0.0, 1.0]);
}

#[test]
fn symmetry_is_read_from_the_expressions_or_their_normal_forms() {
    // the same normal form, not the same expression
    assert!(two_by_two([["2", "sin(2*x)"], ["2*sin(x)*cos(x)", "2"]], ["1", "1"]).is_symmetric());
    assert!(!two_by_two([["2", "sin(2*x)"], ["sin(x)*cos(x)", "2"]], ["1", "1"]).is_symmetric());
    assert!(!two_by_two([["2", "x"], ["z", "2"]], ["1", "1"]).is_symmetric());
    // the textbook double pendulum's rows are not scaled to symmetry
    assert!(!two_by_two([["2*x", "0.7*cos(x - z)"], ["1.1*cos(x - z)", "0.6"]], ["1", "1"]).is_symmetric());
}
