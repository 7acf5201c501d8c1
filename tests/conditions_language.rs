//! One condition language (issue 15, item 5): a model file's `[simulate] stop_when` /
//! `record_when` and the flags `--stop-when` / `--record-when` are read by the same reader
//! (motus-expr's `parse_condition`, the grammar of `if`'s first argument), so the same text
//! gives the same tree and the same verdict from either place; a bad condition in a file is
//! reported at its file, line and column; and a stop condition with `if(...)`, `step(...)` or
//! `min(...)` in a file stops at the closed-form time.

use motus_expr::ParseError;
use motus_expr::parse::{Ast, AstKind, Callee, comparison_sides, parse_condition};
use motus_expr::{Func, parse_ast};
use motus_model::{ConditionError, ModelError, parse_model};

mod common;
use common::motus;

const PUSH: &str = "tests/data/conditions/uniform-push.toml";

fn source() -> String {
    std::fs::read_to_string(PUSH).expect("the model")
}

/// The model with `key = "condition"` added to its `[simulate]` (its last table).
fn with_condition(key: &str, condition: &str) -> String {
    format!("{}{key} = \"{condition}\"\n", source())
}

/// A parsed condition's shape: `or(x<1, and(t>=2, x'>0))`, each side printed as the
/// expression it is (so `if(...)`, `step(...)` show as the expression printer writes them).
fn shape(c: &Ast) -> String {
    if let Some((lhs, rhs, below, inclusive)) = comparison_sides(c) {
        let op = match (below, inclusive) {
            (true, false) => "<",
            (true, true) => "<=",
            (false, false) => ">",
            (false, true) => ">=",
        };
        return format!("{}{op}{}", lhs.to_expr(), rhs.to_expr());
    }
    match &c.kind {
        AstKind::Call { func: Callee::Func(join @ (Func::And | Func::Or)), args } => {
            format!("{}({}, {})", join.name(), shape(&args[0]), shape(&args[1]))
        }
        other => panic!("not a condition: {other:?}"),
    }
}

/// What the file makes of `condition`: the condition's value and side, or the error's message.
fn from_file(condition: &str) -> Result<(String, bool), String> {
    match parse_model("push.toml", &with_condition("stop_when", condition)) {
        Ok(m) => Ok((m.stop_when[0].value.to_string(), m.stop_when[0].below)),
        Err(e) => Err(e.to_string()),
    }
}

/// What a flag's reader makes of it (`Model::condition`, the `--stop-when` reader).
fn from_flag(condition: &str) -> Result<(String, bool), String> {
    let m = parse_model("push.toml", &source()).expect("the model");
    m.condition(condition).map(|c| (c.value.to_string(), c.below)).map_err(|e| e.message())
}

/// Accepted: the same tree from the file and from the flag (the value and side of the
/// condition), the parse's shape as written here; and the binary's run stops at the same
/// place with the flag as with the file.
#[test]
fn file_and_flag_accept_the_same_conditions() {
    let accepted = [
        ("x > 6", "x>6"),
        ("x >= 6 and x' > 0", "and(x>=6, x'>0)"),
        ("x < -1 or x > 6 and t > 1", "or(x<-1, and(x>6, t>1))"),
        ("(x < -1 or x > 6) and t > 1", "and(or(x<-1, x>6), t>1)"),
        ("((x > 6))", "x>6"),
        ("if(x > 1, x', -x') > 20", "if(1 < x, x', -x')>20"),
        ("if(t < 1, -1, x - 6) > 0", "if(t < 1, -1, x - 6)>0"),
        ("step(t - 1)*(x - 6) > 0", "(x - 6)*step(t - 1)>0"),
        ("min(x - 6, t - 1.5) > 0", "min(x - 6, t - 3/2)>0"),
        ("max(x, 2*t) >= 6 or (t > 4 and x' < 0)", "or(max(x, 2*t)>=6, and(t>4, x'<0))"),
        ("x/m > F*t", "x/m>F*t"),
    ];
    for (text, want) in accepted {
        let parsed = parse_condition(text).unwrap_or_else(|e| panic!("{text}: {e:?}"));
        assert_eq!(shape(&parsed), want, "{text}");
        let file = from_file(text).unwrap_or_else(|e| panic!("{text} in a file: {e}"));
        let flag = from_flag(text).unwrap_or_else(|e| panic!("{text} by the flag: {e}"));
        assert_eq!(file, flag, "{text}");
        // the value is the condition's: the parse of `if(condition, -1, 1)` at random points
        // of (t, x, x') is -1 exactly where `value` is below zero (resp. above for `>`)
        let (value, below) = &file;
        let chooser = parse_ast(&format!("if({text}, -1, 1)")).expect("if").to_expr();
        let value = motus_expr::parse(value).expect("the printed value reads back");
        let mut compared = 0;
        let mut seed = 20261221u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 20.0 - 10.0
        };
        for _ in 0..200 {
            let point = [("t", next()), ("x", next()), ("x'", next()), ("m", 1.0), ("F", 2.0)];
            let at = |e: &motus_expr::Expr| {
                e.eval(&|s: motus_expr::Symbol| point.iter().find(|(n, _)| *n == s.to_string()).map(|p| p.1))
            };
            let (Ok(g), Ok(choice)) = (at(&value), at(&chooser)) else { continue };
            if g.abs() < 1e-9 {
                continue;
            }
            let holds = if *below { g < 0.0 } else { g > 0.0 };
            assert_eq!(holds, choice < 0.0, "{text} at {point:?}: value {g}, if gives {choice}");
            compared += 1;
        }
        // on the boundary (value 0) nothing is compared: `step(t - 1)*(x - 6)` is 0 for t < 1,
        // about half the points
        assert!(compared >= 80, "{text}: only {compared} of 200 points compared");
    }
    // the binary: the flag's run is the file's (same stop, same rows)
    let dir = common::temp_dir::TempDir::new("conditions", "same-run");
    let file_model = dir.path("with.toml");
    for (text, _) in accepted.iter().take(4) {
        std::fs::write(&file_model, with_condition("stop_when", text)).expect("write");
        let (code_file, out_file, err_file) = motus(&["simulate", &file_model]);
        let (code_flag, out_flag, err_flag) = motus(&["simulate", PUSH, "--stop-when", text]);
        assert_eq!((code_file, &out_file, &err_file), (code_flag, &out_flag, &err_flag), "{text}");
        assert_eq!(code_file, 0, "{text}: {err_file}");
    }
}

