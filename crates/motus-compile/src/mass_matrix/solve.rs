//! The dense solves of `M x = f` in place, with no allocation: LU with partial pivoting for any
//! `M`, and LDLᵀ without pivoting for a symmetric `M` that is positive definite at the state
//! (the mass matrix of a kinetic energy), about half the work with no pivot search and no row
//! swap. Both are compiled once per `n` up to 16 (loop bounds known: the compiler unrolls the
//! short rows and drops their bounds checks; at n = 8 the loop overhead was most of the solve);
//! LDLᵀ there row by row with each row in registers (solve/ldlt_sized.rs, the same bits as the
//! general loop here, which takes the larger `n`).

use super::SingularMassMatrix;
use ldlt_sized::ldlt_solve_sized;

mod ldlt_sized;

/// A pivot at most this times the largest entry of `M` counts as zero: `M` is then singular
/// to the precision of its own entries (a few ulps per elimination step of a small matrix).
pub(super) const SINGULAR_RELATIVE: f64 = 1e-13;

/// The solve for each `n` up to 16 with `n` a constant, else the same code with `n` a variable.
macro_rules! sized {
    ($n:expr, $sized:ident $args:tt, $any:ident $any_args:tt) => {
        sized!(@ $n, $sized $args, $any $any_args, 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16)
    };
    (@ $n:expr, $sized:ident $args:tt, $any:ident $any_args:tt, $($k:literal)*) => {
        match $n {
            $($k => $sized::<$k> $args,)*
            _ => $any $any_args,
        }
    };
}

/// The dense `n × n` solve of `M x = f` in place: `m` (row-major) becomes its LU factors,
/// `f` becomes `x`. No allocation; `perm` is scratch of length `n`.
pub fn lu_solve_in_place(
    n: usize,
    m: &mut [f64],
    f: &mut [f64],
    perm: &mut [usize],
    t: f64,
) -> Result<(), SingularMassMatrix> {
    sized!(n, lu_solve_sized(m, f, perm, t), lu_solve_any(n, m, f, perm, t))
}

fn lu_solve_sized<const N: usize>(
    m: &mut [f64],
    f: &mut [f64],
    perm: &mut [usize],
    t: f64,
) -> Result<(), SingularMassMatrix> {
    lu_solve_any(N, m, f, perm, t)
}

#[inline(always)]
fn lu_solve_any(
    n: usize,
    m: &mut [f64],
    f: &mut [f64],
    perm: &mut [usize],
    t: f64,
) -> Result<(), SingularMassMatrix> {
    debug_assert!(m.len() == n * n && f.len() == n && perm.len() == n);
    let (m, f, perm) = (&mut m[..n * n], &mut f[..n], &mut perm[..n]);
    // the largest |entry| in four running maxima, which vectorise: `max` is exact, associative
    // and commutative (a NaN entry is passed over in any order), so this is the one-pass fold's
    // value
    let mut maxima = [0.0f64; 4];
    let quads = m.chunks_exact(4);
    let rest = quads.remainder();
    for quad in quads {
        for (acc, x) in maxima.iter_mut().zip(quad) {
            *acc = acc.max(x.abs());
        }
    }
    let scale =
        rest.iter().fold(maxima[0].max(maxima[1]).max(maxima[2].max(maxima[3])), |a, x| a.max(x.abs()));
    for (i, p) in perm.iter_mut().enumerate() {
        *p = i;
    }
    for k in 0..n {
        let mut p = k;
        let mut best = m[k * n + k].abs();
        for i in k + 1..n {
            let v = m[i * n + k].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        // (a NaN entry is no pivot either: `best <= ...` is false for NaN, so it is tested apart)
        if best <= SINGULAR_RELATIVE * scale || best.is_nan() || !scale.is_finite() {
            return Err(SingularMassMatrix { t, column: k, pivot: best, scale });
        }
        if p != k {
            for j in 0..n {
                m.swap(k * n + j, p * n + j);
            }
            f.swap(k, p);
            perm.swap(k, p);
        }
        if k + 1 == n {
            break; // no row below the last pivot
        }
        // rows by slices, not indices: no bounds check in the inner loop, which the compiler
        // then vectorises (the same operations on each entry, in the same order)
        let (top, below) = m.split_at_mut((k + 1) * n);
        let pivot_row = &top[k * n..];
        let pivot = pivot_row[k];
        let (f_top, f_below) = f.split_at_mut(k + 1);
        let fk = f_top[k];
        for (row, fi) in below.chunks_exact_mut(n).zip(f_below.iter_mut()) {
            let r = row[k] / pivot;
            row[k] = r;
            for (a, b) in row[k + 1..].iter_mut().zip(&pivot_row[k + 1..]) {
                *a -= r * b;
            }
            *fi -= r * fk;
        }
    }
    for k in (0..n).rev() {
        let row = &m[k * n..(k + 1) * n];
        let mut s = f[k];
        for (a, x) in row[k + 1..].iter().zip(&f[k + 1..]) {
            s -= a * x;
        }
        f[k] = s / row[k];
    }
    Ok(())
}

/// [`ldlt_solve_in_place`] met a pivot that is not positive: the symmetric `M` is not
/// positive definite to its precision (indefinite, singular, or with a NaN), and `m` and `f`
/// are spent. LU with partial pivoting on the same `M` decides whether it is singular.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error(
    "the symmetric matrix is not positive definite (pivot {pivot:e} of column {column}, largest diagonal entry {scale:e})"
)]
pub struct NotPositiveDefinite {
    pub column: usize,
    pub pivot: f64,
    /// The largest magnitude on the diagonal (the largest entry of a positive definite `M`).
    pub scale: f64,
}

