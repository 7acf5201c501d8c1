//! The mass-matrix form of the equations of motion: `M(q, t) q'' = f(q, q', t)`, with the
//! reactions as expressions of `q''` and the state.
//!
//! The explicit solve ([`crate::derive`]) eliminates every unknown exactly; when every
//! acceleration depends on every other (an n-link pendulum) its results grow steeply with the
//! number of coordinates. Here only the reactions are eliminated: the Newton–Euler components
//! are rows linear in the reactions `R` and the accelerations `q''` (which stay symbols of the
//! right sides). Fraction-free elimination over the reaction columns (`row_i <- p*row_i -
//! f*row_p`, no division) leaves rows `0 = f - M q''` that are defined wherever the components
//! are: dividing by a pivot that vanishes somewhere (the Cartesian pendulum's `x/l`) would
//! trade such points away. Each reaction is read off the component along it: the projection
//! of the rows on the reaction's column `a_k` gives `R_k = a_k . b / |a_k|^2` when the columns
//! are orthogonal (`|a_k|^2` vanishes only where the reaction has no direction); otherwise
//! Gauss–Jordan elimination divides by pivots, constant ones first. A numeric solve of the small dense system at each call
//! (motus-compile's `MassMatrixSystem`) then gives `q''`; an `M` singular at every state (a
//! redundant coordinate) is refused as `Underdetermined` first (`rank.rs`).

use std::borrow::Cow;
use std::cell::RefCell;
use std::collections::HashMap;
use std::sync::OnceLock;

use motus_expr::linsolve::{self, Row};
use motus_expr::{Expr, NormalForm, Normalizer, Symbol};
use motus_simplify::{Config, simplify_with};

use crate::MechanicsError;
use crate::dynamics::{Component, DeriveError, Problem, Reaction, components_of, problem_kinematics};
use crate::relative_angles::written_relative_to;

mod kernels;
mod projection;
mod rank;
mod tree;
mod turning;

/// `M` and `f` row by row, and the reactions' values.
type MatrixAndReactions = (Vec<(Vec<NormalForm>, NormalForm)>, Vec<NormalForm>);

/// `M(q, t) q'' = f(q, q', t)`, and the reactions as expressions of `q''`, `q`, `q'`, `t`.
#[derive(Clone, Debug)]
pub struct MassMatrixForm {
    /// The free coordinates `q`, in order: column `j` of `M` multiplies `q_j''`.
    pub free_coordinates: Vec<Symbol>,
    /// `M`, row by row (`mass_matrix[i][j]` multiplies `q_j''` in equation `i`; the equations
    /// are the components without a reaction after the elimination, in component order).
    pub mass_matrix: Vec<Vec<Expr>>,
    /// `f`, one entry per row of `M`.
    pub forcing: Vec<Expr>,
    /// Each reaction, as an expression that may name the accelerations `q''`.
    pub reactions: Vec<Reaction>,
    /// The scalar equations before the elimination ([`MassMatrixForm::components`]).
    components: Components,
}

/// The Newton–Euler components, made when first asked for (`--trace`) when the form did not
/// need them (the tree of per-particle pieces, tree.rs: at 16 links they were a sixth of the
/// derivation).
#[derive(Clone, Debug)]
struct Components {
    made: OnceLock<Vec<Component>>,
    /// The problem to make them from, when not made yet.
    problem: Option<Box<Problem>>,
}

impl MassMatrixForm {
    /// The scalar equations before the elimination, in particle and basis order.
    pub fn components(&self) -> &[Component] {
        self.components.made.get_or_init(|| {
            let problem = self.components.problem.as_ref().expect("a problem for components not made");
            let mut nz = Normalizer::new(&problem.assumptions);
            // (the same steps as the derivation, which succeeded: the kinematics and every
            // particle's loads were made by it, and the tree form has no constraint rows)
            problem_kinematics(problem, &mut nz)
                .and_then(|(free, all)| components_of(problem, &free, &all, &mut nz))
                .expect("the components of a derived problem")
        })
    }

    /// The accelerations `q''`, in the order of the columns of `M`.
    pub fn accelerations(&self) -> Vec<Symbol> {
        self.free_coordinates.iter().map(|q| q.derivative().derivative()).collect()
    }

