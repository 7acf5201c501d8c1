//! The chapter's worked examples as model files (`examples/*.toml`), each derived and checked
//! against the chapter: exactly after the normal form where the chapter gives the equation,
//! through the closed-form solutions where it gives those (a closed form must satisfy the
//! derived equation identically), and numerically where it gives numbers. Each also has a
//! reviewed snapshot of its text output.

use motus::expr::{Expr, Symbol};
use motus_model::{derive_model, load};

mod common;
use common::{chapter, derive, example, p, text};

/// `e` at the model's parameter values, with `extra` values for other symbols (and for
/// parameters to override).
fn value(model: &str, e: &Expr, extra: &[(&str, f64)]) -> f64 {
    let m = load(example(model)).expect("model");
    let env = |s: Symbol| {
        extra
            .iter()
            .find(|(n, _)| p(n).as_sym() == Some(s))
            .map(|(_, v)| *v)
            .or_else(|| m.parameter(s).map(|p| p.value))
    };
    e.eval(&env).unwrap_or_else(|err| panic!("{e}: {err:?}"))
}

/// Substitute the closed forms `q(t)` (and their rates) for the coordinates in `e`.
fn along(e: &Expr, solution: &[(&str, &Expr)]) -> Expr {
    let t = Symbol::new("t");
    let mut out = e.clone();
    for (q, x) in solution {
        let rate = x.diff(t).expect("differentiable");
        out = out.subs(Symbol::with_order(q, 1), &rate).subs(Symbol::new(q), x);
    }
    out
}

/// The second derivative of a closed form `x(t)`.
fn acceleration(x: &Expr) -> Expr {
    let t = Symbol::new("t");
    x.diff(t).and_then(|v| v.diff(t)).expect("differentiable")
}

/// Example 6.1, (6.6c): the operator's force F_m = m (a_DV + a_VF) - W = 11 i + 7 j lb in the
/// vehicle accelerating at 5g, and 1 i + 7 j lb with the vehicle at rest (part (b)).
#[test]
fn rocket_sled_6_6c() {
    let name = "rocket-sled.toml";
    let d = derive(name, &["m", "g", "a_x", "a_y", "n_g"]);
    assert!(d.equations.is_empty(), "prescribed motion");
    d.assert_equiv(d.reaction("F_x"), &p("m*(a_x + n_g*g)"), "F_x");
    d.assert_equiv(d.reaction("F_y"), &p("m*(a_y + g)"), "F_y = m a_y - W_y");
    d.assert_equiv(d.reaction("F_z"), &p("0"), "F_z");
    assert_eq!(value(name, d.reaction("F_x"), &[]), 11.0, "(6.6c)");
    assert_eq!(value(name, d.reaction("F_y"), &[]), 7.0, "(6.6c)");
    assert_eq!(value(name, d.reaction("F_x"), &[("n_g", 0.0)]), 1.0, "part (b)");
    assert_eq!(value(name, d.reaction("F_y"), &[("n_g", 0.0)]), 7.0, "part (b)");
    insta::assert_snapshot!(text(name, &[]));
}

/// Example 6.2: N = W cos(theta), f = W (sin(theta) - a_C/g) (6.7e) with a_C = a_T; the
/// no-slip criterion f < mu N is (6.7f), sin(theta) - a_T/g < mu cos(theta), which fails
/// for the data: l = 0.383 > r = 0.290, so the crate slides.
#[test]
fn crate_no_slip_6_7e_6_7f() {
    let name = "crate-no-slip.toml";
    let d = derive(name, &["m", "g", "theta", "mu"]);
    let w = [("W", "m*g"), ("a_C", "a_T")];
    d.assert_equiv(d.reaction("N"), &chapter("W*cos(theta)", &w), "(6.7e) N");
    d.assert_equiv(d.reaction("f"), &chapter("W*(sin(theta) - a_C/g)", &w), "(6.7e) f");
    // f/(m g) and N/(m g) are the two sides of (6.7f) (without mu)
    let l = d.reaction("f") / &p("m*g");
    let r = p("mu") * d.reaction("N") / p("m*g");
    d.assert_equiv(&l, &p("sin(theta) - a_T/g"), "(6.7f) left");
    d.assert_equiv(&r, &p("mu*cos(theta)"), "(6.7f) right");
    let (l, r) = (value(name, &l, &[]), value(name, &r, &[]));
    assert!((l - 0.383).abs() < 5e-4 && (r - 0.290).abs() < 5e-4, "l = {l}, r = {r}");
    assert!(l > r, "the crate slides");
    // the critical deceleration for imminent sliding, g (sin(theta) - mu cos(theta)) = -1 ft/s^2
    let critical = value(name, &p("g*(sin(theta) - mu*cos(theta))"), &[]);
    assert!((critical + 1.0).abs() < 0.05, "{critical}");
    insta::assert_snapshot!(text(name, &[]));
}