/// `M x = f` in place for a symmetric `M` (row-major; only the diagonal and the upper
/// triangle are read), by `M = L D Lᵀ` without pivoting: `m` becomes `D Lᵀ` above the
/// diagonal, `L` below it and `D⁻¹` on it, `f` becomes `x`. Every pivot must exceed `1e-13`
/// times the largest diagonal entry (the largest entry of a positive definite matrix);
/// otherwise [`NotPositiveDefinite`], with `m` and `f` overwritten.
///
/// Each pivot's reciprocal is taken once (`n` divisions, the rest products), and both
/// substitutions go by columns (an update of independent entries per step, which
/// vectorises), not by dot products (a serial chain of subtractions per row).
pub fn ldlt_solve_in_place(n: usize, m: &mut [f64], f: &mut [f64]) -> Result<(), NotPositiveDefinite> {
    sized!(n, ldlt_solve_sized(m, f), ldlt_solve_any(n, m, f))
}

#[inline(always)]
fn ldlt_solve_any(n: usize, m: &mut [f64], f: &mut [f64]) -> Result<(), NotPositiveDefinite> {
    debug_assert!(m.len() == n * n && f.len() == n);
    let (m, f) = (&mut m[..n * n], &mut f[..n]);
    // (`max` passes over a NaN: a NaN on the diagonal fails its own pivot test below)
    let scale = (0..n).fold(0.0f64, |a, k| a.max(m[k * n + k].abs()));
    let tolerance = SINGULAR_RELATIVE * scale;
    for k in 0..n {
        let (top, below) = m.split_at_mut((k + 1) * n);
        let pivot_row = &mut top[k * n..];
        let pivot = pivot_row[k];
        // (false for NaN, and for every pivot when the scale is infinite)
        if !(pivot > tolerance && tolerance.is_finite()) {
            return Err(NotPositiveDefinite { column: k, pivot, scale });
        }
        let r = 1.0 / pivot;
        pivot_row[k] = r;
        let pivot_row = &*pivot_row;
        let (f_top, f_below) = f.split_at_mut(k + 1);
        let fk = f_top[k];
        // `f_i -= l_i f_k` for every row below at once, as `M_ki (f_k / pivot)`: one pass
        // over the pivot row
        subtract_multiple(f_below, &pivot_row[k + 1..], fk * r);
        // row i's multiplier `l_i` is M_ki / pivot (symmetry: the entry below the pivot is the
        // one to its right), stored in column k; the upper part j >= i of the row is what is
        // updated, from the even column at or before i so that the entries go in pairs (the
        // one entry before i holds nothing yet: column k is written after, any other at its
        // own step), and rows i, i + 1 (i even: the same first column) together, one load of
        // the pivot row's pair for both
        let mut rows = below.chunks_exact_mut(n);
        let mut i = k + 1;
        if i % 2 == 1
            && let Some(row) = rows.next()
        {
            let l = pivot_row[i] * r;
            subtract_multiple(&mut row[i - 1..], &pivot_row[i - 1..], l);
            row[k] = l;
            i += 1;
        }
        while let Some(first) = rows.next() {
            let l = pivot_row[i] * r;
            if let Some(second) = rows.next() {
                let l2 = pivot_row[i + 1] * r;
                subtract_multiples(&mut first[i..], &mut second[i..], &pivot_row[i..], l, l2);
                second[k] = l2;
            } else {
                subtract_multiple(&mut first[i..], &pivot_row[i..], l);
            }
            first[k] = l;
            i += 2;
        }
    }
    // `f` is `y` of `L y = f` (updated with the elimination); `Lᵀ x = D⁻¹ y` by the rows of `L`
    for (k, fk) in f.iter_mut().enumerate() {
        *fk *= m[k * n + k];
    }
    for i in (1..n).rev() {
        let (head, tail) = f.split_at_mut(i);
        subtract_multiple(head, &m[i * n..i * n + i], tail[0]);
    }
    Ok(())
}