    /// The sum of the operation counts of `M`, `f` and the reactions (the size measure of
    /// `Expr::operation_count`).
    pub fn operation_count(&self) -> usize {
        self.mass_matrix.iter().flatten().chain(&self.forcing).map(Expr::operation_count).sum::<usize>()
            + self.reactions.iter().map(|r| r.expr.operation_count()).sum::<usize>()
    }

    /// Whether every acceleration is alone in its row (`M` diagonal): then `q_i'' = f_i/M_ii`
    /// and the explicit form is no larger.
    pub fn is_diagonal(&self) -> bool {
        self.mass_matrix
            .iter()
            .enumerate()
            .all(|(i, row)| row.iter().enumerate().all(|(j, m)| i == j || m.is_zero()))
    }
}

/// Derive the mass-matrix form of `problem`.
pub fn derive_mass_matrix(problem: &Problem) -> Result<MassMatrixForm, DeriveError> {
    let mut nz = Normalizer::new(&problem.assumptions);
    let (free, kinematics) = problem_kinematics(problem, &mut nz)?;
    let accelerations: Vec<Symbol> = free.iter().map(|q| q.derivative().derivative()).collect();
    let reactions = &problem.unknowns;
    let diff =
        |e: &Expr, u: Symbol| e.diff(u).map_err(|err| MechanicsError::Differentiation(err.to_string()));

    let cfg = Config { iter_limit: 0, ..Config::with_assumptions(problem.assumptions.clone()) };
    // each distinct value simplified once: `M` is symmetric (`M_uv` and `M_vu` are one normal
    // form, so one simplification; the simplifier is deterministic, so the same output), and
    // the simplification is most of a large derivation
    let memo: RefCell<HashMap<Expr, Expr>> = RefCell::new(HashMap::new());
    // (with the derivation's normaliser: the values come from it, normalised)
    let simplified = |nz: &mut Normalizer<'_>, e: &Expr| {
        if let Some(x) = memo.borrow().get(e) {
            return x.clone();
        }
        let x = simplify_with(nz, e, &cfg);
        memo.borrow_mut().insert(e.clone(), x.clone());
        x
    };
    let factored_cfg = Config { presentation: false, ..cfg.clone() };
    let factored = |nz: &mut Normalizer<'_>, x: &Expr| simplify_with(nz, x, &factored_cfg);
    // a tree of particles placed one relative to another: from per-particle pieces (tree.rs)
    if let Some(t) = tree::tree_form(problem, &kinematics, &mut nz, &free, &factored, &simplified)? {
        let later = Components { made: OnceLock::new(), problem: Some(Box::new(problem.clone())) };
        return finish(problem, free, later, &accelerations, (t.mass_matrix, t.forcing, t.reactions));
    }
    let components = components_of(problem, &free, &kinematics, &mut nz)?;
    // rows over the reaction columns; the right side keeps the accelerations as symbols
    let mut rows: Vec<Row<'static>> = Vec::with_capacity(components.len());
    for c in &components {
        let e = &c.lhs - c.rhs();
        let symbols = e.symbols();
        let present: Vec<Symbol> = reactions
            .iter()
            .chain(&accelerations)
            .copied()
            .filter(|u| symbols.binary_search(u).is_ok())
            .collect();
        // linear in the reactions and the accelerations together (as the explicit solve asks)
        let mut coeffs = vec![None; reactions.len()];
        for u in &present {
            let d = diff(&e, *u)?;
            for v in &present {
                if !nz.normalize(&diff(&d, *v)?).is_zero() {
                    return Err(DeriveError::NotLinear {
                        unknown: *v,
                        at: c.at(),
                        equation: format!("{} = {}", c.lhs, c.rhs()),
                    });
                }
            }
            if let Some(k) = reactions.iter().position(|r| r == u) {
                coeffs[k] = Some(nz.normalize(&d));
            }
        }
        let rest = reactions.iter().fold(e, |acc, r| acc.subs(*r, &Expr::zero()));
        rows.push(Row { coeffs, rhs: Cow::Owned(nz.normalize(&-rest)) });
    }
    // linked particles: one row per coordinate, by the partial velocities (projection.rs)
    let (mass_matrix, forcing, reaction_exprs): (Vec<Vec<Expr>>, Vec<Expr>, Vec<Expr>) =
        match projection::project(problem, &mut nz, &rows, &free, reactions)? {
            Some(p) => {
                let (matrix_rows, values) = &p.matrix_and_reactions;
                // each entry of f and each reaction against the link of its row, kernel by
                // kernel when it is large (kernels.rs)
                let written = |nz: &mut Normalizer<'_>, v: &NormalForm, reference: Option<Symbol>| {
                    let mut write = |x: &Expr| match reference {
                        Some(r) => written_relative_to(nz, x, r, &p.angles, &simplified),
                        None => simplified(nz, x),
                    };
                    kernels::written_by_kernel(&v.to_expr(), &free, reference, &mut write)
                };
                // M's entries without the e-graph when factoring leaves one product; `M_uv` and
                // `M_vu` are one normal form, written once
                let mut entries: HashMap<Expr, Expr> = HashMap::new();
                let mut entry = |nz: &mut Normalizer<'_>, e: &NormalForm| {
                    let x = e.to_expr();
                    if let Some(w) = entries.get(&x) {
                        return w.clone();
                    }
                    let w = kernels::matrix_entry(nz, &x, &p.angles, &factored, &simplified);
                    entries.insert(x, w.clone());
                    w
                };
                let mass_matrix =
                    matrix_rows.iter().map(|(m, _)| m.iter().map(|e| entry(&mut nz, e)).collect()).collect();
                let forcing = matrix_rows
                    .iter()
                    .zip(&p.row_references)
                    .map(|((_, f), r)| written(&mut nz, f, *r))
                    .collect();
                let reaction_exprs =
                    values.iter().zip(&p.reaction_references).map(|(v, r)| written(&mut nz, v, *r)).collect();
                (mass_matrix, forcing, reaction_exprs)
            }
            None => {
                let (matrix_rows, values) = eliminate(&mut nz, rows, reactions, &accelerations, &components)?;
                let mut simplified = |n: &NormalForm| simplified(&mut nz, &n.to_expr());
                (
                    matrix_rows.iter().map(|(m, _)| m.iter().map(&mut simplified).collect()).collect(),
                    matrix_rows.iter().map(|(_, f)| simplified(f)).collect(),
                    values.iter().map(&mut simplified).collect::<Vec<Expr>>(),
                )
            }
        };
    let made = Components { made: OnceLock::from(components), problem: None };
    finish(problem, free, made, &accelerations, (mass_matrix, forcing, reaction_exprs))
}

