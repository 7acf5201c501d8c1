//! `motus derive` on the bundled models, against the chapter's printed equations, and its
//! output formats (the diagnostics of bad model files are tests/derive_errors.rs).

use motus::expr::{Expr, Symbol, parse};
use motus_model::{derive_model, parse_model};

mod common;
use common::{chapter, derive, example, motus, p, text};

// ----- the chapter's equations -----------------------------------------------------------

/// (6.67b) by cylindrical coordinates: phi is the chapter's theta, p^2 = g/l (6.67c).
#[test]
fn pendulum_cylindrical_6_67b() {
    let d = derive("pendulum-cylindrical.toml", &["m", "g", "l"]);
    let subs = [("theta", "phi"), ("theta'", "phi'"), ("p", "sqrt(g/l)")];
    d.assert_equiv(d.eq("phi"), &chapter("-p^2*sin(theta)", &subs), "theta'' + p^2 sin(theta) = 0");
    d.assert_equiv(d.reaction("T"), &chapter("m*l*(theta'^2 + p^2*cos(theta))", &subs), "T");
    insta::assert_snapshot!(text("pendulum-cylindrical.toml", &[]));
}

/// (6.67a), (6.67b) by intrinsic coordinates with kappa = 1/l: theta = s/l.
#[test]
fn pendulum_intrinsic_6_67b() {
    let d = derive("pendulum-intrinsic.toml", &["m", "g", "l"]);
    let subs = [("theta''", "s''/l"), ("theta'", "s'/l"), ("theta", "s/l"), ("p", "sqrt(g/l)")];
    // s'' = l*theta''
    let theta_ddot = d.eq("s") / &p("l");
    d.assert_equiv(&theta_ddot, &chapter("-p^2*sin(theta)", &subs), "theta'' + p^2 sin(theta) = 0");
    d.assert_equiv(d.reaction("T"), &chapter("m*l*(theta'^2 + p^2*cos(theta))", &subs), "T");
    insta::assert_snapshot!(text("pendulum-intrinsic.toml", &[]));
}

/// (6.109)–(6.111): the Earth frame turning with (6.107), Coriolis kept only.
#[test]
fn earth_relative_6_109_to_6_111() {
    let d = derive("earth-relative.toml", &["m", "g", "Omega"]);
    d.assert_equiv(d.eq("x"), &p("(Q + 2*m*Omega*y'*sin(lambda))/m"), "(6.109)");
    d.assert_equiv(d.eq("y"), &p("(R - 2*m*Omega*(x'*sin(lambda) + z'*cos(lambda)))/m"), "(6.110)");
    d.assert_equiv(d.eq("z"), &p("(S - m*g + 2*m*Omega*y'*cos(lambda))/m"), "(6.111)");
    assert!(d.reactions.is_empty());
    insta::assert_snapshot!(text("earth-relative.toml", &[]));
}

/// (6.82) with the driving force F0 cos(w t); the chapter's spring constant k is `k_s`. The
/// weight is balanced by the normal reaction, N = W = m g.
#[test]
fn damped_oscillator_6_82() {
    let d = derive("damped-oscillator.toml", &["m", "k_s", "c", "F0", "w", "g"]);
    let subs = [("k", "k_s"), ("F", "F0*cos(w*t)")];
    // m x'' + c x' + k x = F*(t)
    d.assert_equiv(d.eq("x"), &chapter("(F - c*x' - k*x)/m", &subs), "(6.82)");
    d.assert_equiv(d.reaction("N"), &p("m*g"), "N = W");
    insta::assert_snapshot!(text("damped-oscillator.toml", &[]));
}

/// (6.35) with quadratic resistance R(v) = c v^2, v = sqrt(x'^2 + y'^2).
#[test]
fn projectile_quadratic_drag_6_35() {
    let d = derive("projectile-drag.toml", &["m", "g", "c"]);
    let subs = [("R", "c*v^2"), ("v", "sqrt(x'^2 + y'^2)")];
    d.assert_equiv(d.eq("x"), &chapter("-R/(m*v)*x'", &subs), "(6.35) x");
    d.assert_equiv(d.eq("y"), &chapter("-g - R/(m*v)*y'", &subs), "(6.35) y");
    insta::assert_snapshot!(text("projectile-drag.toml", &[]));
}

