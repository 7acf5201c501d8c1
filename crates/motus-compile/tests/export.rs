//! Exported Rust and C, compiled by `rustc` and `cc`, against the interpreter at random points.

use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Stdio};

use motus_compile::{CompileError, Inputs, Tape};
use motus_expr::strategy::arb_expr;
use motus_expr::{Expr, Symbol, parse};
use proptest::strategy::{Strategy, ValueTree};
use proptest::test_runner::TestRunner;

/// Every operation of the tape, then random expressions (the same in every run).
fn exprs() -> Vec<Expr> {
    let fixed = [
        "x + y - z*a/x'",
        "-g/l*sin(x) + t",
        "sin(x)*cos(y)*tan(z) + asin(x/4) + acos(y/4) + atan(z)",
        "atan2(y, x) + sinh(z) + cosh(a) + tanh(x')",
        "exp(x/2) + log(y^2 + 1) + abs(z) + sign(a) + sign(x - x) + sign(-y^2)",
        "x^7 + y^-3 + z^(3/2) + a^(1/3) + x^(2/3) + x'^(1/5) + x'^(2/5) + y^(1/4) + z^x + x^100",
        "2*pi*x + sqrt(2) + log(-1)",
        "3",
        "x'",
    ];
    let mut out: Vec<Expr> = fixed.iter().map(|s| parse(s).expect("parses")).collect();
    let mut runner = TestRunner::deterministic();
    let strategy = arb_expr();
    for _ in 0..40 {
        out.push(strategy.new_tree(&mut runner).expect("a tree").current());
    }
    out
}

fn tape() -> Tape {
    let s = Symbol::new;
    let inputs = Inputs::new(
        s("t"),
        vec![s("x"), Symbol::with_order("x", 1), s("y"), s("z")],
        vec![s("a"), s("g"), s("l")],
    );
    Tape::compile(&exprs(), &inputs).expect("compiles")
}

/// Random points `t, y…, p…`, one a line (a small LCG: the same points in every run).
fn points(tape: &Tape, n: usize) -> Vec<Vec<f64>> {
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) * 6.0 - 3.0
    };
    (0..n).map(|_| (0..1 + tape.n_states() + tape.n_parameters()).map(|_| next()).collect()).collect()
}

fn scratch_dir(tag: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("export-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch directory");
    dir
}

/// Fails the test when `tool` is not on PATH: a check that needs a compiler must not pass
/// without one (.ci/run installs `cc`; `rustc` comes with the toolchain).
fn require_tool(tool: &str) {
    if let Err(e) = Command::new(tool).arg("--version").output() {
        panic!(
            "`{tool}` is needed by this test and could not be run ({e}): install it (e.g. `apt-get install gcc` for cc)"
        );
    }
}

