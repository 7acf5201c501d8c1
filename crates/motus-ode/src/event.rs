//! `Event`: a stop condition `g(t, y) < 0` (or `> 0`, `<= 0`, `>= 0`), watched on every step and
//! located exactly.

use std::fmt;

use crate::SolveError;
use crate::output::StateAt;

/// Which transition of `g` an [`Event`] stops on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Direction {
    /// The condition is `g < 0`: the event fires when `g` goes from `>= 0` to `< 0`.
    /// `y < 0` is `g = y`; `y < h` is `g = y - h`.
    Falling,
    /// The condition is `g > 0`: the event fires when `g` goes from `<= 0` to `> 0`.
    Rising,
    /// The condition is `g <= 0`: the event fires when `g` goes from `> 0` to `<= 0` (reaching
    /// zero counts). `y <= 0` is `g = y`. A condition that holds at `t0` (`g(t0) = 0`) fires
    /// only after `g` has been positive.
    FallingToZero,
    /// The condition is `g >= 0`: the event fires when `g` goes from `< 0` to `>= 0`.
    RisingToZero,
    /// The event fires when `g` takes the sign opposite to the last nonzero sign it had
    /// (zeros in between do not count; the first nonzero sign only arms the event).
    Either,
}

/// A stop condition on the trajectory: "stop when `g(t, y) < 0` becomes true" (for
/// [`Direction::Falling`]).
///
/// Only a *transition* fires: a condition already true at `t0` does not stop the solve at `t0`;
/// it fires the next time it becomes true after having been false. A condition that never
/// becomes true is not an error ([`Solution::stop`](crate::Solution::stop) is `None`).
///
/// `g` is evaluated at the end of every accepted step and at 7 interior points of it (from the
/// dense output), so a condition that holds for less than an eighth of a step can be missed:
/// bound [`Options::max_step`](crate::Options::max_step) if that matters. The first transition
/// is then located on the dense output by the Illinois method down to adjacent floating-point
/// times (relative width below 1e-15). The reported time is the end of that final bracket on the
/// side where the condition holds, so the condition is true in the last row of the solution.
/// A NaN value of `g` counts as "condition false".
///
/// With the explicit methods (DOP853, Dopri5), a condition that becomes true where the
/// right-hand side stops being finite (`x < 0` with a force `sqrt(x)`) is located on the
/// first-order extrapolation over the last failed step once the steps underflow at the edge;
/// Radau5 and BDF report the non-finite right-hand side there.
pub struct Event {
    /// The name reported in [`StopInfo`](crate::StopInfo), e.g. the condition's source text.
    pub name: String,
    pub direction: Direction,
    g: Box<EventFunction>,
    /// Whether a transition ends the solve; a recorded event ([`Event::recorded`]) does not.
    terminal: bool,
}

/// The function `g(t, y)` of an event.
type EventFunction = dyn Fn(f64, &[f64]) -> f64 + Send + Sync;

impl Event {
    /// An event on `g(t, y)` with the given direction.
    pub fn new(
        name: impl Into<String>,
        direction: Direction,
        g: impl Fn(f64, &[f64]) -> f64 + Send + Sync + 'static,
    ) -> Self {
        Self { name: name.into(), direction, g: Box::new(g), terminal: true }
    }

    /// An event that does not stop the solve: each transition (located as a stop's is) goes to
    /// [`Sink::crossing`](crate::Sink::crossing), and the event fires again once its condition
    /// has been false again.
    pub fn recorded(
        name: impl Into<String>,
        direction: Direction,
        g: impl Fn(f64, &[f64]) -> f64 + Send + Sync + 'static,
    ) -> Self {
        Self { terminal: false, ..Self::new(name, direction, g) }
    }

    /// Whether a transition ends the solve (`false` for [`Event::recorded`]).
    pub fn is_terminal(&self) -> bool {
        self.terminal
    }

    /// "Stop when `g < 0`" ([`Direction::Falling`]).
    pub fn falling(name: impl Into<String>, g: impl Fn(f64, &[f64]) -> f64 + Send + Sync + 'static) -> Self {
        Self::new(name, Direction::Falling, g)
    }

    /// "Stop when `g > 0`" ([`Direction::Rising`]).
    pub fn rising(name: impl Into<String>, g: impl Fn(f64, &[f64]) -> f64 + Send + Sync + 'static) -> Self {
        Self::new(name, Direction::Rising, g)
    }

    /// The value of `g` at `(t, y)`.
    pub fn value(&self, t: f64, y: &[f64]) -> f64 {
        (self.g)(t, y)
    }
}

impl fmt::Debug for Event {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Event")
            .field("name", &self.name)
            .field("direction", &self.direction)
            .field("terminal", &self.terminal)
            .finish_non_exhaustive()
    }
}

