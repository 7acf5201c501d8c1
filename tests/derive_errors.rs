//! The diagnostics of bad model files: one test per kind of `ModelError`, each with its file,
//! line, column and hint (`motus derive` of the bundled models is tests/derive.rs).

use motus::expr::Symbol;
use motus_model::{ModelError, derive_model, parse_model};

mod common;
use common::p;

// ----- diagnostics: one test per kind of error -------------------------------------------

const HEAD: &str = "[parameters]\nm = 1.0\ng = 9.81\n";

/// Read `src` as `bad.toml` and derive it; the error.
fn error(src: &str) -> ModelError {
    match parse_model("bad.toml", src) {
        Err(e) => e,
        Ok(model) => derive_model(&model).expect_err("a bad model"),
    }
}

/// The error's line and column, checked against the report's `bad.toml:L:C`.
fn at(e: &ModelError) -> (usize, usize) {
    let (line, col) = e.line_column().expect("a location");
    let report = e.report();
    assert!(report.contains(&format!("bad.toml:{line}:{col}")), "{report}");
    assert!(!e.to_string().ends_with('.'), "messages have no trailing period: {e}");
    (line, col)
}

#[test]
fn error_toml_syntax() {
    let e = error("name = \"x\"\n[forces\n");
    assert!(matches!(e, ModelError::Toml { .. }), "{e:?}");
    assert_eq!(at(&e), (2, 8));
    insta::assert_snapshot!(e.report());
}

#[test]
fn error_unknown_section_key_and_fictitious_term() {
    let e = error("name = \"x\"\n[forse]\nw = \"1\"\n");
    assert!(matches!(&e, ModelError::UnknownKey { what: "section", .. }), "{e:?}");
    assert_eq!(at(&e), (2, 2));
    assert_eq!(e.hint().as_deref(), Some("did you mean `forces`?"));
    insta::assert_snapshot!(e.report());

    let e = error(&format!("{HEAD}[coordinates]\nsystem = \"cartesian\"\nfix = {{ z = \"0\" }}\n"));
    assert!(matches!(&e, ModelError::UnknownKey { what: "key", .. }), "{e:?}");
    assert_eq!(at(&e), (6, 1));
    assert_eq!(e.hint().as_deref(), Some("did you mean `fixed`?"));

    let e = error(&format!(
        "{HEAD}[coordinates]\nsystem = \"cartesian\"\n[frame]\nangular_velocity = \"k\"\nfictitious = [\"coriolis\", \"centrifugal\"]\n"
    ));
    assert!(matches!(&e, ModelError::UnknownKey { what: "fictitious term", .. }), "{e:?}");
    assert_eq!(at(&e), (8, 27));
}

#[test]
fn error_wrong_type() {
    let e = error("[parameters]\nm = \"heavy\"\n[coordinates]\nsystem = \"cartesian\"\n");
    assert!(matches!(&e, ModelError::WrongType { key, .. } if key == "m"), "{e:?}");
    assert_eq!(at(&e), (2, 5));
    assert_eq!(e.to_string(), "`m` must be a finite number, but it is a string");
}

#[test]
fn error_missing_key() {
    let e = error(&format!("{HEAD}[coordinates]\nfixed = {{ z = \"0\" }}\n"));
    assert!(matches!(&e, ModelError::MissingKey { key: "system", .. }), "{e:?}");
    assert_eq!(at(&e), (4, 1));
    let e = error(HEAD);
    assert!(matches!(&e, ModelError::MissingKey { key: "coordinates", .. }), "{e:?}");
    assert_eq!(at(&e), (1, 1));
    let e = error(&format!("{HEAD}[coordinates]\nsystem = \"intrinsic\"\n"));
    assert!(matches!(&e, ModelError::MissingKey { key: "curvature", .. }), "{e:?}");
    assert_eq!(at(&e), (5, 10));
}

#[test]
fn error_conflict() {
    let e = error(&format!(
        "{HEAD}[coordinates]\nsystem = \"intrinsic\"\ncurvature = \"1\"\npath = [\"s\", \"0\", \"0\"]\n"
    ));
    assert!(matches!(&e, ModelError::Conflict { .. }), "{e:?}");
    assert_eq!(at(&e), (7, 1));
}