/// Refused: both refuse, with the same errors at the same places of the text (the file's
/// moved into the file by the string's offset there).
#[test]
fn file_and_flag_refuse_the_same_conditions() {
    let refused = [
        "x >",
        "x > 6 and",
        "or x > 6",
        "x = 1",
        "x",
        "xx > 1",
        "x > 6 and xx' < 0",
        "x > 1 > 0",
        "sin(x > 1) > 0",
        "(x > 1 or x' > 0",
        "x > 1)",
        "x/(m - m) > 1",
        "if(x, 1, 2) > 0",
        "",
        "x > 1 and and x > 2",
    ];
    let m = parse_model("push.toml", &source()).expect("the model");
    for text in refused {
        let src = with_condition("stop_when", text);
        let offset = src.rfind(&format!("\"{text}\"")).expect("the string") + 1;
        let file = parse_model("push.toml", &src).expect_err(text);
        let flag = m.condition(text).expect_err(text);
        match (&file, &flag) {
            (ModelError::Parse { errors, .. }, ConditionError::Parse(flag_errors)) => {
                let moved: Vec<ParseError> = flag_errors.iter().map(|e| e.clone().shifted(offset)).collect();
                assert_eq!(errors, &moved, "{text}");
            }
            (
                ModelError::UnknownSymbol { name, span, hint, .. },
                ConditionError::UnknownName { name: n, span: s, hint: h },
            ) => {
                assert_eq!((name, *span, hint), (n, s.shifted(offset), h), "{text}");
            }
            _ => panic!("{text}: the file says {file:?}, the flag {flag:?}"),
        }
    }
    // the binary's flag says the same
    let (code, _, err) = motus(&["simulate", PUSH, "--stop-when", "x > 6 and"]);
    assert_eq!(code, 1);
    assert_eq!(
        err,
        "error: --stop-when \"x > 6 and\": expected a comparison on each side of `and`, found none after it (at `and`), e.g. --stop-when \"y < 0\"\n"
    );
}

/// A bad condition in a file: its report names the file, line and column of the offending
/// token inside the string.
fn located(key: &str, condition: &str) -> String {
    let src = with_condition(key, condition);
    let e: ModelError = parse_model("push.toml", &src).expect_err(condition);
    e.report()
}

#[test]
fn bad_conditions_in_a_file_are_located() {
    insta::assert_snapshot!("unknown_name", located("stop_when", "x > 6 and xx' < 0"));
    insta::assert_snapshot!("missing_right_side", located("stop_when", "x >"));
    insta::assert_snapshot!("and_without_right_side", located("stop_when", "x > 6 and"));
    insta::assert_snapshot!("equals_sign", located("stop_when", "x = 1"));
    insta::assert_snapshot!("record_when_unknown", located("record_when", "if(x > 1, y, -y) < 0"));
}

/// `stop_when` with `if(...)`, `step(...)`, `min(...)` in the file stops where the closed
/// form x(t) = t + t^2 reaches 6: t = (-1 + sqrt(1 + 4*6))/2 = 2 (the condition is false
/// before t = 1 by its first branch, and the switch at t = 1 is no crossing).
#[test]
fn switched_stop_condition_in_a_file_stops_at_the_closed_form_time() {
    let t_stop = (-1.0 + (1.0f64 + 24.0).sqrt()) / 2.0;
    for text in ["if(t < 1, -1, x - 6) > 0", "step(t - 1)*(x - 6) > 0", "min(x - 6, t - 1.5) > 0"] {
        let model = motus::Model::from_toml(&with_condition("stop_when", text)).expect(text);
        let run = model.simulate(&motus::Settings::default()).unwrap_or_else(|e| panic!("{text}: {e}"));
        let stop = run.stop.as_ref().unwrap_or_else(|| panic!("{text}: no stop"));
        assert_eq!(stop.condition, text);
        assert!((stop.t - t_stop).abs() < 1e-9, "{text}: stopped at {} vs 2", stop.t);
        let x = run.column("x").expect("x");
        assert!((x[x.len() - 1] - 6.0).abs() < 1e-9, "{text}: x = {}", x[x.len() - 1]);
    }
}
