//! The sums over a step's stages and the dense-output polynomial, unrolled for a known number
//! of components and vectorised over the components otherwise.

use crate::tableau::Row;

/// Components interpolated side by side, in registers, for any number of components.
const BLOCK: usize = 8;

/// `out = Σ_j a_j k_j` over the nonzero coefficients of `row`; stage `j` of `k` is
/// `k[j * n..(j + 1) * n]`. Inlined for a known size, so that a constant `row` unrolls (see
/// `Tableau`); for any size (`N = 0`, large systems, where the loops over the components
/// dominate) one function for every stage.
#[inline(always)]
pub(super) fn sum_into<const N: usize>(k: &[f64], row: Row, out: &mut [f64]) {
    if N == 0 { sum_any(k, row, None, out) } else { sum_block::<N>(k, N, 0, row, None, out) }
}

/// `out = y + h Σ_j a_j k_j` (see `sum_into`).
#[inline(always)]
pub(super) fn combine<const N: usize>(y: &[f64], k: &[f64], h: f64, row: Row, out: &mut [f64]) {
    if N == 0 { sum_any(k, row, Some((y, h)), out) } else { sum_block::<N>(k, N, 0, row, Some((y, h)), out) }
}

/// `sum_into` or `combine` for any number of components: stage by stage over all components
/// (so the loops vectorise), four stages a pass, so that `out` is loaded and stored once per
/// four terms rather than per term; each component's sum keeps the row's order,
/// `((o + a_1 k_1) + a_2 k_2) + …`.
#[inline(never)]
pub(super) fn sum_any(k: &[f64], row: Row, base: Option<(&[f64], f64)>, out: &mut [f64]) {
    let n = out.len();
    let stage = |j: usize| &k[j * n..j * n + n];
    let Some((&(j0, a0), rest)) = row.split_first() else {
        out.fill(0.0);
        return add_base(base, out);
    };
    for (o, x) in out.iter_mut().zip(stage(j0)) {
        *o = a0 * x;
    }
    for group in rest.chunks(4) {
        match *group {
            [(j1, a1), (j2, a2), (j3, a3), (j4, a4)] => {
                let xs = stage(j1).iter().zip(stage(j2)).zip(stage(j3)).zip(stage(j4));
                for (o, (((x1, x2), x3), x4)) in out.iter_mut().zip(xs) {
                    *o = *o + a1 * x1 + a2 * x2 + a3 * x3 + a4 * x4;
                }
            }
            [(j1, a1), (j2, a2), (j3, a3)] => {
                let xs = stage(j1).iter().zip(stage(j2)).zip(stage(j3));
                for (o, ((x1, x2), x3)) in out.iter_mut().zip(xs) {
                    *o = *o + a1 * x1 + a2 * x2 + a3 * x3;
                }
            }
            [(j1, a1), (j2, a2)] => {
                for (o, (x1, x2)) in out.iter_mut().zip(stage(j1).iter().zip(stage(j2))) {
                    *o = *o + a1 * x1 + a2 * x2;
                }
            }
            [(j1, a1)] => {
                for (o, x1) in out.iter_mut().zip(stage(j1)) {
                    *o += a1 * x1;
                }
            }
            _ => unreachable!("chunks of 1 to 4"),
        }
    }
    add_base(base, out);
}

/// `out = y + h out` for `combine`.
#[inline(always)]
pub(super) fn add_base(base: Option<(&[f64], f64)>, out: &mut [f64]) {
    if let Some((y, h)) = base {
        for (o, y) in out.iter_mut().zip(y) {
            *o = y + h * *o;
        }
    }
}

