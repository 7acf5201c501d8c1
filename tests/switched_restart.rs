//! The solver restarts at each switch (issue 15 item 4, src/simulation/switching.rs): with the
//! switching functions held per segment, the crossing located as an event and a fresh solve
//! from there, the rows follow the piecewise closed forms to 1e-10 and the step across a jump
//! is no longer rejected again and again.

use motus::{Model, Settings};
use motus_ode::{FnSystem, Options, Output, solve};

/// The ink jet of (6.28a)–(6.28d): the field force `q E j` acts between the plates,
/// `0 <= x < d`, written `step(d - x)*q*E*j`; the weight `-m g j` everywhere. With `c = q/m`,
/// between the plates (6.28b) `x = v0 t`, `y = (c E - g) t^2/2`; past them (`t > T = d/v0`)
/// a free flight from (6.28d) `h = (c E - g) T^2/2` with `y' = (c E - g) T`:
/// `y = h + (c E - g) T (t - T) - g (t - T)^2/2`.
const JET: &str = include_str!("data/switched/jet.toml");

const G: f64 = 9.81;

fn jet_closed_form(t: f64) -> (f64, f64, f64) {
    let (c_e, v0, d) = (2.0 * 10.0 / 1.0, 2.0, 1.0);
    let big_t = d / v0;
    let a = c_e - G;
    if t <= big_t {
        (v0 * t, a * t * t / 2.0, a * t)
    } else {
        let s = t - big_t;
        let h = a * big_t * big_t / 2.0;
        (v0 * t, h + a * big_t * s - G * s * s / 2.0, a * big_t - G * s)
    }
}

/// The rows are in increasing time, each once; on a grid, the grid's times `k dt` and `t_end`.
fn check_times(t: &[f64], dt: Option<f64>, t_end: f64) {
    assert!(t.windows(2).all(|w| w[0] < w[1]), "dt {dt:?}: {t:?}");
    assert_eq!(*t.last().unwrap(), t_end);
    if let Some(dt) = dt {
        let n = ((t_end / dt) * (1.0 - 1e-9)).ceil() as usize;
        assert_eq!(t.len(), n + 1, "dt {dt}: a grid row missing or repeated: {t:?}");
        for (k, tk) in t.iter().enumerate().take(t.len() - 1) {
            assert_eq!(*tk, k as f64 * dt, "dt {dt}: row {k}");
        }
    }
}

/// The rejected steps of the jump solved without a restart: the same force on motus-ode
/// directly, the jump inside the steps (what a run did before the restart).
fn jet_without_restart() -> (usize, usize) {
    let a = 2.0 * 10.0;
    let jet = FnSystem::new(4, move |_t, y: &[f64], dy: &mut [f64]| {
        let field = if 1.0 - y[0] > 0.0 {
            1.0
        } else if 1.0 - y[0] < 0.0 {
            0.0
        } else {
            0.5
        };
        dy[0] = y[1];
        dy[1] = 0.0;
        dy[2] = y[3];
        dy[3] = field * a - G;
    });
    let options = Options { rtol: 1e-12, atol: 1e-12, output: Output::Steps, ..Options::new(0.0, 1.5) };
    let solution = solve(&jet, &[0.0, 2.0, 0.0, 0.0], &options, &[]).unwrap();
    (solution.stats.accepted, solution.stats.rejected.unwrap())
}

#[test]
fn the_jet_follows_its_closed_form_with_few_rejected_steps() {
    let model = Model::from_toml(JET).unwrap();
    let (accepted_before, before) = jet_without_restart();
    for dt in [Some(0.05), Some(0.07), None] {
        let mut settings = Settings::default().t_end(1.5).rtol(1e-12).atol(1e-12);
        if let Some(dt) = dt {
            settings = settings.dt(dt);
        }
        let run = model.simulate(&settings).unwrap();
        let (t, x, y, v) =
            (run.t(), run.column("x").unwrap(), run.column("y").unwrap(), run.column("y'").unwrap());
        for i in 0..run.len() {
            let (xc, yc, vc) = jet_closed_form(t[i]);
            assert!((x[i] - xc).abs() < 1e-10, "dt {dt:?}: x at t = {}: {} vs {xc}", t[i], x[i]);
            assert!((y[i] - yc).abs() < 1e-10, "dt {dt:?}: y at t = {}: {} vs {yc}", t[i], y[i]);
            assert!((v[i] - vc).abs() < 1e-10, "dt {dt:?}: y' at t = {}: {} vs {vc}", t[i], v[i]);
        }
        check_times(t, dt, 1.5);
        let rejected = run.stats.rejected.expect("DOP853 counts its rejections");
        eprintln!(
            "jet, dt {dt:?}: {} accepted, {rejected} rejected with the restart \
             (without: {accepted_before} accepted, {before} rejected)",
            run.stats.accepted
        );
        assert!(rejected <= 3, "dt {dt:?}: {rejected} rejected steps at one switch");
        // the switch time: past the plates `y' = c E T - g t`, so each row there gives `T`
        for i in (0..run.len()).filter(|&i| t[i] > 0.5) {
            let switch = (v[i] + G * t[i]) / 20.0;
            assert!((switch - 0.5).abs() < 1e-10, "dt {dt:?}: the switch at {switch} (row t = {})", t[i]);
        }
    }
    assert!(before > 10, "the jump without a restart: only {before} rejected steps");
}

