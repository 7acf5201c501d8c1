//! Stop conditions: located exactly, recorded as the last row, fired on transitions only.

use std::f64::consts::PI;

use motus_ode::{Direction, Event, FnSystem, Method, Options, Output, Solution, solve};

const G: f64 = 9.81;
const H0: f64 = 1.0;
const V0: f64 = 5.0;

/// A projectile `y'' = -g` from height `H0` with upward speed `V0`, as `[y, y']`.
fn projectile(method: Method, output: Output) -> Solution {
    let system = FnSystem::new(2, |_t, y: &[f64], dy: &mut [f64]| {
        dy[0] = y[1];
        dy[1] = -G;
    });
    let options = Options { method, output, ..Options::new(0.0, 10.0) };
    solve(&system, &[H0, V0], &options, &[Event::falling("y < 0", |_t, y| y[0])]).unwrap()
}

/// The landing time: the positive root of `H0 + V0 t - g t²/2`.
fn landing() -> f64 {
    (V0 + (V0 * V0 + 2.0 * G * H0).sqrt()) / G
}

/// `x'' = -x` from `x = 1`: `x = cos t`, as `[x, x']`, with the given events, on `[0, 10]`.
fn cosine(events: &[Event]) -> Solution {
    let system = FnSystem::new(2, |_t, y: &[f64], dy: &mut [f64]| {
        dy[0] = y[1];
        dy[1] = -y[0];
    });
    solve(&system, &[1.0, 0.0], &Options::new(0.0, 10.0), events).unwrap()
}

/// Checks that `solution` stopped on event `index` at `t` (to `tol`), in its last row.
fn check_stop(solution: &Solution, index: usize, t: f64, tol: f64) {
    let stop = solution.stop.as_ref().expect("an event fires");
    assert_eq!(stop.event, index, "{stop:?}");
    assert!((stop.t - t).abs() <= tol, "stopped at {} instead of {t}", stop.t);
    assert_eq!(solution.last().0, stop.t);
    assert!(solution.t.windows(2).all(|w| w[0] < w[1]), "times increase");
}

#[test]
fn projectile_stops_at_the_ground_exactly() {
    let te = landing();
    for method in Method::ALL {
        let solution = projectile(method, Output::Steps);
        check_stop(&solution, 0, te, 1e-10);
        assert_eq!(solution.stop.as_ref().unwrap().name, "y < 0");
        // The last row is the state at the event: on the ground, falling at V0 - g te; the
        // condition holds there (the located time is on its true side).
        let (_, y) = solution.last();
        assert!(y[0] < 0.0 && y[0] > -1e-12, "{method}: height {}", y[0]);
        assert!((y[1] - (V0 - G * te)).abs() <= 1e-9, "{method}: speed {}", y[1]);
    }
    // DOP853 integrates the quadratic exactly: the time is found to rounding (measured 4e-15).
    let t = projectile(Method::Dop853, Output::Steps).stop.unwrap().t;
    assert!((t - te).abs() <= 1e-13);
}

#[test]
fn a_grid_ends_with_the_event_row() {
    let te = landing(); // 1.19
    let solution = projectile(Method::Dop853, Output::Grid(0.1));
    check_stop(&solution, 0, te, 1e-13);
    // 0, 0.1, ..., 1.1 from the grid, then the event.
    assert_eq!(solution.len(), 13);
    for (k, &t) in solution.t[..12].iter().enumerate() {
        assert_eq!(t, k as f64 * 0.1);
        let height = H0 + V0 * t - 0.5 * G * t * t;
        assert!((solution.row(k)[0] - height).abs() <= 1e-12, "row {k}");
    }
}

#[test]
fn an_event_that_never_fires_is_not_an_error() {
    let solution = cosine(&[Event::rising("x > 2", |_t, y| y[0] - 2.0)]);
    assert_eq!(solution.stop, None);
    assert_eq!(solution.last().0, 10.0);
}

#[test]
fn a_condition_true_at_t0_does_not_fire_at_t0() {
    // cos t > 0.5 holds at 0; it becomes false at pi/3 and true again at 5 pi/3.
    let solution = cosine(&[Event::rising("x > 0.5", |_t, y| y[0] - 0.5)]);
    check_stop(&solution, 0, 5.0 * PI / 3.0, 1e-9);
    // A condition that stays true never fires.
    let solution = cosine(&[Event::falling("x < 2", |_t, y| y[0] - 2.0)]);
    assert_eq!(solution.stop, None);
}

#[test]
fn a_condition_false_at_a_zero_start_fires_on_the_way_down() {
    // Launched from the ground: y = 0 at t0 is not "y < 0"; it fires on landing at 2 V0 / g.
    let system = FnSystem::new(2, |_t, y: &[f64], dy: &mut [f64]| {
        dy[0] = y[1];
        dy[1] = -G;
    });
    let ground = Event::falling("y < 0", |_t, y| y[0]);
    let solution = solve(&system, &[0.0, V0], &Options::new(0.0, 10.0), &[ground]).unwrap();
    check_stop(&solution, 0, 2.0 * V0 / G, 1e-13);
}