/// The form from `M`, `f` and the reactions' values, once `M` is checked regular.
fn finish(
    problem: &Problem,
    free: Vec<Symbol>,
    components: Components,
    accelerations: &[Symbol],
    (mass_matrix, forcing, reaction_exprs): (Vec<Vec<Expr>>, Vec<Expr>, Vec<Expr>),
) -> Result<MassMatrixForm, DeriveError> {
    let reactions = &problem.unknowns;
    // a redundant coordinate leaves `M` singular at every state, one row per acceleration
    // all the same: refused here, not left to the numeric solve (rank.rs)
    if let Some(col) = rank::dependent_column(&mass_matrix, &problem.assumptions) {
        return Err(DeriveError::Underdetermined { unknown: accelerations[col] });
    }
    Ok(MassMatrixForm {
        mass_matrix,
        forcing,
        reactions: reactions
            .iter()
            .zip(reaction_exprs)
            .map(|(r, expr)| Reaction { name: *r, expr })
            .collect(),
        free_coordinates: free,
        components,
    })
}

/// `M`, `f` and the reactions by elimination over the component rows: the reactions read off
/// the rows, then fraction-free elimination of the reaction columns.
fn eliminate(
    nz: &mut Normalizer<'_>,
    rows: Vec<Row<'static>>,
    reactions: &[Symbol],
    accelerations: &[Symbol],
    components: &[Component],
) -> Result<MatrixAndReactions, DeriveError> {
    let diff =
        |e: &Expr, u: Symbol| e.diff(u).map_err(|err| MechanicsError::Differentiation(err.to_string()));
    let reaction_values = read_reactions(nz, &rows, reactions)?;
    let mut equations = eliminate_fraction_free(nz, rows, reactions)?;
    // (an identity `0 = 0` says nothing)
    equations.retain(|(_, g)| !g.is_zero());
    equations.sort_by_key(|(input, _)| *input);
    let mut matrix_rows: Vec<(Vec<NormalForm>, NormalForm)> = Vec::with_capacity(equations.len());
    for (input, g) in &equations {
        let g_expr = g.to_expr();
        let mut m_row = Vec::with_capacity(accelerations.len());
        for a in accelerations {
            let d = diff(&g_expr, *a)?;
            m_row.push(nz.normalize(&-d));
        }
        if m_row.iter().all(NormalForm::is_zero) {
            return Err(DeriveError::Inconsistent {
                at: components[*input].at(),
                residual: g_expr.to_string(),
            });
        }
        let f = accelerations.iter().fold(g_expr, |acc, a| acc.subs(*a, &Expr::zero()));
        matrix_rows.push((m_row, nz.normalize(&f)));
    }
    if matrix_rows.len() != accelerations.len() {
        matrix_rows = independent_rows(nz, matrix_rows, accelerations, &equations, components)?;
    }
    Ok((matrix_rows, reaction_values))
}

