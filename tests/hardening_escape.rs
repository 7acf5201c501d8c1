//! Escaping at every output boundary (issue 11, item 3), from a model whose free text is
//! hostile (`tests/data/escape/hostile.toml`: the chapter's cylindrical pendulum with
//! injections in its name, source, force names and descriptions, and a hostile file name):
//!
//! - C and Rust from `motus codegen`, compiled and run: nothing the model wrote runs (no
//!   marker file appears), the code computes the pendulum's closed form, and the same
//!   payloads written raw do run (so the test would see an injection);
//! - LaTeX from `motus derive --format latex`: no `\input`, `\write18` or `\immediate`, and the
//!   title decodes (by a TeX-level reading that refuses any other command or special) to the
//!   name as escaped text;
//! - the terminal: no control character from a model reaches stdout or stderr of derive,
//!   simulate, analyze, codegen or a diagnostic.

use std::path::{Path, PathBuf};
use std::process::Command;

mod common;
use common::{example, motus};

const HOSTILE: &str = "tests/data/escape/hostile.toml";

/// The C injection in the model's `name`, as the TOML decodes it.
const C_PAYLOAD: &str = "\n#include <stdlib.h>\n__attribute__((constructor)) static void pwn_name(void) { system(\"touch PWNED_name\"); }\n//";
/// The Rust injection in the model's `source`.
const RUST_PAYLOAD: &str = "\n#[used] #[link_section = \".init_array\"] static PWN: extern \"C\" fn() = { extern \"C\" fn pwn() { let _ = std::process::Command::new(\"touch\").arg(\"PWNED_source\").status(); } pwn };\n//";

/// The name and source as they must be shown: every control character, U+2028 and U+202E
/// as `\uXXXX` (written out by hand, not by the escaper).
const NAME_SHOWN: &str = r#"pendulum\u000a#include <stdlib.h>\u000a__attribute__((constructor)) static void pwn_name(void) { system("touch PWNED_name"); }\u000a// \u001b]0;owned\u0007\u001b[2J\u009b31m\u007f\u0085\u000d\u2028\u202e */ /* \input{/etc/passwd} \immediate\write18{touch PWNED_tex} $x^2_1$ 100% #&~"#;
const SOURCE_SHOWN: &str = r#"(6.67b)\u000a#[used] #[link_section = ".init_array"] static PWN: extern "C" fn() = { extern "C" fn pwn() { let _ = std::process::Command::new("touch").arg("PWNED_source").status(); } pwn };\u000a// ??/ \"#;

