//! The numbers of a first integral `x'^2 = V(x)` (§6.13): the turning points `V(a) = V(b) = 0`
//! that bracket the initial state, and the period (6.99g) `τ = 2 ∫_a^b dx/√V(x)`.
//!
//! The period's integrand has inverse-square-root singularities at both ends. With
//! `x = (a + b)/2 - (b - a)/2 * cos(s)`, `s ∈ [0, π]`, and `V = (x - a)(b - x) W(x)`, it becomes
//! `1/√W(x(s))`: smooth, even and 2π-periodic in `s`, so the midpoint rule converges
//! exponentially (doubled until two estimates agree to 1e-11: the finer one's error is then about the square
//! of that, and doubling further would only gather the rounding of `V` near the ends).

/// Why there is no period.
#[derive(Clone, Debug, PartialEq)]
pub enum NoPeriod {
    /// `V(x0) < 0`: the initial state is not on the curve (should not happen).
    NegativeAtStart(f64),
    /// `V(x) > 0` on one side as far as searched: the motion does not turn there.
    NoTurningPoint { side: &'static str, searched_to: f64 },
    /// `V` undefined before it vanishes (the edge of the equation's domain).
    Undefined { at: f64 },
    /// At rest where `V` is zero on both sides: an equilibrium, no oscillation.
    AtRest,
    /// `V` does not depend on the coordinate: a constant speed, no turning point anywhere.
    Uniform,
    /// `V ≤ 0` inside `(a, b)`, or the quadrature did not settle.
    Quadrature(String),
}

impl std::fmt::Display for NoPeriod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NoPeriod::NegativeAtStart(v) => write!(f, "v^2 = {v} < 0 at the initial state"),
            NoPeriod::NoTurningPoint { side, searched_to } => write!(
                f,
                "no turning point {side} the initial state (v^2 > 0 up to {}): the motion is not an oscillation",
                crate::format_number(*searched_to)
            ),
            NoPeriod::Undefined { at } => write!(
                f,
                "v^2 is undefined at {} before it vanishes: no turning point there",
                crate::format_number(*at)
            ),
            NoPeriod::AtRest => write!(f, "at rest at an equilibrium: no oscillation"),
            NoPeriod::Uniform => write!(
                f,
                "v^2 does not depend on the coordinate: the speed is constant, no turning point anywhere (uniform motion, not an oscillation)"
            ),
            NoPeriod::Quadrature(why) => write!(f, "{why}"),
        }
    }
}

/// How far (in units of `max(1, |x0|)`) a turning point is searched for.
const SEARCH_LIMIT: f64 = 1e2;

/// The root of `v` in `[lo, hi]` (`v(lo) > 0 >= v(hi)` or the reverse) by bisection to the
/// last bit.
fn bisect(v: &dyn Fn(f64) -> Option<f64>, mut inside: f64, mut outside: f64) -> f64 {
    loop {
        let mid = 0.5 * (inside + outside);
        if mid == inside || mid == outside {
            return outside;
        }
        match v(mid) {
            Some(y) if y > 0.0 => inside = mid,
            _ => outside = mid,
        }
    }
}

/// March from `x0` in direction `dir` (±1) until `v` is no longer positive; the root.
fn march(v: &dyn Fn(f64) -> Option<f64>, x0: f64, dir: f64) -> Result<f64, NoPeriod> {
    let scale = x0.abs().max(1.0);
    let (mut h, max_h) = (1e-6 * scale, 1e-2 * scale);
    let mut inside = x0;
    loop {
        let x = inside + dir * h;
        match v(x) {
            Some(y) if y > 0.0 => inside = x,
            Some(_) => return Ok(bisect(v, inside, x)),
            None => {
                // undefined: the root may lie just before; else the domain ends first
                if h <= 1e-12 * scale {
                    return Err(NoPeriod::Undefined { at: x });
                }
                h *= 0.5;
                continue;
            }
        }
        if (inside - x0).abs() > SEARCH_LIMIT * scale {
            return Err(NoPeriod::NoTurningPoint {
                side: if dir > 0.0 { "above" } else { "below" },
                searched_to: inside,
            });
        }
        // bounded: a wider step could pass over a narrow interval where v^2 < 0 (a dip the
        // steps still miss makes v^2 negative inside (a, b): `period` then says so)
        h = (h * 1.2).min(max_h);
    }
}