/// When the rows without a reaction are not one per acceleration: an exact elimination over
/// the acceleration columns keeps the independent rows (as input), or tells which
/// acceleration is not determined or which row cannot hold. Rare (a bundled model has one row
/// per free coordinate), so the cost of the elimination is paid only here.
fn independent_rows(
    nz: &mut Normalizer<'_>,
    rows: Vec<(Vec<NormalForm>, NormalForm)>,
    accelerations: &[Symbol],
    equations: &[(usize, NormalForm)],
    components: &[Component],
) -> Result<Vec<(Vec<NormalForm>, NormalForm)>, DeriveError> {
    let dense: Vec<Row<'static>> = rows.iter().map(|(m, f)| Row::dense(m.clone(), f.clone())).collect();
    let echelon = linsolve::reduce(nz, dense, accelerations.len(), |_| (0, 0));
    if let Some(row) = echelon.inconsistent() {
        let at = echelon.order.iter().position(|&i| i == row).expect("a row");
        return Err(DeriveError::Inconsistent {
            at: components[equations[row].0].at(),
            residual: echelon.rows[at].rhs.to_expr().to_string(),
        });
    }
    if let Some(col) = echelon.pivot_row.iter().position(Option::is_none) {
        return Err(DeriveError::Underdetermined { unknown: accelerations[col] });
    }
    let mut keep: Vec<usize> = echelon.order[..echelon.rank].to_vec();
    keep.sort_unstable();
    let mut rows: Vec<Option<(Vec<NormalForm>, NormalForm)>> = rows.into_iter().map(Some).collect();
    Ok(keep.into_iter().map(|i| rows[i].take().expect("once")).collect())
}

