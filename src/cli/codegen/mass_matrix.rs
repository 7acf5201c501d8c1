//! `motus codegen --form mass-matrix`: the source of a mass-matrix system.
//!
//! - `mass_matrix_and_forcing(t, y, p, out)`: `out = [M row-major (n*n)…, f (n)…]` (with its
//!   `_prelude` / `_cached` parts, as every exported tape);
//! - `solve_mass_matrix(m, f)`: `M x = f` in place by LU with partial pivoting (`m` becomes
//!   its factors, `f` becomes `x`); 0, or 1 + the column without a pivot (a pivot at most
//!   1e-13 times the largest entry of `M`): singular;
//! - `rhs(t, y, p, dy)`: `dy = [q1', q1'', …]`, the two above on a stack buffer; the same
//!   status (on a singular `M`, `dy` is not written);
//! - `reactions(t, yq, p, out)` when there are reactions, over `yq = [y…, q''…]`.

use motus_compile::MassMatrixSystem;
use motus_expr::print::escape::{code_comment, visible};
use motus_model::motus_mechanics::MassMatrixForm;

/// The C helpers for `n` coordinates.
fn c_helpers(n: usize) -> String {
    format!(
        r#"
/* M x = f in place (M row-major {n}x{n}, overwritten by its LU factors; f becomes x), by LU
   with partial pivoting. Returns 0, or 1 + the column without a pivot (|pivot| <= 1e-13 *
   max |M_ij|): M is singular there. */
static int solve_mass_matrix(double *m, double *f) {{
  const int n = {n};
  double scale = 0.0;
  for (int i = 0; i < n * n; i++) scale = fmax(scale, fabs(m[i]));
  for (int k = 0; k < n; k++) {{
    int p = k;
    double best = fabs(m[k * n + k]);
    for (int i = k + 1; i < n; i++) {{
      if (fabs(m[i * n + k]) > best) {{ best = fabs(m[i * n + k]); p = i; }}
    }}
    if (!(best > 1e-13 * scale) || !isfinite(scale)) return 1 + k;
    if (p != k) {{
      for (int j = 0; j < n; j++) {{ double s = m[k * n + j]; m[k * n + j] = m[p * n + j]; m[p * n + j] = s; }}
      double s = f[k]; f[k] = f[p]; f[p] = s;
    }}
    for (int i = k + 1; i < n; i++) {{
      double r = m[i * n + k] / m[k * n + k];
      m[i * n + k] = r;
      for (int j = k + 1; j < n; j++) m[i * n + j] -= r * m[k * n + j];
      f[i] -= r * f[k];
    }}
  }}
  for (int k = n - 1; k >= 0; k--) {{
    double s = f[k];
    for (int j = k + 1; j < n; j++) s -= m[k * n + j] * f[j];
    f[k] = s / m[k * n + k];
  }}
  return 0;
}}

/* dy = [q1', q1'', ...] with q'' solving M q'' = f; the status of solve_mass_matrix (dy is
   not written when M is singular). */
int rhs(double t, const double *y, const double *p, double *dy) {{
  double buf[{len}];
  mass_matrix_and_forcing(t, y, p, buf);
  int status = solve_mass_matrix(buf, buf + {nn});
  if (status != 0) return status;
  for (int i = 0; i < {n}; i++) {{ dy[2 * i] = y[2 * i + 1]; dy[2 * i + 1] = buf[{nn} + i]; }}
  return 0;
}}
"#,
        nn = n * n,
        len = n * n + n
    )
}

