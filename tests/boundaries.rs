//! The crate boundaries of issue 14 item 2 made true: a derivation failure carries indices
//! (particle, basis vector, constraint, force) that the model reader maps to the file's spans;
//! the analysis's choice of form, decided before any derivation where `M` is provably
//! diagonal; and `motus report` deriving each form of the equations once.

use motus::expr::Symbol;
use motus::expr::print::mathml::symbol_mathml;
use motus::mechanics::{DeriveError, ScalarRow, derive};
use motus_model::{ModelError, derive_model, derive_model_by_moment, derive_model_mass_matrix, parse_model};

/// Two particles on a line: A free along `x_A`, B free along `xb`; B's `k` row has nothing to
/// balance its weight when `heavy` is in B's forces.
const TWO: &str = r#"
[parameters]
m = 1.0
g = 9.81
k_s = 2.0
[particles.A]
coordinates = { system = "cartesian", fixed = { y_A = "0", z_A = "0" } }
forces = { spring = "k_s*(xb - x_A)*i" }
[particles.B]
coordinates = { system = "cartesian", names = ["xb", "yb", "zb"], fixed = { yb = "0", zb = "0" } }
forces = { spring = "-k_s*(xb - x_A)*i", heavy = "-m*g*k" }
"#;

/// The 1-based line and column of byte `offset` of `src`.
fn line_column(src: &str, offset: usize) -> (usize, usize) {
    let before = &src[..offset];
    let line = before.matches('\n').count() + 1;
    let column = offset - before.rfind('\n').map_or(0, |i| i + 1) + 1;
    (line, column)
}

/// Where `needle` starts in `src`, 1-based.
fn place_of(src: &str, needle: &str) -> (usize, usize) {
    line_column(src, src.find(needle).unwrap_or_else(|| panic!("`{needle}` in the model")))
}

#[test]
fn an_inconsistent_component_is_located_by_its_particle_and_basis_indices() {
    let model = parse_model("two.toml", TWO).unwrap();
    // the mechanics' error: B is particle 1, `k` is basis vector 2 of Cartesian coordinates
    let e = derive(&model.problem).unwrap_err();
    let DeriveError::Inconsistent { at, .. } = &e else { panic!("{e:?}") };
    assert_eq!(at.row, ScalarRow::Component { particle: 1, basis: 2 });
    // the model's: B's forces underlined, B's fixed `zb` (coordinate 2) marked
    let e = derive_model(&model).unwrap_err();
    let ModelError::Inconsistent { component, fixed, span, .. } = &e else { panic!("{e:?}") };
    assert_eq!(component, "`k` component of particle `B`");
    let (zb, at_zb) = fixed.expect("zb is fixed");
    assert_eq!(zb.name(), "zb");
    assert_eq!(line_column(TWO, at_zb.start), place_of(TWO, "zb = \"0\""));
    assert_eq!(line_column(TWO, span.start), place_of(TWO, "{ spring = \"-k_s"));
    assert_eq!(e.to_string(), "the `k` component of particle `B` reads `0 = -g*m`: nothing balances it");
}

#[test]
fn a_force_error_is_located_by_its_force_index() {
    // B's second force names `e_r`, which Cartesian coordinates do not have
    let src = TWO.replace("heavy = \"-m*g*k\"", "heavy = \"-m*g*e_r\"");
    let model = parse_model("two.toml", &src).unwrap();
    let e = derive(&model.problem).unwrap_err();
    let DeriveError::Force { at, .. } = &e else { panic!("{e:?}") };
    assert_eq!((at.particle, at.force), (1, 1));
    let e = derive_model(&model).unwrap_err();
    let ModelError::Force { force, .. } = &e else { panic!("{e:?}") };
    assert_eq!(force, "heavy");
    let (line, _) = e.line_column().expect("a place");
    assert_eq!(line, place_of(&src, "heavy = ").0);
}

#[test]
fn a_nonlinear_row_is_named_from_its_indices() {
    // one particle: "the `k` component", without the particle's name
    let src = "[parameters]\nm = 1.0\ng = 9.81\n[coordinates]\nsystem = \"cartesian\"\nfixed = { z = \"0\" }\n[unknowns]\nN = \"normal\"\n[forces]\npush = \"N^2*k - m*g*k\"\n";
    let model = parse_model("bad.toml", src).unwrap();
    let e = derive(&model.problem).unwrap_err();
    let DeriveError::NotLinear { at, .. } = &e else { panic!("{e:?}") };
    assert_eq!(at.row, ScalarRow::Component { particle: 0, basis: 2 });
    let e = derive_model(&model).unwrap_err();
    let ModelError::NotLinear { component, .. } = &e else { panic!("{e:?}") };
    assert_eq!(component, "`k` component");
    // the mass-matrix form names the same row the same way
    let e = derive_model_mass_matrix(&model).unwrap_err();
    let ModelError::NotLinear { component, .. } = &e else { panic!("{e:?}") };
    assert_eq!(component, "`k` component");
}

