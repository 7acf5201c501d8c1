//! Recorded events (`Event::recorded`): every transition located and handed to
//! `Sink::crossing` without stopping the solve; the rows are those of a solve without them.

use motus_ode::{Direction, Event, FnSystem, Method, Options, Output, Sink, solve, solve_into};
use std::f64::consts::PI;
use std::ops::ControlFlow;

#[derive(Default)]
struct Collected {
    rows: Vec<(f64, Vec<f64>)>,
    crossings: Vec<(usize, f64, Vec<f64>)>,
}

impl Sink for Collected {
    fn row(&mut self, t: f64, y: &[f64]) -> ControlFlow<()> {
        self.rows.push((t, y.to_vec()));
        ControlFlow::Continue(())
    }
    fn crossing(&mut self, event: usize, t: f64, y: &[f64]) -> ControlFlow<()> {
        self.crossings.push((event, t, y.to_vec()));
        ControlFlow::Continue(())
    }
}

/// `y'' = -y` from `y = 1, y' = 0`: `y = cos t`, `y' = -sin t`.
fn oscillator() -> FnSystem<impl Fn(f64, &[f64], &mut [f64])> {
    FnSystem::new(2, |_t, y: &[f64], dy: &mut [f64]| {
        dy[0] = y[1];
        dy[1] = -y[0];
    })
}

#[test]
fn every_zero_of_cos_is_recorded_and_the_rows_are_unchanged() {
    for method in [Method::Dop853, Method::Dopri5, Method::Radau5] {
        for output in [Output::Steps, Output::Grid(0.7)] {
            let mut options = Options::new(0.0, 20.0);
            options.method = method;
            options.rtol = 1e-12;
            options.atol = 1e-12;
            options.output = output;
            let events = vec![
                // y < 0: cos t falls through zero at pi/2 + 2k pi
                Event::recorded("y < 0", Direction::Falling, |_t, y: &[f64]| y[0]),
                // y > 0: at 3 pi/2 + 2k pi
                Event::recorded("y > 0", Direction::Rising, |_t, y: &[f64]| y[0]),
            ];
            let mut sink = Collected::default();
            let done = solve_into(&oscillator(), &[1.0, 0.0], &options, &events, &mut sink).unwrap();
            assert!(done.stop.is_none(), "{method:?}: a recorded event stopped the solve");
            let expected: Vec<(usize, f64)> =
                (0..7).map(|k| (k % 2, PI / 2.0 + k as f64 * PI)).filter(|(_, t)| *t < 20.0).collect();
            assert_eq!(sink.crossings.len(), expected.len(), "{method:?} {output:?}");
            for ((i, t, y), (ei, et)) in sink.crossings.iter().zip(&expected) {
                assert_eq!(i, ei);
                let tol = if method == Method::Dop853 { 1e-10 } else { 1e-7 };
                assert!((t - et).abs() < tol, "{method:?}: crossing at {t}, expected {et}");
                // the state at the located time: y = cos t there
                assert!((y[0] - t.cos()).abs() < tol && (y[1] + t.sin()).abs() < tol);
            }
            // the rows are those of the same solve without the recorded events
            let plain = solve(&oscillator(), &[1.0, 0.0], &options, &[]).unwrap();
            assert_eq!(sink.rows.len(), plain.len());
            for ((t, y), (pt, py)) in sink.rows.iter().zip(plain.rows()) {
                assert_eq!((t.to_bits(), y.as_slice()), (pt.to_bits(), py));
            }
        }
    }
}

#[test]
fn crossings_after_a_stop_are_not_recorded() {
    let mut options = Options::new(0.0, 20.0);
    options.rtol = 1e-12;
    options.atol = 1e-12;
    // stop at t = 6 (between the crossings at 3 pi/2 and 5 pi/2)
    let events = vec![
        Event::recorded("y < 0", Direction::Either, |_t, y: &[f64]| y[0]),
        Event::rising("t > 6", |t, _y: &[f64]| t - 6.0),
    ];
    let mut sink = Collected::default();
    let done = solve_into(&oscillator(), &[1.0, 0.0], &options, &events, &mut sink).unwrap();
    let stop = done.stop.expect("the terminal event stops the solve");
    assert_eq!(stop.event, 1);
    assert!((stop.t - 6.0).abs() < 1e-12);
    let times: Vec<f64> = sink.crossings.iter().map(|c| c.1).collect();
    assert_eq!(times.len(), 2, "{times:?}");
    assert!((times[0] - PI / 2.0).abs() < 1e-10 && (times[1] - 1.5 * PI).abs() < 1e-10);
}

#[test]
fn a_sink_can_end_the_solve_at_a_crossing() {
    struct First(usize);
    impl Sink for First {
        fn row(&mut self, _t: f64, _y: &[f64]) -> ControlFlow<()> {
            ControlFlow::Continue(())
        }
        fn crossing(&mut self, _event: usize, _t: f64, _y: &[f64]) -> ControlFlow<()> {
            self.0 += 1;
            ControlFlow::Break(())
        }
    }
    let options = Options::new(0.0, 20.0);
    let events = vec![Event::recorded("y < 0", Direction::Falling, |_t, y: &[f64]| y[0])];
    let mut sink = First(0);
    let failure = solve_into(&oscillator(), &[1.0, 0.0], &options, &events, &mut sink).unwrap_err();
    assert!(matches!(failure.error, motus_ode::SolveError::Halted { .. }), "{:?}", failure.error);
    assert_eq!(sink.0, 1);
}

#[test]
fn a_prescribed_motion_records_its_crossings() {
    // dimension 0: the event depends on t only
    let system = FnSystem::new(0, |_t, _y: &[f64], _dy: &mut [f64]| {});
    let mut options = Options::new(0.0, 10.0);
    options.output = Output::Grid(0.5);
    let events = vec![Event::recorded("sin(t) < 0", Direction::Falling, |t, _y: &[f64]| t.sin())];
    let mut sink = Collected::default();
    let done = solve_into(&system, &[], &options, &events, &mut sink).unwrap();
    assert!(done.stop.is_none());
    let times: Vec<f64> = sink.crossings.iter().map(|c| c.1).collect();
    assert_eq!(times.len(), 2, "{times:?}"); // pi and 3 pi
    assert!((times[0] - PI).abs() < 1e-12 && (times[1] - 3.0 * PI).abs() < 1e-12);
    assert_eq!(sink.rows.len(), 21);
}