#[test]
fn error_unknown_system() {
    let e = error(&format!("{HEAD}[coordinates]\nsystem = \"cylindircal\"\n"));
    assert!(matches!(&e, ModelError::UnknownSystem { name, .. } if name == "cylindircal"), "{e:?}");
    assert_eq!(at(&e), (5, 10));
    assert_eq!(e.hint().as_deref(), Some("did you mean `cylindrical`?"));
    insta::assert_snapshot!(e.report());
}

#[test]
fn error_no_such_coordinate() {
    let e = error(&format!(
        "{HEAD}[coordinates]\nsystem = \"cylindrical\"\nfixed = {{ r = \"1\", theta = \"0\" }}\n"
    ));
    assert!(matches!(&e, ModelError::NoSuchCoordinate { name, .. } if name == "theta"), "{e:?}");
    assert_eq!(at(&e), (6, 20));
}

#[test]
fn error_not_for_system() {
    let e = error(&format!("{HEAD}[coordinates]\nsystem = \"cartesian\"\ncurvature = \"1\"\n"));
    assert!(matches!(&e, ModelError::NotForSystem { key: "curvature", .. }), "{e:?}");
    assert_eq!(at(&e), (6, 1));
}

#[test]
fn error_escape_in_expression() {
    let e = error(&format!("{HEAD}[coordinates]\nsystem = \"cartesian\"\n[forces]\nw = \"-m*g*\\u006b\"\n"));
    assert!(matches!(&e, ModelError::Escape { key, .. } if key == "w"), "{e:?}");
    assert_eq!(at(&e), (7, 5));
    // a literal string or a multi-line string has its text where the expression reads it
    let model = parse_model(
        "ok.toml",
        &format!(
            "{HEAD}[coordinates]\nsystem = \"cartesian\"\n[forces]\nw = '-m*g*k'\nv = \"\"\"\n-m*g*k\"\"\"\n"
        ),
    );
    assert!(model.is_ok(), "{:?}", model.err());
}

#[test]
fn error_expression_syntax() {
    let e = error(&format!("{HEAD}[coordinates]\nsystem = \"cartesian\"\n[forces]\nweight = \"-m*g*k +\"\n"));
    assert!(matches!(&e, ModelError::Parse { key, .. } if key == "weight"), "{e:?}");
    assert_eq!(at(&e), (7, 19));
    let e = error(&format!("{HEAD}[coordinates]\nsystem = \"cartesian\"\nfixed = {{ z = \"sinn(t)\" }}\n"));
    assert_eq!(at(&e), (6, 16));
    assert_eq!(e.hint().as_deref(), Some("did you mean `sin`?"));
}

#[test]
fn error_invalid_name() {
    let e = error("[parameters]\nm = 1\n\"2x\" = 1.0\n[coordinates]\nsystem = \"cartesian\"\n");
    assert!(matches!(&e, ModelError::InvalidName { name, .. } if name == "2x"), "{e:?}");
    assert_eq!(at(&e), (3, 1));
}

#[test]
fn error_unknown_symbol() {
    let e = error(&format!("{HEAD}[coordinates]\nsystem = \"cartesian\"\n[forces]\nweight = \"-m*gg*k\"\n"));
    assert!(matches!(&e, ModelError::UnknownSymbol { name, .. } if name == "gg"), "{e:?}");
    assert_eq!(at(&e), (7, 14));
    assert_eq!(e.hint().as_deref(), Some("did you mean `g`?"));
    insta::assert_snapshot!(e.report());
    // a parameter has no rate
    let e = error(&format!("{HEAD}[coordinates]\nsystem = \"cartesian\"\n[forces]\nw = \"-m*g'*k\"\n"));
    assert!(matches!(&e, ModelError::UnknownSymbol { name, .. } if name == "g'"), "{e:?}");
    assert_eq!(at(&e), (7, 9));
    // a fixed coordinate depends on t, parameters and free coordinates only
    let e = error(&format!("{HEAD}[coordinates]\nsystem = \"cartesian\"\nfixed = {{ z = \"h\" }}\n"));
    assert!(
        matches!(&e, ModelError::UnknownSymbol { place, .. } if place == "[coordinates] fixed `z`"),
        "{e:?}"
    );
    assert_eq!(at(&e), (6, 16));
    // a frame is written on i, j, k
    let e = error(&format!(
        "{HEAD}[coordinates]\nsystem = \"cylindrical\"\n[frame]\nangular_velocity = \"g*e_z\"\n"
    ));
    assert!(matches!(&e, ModelError::UnknownSymbol { name, .. } if name == "e_z"), "{e:?}");
    assert_eq!(at(&e), (7, 23));
}

