//! The dense output of an accepted step, its extra stages and coefficients computed on the
//! first request.

use super::kernels::{combine, dim, interpolate, sum_into};
use super::stepper::{Rhs, Tableau};
use crate::tableau::Pair;
use crate::{OdeSystem, SolveError};

/// The dense output of the step `[t, t + h]` just accepted, its coefficients computed on the
/// first request.
pub(super) struct Dense<'a, T, const N: usize> {
    pub(super) pair: std::marker::PhantomData<T>,
    pub(super) t: f64,
    pub(super) h: f64,
    pub(super) y: &'a [f64],
    pub(super) y_new: &'a [f64],
    pub(super) k: &'a mut [f64],
    pub(super) stage: &'a mut [f64],
    pub(super) coefficients: &'a mut [f64],
    /// `1 / h`: a multiplication per output point instead of a division.
    pub(super) inv_h: f64,
    pub(super) ready: bool,
}

impl<T: Tableau, const N: usize> Dense<'_, T, N> {
    const PAIR: Pair = T::PAIR;

    /// The state at `tc` in `[t, t + h)`. Inlined into the row writer (called, it cost a frame
    /// and the output's bounds checks a row: about 25 instructions beside an interpolation of
    /// 30 on the oscillator).
    #[inline(always)]
    pub(super) fn at<S: OdeSystem + ?Sized>(
        &mut self,
        rhs: &mut Rhs<S>,
        tc: f64,
        out: &mut [f64],
    ) -> Result<(), SolveError> {
        if !self.ready {
            self.prepare(rhs)?;
            self.ready = true;
        }
        let s = ((tc - self.t) * self.inv_h).clamp(0.0, 1.0);
        match 3 + Self::PAIR.dense.len() {
            7 => interpolate::<N, 7>(self.coefficients, self.y, s, out),
            4 => interpolate::<N, 4>(self.coefficients, self.y, s, out),
            nf => unreachable!("no pair has {nf} dense-output coefficients"),
        }
        Ok(())
    }

    /// The extra stages and the coefficients `F` of every component. Not inlined into `at`: once
    /// a step, where `at` runs once a row (inlined, its frame made every row's call dearer).
    #[inline(never)]
    fn prepare<S: OdeSystem + ?Sized>(&mut self, rhs: &mut Rhs<S>) -> Result<(), SolveError> {
        let (p, n, h) = (Self::PAIR, dim::<N>(self.y.len()), self.h);
        // The buffers cut to their lengths once (see `Stepper::attempt`).
        let nf = 3 + p.dense.len();
        let (y, y_new) = (&self.y[..n], &self.y_new[..n]);
        let (k, stage) = (&mut self.k[..p.all_stages() * n], &mut self.stage[..n]);
        unrolled!(E in 0..Self::PAIR.extra_c.len() => {
            let i = p.stages + 1 + E;
            combine::<N>(y, k, h, p.extra_a[E], stage);
            rhs.eval_n::<N>(self.t + p.extra_c[E] * h, stage, &mut k[i * n..i * n + n])?;
        });
        let (f, k) = (&mut self.coefficients[..nf * n], &*k);
        let (f0, k1) = (&k[..n], &k[p.stages * n..p.stages * n + n]);
        for m in 0..n {
            let ydiff = y_new[m] - y[m];
            let bspl = h * f0[m] - ydiff;
            f[m] = ydiff;
            f[n + m] = bspl;
            f[2 * n + m] = ydiff - h * k1[m] - bspl;
        }
        unrolled!(R in 0..Self::PAIR.dense.len() => {
            let fr = &mut f[(3 + R) * n..(4 + R) * n];
            sum_into::<N>(k, p.dense[R], fr);
            for x in fr.iter_mut() {
                *x *= h;
            }
        });
        Ok(())
    }
}
