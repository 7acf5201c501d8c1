//! Switched forces (issue 15 item 4): a force written with `step`, `sign` or `if` derives and
//! simulates, and the rows follow the piecewise closed form. (The restart at each switch and
//! its bound on the rejected steps are tested in tests/switched_restart.rs.)

use motus::{Model, Settings};

/// The ink jet of (6.28a)–(6.28d) (the issue's Problem 6.17, a jet between two plates): a drop
/// enters the field between the deflection plates at the origin with `v0 i`; the electric force
/// `q E j` acts only between the plates, `0 <= x < d`, written `step(d - x)*q*E*j`; the weight
/// `-m g j` acts everywhere. With `c = q/m`, between the plates (6.28b)
/// `y = (c E - g) t^2/2`, `x = v0 t`; past the plates (`t > T = d/v0`) a free flight from
/// `h = (c E - g) T^2/2` (6.28d) with `y' = (c E - g) T`: `y = h + (c E - g) T (t - T) - g (t - T)^2/2`.
const JET: &str = include_str!("data/switched/jet.toml");

fn jet_closed_form(t: f64) -> (f64, f64, f64) {
    let (g, c_e, v0, d) = (9.81, 2.0 * 10.0 / 1.0, 2.0, 1.0);
    let big_t = d / v0;
    let a = c_e - g;
    if t <= big_t {
        (v0 * t, a * t * t / 2.0, a * t)
    } else {
        let s = t - big_t;
        let h = a * big_t * big_t / 2.0;
        (v0 * t, h + a * big_t * s - g * s * s / 2.0, a * big_t - g * s)
    }
}

#[test]
fn the_jet_follows_its_piecewise_closed_form_at_every_row() {
    let model = Model::from_toml(JET).unwrap();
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
        // rows in increasing time, each once, ending at t_end
        assert!(t.windows(2).all(|w| w[0] < w[1]), "dt {dt:?}: {t:?}");
        assert_eq!(*t.last().unwrap(), 1.5);
        if let Some(dt) = dt {
            // the grid rows: t0 + k dt (the last one t_end)
            for (k, tk) in t.iter().enumerate().take(t.len() - 1) {
                assert!((tk - k as f64 * dt).abs() < 1e-12, "dt {dt}: row {k} at {tk}");
            }
        }
        let rejected = run.stats.rejected.expect("DOP853 counts its rejections");
        eprintln!("dt {dt:?}: {} accepted, {rejected} rejected, {} rows", run.stats.accepted, run.len());
    }
}

/// A block on a spring with dry (Coulomb) friction, `m x'' = -k_s x - mu m g sign(x')`, from
/// rest at `x = A0`. Each half swing is a harmonic motion about the centre `s_n = f (-1)^n`,
/// `f = mu g/omega^2`, `omega^2 = k_s/m`: `x = s_n + (x_n - s_n) cos(omega (t - n pi/omega))`,
/// ending at rest at `t = (n + 1) pi/omega` in `x_{n+1} = 2 s_n - x_n`: the velocity
/// switches sign at every multiple of `pi/omega` (while `|x_n| > f`, so the block never sticks
/// within the run). The first switch, located as a stop condition `x' > 0`, is at `pi/omega`.
#[test]
fn dry_friction_switches_at_multiples_of_half_the_period() {
    let model = Model::from_toml(
        r#"
name = "block on a spring with dry friction"
[parameters]
m = 1.0
k_s = 4.0
mu = 0.02
g = 9.81
[coordinates]
system = "cartesian"
fixed = { y = "0", z = "0" }
[forces]
spring = "-k_s*x*i"
friction = "-mu*m*g*sign(x')*i"
[initial]
x = 1.0
"x'" = 0.0
"#,
    )
    .unwrap();
    let omega = 2.0f64;
    let f = 0.02 * 9.81 / (omega * omega);
    let half = std::f64::consts::PI / omega;
    let swings = 4;
    let t_end = swings as f64 * half + 0.3;
    let run = model.simulate(&Settings::default().t_end(t_end).rtol(1e-12).atol(1e-12)).unwrap();
    let (t, x, v) = (run.t(), run.column("x").unwrap(), run.column("x'").unwrap());
    let closed = |tt: f64| {
        let (mut xn, mut n) = (1.0f64, 0usize);
        while tt > (n + 1) as f64 * half {
            let s = if n % 2 == 0 { f } else { -f };
            xn = 2.0 * s - xn;
            n += 1;
        }
        let s = if n % 2 == 0 { f } else { -f };
        let phase = omega * (tt - n as f64 * half);
        (s + (xn - s) * phase.cos(), -(xn - s) * omega * phase.sin())
    };
    for i in 0..run.len() {
        let (xc, vc) = closed(t[i]);
        assert!((x[i] - xc).abs() < 1e-10, "x at t = {}: {} vs {xc}", t[i], x[i]);
        assert!((v[i] - vc).abs() < 1e-10, "x' at t = {}: {} vs {vc}", t[i], v[i]);
    }
    let rejected = run.stats.rejected.unwrap();
    eprintln!("{} accepted, {rejected} rejected for {swings} switches", run.stats.accepted);
    let first = model
        .simulate(&Settings::default().t_end(t_end).rtol(1e-12).atol(1e-12).stop_when("x' > 0"))
        .unwrap();
    let stop = first.stop.expect("the velocity changes sign");
    assert!((stop.t - half).abs() < 1e-10, "first switch at {} vs {half}", stop.t);
}

fn model_error(force: &str) -> String {
    let text = format!(
        "name = \"bad\"\n[parameters]\nm = 1.0\ng = 9.81\n[coordinates]\nsystem = \"cartesian\"\nfixed = {{ z = \"0\" }}\n[forces]\nbad = \"{force}\"\n[initial]\nx = 0.0\ny = 0.0\n\"x'\" = 0.0\n\"y'\" = 0.0\n"
    );
    match Model::from_toml(&text).and_then(|m| m.derive().map(|_| ())) {
        Ok(()) => panic!("{force}: accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn switching_mistakes_are_located() {
    // a comparison outside `if`: the span is the comparison, with the hint
    let e = model_error("(x < 1)*m*g*j");
    assert!(e.contains("comparison") && e.contains("x < 1") && e.contains("if("), "{e}");
    assert!(e.contains(":9:"), "no line: {e}");
    // `step` of a vector, a condition with a vector
    let e = model_error("step(i)*m*g*j");
    assert!(e.contains("step") && e.contains(":9:"), "{e}");
    let e = model_error("if(i < 1, m*g, 0)*j");
    assert!(e.contains("<") && e.contains(":9:"), "{e}");
}

/// `motus analyze` refuses a switched force (closed forms do not apply across a switch)
/// rather than giving the closed form of one side.
#[test]
fn analysis_refuses_a_switched_force() {
    let model = Model::from_toml(JET).unwrap();
    let err = model.analyze().expect_err("a switched force is not analysed");
    let text = err.to_string();
    assert!(text.contains("switch") && text.contains("step(x - d)") && text.contains("y''"), "{text}");
}