#[test]
fn error_name_used_twice() {
    let e = error("[parameters]\nm = 1.0\nk = 2.0\n[coordinates]\nsystem = \"cartesian\"\n");
    assert!(matches!(&e, ModelError::DuplicateName { name, first_span: None, .. } if name == "k"), "{e:?}");
    assert_eq!(at(&e), (3, 1));
    assert_eq!(e.to_string(), "`k` is both a basis vector and a parameter");
    insta::assert_snapshot!(e.report());
    let e = error(
        "[parameters]\nm = 1.0\nT = 2.0\n[coordinates]\nsystem = \"cartesian\"\n[unknowns]\nT = \"tension\"\n",
    );
    assert!(matches!(&e, ModelError::DuplicateName { first_span: Some(_), .. }), "{e:?}");
    assert_eq!(at(&e), (7, 1));
    assert!(e.report().contains("declared as a parameter here"), "{}", e.report());
    // a coordinate of the system is taken too
    let e = error("[parameters]\nm = 1.0\nphi = 2.0\n[coordinates]\nsystem = \"cylindrical\"\n");
    assert_eq!(e.to_string(), "`phi` is both a cylindrical coordinate and a parameter");
}

#[test]
fn error_no_mass() {
    let e = error("[parameters]\nM = 1.0\n[coordinates]\nsystem = \"cartesian\"\n");
    assert!(matches!(&e, ModelError::NoMass { .. }), "{e:?}");
    assert_eq!(at(&e), (1, 1));
}

#[test]
fn error_bad_initial() {
    let e = error(&format!(
        "{HEAD}[coordinates]\nsystem = \"cartesian\"\nfixed = {{ z = \"0\" }}\n[initial]\nz = 1.0\n"
    ));
    assert!(matches!(&e, ModelError::BadInitial { name, .. } if name == "z"), "{e:?}");
    assert_eq!(at(&e), (8, 1));
    let e = error(&format!("{HEAD}[coordinates]\nsystem = \"cartesian\"\n[initial]\n\"x''\" = 1.0\n"));
    assert!(matches!(&e, ModelError::BadInitial { .. }), "{e:?}");
    assert_eq!(at(&e), (7, 1));
}

/// `j` in intrinsic coordinates without a path: the derivation's span, moved into the file.
#[test]
fn error_basis_vector_not_in_system() {
    let e = error(&format!(
        "{HEAD}[coordinates]\nsystem = \"intrinsic\"\ncurvature = \"0\"\n[forces]\nweight = \"-m*g*j\"\n"
    ));
    assert!(matches!(&e, ModelError::Force { force, .. } if force == "weight"), "{e:?}");
    assert_eq!(at(&e), (8, 16));
    insta::assert_snapshot!(e.report());
    // a scalar force
    let e = error(&format!("{HEAD}[coordinates]\nsystem = \"cartesian\"\n[forces]\nweight = \"-m*g\"\n"));
    assert!(matches!(&e, ModelError::Force { .. }), "{e:?}");
    assert_eq!(at(&e), (7, 11));
}

#[test]
fn error_frame_vector() {
    let e =
        error(&format!("{HEAD}[coordinates]\nsystem = \"cartesian\"\n[frame]\nangular_velocity = \"g\"\n"));
    assert!(matches!(&e, ModelError::Frame { key, .. } if key == "angular_velocity"), "{e:?}");
    assert_eq!(at(&e), (7, 21));
}

#[test]
fn error_inconsistent() {
    let e = error(&format!(
        "{HEAD}[coordinates]\nsystem = \"cartesian\"\nfixed = {{ z = \"0\" }}\n[forces]\nweight = \"-m*g*k\"\n"
    ));
    assert!(matches!(&e, ModelError::Inconsistent { fixed: Some(_), .. }), "{e:?}");
    assert_eq!(at(&e), (7, 1));
    assert_eq!(e.to_string(), "the `k` component reads `0 = -g*m`: nothing balances it");
    assert!(e.hint().unwrap().contains("add an unknown reaction"));
    insta::assert_snapshot!(e.report());
}

