//! Implicit holonomic constraints (issue 13, item 2): `[constraints]` models derived against
//! hand derivations (normal form and values at random points), their multipliers against a
//! hand computation at a state, their motion against the explicit models of the same systems,
//! the drift of the projection and the conserved energy.

mod common;

use common::{Derived, assert_equiv, derive, example, p};
use motus::cli::simulate::{Settings, Trajectory, simulate};
use motus::expr::{Assumptions, Expr, Symbol};
use motus::model::{Model, load};
use motus_ode::Method;

fn settings(t_end: f64, dt: f64, rtol: f64) -> Settings {
    Settings {
        t0: 0.0,
        t_end,
        dt: Some(dt),
        method: Method::Dop853,
        rtol,
        atol: 1e-12,
        max_steps: 1_000_000,
        max_step: None,
        jit: false,
    }
}

fn load_model(name: &str) -> Model {
    load(example(name)).unwrap_or_else(|e| panic!("{}", e.report()))
}

fn run(name: &str, s: &Settings) -> (Model, Trajectory) {
    let model = load_model(name);
    let tr = simulate(&model, s).unwrap_or_else(|e| panic!("{name}: {e:#}"));
    (model, tr)
}

fn column(tr: &Trajectory, name: &str) -> usize {
    tr.columns.iter().position(|c| c == name).unwrap_or_else(|| panic!("no column {name}: {:?}", tr.columns))
}

fn param(model: &Model, name: &str) -> f64 {
    model.parameter_values().iter().find(|(s, _)| s.name() == name).unwrap_or_else(|| panic!("no {name}")).1
}

/// `e` with `values` put in.
fn at(e: &Expr, values: &[(&str, &str)]) -> Expr {
    values.iter().fold(e.clone(), |acc, (s, v)| acc.subs(sym(s), &p(v)))
}

fn sym(name: &str) -> Symbol {
    p(name).as_sym().unwrap_or_else(|| panic!("`{name}` is not a name"))
}

/// `e` evaluated at `point` (every symbol given).
fn value(e: &Expr, point: &[(&str, f64)]) -> f64 {
    e.eval(&|s| point.iter().find(|(n, _)| sym(n) == s).map(|(_, v)| *v))
        .unwrap_or_else(|err| panic!("{e}: {err:?}"))
}

// The Coriolis terms of (6.113a)-(6.113c), per unit of nothing: C_x, C_y, C_z.
const CX: &str = "2*m*Omega*y'*sin(lambda)";
const CY: &str = "-2*m*Omega*(x'*sin(lambda) + z'*cos(lambda))";
const CZ: &str = "-m*g + 2*m*Omega*y'*cos(lambda)";

/// The tension of the Cartesian Foucault pendulum by hand: (6.113a)-(6.113c),
///   m*x'' = -T*x/l + C_x,  m*y'' = -T*y/l + C_y,  m*z'' = T*(l - z)/l + C_z,
/// put into wire'' = 0 for wire = (l^2 - x^2 - y^2 - (l - z)^2)/(2*l), that is
/// -x*x'' - y*y'' + (l - z)*z'' = x'^2 + y'^2 + z'^2:
///   T = l*(m*(x'^2 + y'^2 + z'^2) + x*C_x + y*C_y - (l - z)*C_z)/(x^2 + y^2 + (l - z)^2).
fn foucault_tension() -> String {
    format!("l*(m*(x'^2 + y'^2 + z'^2) + x*({CX}) + y*({CY}) - (l - z)*({CZ}))/(x^2 + y^2 + (l - z)^2)")
}

#[test]
fn foucault_cartesian_derives_6_113a_to_6_113c() {
    let d = derive("foucault-cartesian.toml", &["m", "g", "l", "Omega"]);
    let t = foucault_tension();
    d.assert_equiv(d.reaction("T"), &p(&t), "T from (6.113a)-(6.113c) and wire'' = 0");
    // (6.113a) m*x'' = -T*x/l + 2*m*Omega*y'*sin(lambda)
    d.assert_equiv(d.eq("x"), &p(&format!("(-({t})*x/l + {CX})/m")), "(6.113a)");
    // (6.113b) m*y'' = -T*y/l - 2*m*Omega*(x'*sin(lambda) + z'*cos(lambda))
    d.assert_equiv(d.eq("y"), &p(&format!("(-({t})*y/l + {CY})/m")), "(6.113b)");
    // (6.113c) m*z'' = T*(l - z)/l - m*g + 2*m*Omega*y'*cos(lambda)
    d.assert_equiv(d.eq("z"), &p(&format!("(({t})*(l - z)/l + {CZ})/m")), "(6.113c)");
}

