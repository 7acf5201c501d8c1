//! Mistakes in `[frames]` (issue 18): a `parent` that names no frame (the close name
//! suggested), parents that make a cycle, two frames with one name, a force on the axes of a
//! frame the model lacks, `[frame]` and `[frames]` together, a particle measured in a frame
//! that does not exist, a frame within another whose axis moves or whose rate or origin's
//! motion is no polynomial in t, and a first frame whose origin's velocity varies. Each is a diagnostic with the file, the place and a hint, and
//! `motus derive` exits non-zero.

use motus_model::{ModelError, parse_model};

mod common;
use common::motus;
use common::temp_dir::TempDir;

/// A particle in frame `inner` of the frames `frames`, with forces `forces`.
fn model(frames: &str, inner: &str, forces: &str) -> String {
    format!(
        "[parameters]\nm = 1.0\ng = 9.81\nOmega = 0.1\nomega = 1.0\n\n\
         [coordinates]\nsystem = \"cartesian\"\nframe = \"{inner}\"\n\n{frames}\n\
         [forces]\n{forces}\n"
    )
}

const EARTH: &str = "[frames.earth]\nangular_velocity = \"Omega*k\"\nfictitious = [\"coriolis\"]\n";
const WEIGHT: &str = "weight = \"-m*g*k_earth\"";

fn centrifuge(parent: &str) -> String {
    format!("{EARTH}\n[frames.centrifuge]\nparent = \"{parent}\"\nangular_velocity = \"omega*k\"\n")
}

/// The error of `text`, the text under its span and its hint.
fn error_of(text: &str) -> (ModelError, String, String) {
    let e = parse_model("frames.toml", text).expect_err("an error");
    let span = e.span().expect("a span");
    let under = text[span.start..span.end].to_owned();
    let hint = e.hint().unwrap_or_default();
    (e, under, hint)
}

/// `motus derive` of `text` fails with a report naming the file and `message`.
fn cli_fails(test: &str, text: &str, message: &str) {
    let dir = TempDir::new("frames", test);
    let path = dir.write("frames.toml", text);
    let (code, out, err) = motus(&["derive", &path]);
    assert_ne!(code, 0, "{out}");
    assert!(err.contains(message), "{err}");
    assert!(err.contains("frames.toml:"), "no file:line:column in {err}");
}

#[test]
fn the_well_formed_chain_derives() {
    let text = model(&centrifuge("earth"), "centrifuge", WEIGHT);
    let m = parse_model("frames.toml", &text).expect("reads");
    motus_model::derive_model(&m).expect("derives");
}

#[test]
fn a_parent_that_names_no_frame_suggests_the_close_name() {
    let text = model(&centrifuge("eart"), "centrifuge", WEIGHT);
    let (e, under, hint) = error_of(&text);
    assert!(e.to_string().contains("no frame `eart` for the parent of [frames.centrifuge]"), "{e}");
    assert_eq!(under, "\"eart\"");
    assert!(hint.contains("did you mean `earth`?") && hint.contains("earth, centrifuge"), "{hint}");
    cli_fails("unknown_parent", &text, "no frame `eart`");
}

#[test]
fn parents_that_make_a_cycle_are_named() {
    let frames = "[frames.a]\nparent = \"b\"\nangular_velocity = \"omega*k\"\n\n\
                  [frames.b]\nparent = \"a\"\nangular_velocity = \"Omega*k\"\n";
    let text = model(frames, "a", "weight = \"-m*g*k\"");
    let (e, under, hint) = error_of(&text);
    assert!(e.to_string().contains("the frames' parents make a cycle: a -> b -> a"), "{e}");
    assert_eq!(under, "\"b\"");
    assert!(hint.contains("no `parent`"), "{hint}");
    cli_fails("cycle", &text, "make a cycle");
    // a frame that is its own parent
    let own = model("[frames.a]\nparent = \"a\"\n", "a", "weight = \"-m*g*k\"");
    let (e, _, _) = error_of(&own);
    assert!(e.to_string().contains("a -> a"), "{e}");
}

#[test]
fn two_frames_with_one_name_are_refused() {
    let frames = format!("{EARTH}\n[frames.earth]\nangular_velocity = \"omega*k\"\n");
    let text = model(&frames, "earth", WEIGHT);
    let (e, under, hint) = error_of(&text);
    assert!(matches!(e, ModelError::Toml { .. }), "{e:?}");
    assert!(e.to_string().contains("duplicate"), "{e}");
    assert!(under.contains("earth"), "{under}");
    assert!(hint.contains("two frames need two names"), "{hint}");
    cli_fails("duplicate", &text, "duplicate");
    // a frame named as a particle's basis vector would be: `i_P` is the one particle's `i`
    let clash = model("[frames.P]\nangular_velocity = \"omega*k\"\n", "P", "weight = \"-m*g*k\"");
    let (e, under, hint) = error_of(&clash);
    assert!(matches!(e, ModelError::DuplicateName { .. }), "{e:?}");
    assert_eq!(under, "P");
    assert!(hint.contains("choose another name"), "{hint}");
}