/// Example 6.3, (6.8b): sliding forward (x' > 0), the relative acceleration is
/// g (sin(theta) - nu cos(theta)) - a_T = 4.56 ft/s^2, and s(t) = 2.28 t^2 from rest.
#[test]
fn crate_sliding_6_8b() {
    let name = "crate-sliding.toml";
    let d = derive(name, &["m", "g", "theta", "nu"]);
    // friction opposes the relative velocity: its direction is sign(x')
    let want = p("g*sin(theta) - nu*g*cos(theta)*sign(x') - a_T");
    for v in [0.3, 1.0, 7.5, -0.4, -2.0] {
        let x1 = [("x'", v)];
        let (got, want) = (value(name, d.eq("x"), &x1), value(name, &want, &x1));
        assert!((got - want).abs() < 1e-12, "x' = {v}: {got} vs {want}");
    }
    let forward = value(name, d.eq("x"), &[("x'", 1.0)]);
    assert!((forward - 4.56).abs() < 5e-3, "(6.8b): {forward}");
    assert!(((forward / 2.0) - 2.28).abs() < 5e-3, "s(1) = a/2");
    d.assert_equiv(d.reaction("N"), &p("m*g*cos(theta)"), "N = W cos(theta)");
    insta::assert_snapshot!(text(name, &[]));
}

/// Example 6.4: (6.11) component by component, and (6.12): s'' = 0, N = m kappa s'^2 with
/// the relativistic mass m = m0/sqrt(1 - s'^2/c^2).
#[test]
fn relativistic_tube_6_11_6_12() {
    let name = "relativistic-tube.toml";
    let d = derive(name, &["m0", "c", "kappa"]);
    let m = [("m", "m0/sqrt(1 - s'^2/c^2)")];
    d.assert_equiv(d.eq("s"), &p("0"), "(6.12) s'' = 0");
    d.assert_equiv(d.reaction("N"), &chapter("m*kappa*s'^2", &m), "(6.12) N");
    d.assert_equiv(d.reaction("B"), &p("0"), "no binormal force");
    // (6.11): the e_t component is m s''/(1 - beta^2), the e_n one m kappa s'^2
    let model = load(example(name)).unwrap();
    let eom = derive_model(&model).unwrap();
    let a = &model.problem.assumptions;
    let beta2 = p("s'^2/c^2");
    let e_t = chapter("m*s''", &m) / (p("1") - beta2);
    assert!(eom.components[0].lhs.equivalent(&e_t, a), "(6.11) e_t: {}", eom.components[0].lhs);
    let e_n = chapter("m*kappa*s'^2", &m);
    assert!(eom.components[1].lhs.equivalent(&e_n, a), "(6.11) e_n: {}", eom.components[1].lhs);
    insta::assert_snapshot!(text(name, &[]));
}

/// Example 6.7: a = k t e/m, and the closed form x = k t^3/(6m) e + v0 t + x0 satisfies the
/// derived equations; with e = i and v0 = v0 j from the origin, x = c y^3 with
/// c = k/(6 m v0^3).
#[test]
fn force_proportional_to_time_example_6_7() {
    let name = "time-force.toml";
    let d = derive(name, &["m", "k_t"]);
    for (q, e) in [("x", "e_1"), ("y", "e_2"), ("z", "e_3")] {
        d.assert_equiv(d.eq(q), &p(&format!("k_t*t*{e}/m")), q);
        let closed = p(&format!("k_t*t^3/(6*m)*{e} + v0_{q}*t + x0_{q}"));
        d.assert_equiv(&acceleration(&closed), d.eq(q), "the closed form (6.21)");
    }
    // from the origin with v0 = v0 j and e = i, the derived equations move P on the cubic
    // parabola x = c y^3, c = k/(6 m v0^3): along y = v0 t, x = c y^3 has the derived x'', and
    // y'' and z'' vanish
    let along_i = |q: &str| d.eq(q).subs(Symbol::new("e_1"), &p("1")).subs(Symbol::new("e_2"), &p("0"));
    let x = p("k_t/(6*m*v0^3)*(v0*t)^3");
    d.assert_equiv(&acceleration(&x), &along_i("x"), "x = c y^3 solves x''");
    d.assert_equiv(&along_i("y"), &p("0"), "y = v0 t");
    d.assert_equiv(&d.eq("z").subs(Symbol::new("e_3"), &p("0")), &p("0"), "z = 0");
    insta::assert_snapshot!(text(name, &[]));
}