#[test]
fn foucault_tension_equals_a_hand_computation_at_a_state() {
    let d = derive("foucault-cartesian.toml", &["m", "g", "l", "Omega"]);
    // a state on the sphere x^2 + y^2 + (l - z)^2 = l^2 moving along it (wire' = 0)
    let (m, g, l, omega, lambda): (f64, f64, f64, f64, f64) = (28.0, 9.81, 67.0, 7.292e-5, 0.8527);
    let (theta, phi) = (3.0_f64, 0.4_f64);
    let (x, y, z) = (l * theta.sin() * phi.cos(), l * theta.sin() * phi.sin(), l + l * theta.cos());
    // velocity l*(theta'*e_theta + sin(theta)*phi'*e_phi) with theta' = 0.05, phi' = 0.3
    let (td, pd) = (0.05_f64, 0.3_f64);
    let xd = l * (td * theta.cos() * phi.cos() - theta.sin() * pd * phi.sin());
    let yd = l * (td * theta.cos() * phi.sin() + theta.sin() * pd * phi.cos());
    let zd = -l * td * theta.sin();
    // on the sphere the hand tension is (m v^2 + x C_x + y C_y - (l - z) C_z)/l
    let cx = 2.0 * m * omega * yd * lambda.sin();
    let cy = -2.0 * m * omega * (xd * lambda.sin() + zd * lambda.cos());
    let cz = -m * g + 2.0 * m * omega * yd * lambda.cos();
    let want = (m * (xd * xd + yd * yd + zd * zd) + x * cx + y * cy - (l - z) * cz) / l;
    let point = [
        ("m", m),
        ("g", g),
        ("l", l),
        ("Omega", omega),
        ("lambda", lambda),
        ("x", x),
        ("y", y),
        ("z", z),
        ("x'", xd),
        ("y'", yd),
        ("z'", zd),
    ];
    let got = value(d.reaction("T"), &point);
    assert!((got - want).abs() <= 1e-12 * want.abs(), "T = {got}, by hand {want}");
    // nearly the apparent weight (6.113d) plus the centripetal m*v^2/l
    let v2 = xd * xd + yd * yd + zd * zd;
    assert!((got - (m * g * (-theta.cos()) + m * v2 / l)).abs() < 1e-2 * m * g, "{got}");
}

#[test]
fn foucault_cartesian_moves_as_the_spherical_model() {
    let s = settings(20.0, 0.5, 1e-11);
    let (model, cart) = run("foucault-cartesian.toml", &s);
    let (_, sph) = run("foucault.toml", &s);
    let l = param(&model, "l");
    let (cx, cy, cz, ct) = (column(&cart, "x"), column(&cart, "y"), column(&cart, "z"), column(&cart, "T"));
    let (st, sp, stt) = (column(&sph, "theta"), column(&sph, "phi"), column(&sph, "T"));
    assert_eq!(cart.rows.len(), sph.rows.len());
    assert_eq!(cart.rows.len(), 41);
    let mut worst: f64 = 0.0;
    for (a, b) in cart.rows.iter().zip(&sph.rows) {
        assert_eq!(a[0], b[0]);
        let (theta, phi) = (b[st], b[sp]);
        let want = [l * theta.sin() * phi.cos(), l * theta.sin() * phi.sin(), l + l * theta.cos()];
        for (got, want) in [a[cx], a[cy], a[cz]].iter().zip(want) {
            worst = worst.max((got - want).abs());
        }
        assert!((a[ct] - b[stt]).abs() <= 1e-7 * b[stt].abs(), "T at t = {}: {} vs {}", a[0], a[ct], b[stt]);
    }
    // 67 m of wire: 1e-7 m is 1.5e-9 of it
    assert!(worst < 1e-7, "positions differ by {worst} m");
    // the bob swings: the comparison is not of two states at rest
    let x_range = cart.rows.iter().map(|r| r[cx]).fold(0.0_f64, |m, v| m.max(v.abs()));
    assert!(x_range > 0.9, "{x_range}");
}

