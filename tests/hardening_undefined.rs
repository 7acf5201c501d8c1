//! Undefined stays undefined through `motus simplify` (issue 11, item 1): every input without a
//! value is an error with the expression, its place and a hint, and a non-zero exit; never a
//! result such as `1`, `0`, `0^(-1)` or `undefined`. Ordinary inputs are unchanged.

mod common;
use common::{example, motus};

/// `motus simplify ARGS…` fails with a diagnostic and prints nothing on stdout.
fn refused(args: &[&str]) -> String {
    let (code, out, err) = motus(&[&["simplify"], args].concat());
    assert_eq!(code, 1, "{args:?}: exit code; stdout {out:?}, stderr {err}");
    assert_eq!(out, "", "{args:?}: nothing is printed as a result");
    // (a division by a constant zero is found by `check_divisors`, reported by ariadne as
    // `Error: …`; an undefined value under the assumptions by the simplify command, `error: …`)
    assert!(err.to_lowercase().starts_with("error: "), "{args:?}: {err}");
    assert!(err.contains("hint") || err.contains("Help"), "{args:?}: a hint: {err}");
    err
}

#[test]
fn the_issues_undefined_inputs_are_errors() {
    for (args, expression, part) in [
        (&["acos(1)/acos(1)"][..], "acos(1)", "acos(1)"),
        (&["log(0) - log(0)"][..], "log(0) - log(0)", "log(0)"),
        (
            &["(sqrt(x^2) - x)/(sqrt(x^2) - x)", "--assume-positive", "x"][..],
            "(sqrt(x^2) - x)/(sqrt(x^2) - x)",
            "sqrt(x^2) - x",
        ),
        (&["1/(sqrt(x^2) - x)", "--assume-positive", "x"][..], "1/(sqrt(x^2) - x)", "sqrt(x^2) - x"),
        (&["0/0"][..], "0/0", "0"),
    ] {
        let err = refused(args);
        assert!(err.contains(expression), "{args:?}: names the expression: {err}");
        assert!(err.contains(part), "{args:?}: names the undefined part: {err}");
        assert!(err.contains("<argument>:1:"), "{args:?}: the place: {err}");
    }
}

#[test]
fn undefined_reports_name_the_innermost_part_and_the_assumptions() {
    let err = refused(&["1/(sqrt(x^2) - x)", "--assume-positive", "x"]);
    // refused by the divisor check under the assumptions, at the divisor
    assert!(err.contains("division by zero: `sqrt(x^2) - x` is identically 0"), "{err}");
    assert!(err.contains("<argument>:1:4"), "{err}");
    let err = refused(&["y + log(0)"]);
    assert!(err.contains("undefined: `log` of `0`"), "{err}");
    assert!(err.contains("<argument>:1:9"), "the column of log's argument: {err}");
    // a function outside its domain is named as written, at its column
    let err = refused(&["x + tan(pi/2)"]);
    assert!(err.contains("undefined: `tan(pi/2)` has no value"), "{err}");
    assert!(err.contains("<argument>:1:5"), "{err}");
    let err = refused(&["asin(2)*x"]);
    assert!(err.contains("undefined: `asin(2)` has no value"), "{err}");
    // a printed undefined value is read back as undefined, and refused
    refused(&["undefined"]);
    refused(&["atan2(0, 0)"]);
}

#[test]
fn undefined_lines_of_a_file_fail_alone() {
    // (a directory of this process: tempfile is not a dependency of the binary's tests)
    let dir = std::env::temp_dir().join(format!("motus-hardening-undefined-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temporary directory");
    let path = dir.join("inputs.txt");
    std::fs::write(&path, "x/x\nlog(0) - log(0)\nsin(x)^2 + cos(x)^2\n").expect("written");
    let path = path.to_str().expect("utf-8 path");
    let (code, out, err) = motus(&["simplify", "--file", path]);
    assert_eq!(code, 1, "{err}");
    assert_eq!(out, "1\n1\n", "the defined lines are simplified");
    assert!(err.contains("inputs.txt:2:5"), "line and column of the undefined part: {err}");
    assert!(!err.contains("inputs.txt:1:") && !err.contains("inputs.txt:3:"), "{err}");
    std::fs::remove_dir_all(&dir).expect("removed");
}

#[test]
fn ordinary_inputs_are_unchanged() {
    let (code, out, err) = motus(&["simplify", "x/x"]);
    assert_eq!((code, out.as_str(), err.as_str()), (0, "1\n", ""), "removable singularities still cancel");
    let (code, out, err) = motus(&["simplify", "(sqrt(x^2) - x)/(sqrt(x^2) - x)"]);
    assert_eq!(
        (code, out.as_str(), err.as_str()),
        (0, "1\n", ""),
        "abs(x) - x is not identically 0 for real x"
    );
    let (code, out, _) = motus(&["simplify", "sqrt(x^2) - x", "--assume-positive", "x"]);
    assert_eq!((code, out.as_str()), (0, "0\n"));
    let (code, out, _) = motus(&["simplify", "acos(1) + asin(1)"]);
    assert_eq!((code, out.as_str()), (0, "pi/2\n"));
    // the chapter identities file: every line simplified, no error (its content is checked
    // against the chapter in tests/cli.rs)
    let (code, out, err) =
        motus(&["simplify", "--assume-positive", "p", "--file", &example("chapter6-identities.txt")]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert_eq!(out.lines().count(), 12);
    assert!(!out.contains("undefined"), "{out}");
}
