//! Keeping a trajectory on its implicit constraints `phi(q, t) = 0` (`[constraints]`).
//!
//! The derivation enforces `phi'' = 0`, so the integrator's errors let `phi` and `phi'`
//! drift, linearly or worse in time. After each accepted step of the explicit methods
//! (DOP853, DOPRI5: `motus_ode::OdeSystem::after_step`), and once on the initial state, the
//! state is projected back:
//!
//! - positions: Gauss–Newton with the least-norm correction, `q -= J^T (J J^T)^-1 phi(q, t)`
//!   (`J = dphi/dq`, the free coordinates' Euclidean metric), repeated until the correction is
//!   at rounding level (at most [`NEWTON_ITERATIONS`]);
//! - rates: the least-norm correction onto `phi' = J q' + dphi/dt = 0`, one linear solve.
//!
//! The drift reported is the largest `|phi|` at the output rows (the grid rows come from the
//! step's dense output, not from the projected ends, so they show what the projection leaves):
//! in the JSON output as `"constraint_drift"`, and on standard error when above
//! [`DRIFT_NOTE`]. Radau5 and BDF are not projected (their steps are driven by a library); the
//! drift is reported all the same.

use anyhow::Context;
use motus_compile::{FirstOrderSystem, Inputs, Tape};
use motus_expr::{Expr, TimeDerivative};
use motus_model::Model;
use motus_ode::{OdeSystem, Sink};
use std::cell::{Cell, RefCell};
use std::ops::ControlFlow;

/// Newton steps of one position projection, at most (from a state one step off the
/// constraint, two are at rounding level).
pub const NEWTON_ITERATIONS: usize = 4;

/// A drift above this (largest `|phi|` at the output rows) is reported on standard error.
pub const DRIFT_NOTE: f64 = 1e-9;

/// The constraints of a model compiled over the system's inputs `(t, y, p)`: `phi` (`m`
/// values), then `J = dphi/dq` (row by row, `m × n`), then `dphi/dt` (`m`).
pub struct Projection {
    tape: Tape,
    parameters: Vec<f64>,
    /// Number of constraints and of free coordinates.
    m: usize,
    n: usize,
    work: RefCell<Work>,
    /// The largest `|phi|` seen at an output row.
    drift: Cell<f64>,
}

#[derive(Default)]
struct Work {
    out: Vec<f64>,
    gram: Vec<f64>,
    mu: Vec<f64>,
    rhs: Vec<f64>,
}

impl Projection {
    /// The projection of `model`'s constraints for `system`, `None` when it has none.
    pub fn new(model: &Model, system: &FirstOrderSystem) -> anyhow::Result<Option<Projection>> {
        let problem = &model.problem;
        if problem.constraints.is_empty() {
            return Ok(None);
        }
        let free = system.coordinates().to_vec();
        let td = TimeDerivative { time: problem.time, coordinates: &free };
        let mut phis = Vec::new();
        let mut jac = Vec::new();
        let mut rates = Vec::new();
        for c in &problem.constraints {
            let phi = motus_mechanics::constraints::on_free_coordinates(c, &problem.particles, &td)
                .map_err(|e| anyhow::anyhow!("constraint `{}`: {e}", c.name))?;
            for q in &free {
                jac.push(phi.diff(*q).with_context(|| format!("constraint `{}`", c.name))?);
            }
            rates.push(phi.diff(problem.time).with_context(|| format!("constraint `{}`", c.name))?);
            phis.push(phi);
        }
        let outputs: Vec<Expr> = phis.into_iter().chain(jac).chain(rates).collect();
        // the model's parameters (a held system's modes after them are not the constraints')
        let n_parameters = system.parameters().len() - system.switch_count();
        let parameters = system.parameters()[..n_parameters].to_vec();
        let inputs = Inputs::new(problem.time, system.states().to_vec(), parameters);
        let tape = Tape::compile(&outputs, &inputs)
            .map_err(|e| anyhow::anyhow!("cannot compile the constraints: {e}"))?;
        let (m, n) = (problem.constraints.len(), free.len());
        Ok(Some(Projection {
            tape,
            parameters: system.parameter_values()[..n_parameters].to_vec(),
            m,
            n,
            work: RefCell::new(Work {
                out: vec![0.0; m * (n + 2)],
                gram: vec![0.0; m * m],
                mu: vec![0.0; m],
                rhs: vec![0.0; m],
            }),
            drift: Cell::new(0.0),
        }))
    }

    /// New parameter values (in the order of the system's) for the next runs.
    pub fn set_parameters(&mut self, values: &[f64]) {
        self.parameters.clear();
        self.parameters.extend_from_slice(values);
    }

    /// Forget the drift and count of an earlier run.
    pub fn reset(&self) {
        self.drift.set(0.0);
    }

    /// The largest `|phi|` at the output rows so far.
    pub fn drift(&self) -> f64 {
        self.drift.get()
    }

    /// The largest `|phi(q, t)|` at state `y`.
    pub fn residual(&self, t: f64, y: &[f64]) -> f64 {
        let mut w = self.work.borrow_mut();
        self.tape.eval(t, y, &self.parameters, &mut w.out);
        w.out[..self.m].iter().fold(0.0, |a, v| a.max(v.abs()))
    }