fn run(command: &mut Command, stdin: &str) -> String {
    let mut child =
        command.stdin(Stdio::piped()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().expect("spawn");
    child.stdin.take().expect("stdin").write_all(stdin.as_bytes()).expect("write");
    let out = child.wait_with_output().expect("run");
    assert!(
        out.status.success(),
        "{command:?} failed:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8")
}

/// The program's lines against the interpreter: the same operations in the same order, so
/// the values agree to rounding (the math libraries may differ in the last bit) and are
/// defined at the same points.
#[track_caller]
fn compare(tape: &Tape, points: &[Vec<f64>], output: &str, language: &str) {
    let lines: Vec<&str> = output.lines().collect();
    assert_eq!(lines.len(), points.len(), "{language} printed {output}");
    let (ny, np) = (tape.n_states(), tape.n_parameters());
    let mut out = vec![0.0; tape.n_outputs()];
    let exprs = exprs();
    for (point, line) in points.iter().zip(lines) {
        tape.eval(point[0], &point[1..1 + ny], &point[1 + ny..1 + ny + np], &mut out);
        let got: Vec<f64> = line
            .split_whitespace()
            .map(|s| if s.contains("nan") { f64::NAN } else { s.parse().expect("a number") })
            .collect();
        assert_eq!(got.len(), out.len(), "{language}: {line}");
        for (k, (g, v)) in got.iter().zip(&out).enumerate() {
            let agree =
                if v.is_finite() { (g - v).abs() <= 1e-12 * v.abs().max(1e-300) } else { !g.is_finite() };
            assert!(
                agree,
                "{language}: output {k} ({}) at {point:?} is {g}, the interpreter says {v}",
                exprs[k]
            );
        }
    }
}

fn stdin_of(points: &[Vec<f64>]) -> String {
    points.iter().map(|p| p.iter().map(|v| format!("{v:?}")).collect::<Vec<_>>().join(" ") + "\n").collect()
}

#[test]
fn exported_rust_compiles_and_agrees() {
    require_tool("rustc");
    let tape = tape();
    let (ny, no) = (tape.n_states(), tape.n_outputs());
    let mut src = tape.to_rust("rhs").expect("exports");
    src.push_str(&format!(
        r#"
fn main() {{
    use std::io::BufRead;
    for line in std::io::stdin().lock().lines() {{
        let v: Vec<f64> = line.unwrap().split_whitespace().map(|s| s.parse().unwrap()).collect();
        let mut out = [0.0; {no}];
        rhs(v[0], &v[1..{y_end}], &v[{y_end}..], &mut out);
        let text: Vec<String> = out.iter().map(|x| format!("{{x:?}}")).collect();
        println!("{{}}", text.join(" "));
    }}
}}
"#,
        y_end = 1 + ny
    ));
    let dir = scratch_dir("rust");
    let (file, exe) = (dir.join("rhs.rs"), dir.join("rhs"));
    std::fs::write(&file, &src).expect("write Rust");
    run(
        Command::new("rustc").args(["--edition", "2024", "-O", "-D", "warnings", "-o"]).arg(&exe).arg(&file),
        "",
    );
    let points = points(&tape, 50);
    compare(&tape, &points, &run(&mut Command::new(&exe), &stdin_of(&points)), "Rust");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn exported_c_compiles_and_agrees() {
    require_tool("cc");
    let tape = tape();
    let (ny, np, no) = (tape.n_states(), tape.n_parameters(), tape.n_outputs());
    let mut src = tape.to_c("rhs").expect("exports");
    src.push_str(&format!(
        r#"
#include <stdio.h>

int main(void) {{
    double in[{n_in}], out[{no}];
    for (;;) {{
        for (int i = 0; i < {n_in}; i++)
            if (scanf("%lf", &in[i]) != 1) return 0;
        rhs(in[0], in + 1, in + {p_start}, out);
        for (int k = 0; k < {no}; k++) printf("%.17g%c", out[k], k + 1 < {no} ? ' ' : '\n');
    }}
}}
"#,
        n_in = 1 + ny + np,
        p_start = 1 + ny
    ));
    let dir = scratch_dir("c");
    let (file, exe) = (dir.join("rhs.c"), dir.join("rhs"));
    std::fs::write(&file, &src).expect("write C");
    run(
        Command::new("cc").args(["-O2", "-Wall", "-Wextra", "-Werror", "-o"]).arg(&exe).arg(&file).arg("-lm"),
        "",
    );
    let points = points(&tape, 50);
    compare(&tape, &points, &run(&mut Command::new(&exe), &stdin_of(&points)), "C");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn exported_code_reads_as_the_tape() {
    let s = Symbol::new;
    let inputs = Inputs::new(s("t"), vec![s("theta"), Symbol::with_order("theta", 1)], vec![s("g"), s("l")]);
    let tape =
        Tape::compile(&[parse("theta'").unwrap(), parse("-g/l*sin(theta)").unwrap()], &inputs).unwrap();
    let rust = tape.to_rust("pendulum").unwrap();
    let expected = "\
/// Generated by motus from a tape of 4 instructions: 2 outputs of t = t, y = [theta, theta'], p = [g, l].
#[allow(clippy::all)]
pub fn pendulum(t: f64, y: &[f64], p: &[f64], out: &mut [f64]) {
    assert!(y.len() == 2 && p.len() == 2 && out.len() == 2, \"pendulum: expected 2 states, 2 parameters and 2 outputs\");
    let _ = t;
    let p0 = p[0]; // g
    let p1 = p[1]; // l
    let v0 = p0 / p1;
    let v1 = -v0;
    let y0 = y[0]; // theta
    let v2 = y0.sin();
    let v3 = v2 * v1;
    let y1 = y[1]; // theta'
    out[0] = y1;
    out[1] = v3;
}
";
    assert_eq!(rust, expected);
    let c = tape.to_c("pendulum").unwrap();
    assert!(c.starts_with("#include <math.h>\n"), "{c}");
    assert!(
        c.contains(
            "void pendulum(double t, const double *y, const double *p, double *out) {\n    (void)t;\n"
        ),
        "{c}"
    );
    assert!(c.contains("    const double v2 = sin(y0);\n"), "{c}");
    assert_eq!(tape.to_c("2fast"), Err(CompileError::InvalidName("2fast".to_owned())));
}