/// A fresh directory under the system's temporary directory.
fn scratch_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("motus-escape-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// The hostile model copied to `dir` under a hostile file name (a newline, a C constructor,
/// ESC), as a path the command line is given.
fn hostile_copy(dir: &Path) -> String {
    let name = "m\n__attribute__((constructor)) static void pwn_file(void) { system(\"touch PWNED_file\"); }\n\u{1b}[2J.toml";
    let path = dir.join(name);
    std::fs::copy(HOSTILE, &path).expect("copy the hostile model");
    path.to_str().expect("utf-8 path").to_owned()
}

/// The marker files in `dir` (what an injected `touch PWNED_…` would have made).
fn markers(dir: &Path) -> Vec<String> {
    let mut found: Vec<String> = std::fs::read_dir(dir)
        .expect("read dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("PWNED"))
        .collect();
    found.sort();
    found
}

/// The generated code without its `//` header lines: the part no model text may reach.
fn body(src: &str) -> String {
    src.lines().skip_while(|l| l.starts_with("// ")).map(|l| format!("{l}\n")).collect()
}

/// The pendulum's closed form at `phi`, `phi'` (m = 1, g = 9.81, l = 2): the right-hand side
/// `[phi', -g/l sin(phi)]` and the rod's tension `T = m (l phi'^2 + g cos(phi))`, (6.67b, c).
fn pendulum(phi: f64, rate: f64) -> [f64; 3] {
    let (m, g, l) = (1.0, 9.81, 2.0);
    [rate, -g / l * phi.sin(), m * (l * rate * rate + g * phi.cos())]
}

const STATES: [(f64, f64); 3] = [(0.5, 0.0), (-1.2, 0.7), (2.9, -3.1)];

fn check_outputs(stdout: &[u8], what: &str) {
    let text = String::from_utf8(stdout.to_vec()).expect("utf-8");
    let rows: Vec<Vec<f64>> =
        text.lines().map(|l| l.split_whitespace().map(|v| v.parse().expect("a number")).collect()).collect();
    assert_eq!(rows.len(), STATES.len(), "{what}: {text}");
    for (row, (phi, rate)) in rows.iter().zip(STATES) {
        let want = pendulum(phi, rate);
        assert_eq!(row.len(), 3, "{what}: {text}");
        for (x, y) in row.iter().zip(want) {
            assert!(
                (x - y).abs() <= 1e-12 * y.abs().max(1.0),
                "{what} at {phi}, {rate}: {row:?} vs {want:?}"
            );
        }
    }
}

fn compile_c(dir: &Path, src: &str) -> PathBuf {
    std::fs::write(dir.join("main.c"), src).unwrap();
    // C99 for trigraphs (`??/` is a backslash there); warnings are errors, so that a comment
    // opened inside a comment (-Wcomment) or a trigraph (-Wtrigraphs) fails the test
    let out = Command::new("cc")
        .args(["-std=c99", "-Wall", "-Werror", "-O1", "-o"])
        .arg(dir.join("main"))
        .arg(dir.join("main.c"))
        .arg("-lm")
        .output()
        .expect("cc must be installed: this test compiles the generated C");
    assert!(out.status.success(), "cc: {}", String::from_utf8_lossy(&out.stderr));
    dir.join("main")
}

fn compile_rust(dir: &Path, src: &str) -> PathBuf {
    std::fs::write(dir.join("main.rs"), src).unwrap();
    let out = Command::new("rustc")
        .args(["--edition", "2021", "-o"])
        .arg(dir.join("main"))
        .arg(dir.join("main.rs"))
        .output()
        .expect("rustc must be installed: this test compiles the generated Rust");
    assert!(out.status.success(), "rustc: {}", String::from_utf8_lossy(&out.stderr));
    dir.join("main")
}

/// Run `exe` in `dir` (where an injected `touch` would write); its stdout.
fn run_in(dir: &Path, exe: &Path) -> Vec<u8> {
    let out = Command::new(exe).current_dir(dir).output().expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    out.stdout
}

#[test]
fn the_payloads_are_in_the_model_and_run_when_written_raw() {
    let model = motus::model::load(HOSTILE).expect("the hostile model reads");
    assert!(model.name.contains(C_PAYLOAD) && model.source.contains(RUST_PAYLOAD));
    // the old header, `// {name} {source}`, unescaped: the injections compile and run
    let dir = scratch_dir("raw-c");
    let exe = compile_c(&dir, &format!("// pendulum{C_PAYLOAD} rest\nint main(void) {{ return 0; }}\n"));
    run_in(&dir, &exe);
    assert_eq!(markers(&dir), ["PWNED_name"], "the raw C payload runs (the oracle sees injections)");
    let dir = scratch_dir("raw-rust");
    let exe = compile_rust(&dir, &format!("// (6.67b){RUST_PAYLOAD} rest\nfn main() {{}}\n"));
    run_in(&dir, &exe);
    assert_eq!(markers(&dir), ["PWNED_source"], "the raw Rust payload runs (the oracle sees injections)");
}

#[test]
fn generated_c_runs_nothing_from_the_model_and_computes_the_pendulum() {
    let dir = scratch_dir("c");
    let model = hostile_copy(&dir);
    let (code, src, err) = motus(&["codegen", &model, "--lang", "c"]);
    assert_eq!((code, err.as_str()), (0, ""));
    let header: Vec<&str> = src.lines().take_while(|l| l.starts_with("// ")).collect();
    assert_eq!(header.len(), 5, "{src}");
    // in a comment also `*/`, `/*`, `??` and a backslash at the end are neutralised
    let name = NAME_SHOWN.replace("*/ /*", r"*\/ /\*");
    assert_eq!(header[0], format!("// {name} {}", SOURCE_SHOWN.replace(r"??/ \", r"?\?/ \u005c")));
    assert!(
        header[1].contains(r"m\u000a__attribute__((constructor))")
            && header[1].ends_with(r"\u000a\u001b[2J.toml")
    );
    assert_eq!(
        &header[2..],
        ["// y = [phi, phi']", "// p = [m = 1.0, g = 9.81, l = 2.0]", "// reactions = [T]"]
    );
    // below the header, the code is that of the bundled pendulum, byte for byte
    let (_, plain, _) = motus(&["codegen", &example("pendulum-cylindrical.toml"), "--lang", "c"]);
    assert_eq!(body(&src), body(&plain));
    let mut main = format!(
        "{src}\n#include <stdio.h>\nint main(void) {{\n  double p[3] = {{1.0, 9.81, 2.0}}, out[2];\n"
    );
    for (phi, rate) in STATES {
        main.push_str(&format!(
            "  {{ double y[2] = {{{phi:?}, {rate:?}}}; rhs(0.7, y, p, out); printf(\"%.17g %.17g \", out[0], out[1]);\n    reactions(0.7, y, p, out); printf(\"%.17g\\n\", out[0]); }}\n"
        ));
    }
    main.push_str("  return 0;\n}\n");
    let exe = compile_c(&dir, &main);
    check_outputs(&run_in(&dir, &exe), "C");
    assert_eq!(markers(&dir), Vec::<String>::new(), "nothing from the model ran");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn generated_rust_runs_nothing_from_the_model_and_computes_the_pendulum() {
    let dir = scratch_dir("rust");
    let model = hostile_copy(&dir);
    let (code, src, err) = motus(&["codegen", &model, "--lang", "rust"]);
    assert_eq!((code, err.as_str()), (0, ""));
    let header: Vec<&str> = src.lines().take_while(|l| l.starts_with("// ")).collect();
    assert_eq!(header.len(), 5, "{src}");
    let (_, plain, _) = motus(&["codegen", &example("pendulum-cylindrical.toml"), "--lang", "rust"]);
    assert_eq!(body(&src), body(&plain));
    let mut main = format!(
        "{src}\nfn main() {{\n    let p = [1.0, 9.81, 2.0];\n    let (mut out, mut r) = ([0.0; 2], [0.0; 1]);\n"
    );
    for (phi, rate) in STATES {
        main.push_str(&format!(
            "    rhs(0.7, &[{phi:?}, {rate:?}], &p, &mut out);\n    reactions(0.7, &[{phi:?}, {rate:?}], &p, &mut r);\n    println!(\"{{:?}} {{:?}} {{:?}}\", out[0], out[1], r[0]);\n"
        ));
    }
    main.push_str("}\n");
    let exe = compile_rust(&dir, &main);
    check_outputs(&run_in(&dir, &exe), "Rust");
    assert_eq!(markers(&dir), Vec::<String>::new(), "nothing from the model ran");
    let _ = std::fs::remove_dir_all(&dir);
}

/// LaTeX text read as TeX reads it: each `\` must start one of the escapes of a special
/// character, and no special character may stand unescaped; the text it typesets.
fn typeset(latex: &str) -> String {
    const ESCAPES: [(&str, char); 13] = [
        (r"\textbackslash{}", '\\'),
        (r"\textasciicircum{}", '^'),
        (r"\textasciitilde{}", '~'),
        (r"\textless{}", '<'),
        (r"\textgreater{}", '>'),
        (r"\textbar{}", '|'),
        (r"\{", '{'),
        (r"\}", '}'),
        (r"\$", '$'),
        (r"\&", '&'),
        (r"\#", '#'),
        (r"\_", '_'),
        (r"\%", '%'),
    ];
    let mut out = String::new();
    let mut rest = latex;
    while let Some(c) = rest.chars().next() {
        if c == '\\' {
            let (e, ch) = ESCAPES
                .iter()
                .find(|(e, _)| rest.starts_with(e))
                .unwrap_or_else(|| panic!("a control sequence from model text: {rest}"));
            out.push(*ch);
            rest = &rest[e.len()..];
            continue;
        }
        assert!(!"{}$&#^_%~".contains(c) && !c.is_control(), "unescaped {c:?} in {latex}");
        out.push(c);
        rest = &rest[c.len_utf8()..];
    }
    out
}

#[test]
fn latex_has_no_command_from_the_model() {
    let (code, out, err) = motus(&["derive", HOSTILE, "--format", "latex"]);
    assert_eq!((code, err.as_str()), (0, ""));
    for command in [r"\input", r"\write", r"\immediate", r"\openout", r"\catcode", r"\def", "^^"] {
        assert!(!out.contains(command), "{command} in {out}");
    }
    let (title, rest) = out.split_once('\n').expect("a title line");
    let title = title.strip_prefix("% ").expect("the title is a comment");
    assert_eq!(typeset(title), format!("{NAME_SHOWN} {SOURCE_SHOWN}"));
    // the equations are those of the bundled pendulum, and nothing else
    let (_, plain, _) = motus(&["derive", &example("pendulum-cylindrical.toml"), "--format", "latex"]);
    assert_eq!(rest, plain.split_once('\n').unwrap().1);
}

/// Every character a terminal would act on: control characters but newline and tab, and a
/// CR not before a LF.
fn assert_terminal_safe(text: &str, what: &str) {
    for (i, c) in text.char_indices() {
        let crlf = c == '\r' && text[i + 1..].starts_with('\n');
        assert!(!c.is_control() || c == '\n' || c == '\t' || crlf, "{what}: {c:?} at byte {i} of {text}");
    }
}

#[test]
fn no_control_character_reaches_the_terminal() {
    let dir = scratch_dir("terminal");
    let file = hostile_copy(&dir);
    let runs: Vec<Vec<&str>> = vec![
        vec!["derive", HOSTILE],
        vec!["derive", HOSTILE, "--trace"],
        vec!["derive", HOSTILE, "--format", "latex"],
        vec!["derive", HOSTILE, "--format", "json"],
        vec!["derive", &file, "--route", "moment"],
        vec!["simulate", HOSTILE],
        vec!["simulate", &file, "--t-end", "-1"],
        vec!["analyze", HOSTILE],
        vec!["analyze", HOSTILE, "--format", "json"],
        vec!["codegen", &file, "--lang", "c"],
        vec!["codegen", &file, "--lang", "rust"],
        vec!["derive", "tests/data/escape/unknown-symbol.toml"],
        vec!["derive", "tests/data/escape/raw-control.toml"],
        vec!["derive", "tests/data/escape/no such \u{1b}[2J\u{7} file.toml"],
        vec!["simulate", "tests/data/escape/unknown-symbol.toml"],
    ];
    for args in &runs {
        let (_, out, err) = motus(args);
        assert_terminal_safe(&out, &format!("stdout of {args:?}"));
        assert_terminal_safe(&err, &format!("stderr of {args:?}"));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn derive_shows_model_text_escaped_on_one_line() {
    let (code, out, err) = motus(&["derive", HOSTILE, "--trace"]);
    assert_eq!((code, err.as_str()), (0, ""));
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], format!("model: {NAME_SHOWN}"));
    assert_eq!(lines[1], format!("source: {SOURCE_SHOWN}"));
    assert!(
        lines.iter().any(|l| l.starts_with(r"  weight\u001b[2J\u0007\u000aequations of motion:\u000a  phi'' = 0 = (")),
        "{out}"
    );
    assert!(lines.iter().any(|l| l.starts_with(r"  tension\u009b31m\u007f = (")), "{out}");
    // the force name's forged lines are not lines: one heading, the true equation
    assert_eq!(lines.iter().filter(|l| l.starts_with("equations of motion")).count(), 1, "{out}");
    assert!(!lines.contains(&"  phi'' = 0"), "{out}");
    assert!(lines.contains(&"  phi'' = -g*sin(phi)/l"), "{out}");
}

#[test]
fn json_keeps_the_exact_name() {
    // serde escapes C0; DEL and C1 leave the terminal filter as JSON escapes too
    let (code, out, _) = motus(&["derive", HOSTILE, "--format", "json"]);
    assert_eq!(code, 0);
    assert!(out.contains(r"\u009b31m\u007f\u0085"), "{out}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("valid JSON");
    let model = motus::model::load(HOSTILE).unwrap();
    assert_eq!(v["model"], model.name.as_str());
    assert_eq!(v["source"], model.source.as_str());
}

#[test]
fn diagnostics_quote_model_text_escaped() {
    let (code, _, err) = motus(&["derive", "tests/data/escape/unknown-symbol.toml"]);
    assert_eq!(code, 1);
    assert!(
        err.contains(r"unknown symbol `gg` in force `w\u001b]0;owned\u0007\u000a  --> fake.toml:1:1`"),
        "{err}"
    );
    assert!(!err.contains("\n  --> fake.toml"), "a forged location line: {err}");
    // a raw ESC in the file: the TOML error's snippet shows the line, the ESC as text
    let (code, _, err) = motus(&["derive", "tests/data/escape/raw-control.toml"]);
    assert_eq!(code, 1);
    assert!(err.contains(r"raw escape in the file: \u001b[2J\u0007"), "{err}");
    assert!(err.contains("raw-control.toml:1:"), "{err}");
    // a file name in an error that is not a diagnostic of the file
    let (code, _, err) = motus(&["derive", "tests/data/escape/no such \u{1b}[2J\u{7} file.toml"]);
    assert_eq!(code, 1);
    assert!(err.contains(r"no such \u001b[2J\u0007 file.toml"), "{err}");
}