    /// Project `y = [q1, q1', q2, q2', …]` onto `phi = 0`, `phi' = 0`; whether it changed.
    // (the index arithmetic of `J` and of the interleaved state reads as the formulas)
    #[allow(clippy::needless_range_loop)]
    pub fn project(&self, t: f64, y: &mut [f64]) -> bool {
        let (m, n) = (self.m, self.n);
        let mut w = self.work.borrow_mut();
        let Work { out, gram, mu, rhs } = &mut *w;
        let mut changed = false;
        for _ in 0..NEWTON_ITERATIONS {
            self.tape.eval(t, y, &self.parameters, out);
            if out[..m].iter().all(|v| *v == 0.0) {
                break;
            }
            rhs.copy_from_slice(&out[..m]);
            if !least_norm(&out[m..m + m * n], m, n, rhs, gram, mu) {
                return changed;
            }
            let (mut step, mut size) = (0.0f64, 1.0f64);
            for j in 0..n {
                let dq: f64 = (0..m).map(|k| out[m + k * n + j] * mu[k]).sum();
                step = step.max(dq.abs());
                size = size.max(y[2 * j].abs());
                y[2 * j] -= dq;
            }
            changed |= step > 0.0;
            if step <= 2.0 * f64::EPSILON * size {
                break;
            }
        }
        // the rates at the projected positions
        self.tape.eval(t, y, &self.parameters, out);
        for k in 0..m {
            let jv: f64 = (0..n).map(|j| out[m + k * n + j] * y[2 * j + 1]).sum();
            rhs[k] = jv + out[m + m * n + k];
        }
        if rhs.iter().any(|v| *v != 0.0) && least_norm(&out[m..m + m * n], m, n, rhs, gram, mu) {
            for j in 0..n {
                let dv: f64 = (0..m).map(|k| out[m + k * n + j] * mu[k]).sum();
                changed |= dv != 0.0;
                y[2 * j + 1] -= dv;
            }
        }
        changed
    }
}

/// `mu = (J J^T)^-1 rhs` for `J` (`m × n`, row-major), by Gaussian elimination with partial
/// pivoting on `gram`; `false` when `J J^T` is singular (dependent constraints here).
#[allow(clippy::needless_range_loop)]
fn least_norm(j: &[f64], m: usize, n: usize, rhs: &[f64], gram: &mut [f64], mu: &mut [f64]) -> bool {
    for a in 0..m {
        for b in 0..m {
            gram[a * m + b] = (0..n).map(|c| j[a * n + c] * j[b * n + c]).sum();
        }
    }
    mu.copy_from_slice(rhs);
    for col in 0..m {
        let pivot = (col..m).max_by(|&a, &b| gram[a * m + col].abs().total_cmp(&gram[b * m + col].abs()));
        let Some(p) = pivot else { return false };
        if gram[p * m + col] == 0.0 || !gram[p * m + col].is_finite() {
            return false;
        }
        if p != col {
            for c in 0..m {
                gram.swap(p * m + c, col * m + c);
            }
            mu.swap(p, col);
        }
        for r in col + 1..m {
            let f = gram[r * m + col] / gram[col * m + col];
            for c in col..m {
                gram[r * m + c] -= f * gram[col * m + c];
            }
            mu[r] -= f * mu[col];
        }
    }
    for col in (0..m).rev() {
        let s: f64 = (col + 1..m).map(|c| gram[col * m + c] * mu[c]).sum();
        mu[col] = (mu[col] - s) / gram[col * m + col];
    }
    mu.iter().all(|v| v.is_finite())
}

/// The ODE right-hand side with the projection after each accepted step.
pub struct Projected<'a, F> {
    pub dim: usize,
    pub rhs: F,
    pub projection: Option<&'a Projection>,
}

impl<F: Fn(f64, &[f64], &mut [f64])> OdeSystem for Projected<'_, F> {
    fn dim(&self) -> usize {
        self.dim
    }

    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        (self.rhs)(t, y, dy);
    }

    fn after_step(&self, t: f64, y: &mut [f64]) -> bool {
        self.projection.is_some_and(|p| p.project(t, y))
    }
}

/// A sink that measures the drift at every output row before passing it on.
pub struct Watched<'a, S> {
    pub inner: &'a mut S,
    pub projection: Option<&'a Projection>,
}

impl<S: Sink> Sink for Watched<'_, S> {
    fn row(&mut self, t: f64, y: &[f64]) -> ControlFlow<()> {
        if let Some(p) = self.projection {
            let r = p.residual(t, y);
            // (a NaN residual is the state's, which the solver reports)
            if r > p.drift.get() {
                p.drift.set(r);
            }
        }
        self.inner.row(t, y)
    }

    fn crossing(&mut self, event: usize, t: f64, y: &[f64]) -> ControlFlow<()> {
        self.inner.crossing(event, t, y)
    }
}

/// The notes of a run with constraints on standard error: the initial state moved onto them,
/// a drift above [`DRIFT_NOTE`], and a method that is not projected.
pub(crate) fn report(
    prepared: &super::Prepared,
    settings: &super::RunSettings,
    err: &mut dyn std::io::Write,
) -> anyhow::Result<()> {
    let Some(p) = &prepared.projection else { return Ok(()) };
    if prepared.initial_move > DRIFT_NOTE {
        writeln!(
            err,
            "note: the initial state was moved by up to {:e} onto the constraints (least-norm projection)",
            prepared.initial_move
        )?;
    }
    if p.drift() > DRIFT_NOTE {
        let why = if settings.method.is_implicit() {
            format!("{} is not projected after its steps: use dop853 or dopri5", settings.method.name())
        } else {
            "tighten --rtol".to_owned()
        };
        writeln!(err, "note: the constraints drift by up to {:e} along the run ({why})", p.drift())?;
    }
    Ok(())
}