#[test]
fn error_underdetermined() {
    let e = error(&format!(
        "{HEAD}[coordinates]\nsystem = \"cartesian\"\n[unknowns]\nN = \"push\"\n[forces]\npush = \"N*i\"\n"
    ));
    assert!(matches!(&e, ModelError::Underdetermined { unknown, .. } if unknown.name() == "N"), "{e:?}");
    assert_eq!(at(&e), (7, 1));
}

#[test]
fn error_not_linear() {
    let e = error(&format!(
        "{HEAD}[coordinates]\nsystem = \"cartesian\"\nfixed = {{ z = \"0\" }}\n[unknowns]\nN = \"normal\"\n[forces]\npush = \"N^2*k - m*g*k\"\n"
    ));
    assert!(matches!(&e, ModelError::NotLinear { unknown, .. } if unknown.name() == "N"), "{e:?}");
    assert_eq!(at(&e), (10, 9));
}

#[test]
fn error_moving_frame_without_a_path() {
    let e = error(&format!(
        "{HEAD}[coordinates]\nsystem = \"intrinsic\"\ncurvature = \"1\"\n[frame]\nangular_velocity = \"g*k\"\n"
    ));
    assert!(matches!(&e, ModelError::Mechanics { .. }), "{e:?}");
    assert_eq!(at(&e), (7, 1));
}

#[test]
fn error_unreadable_file() {
    let e = motus_model::load("no/such/model.toml").unwrap_err();
    assert!(matches!(&e, ModelError::Io { .. }), "{e:?}");
    assert!(e.line_column().is_none());
    assert!(e.report().contains("cannot read `no/such/model.toml`"), "{}", e.report());
}

/// Several particles: `[particles.NAME]` with its own mass, coordinates (default names
/// `x_A`, …, or `names`) and forces; a force may name another particle's position and
/// coordinates; mistakes are located in the particle's tables.
#[test]
fn several_particles_and_their_mistakes() {
    const TWO: &str = r#"
[parameters]
m = 1.0
k_s = 2.0
L = 1.0
[particles.A]
coordinates = { system = "cartesian", fixed = { y_A = "0", z_A = "0" } }
forces = { spring = "k_s*(x_B - x_A - L)*i" }
[particles.B]
mass = "2*m"
coordinates = { system = "cartesian", names = ["xb", "yb", "zb"], fixed = { yb = "0", zb = "0" } }
forces = { spring = "-k_s*(norm(pos_B - pos_A) - L)*unit(pos_B - pos_A)" }
"#;
    // B's coordinate is `xb`: A's force names `x_B`, which does not exist
    let e = error(TWO);
    assert!(matches!(&e, ModelError::UnknownSymbol { name, .. } if name == "x_B"), "{e:?}");
    assert_eq!(e.hint().as_deref(), Some("did you mean `x_A`?"));
    let src = TWO.replace("x_B - x_A", "xb - x_A");
    let model = parse_model("two.toml", &src).unwrap();
    assert!(model.has_named_particles());
    let eom = derive_model(&model).unwrap();
    let names: Vec<String> = eom.free_coordinates.iter().map(|s| s.to_string()).collect();
    assert_eq!(names, ["x_A", "xb"]);
    let a = &model.problem.assumptions;
    assert!(eom.equations[0].rhs.equivalent(&p("k_s*(xb - x_A - L)/m"), a), "{}", eom.equations[0].rhs);
    // B's spring, written with norm and unit, is the same spring for xb > x_A
    let b = eom.equations[1].rhs.subs(Symbol::new("xb"), &p("x_A + 3/2"));
    assert!(b.equivalent(&p("-k_s*(3/2 - L)/(2*m)"), a), "{b}");

    let e = error(&format!("coordinates = 1\n{TWO}"));
    assert!(matches!(&e, ModelError::Conflict { first: "particles", second: "coordinates", .. }), "{e:?}");
    let e = error(&TWO.replace("mass = \"2*m\"", "masss = \"2*m\""));
    assert!(matches!(&e, ModelError::UnknownKey { name, .. } if name == "masss"), "{e:?}");
    assert_eq!(e.hint().as_deref(), Some("did you mean `mass`?"));
    let e = error(&TWO.replace("[\"xb\", \"yb\", \"zb\"]", "[\"x_A\", \"yb\", \"zb\"]"));
    assert!(matches!(&e, ModelError::DuplicateName { name, .. } if name == "x_A"), "{e:?}");
    let e = error(&TWO.replace("fixed = { yb", "fixed = { y_A = \"1\", yb"));
    assert!(matches!(&e, ModelError::NoSuchCoordinate { name, .. } if name == "y_A"), "{e:?}");
    assert_eq!(e.hint().as_deref(), Some("the cartesian coordinates are `xb`, `yb` or `zb`"));
    // names are for several particles only
    let e = error(&format!("{HEAD}[coordinates]\nsystem = \"cartesian\"\nnames = [\"a\", \"b\", \"c\"]\n"));
    assert!(matches!(&e, ModelError::UnknownKey { name, .. } if name == "names"), "{e:?}");
}

