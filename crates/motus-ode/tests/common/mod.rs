//! Test models: each a system with its closed-form solution.

#![allow(dead_code)] // each test file uses some of the models

use motus_ode::{FnSystem, Method, OdeSystem, Options, Solution, solve};

pub struct Model {
    pub name: &'static str,
    pub system: Box<dyn OdeSystem>,
    pub y0: Vec<f64>,
    pub t_end: f64,
    pub exact: Box<dyn Fn(f64) -> Vec<f64>>,
    /// Size of the solution, for relative errors.
    pub scale: f64,
}

impl Model {
    /// Largest error of the rows against the closed form, relative to `scale`.
    pub fn max_error(&self, solution: &Solution) -> f64 {
        solution
            .rows()
            .map(|(t, y)| {
                let exact = (self.exact)(t);
                y.iter().zip(&exact).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max)
            })
            .fold(0.0, f64::max)
            / self.scale
    }

    pub fn solve(&self, options: &Options) -> Solution {
        solve(&*self.system, &self.y0, options, &[])
            .unwrap_or_else(|e| panic!("{} with {}: {e}", self.name, options.method))
    }

    pub fn options(&self, method: Method, rtol: f64, atol: f64) -> Options {
        Options { method, rtol, atol, ..Options::new(0.0, self.t_end) }
    }
}

pub const W: f64 = 2.0;

/// `y'' = -w² y`, `y(0) = 1`, `y'(0) = 0`: `y = cos(wt)`, as `[y, y']` on `[0, 10]`.
pub fn oscillator() -> Model {
    Model {
        name: "harmonic oscillator",
        system: Box::new(FnSystem::new(2, |_t, y: &[f64], dy: &mut [f64]| {
            dy[0] = y[1];
            dy[1] = -W * W * y[0];
        })),
        y0: vec![1.0, 0.0],
        t_end: 10.0,
        exact: Box::new(|t| vec![(W * t).cos(), -W * (W * t).sin()]),
        scale: W,
    }
}

/// `y' = -k y`, `y(0) = 2`: `y = 2 e^{-kt}` on `[0, 5]`.
pub fn decay() -> Model {
    const K: f64 = 0.7;
    Model {
        name: "exponential decay",
        system: Box::new(FnSystem::new(1, |_t, y: &[f64], dy: &mut [f64]| dy[0] = -K * y[0])),
        y0: vec![2.0],
        t_end: 5.0,
        exact: Box::new(|t| vec![2.0 * (-K * t).exp()]),
        scale: 2.0,
    }
}

/// `y' = r y (1 - y/K)`, `y(0) = 0.1`: `y = K / (1 + (K/y0 - 1) e^{-rt})` on `[0, 10]`.
pub fn logistic() -> Model {
    const R: f64 = 1.3;
    const K: f64 = 5.0;
    Model {
        name: "logistic growth",
        system: Box::new(FnSystem::new(1, |_t, y: &[f64], dy: &mut [f64]| {
            dy[0] = R * y[0] * (1.0 - y[0] / K)
        })),
        y0: vec![0.1],
        t_end: 10.0,
        exact: Box::new(|t| vec![K / (1.0 + (K / 0.1 - 1.0) * (-R * t).exp())]),
        scale: K,
    }
}

/// `y' = y cos t`, `y(0) = 1`: `y = e^{sin t}` on `[0, 10]` (time-dependent, so that every
/// stage's node `c_i` matters).
pub fn exp_sin() -> Model {
    Model {
        name: "exp(sin t)",
        system: Box::new(FnSystem::new(1, |t, y: &[f64], dy: &mut [f64]| dy[0] = y[0] * t.cos())),
        y0: vec![1.0],
        t_end: 10.0,
        exact: Box::new(|t| vec![t.sin().exp()]),
        scale: 1.0,
    }
}

/// `y' = -λ (y - cos t)`, `y(0) = 0`, λ = 1000 (stiff):
/// `y = (λ² cos t + λ sin t) / (λ² + 1) - λ²/(λ² + 1) e^{-λt}` on `[0, 10]`.
pub fn stiff() -> Model {
    const L: f64 = 1000.0;
    Model {
        name: "stiff relaxation",
        system: Box::new(FnSystem::new(1, |t, y: &[f64], dy: &mut [f64]| dy[0] = -L * (y[0] - t.cos()))),
        y0: vec![0.0],
        t_end: 10.0,
        exact: Box::new(|t| {
            vec![(L * L * t.cos() + L * t.sin()) / (L * L + 1.0) - L * L / (L * L + 1.0) * (-L * t).exp()]
        }),
        scale: 1.0,
    }
}
