//! The rank check of the mass-matrix form (issue 13 item 5: "two constraints that are
//! dependent"; crates/motus-mechanics/src/mass_matrix/rank.rs): a model whose coordinates are
//! redundant has a mass matrix `M` singular at every state while every row of `M q'' = f`
//! names an acceleration, and two constraints that are one give dependent reaction columns.
//! Each is refused with the file, the place and a hint (`motus derive` and `motus simulate`
//! exit non-zero), never solved into a singular system. A model that differs only in a mass
//! is regular and derives, with `M` and `f` equal to the hand ones at random points.
//!
//! The redundant slider (tests/data/constraints_rank/redundant-slider.toml): a massless
//! particle A on the line `y = z = 0` at `x1`, and B of mass `m2` placed relative to it at
//! `x2` on the same line, pulled by its weight `m2 g i`. Only `x1 + x2` is determined:
//! `M = [[m2, m2], [m2, m2]]` (det 0), `f = [m2 g, m2 g]`. With a mass `m1` for A, Newton's law
//! for A (`m1 x1'' = 0`, nothing acts on it along the line) and B (`m2 (x1'' + x2'') = m2 g`),
//! projected on the partial velocities `(1, 1)` and `(0, 1)` of B and `(1, 0)` of A, gives
//! `M = [[m1 + m2, m2], [m2, m2]]` (det `m1 m2`), `f = [m2 g, m2 g]`.

mod common;
#[path = "common/n_link.rs"]
mod n_link;

use common::motus;
use common::temp_dir::TempDir;
use motus::expr::{Expr, Symbol};
use motus_model::{ModelError, derive_model, derive_model_mass_matrix, parse_model};

const SLIDER: &str = "tests/data/constraints_rank/redundant-slider.toml";
const DEPENDENT: &str = "tests/data/constraints_rank/dependent-constraints.toml";

fn read(path: &str) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The text under an error's span, and its hint.
fn under_and_hint(text: &str, e: &ModelError) -> (String, String) {
    let span = e.span().unwrap_or_else(|| panic!("no span: {e}"));
    (text[span.start..span.end].to_owned(), e.hint().unwrap_or_else(|| panic!("no hint: {e}")))
}

#[test]
fn a_redundant_coordinate_is_refused_at_its_particle_with_a_hint() {
    let text = read(SLIDER);
    let model = parse_model("redundant-slider.toml", &text).expect("reads");
    let e = derive_model_mass_matrix(&model).expect_err("M is singular: refused");
    let ModelError::Underdetermined { unknown, .. } = &e else { panic!("not Underdetermined: {e:?}") };
    assert_eq!(*unknown, Symbol::new("x2").derivative().derivative());
    let (under, hint) = under_and_hint(&text, &e);
    // B's coordinates (the particle that x2 moves), not A's
    assert!(under.contains("origin = \"A\"") && under.contains("\"x2\""), "points at {under}");
    assert!(hint.contains("redundant") && hint.contains("`x2`"), "{hint}");
    // the explicit solve refuses it too, for the same acceleration
    let explicit = derive_model(&model).expect_err("refused");
    assert!(
        matches!(explicit, ModelError::Underdetermined { unknown, .. } if unknown == Symbol::new("x2").derivative().derivative())
    );
}

#[test]
fn derive_and_simulate_exit_non_zero_on_the_redundant_slider_in_every_form() {
    for args in [
        &["derive", "--form", "mass-matrix", SLIDER][..],
        &["derive", "--form", "auto", SLIDER],
        &["derive", "--form", "explicit", SLIDER],
        &["simulate", SLIDER],
    ] {
        let (code, out, err) = motus(args);
        assert_ne!(code, 0, "{args:?} succeeded: {out}");
        assert!(err.contains("x2''") && err.contains("not determined"), "{args:?}: {err}");
        assert!(err.contains("redundant-slider.toml:"), "{args:?}: no file:line:column in {err}");
    }
}