/// `a -= s * b` entry by entry (`a` and `b` of one length, or the shorter one's), in pairs:
/// one SSE2 product and difference per pair on x86-64 (left to itself, the compiler keeps
/// these short rows of varying length scalar, or vectorises them behind run-time alias and
/// length checks that cost more than they save). The same two roundings on each entry as the
/// scalar `*x -= s * y` (no fused multiply-add), so the same bits everywhere.
#[inline(always)]
fn subtract_multiple(a: &mut [f64], b: &[f64], s: f64) {
    let len = a.len().min(b.len());
    let (a, b) = (&mut a[..len], &b[..len]);
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_loadu_pd, _mm_mul_pd, _mm_set1_pd, _mm_storeu_pd, _mm_sub_pd};
        let mut p = 0;
        // SAFETY: SSE2 is part of every x86-64 processor (the target's baseline); p + 1 < len,
        // the length of both slices, so the two entries at p are in bounds of each (unaligned
        // loads and stores need no alignment)
        unsafe {
            let multiple = _mm_set1_pd(s);
            while p + 1 < len {
                let x = _mm_loadu_pd(a.as_ptr().add(p));
                let y = _mm_loadu_pd(b.as_ptr().add(p));
                _mm_storeu_pd(a.as_mut_ptr().add(p), _mm_sub_pd(x, _mm_mul_pd(multiple, y)));
                p += 2;
            }
        }
        if p < len {
            a[p] -= s * b[p];
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    for (x, y) in a.iter_mut().zip(b) {
        *x -= s * y;
    }
}

/// [`subtract_multiple`] of one `b` from two rows, `a1 -= s1 * b` and `a2 -= s2 * b` (each
/// pair of `b` loaded once).
#[inline(always)]
fn subtract_multiples(a1: &mut [f64], a2: &mut [f64], b: &[f64], s1: f64, s2: f64) {
    let len = a1.len().min(a2.len()).min(b.len());
    let (a1, a2, b) = (&mut a1[..len], &mut a2[..len], &b[..len]);
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_loadu_pd, _mm_mul_pd, _mm_set1_pd, _mm_storeu_pd, _mm_sub_pd};
        let mut p = 0;
        // SAFETY: as in `subtract_multiple`, for the three slices of length len
        unsafe {
            let (m1, m2) = (_mm_set1_pd(s1), _mm_set1_pd(s2));
            while p + 1 < len {
                let y = _mm_loadu_pd(b.as_ptr().add(p));
                let x1 = _mm_loadu_pd(a1.as_ptr().add(p));
                let x2 = _mm_loadu_pd(a2.as_ptr().add(p));
                _mm_storeu_pd(a1.as_mut_ptr().add(p), _mm_sub_pd(x1, _mm_mul_pd(m1, y)));
                _mm_storeu_pd(a2.as_mut_ptr().add(p), _mm_sub_pd(x2, _mm_mul_pd(m2, y)));
                p += 2;
            }
        }
        if p < len {
            a1[p] -= s1 * b[p];
            a2[p] -= s2 * b[p];
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    for ((x1, x2), y) in a1.iter_mut().zip(a2.iter_mut()).zip(b) {
        *x1 -= s1 * y;
        *x2 -= s2 * y;
    }
}