#[test]
fn a_force_on_a_frame_the_model_lacks_is_refused() {
    let text = model(&centrifuge("earth"), "centrifuge", "weight = \"-m*g*k_mars\"");
    let (e, under, hint) = error_of(&text);
    assert!(matches!(e, ModelError::UnknownSymbol { .. }), "{e:?}");
    assert_eq!(under, "k_mars");
    assert!(hint.contains("no frame `mars`") && hint.contains("centrifuge, earth"), "{hint}");
    cli_fails("force_frame", &text, "k_mars");
    // and without [frames]
    let plain = "[parameters]\nm = 1.0\ng = 9.81\n[coordinates]\nsystem = \"cartesian\"\n[forces]\nweight = \"-m*g*k_earth\"\n";
    let (_, under, hint) = error_of(plain);
    assert_eq!(under, "k_earth");
    assert!(hint.contains("no [frames]"), "{hint}");
}

#[test]
fn frame_and_frames_together_are_refused() {
    let text = model(&format!("[frame]\nangular_velocity = \"Omega*k\"\n\n{EARTH}"), "earth", WEIGHT);
    let (e, _, _) = error_of(&text);
    assert!(matches!(e, ModelError::Conflict { .. }), "{e:?}");
}

#[test]
fn a_particle_in_a_frame_that_does_not_exist_is_refused() {
    let text = model(&centrifuge("earth"), "centrifug", WEIGHT);
    let (e, under, hint) = error_of(&text);
    assert!(e.to_string().contains("no frame `centrifug` in [frames]"), "{e}");
    assert_eq!(under, "\"centrifug\"");
    assert!(hint.contains("did you mean `centrifuge`?"), "{hint}");
    // a frame named without [frames]
    let alone = "[parameters]\nm = 1.0\n[coordinates]\nsystem = \"cartesian\"\nframe = \"earth\"\n[forces]\nf = \"m*k\"\n";
    let (e, under, hint) = error_of(alone);
    assert!(e.to_string().contains("no [frames]"), "{e}");
    assert_eq!(under, "\"earth\"");
    assert!(hint.contains("[frames.earth]"), "{hint}");
}

#[test]
fn a_frame_within_another_keeps_its_axis_and_moves_by_polynomials_in_t() {
    // a rate that is no polynomial in t, and an axis that moves: no closed-form orientation
    for (rate, what) in [("omega*sin(t)*k", "sine"), ("omega*(t*i + k)", "moving axis")] {
        let varying = format!("{EARTH}\n[frames.c]\nparent = \"earth\"\nangular_velocity = \"{rate}\"\n");
        let (e, under, hint) = error_of(&model(&varying, "c", WEIGHT));
        assert!(e.to_string().contains("turns its direction or its rate is not a polynomial"), "{what}: {e}");
        assert_eq!(under, format!("\"{rate}\""), "{what}");
        assert!(hint.contains("one axis of its own"), "{what}: {hint}");
    }
    let accelerating =
        format!("{EARTH}\n[frames.c]\nparent = \"earth\"\norigin_acceleration = \"g*cos(t)*i\"\n");
    let (e, under, hint) = error_of(&model(&accelerating, "c", WEIGHT));
    assert!(e.to_string().contains("`origin_acceleration` of [frames.c] is not a polynomial"), "{e}");
    assert_eq!(under, "\"g*cos(t)*i\"");
    assert!(hint.contains("parent's i, j, k"), "{hint}");
    // the first frame's origin velocity is constant
    let root = "[frames.earth]\nangular_velocity = \"Omega*k\"\norigin_velocity = \"g*t*i\"\n";
    let (e, under, hint) = error_of(&model(root, "earth", WEIGHT));
    assert!(e.to_string().contains("depends on `t`"), "{e}");
    assert_eq!(under, "\"g*t*i\"");
    assert!(hint.contains("origin_acceleration"), "{hint}");
    let unknown_key = format!("{EARTH}\n[frames.c]\nparent = \"earth\"\nspin = \"omega*k\"\n");
    let (e, under, _) = error_of(&model(&unknown_key, "c", WEIGHT));
    assert!(matches!(e, ModelError::UnknownKey { .. }), "{e:?}");
    assert_eq!(under, "spin");
}
