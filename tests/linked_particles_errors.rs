//! Mistakes in particles placed relative to others (issue 13 items 1 and 5): an `origin` that
//! names no particle (the close name suggested), a cycle of origins (named), `origin` in a
//! one-particle model, and another particle's basis vector for a particle that does not
//! exist. Each is a diagnostic with the file, the place and a hint, and `motus derive` exits
//! non-zero.

use motus_model::{ModelError, parse_model};

mod common;
use common::motus;
use common::temp_dir::TempDir;

const PARAMETERS: &str =
    "[parameters]\nm = 1.0\ng = 9.81\nl = 1.0\n\n[unknowns]\nT1 = \"rod 1\"\nT2 = \"rod 2\"\n";

/// Two pendulum bobs `Upper` and `Lower`, the coordinates of each with `extra` keys.
fn two_bobs(upper: &str, lower: &str, lower_forces: &str) -> String {
    format!(
        "{PARAMETERS}\n[particles.Upper]\ncoordinates = {{ system = \"cylindrical\", names = [\"r1\", \"phi1\", \"z1\"], fixed = {{ r1 = \"l\", z1 = \"0\" }}{upper} }}\n\
         forces = {{ weight = \"m*g*i\", rod1 = \"-T1*e_r\", rod2 = \"T2*e_r_Lower\" }}\n\n\
         [particles.Lower]\ncoordinates = {{ system = \"cylindrical\", names = [\"r2\", \"phi2\", \"z2\"], fixed = {{ r2 = \"l\", z2 = \"0\" }}{lower} }}\n\
         forces = {{ {lower_forces} }}\n"
    )
}

const LOWER_FORCES: &str = "weight = \"m*g*i\", rod2 = \"-T2*e_r\"";

/// The error of `text`, with where it points (the text under its span) and its hint.
fn error_of(text: &str) -> (ModelError, String, String) {
    let e = parse_model("linked.toml", text).expect_err("an error");
    let span = e.span().expect("a span");
    let under = text[span.start..span.end].to_owned();
    let hint = e.hint().expect("a hint");
    (e, under, hint)
}

/// `motus derive` of `text` fails with a report naming the file and `message`.
fn cli_fails(test: &str, text: &str, message: &str) {
    let dir = TempDir::new("linked", test);
    let path = dir.write("linked.toml", text);
    let (code, out, err) = motus(&["derive", &path]);
    assert_ne!(code, 0, "{out}");
    assert!(err.contains(message), "{err}");
    assert!(err.contains("linked.toml:"), "no file:line:column in {err}");
    assert!(err.contains("help:") || err.contains("Help:"), "no hint in {err}");
}

#[test]
fn the_well_formed_pair_derives() {
    let text = two_bobs("", ", origin = \"Upper\"", LOWER_FORCES);
    let model = parse_model("linked.toml", &text).expect("reads");
    motus_model::derive_model(&model).expect("derives");
}

#[test]
fn an_origin_that_names_no_particle_suggests_the_close_name() {
    let text = two_bobs("", ", origin = \"Uper\"", LOWER_FORCES);
    let (e, under, hint) = error_of(&text);
    assert!(matches!(e, ModelError::UnknownOrigin { .. }), "{e:?}");
    assert_eq!(under, "\"Uper\"");
    assert_eq!(hint, "did you mean `Upper`?");
    assert!(e.to_string().contains("no particle `Uper`"), "{e}");
    cli_fails("unknown", &text, "no particle `Uper`");
    // far from every name: the particles listed
    let (_, _, hint) = error_of(&two_bobs("", ", origin = \"Pivot\"", LOWER_FORCES));
    assert!(hint.contains("`Upper`"), "{hint}");
}

#[test]
fn a_cycle_of_origins_is_named() {
    let text = two_bobs(", origin = \"Lower\"", ", origin = \"Upper\"", LOWER_FORCES);
    let (e, under, hint) = error_of(&text);
    assert!(matches!(e, ModelError::OriginCycle { .. }), "{e:?}");
    assert_eq!(e.to_string(), "the origins make a cycle: Upper -> Lower -> Upper");
    assert_eq!(under, "\"Lower\"");
    assert!(hint.contains("no `origin`"), "{hint}");
    let report = e.report();
    assert!(report.contains("and here"), "{report}");
    cli_fails("cycle", &text, "the origins make a cycle: Upper -> Lower -> Upper");
    // a particle its own origin
    let (e, _, _) = error_of(&two_bobs("", ", origin = \"Lower\"", LOWER_FORCES));
    assert_eq!(e.to_string(), "the origins make a cycle: Lower -> Lower");
}

