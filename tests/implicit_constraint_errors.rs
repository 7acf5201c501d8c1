//! The mistakes of `[constraints]` (issue 13, item 5): each a diagnostic with the file, the
//! line and column of the constraint, and a hint; never a panic or a wrong answer.

use motus::model::{ModelError, derive_model, derive_model_by_moment, parse_model};

/// A pendulum in the plane, Cartesian, with `constraints` (TOML lines) and `initial`.
fn model(constraints: &str, initial: &str) -> String {
    format!(
        "[parameters]\nm = 1.0\ng = 9.81\nl = 2.0\n[coordinates]\nsystem = \"cartesian\"\nfixed = {{ z = \"0\" }}\n\
         [forces]\nweight = \"m*g*i\"\n[constraints]\n{constraints}\n[initial]\n{initial}\n"
    )
}

const START: &str = "x = 2.0\n\"x'\" = 0.0\ny = 0.0\n\"y'\" = 0.0";

/// The error of reading and deriving `src`, with its line and column and hint.
fn error(src: &str) -> (ModelError, (usize, usize), String, String) {
    let e = match parse_model("pendulum.toml", src) {
        Err(e) => e,
        Ok(m) => derive_model(&m).expect_err("the model must not derive"),
    };
    let at = e.line_column().expect("located");
    let hint = e.hint().expect("a hint");
    let report = e.report();
    assert!(report.contains("pendulum.toml"), "{report}");
    (e, at, hint, report)
}

/// The 1-based line of the first line of `src` that contains `needle`.
fn line_of(src: &str, needle: &str) -> usize {
    src.lines().position(|l| l.contains(needle)).expect("present") + 1
}

#[test]
fn a_constraint_naming_no_free_coordinate() {
    // z is fixed to 0: `z - 1` constrains nothing that moves
    let src = model("stuck = \"z - l\"", START);
    let (e, (line, col), hint, _) = error(&src);
    assert!(matches!(e, ModelError::Constraint { .. }), "{e:?}");
    assert_eq!(e.to_string(), "constraint `stuck`: it names no free coordinate");
    assert_eq!((line, col), (line_of(&src, "stuck"), 9));
    assert!(hint.contains("`x`, `y`"), "{hint}");
}

#[test]
fn a_gradient_that_vanishes_at_the_initial_state() {
    // (x^2 + y^2 - l^2)^2 is 0 on the circle, but so is its gradient
    let src = model("rod = \"(x^2 + y^2 - l^2)^2\"", START);
    let (e, (line, col), hint, _) = error(&src);
    assert_eq!(
        e.to_string(),
        "constraint `rod`: its gradient vanishes at the initial state (x = 2, y = 0, t = 0)"
    );
    assert_eq!((line, col), (line_of(&src, "rod ="), 7));
    assert!(hint.contains("sqrt(x^2 + y^2) - l"), "{hint}");
}

#[test]
fn two_dependent_constraints() {
    let src = model("rod = \"x^2 + y^2 - l^2\"\ntwice = \"2*x^2 + 2*y^2 - 2*l^2\"", START);
    let (e, (line, _), hint, _) = error(&src);
    assert_eq!(
        e.to_string(),
        "constraint `twice`: it is dependent on the constraints before it at the initial state (x = 2, y = 0, t = 0)"
    );
    assert_eq!(line, line_of(&src, "twice"));
    assert!(hint.contains("not determined"), "{hint}");
}

#[test]
fn a_multiplier_named_as_a_parameter_or_an_unknown() {
    let src = model("rod = { expr = \"x^2 + y^2 - l^2\", multiplier = \"m\" }", START);
    let (e, (line, col), hint, _) = error(&src);
    assert_eq!(e.to_string(), "`m` is both a parameter and a constraint's multiplier");
    assert_eq!((line, col), (line_of(&src, "multiplier"), 48));
    assert!(hint.contains("rename"), "{hint}");
    // the default name `lambda_rod` clashes with an unknown of that name
    let src = model("rod = \"x^2 + y^2 - l^2\"", START)
        .replace("[forces]", "[unknowns]\nlambda_rod = \"a push\"\n[forces]");
    let (e, (line, _), _, _) = error(&src);
    assert_eq!(e.to_string(), "`lambda_rod` is both an unknown and a constraint's multiplier");
    assert_eq!(line, line_of(&src, "rod = \"x"));
}

#[test]
fn an_undefined_name_in_a_constraint() {
    let src = model("rod = \"x^2 + w^2 - l^2\"", START);
    let (e, (line, col), hint, _) = error(&src);
    assert_eq!(e.to_string(), "unknown symbol `w` in constraint `rod`");
    assert_eq!((line, col), (line_of(&src, "rod ="), 14));
    assert!(!hint.is_empty());
    // a rate: a constraint is holonomic
    let src = model("rod = \"x^2 + y'^2 - l^2\"", START);
    let (_, _, hint, _) = error(&src);
    assert!(hint.contains("holonomic"), "{hint}");
}

#[test]
fn an_unknown_key_and_a_missing_expression() {
    let src = model("rod = { exp = \"x^2 + y^2 - l^2\" }", START);
    let (e, _, hint, _) = error(&src);
    assert_eq!(e.to_string(), "unknown key `exp` in constraint `rod`");
    assert!(hint.contains("`expr`"), "{hint}");
    let src = model("rod = { multiplier = \"T\" }", START);
    let (e, _, _, _) = error(&src);
    assert_eq!(e.to_string(), "missing `expr` in constraint `rod`");
}

#[test]
fn a_well_posed_pendulum_derives() {
    // the same file with a proper rod derives: the errors above are the constraints' own
    let src = model("rod = { expr = \"l - sqrt(x^2 + y^2)\", multiplier = \"T\" }", START);
    let m = parse_model("pendulum.toml", &src).unwrap_or_else(|e| panic!("{}", e.report()));
    let eom = derive_model(&m).unwrap_or_else(|e| panic!("{}", e.report()));
    // the rod's reaction is T*grad(l - sqrt(x^2 + y^2)) = -T*unit(pos): T is the tension
    let t = &eom.reactions.iter().find(|r| r.name.name() == "T").expect("T").expr;
    let v = t
        .eval(&|s| match s.to_string().as_str() {
            "m" => Some(1.0),
            "g" => Some(9.81),
            "l" => Some(2.0),
            "x" => Some(2.0),
            "y" => Some(0.0),
            "x'" => Some(0.0),
            "y'" => Some(3.0),
            _ => None,
        })
        .expect("a value");
    // hanging straight down (g along +i) and moving at 3 m/s: T = m*g + m*v^2/l
    assert!((v - (9.81 + 9.0 / 2.0)).abs() < 1e-12, "T = {v}");
}

#[test]
fn the_moment_route_refuses_constraints() {
    // (6.79) has no rows for phi'' = 0: refused rather than derived without the constraint
    let src = model("rod = \"x^2 + y^2 - l^2\"", START);
    let m = parse_model("pendulum.toml", &src).unwrap_or_else(|e| panic!("{}", e.report()));
    let e = derive_model_by_moment(&m).expect_err("refused");
    assert_eq!(e.to_string(), "the moment-of-momentum route needs a model without [constraints]");
}