#[test]
fn a_moment_row_is_located_by_its_axis() {
    // the moment of momentum about the origin of a particle on the line y = 1, z = 0: the
    // weight along -k has the moment `-m*g` about `i` (x × F = (-m*g, x*m*g, 0)), which no
    // rate of the moment of momentum balances (x × m*a = (0, 0, -m*x''))
    let src = "[parameters]\nm = 1.0\ng = 9.81\n[coordinates]\nsystem = \"cartesian\"\nfixed = { y = \"1\", z = \"0\" }\n[forces]\nweight = \"-m*g*k\"\n";
    let model = parse_model("bad.toml", src).unwrap();
    let e = motus::mechanics::moment_of_momentum(&model.problem).unwrap_err();
    let DeriveError::Inconsistent { at, .. } = &e else { panic!("{e:?}") };
    let ScalarRow::Moment { particle: 0, axis } = at.row else { panic!("{:?}", at.row) };
    let e = derive_model_by_moment(&model).unwrap_err();
    let ModelError::Inconsistent { component, fixed, .. } = &e else { panic!("{e:?}") };
    let axis_name = ["i", "j", "k"][axis];
    assert_eq!(component, &format!("`{axis_name}` component"));
    // the axis is Cartesian coordinate `axis`'s direction: it is fixed (y or z) or free (x)
    let coordinate = ["x", "y", "z"][axis];
    assert_eq!(fixed.map(|(s, _)| s.name().to_owned()), (coordinate != "x").then(|| coordinate.to_owned()));
}

#[test]
fn a_constraint_row_is_located_at_its_constraint() {
    // the bundled bead on a hoop, its second constraint replaced by `phi = a*(1 - t^2/2)`,
    // which names no coordinate: its row phi'' = 0 reads `0 = a` (the reader refuses such a
    // constraint, so the problem is changed after reading)
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/bead-hoop-implicit.toml");
    let src = std::fs::read_to_string(&path).unwrap();
    let mut model = parse_model("hoop.toml", &src).unwrap();
    let plane = &mut model.problem.constraints[1];
    assert_eq!(plane.name, "plane");
    plane.expr = motus::expr::parse("a*(1 - t^2/2)").unwrap();
    let e = derive(&model.problem).unwrap_err();
    let DeriveError::Inconsistent { at, .. } = &e else { panic!("{e:?}") };
    assert_eq!(at.row, ScalarRow::Constraint { constraint: 1 });
    // its message names the constraint (the mass-matrix route's read "`phi''` component of
    // particle `constraint plane`" before: the name is now built in one place)
    assert_eq!(
        e.to_string(),
        "the second time derivative of constraint `plane` reads `0 = a`: nothing balances it"
    );
}

/// The bundled example models.
fn examples() -> Vec<std::path::PathBuf> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    let mut paths: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    paths.sort();
    paths
}

#[test]
fn a_mass_matrix_said_diagonal_before_deriving_is_diagonal() {
    // the oracle is the derived M itself
    let mut compared = 0;
    for path in examples() {
        let model = motus_model::load(&path).unwrap();
        if motus::analysis::mass_matrix_may_couple(&model) {
            continue;
        }
        let Ok(form) = derive_model_mass_matrix(&model) else { continue };
        assert!(form.is_diagonal(), "{}: M is not diagonal", path.display());
        compared += 1;
    }
    assert!(compared >= 15, "only {compared} bundled models were said diagonal");
}

#[test]
fn the_report_derives_each_form_once() {
    // every part of the page (equations, trace, analysis, plot) shares the derivations (it
    // was 4 to 8 before: derive, analyze, `derive --trace` and `simulate --plot` each derived):
    // one, except where two forms are needed, each derived once: `motus analyze` takes the
    // mass-matrix form of two linked particles while `--form auto` prints their explicit
    // solve; or `M` may couple (implicit constraints; the cone's `z` a function of `r`), so
    // `--form auto` derives it to decide, then takes the explicit solve
    let two_forms = [
        "double-pendulum",
        "pendulum-on-cart",
        "bead-hoop-implicit",
        "foucault-cartesian",
        "particle-on-cone",
    ];
    let mut counted = 0;
    for path in examples() {
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        if name.contains("triple") || name.contains("n-link") || name.contains("chain") {
            continue; // long to simulate in a debug build; the same code path
        }
        let report = motus::cli::report::report(&path).unwrap().unwrap_or_else(|d| panic!("{name}: {d}"));
        let expected = if two_forms.contains(&name.as_str()) { 2 } else { 1 };
        assert_eq!(report.derivations, expected, "{name}");
        counted += 1;
    }
    assert!(counted >= 25, "only {counted} reports");
}

#[test]
fn the_report_shows_the_outputs_as_mathml() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/outputs/pendulum-on-a-spring-rod.toml");
    let report = motus::cli::report::report(&path).unwrap().unwrap();
    let html = &report.html;
    let at = html.find("<h3>Outputs</h3>").expect("an outputs heading");
    let section = &html[at..html[at..].find("</section>").map(|e| at + e).unwrap()];
    // one displayed equation per output, in the order of the file
    assert_eq!(section.matches("display=\"block\"").count(), 5, "{section}");
    let order: Vec<usize> = ["x_bob", "y_bob", "height", "speed_squared", "lengthening"]
        .iter()
        .map(|n| {
            let lhs = format!("<mrow>{}<mo>=</mo>", symbol_mathml(Symbol::new(n)));
            section.find(&lhs).unwrap_or_else(|| panic!("{lhs} in {section}"))
        })
        .collect();
    assert!(order.windows(2).all(|w| w[0] <= w[1]), "{section}");
}
