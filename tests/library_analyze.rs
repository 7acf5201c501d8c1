//! `Model::analyze` and `motus analyze` agree on a model they do not analyse: a model with
//! `[constraints]` is a normal answer in both (exit status 0, `Analyzed::Refused`), with the
//! same text and the same JSON document; a failing analysis (a switched force) is an error in
//! both.

mod common;

use motus::{Analyzed, Model};

fn example(name: &str) -> String {
    format!("{}/examples/{name}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn a_model_with_constraints_is_refused_alike_by_the_library_and_the_command_line() {
    let path = example("bead-hoop-implicit.toml");
    let answer = Model::load(&path).unwrap().analyze().expect("a refusal is an answer, not an error");
    let Analyzed::Refused(why) = &answer else { panic!("bead-hoop-implicit was analysed: {answer:?}") };
    assert!(why.contains("[constraints]"), "{why}");
    assert!(answer.analysis().is_none());

    let (code, text, err) = common::motus(&["analyze", &path]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert_eq!(text, answer.to_text());
    assert_eq!(text, format!("equilibria: not analysed: {why}\n"));

    let (code, json, err) = common::motus(&["analyze", "--format", "json", &path]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert_eq!(json, format!("{}\n", serde_json::to_string_pretty(&answer).unwrap()));
    let doc: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(doc["notes"][0], format!("not analysed: {why}"));
    assert_eq!(doc["equilibria"], serde_json::json!([]));
}

#[test]
fn an_analysed_model_gives_the_command_lines_json() {
    let path = example("damped-oscillator.toml");
    let answer = Model::load(&path).unwrap().analyze().unwrap();
    assert!(answer.refusal().is_none());
    let (code, json, _) = common::motus(&["analyze", "--format", "json", &path]);
    assert_eq!(code, 0);
    assert_eq!(json, format!("{}\n", serde_json::to_string_pretty(&answer).unwrap()));
    let (_, text, _) = common::motus(&["analyze", &path]);
    assert_eq!(text, answer.to_text());
}
