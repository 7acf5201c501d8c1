//! A switch held by the equations and also written in a condition (issue 15 item 4; the
//! lead's review of session 10, finding 3): the equations read `step(x - a)` from its mode
//! (held per segment, switching.rs), the condition must see it free, or the condition is
//! already true when the segment after the switch starts and its becoming true is never seen
//! (a silent run to t_end). `TapeBuilder::lowering_free` keeps the free lowering's memo apart.

use motus::{Model, Settings, Trajectory};

const PUSH: &str = include_str!("data/switched/push-until.toml");

/// The crossing of `x = a` by `x = v0 t + (F/m) t^2/2` (v0 = 1, F/m = 2, a = 2):
/// `t^2 + t - 2 = 0`, `t = 1`.
const CROSSING: f64 = 1.0;

/// The push model run to t = 2 at tolerances 1e-12, natively or interpreted, with the
/// condition `with_condition` adds (a stop or a recorded one).
fn run_push(native: bool, with_condition: impl FnOnce(Settings) -> Settings) -> Trajectory {
    let model = Model::from_toml(PUSH).unwrap();
    let settings = Settings::default().t_end(2.0).rtol(1e-12).atol(1e-12).native(native);
    model.simulate(&with_condition(settings)).unwrap()
}

#[test]
fn a_condition_on_a_held_switch_stops_at_the_crossing() {
    for native in [true, false] {
        let run = run_push(native, |settings| settings.stop_when("step(x - a) > 1/2"));
        let stop = run.stop.as_ref().unwrap_or_else(|| panic!("native {native}: no stop at the crossing"));
        assert_eq!((stop.condition.as_str(), stop.index), ("step(x - a) > 1/2", 0));
        assert!((stop.t - CROSSING).abs() < 1e-10, "native {native}: stopped at {}", stop.t);
        let (x, v) = (run.column("x").unwrap(), run.column("x'").unwrap());
        let last = run.len() - 1;
        assert!((x[last] - 2.0).abs() < 1e-10 && (v[last] - 3.0).abs() < 1e-10, "{} {}", x[last], v[last]);
    }
}

/// The equations still hold the switch (the restart at it): past the crossing the push is off,
/// `x = a + 3 (t - 1)`, `x' = 3`, with no stop condition and with a recorded crossing.
#[test]
fn the_equations_still_hold_the_switch() {
    for native in [true, false] {
        let run = run_push(native, |settings| settings.record_when("step(x - a) > 1/2"));
        assert!(run.stop.is_none());
        assert_eq!(run.crossings.len(), 1, "native {native}: {:?}", run.crossings);
        assert!((run.crossings[0].t - CROSSING).abs() < 1e-10, "native {native}: {:?}", run.crossings);
        let (t, x, v) = (run.t(), run.column("x").unwrap(), run.column("x'").unwrap());
        for i in 0..run.len() {
            let (xc, vc) = if t[i] <= CROSSING {
                (t[i] + t[i] * t[i], 1.0 + 2.0 * t[i])
            } else {
                (2.0 + 3.0 * (t[i] - 1.0), 3.0)
            };
            assert!((x[i] - xc).abs() < 1e-10 && (v[i] - vc).abs() < 1e-10, "native {native}: t = {}", t[i]);
        }
        assert!(run.stats.rejected.unwrap() <= 3, "native {native}: {:?}", run.stats);
    }
}