/// With units on the parameters, a force term of the wrong dimension is reported, naming the
/// force and underlining the term; so are a wrong mass, fixed coordinate and frame vector, a
/// sum of unlike terms, a dimensional argument of `sin`, and a unit that is not one.
#[test]
fn error_wrong_dimension() {
    const SRC: &str = r#"[parameters]
m = { value = 1.0, unit = "kg" }
g = { value = 9.81, unit = "m/s^2" }
c = { value = 0.1, unit = "kg/s", about = "Stokes drag: c*vel is a force" }
l = { value = 2.0, unit = "m" }
[coordinates]
system = "cartesian"
fixed = { z = "0" }
[forces]
weight = "-m*g*j"
drag = "-c*vel"
"#;
    let model = parse_model("ok.toml", SRC).expect("consistent units");
    assert_eq!(model.parameters[2].dimension.map(|d| d.to_string()).as_deref(), Some("kg/s"));
    // quadratic drag with the Stokes coefficient's unit
    let e = error(&SRC.replace("drag = \"-c*vel\"", "drag = \"-c*speed*vel\""));
    let ModelError::Dimension { place, found, expected, span, .. } = &e else { panic!("{e:?}") };
    let term = span.text(&SRC.replace("drag = \"-c*vel\"", "drag = \"-c*speed*vel\"")).to_owned();
    assert_eq!(found.to_string(), "kg*m^2/s^3");
    assert_eq!(
        (place.as_str(), term.as_str(), expected.to_string().as_str()),
        ("force `drag`", "-c*speed*vel", "kg*m/s^2")
    );
    assert_eq!(at(&e), (11, 9));
    insta::assert_snapshot!(e.report());
    // one term of a sum
    let e = error(&SRC.replace("weight = \"-m*g*j\"", "weight = \"-m*g*j + m*l*i\""));
    assert!(matches!(&e, ModelError::Dimension { found, .. } if found.to_string() == "kg*m"), "{e:?}");
    assert!(e.to_string().contains("`m*l*i` is kg*m"), "{e}");
    let e = error(&SRC.replace("drag = \"-c*vel\"", "drag = \"-c*vel*sin(l)\""));
    assert!(matches!(&e, ModelError::Dimension { what: "a dimensionless argument", .. }), "{e:?}");
    assert!(e.to_string().contains("`l` is m"), "{e}");
    let e = error(&SRC.replace("fixed = { z = \"0\" }", "fixed = { z = \"g\" }"));
    assert!(matches!(&e, ModelError::Dimension { place, .. } if place == "fixed `z`"), "{e:?}");
    let e = error(&format!("mass = \"m*l\"\n{SRC}"));
    assert!(matches!(&e, ModelError::Dimension { place, .. } if place == "the mass"), "{e:?}");
    let e = error(&format!("{SRC}[frame]\nangular_velocity = \"g*k\"\n"));
    assert!(
        matches!(&e, ModelError::Dimension { place, .. } if place == "[frame] angular_velocity"),
        "{e:?}"
    );
    // a unit that is not one
    let e = error(&SRC.replace("unit = \"kg/s\"", "unit = \"kg/sec\""));
    assert!(matches!(&e, ModelError::BadUnit { name, .. } if name == "c"), "{e:?}");
    assert_eq!(at(&e), (4, 31));
    // without units nothing is checked
    let bare = "[parameters]\nm = 1.0\nc = 0.1\n[coordinates]\nsystem = \"cartesian\"\n[forces]\ndrag = \"-c*speed*vel\"\n";
    assert!(parse_model("bare.toml", bare).is_ok());
}

