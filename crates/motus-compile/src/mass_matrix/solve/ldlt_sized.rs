//! LDLᵀ for `n` up to 16 with `n` a constant, row by row (left-looking): row `i` of `D Lᵀ` is
//! held in registers while each row above is subtracted from it, then stored once, where the
//! general loop (`ldlt_solve_any`, right-looking) loads and stores every trailing entry at
//! every pivot; `y` of `L y = f` and `x` stay in registers too. Each entry gets the same
//! operations in the same order as there (`a -= l_k u_k` for k = 0, 1, …, the same products),
//! so the same bits: only the loop order differs (tests/mass_matrix_solve.rs compares the bits
//! with the plain loop's at every n up to 20). Every loop has constant bounds, the row index a
//! constant too, so the compiler unrolls all of it (the n = 16 solve is straight-line code,
//! about 15 KB) and pairs the entries in SSE2 registers. n = 16, callgrind: about 6,750 → 3,620
//! instructions per solve.

use super::{NotPositiveDefinite, SINGULAR_RELATIVE};

/// `f::<N, I>(…)` for each row index `I` of a matrix up to 16 × 16, in the order given (an
/// index at or beyond `N` does nothing); `?` after each where the calls return a `Result`.
macro_rules! each_row {
    ($f:ident::<$n:ident> $args:tt; $($i:literal)*) => {
        $($f::<$n, $i> $args;)*
    };
}

macro_rules! each_row_or_fail {
    ($f:ident::<$n:ident> $args:tt; $($i:literal)*) => {
        $($f::<$n, $i> $args?;)*
    };
}

/// [`super::ldlt_solve_in_place`] for `n = N` (at most 16).
pub(super) fn ldlt_solve_sized<const N: usize>(
    m: &mut [f64],
    f: &mut [f64],
) -> Result<(), NotPositiveDefinite> {
    let rows = &mut m[..N * N].as_chunks_mut::<N>().0[..N];
    let f: &mut [f64; N] = (&mut f[..N]).try_into().expect("N entries");
    // the largest diagonal magnitude, NaN passed over as `f64::max` does (a NaN on the diagonal
    // fails its own pivot test), in one comparison per entry (`max` is three with its NaN test)
    let scale = (0..N).fold(0.0f64, |a, k| {
        let d = rows[k][k].abs();
        if d > a { d } else { a }
    });
    let tolerance = SINGULAR_RELATIVE * scale;
    // `f` through `y` of `L y = f` to `D⁻¹ y`, in registers
    let mut x = *f;
    each_row_or_fail!(factor_row::<N>(rows, &mut x, tolerance, scale); 0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15);
    // `Lᵀ x = D⁻¹ y` by the rows of `L`, last first
    each_row!(substitute_row::<N>(rows, &mut x); 15 14 13 12 11 10 9 8 7 6 5 4 3 2 1);
    *f = x;
    Ok(())
}

/// Row `I`: `u_Ij = M_Ij - sum_k l_Ik u_kj` for `j >= I` (k in order, `l_Ik = u_kI (1 / d_k)`,
/// as `ldlt_solve_any` computes it), its pivot tested and replaced by its reciprocal, the
/// `l_Ik` stored below the diagonal; then `y_I` (final: every row above has been taken out of
/// it) becomes `g_I = y_I (1 / d_I)`, and `g_I u_Ij` is taken out of each `y_j` below, the
/// general loop's products in its order.
#[inline(always)]
fn factor_row<const N: usize, const I: usize>(
    rows: &mut [[f64; N]],
    y: &mut [f64; N],
    tolerance: f64,
    scale: f64,
) -> Result<(), NotPositiveDefinite> {
    if I >= N {
        return Ok(());
    }
    // the row from the even column at or before the diagonal, so that its entries go in pairs
    // (the one before the diagonal, for an odd `I`, is computed and dropped)
    let first = I & !1;
    let (above, rest) = rows.split_at_mut(I);
    let row = &mut rest[0];
    let mut acc = *row;
    let mut last = 0.0;
    for (k, upper) in above.iter().enumerate() {
        // (`upper[k]` is `1 / d_k` since row k was factored)
        let l = upper[I] * upper[k];
        for j in first..N {
            acc[j] -= l * upper[j];
        }
        row[k] = l;
        last = l;
    }
    let pivot = acc[I];
    // (false for NaN, and for every pivot when the scale is infinite)
    if !(pivot > tolerance && tolerance.is_finite()) {
        return Err(NotPositiveDefinite { column: I, pivot, scale });
    }
    let r = 1.0 / pivot;
    acc[I] = r;
    let g = y[I] * r;
    y[I] = g;
    for j in I + 1..N {
        y[j] -= g * acc[j];
    }
    row[first..].copy_from_slice(&acc[first..]);
    if first < I {
        row[first] = last;
    }
    Ok(())
}

/// `x_j -= x_I l_Ij` for every `j < I`: row `I` of `L` (below the diagonal) out of the
/// unknowns before it.
#[inline(always)]
fn substitute_row<const N: usize, const I: usize>(rows: &[[f64; N]], x: &mut [f64; N]) {
    if I >= N {
        return;
    }
    let xi = x[I];
    for (xj, l) in x[..I].iter_mut().zip(&rows[I][..I]) {
        *xj -= xi * l;
    }
}