/// Example 6.8: the relativistic speed v = c k t/sqrt(1 + (k t)^2), k = F0/(m0 c) (6.25a),
/// satisfies the derived equation (x' = v), and so does s(t) of (6.25b); the equation is
/// x'' = (F0/m0) (1 - x'^2/c^2)^(3/2).
#[test]
fn relativistic_constant_force_6_25() {
    let name = "relativistic-constant-force.toml";
    let d = derive(name, &["m0", "c", "F0"]);
    d.assert_equiv(d.eq("x"), &p("F0/m0*(1 - x'^2/c^2)^(3/2)"), "x''");
    let k = [("k", "F0/(m0*c)")];
    let s = chapter("c/k*(sqrt(1 + (k*t)^2) - 1)", &k);
    let v = chapter("c*k*t/sqrt(1 + (k*t)^2)", &k);
    d.assert_equiv(&s.diff(Symbol::new("t")).unwrap(), &v, "(6.25b)' = (6.25a)");
    // sqrt(c^2 - v^2) = c/sqrt(1 + (k t)^2) is beyond the normal form (a root of a quotient
    // that is a square only up to a factor): compare at points instead
    let (lhs, rhs) = (acceleration(&s), along(d.eq("x"), &[("x", &s)]));
    for (t, f0, c, m0) in [(0.3, 1.0, 1.0, 1.0), (1.7, 2.5, 0.8, 1.3), (4.0, 0.2, 3.0, 0.7)] {
        let at = [("t", t), ("F0", f0), ("c", c), ("m0", m0)];
        let (l, r) = (value(name, &lhs, &at), value(name, &rhs, &at));
        assert!((l - r).abs() <= 1e-8 * l.abs().max(1.0), "(6.25b) solves x'' at t = {t}: {l} vs {r}");
    }
    insta::assert_snapshot!(text(name, &[]));
}

/// Example 6.11: (6.34a) v' = g - nu v, nu = c/m, and the distance (6.34c) from rest solves
/// it (so (6.34b), its rate, is the speed).
#[test]
fn falling_body_stokes_6_34() {
    let name = "falling-stokes.toml";
    let d = derive(name, &["m", "g", "c"]);
    let nu = [("nu", "c/m")];
    d.assert_equiv(d.eq("x"), &chapter("g - nu*x'", &nu), "(6.34a)");
    let subs = [("v_inf", "g/nu"), ("nu", "c/m")];
    let s = chapter("v_inf*t - v_inf/nu*(1 - exp(-nu*t))", &subs);
    let v = chapter("v_inf*(1 - exp(-nu*t))", &subs);
    d.assert_equiv(&s.diff(Symbol::new("t")).unwrap(), &v, "(6.34c)' = (6.34b)");
    d.assert_equiv(&acceleration(&s), &along(d.eq("x"), &[("x", &s)]), "(6.34c) solves (6.34a)");
    insta::assert_snapshot!(text(name, &[]));
}

