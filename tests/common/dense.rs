//! A dense linear solve for the tests of the mass-matrix form, written here (independent of
//! motus-compile's LU).

/// `x` solving `m x = f`, by Gaussian elimination with partial pivoting; `None` when a pivot
/// is below `1e-12` times the largest entry (singular at this point).
pub fn solve(mut m: Vec<Vec<f64>>, mut f: Vec<f64>) -> Option<Vec<f64>> {
    let n = f.len();
    let scale = m.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
    for k in 0..n {
        let p = (k..n).max_by(|&i, &j| m[i][k].abs().total_cmp(&m[j][k].abs()))?;
        if m[p][k].abs() <= 1e-12 * scale {
            return None;
        }
        m.swap(k, p);
        f.swap(k, p);
        for i in k + 1..n {
            let r = m[i][k] / m[k][k];
            let (upper, lower) = m.split_at_mut(i);
            for (x, pk) in lower[0][k..].iter_mut().zip(&upper[k][k..]) {
                *x -= r * pk;
            }
            f[i] -= r * f[k];
        }
    }
    let mut x = vec![0.0; n];
    for k in (0..n).rev() {
        let s: f64 = (k + 1..n).map(|j| m[k][j] * x[j]).sum();
        x[k] = (f[k] - s) / m[k][k];
    }
    Some(x)
}
