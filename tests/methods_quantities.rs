//! Built-in quantities in `[outputs]` (issue 15, item 2): `kinetic_energy`, the potential of
//! the forces derived from them (`potential_energy`), the angular momentum about the origin
//! `h_O = x × m v` and its rate, the moment of the forces `M_O = dh_O/dt` (6.79). Oracles: the
//! hand expressions (normal form and random points), the rate against the time derivative of
//! `h_O` along the derived equations, the energy of conservative models constant (its time
//! derivative along the equations is 0, and along a run it stays constant to 1e-10).

use motus::expr::{Assumptions, Expr, Symbol};
use motus_model::{ModelError, parse_model};

mod common;
use common::{assert_equiv, motus, p};

const PENDULUM: &str = "tests/data/methods/pendulum-energy.toml";
const SPRINGS: &str = "tests/data/methods/springs.toml";
const POLAR: &str = "tests/data/methods/polar-spring.toml";

/// Named expressions (outputs, or equations by coordinate).
type Named = Vec<(String, Expr)>;

/// `derive --format json` of `model`: its outputs and its equations `q'' = rhs` by coordinate.
fn derived(model: &str) -> (Named, Named) {
    let (code, json, err) = motus(&["derive", "--format", "json", model]);
    assert_eq!((code, err.as_str()), (0, ""), "{model}");
    let v: serde_json::Value = serde_json::from_str(&json).expect("json");
    let list = |key: &str, name: &str, value: &str| -> Named {
        v[key]
            .as_array()
            .unwrap_or_else(|| panic!("{key} in {json}"))
            .iter()
            .map(|o| (o[name].as_str().expect("name").to_owned(), p(o[value].as_str().expect("expr"))))
            .collect()
    };
    (list("outputs", "name", "expr"), list("equations", "coordinate", "rhs"))
}

fn output<'a>(outputs: &'a [(String, Expr)], name: &str) -> &'a Expr {
    &outputs.iter().find(|(n, _)| n == name).unwrap_or_else(|| panic!("no output {name}")).1
}

/// `de/dt` along the equations: `sum de/dq q' + de/dq' q''(q, q', t) + de/dt`.
fn along(e: &Expr, equations: &[(String, Expr)]) -> Expr {
    let mut terms = vec![e.diff(Symbol::new("t")).expect("d/dt")];
    for (q, rhs) in equations {
        let (q0, q1) = (Symbol::new(q), Symbol::with_order(q, 1));
        terms.push(e.diff(q0).expect("d/dq") * Expr::sym(q1));
        terms.push(e.diff(q1).expect("d/dq'") * rhs.clone());
    }
    Expr::add(terms)
}

fn positive(names: &[&str]) -> Assumptions {
    Assumptions::positive(names.iter().map(|n| Symbol::new(n)))
}

/// The simple pendulum (6.67b), phi from the downward vertical, x = l*(cos(phi), sin(phi), 0):
/// T = m*l^2*phi'^2/2, the weight's V = -m*g*l*cos(phi) (V = -F.x of a uniform force),
/// h_O = m*l^2*phi' k, and (6.79) M_O = x × m*g*i = -m*g*l*sin(phi) k (the rod's tension
/// passes through the pin: no moment).
#[test]
fn pendulum_by_hand() {
    let (outputs, equations) = derived(PENDULUM);
    let pos = positive(&["m", "g", "l"]);
    let want = [
        ("kinetic", "m*l^2*phi'^2/2"),
        ("potential", "-m*g*l*cos(phi)"),
        ("energy", "m*l^2*phi'^2/2 - m*g*l*cos(phi)"),
        ("h_z", "m*l^2*phi'"),
        ("h_z_rate", "-m*g*l*sin(phi)"),
    ];
    assert_eq!(outputs.len(), want.len());
    for (name, by_hand) in want {
        assert_equiv(output(&outputs, name), &p(by_hand), &pos, name);
    }
    // (6.79): M_O = dh_O/dt along phi'' = -g/l*sin(phi); the energy is a first integral
    assert_equiv(&along(output(&outputs, "h_z"), &equations), output(&outputs, "h_z_rate"), &pos, "(6.79)");
    assert_equiv(&along(output(&outputs, "energy"), &equations), &Expr::zero(), &pos, "dE/dt");
}

/// Linear springs (6.64) F = -k*delta on each axis toward (a, 0) and a weight -m*g*j: the
/// potential from the origin V = k*((x - a)^2 - a^2)/2 + k*y^2/2 + m*g*y;
/// h_O = m*(x*y' - y*x'); M_O = x*F_y - y*F_x = -m*g*x - k*a*y.
#[test]
fn cartesian_springs_by_hand() {
    let (outputs, equations) = derived(SPRINGS);
    let pos = positive(&["m", "g", "k_s", "a"]);
    let v = "k_s*((x - a)^2 - a^2)/2 + k_s*y^2/2 + m*g*y";
    assert_equiv(output(&outputs, "V"), &p(v), &pos, "V");
    assert_equiv(output(&outputs, "E"), &p(&format!("m*(x'^2 + y'^2)/2 + {v}")), &pos, "E");
    assert_equiv(output(&outputs, "h"), &p("m*(x*y' - y*x')"), &pos, "h");
    assert_equiv(output(&outputs, "h_rate"), &p("-m*g*x - k_s*a*y"), &pos, "M_O");
    assert_equiv(&along(output(&outputs, "h"), &equations), output(&outputs, "h_rate"), &pos, "(6.79)");
    assert_equiv(&along(output(&outputs, "E"), &equations), &Expr::zero(), &pos, "dE/dt");
}