/// Example 6.12: (6.36) x'' = -nu x', y'' = -g - nu y'; the motion (6.37b)-(6.37c) (the
/// chapter prints nu as v there) solves it.
#[test]
fn projectile_stokes_6_36_6_37() {
    let name = "projectile-stokes.toml";
    let d = derive(name, &["m", "g", "c", "v0"]);
    let nu = [("nu", "c/m")];
    d.assert_equiv(d.eq("x"), &chapter("-nu*x'", &nu), "(6.36) x");
    d.assert_equiv(d.eq("y"), &chapter("-g - nu*y'", &nu), "(6.36) y");
    let x = chapter("v0*cos(beta)/nu*(1 - exp(-nu*t))", &nu);
    let y = chapter("-g/nu*t + 1/nu*(v0*sin(beta) + g/nu)*(1 - exp(-nu*t))", &nu);
    let solution = [("x", &x), ("y", &y)];
    d.assert_equiv(&acceleration(&x), &along(d.eq("x"), &solution), "(6.37b)");
    d.assert_equiv(&acceleration(&y), &along(d.eq("y"), &solution), "(6.37c)");
    // the initial velocity (6.37a) at t = 0
    let t0 = |e: &Expr| e.diff(Symbol::new("t")).unwrap().subs(Symbol::new("t"), &p("0"));
    d.assert_equiv(&t0(&x), &p("v0*cos(beta)"), "x'(0)");
    d.assert_equiv(&t0(&y), &p("v0*sin(beta)"), "y'(0)");
    insta::assert_snapshot!(text(name, &[]));
}

/// §6.9.2: (6.77b) x'' + p^2 (1 - eta^2) x = a p^2 and (6.77c) N = m (a omega^2 - 2 omega x'),
/// with p^2 = k/m and eta = omega/p (6.77d); the relative equilibrium (6.77g) is
/// x_E = a/(1 - eta^2).
#[test]
fn slider_with_spring_6_77b_6_77c() {
    let name = "slider-spring.toml";
    let d = derive(name, &["m", "W", "k_s", "omega", "a"]);
    let subs = [("eta", "omega/p"), ("p", "sqrt(k_s/m)")];
    d.assert_equiv(d.eq("x"), &chapter("a*p^2 - p^2*(1 - eta^2)*x", &subs), "(6.77b)");
    d.assert_equiv(d.reaction("N"), &p("m*(a*omega^2 - 2*omega*x')"), "(6.77c)");
    d.assert_equiv(d.reaction("R"), &p("W"), "R = W");
    let x_e = chapter("a/(1 - eta^2)", &subs);
    d.assert_equiv(&d.eq("x").subs(Symbol::new("x"), &x_e), &p("0"), "(6.77g) is an equilibrium");
    insta::assert_snapshot!(text(name, &[]));
}

/// Example 6.14, (6.81e): phi'' + p^2 sin(phi) = (x0 Omega^2/l) cos(phi) sin(Omega t), by
/// Newton–Euler in the support's translating frame and by the moment of momentum about the
/// moving support (6.80); the two agree.
#[test]
fn pendulum_on_a_moving_support_6_81e() {
    let name = "pendulum-moving-support.toml";
    let d = derive(name, &["m", "g", "l", "x0", "Omega"]);
    let subs = [("p", "sqrt(g/l)")];
    let want = chapter("-p^2*sin(phi) + x0*Omega^2/l*cos(phi)*sin(Omega*t)", &subs);
    d.assert_equiv(d.eq("phi"), &want, "(6.81e)");
    let model = load(example(name)).unwrap();
    let by_moment = motus::mechanics::moment_of_momentum(&model.problem).expect("(6.80)");
    d.assert_equiv(&by_moment[0].rhs, &want, "(6.80) gives (6.81e)");
    insta::assert_snapshot!(text(name, &[]));
}

/// Two charges under Coulomb's law (6.13): the mutual forces cancel, so the momentum is
/// constant (m1 v1' + m2 v2' = 0), and the relative position obeys the one-body equation
/// x'' = kq q1 q2 (1/m1 + 1/m2) x/|x|^3.
#[test]
fn two_charges_coulomb_6_13() {
    let name = "two-charges.toml";
    let d = derive(name, &["kq", "m1", "m2"]);
    for (a, b) in [("x1", "x2"), ("y1", "y2")] {
        let momentum = p("m1") * d.eq(a).clone() + p("m2") * d.eq(b).clone();
        d.assert_equiv(&momentum, &p("0"), "momentum is conserved");
        let relative = d.eq(a) - d.eq(b);
        let want = p(&format!("kq*q1*q2*(1/m1 + 1/m2)*({a} - {b})/((x1 - x2)^2 + (y1 - y2)^2)^(3/2)"));
        d.assert_equiv(&relative, &want, "the relative motion");
    }
    insta::assert_snapshot!(text(name, &[]));
    insta::assert_snapshot!("two_charges_trace", text(name, &["--trace"]));
}

