//! `motus codegen --form mass-matrix`: the source of a mass-matrix system.
//!
//! - `mass_matrix_and_forcing(t, y, p, out)`: `out = [M row-major (n*n)…, f (n)…]` (with its
//!   `_prelude` / `_cached` parts, as every exported tape);
//! - `solve_mass_matrix(m, f)`: `M x = f` in place (`f` becomes `x`); 0, or 1 + the column
//!   without a pivot (a pivot at most 1e-13 times the largest entry of `M`): singular. By LU
//!   with partial pivoting (`m` becomes its factors); for a symmetric `M` (the mass matrix of a
//!   kinetic energy: `MassMatrixSystem::is_symmetric`) by `M = L D Lᵀ` without pivoting into a
//!   stack buffer, about half the work, `m` left as it is so that LU can decide where a pivot
//!   is not above 1e-13 times the largest diagonal entry (not positive definite, or singular),
//!   as `motus simulate` does;
//! - `rhs(t, y, p, dy)`: `dy = [q1', q1'', …]`, the two above on a stack buffer; the same
//!   status (on a singular `M`, `dy` is not written);
//! - `reactions(t, yq, p, out)` when there are reactions, over `yq = [y…, q''…]`.
//! - with `--jacobian`, `jacobian_terms(t, yq, p, g)` (codegen/jacobian.rs) and
//!   `jacobian(t, y, p, jac)`, which solves `M d(q'')/d y_j = G[.][j]` for every column.
//!
//! Every name carries the `--prefix`.

use super::{Exported, Generated, Target, about_model, parameter_line};
use motus_compile::MassMatrixSystem;
use motus_expr::print::escape::visible;
use motus_model::motus_mechanics::MassMatrixForm;