/// (6.75a) component by component (c = q/m, B = -B k, E = E k, g = -g k), and (6.75f): with
/// the first integral (6.75b), (6.75c) for x0 = R i, v0 = v j, namely x' = -omega*y and
/// y' = omega*x + v - omega*R (omega = c B), the equations become (6.75f).
#[test]
fn charged_particle_6_75a_and_6_75f() {
    let d = derive("charged-particle.toml", &["q", "m", "E", "B", "g", "R", "v"]);
    let c = [("c", "q/m")];
    d.assert_equiv(d.eq("x"), &chapter("-c*B*y'", &c), "(6.75a) i");
    d.assert_equiv(d.eq("y"), &chapter("c*B*x'", &c), "(6.75a) j");
    d.assert_equiv(d.eq("z"), &chapter("c*E - g", &c), "(6.75a) k, and (6.75f) z'' = 2A");
    let omega = [("omega", "q*B/m")];
    let first_integral = |e: &Expr| {
        e.subs(Symbol::with_order("x", 1), &chapter("-omega*y", &omega))
            .subs(Symbol::with_order("y", 1), &chapter("omega*x + v - omega*R", &omega))
    };
    d.assert_equiv(
        &first_integral(d.eq("x")),
        &chapter("omega^2*(R - v/omega) - omega^2*x", &omega),
        "(6.75f) x",
    );
    d.assert_equiv(&first_integral(d.eq("y")), &chapter("-omega^2*y", &omega), "(6.75f) y");
    insta::assert_snapshot!(text("charged-particle.toml", &[]));
}

/// (6.76c): the slider in the table frame turning with omega k, at x i + a j.
#[test]
fn slider_in_rotating_slot_6_76c() {
    let d = derive("slider-rotating.toml", &["m", "W", "omega", "a"]);
    d.assert_equiv(d.eq("x"), &p("omega^2*x"), "x'' - omega^2 x = 0");
    d.assert_equiv(d.reaction("N"), &p("m*(a*omega^2 - 2*omega*x')"), "N");
    d.assert_equiv(d.reaction("R"), &p("W"), "R = W");
    insta::assert_snapshot!(text("slider-rotating.toml", &[]));
}

/// `--trace` shows the forces on the basis, the acceleration and the component equations.
#[test]
fn trace_of_the_pendulum() {
    let out = text("pendulum-cylindrical.toml", &["--trace"]);
    assert!(out.contains("forces on e_r, e_phi, e_z:"), "{out}");
    assert!(out.contains("  tension = (-T, 0, 0)"), "{out}");
    assert!(out.contains("component equations (m*a_i = F_i):"), "{out}");
    insta::assert_snapshot!(out);
}

/// A fixed coordinate named in a force is its fixed value (`r` is `l`, `r'` is 0), and a
/// mass that depends on the speed is differentiated: (6.11) for a relativistic particle in a
/// smooth tube of curvature kappa, pushed along it by F.
#[test]
fn fixed_coordinates_in_forces_and_a_variable_mass_6_11() {
    let src = r#"
name = "relativistic particle in a tube"
source = "(6.11)"
mass = "m0/sqrt(1 - speed^2/c^2)"
[parameters]
m0 = 1.0
c = 3.0e8
kappa = 0.5
F = 1.0
[coordinates]
system = "intrinsic"
curvature = "kappa"
[unknowns]
N = "normal reaction of the tube"
[forces]
push = "F*e_t"
tube = "N*e_n"
"#;
    let model = parse_model("tube.toml", src).unwrap();
    let eom = derive_model(&model).unwrap();
    let a = &model.problem.assumptions;
    // F = m (s''/(1 - beta^2) t + kappa s'^2 n), m = m0/sqrt(1 - beta^2), beta = s'/c
    let subs = [("m", "m0/sqrt(1 - beta^2)"), ("beta", "s'/c")];
    let want = chapter("F*(1 - beta^2)/m", &subs);
    assert!(eom.equations[0].rhs.equivalent(&want, a), "s'' = {}", eom.equations[0].rhs);
    let want = chapter("m*kappa*s'^2", &subs);
    assert!(eom.reactions[0].expr.equivalent(&want, a), "N = {}", eom.reactions[0].expr);

    let src = r#"
[parameters]
m = 1.0
c = 0.1
l = 2.0
[coordinates]
system = "cylindrical"
fixed = { r = "l", z = "0" }
[unknowns]
N = "push of the rod"
[forces]
drag = "-c*r*phi'*e_phi - c*r'*e_r"
rod = "N*e_r"
"#;
    let model = parse_model("bead.toml", src).unwrap();
    let eom = derive_model(&model).unwrap();
    let (rhs, a) = (&eom.equations[0].rhs, &model.problem.assumptions);
    assert!(rhs.equivalent(&p("-c*phi'/m"), a), "phi'' = {rhs}");
    assert!(eom.reactions[0].expr.equivalent(&p("-m*l*phi'^2"), a), "N = {}", eom.reactions[0].expr);
}