#[test]
fn the_projection_keeps_the_drift_below_1e_9() {
    for name in ["foucault-cartesian.toml", "bead-hoop-implicit.toml", "particle-on-cone.toml"] {
        let (_, tr) = run(name, &settings(10.0, 0.05, 1e-10));
        let drift = tr.drift.unwrap_or_else(|| panic!("{name}: no drift reported"));
        assert!(drift < 1e-9, "{name}: drift {drift:e}");
        assert_eq!(tr.rows.len(), 201, "{name}");
    }
    // a model without constraints reports none
    let (_, tr) = run("foucault.toml", &settings(1.0, 0.5, 1e-10));
    assert_eq!(tr.drift, None);
}

#[test]
fn the_drift_is_in_the_json_output() {
    let dir = std::env::temp_dir().join(format!("motus-implicit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let out = dir.join("cone.json");
    let out_s = out.display().to_string();
    let (code, _, err) = common::motus(&[
        "simulate",
        &example("particle-on-cone.toml"),
        "--t-end",
        "2",
        "--interpreter",
        "--out",
        &out_s,
    ]);
    assert_eq!((code, err.as_str()), (0, ""));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).expect("read")).expect("json");
    let drift = v["constraint_drift"].as_f64().expect("constraint_drift");
    assert!((0.0..1e-9).contains(&drift), "{drift}");
    std::fs::remove_dir_all(&dir).ok();
}

/// The bead on the rotating hoop by hand (bead-hoop-implicit.toml): with the plane's
/// phi'' = 0 and the hoop's r*r'' + z*z'' + r'^2 + z'^2 = 0 in
///   m*(r'' - r*phi'^2) = N_hoop*r/a,  m*(r*phi'' + 2*r'*phi') = N_plane*a/r,  m*z'' = m*g + N_hoop*z/a,
///   N_hoop = -a*m*(r^2*phi'^2 + g*z + r'^2 + z'^2)/(r^2 + z^2),  N_plane = 2*m*r*r'*phi'/a.
fn hoop_hand(d: &Derived) {
    let n = "(-a*m*(r^2*phi'^2 + g*z + r'^2 + z'^2)/(r^2 + z^2))";
    d.assert_equiv(d.reaction("N_hoop"), &p(n), "N_hoop");
    d.assert_equiv(d.reaction("N_plane"), &p("2*m*r*r'*phi'/a"), "N_plane (through h_phi = r)");
    d.assert_equiv(d.eq("r"), &p(&format!("r*phi'^2 + {n}*r/(a*m)")), "r''");
    d.assert_equiv(d.eq("z"), &p(&format!("g + {n}*z/(a*m)")), "z''");
    d.assert_equiv(d.eq("phi"), &p("0"), "phi''");
}

#[test]
fn bead_on_hoop_equations_equal_the_hand_ones() {
    hoop_hand(&derive("bead-hoop-implicit.toml", &["m", "g", "a", "Omega"]));
}

#[test]
fn bead_on_hoop_moves_as_the_bead_in_the_tube() {
    let s = settings(5.0, 0.05, 1e-11);
    let (_, hoop) = run("bead-hoop-implicit.toml", &s);
    let (_, tube) = run("bead-in-tube.toml", &s);
    let (r, z, phi, th) =
        (column(&hoop, "r"), column(&hoop, "z"), column(&hoop, "phi"), column(&tube, "theta"));
    let omega = 6.0;
    let mut worst: f64 = 0.0;
    for (a, b) in hoop.rows.iter().zip(&tube.rows) {
        // theta = atan2(r, z) with k down: the angle from the downward vertical
        worst = worst.max((a[r].atan2(a[z]) - b[th]).abs());
        assert!((a[phi] - omega * a[0]).abs() < 1e-9, "phi = Omega*t at t = {}", a[0]);
    }
    assert_eq!(hoop.rows.len(), 101);
    assert!(worst < 1e-8, "theta differs by {worst}");
}