/// The C helpers for `n` coordinates, named by `target`: the LU solve, for a `symmetric` `M`
/// the LDLᵀ solve in front of it, and the right-hand side.
fn c_helpers(n: usize, target: &Target, symmetric: bool) -> String {
    let (solve, mmf, rhs) =
        (target.name("solve_mass_matrix"), target.name("mass_matrix_and_forcing"), target.name("rhs"));
    let lu = if symmetric { target.name("solve_mass_matrix_lu") } else { solve.clone() };
    let mut text = format!(
        r#"
/* M x = f in place (M row-major {n}x{n}, overwritten by its LU factors; f becomes x), by LU
   with partial pivoting. Returns 0, or 1 + the column without a pivot (|pivot| <= 1e-13 *
   max |M_ij|): M is singular there. */
static int {lu}(double *m, double *f) {{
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

"#
    );
    if symmetric {
        text.push_str(&format!(
            r#"
/* M x = f in place for a symmetric M (row-major {n}x{n}; its diagonal and upper triangle
   read), by M = L D L^T without pivoting into buffers on the stack, M left as it is: where a
   pivot is not above 1e-13 * max |M_ii| (M not positive definite at this state, or singular,
   or not finite), {lu} decides on the same M. The status of {lu}. */
static int {solve}(double *m, double *f) {{
  const int n = {n};
  double l[{nn}], d[{n1}], w[{n1}]; /* L below its unit diagonal, D, and L_jk D_k of row j (at
     least 1: C has no empty arrays) */
  double scale = 0.0;
  for (int i = 0; i < n; i++) scale = fmax(scale, fabs(m[i * n + i]));
  const double tolerance = 1e-13 * scale;
  for (int j = 0; j < n; j++) {{
    double pivot = m[j * n + j];
    for (int k = 0; k < j; k++) {{ w[k] = l[j * n + k] * d[k]; pivot -= l[j * n + k] * w[k]; }}
    if (!(pivot > tolerance) || !isfinite(tolerance)) return {lu}(m, f);
    d[j] = pivot;
    for (int i = j + 1; i < n; i++) {{
      double s = m[j * n + i];
      for (int k = 0; k < j; k++) s -= l[i * n + k] * w[k];
      l[i * n + j] = s / pivot;
    }}
  }}
  for (int i = 0; i < n; i++) {{
    double s = f[i];
    for (int k = 0; k < i; k++) s -= l[i * n + k] * f[k];
    f[i] = s;
  }}
  for (int i = n - 1; i >= 0; i--) {{
    double s = f[i] / d[i];
    for (int k = i + 1; k < n; k++) s -= l[k * n + i] * f[k];
    f[i] = s;
  }}
  return 0;
}}
"#,
            nn = (n * n).max(1),
            n1 = n.max(1)
        ));
    }
    text.push_str(&format!(
        r#"
/* dy = [q1', q1'', ...] with q'' solving M q'' = f; the status of {solve} (dy is
   not written when M is singular). */
int {rhs}(double t, const double *y, const double *p, double *dy) {{
  double buf[{buf_len}]; /* (at least 1: C has no empty arrays) */
  {mmf}(t, y, p, buf);
  int status = {solve}(buf, buf + {nn});
  if (status != 0) return status;
  for (int i = 0; i < {n}; i++) {{ dy[2 * i] = y[2 * i + 1]; dy[2 * i + 1] = buf[{nn} + i]; }}
  return 0;
}}
"#,
        nn = n * n,
        buf_len = (n * n + n).max(1)
    ));
    text
}

/// The Rust helpers for `n` coordinates, named by `target`, as the C ones.
fn rust_helpers(n: usize, target: &Target, symmetric: bool) -> String {
    let (solve, mmf, rhs) =
        (target.name("solve_mass_matrix"), target.name("mass_matrix_and_forcing"), target.name("rhs"));
    let (lu, visibility) =
        if symmetric { (target.name("solve_mass_matrix_lu"), "") } else { (solve.clone(), "pub ") };
    let mut text = format!(
        r#"
/// `M x = f` in place (`m` row-major {n}x{n}, overwritten by its LU factors; `f` becomes `x`),
/// by LU with partial pivoting: `Err(column)` where no pivot exceeds 1e-13 times the largest
/// entry of `M` (singular).
{visibility}fn {lu}(m: &mut [f64], f: &mut [f64]) -> Result<(), usize> {{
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

"#
    );
    if symmetric {
        text.push_str(&format!(
            r#"
/// `M x = f` in place for a symmetric `M` (`m` row-major {n}x{n}; its diagonal and upper
/// triangle read), by `M = L D Lᵀ` without pivoting into buffers on the stack, `m` left as it
/// is: where a pivot is not above 1e-13 times the largest diagonal entry (`M` not positive
/// definite at this state, or singular, or not finite), `{lu}` decides on the same `M`.
pub fn {solve}(m: &mut [f64], f: &mut [f64]) -> Result<(), usize> {{
    let n = {n};
    // L below its unit diagonal, D, and L_jk D_k of row j
    let (mut l, mut d, mut w) = ([0.0f64; {nn}], [0.0f64; {n}], [0.0f64; {n}]);
    let scale = (0..n).fold(0.0f64, |a, i| a.max(m[i * n + i].abs()));
    let tolerance = 1e-13 * scale;
    for j in 0..n {{
        let mut pivot = m[j * n + j];
        for k in 0..j {{
            w[k] = l[j * n + k] * d[k];
            pivot -= l[j * n + k] * w[k];
        }}
        if !(pivot > tolerance) || !tolerance.is_finite() {{
            return {lu}(m, f);
        }}
        d[j] = pivot;
        for i in j + 1..n {{
            let mut s = m[j * n + i];
            for k in 0..j {{
                s -= l[i * n + k] * w[k];
            }}
            l[i * n + j] = s / pivot;
        }}
    }}
    for i in 0..n {{
        let mut s = f[i];
        for k in 0..i {{
            s -= l[i * n + k] * f[k];
        }}
        f[i] = s;
    }}
    for i in (0..n).rev() {{
        let mut s = f[i] / d[i];
        for k in i + 1..n {{
            s -= l[k * n + i] * f[k];
        }}
        f[i] = s;
    }}
    Ok(())
}}
"#,
            nn = n * n
        ));
    }
    text.push_str(&format!(
        r#"
/// `dy = [q1', q1'', …]` with `q''` solving `M q'' = f`; `Err(column)` where `M` is singular
/// (`dy` not written).
pub fn {rhs}(t: f64, y: &[f64], p: &[f64], dy: &mut [f64]) -> Result<(), usize> {{
    let mut buf = [0.0f64; {len}];
    {mmf}(t, y, p, &mut buf);
    let (m, f) = buf.split_at_mut({nn});
    {solve}(m, f)?;
    for i in 0..{n} {{
        dy[2 * i] = y[2 * i + 1];
        dy[2 * i + 1] = f[i];
    }}
    Ok(())
}}
"#,
        nn = n * n,
        len = n * n + n
    ));
    text
}

/// The functions a `jacobian` calls and its own name, as `target` prefixes them: the solve, the
/// `M`-and-`f` filler, the terms `G`, the jacobian.
fn jacobian_names(target: &Target) -> [String; 4] {
    ["solve_mass_matrix", "mass_matrix_and_forcing", "jacobian_terms", "jacobian"]
        .map(|name| target.name(name))
}

/// The C `jacobian` for `n` coordinates: `q''` by the solve, then `G` over `yq`, then
/// `M X = G` column by column (`M` factored again for each: the helper solves in place).
fn c_jacobian(n: usize, target: &Target) -> String {
    let [solve, mmf, terms, jac] = jacobian_names(target);
    format!(
        r#"
/* jac[i*{ny} + j] = d dy_i / d y_j (row-major {ny}x{ny}): the rates' rows are unit rows, the
   accelerations' rows solve M d(q'')/d y_j = G[.][j] ({terms}). The status of
   {solve} (jac is not written when M is singular). */
int {jac}(double t, const double *y, const double *p, double *jac) {{
  double buf[{buf_len}], m[{m_len}], yq[{yq_len}], g[{g_len}], col[{n1}];
  {mmf}(t, y, p, buf);
  for (int i = 0; i < {nn}; i++) m[i] = buf[i];
  int status = {solve}(m, buf + {nn});
  if (status != 0) return status;
  for (int i = 0; i < {ny}; i++) yq[i] = y[i];
  for (int i = 0; i < {n}; i++) yq[{ny} + i] = buf[{nn} + i];
  {terms}(t, yq, p, g);
  for (int c = 0; c < {ny}; c++) {{
    {mmf}(t, y, p, buf);
    for (int i = 0; i < {n}; i++) col[i] = g[i * {ny} + c];
    status = {solve}(buf, col);
    if (status != 0) return status;
    for (int i = 0; i < {n}; i++) {{
      jac[(2 * i) * {ny} + c] = c == 2 * i + 1 ? 1.0 : 0.0;
      jac[(2 * i + 1) * {ny} + c] = col[i];
    }}
  }}
  return 0;
}}
"#,
        ny = 2 * n,
        nn = n * n,
        buf_len = (n * n + n).max(1),
        m_len = (n * n).max(1),
        yq_len = (3 * n).max(1),
        g_len = (2 * n * n).max(1),
        n1 = n.max(1),
    )
}

/// The Rust `jacobian`, as the C one.
fn rust_jacobian(n: usize, target: &Target) -> String {
    let [solve, mmf, terms, jac] = jacobian_names(target);
    format!(
        r#"
/// `jac[i*{ny} + j] = d dy_i / d y_j` (row-major {ny}x{ny}): the rates' rows are unit rows, the
/// accelerations' rows solve `M d(q'')/d y_j = G[.][j]` (`{terms}`); `Err(column)` where `M`
/// is singular (`jac` not written).
pub fn {jac}(t: f64, y: &[f64], p: &[f64], jac: &mut [f64]) -> Result<(), usize> {{
    let mut buf = [0.0f64; {len}];
    {mmf}(t, y, p, &mut buf);
    let (m, f) = buf.split_at_mut({nn});
    {solve}(m, f)?;
    let mut yq = [0.0f64; {yq_len}];
    yq[..{ny}].copy_from_slice(y);
    yq[{ny}..].copy_from_slice(f);
    let mut g = [0.0f64; {g_len}];
    {terms}(t, &yq, p, &mut g);
    for c in 0..{ny} {{
        {mmf}(t, y, p, &mut buf);
        let mut col = [0.0f64; {n}];
        for i in 0..{n} {{
            col[i] = g[i * {ny} + c];
        }}
        {solve}(&mut buf[..{nn}], &mut col)?;
        for i in 0..{n} {{
            jac[(2 * i) * {ny} + c] = if c == 2 * i + 1 {{ 1.0 }} else {{ 0.0 }};
            jac[(2 * i + 1) * {ny} + c] = col[i];
        }}
    }}
    Ok(())
}}
"#,
        ny = 2 * n,
        nn = n * n,
        len = n * n + n,
        yq_len = 3 * n,
        g_len = 2 * n * n,
    )
}

/// The source of `form` (see the module's comment), with a header like the explicit form's.
pub fn source(
    model: &motus_model::Model,
    form: &MassMatrixForm,
    target: &Target,
    with_jacobian: bool,
) -> anyhow::Result<Generated> {
    let system =
        MassMatrixSystem::from_form(form, model.problem.time, &model.parameter_values()).map_err(|e| {
            anyhow::anyhow!("{}: cannot compile the mass matrix: {e}", visible(model.file.name()))
        })?;
    let n = form.free_coordinates.len();
    let states: Vec<String> =
        form.free_coordinates.iter().flat_map(|q| [q.to_string(), q.derivative().to_string()]).collect();
    let accelerations: Vec<String> = form.accelerations().iter().map(|a| a.to_string()).collect();
    let mut g = Generated { about: about_model(model), ..Generated::default() };
    g.about.push(format!("mass-matrix form M*q'' = f, q'' = [{}]", accelerations.join(", ")));
    g.about.push(format!("y = [{}]", states.join(", ")));
    g.about.push(parameter_line(model));
    g.about.push(format!("mass_matrix_and_forcing: out = [M row-major ({n}x{n}), f ({n})]"));
    let reactions: Vec<String> = form.reactions.iter().map(|r| r.name.to_string()).collect();
    if !reactions.is_empty() {
        g.about.push(format!(
            "reactions = [{}], over yq = [y, {}]",
            reactions.join(", "),
            accelerations.join(", ")
        ));
    }
    g.sizes =
        vec![("N_STATES", 2 * n), ("N_PARAMETERS", model.parameters.len()), ("N_REACTIONS", reactions.len())];
    g.body.push_str(&target.export(system.tape(), "mass_matrix_and_forcing", true)?);
    g.tapes.push(Exported {
        name: target.name("mass_matrix_and_forcing"),
        cache_len: system.tape().prelude().len().max(1),
    });
    if target.c {
        g.body.push_str(&c_helpers(n, target, system.is_symmetric()));
        g.prototypes.push(format!(
            "int {}(double t, const double *y, const double *p, double *dy)",
            target.name("rhs")
        ));
    } else {
        g.body.push_str(&rust_helpers(n, target, system.is_symmetric()));
    }
    if !reactions.is_empty() {
        g.body.push('\n');
        g.body.push_str(&target.export(system.reaction_tape(), "reactions", false)?);
        g.tapes.push(Exported {
            name: target.name("reactions"),
            cache_len: system.reaction_tape().prelude().len().max(1),
        });
    }
    if with_jacobian {
        let tape = super::jacobian::mass_matrix_terms_tape(model, form)?;
        g.about.push(format!(
            "jacobian: jac[i*{ny} + j] = d dy_i / d y_j (row-major {ny}x{ny}); jacobian_terms: G over yq, row-major {n}x{ny}",
            ny = 2 * n
        ));
        g.body.push('\n');
        g.body.push_str(&target.export(&tape, "jacobian_terms", false)?);
        g.tapes
            .push(Exported { name: target.name("jacobian_terms"), cache_len: tape.prelude().len().max(1) });
        if target.c {
            g.body.push_str(&c_jacobian(n, target));
            g.prototypes.push(format!(
                "int {}(double t, const double *y, const double *p, double *jac)",
                target.name("jacobian")
            ));
        } else {
            g.body.push_str(&rust_jacobian(n, target));
        }
    }
    Ok(g)
}