#[test]
fn either_direction_fires_on_the_first_sign_change() {
    let solution = cosine(&[Event::new("x = 0", Direction::Either, |_t, y| y[0])]);
    check_stop(&solution, 0, PI / 2.0, 1e-9);
    // x' = -sin t is 0 at t0: its first nonzero sign (negative) arms the event, which fires
    // when x' turns positive at pi.
    let solution = cosine(&[Event::new("x' = 0", Direction::Either, |_t, y| y[1])]);
    check_stop(&solution, 0, PI, 1e-9);
}

#[test]
fn the_earliest_of_several_events_stops() {
    let events = [
        Event::falling("x < -0.5", |_t, y| y[0] + 0.5), // 2 pi / 3
        Event::falling("x < 0", |_t, y| y[0]),          // pi / 2
        Event::rising("t > 3", |t, _y| t - 3.0),
    ];
    let solution = cosine(&events);
    check_stop(&solution, 1, PI / 2.0, 1e-9);
    assert_eq!(solution.stop.unwrap().name, "x < 0");
    // Time alone: exact to rounding.
    let solution = cosine(&events[2..]);
    check_stop(&solution, 0, 3.0, 1e-15);
}

#[test]
fn a_condition_on_a_reaction_of_the_state() {
    // A bead on top of a smooth sphere of radius r, sliding from rest at angle phi0: the
    // normal force N = m g cos(phi) - m r phi'^2 vanishes where cos(phi) = 2/3 cos(phi0)
    // (energy: r phi'^2 = 2 g (cos phi0 - cos phi)).
    let (r, phi0) = (1.0, 0.1);
    let system = FnSystem::new(2, move |_t, y: &[f64], dy: &mut [f64]| {
        dy[0] = y[1];
        dy[1] = G / r * y[0].sin();
    });
    let normal = Event::falling("N < 0", move |_t, y: &[f64]| G * y[0].cos() - r * y[1] * y[1]);
    let solution = solve(&system, &[phi0, 0.0], &Options::new(0.0, 10.0), &[normal]).unwrap();
    assert!(solution.stop.is_some());
    let phi = solution.last().1[0];
    assert!((phi.cos() - 2.0 / 3.0 * phi0.cos()).abs() <= 1e-9, "cos phi = {}", phi.cos());
}

#[test]
fn a_brief_dip_inside_a_step_is_seen() {
    // cos t < -0.9999 holds only within 0.0141 of pi, narrower than the sampling of DOP853's
    // steps (~0.3 / 8); with max_step = 0.05 the samples are 0.00625 apart and see it.
    let dip = [Event::falling("x < -0.9999", |_t, y| y[0] + 0.9999)];
    let system = FnSystem::new(2, |_t, y: &[f64], dy: &mut [f64]| {
        dy[0] = y[1];
        dy[1] = -y[0];
    });
    let options = Options { max_step: Some(0.05), ..Options::new(0.0, 10.0) };
    let solution = solve(&system, &[1.0, 0.0], &options, &dip).unwrap();
    check_stop(&solution, 0, PI - 0.9999f64.acos(), 1e-9);
}

/// `x'' = -sqrt(x)` from rest at `x = 1`, as `[x, x']`: the right-hand side is NaN for `x < 0`,
/// so every step across `x = 0` fails. Energy: `x'²/2 + (2/3) x^(3/2) = 2/3`, and the time to
/// reach `x = 0` is `(sqrt(3)/2) ∫₀¹ (1 - x^(3/2))^(-1/2) dx = (sqrt(3)/2)(2/3) B(2/3, 1/2)`.
fn root_force(method: Method, event: Event) -> Result<Solution, motus_ode::SolveError> {
    let system = FnSystem::new(2, |_t, y: &[f64], dy: &mut [f64]| {
        dy[0] = y[1];
        dy[1] = -y[0].sqrt();
    });
    let options = Options { method, ..Options::new(0.0, 10.0) };
    solve(&system, &[1.0, 0.0], &options, &[event])
}

#[test]
fn a_condition_at_the_edge_of_the_equations_domain_stops_there() {
    // (sqrt(3)/2)(2/3) Γ(2/3) Γ(1/2) / Γ(7/6)
    let te = 1.493_668_400_444_373_2;
    for method in [Method::Dop853, Method::Dopri5] {
        let solution = root_force(method, Event::falling("x < 0", |_t, y| y[0])).unwrap();
        check_stop(&solution, 0, te, 1e-9);
        let (_, y) = solution.last();
        assert!(y[0] < 0.0 && y[0] > -1e-12, "{method}: x = {}", y[0]);
        assert!((y[1] + (4.0f64 / 3.0).sqrt()).abs() <= 1e-8, "{method}: x' = {}", y[1]);
    }
    // A condition beyond the edge never becomes true on a defined state: the solve fails with
    // the non-finite derivative near the edge, as without a condition.
    for method in Method::ALL {
        match root_force(method, Event::falling("x < -1", |_t, y| y[0] + 1.0)) {
            Err(motus_ode::SolveError::NonFiniteRhs { t, component: 1, .. }) => {
                assert!(t > te - 1e-6 && t < te + 0.5, "{method}: t = {t}")
            }
            other => panic!("{method}: {other:?}"),
        }
    }
}
