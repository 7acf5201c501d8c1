//! The bridge to `differential-equations` (Radau5, BDF): a state vector type it can size, and
//! the system wrapper that counts evaluations, spots non-finite derivatives and forms Jacobians.

use std::cell::Cell;

use differential_equations::{linalg::Matrix, ode::ODE, traits::State};

use crate::OdeSystem;

thread_local! {
    /// Length of the vectors made by `Vector::zeros()` on this thread (see `DimGuard`).
    static DIM: Cell<usize> = const { Cell::new(0) };
}

/// Sets the length of `Vector::zeros()` for as long as it lives, restoring the previous one
/// on drop (so that a solve inside a right-hand side works).
///
/// `differential-equations` 0.7 makes some work vectors with `Y::zeros()`, which has no
/// argument to take a runtime length from: for `Vec<f64>` it is empty, and Radau5's first step
/// then panics on a length mismatch, and BDF's first derivative is written into an empty vector.
/// Fixed-size arrays do not have the problem; this guard gives a runtime-sized vector the same
/// behaviour. Every method must be constructed and run while the guard lives.
pub(crate) struct DimGuard {
    previous: usize,
}

impl DimGuard {
    pub(crate) fn new(dim: usize) -> Self {
        Self { previous: DIM.replace(dim) }
    }
}

impl Drop for DimGuard {
    fn drop(&mut self) {
        DIM.set(self.previous);
    }
}

/// A state vector of runtime length, as `differential-equations` sees it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Vector(pub(crate) Vec<f64>);

impl State<f64> for Vector {
    fn len(&self) -> usize {
        self.0.len()
    }

    fn get_component(&self, index: usize) -> f64 {
        self.0[index]
    }

    fn set_component(&mut self, index: usize, value: f64) {
        self.0[index] = value;
    }

    fn map_components_mut<F: FnMut(usize, &mut f64)>(&mut self, mut f: F) {
        for (i, v) in self.0.iter_mut().enumerate() {
            f(i, v);
        }
    }

    fn zeros_like(&self) -> Self {
        Vector(vec![0.0; self.0.len()])
    }

    fn zeros() -> Self {
        Vector(vec![0.0; DIM.get()])
    }

    fn mul_add_assign(&mut self, alpha: f64, other: &Self) {
        self.add_scaled(alpha, other);
    }

    fn scale_mut(&mut self, alpha: f64) {
        self.0.iter_mut().for_each(|v| *v *= alpha);
    }

    fn fill(&mut self, value: f64) {
        self.0.fill(value);
    }

    fn copy_from_state(&mut self, other: &Self) {
        self.0.clone_from(&other.0);
    }

    fn add_scaled(&mut self, alpha: f64, other: &Self) -> &mut Self {
        assert_eq!(self.0.len(), other.0.len(), "state length mismatch");
        for (s, o) in self.0.iter_mut().zip(&other.0) {
            *s += alpha * o;
        }
        self
    }
}

/// A non-finite derivative: the time of the evaluation, the first bad component and its value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct NonFinite {
    pub(crate) t: f64,
    pub(crate) component: usize,
    pub(crate) value: f64,
}

/// The user's system as an `ODE` of `differential-equations`.
///
/// It counts every evaluation itself (the library's counters leave out the evaluations of its
/// finite-difference Jacobians), fills `dy` with NaN before each call so that an unwritten
/// component shows, and remembers the first non-finite derivative since the last
/// `take_non_finite`.
pub(crate) struct Counted<'a, S: ?Sized> {
    system: &'a S,
    dim: usize,
    rhs_evaluations: Cell<usize>,
    jacobian_evaluations: Cell<usize>,
    non_finite: Cell<Option<NonFinite>>,
}

impl<'a, S: OdeSystem + ?Sized> Counted<'a, S> {
    pub(crate) fn new(system: &'a S) -> Self {
        Self {
            system,
            dim: system.dim(),
            rhs_evaluations: Cell::new(0),
            jacobian_evaluations: Cell::new(0),
            non_finite: Cell::new(None),
        }
    }

    /// `f(t, y)`, counted.
    pub(crate) fn eval(&self, t: f64, y: &[f64]) -> Vec<f64> {
        let mut f = Vector(vec![0.0; self.dim]);
        self.diff(t, &Vector(y.to_vec()), &mut f);
        f.0
    }

    pub(crate) fn rhs_evaluations(&self) -> usize {
        self.rhs_evaluations.get()
    }

    pub(crate) fn jacobian_evaluations(&self) -> usize {
        self.jacobian_evaluations.get()
    }

    /// The first non-finite derivative since the previous call, if any.
    pub(crate) fn take_non_finite(&self) -> Option<NonFinite> {
        self.non_finite.take()
    }
}

impl<S: OdeSystem + ?Sized> ODE<f64, Vector> for Counted<'_, S> {
    fn diff(&self, t: f64, y: &Vector, dydt: &mut Vector) {
        // Defensive: the library has written derivatives into unsized vectors before.
        dydt.0.resize(self.dim, 0.0);
        dydt.0.fill(f64::NAN);
        self.system.rhs(t, &y.0, &mut dydt.0);
        self.rhs_evaluations.set(self.rhs_evaluations.get() + 1);
        if self.non_finite.get().is_none()
            && let Some(component) = dydt.0.iter().position(|v| !v.is_finite())
        {
            self.non_finite.set(Some(NonFinite { t, component, value: dydt.0[component] }));
        }
    }

    /// Forward differences, one column per component, with the step `sqrt(eps) * max(|y_j|, 1)`
    /// rounded so that `y_j + step` is exact. Costs `dim + 1` evaluations (counted).
    fn jacobian(&self, t: f64, y: &Vector, jacobian: &mut Matrix<f64>) {
        self.jacobian_evaluations.set(self.jacobian_evaluations.get() + 1);
        let n = self.dim;
        let mut f0 = Vector(vec![0.0; n]);
        self.diff(t, y, &mut f0);
        let mut perturbed = y.clone();
        let mut f1 = Vector(vec![0.0; n]);
        for j in 0..n {
            let yj = y.0[j];
            perturbed.0[j] = yj + f64::EPSILON.sqrt() * yj.abs().max(1.0);
            let step = perturbed.0[j] - yj;
            self.diff(t, &perturbed, &mut f1);
            for i in 0..n {
                jacobian[(i, j)] = (f1.0[i] - f0.0[i]) / step;
            }
            perturbed.0[j] = yj;
        }
    }
}