/// A spring (6.64) of natural length L from the origin in polar coordinates,
/// F = -k*(r - L)*e_r: T = m*(r'^2 + r^2*phi'^2)/2, V = k*((r - L)^2 - L^2)/2 (from r = 0),
/// h_O = m*r^2*phi', and M_O = 0: a central force, so h_O is a first integral.
#[test]
fn polar_spring_by_hand() {
    let (outputs, equations) = derived(POLAR);
    let pos = positive(&["m", "k_s", "L"]);
    assert_equiv(output(&outputs, "T"), &p("m*(r'^2 + r^2*phi'^2)/2"), &pos, "T");
    assert_equiv(output(&outputs, "V"), &p("k_s*((r - L)^2 - L^2)/2"), &pos, "V");
    assert_equiv(output(&outputs, "h"), &p("m*r^2*phi'"), &pos, "h");
    assert_eq!(output(&outputs, "h_rate"), &Expr::zero());
    assert_equiv(&along(output(&outputs, "h"), &equations), &Expr::zero(), &pos, "(6.79)");
    let energy = output(&outputs, "T").clone() + output(&outputs, "V").clone();
    assert_equiv(&along(&energy, &equations), &Expr::zero(), &pos, "dE/dt");
}

/// The undamped pendulum's energy along a run: constant to 1e-10 of its size at every row.
#[test]
fn pendulum_energy_is_constant_along_a_run() {
    let (code, csv, err) = motus(&["simulate", PENDULUM, "--rtol", "1e-12", "--atol", "1e-14"]);
    assert_eq!((code, err.as_str()), (0, ""));
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let at = header.iter().position(|h| *h == "energy").expect("an energy column");
    let energy: Vec<f64> =
        lines.map(|l| l.split(',').nth(at).expect("column").parse().expect("number")).collect();
    assert!(energy.len() > 100, "{} rows", energy.len());
    // by hand at the initial state phi = 1.2, phi' = 0.3
    let (m, g, l) = (1.5, 9.81, 2.0);
    let e0 = m * l * l * 0.3f64.powi(2) / 2.0 - m * g * l * 1.2f64.cos();
    let worst = energy.iter().map(|e| (e - e0).abs()).fold(0.0, f64::max);
    assert!(worst <= 1e-10 * e0.abs(), "energy drifts by {worst:e} of {e0}");
}

const HEAD: &str = "[parameters]\nm = { value = 1.0, unit = \"kg\" }\nk_s = { value = 2.0, unit = \"N/m\" }\n\
    c = { value = 0.1, unit = \"N*s/m\" }\n[coordinates]\nsystem = \"cartesian\"\nfixed = { z = \"0\" }\n";

/// The error of a model `HEAD` + `rest`, and the text at its span (located in the file).
fn error(rest: &str) -> (ModelError, String) {
    let src = format!("{HEAD}{rest}\n");
    let e = parse_model("bad.toml", &src).expect_err("a bad output");
    let (l, c) = e.line_column().expect("located");
    assert!(e.report().contains(&format!("bad.toml:{l}:{c}")), "{}", e.report());
    let at = e.span().map(|s| src[s.start..s.end].to_owned()).unwrap_or_default();
    (e, at)
}

#[test]
fn quantities_a_model_does_not_have() {
    // a damper does work but has no potential
    let (e, at) =
        error("[forces]\nspring = \"-k_s*x*i\"\ndamper = \"-c*x'*i\"\n[outputs]\nV = \"potential_energy\"");
    let text = e.to_string();
    assert!(text.contains("force `damper`") && text.contains("velocity"), "{text}");
    assert_eq!(at, "\"potential_energy\"");
    // a force that is not a gradient (its curl is not 0): F = k*y*i
    let (e, _) = error("[forces]\nswirl = \"k_s*y*i\"\n[outputs]\nV = \"potential_energy\"");
    assert!(e.to_string().contains("not conservative"), "{e}");
    // a reaction with a moment about the origin: a bead held on y = 0 by N*j
    let (e, _) = error(
        "[unknowns]\nN = \"normal force\"\n[forces]\nspring = \"-k_s*x*i\"\nnormal = \"N*j\"\n[outputs]\nH = \"angular_momentum_rate_z\"",
    );
    assert!(e.to_string().contains("`N` has a moment"), "{e}");
    // a misspelt built-in: the nearest name
    let (e, at) = error("[forces]\nspring = \"-k_s*x*i\"\n[outputs]\nT = \"kinetic_enrgy\"");
    assert_eq!(e.hint().as_deref(), Some("did you mean `kinetic_energy`?"));
    assert_eq!(at, "kinetic_enrgy");
}

/// A parameter of a built-in's name is the model's own (the built-in is not put in).
#[test]
fn a_parameter_of_that_name_is_the_models() {
    let src = format!("{HEAD}[forces]\nspring = \"-k_s*x*i\"\n[outputs]\nT = \"kinetic_energy\"\n")
        .replace("[parameters]\n", "[parameters]\nkinetic_energy = { value = 3.0 }\n");
    let model = parse_model("own.toml", &src).expect("a model");
    assert_eq!(model.outputs[0].expr, Expr::sym(Symbol::new("kinetic_energy")));
}