#[test]
fn particle_on_cone_equations_equal_the_hand_ones() {
    let d = derive("particle-on-cone.toml", &["m", "g", "alpha"]);
    // on the cone: theta = alpha, theta' = 0 (the derivation keeps theta as a coordinate)
    let on = |e: &Expr| at(e, &[("theta", "alpha"), ("theta'", "0")]);
    let a = Assumptions::positive(["m", "g", "alpha"].map(Symbol::new));
    assert_equiv(&on(d.eq("r")), &p("r*phi'^2*sin(alpha)^2 - g*cos(alpha)"), &a, "r''");
    assert_equiv(&on(d.eq("phi")), &p("-2*r'*phi'/r"), &a, "phi''");
    assert_equiv(&on(d.eq("theta")), &p("0"), &a, "theta''");
    assert_equiv(
        &on(d.reaction("N")),
        &p("-m*r*(r*phi'^2*sin(alpha)*cos(alpha) + g*sin(alpha))"),
        &a,
        "N (through h_theta = r)",
    );
    // a hand computation at one state: r = 1.5, r' = 0.2, phi' = 3, alpha = 0.6, m = 2
    let n = value(
        &on(d.reaction("N")),
        &[("m", 2.0), ("g", 9.81), ("alpha", 0.6), ("r", 1.5), ("r'", 0.2), ("phi'", 3.0)],
    );
    let want = -2.0 * 1.5 * (1.5 * 9.0 * 0.6_f64.sin() * 0.6_f64.cos() + 9.81 * 0.6_f64.sin());
    assert!((n - want).abs() < 1e-12 * want.abs(), "N = {n}, by hand {want}");
}

#[test]
fn particle_on_cone_conserves_energy() {
    let (model, tr) = run("particle-on-cone.toml", &settings(10.0, 0.05, 1e-12));
    let (m, g) = (param(&model, "m"), param(&model, "g"));
    let (r, rd, th, thd, pd) = (
        column(&tr, "r"),
        column(&tr, "r'"),
        column(&tr, "theta"),
        column(&tr, "theta'"),
        column(&tr, "phi'"),
    );
    // E = m/2*(r'^2 + r^2*theta'^2 + r^2*sin(theta)^2*phi'^2) + m*g*r*cos(theta)
    let energy = |row: &[f64]| {
        let (s, c) = (row[th].sin(), row[th].cos());
        0.5 * m * (row[rd].powi(2) + (row[r] * row[thd]).powi(2) + (row[r] * s * row[pd]).powi(2))
            + m * g * row[r] * c
    };
    let e0 = energy(&tr.rows[0]);
    let worst = tr.rows.iter().map(|row| (energy(row) - e0).abs() / e0.abs()).fold(0.0, f64::max);
    assert!(worst < 1e-9, "energy drifts by {worst:e} relative");
    // the particle moves on the cone: r changes
    let r_range =
        tr.rows.iter().map(|row| row[r]).fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
    assert!(r_range.1 - r_range.0 > 0.05, "{r_range:?}");
}

#[test]
fn foucault_cartesian_conserves_energy() {
    // the Coriolis force does no work: E = m/2*v^2 + m*g*z is conserved
    let (model, tr) = run("foucault-cartesian.toml", &settings(10.0, 0.05, 1e-12));
    let (m, g) = (param(&model, "m"), param(&model, "g"));
    let c: Vec<usize> = ["x'", "y'", "z'", "z"].iter().map(|n| column(&tr, n)).collect();
    let energy = |row: &[f64]| {
        0.5 * m * (row[c[0]].powi(2) + row[c[1]].powi(2) + row[c[2]].powi(2)) + m * g * row[c[3]]
    };
    // relative to the swing's energy scale m*g*(z_max - z_min) + the kinetic energy
    let e0 = energy(&tr.rows[0]);
    let scale = m * g * 0.01;
    let worst = tr.rows.iter().map(|row| (energy(row) - e0).abs()).fold(0.0, f64::max);
    assert!(worst < 1e-9 * scale.max(e0.abs()), "energy drifts by {worst:e} (E0 = {e0})");
}