// ----- output formats --------------------------------------------------------------------

const EXAMPLES: [&str; 7] = [
    "pendulum-cylindrical.toml",
    "pendulum-intrinsic.toml",
    "earth-relative.toml",
    "damped-oscillator.toml",
    "projectile-drag.toml",
    "charged-particle.toml",
    "slider-rotating.toml",
];

/// Several models give a JSON array of objects with the documented keys, in order; every
/// expression re-parses.
#[test]
fn json_schema_and_expressions_reparse() {
    let paths: Vec<String> = EXAMPLES.iter().map(|e| example(e)).collect();
    let mut args = vec!["derive", "--format", "json"];
    args.extend(paths.iter().map(String::as_str));
    let (code, out, err) = motus(&args);
    assert_eq!((code, err.as_str()), (0, ""));
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let models = v.as_array().expect("an array for several models");
    assert_eq!(models.len(), EXAMPLES.len());
    for m in models {
        let keys: Vec<&str> = m.as_object().unwrap().keys().map(String::as_str).collect();
        let mut sorted =
            vec!["model", "source", "system", "free_coordinates", "equations", "reactions", "parameters"];
        sorted.sort_unstable();
        assert_eq!(keys, sorted, "keys (serde_json orders them)");
        // the text itself keeps the declared order
        assert!(m["model"].is_string() && m["source"].is_string() && m["system"].is_string());
        let free: Vec<&str> =
            m["free_coordinates"].as_array().unwrap().iter().map(|c| c.as_str().unwrap()).collect();
        let equations = m["equations"].as_array().unwrap();
        assert_eq!(equations.len(), free.len());
        for (e, c) in equations.iter().zip(&free) {
            assert_eq!(e["coordinate"].as_str().unwrap(), *c);
            assert_eq!(e["lhs"].as_str().unwrap(), format!("{c}''"));
            parse(e["rhs"].as_str().unwrap()).expect("rhs re-parses");
            parse(e["lhs"].as_str().unwrap()).expect("lhs re-parses");
        }
        for r in m["reactions"].as_array().unwrap() {
            parse(r["name"].as_str().unwrap()).expect("name is a symbol");
            parse(r["expr"].as_str().unwrap()).expect("reaction re-parses");
        }
        for (name, value) in m["parameters"].as_object().unwrap() {
            parse(name).expect("parameter is a symbol");
            assert!(value.is_f64(), "{name}");
        }
    }
    // key order in the text is the struct's order
    let first = out.find("\"model\"").unwrap();
    let order: Vec<usize> = [
        "\"model\"",
        "\"source\"",
        "\"system\"",
        "\"free_coordinates\"",
        "\"equations\"",
        "\"reactions\"",
        "\"parameters\"",
    ]
    .iter()
    .map(|k| out[first..].find(k).unwrap())
    .collect();
    assert!(order.windows(2).all(|w| w[0] < w[1]), "{order:?}");
    // one model: one object, deterministic bytes
    let (_, one, _) = motus(&["derive", &example("pendulum-cylindrical.toml"), "--format", "json"]);
    let (_, again, _) = motus(&["derive", &example("pendulum-cylindrical.toml"), "--format", "json"]);
    assert_eq!(one, again);
    let v: serde_json::Value = serde_json::from_str(&one).unwrap();
    assert_eq!(v["model"], "simple pendulum (cylindrical coordinates)");
    assert_eq!(v["source"], "(6.67b)");
    assert_eq!(v["system"], "cylindrical");
    assert_eq!(v["free_coordinates"], serde_json::json!(["phi"]));
    assert_eq!(v["equations"][0]["rhs"], "-g*sin(phi)/l");
    assert_eq!(v["parameters"]["g"], 9.81);
}