/// `[simulate]` is checked when the model is read: its keys, their types, and each
/// `stop_when` condition (one comparison, over `t`, the parameters, the free coordinates and
/// their rates, and the reactions).
#[test]
fn error_simulate_settings_and_stop_conditions() {
    let base = format!(
        "{HEAD}[coordinates]\nsystem = \"cartesian\"\nfixed = {{ z = \"0\" }}\n[unknowns]\nN = \"table\"\n[forces]\nweight = \"-m*g*k\"\ntable = \"N*k\"\n[simulate]\n"
    );
    let model =
        parse_model("ok.toml", &format!("{base}stop_when = [\"y < 0\", \"N >= 2*m*g\", \"x' > 3\"]\n"))
            .unwrap();
    let conditions: Vec<(String, String, bool)> =
        model.stop_when.iter().map(|c| (c.text.clone(), c.value.to_string(), c.below)).collect();
    assert_eq!(
        conditions,
        [
            ("y < 0".to_owned(), "y".to_owned(), true),
            ("N >= 2*m*g".to_owned(), "N - 2*g*m".to_owned(), false),
            ("x' > 3".to_owned(), "x' - 3".to_owned(), false)
        ]
    );
    // the comparison is due where the text ends
    let e = error(&format!("{base}stop_when = \"y\"\n"));
    assert!(matches!(&e, ModelError::Parse { .. }), "{e:?}");
    assert_eq!(at(&e), (13, 15));
    let e = error(&format!("{base}stop_when = \"0 < y < 1\"\n"));
    assert!(e.to_string().contains("expected `and` or `or` between comparisons"), "{e:?}");
    let e = error(&format!("{base}stop_when = \"yy < 0\"\n"));
    assert!(matches!(&e, ModelError::UnknownSymbol { name, .. } if name == "yy"), "{e:?}");
    assert_eq!(at(&e), (13, 14));
    assert_eq!(e.hint().as_deref(), Some("did you mean `y`?"));
    let e = error(&format!("{base}stop_when = \"z < 0\"\n"));
    assert!(matches!(&e, ModelError::UnknownSymbol { name, .. } if name == "z"), "a fixed coordinate: {e:?}");
    let e = error(&format!("{base}t_ned = 3.0\n"));
    assert!(matches!(&e, ModelError::UnknownKey { name, .. } if name == "t_ned"), "{e:?}");
    assert_eq!(e.hint().as_deref(), Some("did you mean `t_end`?"));
    let e = error(&format!("{base}rtol = \"small\"\n"));
    assert!(matches!(&e, ModelError::WrongType { .. }), "{e:?}");
}

/// A divisor that is identically zero is refused where it is written (`0/0` would otherwise
/// fold to 0), and one that vanishes only once the fixed coordinates are in (the direction
/// `unit(vel)` of a particle held still) where the force names it: never a silent 0.
#[test]
fn error_division_by_zero() {
    let e = error(&format!(
        "{HEAD}[coordinates]\nsystem = \"cartesian\"\nfixed = {{ y = \"0\", z = \"0\" }}\n\
         [forces]\nweight = \"m*g/(x - x)*i\"\n"
    ));
    assert!(matches!(&e, ModelError::Parse { key, .. } if key == "weight"), "{e:?}");
    assert!(e.to_string().contains("division by zero: `x - x` is identically 0"), "{e}");
    assert_eq!(at(&e), (8, 16));
    let e = error(&format!(
        "{HEAD}c = 1.0\n[coordinates]\nsystem = \"cartesian\"\n\
         fixed = {{ x = \"0\", y = \"0\", z = \"0\" }}\n\
         [forces]\nweight = \"-m*g*k\"\nfriction = \"-c*unit(vel)\"\nsupport = \"N*k + F*i\"\n\
         [unknowns]\nN = \"normal force\"\nF = \"side force\"\n"
    ));
    assert!(matches!(&e, ModelError::Force { force, .. } if force == "friction"), "{e:?}");
    assert!(e.to_string().contains("undefined where vel = 0: `unit` of `vel`"), "{e}");
    assert_eq!(at(&e), (10, 21));
    assert!(e.report().contains("unit(v)"), "the hint: {}", e.report());
    // a divisor that vanishes only somewhere is no error: `1/x`, `unit(vel)` of a moving particle
    let ok = format!(
        "{HEAD}c = 1.0\n[coordinates]\nsystem = \"cartesian\"\nfixed = {{ y = \"0\", z = \"0\" }}\n\
         [forces]\npull = \"-m*g/x^2*i\"\nfriction = \"-c*unit(vel)\"\n"
    );
    derive_model(&parse_model("ok.toml", &ok).unwrap()).unwrap();
}