/// The pendulum in three coordinate systems: cylindrical (phi), intrinsic (s = l*phi) and
/// cartesian with the constraint x^2 + y^2 = l^2 as the fixed y = -sqrt(l^2 - x^2). At random
/// states (phi, phi') the three derivations give the same motion and the same tension:
/// x = l*sin(phi), x' = l*cos(phi)*phi', x'' = l*(cos(phi)*phi'' - sin(phi)*phi'^2).
#[test]
fn pendulum_in_three_coordinate_systems() {
    let cyl = derive("pendulum-cylindrical.toml", &["m", "g", "l"]);
    let int = derive("pendulum-intrinsic.toml", &["m", "g", "l"]);
    let car = derive("pendulum-cartesian.toml", &["m", "g", "l"]);
    let close =
        |a: f64, b: f64, what: &str| assert!((a - b).abs() <= 1e-9 * a.abs().max(1.0), "{what}: {a} vs {b}");
    let mut rng = common::xorshift::XorShift::new(0x2545_f491_4f6c_dd1du64);
    let mut uniform = |lo: f64, hi: f64| rng.uniform(lo, hi);
    for _ in 0..50 {
        let (phi, rate, g, l, m) = (
            uniform(-1.5, 1.5),
            uniform(-3.0, 3.0),
            uniform(1.0, 20.0),
            uniform(0.2, 5.0),
            uniform(0.1, 10.0),
        );
        let params = [("g", g), ("l", l), ("m", m)];
        fn at<'a>(params: &[(&'a str, f64)], extra: &[(&'a str, f64)]) -> Vec<(&'a str, f64)> {
            params.iter().chain(extra).copied().collect()
        }
        let cyl_state = at(&params, &[("phi", phi), ("phi'", rate)]);
        let phi2 = value("pendulum-cylindrical.toml", cyl.eq("phi"), &cyl_state);
        let tension = value("pendulum-cylindrical.toml", cyl.reaction("T"), &cyl_state);
        let int_state = at(&params, &[("s", l * phi), ("s'", l * rate)]);
        close(value("pendulum-intrinsic.toml", int.eq("s"), &int_state), l * phi2, "s'' = l*phi''");
        close(value("pendulum-intrinsic.toml", int.reaction("T"), &int_state), tension, "T (intrinsic)");
        let car_state = at(&params, &[("x", l * phi.sin()), ("x'", l * phi.cos() * rate)]);
        let x2 = l * (phi.cos() * phi2 - phi.sin() * rate * rate);
        close(value("pendulum-cartesian.toml", car.eq("x"), &car_state), x2, "x''");
        close(value("pendulum-cartesian.toml", car.reaction("T"), &car_state), tension, "T (cartesian)");
    }
    insta::assert_snapshot!(text("pendulum-cartesian.toml", &[]));
}

/// (6.113d)–(6.113e), Foucault's pendulum for small amplitudes: with p^2 = g/l and
/// omega = Omega*sin(lambda) (6.113f), x'' - 2*omega*y' + p^2*x = 0,
/// y'' + 2*omega*x' + p^2*y = 0 and T = m*(g - 2*Omega*y'*cos(lambda)).
#[test]
fn foucault_small_amplitude_6_113d_e() {
    let name = "foucault-small.toml";
    let d = derive(name, &["m", "g", "l", "Omega"]);
    let subs = [("omega", "Omega*sin(lambda)"), ("p", "sqrt(g/l)")];
    d.assert_equiv(d.eq("x"), &chapter("2*omega*y' - p^2*x", &subs), "(6.113e) x");
    d.assert_equiv(d.eq("y"), &chapter("-2*omega*x' - p^2*y", &subs), "(6.113e) y");
    d.assert_equiv(d.reaction("T"), &p("m*(g - 2*Omega*y'*cos(lambda))"), "(6.113d)");
    insta::assert_snapshot!(text(name, &[]));
}

/// (6.88): the forced spring-mass system m*x'' + c*x' + k*x = F0*sin(Omega*t).
#[test]
fn forced_oscillator_6_88() {
    let name = "forced-oscillator.toml";
    let d = derive(name, &["m", "k_s", "F0", "Omega"]);
    let subs = [("k", "k_s")];
    d.assert_equiv(d.eq("x"), &chapter("(F0*sin(Omega*t) - c*x' - k*x)/m", &subs), "(6.88)");
    insta::assert_snapshot!(text(name, &[]));
}