/// Components `at..at + B` of `Σ_j a_j k_j` (plus `y + h ·` the sum, with `base`), `n`
/// components a stage. The `B` sums are kept in registers over the whole row (stored once, not
/// after every term) and are independent, so they run side by side; each is still
/// `((a_0 k_0 + a_1 k_1) + a_2 k_2) + …` in the row's order.
#[inline(always)]
pub(super) fn sum_block<const B: usize>(
    k: &[f64],
    n: usize,
    at: usize,
    row: Row,
    base: Option<(&[f64], f64)>,
    out: &mut [f64],
) {
    // One bounds check for the whole row: the stages it reads, cut to the last one it reads
    // (a constant for a constant row), so that the terms' own checks fold away.
    let extent = row.iter().fold(0, |last, &(j, _)| last.max(j + 1));
    let k = &k[..extent * n];
    assert!(at + B <= n);
    let mut acc = [0.0; B];
    if let Some((&(j0, a0), rest)) = row.split_first() {
        for (sum, x) in acc.iter_mut().zip(&k[j0 * n + at..][..B]) {
            *sum = a0 * x;
        }
        for &(j, a) in rest {
            for (sum, x) in acc.iter_mut().zip(&k[j * n + at..][..B]) {
                *sum += a * x;
            }
        }
    }
    let out = &mut out[at..at + B];
    match base {
        None => out.copy_from_slice(&acc),
        Some((y, h)) => {
            for ((o, y), a) in out.iter_mut().zip(&y[at..at + B]).zip(acc) {
                *o = y + h * a;
            }
        }
    }
}

/// The dense output at `s ∈ [0, 1]`: `y(t + s h) = y + s (F0 + (1-s) (F1 + s (F2 + (1-s) (F3 + …))))`
/// for every component, `F_i` of component `m` at `f[i * n + m]` (coefficient-major, so that the
/// components are evaluated side by side). `F0 = y1 - y0`, `F1 = h f0 - F0`, `F2 = F0 - h f1 - F1`
/// make the cubic Hermite interpolant; the rest are the method's (Hairer's `contd8` and
/// `contd5`). Evaluated regrouped by pairs, `s Σ_j p^j (F_2j + (1-s) F_2j+1)` with `p = s (1-s)`,
/// a chain half as long.
#[inline(always)]
pub(super) fn interpolate<const N: usize, const NF: usize>(f: &[f64], y: &[f64], s: f64, out: &mut [f64]) {
    let n = dim::<N>(y.len());
    if N != 0 {
        return interpolate_block::<N, NF>(f, y, n, 0, s, out);
    }
    let whole = n - n % BLOCK;
    for at in (0..whole).step_by(BLOCK) {
        interpolate_block::<BLOCK, NF>(f, y, n, at, s, out);
    }
    for at in whole..n {
        interpolate_block::<1, NF>(f, y, n, at, s, out);
    }
}

/// Components `at..at + B` of `interpolate`, the sums in registers (see `sum_block`).
#[inline(always)]
pub(super) fn interpolate_block<const B: usize, const NF: usize>(
    f: &[f64],
    y: &[f64],
    n: usize,
    at: usize,
    s: f64,
    out: &mut [f64],
) {
    // One bounds check for all the coefficients (see `sum_block`).
    let f = &f[..NF * n];
    assert!(at + B <= n);
    let (s1, p) = (1.0 - s, s * (1.0 - s));
    let mut acc = [0.0; B];
    for j in (0..NF.div_ceil(2)).rev() {
        let even = &f[2 * j * n + at..][..B];
        if 2 * j + 1 < NF {
            let odd = &f[(2 * j + 1) * n + at..][..B];
            for ((sum, e), d) in acc.iter_mut().zip(even).zip(odd) {
                *sum = e + s1 * d + p * *sum;
            }
        } else {
            for (sum, e) in acc.iter_mut().zip(even) {
                *sum = e + p * *sum;
            }
        }
    }
    for ((o, y), a) in out[at..at + B].iter_mut().zip(&y[at..at + B]).zip(acc) {
        *o = y + s * a;
    }
}

/// The polynomial part of the dense output of one component with coefficients `f` (as the
/// stepper evaluates it), for the tests of the tableaus.
#[cfg(test)]
pub(crate) fn dense_increment(f: &[f64], s: f64) -> f64 {
    let mut out = [0.0];
    match f.len() {
        7 => interpolate::<1, 7>(f, &[0.0], s, &mut out),
        4 => interpolate::<1, 4>(f, &[0.0], s, &mut out),
        nf => unreachable!("no pair has {nf} dense-output coefficients"),
    }
    out[0]
}

/// The dimension of a solve specialised to `N` components, or of any size for `N = 0`: with
/// `N` known, the loops over components unroll (most systems of motus have 2 to 8 states).
#[inline(always)]
pub(super) fn dim<const N: usize>(len: usize) -> usize {
    if N == 0 { len } else { N }
}