#[test]
fn two_dependent_constraints_are_refused_at_the_second_in_both_forms() {
    let text = read(DEPENDENT);
    let model = parse_model("dependent-constraints.toml", &text).expect("reads");
    let again = text.find("again =").expect("the second constraint");
    for (form, e) in [
        ("mass-matrix", derive_model_mass_matrix(&model).expect_err("refused")),
        ("explicit", derive_model(&model).expect_err("refused")),
    ] {
        let (under, _) = under_and_hint(&text, &e);
        let span = e.span().expect("a span");
        assert!(span.start > again, "{form}: points at {under}, before constraint `again`");
        assert!(span.end < again + text[again..].find('\n').expect("a line"), "{form}: points at {under}");
    }
    for form in ["mass-matrix", "explicit"] {
        let (code, out, err) = motus(&["derive", "--form", form, DEPENDENT]);
        assert_ne!(code, 0, "{form} succeeded: {out}");
        assert!(err.contains("dependent-constraints.toml:14:"), "{form}: {err}");
    }
}

/// `e` at `values` (every symbol of `e` given).
fn eval(e: &Expr, values: &[(&str, f64)]) -> f64 {
    e.eval(&|s: Symbol| values.iter().find(|(n, _)| Symbol::new(n) == s).map(|(_, v)| *v))
        .unwrap_or_else(|err| panic!("{e}: {err:?}"))
}

#[test]
fn the_slider_with_a_mass_for_both_particles_derives_the_hand_equations() {
    let text = read(SLIDER)
        .replace("[parameters]\n", "[parameters]\nm1 = { value = 2.0, unit = \"kg\" }\n")
        .replacen("mass = \"0\"", "mass = \"m1\"", 1);
    let dir = TempDir::new("constraints_rank", "massive");
    let path = dir.write("slider.toml", &text);
    let model = parse_model(&path, &text).expect("reads");
    let form = derive_model_mass_matrix(&model).expect("regular: derives");
    assert_eq!(form.free_coordinates, vec![Symbol::new("x1"), Symbol::new("x2")]);
    let mut compared = 0;
    let mut rng = common::xorshift::XorShift::new(0x2545_f491_4f6c_dd1d_u64);
    let mut next = move || 0.5 + 1.5 * rng.unit();
    for _ in 0..10 {
        let (m1, m2, g, x1, x2, v1, v2) = (next(), next(), next(), next(), next(), next(), next());
        let values =
            [("m1", m1), ("m2", m2), ("g", g), ("x1", x1), ("x2", x2), ("x1'", v1), ("x2'", v2), ("t", 0.0)];
        let hand_m = [[m1 + m2, m2], [m2, m2]];
        for (i, row) in form.mass_matrix.iter().enumerate() {
            for (j, e) in row.iter().enumerate() {
                let got = eval(e, &values);
                assert!((got - hand_m[i][j]).abs() <= 1e-12 * hand_m[i][j].abs(), "M_{i}{j} = {e}: {got}");
            }
            let f = eval(&form.forcing[i], &values);
            assert!((f - m2 * g).abs() <= 1e-12 * m2 * g, "f_{i} = {}: {f}", form.forcing[i]);
            compared += 1;
        }
    }
    assert_eq!(compared, 20);
    let (code, out, err) = motus(&["derive", "--form", "mass-matrix", &path]);
    assert_eq!(code, 0, "{out}{err}");
}

/// The check refuses nothing regular: the bundled linked models and the n-link pendulum.
#[test]
fn the_linked_models_and_the_n_link_pendulum_still_derive() {
    for name in
        ["double-pendulum.toml", "triple-pendulum.toml", "pendulum-on-cart.toml", "two-blocks-rod.toml"]
    {
        let path = common::example(name);
        let model = parse_model(&path, &read(&path)).expect("reads");
        derive_model_mass_matrix(&model).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
    for n in 1..=6 {
        let model = parse_model("n-link.toml", &n_link::NLink::new(n).model()).expect("reads");
        let form = derive_model_mass_matrix(&model).unwrap_or_else(|e| panic!("n = {n}: {e}"));
        assert_eq!(form.mass_matrix.len(), n);
    }
}
