//! `solve_into`: the rows handed to a `Sink` as they are computed are those of `solve`, bit for
//! bit; a failure leaves the rows computed before it and the counts; the sink can stop the
//! solve; no allocation per row. Also the inclusive stop conditions (`<= 0`, `>= 0`) and the
//! overflow diagnostic.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ops::ControlFlow;

use motus_ode::{Direction, Event, FnSystem, Method, Options, Output, Sink, SolveError, solve, solve_into};

/// Counts the allocations of the current thread (the tests run in parallel threads).
struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|a| a.set(a.get() + 1));
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|a| a.set(a.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(|a| a.get())
}

/// The rows a sink received, flattened as `Solution` has them.
#[derive(Default)]
struct Kept {
    t: Vec<f64>,
    y: Vec<f64>,
    /// Stop after this many rows.
    limit: Option<usize>,
}

impl Sink for Kept {
    fn row(&mut self, t: f64, y: &[f64]) -> ControlFlow<()> {
        if self.limit == Some(self.t.len()) {
            return ControlFlow::Break(());
        }
        self.t.push(t);
        self.y.extend_from_slice(y);
        ControlFlow::Continue(())
    }
}

/// Counts rows, keeps nothing.
struct Count(usize);

impl Sink for Count {
    fn row(&mut self, _t: f64, _y: &[f64]) -> ControlFlow<()> {
        self.0 += 1;
        ControlFlow::Continue(())
    }
}

/// A damped oscillator `x'' = -x - 0.1 x'` as `[x, x']`.
fn oscillator() -> FnSystem<impl Fn(f64, &[f64], &mut [f64])> {
    FnSystem::new(2, |_t, y: &[f64], dy: &mut [f64]| {
        dy[0] = y[1];
        dy[1] = -y[0] - 0.1 * y[1];
    })
}

#[test]
fn streamed_rows_are_the_collected_rows() {
    let system = oscillator();
    let mut compared = 0;
    for method in Method::ALL {
        for output in [Output::Grid(0.07), Output::Steps] {
            for with_event in [false, true] {
                let events: Vec<Event> = if with_event {
                    vec![Event::falling("x < -0.5", |_t, y| y[0] + 0.5)]
                } else {
                    Vec::new()
                };
                let options = Options { method, output, rtol: 1e-8, atol: 1e-10, ..Options::new(0.0, 20.0) };
                let solution = solve(&system, &[1.0, 0.0], &options, &events).unwrap();
                let mut kept = Kept::default();
                let streamed = solve_into(&system, &[1.0, 0.0], &options, &events, &mut kept).unwrap();
                let case = format!("{method} {output:?} events {with_event}");
                assert_eq!(kept.t, solution.t, "{case}");
                assert_eq!(kept.y, solution.y, "{case}");
                assert_eq!(streamed.stop, solution.stop, "{case}");
                assert_eq!(streamed.stats, solution.stats, "{case}");
                assert_eq!(streamed.stop.is_some(), with_event, "{case}");
                compared += 1;
            }
        }
    }
    assert_eq!(compared, 16);
}

/// `max_steps` reached (300 attempts, short of `t_end = 1000`): the sink has every row up to the
/// failure, and the counts are those of the attempts made.
#[test]
fn a_failure_leaves_the_rows_computed_before_it() {
    let system = oscillator();
    for method in Method::ALL {
        let options =
            Options { method, output: Output::Grid(0.5), max_steps: 300, ..Options::new(0.0, 1000.0) };
        let mut kept = Kept::default();
        let failure = solve_into(&system, &[1.0, 0.0], &options, &[], &mut kept).unwrap_err();
        let SolveError::TooManySteps { t, max_steps: 300 } = failure.error else {
            panic!("{method}: {:?}", failure.error)
        };
        assert!(kept.t.len() > 2, "{method}: {} rows", kept.t.len());
        assert_eq!(kept.t[0], 0.0);
        assert!(kept.t.iter().enumerate().all(|(k, tk)| *tk == k as f64 * 0.5), "{method}: the grid");
        let last = *kept.t.last().unwrap();
        assert!(last <= t && t < last + 0.5 + 1e-9, "{method}: rows to {last}, stopped at {t}");
        assert!(failure.stats.accepted > 0, "{method}");
        if let Some(steps) = failure.stats.steps() {
            assert_eq!(steps, 300, "{method}: every attempt counted");
        }
        assert!(failure.stats.rhs_evaluations > failure.stats.accepted, "{method}");
    }
}

#[test]
fn the_sink_can_stop_the_solve() {
    let system = oscillator();
    let options = Options { output: Output::Grid(0.1), ..Options::new(0.0, 10.0) };
    let mut kept = Kept { limit: Some(25), ..Kept::default() };
    let failure = solve_into(&system, &[1.0, 0.0], &options, &[], &mut kept).unwrap_err();
    assert_eq!(kept.t.len(), 25);
    // the 26th row, refused, is at 2.5
    assert_eq!(failure.error, SolveError::Halted { t: 25.0 * 0.1 });
}