/// A block sliding on a rough floor, `m x'' = -mu m g sign(x')` (Coulomb friction), from
/// `x' = v0 > 0`: `x' = v0 - mu g t`, `x = v0 t - mu g t^2/2`, until it stops at
/// `t* = v0/(mu g)`.
const BLOCK: &str = r#"
name = "block with Coulomb friction"
[parameters]
m = 2.0
mu = 0.3
g = 9.81
[coordinates]
system = "cartesian"
fixed = { y = "0", z = "0" }
[forces]
friction = "-mu*m*g*sign(x')*i"
[initial]
x = 0.0
"x'" = 3.0
"#;

#[test]
fn coulomb_friction_stops_the_block_at_v0_over_mu_g() {
    let model = Model::from_toml(BLOCK).unwrap();
    let (v0, a) = (3.0, 0.3 * G);
    let t_stop = v0 / a;
    let run =
        model.simulate(&Settings::default().t_end(2.0).rtol(1e-12).atol(1e-12).stop_when("x' < 0")).unwrap();
    let stop = run.stop.as_ref().expect("the block stops");
    assert!((stop.t - t_stop).abs() < 1e-10, "stopped at {} vs {t_stop}", stop.t);
    let (t, x, v) = (run.t(), run.column("x").unwrap(), run.column("x'").unwrap());
    for i in 0..run.len() {
        assert!(
            (x[i] - (v0 * t[i] - a * t[i] * t[i] / 2.0)).abs() < 1e-10,
            "x at {}: {} {:?}",
            t[i],
            x[i],
            t
        );
        assert!((v[i] - (v0 - a * t[i])).abs() < 1e-10, "x' at {}", t[i]);
    }
    eprintln!("block: {} accepted, {:?} rejected", run.stats.accepted, run.stats.rejected);
    // without the stop: the block would stick (a sliding mode), which is refused, located
    let err = model.simulate(&Settings::default().t_end(2.0).rtol(1e-12).atol(1e-12)).expect_err("sticking");
    let text = format!("{err:#}");
    assert!(text.contains("sign(x')") && text.contains("sliding"), "{text}");
    let at: f64 = text.split("t = ").nth(1).and_then(|s| s.split(' ').next()).unwrap().parse().unwrap();
    assert!((at - t_stop).abs() < 1e-9, "the sliding found at {at} vs {t_stop}: {text}");
}

/// A ball meets a soft wall: the wall's force `-k_w min(x, 0) i` acts only where `x < 0` (a
/// region force). From `x = 1` at `x' = -v0`: free flight to the wall at `t1 = 1/v0`, then
/// `x = -(v0/w) sin(w (t - t1))` (`w^2 = k_w/m`) for half a period `pi/w`, then back out at
/// `x' = v0`: `x = v0 (t - t2)`, `t2 = t1 + pi/w`.
#[test]
fn a_ball_bounces_off_a_soft_wall() {
    let model = Model::from_toml(
        r#"
name = "ball and soft wall"
[parameters]
m = 1.0
k_w = 100.0
[coordinates]
system = "cartesian"
fixed = { y = "0", z = "0" }
[forces]
wall = "-k_w*min(x, 0)*i"
[initial]
x = 1.0
"x'" = -2.0
"#,
    )
    .unwrap();
    let (v0, w) = (2.0f64, 10.0f64);
    let (t1, t2) = (1.0 / v0, 1.0 / v0 + std::f64::consts::PI / w);
    let closed = |t: f64| {
        if t <= t1 {
            (1.0 - v0 * t, -v0)
        } else if t <= t2 {
            (-(v0 / w) * (w * (t - t1)).sin(), -v0 * (w * (t - t1)).cos())
        } else {
            (v0 * (t - t2), v0)
        }
    };
    for dt in [Some(0.01), None] {
        let mut settings = Settings::default().t_end(1.5).rtol(1e-12).atol(1e-12);
        if let Some(dt) = dt {
            settings = settings.dt(dt);
        }
        let run = model.simulate(&settings).unwrap();
        let (t, x, v) = (run.t(), run.column("x").unwrap(), run.column("x'").unwrap());
        for i in 0..run.len() {
            let (xc, vc) = closed(t[i]);
            assert!((x[i] - xc).abs() < 1e-10, "dt {dt:?}: x at t = {}: {} vs {xc}", t[i], x[i]);
            assert!((v[i] - vc).abs() < 1e-10, "dt {dt:?}: x' at t = {}: {} vs {vc}", t[i], v[i]);
        }
        check_times(t, dt, 1.5);
        let rejected = run.stats.rejected.unwrap();
        eprintln!(
            "soft wall, dt {dt:?}: {} accepted, {rejected} rejected for 2 switches",
            run.stats.accepted
        );
        assert!(rejected <= 6, "dt {dt:?}: {rejected} rejected steps at two switches");
    }
}

