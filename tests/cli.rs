//! The `motus` command line, driven in-process through `motus::cli::run`.

use motus::expr::{Assumptions, Symbol, parse};

mod common;
use common::{example, motus};

/// The chapter's identities: each result equals the chapter's form exactly (normal forms), and
/// the whole output is snapshotted for review.
#[test]
fn simplify_chapter_identities() {
    let file = example("chapter6-identities.txt");
    let (code, out, err) = motus(&["simplify", "--assume-positive", "p", "--file", &file]);
    assert_eq!((code, err.as_str()), (0, ""));
    let chapter = [
        "r'' - r*phi'^2",                                                         // (6.4) e_r
        "r*phi'' + 2*r'*phi'",                                                    // (6.4) e_phi
        "r'' - r*theta'^2 - r*phi'^2*sin(theta)^2",                               // (6.5) e_r
        "r*theta'' + 2*r'*theta' - r*phi'^2*sin(theta)*cos(theta)",               // (6.5) e_theta
        "r*phi''*sin(theta) + 2*r'*phi'*sin(theta) + 2*r*phi'*theta'*cos(theta)", // (6.5) e_phi
        "r*phi'' + 2*r'*phi'",                                                    // (6.4) as printed
        "1",
        "1",
        "sin(2*x)",
        "p*sqrt(1 - zeta^2)", // (6.86e)
        "-g*sin(phi)/l",      // (6.67b)
        "r'^2 + r^2*phi'^2",
    ];
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), chapter.len(), "{out}");
    let positive = Assumptions::positive([Symbol::new("p")]);
    for (got, want) in lines.iter().zip(chapter) {
        let (g, w) = (parse(got).expect("output re-parses"), parse(want).expect("chapter form"));
        assert!(g.equivalent(&w, &positive), "{got} is not {want}");
    }
    insta::assert_snapshot!(out);
}

#[test]
fn simplify_latex_and_assumptions() {
    let (code, out, _) = motus(&["simplify", "-g*sin(phi)/l", "--latex"]);
    assert_eq!(code, 0);
    assert_eq!(out.trim(), r"-\frac{g}{l}\sin\phi");
    let (_, out, _) = motus(&["simplify", "sqrt(l^2)"]);
    assert_eq!(out.trim(), "abs(l)");
    let (_, out, _) = motus(&["simplify", "sqrt(l^2)", "--assume-positive", "l"]);
    assert_eq!(out.trim(), "l");
}

#[test]
fn bad_expression_gets_a_diagnostic() {
    let (code, out, err) = motus(&["simplify", "sinn(x) + 1"]);
    assert_eq!(code, 1);
    assert_eq!(out, "");
    assert!(err.contains("<argument>"), "{err}");
    assert!(err.contains("sin"), "hint names the function: {err}");
    insta::assert_snapshot!(err);
}

#[test]
fn bad_line_in_a_file_names_file_line_and_column() {
    let dir = std::env::temp_dir().join(format!("motus-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.txt");
    std::fs::write(&path, "x + x\n# a comment\n(a + b\n").unwrap();
    let (code, out, err) = motus(&["simplify", "--file", path.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert_eq!(out, "2*x\n");
    assert!(err.contains("bad.txt:3:1"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn usage_errors_exit_2() {
    let (code, _, err) = motus(&["simplify"]);
    assert_eq!(code, 2);
    assert!(err.contains("nothing to simplify"));
    let (code, _, _) = motus(&["frobnicate"]);
    assert_eq!(code, 2);
    let (code, _, err) = motus(&["simplify", "x", "--assume-positive", "2x"]);
    assert_eq!(code, 1);
    assert!(err.contains("not a symbol name"));
}

#[test]
fn division_by_zero_is_refused_not_folded() {
    // `0/0` is not 0, `1/(1/0)` is not 0: each is an error at the divisor
    for (input, divisor_at) in [("0/0", "1:3"), ("x/(sin(x)^2 + cos(x)^2 - 1)", "1:4"), ("1/(1/0)", "1:6")] {
        let (code, out, err) = motus(&["simplify", input]);
        assert_eq!((code, out.as_str()), (1, ""), "{input}");
        assert!(err.contains("division by zero"), "{input}: {err}");
        assert!(err.contains(&format!("<argument>:{divisor_at}")), "{input}: {err}");
    }
    let (code, out, _) = motus(&["simplify", "1/x", "(x - x)^2", "0^2/x"]);
    assert_eq!((code, out.as_str()), (0, "1/x\n0\n0\n"));
}
