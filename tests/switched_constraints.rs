//! The restart at switches on the `[constraints]` path and the mass-matrix form (issue 15
//! item 4; the lead's review of session 10, finding 4). With `[constraints]` the explicit
//! system is held and solved segment by segment as without them (switching.rs), each segment
//! projected onto the constraints; the mass-matrix form holds no switches, so a switched
//! mass-matrix form is refused with the switch named (never stepped across the jump silently).

use motus::{Form, Model, Settings};

const BEAD: &str = include_str!("data/switched/bead-on-wire-pushed.toml");

const G: f64 = 9.81;

/// Hand computation (the model file's header): along the wire `y = x` the push `F i` gives
/// `F/sqrt(2)` and the weight `-m g/sqrt(2)`, so `x'' = y'' = (F step(T - t) - m g)/(2 m)`.
/// From `x = 0`, `x' = v0 = 1` (m = 1, F = 30, T = 1/2): `a1 = (F - g)/2` until `T`,
/// `x = v0 t + a1 t^2/2`; then `a2 = -g/2`: `x = x(T) + x'(T) (t - T) + a2 (t - T)^2/2`
/// with `x'(T) = v0 + a1 T`, the kink of `x'` at `T` (its slope jumps from a1 to a2).
fn bead(t: f64) -> (f64, f64) {
    let (v0, a1, a2, big_t) = (1.0, (30.0 - G) / 2.0, -G / 2.0, 0.5);
    if t <= big_t {
        (v0 * t + a1 * t * t / 2.0, v0 + a1 * t)
    } else {
        let s = t - big_t;
        let (xt, vt) = (v0 * big_t + a1 * big_t * big_t / 2.0, v0 + a1 * big_t);
        (xt + vt * s + a2 * s * s / 2.0, vt + a2 * s)
    }
}

#[test]
fn a_switched_force_under_constraints_restarts_at_the_switch() {
    let model = Model::from_toml(BEAD).unwrap();
    for (native, dt) in [(true, Some(0.05)), (false, Some(0.07)), (true, None)] {
        let mut settings = Settings::default().t_end(1.2).rtol(1e-12).atol(1e-12).native(native);
        if let Some(dt) = dt {
            settings = settings.dt(dt);
        }
        let run = model.simulate(&settings).unwrap();
        let (t, x, y) = (run.t(), run.column("x").unwrap(), run.column("y").unwrap());
        let (vx, vy) = (run.column("x'").unwrap(), run.column("y'").unwrap());
        for i in 0..run.len() {
            let (xc, vc) = bead(t[i]);
            let at = format!("native {native}, dt {dt:?}, t = {}", t[i]);
            assert!(
                (x[i] - xc).abs() < 1e-10 && (y[i] - xc).abs() < 1e-10,
                "{at}: {} {} vs {xc}",
                x[i],
                y[i]
            );
            assert!(
                (vx[i] - vc).abs() < 1e-10 && (vy[i] - vc).abs() < 1e-10,
                "{at}: {} {} vs {vc}",
                vx[i],
                vy[i]
            );
        }
        assert!(t.windows(2).all(|w| w[0] < w[1]), "{t:?}");
        let rejected = run.stats.rejected.unwrap();
        eprintln!("bead, native {native}, dt {dt:?}: {} accepted, {rejected} rejected", run.stats.accepted);
        assert!(rejected <= 3, "native {native}, dt {dt:?}: {rejected} rejected steps at one switch");
        assert!(run.drift.is_some_and(|d| d < 1e-12), "drift {:?}", run.drift);
    }
    // the kink located: past T every row's x' = x'(T) - (g/2)(t - T) gives back T
    let run = model.simulate(&Settings::default().t_end(1.2).rtol(1e-12).atol(1e-12)).unwrap();
    let (t, v) = (run.t(), run.column("x'").unwrap());
    let (v0, a1) = (1.0, (30.0 - G) / 2.0);
    for i in (0..run.len()).filter(|&i| t[i] > 0.5) {
        // x' = v0 + a1 T - (g/2)(t - T)  =>  T = (x' - v0 + (g/2) t)/(a1 + g/2)
        let switch = (v[i] - v0 + G / 2.0 * t[i]) / (a1 + G / 2.0);
        assert!((switch - 0.5).abs() < 1e-10, "the switch at {switch} (row t = {})", t[i]);
    }
    // the switch seen by a stop condition too (evaluated free)
    let stop = model
        .simulate(&Settings::default().t_end(1.2).rtol(1e-12).atol(1e-12).stop_when("step(T - t) < 1/2"))
        .unwrap()
        .stop
        .expect("the push ends at T");
    assert!((stop.t - 0.5).abs() < 1e-10, "stopped at {}", stop.t);
}

#[test]
fn the_mass_matrix_form_refuses_a_switch() {
    let model = Model::from_toml(include_str!("data/switched/jet.toml")).unwrap();
    let settings = Settings::default().t_end(1.0).form(Form::MassMatrix);
    let e = model.simulate(&settings).expect_err("a switched mass-matrix form is refused").to_string();
    assert!(e.contains("step(") && e.contains("mass-matrix") && e.contains("--form explicit"), "{e}");
    // the explicit form (and auto, which picks it here) runs it
    for form in [Form::Explicit, Form::Auto] {
        let run = model.simulate(&Settings::default().t_end(1.0).form(form)).unwrap();
        assert!(run.stats.rejected.unwrap() <= 3, "{form:?}: {:?}", run.stats);
    }
}