/// `max_steps` bounds the attempts of all the segments together.
#[test]
fn max_steps_counts_every_segment() {
    let model = Model::from_toml(JET).unwrap();
    let full = model.simulate(&Settings::default().t_end(1.5).rtol(1e-12).atol(1e-12)).unwrap();
    let attempts = full.stats.accepted + full.stats.rejected.unwrap();
    let err = model
        .simulate(&Settings::default().t_end(1.5).rtol(1e-12).atol(1e-12).max_steps(attempts - 1))
        .expect_err("one attempt short");
    assert!(format!("{err:#}").contains("max"), "{err:#}");
    model.simulate(&Settings::default().t_end(1.5).rtol(1e-12).atol(1e-12).max_steps(attempts)).unwrap();
}

/// The held system run natively and by the interpreter: the same rows and counts, bit for bit
/// (the JIT computes the interpreter's bits, modes included).
#[test]
fn native_and_interpreted_segments_agree() {
    let model = Model::from_toml(JET).unwrap();
    let settings = Settings::default().t_end(1.5).rtol(1e-12).atol(1e-12).dt(0.07);
    let interpreted = model.simulate(&settings.clone().native(false)).unwrap();
    let native = model.simulate(&settings.native(true)).unwrap();
    assert_eq!(interpreted, native);
}

/// Recorded crossings and a stop condition across the jet's switch (the segment loop passes
/// both to the solver with the switches): the crossing of `x > 1/4` (t = 1/8, before the
/// plates' edge), the apex `y' < 0` past the plates (`y' = a T - g (t - T) = 0`, so
/// `t = T + a T/g`, `a = c E - g`), and the stop `x > 2.8` (t = 1.4), each to 1e-10, with the
/// row at each crossing on the closed form.
#[test]
fn the_jet_records_crossings_and_stops_across_its_switch() {
    let model = Model::from_toml(JET).unwrap();
    let settings = Settings::default()
        .t_end(1.5)
        .rtol(1e-12)
        .atol(1e-12)
        .record_when("x > 1/4")
        .record_when("y' < 0")
        .stop_when("x > 2.8");
    let run = model.simulate(&settings).unwrap();
    let (a, big_t) = (2.0 * 10.0 - G, 0.5);
    let expected = [("x > 1/4", 0usize, 0.125), ("y' < 0", 1, big_t + a * big_t / G)];
    assert_eq!(run.crossings.len(), expected.len(), "{:?}", run.crossings);
    let names = run.names();
    let col = |c: &motus::Crossing, name: &str| c.values[names.iter().position(|n| n == name).unwrap()];
    for (c, (condition, index, t)) in run.crossings.iter().zip(expected) {
        assert_eq!((c.condition.as_str(), c.index), (condition, index));
        assert!((c.t - t).abs() < 1e-10, "{condition}: at {} against {t}", c.t);
        let (x, y, v) = jet_closed_form(c.t);
        assert!((col(c, "x") - x).abs() < 1e-10 && (col(c, "y") - y).abs() < 1e-10, "{condition}: {c:?}");
        assert!((col(c, "y'") - v).abs() < 1e-9, "{condition}: {c:?}");
    }
    let stop = run.stop.as_ref().expect("the run stops at x > 2.8");
    assert_eq!((stop.condition.as_str(), stop.index), ("x > 2.8", 0));
    assert!((stop.t - 1.4).abs() < 1e-10, "stopped at {}", stop.t);
    assert!(run.stats.rejected.unwrap() <= 3, "{:?}", run.stats);
    // a switching function in a condition is evaluated free (not held per segment), so its
    // becoming true is a transition the solver sees: x = 2 t passes 1.2 at t = 0.6
    let settings = Settings::default().t_end(1.5).rtol(1e-12).atol(1e-12).stop_when("step(x - 1.2) > 1/2");
    let stop = model.simulate(&settings).unwrap().stop.expect("the run stops where x > 1.2");
    assert!((stop.t - 0.6).abs() < 1e-10, "stopped at {}", stop.t);
}
