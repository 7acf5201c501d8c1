//! Exported C and Rust over symbols with hostile names (a `Symbol` can be made from any
//! string): the names reach only comments, escaped, so the code is the code of the same tape
//! over plain names, and compiled and run it executes nothing of the names (no marker file)
//! and computes what the interpreter computes.

use std::path::{Path, PathBuf};
use std::process::Command;

use motus_compile::{Inputs, Tape};
use motus_expr::{Expr, Symbol};

/// Time, two states, one parameter: names that end a C block comment and inject a
/// constructor, inject a Rust constructor after a newline, end in a backslash (a C line
/// continuation), and carry terminal escapes, U+2028 and a bidirectional override.
const HOSTILE: [&str; 4] = [
    "t\u{1b}[2J\u{2028}\u{202e}",
    "x */\n#include <stdlib.h>\n__attribute__((constructor)) static void pwn(void) { system(\"touch PWNED_c\"); }\n/* ??/",
    "y\n#[used] #[link_section = \".init_array\"] static PWN: extern \"C\" fn() = { extern \"C\" fn pwn() { let _ = std::process::Command::new(\"touch\").arg(\"PWNED_rust\").status(); } pwn };\n//",
    "a\\",
];
const PLAIN: [&str; 4] = ["t", "x", "y", "a"];

/// `x*a + sin(y) - t`, `y'`, `x'/a` over the names given.
fn tape(names: [&str; 4]) -> Tape {
    let [t, x, y, a] = names.map(Symbol::new);
    let (xd, yd) = (Symbol::with_order(names[1], 1), Symbol::with_order(names[2], 1));
    let inputs = Inputs::new(t, vec![x, xd, y, yd], vec![a]);
    let s = Expr::sym;
    let outputs = [
        Expr::add(vec![
            Expr::mul(vec![s(x), s(a)]),
            Expr::call(motus_expr::Func::Sin, vec![s(y)]),
            Expr::neg(s(t)),
        ]),
        s(yd),
        Expr::mul(vec![s(xd), Expr::pow(s(a), Expr::int(-1))]),
    ];
    Tape::compile(&outputs, &inputs).expect("compiles")
}

/// The source without its comments (`//` to the end of the line, `/* … */` within one line),
/// checking that each comment stays on its line and is closed once, at the end.
fn code_only(src: &str) -> String {
    let mut out = String::new();
    for line in src.lines() {
        let code = match (line.find("/*"), line.find("//")) {
            (Some(i), _) => {
                let comment = &line[i + 2..];
                assert!(comment.ends_with("*/") && comment.matches("*/").count() == 1, "{line}");
                assert!(!comment.contains("/*"), "{line}");
                &line[..i]
            }
            (None, Some(i)) => &line[..i],
            (None, None) => line,
        };
        for c in line.chars() {
            assert!(!c.is_control() && !('\u{2028}'..='\u{202e}').contains(&c), "{c:?} in {line}");
        }
        assert!(!line.ends_with('\\') && !line.contains("??"), "{line}");
        out.push_str(code);
        out.push('\n');
    }
    out
}

fn scratch_dir(tag: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("export-escape-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch directory");
    dir
}

fn markers(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .expect("read dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("PWNED"))
        .collect()
}

const POINT: (f64, [f64; 4], [f64; 1]) = (0.7, [0.3, -1.1, 2.2, 0.4], [1.9]);

fn check_against_interpreter(tape: &Tape, stdout: &[u8]) {
    let (t, y, p) = POINT;
    let mut want = vec![0.0; 3];
    tape.eval(t, &y, &p, &mut want);
    let got: Vec<f64> = String::from_utf8(stdout.to_vec())
        .expect("utf-8")
        .split_whitespace()
        .map(|v| v.parse().expect("a number"))
        .collect();
    assert_eq!(got.len(), 3, "{got:?}");
    for (g, w) in got.iter().zip(&want) {
        // the C library's sin may differ from Rust's in the last bit
        assert!((g - w).abs() <= 1e-14 * w.abs().max(1.0), "{got:?} vs {want:?}");
    }
}

fn run_in(dir: &Path, exe: &Path) -> Vec<u8> {
    let out = Command::new(exe).current_dir(dir).output().expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    out.stdout
}

#[test]
fn c_over_hostile_names_is_the_plain_code_and_runs_nothing() {
    let hostile = tape(HOSTILE);
    let src = hostile.to_c("rhs").unwrap();
    assert_eq!(code_only(&src), code_only(&tape(PLAIN).to_c("rhs").unwrap()));
    assert!(src.contains(r"x *\/\u000a#include <stdlib.h>\u000a__attribute__"), "{src}");
    let dir = scratch_dir("c");
    let (t, y, p) = POINT;
    let main = format!(
        "{src}\n#include <stdio.h>\nint main(void) {{\n  double y[4] = {{{}}}, p[1] = {{{:?}}}, out[3];\n  rhs({t:?}, y, p, out);\n  printf(\"%.17g %.17g %.17g\\n\", out[0], out[1], out[2]);\n  return 0;\n}}\n",
        y.map(|v| format!("{v:?}")).join(", "),
        p[0]
    );
    std::fs::write(dir.join("main.c"), main).unwrap();
    let out = Command::new("cc")
        .args(["-std=c99", "-Wall", "-Werror", "-o"])
        .arg(dir.join("main"))
        .arg(dir.join("main.c"))
        .arg("-lm")
        .output()
        .expect("cc must be installed: this test compiles the exported C");
    assert!(out.status.success(), "cc: {}", String::from_utf8_lossy(&out.stderr));
    check_against_interpreter(&hostile, &run_in(&dir, &dir.join("main")));
    assert_eq!(markers(&dir), Vec::<String>::new(), "nothing from the names ran");
}

#[test]
fn rust_over_hostile_names_is_the_plain_code_and_runs_nothing() {
    let hostile = tape(HOSTILE);
    let src = hostile.to_rust("rhs").unwrap();
    assert_eq!(code_only(&src), code_only(&tape(PLAIN).to_rust("rhs").unwrap()));
    let dir = scratch_dir("rust");
    let (t, y, p) = POINT;
    let main = format!(
        "{src}\nfn main() {{\n    let mut out = [0.0; 3];\n    rhs({t:?}, &[{}], &[{:?}], &mut out);\n    println!(\"{{:?}} {{:?}} {{:?}}\", out[0], out[1], out[2]);\n}}\n",
        y.map(|v| format!("{v:?}")).join(", "),
        p[0]
    );
    std::fs::write(dir.join("main.rs"), main).unwrap();
    let out = Command::new("rustc")
        .args(["--edition", "2021", "-o"])
        .arg(dir.join("main"))
        .arg(dir.join("main.rs"))
        .output()
        .expect("rustc must be installed: this test compiles the exported Rust");
    assert!(out.status.success(), "rustc: {}", String::from_utf8_lossy(&out.stderr));
    check_against_interpreter(&hostile, &run_in(&dir, &dir.join("main")));
    assert_eq!(markers(&dir), Vec::<String>::new(), "nothing from the names ran");
}