#[test]
fn latex_output() {
    let out = text("pendulum-cylindrical.toml", &["--format", "latex"]);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "% simple pendulum (cylindrical coordinates) (6.67b)");
    assert_eq!(lines[1..3], [r"\[", r"\begin{aligned}"]);
    assert_eq!(lines[3], r"\ddot{\phi} &= -\frac{g}{l}\sin\phi \\");
    assert!(lines[4].starts_with("T &= "), "{out}");
}

/// Several models: one block each; a bad one among them is reported and makes the exit code
/// 1, the good ones are still derived.
#[test]
fn several_models_and_a_bad_one() {
    let dir = std::env::temp_dir().join(format!("motus-derive-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        "[parameters]\nm = 1\n[coordinates]\nsystem = \"cartesian\"\n[forces]\nw = \"-m*gg*k\"\n",
    )
    .unwrap();
    let good = example("slider-rotating.toml");
    let (code, out, err) = motus(&["derive", &good, bad.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(out.starts_with("model: slider block in a rotating slot\n"), "{out}");
    assert!(err.contains("unknown symbol `gg` in force `w`"), "{err}");
    assert!(err.contains("bad.toml:6:9"), "{err}");
    let (code, out, err) = motus(&["derive", dir.join("missing.toml").to_str().unwrap()]);
    assert_eq!((code, out.as_str()), (1, ""));
    assert!(err.contains("cannot read") && err.contains("missing.toml"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Prescribed motion (every coordinate fixed, Example 6.1's kind): only reactions are solved
/// for. And a translating frame with only the translation term kept.
#[test]
fn prescribed_motion_and_a_translating_frame() {
    let src = r#"
[parameters]
m = 1.0
w = 2.0
l = 1.0
[coordinates]
system = "cylindrical"
fixed = { r = "l", phi = "w*t", z = "0" }
[unknowns]
Fr = "radial push"
Fp = "tangential push"
[forces]
push = "Fr*e_r + Fp*e_phi"
"#;
    let model = parse_model("circle.toml", src).unwrap();
    let eom = derive_model(&model).unwrap();
    let a = &model.problem.assumptions;
    assert!(eom.free_coordinates.is_empty() && eom.equations.is_empty());
    assert!(eom.reactions[0].expr.equivalent(&p("-m*l*w^2"), a), "Fr = {}", eom.reactions[0].expr);
    assert!(eom.reactions[1].expr.is_zero(), "Fp = {}", eom.reactions[1].expr);

    let src = r#"
[parameters]
m = 1.0
a0 = 2.0
[coordinates]
system = "cartesian"
fixed = { y = "0", z = "0" }
[frame]
origin_acceleration = "a0*i"
angular_velocity = "0"
fictitious = ["translation"]
"#;
    let model = parse_model("lift.toml", src).unwrap();
    let eom = derive_model(&model).unwrap();
    assert!(
        eom.equations[0].rhs.equivalent(&p("-a0"), &model.problem.assumptions),
        "{}",
        eom.equations[0].rhs
    );
    assert_eq!(model.name, "lift.toml", "the name defaults to the file's");
}

/// What the model keeps for later: parameters with their units, unknowns, initial values,
/// the raw `[simulate]` table.
#[test]
fn model_keeps_parameters_initial_values_and_simulation_settings() {
    let model = motus_model::load(example("projectile-drag.toml")).unwrap();
    let names: Vec<String> = model.parameter_values().iter().map(|(s, v)| format!("{s}={v}")).collect();
    assert_eq!(names, ["m=1", "g=9.81", "c=0.01"]);
    assert_eq!(model.parameters[1].unit.as_deref(), Some("m/s^2"));
    assert!(model.problem.assumptions.is_positive(Symbol::new("c")));
    let initial: Vec<String> =
        model.initial.iter().map(|i| format!("{}={}", i.coordinate, i.value)).collect();
    assert_eq!(initial, ["x=0", "y=0", "x'=30", "y'=30"]);
    let stop_when: Vec<&str> = model.stop_when.iter().map(|c| c.text.as_str()).collect();
    assert_eq!(stop_when, ["y < 0"]);
    assert_eq!(model.simulate.t_end.as_ref().map(|s| s.value), Some(10.0));
    let earth = motus_model::load(example("earth-relative.toml")).unwrap();
    assert!(!earth.problem.assumptions.is_positive(Symbol::new("lambda")), "positive = false");
    assert!(earth.problem.assumptions.is_positive(Symbol::new("Omega")));
}

/// (6.67b) again, intrinsic coordinates given by the path r(s) on i, j, k instead of the
/// curvature (so the weight is written on j); and friction of magnitude nu*N with the unknown
/// normal reaction N (the kind of Example 6.3), for a block sliding on a table.
#[test]
fn pendulum_on_a_path_and_friction_of_an_unknown_reaction() {
    let src = r#"
[parameters]
m = 1.0
g = 9.81
l = 2.0
[coordinates]
system = "intrinsic"
path = ["l*sin(s/l)", "-l*cos(s/l)", "0"]
[unknowns]
T = "rod tension"
[forces]
weight = "-m*g*j"
tension = "T*e_n"
"#;
    let model = parse_model("path.toml", src).unwrap();
    let eom = derive_model(&model).unwrap();
    let a = &model.problem.assumptions;
    let subs = [("theta''", "s''/l"), ("theta'", "s'/l"), ("theta", "s/l"), ("p", "sqrt(g/l)")];
    let theta_ddot = &eom.equations[0].rhs / &p("l");
    assert!(theta_ddot.equivalent(&chapter("-p^2*sin(theta)", &subs), a), "s'' = {}", eom.equations[0].rhs);
    let tension = chapter("m*l*(theta'^2 + p^2*cos(theta))", &subs);
    assert!(eom.reactions[0].expr.equivalent(&tension, a), "T = {}", eom.reactions[0].expr);

    let src = r#"
[parameters]
m = 1.0
g = 9.81
nu = 0.3
[coordinates]
system = "cartesian"
fixed = { z = 0 }
[unknowns]
N = "normal reaction of the table"
[forces]
weight = "-m*g*k"
normal = "N*k"
friction = "-nu*N*unit(vel)"
"#;
    let model = parse_model("block.toml", src).unwrap();
    let eom = derive_model(&model).unwrap();
    let a = &model.problem.assumptions;
    assert!(eom.equations[0].rhs.equivalent(&p("-nu*g*x'/sqrt(x'^2 + y'^2)"), a), "{}", eom.equations[0].rhs);
    assert!(eom.equations[1].rhs.equivalent(&p("-nu*g*y'/sqrt(x'^2 + y'^2)"), a), "{}", eom.equations[1].rhs);
    assert!(eom.reactions[0].expr.equivalent(&p("m*g"), a), "N = {}", eom.reactions[0].expr);
}

// ----- more of the chapter's cases -------------------------------------------------------

/// The spherical pendulum, from (6.5) with r = l: k points down and theta is measured from
/// it, so the weight is +m*g*k and the rod pulls with -T*e_r. With
/// a_theta = l*(theta'' - sin(theta)*cos(theta)*phi'^2),
/// a_phi = l*(sin(theta)*phi'' + 2*cos(theta)*theta'*phi') and
/// a_r = -l*(theta'^2 + sin(theta)^2*phi'^2), the components m*a = F read
/// theta'' = phi'^2*sin(theta)*cos(theta) - (g/l)*sin(theta),
/// d/dt(sin(theta)^2*phi') = 0, i.e. phi'' = -2*theta'*phi'*cos(theta)/sin(theta), and
/// T = m*(l*theta'^2 + l*sin(theta)^2*phi'^2 + g*cos(theta)).
#[test]
fn spherical_pendulum() {
    let d = derive("spherical-pendulum.toml", &["m", "g", "l"]);
    d.assert_equiv(d.eq("theta"), &p("phi'^2*sin(theta)*cos(theta) - g/l*sin(theta)"), "theta''");
    d.assert_equiv(d.eq("phi"), &p("-2*theta'*phi'*cos(theta)/sin(theta)"), "phi''");
    // the first integral: d/dt(sin(theta)^2*phi') = sin(theta)*(2*cos(theta)*theta'*phi' + sin(theta)*phi'')
    let conserved = p("2*sin(theta)*cos(theta)*theta'*phi'") + p("sin(theta)^2") * d.eq("phi").clone();
    d.assert_equiv(&conserved, &p("0"), "d/dt(sin(theta)^2*phi') = 0");
    d.assert_equiv(d.reaction("T"), &p("m*(l*theta'^2 + l*sin(theta)^2*phi'^2 + g*cos(theta))"), "T");
    insta::assert_snapshot!(text("spherical-pendulum.toml", &[]));
}

/// (6.113a)–(6.113c), Foucault's pendulum: the model is in spherical coordinates about the
/// suspension point (0, 0, l), r = l, so the chapter's x = l*sin(theta)*cos(phi),
/// y = l*sin(theta)*sin(phi), z = l + l*cos(theta). Their second derivatives, with the derived
/// theta'' and phi'' and the derived tension T, must satisfy the chapter's three equations.
#[test]
fn foucault_pendulum_6_113a_to_6_113c() {
    let d = derive("foucault.toml", &["m", "g", "l", "Omega"]);
    let coordinates = [Symbol::new("theta"), Symbol::new("phi")];
    let td = motus::expr::TimeDerivative { time: Symbol::new("t"), coordinates: &coordinates };
    let dt = |e: &Expr| e.time_derivative(&td).expect("differentiable");
    let (theta2, phi2) = (Symbol::with_order("theta", 2), Symbol::with_order("phi", 2));
    let accel = |e: &Expr| dt(&dt(e)).subs(theta2, d.eq("theta")).subs(phi2, d.eq("phi"));
    let (x, y, z) = (p("l*sin(theta)*cos(phi)"), p("l*sin(theta)*sin(phi)"), p("l + l*cos(theta)"));
    let (x1, y1, z1) = (dt(&x), dt(&y), dt(&z));
    let t = d.reaction("T");
    let m = p("m");
    let (lhs, rhs) = (&m * &accel(&x), -(t * &x) / p("l") + p("2*m*Omega*sin(lambda)") * &y1);
    d.assert_equiv(&lhs, &rhs, "(6.113a)");
    let (lhs, rhs) = (
        &m * &accel(&y),
        -(t * &y) / p("l") - p("2*m*Omega") * (&x1 * p("sin(lambda)") + &z1 * p("cos(lambda)")),
    );
    d.assert_equiv(&lhs, &rhs, "(6.113b)");
    let (lhs, rhs) =
        (&m * &accel(&z), t * &(p("l") - &z) / p("l") - p("m*g") + p("2*m*Omega*cos(lambda)") * &y1);
    d.assert_equiv(&lhs, &rhs, "(6.113c)");
    // with Omega = 0 at the lowest point the tension is the apparent weight, cf. (6.113d)
    let at_rest = t
        .subs(Symbol::new("Omega"), &p("0"))
        .subs(Symbol::with_order("theta", 1), &p("0"))
        .subs(Symbol::with_order("phi", 1), &p("0"))
        .subs(Symbol::new("theta"), &p("pi"));
    d.assert_equiv(&at_rest, &p("m*g"), "T = m*g at rest");
    insta::assert_snapshot!(text("foucault.toml", &[]));
}

/// (6.19b), Example 6.6: the rider at rest on the wall of the room turning at omega, r = R;
/// m*a = -m*R*omega^2*e_r against (6.19a) gives N = m*r*omega^2, W = f_z, f_phi = 0.
#[test]
fn amusement_ride_6_19b() {
    let d = derive("amusement-ride.toml", &["m", "W", "R", "omega"]);
    assert!(d.equations.is_empty(), "prescribed motion");
    let subs = [("r", "R")];
    d.assert_equiv(d.reaction("N"), &chapter("m*r*omega^2", &subs), "N = m r omega^2");
    d.assert_equiv(d.reaction("f_z"), &p("W"), "W = f_z");
    d.assert_equiv(d.reaction("f_phi"), &p("0"), "f_phi = 0");
    insta::assert_snapshot!(text("amusement-ride.toml", &[]));
}

/// A bead on the parabolic wire z = c*r^2/2 turning at omega about k (cylindrical (6.4),
/// phi = omega*t). With s = sqrt(1 + c^2*r^2), the unit normal (-c*r*e_r + e_z)/s and
/// z'' = c*(r*r'' + r'^2), the components are
///   e_r:   m*(r'' - r*omega^2)  = -N*c*r/s
///   e_phi: 2*m*omega*r'         = B
///   e_z:   m*c*(r*r'' + r'^2)   = N/s - m*g.
/// Eliminating N/s = -m*(r'' - r*omega^2)/(c*r) from the third:
///   r''*(1 + c^2*r^2) = r*(omega^2 - g*c - c^2*r'^2),
/// and back in the third, N = m*(g + c*r'^2 + c*omega^2*r^2)/s.
#[test]
fn bead_on_a_rotating_parabolic_wire() {
    let d = derive("bead-on-wire.toml", &["m", "g", "c", "omega"]);
    d.assert_equiv(d.eq("r"), &p("r*(omega^2 - g*c - c^2*r'^2)/(1 + c^2*r^2)"), "r''");
    d.assert_equiv(d.reaction("N"), &p("m*(g + c*r'^2 + c*omega^2*r^2)/sqrt(1 + c^2*r^2)"), "N");
    d.assert_equiv(d.reaction("B"), &p("2*m*omega*r'"), "B");
    insta::assert_snapshot!(text("bead-on-wire.toml", &[]));
}

/// `--route moment` derives by the moment of momentum (6.79) about the fixed pin, and (6.80)
/// about the oscillating support of Example 6.14: the same equations as Newton–Euler, without
/// the rod's tension (its line passes through the origin). A reaction off the origin is an
/// error located in the model; `--trace` (the Newton–Euler steps) is refused with it.
#[test]
fn moment_route_on_the_command_line() {
    for model in ["pendulum-cylindrical.toml", "pendulum-moving-support.toml"] {
        let path = example(model);
        let (code, by_moment, err) = motus(&["derive", "--route", "moment", "--format", "json", &path]);
        assert_eq!((code, err.as_str()), (0, ""), "{model}");
        let (_, by_newton, _) = motus(&["derive", "--format", "json", &path]);
        let (m, n): (serde_json::Value, serde_json::Value) =
            (serde_json::from_str(&by_moment).unwrap(), serde_json::from_str(&by_newton).unwrap());
        assert_eq!(m["equations"], n["equations"], "{model}");
        assert_eq!(m["reactions"], serde_json::json!([]), "{model}");
        let (_, text, _) = motus(&["derive", "--route", "moment", &path]);
        assert!(text.contains("route: moment of momentum"), "{text}");
    }
    let (code, _, err) = motus(&["derive", "--route", "moment", &example("damped-oscillator.toml")]);
    assert_eq!(code, 1);
    assert!(err.contains("examples/damped-oscillator.toml") && err.contains("nothing balances it"), "{err}");
    let (code, _, err) =
        motus(&["derive", "--route", "moment", "--trace", &example("pendulum-cylindrical.toml")]);
    assert_eq!(code, 1);
    assert!(err.contains("not available with --route moment"), "{err}");
}