/// The strict sign of `g`; `None` for zero and NaN.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Sign {
    Negative,
    Positive,
}

impl Sign {
    pub(crate) fn of(g: f64) -> Option<Sign> {
        if g < 0.0 {
            Some(Sign::Negative)
        } else if g > 0.0 {
            Some(Sign::Positive)
        } else {
            None
        }
    }

    /// The condition "`g` has the opposite sign".
    fn opposite(self) -> Target {
        match self {
            Sign::Negative => Target::Above,
            Sign::Positive => Target::Below,
        }
    }
}

/// The condition whose becoming true fires an event.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Target {
    /// `g < 0`.
    Below,
    /// `g > 0`.
    Above,
    /// `g <= 0`.
    AtMost,
    /// `g >= 0`.
    AtLeast,
}

impl Target {
    /// Whether the condition holds for the value `g` (never for NaN).
    pub(crate) fn holds(self, g: f64) -> bool {
        match self {
            Target::Below => g < 0.0,
            Target::Above => g > 0.0,
            Target::AtMost => g <= 0.0,
            Target::AtLeast => g >= 0.0,
        }
    }
}

/// What an event has seen so far along the trajectory.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Watch {
    /// `g` at the last observed point.
    value: f64,
    /// Last nonzero sign of `g` (for [`Direction::Either`]).
    last_sign: Option<Sign>,
}

impl Watch {
    /// The watch after observing `g` at the initial point.
    pub(crate) fn new(g: f64) -> Self {
        let mut watch = Self { value: f64::NAN, last_sign: None };
        watch.observe(g);
        watch
    }

    /// `g` at the last observed point.
    pub(crate) fn value(&self) -> f64 {
        self.value
    }

    /// The condition whose becoming true fires the event, or `None` if it cannot fire yet.
    /// At the last observed point the condition is false whenever this is `Some`.
    pub(crate) fn target(&self, direction: Direction) -> Option<Target> {
        let armed = |target: Target| (!target.holds(self.value)).then_some(target);
        match direction {
            Direction::Falling => armed(Target::Below),
            Direction::Rising => armed(Target::Above),
            Direction::FallingToZero => armed(Target::AtMost),
            Direction::RisingToZero => armed(Target::AtLeast),
            Direction::Either => self.last_sign.map(Sign::opposite),
        }
    }

    pub(crate) fn observe(&mut self, g: f64) {
        self.value = g;
        if let Some(sign) = Sign::of(g) {
            self.last_sign = Some(sign);
        }
    }
}

/// Locates the transition of `g` to `target` in `[a, b]`, where the condition is false at `a`
/// and true at `b`, on the interpolant `state`. Returns the time on the true side of a bracket
/// of adjacent (or nearly adjacent) floating-point numbers, and the state there.
pub(crate) fn locate(
    event: &Event,
    target: Target,
    (mut a, mut ga): (f64, f64),
    (mut b, mut gb): (f64, f64),
    mut yb: Vec<f64>,
    state: &mut StateAt,
) -> Result<(f64, Vec<f64>), SolveError> {
    #[derive(PartialEq)]
    enum Moved {
        Start,
        A,
        B,
    }
    let mut moved = Moved::Start;
    let mut width_before = b - a;
    let mut stalled = 0;
    let mut yc = vec![0.0; yb.len()];
    // Bisection alone needs at most ~1100 halvings to reach adjacent floats from any bracket;
    // Illinois steps with a forced bisection every third stalled step need far fewer.
    for _ in 0..2000 {
        let mid = a + 0.5 * (b - a);
        if mid <= a || mid >= b || b - a <= 2.0 * f64::EPSILON * a.abs().max(b.abs()) {
            break;
        }
        let secant = b - gb * (b - a) / (gb - ga);
        let c = if stalled < 2 && secant > a && secant < b { secant } else { mid };
        state(c, &mut yc)?;
        let gc = event.value(c, &yc);
        if target.holds(gc) {
            if moved == Moved::B {
                ga *= 0.5; // Illinois: the retained end's value is halved so it moves next time.
            }
            (b, gb) = (c, gc);
            std::mem::swap(&mut yb, &mut yc);
            moved = Moved::B;
        } else {
            if moved == Moved::A {
                gb *= 0.5;
            }
            (a, ga) = (c, gc);
            moved = Moved::A;
        }
        // Safeguard: bisect when two steps in a row shrank the bracket by less than half.
        let width = b - a;
        stalled = if width > 0.5 * width_before { stalled + 1 } else { 0 };
        width_before = width;
        if !ga.is_finite() || !gb.is_finite() {
            stalled = 2;
        }
    }
    Ok((b, yb))
}
