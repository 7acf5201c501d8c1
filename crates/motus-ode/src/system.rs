//! `OdeSystem`: a first-order system `y' = f(t, y)` on plain slices.

/// A first-order system `y' = f(t, y)` of [`dim`](OdeSystem::dim) equations.
///
/// Higher-order equations are passed in first-order form: `q'' = a(q, q', t)` becomes
/// `y = [q, q']`, `y' = [q', a]`.
pub trait OdeSystem {
    /// Number of equations (the length of `y` and `dy`).
    fn dim(&self) -> usize;

    /// Writes `f(t, y)` into `dy`. Both slices have length [`dim`](OdeSystem::dim).
    ///
    /// Every component of `dy` must be written: the solver fills `dy` with NaN before each call,
    /// so a forgotten component is reported as [`NonFiniteRhs`](crate::SolveError::NonFiniteRhs).
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]);

    /// Called by the explicit methods (DOP853, DOPRI5) after each accepted step with the state
    /// `y` at its end `t`, before the next step starts from it: a system whose solutions stay on
    /// a manifold may move `y` back onto it (the projection of implicit constraints). Returns
    /// whether `y` changed (the derivative there is then evaluated again). The default keeps
    /// `y`. Radau5 and BDF do not call it.
    fn after_step(&self, _t: f64, _y: &mut [f64]) -> bool {
        false
    }
}

impl<S: OdeSystem + ?Sized> OdeSystem for &S {
    fn dim(&self) -> usize {
        (**self).dim()
    }

    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        (**self).rhs(t, y, dy);
    }

    fn after_step(&self, t: f64, y: &mut [f64]) -> bool {
        (**self).after_step(t, y)
    }
}

/// A closure `f(t, y, dy)` together with its dimension.
///
/// ```
/// use motus_ode::{FnSystem, OdeSystem};
/// // y'' = -y as [y, y']
/// let oscillator = FnSystem::new(2, |_t, y: &[f64], dy: &mut [f64]| {
///     dy[0] = y[1];
///     dy[1] = -y[0];
/// });
/// assert_eq!(oscillator.dim(), 2);
/// ```
#[derive(Clone, Copy)]
pub struct FnSystem<F> {
    dim: usize,
    f: F,
}

impl<F: Fn(f64, &[f64], &mut [f64])> FnSystem<F> {
    /// A system of `dim` equations whose right-hand side is `f`.
    pub fn new(dim: usize, f: F) -> Self {
        Self { dim, f }
    }
}

impl<F: Fn(f64, &[f64], &mut [f64])> OdeSystem for FnSystem<F> {
    fn dim(&self) -> usize {
        self.dim
    }

    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        (self.f)(t, y, dy);
    }
}

impl<F> std::fmt::Debug for FnSystem<F> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FnSystem").field("dim", &self.dim).finish_non_exhaustive()
    }
}
