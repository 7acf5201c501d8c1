//! Derived results that need roots of perfect squares and inverse compositions (issue 12):
//! Coulomb friction on a moving belt, and the bead in a tube spinning about its vertical
//! diameter (examples/bead-in-tube.toml).

mod common;
use common::{example, motus, p};
use motus::expr::{Assumptions, Expr, Symbol};

fn write_model(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("motus-roots-derive-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join(name);
    std::fs::write(&path, text).expect("model written");
    path
}

fn rhs_of(out: &str, lhs: &str) -> Expr {
    let line =
        out.lines().find(|l| l.trim_start().starts_with(lhs)).unwrap_or_else(|| panic!("{lhs}: {out}"));
    p(line.split_once('=').unwrap().1.trim())
}

/// A block on an incline of angle theta (x up the slope), on a belt that moves at -V*i, so
/// that the block's velocity relative to the belt is (x' + V)*i. Coulomb friction nu*N
/// opposes the relative velocity: -nu*N*unit(v_rel). The law (6.2) along the slope and normal
/// to it, m*x'' = -m*g*sin(theta) - nu*N*sign(x' + V), 0 = N - m*g*cos(theta), gives
///   x'' = -g*sin(theta) - nu*g*cos(theta)*sign(x' + V).
const BELT: &str = r#"
name = "block on an incline, on a moving belt"
[parameters]
m = { value = 1.0 }
g = { value = 9.81 }
theta = { value = 0.3 }
nu = { value = 0.2 }
V = { value = 1.5 }
[coordinates]
system = "cartesian"
fixed = { y = "0", z = "0" }
[unknowns]
N = "normal force of the belt"
[forces]
weight = "-m*g*(sin(theta)*i + cos(theta)*j)"
normal = "N*j"
friction = "-nu*N*unit(vel + V*i)"
[initial]
x = 0.0
"x'" = 0.0
"#;

#[test]
fn friction_on_a_moving_belt_is_a_sign() {
    let path = write_model("belt.toml", BELT);
    let (code, out, err) = motus(&["derive", &path.display().to_string()]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert!(!out.contains("sqrt") && !out.contains("abs"), "{out}");
    let rhs = rhs_of(&out, "x'' =");
    let want = p("-g*sin(theta) - nu*g*cos(theta)*sign(x' + V)");
    let positive = Assumptions::positive(["m", "g", "nu", "V"].map(Symbol::new));
    assert!(rhs.equivalent(&want, &positive), "{rhs}");
    // numerically, on both sides of x' = -V and at it (where the sign is 0: the derived
    // equation has a value there, the written force none)
    for xd in [-3.0, -1.5, -0.2, 0.0, 2.0] {
        let env = |s: Symbol| match (s.name(), s.order()) {
            ("x", 1) => Some(xd),
            ("g", 0) => Some(9.81),
            ("theta", 0) => Some(0.3),
            ("nu", 0) => Some(0.2),
            ("V", 0) => Some(1.5),
            _ => None,
        };
        let (a, b) = (rhs.eval(&env).unwrap(), want.eval(&env).unwrap());
        assert!((a - b).abs() <= 1e-12, "{rhs} = {a}, {want} = {b} at x' = {xd}");
    }
    // as short as the book's form (the length of the printed text)
    assert!(rhs.to_string().len() <= want.to_string().len() + 2, "{rhs}");
}

/// The bead in a tube of radius a spinning at Omega about its vertical diameter, theta from
/// the downward vertical: theta'' = Omega^2*sin(theta)*cos(theta) - (g/a)*sin(theta) ((6.5)
/// with r = a, phi = Omega*t). At cos(theta) = g/(Omega^2*a), beta = -df/dtheta (6.102) =
/// -Omega^2*cos(2*theta) + (g/a)*cos(theta) = Omega^2*(1 - cos^2) = Omega^2 - g^2/(Omega^2*a^2).
#[test]
fn bead_in_a_tube_beta_has_no_inverse_compositions() {
    let (code, out, err) = motus(&["derive", &example("bead-in-tube.toml")]);
    assert_eq!((code, err.as_str()), (0, ""));
    let rhs = rhs_of(&out, "theta'' =");
    let positive = Assumptions::positive(["m", "g", "a", "Omega"].map(Symbol::new));
    assert!(rhs.equivalent(&p("Omega^2*sin(theta)*cos(theta) - g*sin(theta)/a"), &positive), "{rhs}");

    let (code, out, err) = motus(&["analyze", &example("bead-in-tube.toml"), "--format", "json"]);
    assert_eq!((code, err.as_str()), (0, ""));
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let eq = v["equilibria"].as_array().expect("equilibria");
    let off_axis: Vec<&serde_json::Value> =
        eq.iter().filter(|e| e["values"]["theta"].as_str().unwrap_or("").contains("acos")).collect();
    assert_eq!(off_axis.len(), 2, "{out}");
    let want = p("Omega^2 - g^2/(Omega^2*a^2)");
    for e in off_axis {
        let beta_text = e["beta"].as_str().expect("beta");
        assert!(!beta_text.contains("acos") && !beta_text.contains("sin"), "{beta_text}");
        let beta = p(beta_text);
        assert!(beta.equivalent(&want, &positive), "{beta}");
        for (g, a, om) in [(9.81, 0.5, 6.0), (1.0, 2.0, 0.9), (3.0, 0.1, 20.0)] {
            let env = |s: Symbol| match s.name() {
                "g" => Some(g),
                "a" => Some(a),
                "Omega" => Some(om),
                _ => None,
            };
            let (x, y) = (beta.eval(&env).unwrap(), want.eval(&env).unwrap());
            assert!((x - y).abs() <= 1e-9 * y.abs().max(1.0), "{beta} = {x}, {want} = {y}");
        }
        assert!(beta_text.len() <= "Omega^2 - g^2/(Omega^2*a^2)".len(), "{beta_text}");
        assert_eq!(e["class"].as_str(), Some("infinitesimally stable"), "{e}");
    }
}