/// The reactions as expressions of `q''` and the state: by projection on each reaction's
/// column when the columns are orthogonal (no divisor but `|a_k|^2`), otherwise by
/// Gauss–Jordan elimination (a constant pivot where a column has one: a rod's tension along
/// its own particle's basis vector).
fn read_reactions(
    nz: &mut Normalizer<'_>,
    rows: &[Row<'static>],
    reactions: &[Symbol],
) -> Result<Vec<NormalForm>, DeriveError> {
    let zero = NormalForm::constant(motus_expr::BigRational::from_integer(0.into()));
    let dot = |nz: &mut Normalizer<'_>, k: usize, l: usize| {
        let mut acc = zero.clone();
        for row in rows {
            if let (Some(a), Some(b)) = (&row.coeffs[k], &row.coeffs[l]) {
                let t = nz.mul(a, b);
                acc = nz.add(&acc, &t);
            }
        }
        acc
    };
    let mut orthogonal = true;
    'pairs: for k in 0..reactions.len() {
        for l in k + 1..reactions.len() {
            if !dot(nz, k, l).is_zero() {
                orthogonal = false;
                break 'pairs;
            }
        }
    }
    if orthogonal {
        let mut values = Vec::with_capacity(reactions.len());
        for (k, r) in reactions.iter().enumerate() {
            let norm2 = dot(nz, k, k);
            if norm2.is_zero() {
                return Err(DeriveError::Underdetermined { unknown: *r });
            }
            let mut acc = zero.clone();
            for row in rows {
                if let Some(a) = &row.coeffs[k] {
                    let t = nz.mul(a, &row.rhs);
                    acc = nz.add(&acc, &t);
                }
            }
            values.push(nz.div(&acc, &norm2));
        }
        return Ok(values);
    }
    // a constant pivot first (no divisor that vanishes somewhere), then the fewest terms
    let key =
        |x: &NormalForm| (u8::from(x.as_constant().is_none()), x.numerator().len() + x.denominator().len());
    let echelon = linsolve::reduce(nz, rows.to_vec(), reactions.len(), key);
    for (col, r) in echelon.pivot_row.iter().enumerate() {
        let Some(r) = *r else { return Err(DeriveError::Underdetermined { unknown: reactions[col] }) };
        if let Some(j) = echelon.free_in(r) {
            return Err(DeriveError::Underdetermined { unknown: reactions[j] });
        }
    }
    Ok(echelon.rows[..echelon.rank].iter().map(|row| row.rhs.clone().into_owned()).collect())
}

/// Fraction-free elimination of the reaction columns: for each column, the pivot is a
/// constant coefficient if there is one, else the one with the fewest terms (ties: the first
/// row); every other remaining row `i` with a coefficient `f` there becomes `p*row_i -
/// f*row_p`. Returns the rows left without a pivot, as `(input row, right side)`: their
/// reaction coefficients are zero.
fn eliminate_fraction_free(
    nz: &mut Normalizer<'_>,
    rows: Vec<Row<'static>>,
    reactions: &[Symbol],
) -> Result<Vec<(usize, NormalForm)>, DeriveError> {
    let size = |x: &NormalForm| x.numerator().len() + x.denominator().len();
    let mut rows: Vec<(usize, Vec<Option<NormalForm>>, NormalForm)> =
        rows.into_iter().enumerate().map(|(i, r)| (i, r.coeffs, r.rhs.into_owned())).collect();
    let nonzero = |x: &Option<NormalForm>| x.as_ref().is_some_and(|x| !x.is_zero());
    for (col, r) in reactions.iter().enumerate() {
        let pivot = rows
            .iter()
            .enumerate()
            .filter(|(_, row)| nonzero(&row.1[col]))
            .map(|(i, row)| {
                let p = row.1[col].as_ref().expect("nonzero");
                ((p.as_constant().is_none(), size(p)), i)
            })
            .min();
        let Some((_, at)) = pivot else { return Err(DeriveError::Underdetermined { unknown: *r }) };
        let (_, pivot_coeffs, pivot_rhs) = rows.remove(at);
        let p = pivot_coeffs[col].clone().expect("the pivot");
        for row in rows.iter_mut() {
            let Some(f) = row.1[col].take().filter(|f| !f.is_zero()) else { continue };
            for (x, q) in row.1.iter_mut().zip(&pivot_coeffs) {
                let scaled = x.as_ref().map(|x| nz.mul(&p, x));
                let cross = q.as_ref().map(|q| nz.mul(&f, q));
                *x = match (scaled, cross) {
                    (Some(a), Some(b)) => Some(nz.sub(&a, &b)),
                    (Some(a), None) => Some(a),
                    (None, Some(b)) => Some(nz.neg(&b)),
                    (None, None) => None,
                };
            }
            // the pivot column is cleared exactly (`p*f - f*p` is zero)
            row.1[col] = None;
            let a = nz.mul(&p, &row.2);
            let b = nz.mul(&f, &pivot_rhs);
            row.2 = nz.sub(&a, &b);
        }
    }
    Ok(rows.into_iter().map(|(i, _, rhs)| (i, rhs)).collect())
}