/// The Rust helpers for `n` coordinates.
fn rust_helpers(n: usize) -> String {
    format!(
        r#"
/// `M x = f` in place (`m` row-major {n}x{n}, overwritten by its LU factors; `f` becomes `x`),
/// by LU with partial pivoting: `Err(column)` where no pivot exceeds 1e-13 times the largest
/// entry of `M` (singular).
pub fn solve_mass_matrix(m: &mut [f64], f: &mut [f64]) -> Result<(), usize> {{
    let n = {n};
    let scale = m.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    for k in 0..n {{
        let mut p = k;
        let mut best = m[k * n + k].abs();
        for i in k + 1..n {{
            if m[i * n + k].abs() > best {{
                best = m[i * n + k].abs();
                p = i;
            }}
        }}
        if !(best > 1e-13 * scale) || !scale.is_finite() {{
            return Err(k);
        }}
        if p != k {{
            for j in 0..n {{
                m.swap(k * n + j, p * n + j);
            }}
            f.swap(k, p);
        }}
        for i in k + 1..n {{
            let r = m[i * n + k] / m[k * n + k];
            m[i * n + k] = r;
            for j in k + 1..n {{
                m[i * n + j] -= r * m[k * n + j];
            }}
            f[i] -= r * f[k];
        }}
    }}
    for k in (0..n).rev() {{
        let mut s = f[k];
        for j in k + 1..n {{
            s -= m[k * n + j] * f[j];
        }}
        f[k] = s / m[k * n + k];
    }}
    Ok(())
}}

/// `dy = [q1', q1'', …]` with `q''` solving `M q'' = f`; `Err(column)` where `M` is singular
/// (`dy` not written).
pub fn rhs(t: f64, y: &[f64], p: &[f64], dy: &mut [f64]) -> Result<(), usize> {{
    let mut buf = [0.0f64; {len}];
    mass_matrix_and_forcing(t, y, p, &mut buf);
    let (m, f) = buf.split_at_mut({nn});
    solve_mass_matrix(m, f)?;
    for i in 0..{n} {{
        dy[2 * i] = y[2 * i + 1];
        dy[2 * i + 1] = f[i];
    }}
    Ok(())
}}
"#,
        nn = n * n,
        len = n * n + n
    )
}

/// The source of `form` (see the module's comment), with a header like the explicit form's.
pub fn source(model: &motus_model::Model, form: &MassMatrixForm, c: bool) -> anyhow::Result<String> {
    let system = MassMatrixSystem::from_form(form, model.problem.time, &model.parameters).map_err(|e| {
        anyhow::anyhow!("{}: cannot compile the mass matrix: {e}", visible(model.file.name()))
    })?;
    let export = |tape: &motus_compile::Tape, name: &str| -> anyhow::Result<String> {
        Ok(if c { tape.to_c_with_prelude(name)? } else { tape.to_rust_with_prelude(name)? })
    };
    let n = form.free_coordinates.len();
    let states: Vec<String> =
        form.free_coordinates.iter().flat_map(|q| [q.to_string(), q.derivative().to_string()]).collect();
    let accelerations: Vec<String> = form.accelerations().iter().map(|a| a.to_string()).collect();
    let mut header = vec![
        [model.name.as_str(), model.source.as_str()]
            .iter()
            .filter(|t| !t.is_empty())
            .copied()
            .collect::<Vec<_>>()
            .join(" "),
        format!("generated by motus {} from {}", env!("CARGO_PKG_VERSION"), model.file.name()),
        format!("mass-matrix form M*q'' = f, q'' = [{}]", accelerations.join(", ")),
        format!("y = [{}]", states.join(", ")),
    ];
    let params: Vec<String> = model.parameters.iter().map(|(p, v)| format!("{p} = {v:?}")).collect();
    header.push(format!("p = [{}]", params.join(", ")));
    header.push(format!("mass_matrix_and_forcing: out = [M row-major ({n}x{n}), f ({n})]"));
    let reactions: Vec<String> = form.reactions.iter().map(|r| r.name.to_string()).collect();
    if !reactions.is_empty() {
        header.push(format!(
            "reactions = [{}], over yq = [y, {}]",
            reactions.join(", "),
            accelerations.join(", ")
        ));
    }
    let mut s = String::new();
    for line in header {
        s.push_str(&format!("// {}\n", code_comment(&line)));
    }
    s.push('\n');
    s.push_str(&export(system.tape(), "mass_matrix_and_forcing")?);
    s.push_str(&if c { c_helpers(n) } else { rust_helpers(n) });
    if !reactions.is_empty() {
        s.push('\n');
        let mut r = export(system.reaction_tape(), "reactions")?;
        if c {
            r = r.replacen("#include <math.h>\n", "", 1);
        }
        s.push_str(&r);
    }
    Ok(s)
}