/// The turning points `a < b` around `x0`: `v(x0) > 0` (moving), or `x0` itself a turning
/// point (at rest) with the motion on the side where `v > 0`.
pub fn turning_points(v: &dyn Fn(f64) -> Option<f64>, x0: f64) -> Result<(f64, f64), NoPeriod> {
    let v0 = v(x0).ok_or(NoPeriod::Undefined { at: x0 })?;
    let scale = x0.abs().max(1.0);
    if v0 > 0.0 {
        return Ok((march(v, x0, -1.0)?, march(v, x0, 1.0)?));
    }
    if v0 < -1e-12 {
        return Err(NoPeriod::NegativeAtStart(v0));
    }
    let h = 1e-7 * scale;
    let up = v(x0 + h).is_some_and(|y| y > 0.0);
    let down = v(x0 - h).is_some_and(|y| y > 0.0);
    match (down, up) {
        (false, true) => Ok((x0, march(v, x0 + h, 1.0)?)),
        (true, false) => Ok((march(v, x0 - h, -1.0)?, x0)),
        _ => Err(NoPeriod::AtRest),
    }
}

/// `2 ∫_a^b dx/√v(x)` (6.99g) for `v > 0` on `(a, b)` with simple zeros at both ends.
pub fn period(v: &dyn Fn(f64) -> Option<f64>, a: f64, b: f64) -> Result<f64, NoPeriod> {
    let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
    let integrand = |s: f64| -> Result<f64, NoPeriod> {
        let x = mid - half * s.cos();
        match v(x) {
            Some(y) if y > 0.0 => Ok(half * s.sin() / y.sqrt()),
            _ => Err(NoPeriod::Quadrature(format!(
                "v^2 is not positive at {} between the turning points",
                crate::format_number(x)
            ))),
        }
    };
    let midpoint = |n: usize| -> Result<f64, NoPeriod> {
        let ds = std::f64::consts::PI / n as f64;
        let mut sum = 0.0;
        for k in 0..n {
            sum += integrand((k as f64 + 0.5) * ds)?;
        }
        Ok(sum * ds)
    };
    let mut n = 16;
    let mut last = midpoint(n)?;
    while n < (1 << 16) {
        n *= 2;
        let next = midpoint(n)?;
        // exponential convergence: the finer estimate's error is about the square of this
        // difference; going on would only gather the rounding of `V` near the ends
        if (next - last).abs() <= 1e-11 * next.abs() {
            return Ok(2.0 * next);
        }
        last = next;
    }
    Err(NoPeriod::Quadrature(
        "the period's quadrature did not settle (a turning point that is a double root: an unbounded period?)"
            .to_owned(),
    ))
}

/// The nodes and weights of `n`-point Gauss-Legendre quadrature on `[-1, 1]` (Newton's method
/// on the Legendre polynomial from the Chebyshev guess, to the last bit).
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut derivative = 1.0;
        for _ in 0..100 {
            // P_n(x) and P_n'(x) by the three-term recurrence
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            derivative = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            let step = p1 / derivative;
            x -= step;
            if step.abs() <= 1e-16 {
                break;
            }
        }
        out.push((x, 2.0 / ((1.0 - x * x) * derivative * derivative)));
    }
    out
}

/// `∫_a^b g(s) ds` for a smooth `g` by 16-point Gauss-Legendre on panels, the panels doubled
/// until two estimates agree to 1e-14 of `∫|g|` (at most 4096 panels); `None` where `g` has no
/// value or the estimates do not settle.
pub fn integral(g: &dyn Fn(f64) -> Option<f64>, a: f64, b: f64) -> Option<f64> {
    if a == b {
        return Some(0.0);
    }
    thread_local! {
        static NODES: Vec<(f64, f64)> = gauss_legendre(16);
    }
    let estimate = |panels: usize| -> Option<(f64, f64)> {
        NODES.with(|nodes| {
            let h = (b - a) / panels as f64;
            let (mut sum, mut size) = (0.0, 0.0);
            for k in 0..panels {
                let mid = a + (k as f64 + 0.5) * h;
                for (x, w) in nodes {
                    let y = g(mid + 0.5 * h * x)?;
                    sum += w * y;
                    size += w * y.abs();
                }
            }
            Some((0.5 * h * sum, 0.5 * h.abs() * size))
        })
    };
    let mut panels = 1;
    let (mut last, _) = estimate(panels)?;
    while panels < 4096 {
        panels *= 2;
        let (next, size) = estimate(panels)?;
        if (next - last).abs() <= 1e-14 * size {
            return Some(next);
        }
        last = next;
    }
    None
}