/// The rows come from one reused buffer: a solve with 100 times more rows makes exactly as
/// many allocations (the steps do not depend on the grid, the dense output is evaluated in
/// place).
#[test]
fn no_allocation_per_row() {
    let system = oscillator();
    let run = |dt: f64| {
        let options = Options { output: Output::Grid(dt), ..Options::new(0.0, 10.0) };
        let mut count = Count(0);
        let before = allocations();
        let streamed = solve_into(&system, &[1.0, 0.0], &options, &[], &mut count).unwrap();
        (allocations() - before, count.0, streamed.stats.accepted)
    };
    let (few, rows_few, steps_few) = run(0.01);
    let (many, rows_many, steps_many) = run(0.0001);
    assert_eq!((rows_few, rows_many), (1001, 100_001));
    assert_eq!(steps_few, steps_many);
    assert_eq!(few, many, "allocations: {few} for 10^3 rows, {many} for 10^5");
    assert!(few < 50, "{few} allocations");
}

/// `g <= 0` and `g >= 0` fire on the transition from false, and count zero as true: a
/// condition that holds at `t0` (g = 0) fires only after it has been false.
#[test]
fn inclusive_conditions_fire_only_after_being_false() {
    // x'' = -x from x = 0, x' = 1: x = sin t
    let system = FnSystem::new(2, |_t, y: &[f64], dy: &mut [f64]| {
        dy[0] = y[1];
        dy[1] = -y[0];
    });
    let options = Options { output: Output::Grid(0.5), ..Options::new(0.0, 10.0) };
    let stop_from = |y0: [f64; 2], direction: Direction| {
        let event = Event::new("x", direction, |_t, y: &[f64]| y[0]);
        solve(&system, &y0, &options, &[event]).unwrap().stop.map(|s| s.t)
    };
    let stop = |direction: Direction| stop_from([0.0, 1.0], direction);
    let pi = std::f64::consts::PI;
    // the solution's own error at rtol = 1e-10 bounds how close to pi a crossing can be
    // x <= 0 holds at t0; false once x > 0, true again at pi
    let t = stop(Direction::FallingToZero).expect("fires");
    assert!((t - pi).abs() < 1e-9, "{t}");
    // x < 0 is false at t0 and first true just after pi
    let t = stop(Direction::Falling).expect("fires");
    assert!((t - pi).abs() < 1e-9, "{t}");
    // x > 0 is false at t0 and true at once
    let t = stop(Direction::Rising).expect("fires");
    assert!(t < 1e-6, "{t}");
    // x >= 0 holds at t0 and while x > 0; false after pi, true again at 2 pi
    let t = stop(Direction::RisingToZero).expect("fires");
    assert!((t - 2.0 * pi).abs() < 1e-9, "{t}");
    // from x = 0 going down (x = -sin t): x <= 0 holds from t0 to pi, fires at 2 pi; x < 0 at once
    let t = stop_from([0.0, -1.0], Direction::FallingToZero).expect("fires");
    assert!((t - 2.0 * pi).abs() < 1e-9, "{t}");
    let t = stop_from([0.0, -1.0], Direction::Falling).expect("fires");
    assert!(t < 1e-6, "{t}");
    // the state at the stop satisfies the condition
    let event = Event::new("x >= 0", Direction::RisingToZero, |_t, y: &[f64]| y[0]);
    let solution = solve(&system, &[0.0, 1.0], &options, &[event]).unwrap();
    assert!(solution.last().1[0] >= 0.0);
}

/// Values beyond what the error control can scale: named as an overflow at the time and
/// component, not as a step-size underflow.
#[test]
fn an_overflow_is_not_a_step_size_underflow() {
    let system = oscillator();
    for (y0, component) in [([1e300, 0.0], 1), ([0.0, 1e308], 0)] {
        let error = solve(&system, &y0, &Options::new(0.0, 10.0), &[]).unwrap_err();
        match error {
            SolveError::Overflow { t, component: c, value } => {
                assert_eq!((t, c), (0.0, component), "{y0:?}");
                assert!(value.abs() >= 1e300, "{value}");
            }
            other => panic!("{y0:?}: {other}"),
        }
        assert!(error.to_string().starts_with("the numbers overflow at t = 0: component"), "{error}");
    }
}

/// Numbers in messages in their shortest form.
#[test]
fn messages_show_short_numbers() {
    let options = Options { output: Output::Grid(1e-300), ..Options::new(0.0, 10.0) };
    let error = solve(&oscillator(), &[1.0, 0.0], &options, &[]).unwrap_err();
    assert_eq!(
        error.to_string(),
        "invalid option `dt` = 1e-300: gives more than 1e9 grid intervals over [t0, t_end]"
    );
}