#[test]
fn origin_in_a_one_particle_model_is_refused() {
    let text = "m = 1.0\n[parameters]\ng = 9.81\n[coordinates]\nsystem = \"cylindrical\"\norigin = \"A\"\nfixed = { r = \"1\", z = \"0\" }\n[forces]\nweight = \"m*g*i\"\n";
    let text = text.replacen("m = 1.0\n[parameters]\n", "[parameters]\nm = 1.0\n", 1);
    let (e, under, hint) = error_of(&text);
    assert!(matches!(e, ModelError::OriginAlone { .. }), "{e:?}");
    assert_eq!(under, "origin");
    assert!(hint.contains("[particles.A]"), "{hint}");
    cli_fails("alone", &text, "`origin` in a one-particle model");
}

#[test]
fn a_basis_vector_of_an_unknown_particle_is_refused() {
    let text = two_bobs("", ", origin = \"Upper\"", "weight = \"m*g*i\", rod2 = \"-T2*e_r_Lowr\"");
    let (e, under, hint) = error_of(&text);
    assert!(matches!(e, ModelError::UnknownSymbol { .. }), "{e:?}");
    assert_eq!(under, "e_r_Lowr");
    assert_eq!(hint, "did you mean `e_r_Lower`?");
    cli_fails("basis", &text, "unknown symbol `e_r_Lowr`");
    // a basis vector the other particle's system lacks
    let text = two_bobs("", ", origin = \"Upper\"", "weight = \"m*g*i\", rod2 = \"-T2*e_theta_Upper\"");
    let (e, under, _) = error_of(&text);
    assert!(matches!(e, ModelError::UnknownSymbol { .. }), "{e:?}");
    assert_eq!(under, "e_theta_Upper");
}

#[test]
fn another_particles_basis_vector_is_its_basis() {
    // the rod's pull on Upper along Lower's e_r equals the one along unit(pos_Lower - pos_Upper)
    let by_basis = two_bobs("", ", origin = \"Upper\"", LOWER_FORCES);
    let by_positions = by_basis.replace("T2*e_r_Lower", "T2*unit(pos_Lower - pos_Upper)");
    assert_ne!(by_basis, by_positions);
    let derive = |text: &str| {
        let model = parse_model("linked.toml", text).expect("reads");
        let eom = motus_model::derive_model(&model).expect("derives");
        let positive = motus::expr::Assumptions::positive(model.parameter_values().iter().map(|(s, _)| *s));
        (eom, positive)
    };
    let (a, positive) = derive(&by_basis);
    let (b, _) = derive(&by_positions);
    for (x, y) in a
        .equations
        .iter()
        .zip(&b.equations)
        .map(|(x, y)| (&x.rhs, &y.rhs))
        .chain(a.reactions.iter().zip(&b.reactions).map(|(x, y)| (&x.expr, &y.expr)))
    {
        common::assert_equiv(x, y, &positive, "by basis against by positions");
    }
}

#[test]
fn an_origin_without_a_position_is_refused() {
    // a bead given by its path's curvature alone has no position to measure from
    let text = format!(
        "{PARAMETERS}\n[particles.Bead]\ncoordinates = {{ system = \"intrinsic\", names = [\"s\"], curvature = \"1/l\" }}\n\
         forces = {{ push = \"T1*e_t\" }}\n\n\
         [particles.Lower]\ncoordinates = {{ system = \"cylindrical\", origin = \"Bead\", names = [\"r2\", \"phi2\", \"z2\"], fixed = {{ r2 = \"l\", z2 = \"0\" }} }}\n\
         forces = {{ {LOWER_FORCES} }}\n"
    );
    let (e, _, hint) = error_of(&text);
    assert!(matches!(e, ModelError::OriginWithoutPosition { .. }), "{e:?}");
    assert_eq!(
        e.to_string(),
        "`Bead` has no position on i, j, k, so it cannot be the origin of another particle"
    );
    assert!(hint.contains("`path`"), "{hint}");
    cli_fails("no-position", &text, "has no position on i, j, k");
}
