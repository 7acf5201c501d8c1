//! A system of dimension 0 (a prescribed motion): rows on the output grid, and events of `t`
//! alone located to adjacent floats, as for any other system.

use motus_ode::{Event, FnSystem, Options, Output, Stats, solve};

fn empty() -> FnSystem<impl Fn(f64, &[f64], &mut [f64])> {
    FnSystem::new(0, |_t, _y: &[f64], _dy: &mut [f64]| {})
}

#[test]
fn rows_on_the_grid_and_no_work() {
    let options = Options { output: Output::Grid(0.25), ..Options::new(0.0, 1.0) };
    let s = solve(&empty(), &[], &options, &[]).unwrap();
    assert_eq!(s.dim, 0);
    assert_eq!(s.t, vec![0.0, 0.25, 0.5, 0.75, 1.0]);
    assert!(s.y.is_empty());
    assert!(s.stop.is_none());
    assert_eq!(s.stats, Stats::default());
    // the solver's "steps": the one interval [t0, t_end]
    let steps = solve(&empty(), &[], &Options::new(0.0, 1.0), &[]).unwrap();
    assert_eq!(steps.t, vec![0.0, 1.0]);
}

#[test]
fn an_event_of_t_is_located_to_adjacent_floats() {
    // cos(t) < 0 becomes true at pi/2: the stop is the first float where it holds
    let options = Options { output: Output::Grid(0.5), ..Options::new(0.0, 3.0) };
    let events = [Event::falling("cos(t) < 0", |t, _| t.cos())];
    let s = solve(&empty(), &[], &options, &events).unwrap();
    let stop = s.stop.expect("cos(t) turns negative before t = 3");
    assert_eq!(stop.event, 0);
    assert_eq!(stop.name, "cos(t) < 0");
    assert!(stop.t.cos() < 0.0, "the condition holds at the stop");
    let before = f64::from_bits(stop.t.to_bits() - 1);
    assert!(before.cos() >= 0.0, "and not one float before");
    assert!((stop.t - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    // the rows: the grid up to 1.5, then the stop
    assert_eq!(s.t, vec![0.0, 0.5, 1.0, 1.5, stop.t]);
}

#[test]
fn the_earliest_of_two_events_stops_and_a_true_start_does_not_fire() {
    let options = Options { output: Output::Grid(1.0), ..Options::new(0.0, 2.0) };
    let events = [
        // true at t0: fires only after being false, so never here
        Event::falling("t > -1", |t, _| -1.0 - t),
        Event::rising("t > 0.7", |t, _| t - 0.7),
        Event::rising("t > 0.3", |t, _| t - 0.3),
    ];
    let s = solve(&empty(), &[], &options, &events).unwrap();
    let stop = s.stop.unwrap();
    assert_eq!((stop.event, stop.name.as_str()), (2, "t > 0.3"));
    assert!(stop.t > 0.3 && f64::from_bits(stop.t.to_bits() - 1) <= 0.3);
}
