//! `motus derive --form auto|explicit|mass-matrix` (issue 13, item 3).

mod common;

use common::{example, motus};

#[test]
fn the_mass_matrix_form_of_the_two_blocks_is_printed_row_by_row() {
    // (6.4) with phi' = omega: m*r1'' = m*omega^2*r1 - k_s*(r1 + r2 - L), N1 = 2*m*omega*r1'
    // (the CLI writes -k_s*(r1 + r2 - L) as k_s*(L*sign(r1 + r2) - r1 - r2), as the explicit
    // form does: the spring's length is norm(pos_A - pos_B) = abs(r1 + r2))
    let (code, out, err) = motus(&["derive", &example("two-blocks-rod.toml"), "--form", "mass-matrix"]);
    assert_eq!(code, 0, "{err}");
    let body = out.split_once("free coordinates: r1, r2\n").expect("header").1;
    assert_eq!(
        body,
        "equations of motion (mass-matrix form M*q'' = f, q'' = [r1'', r2'']):\n\
         \x20 m*r1'' = m*omega^2*r1 + k_s*(L*sign(r1 + r2) - r1 - r2)\n\
         \x20 m*r2'' = m*omega^2*r2 + k_s*(L*sign(r1 + r2) - r1 - r2)\n\
         reactions (in terms of q''):\n\
         \x20 N1 = 2*m*omega*r1'\n\
         \x20 N2 = 2*m*omega*r2'\n"
    );
}

#[test]
fn the_json_of_the_mass_matrix_form_has_m_and_f() {
    let (code, out, err) =
        motus(&["derive", &example("spherical-pendulum.toml"), "--form", "mass-matrix", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(v["form"], "mass-matrix");
    assert_eq!(v["accelerations"], serde_json::json!(["theta''", "phi''"]));
    assert_eq!(v["mass_matrix"].as_array().map(Vec::len), Some(2));
    assert_eq!(v["mass_matrix"][0][1], "0", "the spherical pendulum's M is diagonal: {out}");
    assert_eq!(v["forcing"].as_array().map(Vec::len), Some(2));
    assert!(v.get("equations").is_none(), "{out}");
    // the explicit form's JSON has no such fields
    let (_, out, _) = motus(&["derive", &example("spherical-pendulum.toml"), "--format", "json"]);
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert!(v.get("form").is_none() && v.get("mass_matrix").is_none() && v["equations"].is_array(), "{out}");
}

#[test]
fn auto_keeps_the_explicit_form_of_every_bundled_model() {
    // no bundled model couples three accelerations with a long determinant (the Cartesian
    // Foucault pendulum couples three, through its constraint, with one-term entries): auto is
    // the explicit form, byte for byte
    let models = common::bundled_models();
    for path in &models {
        let path = path.to_str().expect("utf-8");
        // (but the triple pendulum, whose explicit solve is tens of thousands of operations:
        // auto prints its mass-matrix form)
        if path.ends_with("triple-pendulum.toml") {
            let (code, out, _) = motus(&["derive", path]);
            assert_eq!(code, 0);
            assert!(out.contains("equations of motion (mass-matrix form"), "{path}: {out}");
            continue;
        }
        let auto = motus(&["derive", path]);
        let explicit = motus(&["derive", path, "--form", "explicit"]);
        assert_eq!(auto.0, 0, "{path}: {}", auto.2);
        assert_eq!(auto, explicit, "{path}");
        assert!(auto.1.contains("equations of motion:"), "{path}");
    }
    assert!(models.len() >= 27);
}

#[test]
fn the_moment_route_has_no_mass_matrix_form() {
    let (code, _, err) = motus(&[
        "derive",
        &example("pendulum-cylindrical.toml"),
        "--route",
        "moment",
        "--form",
        "mass-matrix",
    ]);
    assert_ne!(code, 0);
    assert!(err.contains("not available with --route moment"), "{err}");
}

/// The triple pendulum couples its three accelerations with entries of several terms (each
/// `cos(phi_i - phi_j)` expanded): auto prints the mass-matrix form, which reproduces the
/// hand-derived accelerations (tests/mass_matrix_linked.rs).
#[test]
fn auto_prints_the_triple_pendulum_in_mass_matrix_form() {
    let (code, out, err) = motus(&["derive", "examples/triple-pendulum.toml"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("equations of motion (mass-matrix form M*q'' = f, q'' = [phi1'', phi2'', phi3''])"),
        "{out}"
    );
}
