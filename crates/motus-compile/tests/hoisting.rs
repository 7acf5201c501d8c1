//! Hoisting and sharing (issue 16, item 2): the tape computes the values of the parameters only
//! (`sin(lambda)`, `g/l`) in a prelude, once per parameter values, and every common
//! subexpression once. Neither may change a bit: against `TapeBuilder::unoptimised` (every
//! occurrence computed again, every instruction at every call; the same operations otherwise),
//! on random expressions, in the interpreter, bound to parameters, in native code (feature
//! `jit`) and in the exported C and Rust, whose `_prelude` and `_cached` functions give the
//! bits of the whole function.
//! (The optimised builder is `TapeBuilder::without_angle_differences`: that rewrite changes
//! bits, within the bound tests/angle_differences.rs checks.)

use std::collections::HashSet;
use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

use motus_compile::{CompileError, Inputs, Op, Tape, TapeBuilder};
use motus_expr::strategy::arb_expr;
use motus_expr::{Expr, Symbol, parse};
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::TestRunner;

/// The symbols of `arb_expr` as inputs: `x, x', y` states, `z` and `a` parameters, so that
/// random expressions have parameter-only parts to hoist.
fn inputs() -> Inputs {
    let s = Symbol::new;
    Inputs::new(s("t"), vec![s("x"), Symbol::with_order("x", 1), s("y")], vec![s("z"), s("a")])
}

/// The random expressions, then combinations of them that share whole subexpressions across
/// outputs: `e0 * e1 + sin(e0)`, `e1 - e0^2`.
fn with_shared(exprs: &[Expr]) -> Vec<Expr> {
    let mut out = exprs.to_vec();
    for pair in exprs.windows(2) {
        let (e0, e1) = (pair[0].clone(), pair[1].clone());
        out.push(Expr::add(vec![Expr::mul(vec![e0.clone(), e1.clone()]), Expr::sin(e0.clone())]));
        out.push(Expr::add(vec![e1, Expr::mul(vec![Expr::int(-1), Expr::powi(e0, 2)])]));
    }
    out
}

/// Both tapes of `exprs`, or `None` for a constant beyond `f64` (no tape either way).
fn tapes(exprs: &[Expr]) -> Option<(Tape, Tape)> {
    let build = |mut b: TapeBuilder| -> Result<Tape, CompileError> {
        let values = exprs.iter().map(|e| b.expr(e, "output")).collect::<Result<Vec<_>, CompileError>>()?;
        b.tape(&values)
    };
    match (
        build(TapeBuilder::without_angle_differences(inputs()).unwrap()),
        build(TapeBuilder::unoptimised(inputs()).unwrap()),
    ) {
        (Ok(optimised), Ok(reference)) => Some((optimised, reference)),
        (Err(CompileError::OutOfRange(_)), Err(CompileError::OutOfRange(_))) => None,
        (a, b) => panic!("the builders disagree: {:?} against {:?}", a.err(), b.err()),
    }
}

fn point() -> impl Strategy<Value = ([f64; 3], [f64; 2])> {
    (prop::array::uniform3(-3.0f64..3.0), prop::array::uniform2(-3.0f64..3.0))
}

fn same(u: f64, v: f64) -> bool {
    u.to_bits() == v.to_bits() || (u.is_nan() && v.is_nan())
}

/// No instruction of the per-call code reads parameters and constants only: each has an
/// operand that is the time, a state, or a per-call value.
fn body_is_per_call_only(tape: &Tape) -> bool {
    let per_call: HashSet<u32> =
        (0..=tape.n_states() as u32).chain(tape.instructions().iter().map(|i| i.dst)).collect();
    tape.instructions()
        .iter()
        .all(|i| per_call.contains(&i.a) || (i.op.arity() == 2 && per_call.contains(&i.b)))
}

/// The optimised tape gives the unoptimised one's bits (NaN for NaN), called directly and
/// bound to its parameters, with a smaller or equal number of instructions, a prelude of its
/// own and nothing parameter-only left in its per-call code. Counted: at least 60% of the cases
/// compared, and a prelude in at least a fifth of them.
#[test]
fn hoisted_and_shared_tapes_give_the_unoptimised_bits() {
    let (compared, skipped, hoisted) = (AtomicUsize::new(0), AtomicUsize::new(0), AtomicUsize::new(0));
    let config = ProptestConfig { cases: 384, ..ProptestConfig::default() };
    let strategy = (prop::collection::vec(arb_expr(), 1..6), prop::collection::vec(point(), 6));
    let result = TestRunner::new(config).run(&strategy, |(exprs, points)| {
        let exprs = with_shared(&exprs);
        let Some((optimised, reference)) = tapes(&exprs) else {
            skipped.fetch_add(1, Relaxed);
            return Ok(());
        };
        prop_assert!(reference.prelude().is_empty());
        prop_assert!(optimised.all_instructions().count() <= reference.instructions().len());
        prop_assert!(body_is_per_call_only(&optimised), "{optimised}");
        if !optimised.prelude().is_empty() {
            hoisted.fetch_add(1, Relaxed);
        }
        let n = exprs.len();
        let (mut a, mut b, mut c) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut bound = optimised.bind(&[0.0, 0.0]).expect("two parameters");
        for (y, p) in points {
            reference.eval(0.0, &y, &p, &mut a);
            optimised.eval(0.0, &y, &p, &mut b);
            bound.set_parameters(&p).expect("two parameters");
            bound.call(0.0, &y, &mut c);
            for k in 0..n {
                prop_assert!(
                    same(a[k], b[k]) && same(a[k], c[k]),
                    "{} at {y:?}, p = {p:?}: unoptimised {}, optimised {}, bound {}\n{optimised}",
                    exprs[k],
                    a[k],
                    b[k],
                    c[k]
                );
            }
        }
        compared.fetch_add(1, Relaxed);
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    let (c, s, h) = (compared.load(Relaxed), skipped.load(Relaxed), hoisted.load(Relaxed));
    eprintln!("hoisted against unoptimised: {} tapes, {c} compared ({h} with a prelude), {s} skipped", c + s);
    assert!(c * 10 >= (c + s) * 6, "only {c} of {} tapes compared", c + s);
    assert!(h * 5 >= c, "only {h} of {c} tapes had a prelude");
}

/// Native code of the optimised tape, whole and bound (prelude once, body per call), gives the
/// unoptimised interpreter's bits.
#[cfg(feature = "jit")]
#[test]
fn native_hoisted_code_gives_the_unoptimised_bits() {
    let (compared, skipped) = (AtomicUsize::new(0), AtomicUsize::new(0));
    let config = ProptestConfig { cases: 96, ..ProptestConfig::default() };
    let strategy = (prop::collection::vec(arb_expr(), 1..6), prop::collection::vec(point(), 6));
    let result = TestRunner::new(config).run(&strategy, |(exprs, points)| {
        let exprs = with_shared(&exprs);
        let Some((optimised, reference)) = tapes(&exprs) else {
            skipped.fetch_add(1, Relaxed);
            return Ok(());
        };
        let whole = optimised.jit().expect("native code");
        let mut bound = optimised.jit().expect("native code").bind(&[0.0, 0.0]).expect("two parameters");
        let n = exprs.len();
        let (mut a, mut b, mut c) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for (y, p) in points {
            reference.eval(0.0, &y, &p, &mut a);
            whole.eval(0.0, &y, &p, &mut b);
            bound.set_parameters(&p).expect("two parameters");
            bound.call(0.0, &y, &mut c);
            for k in 0..n {
                prop_assert!(
                    same(a[k], b[k]) && same(a[k], c[k]),
                    "{} at {y:?}, p = {p:?}: unoptimised {}, jit {}, bound jit {}",
                    exprs[k],
                    a[k],
                    b[k],
                    c[k]
                );
            }
        }
        compared.fetch_add(1, Relaxed);
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    let (c, s) = (compared.load(Relaxed), skipped.load(Relaxed));
    eprintln!("native hoisted against unoptimised: {} tapes, {c} compared, {s} skipped", c + s);
    assert!(c * 10 >= (c + s) * 6, "only {c} of {} tapes compared", c + s);
}

/// The pendulum (6.67b), `phi'' = -g/l*sin(phi)`: `-(g/l)` is the prelude, the per-call code one
/// `sin` and one product; the unoptimised tape computes the quotient at every call.
#[test]
fn the_pendulum_divides_once_per_parameter_values() {
    let s = Symbol::new;
    let inputs = Inputs::new(s("t"), vec![s("phi"), Symbol::with_order("phi", 1)], vec![s("g"), s("l")]);
    let exprs = [parse("phi'").unwrap(), parse("-g/l*sin(phi)").unwrap(), parse("sin(phi)^2*g/l").unwrap()];
    let build = |mut b: TapeBuilder| {
        let values: Vec<_> = exprs.iter().map(|e| b.expr(e, "output").unwrap()).collect();
        b.tape(&values).unwrap()
    };
    let optimised = build(TapeBuilder::new(inputs.clone()).unwrap());
    let reference = build(TapeBuilder::unoptimised(inputs).unwrap());
    let ops = |tape: &Tape, prelude: bool| -> Vec<Op> {
        let list = if prelude { tape.prelude() } else { tape.instructions() };
        list.iter().map(|i| i.op).collect()
    };
    assert_eq!(ops(&optimised, true), [Op::Div, Op::Neg], "{optimised}");
    assert_eq!(ops(&optimised, false), [Op::Sin, Op::Mul, Op::Mul, Op::Mul], "{optimised}");
    assert_eq!(optimised.count(Op::Sin), 1);
    assert!(reference.prelude().is_empty());
    // one `sin` per occurrence (the square multiplies its one base by itself)
    assert_eq!(reference.count(Op::Sin), 2, "{reference}");
    assert_eq!(reference.count(Op::Div), 2, "{reference}");
}

/// Random tapes (the same in every run) with parameter-only parts, and points.
fn export_case() -> (Tape, Vec<Vec<f64>>) {
    let mut exprs: Vec<Expr> =
        ["-g/l*sin(x) + t*cos(a)", "sin(a)*cos(a)*x'^2 - sqrt(g*l)*y", "g/l", "3", "y"]
            .iter()
            .map(|s| parse(s).unwrap())
            .collect();
    let mut runner = TestRunner::deterministic();
    for _ in 0..24 {
        exprs.push(arb_expr().new_tree(&mut runner).unwrap().current());
    }
    let s = Symbol::new;
    let inputs = Inputs::new(
        s("t"),
        vec![s("x"), Symbol::with_order("x", 1), s("y"), s("z")],
        vec![s("a"), s("g"), s("l")],
    );
    let tape = Tape::compile(&exprs, &inputs).expect("compiles");
    assert!(tape.prelude().len() >= 5, "{tape}");
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = move || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) * 6.0 - 3.0
    };
    let points =
        (0..40).map(|_| (0..1 + tape.n_states() + tape.n_parameters()).map(|_| next()).collect()).collect();
    (tape, points)
}

fn scratch_dir(tag: &str) -> PathBuf {
    let dir =
        PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("hoisting-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch directory");
    dir
}

/// Runs `command` with `stdin`, its standard output; fails (never skips) when the tool is missing.
fn run(command: &mut Command, stdin: &str) -> String {
    let mut child = command
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("{command:?}: {e} (the test needs this tool)"));
    child.stdin.take().expect("stdin").write_all(stdin.as_bytes()).expect("write stdin");
    let output = child.wait_with_output().expect("runs");
    assert!(output.status.success(), "{command:?}: {}", String::from_utf8_lossy(&output.stderr));
    String::from_utf8(output.stdout).expect("utf-8")
}

fn stdin_of(points: &[Vec<f64>]) -> String {
    points.iter().map(|p| p.iter().map(|v| format!("{v:?}")).collect::<Vec<_>>().join(" ") + "\n").collect()
}

/// Each output line is the whole function's outputs, then the cached ones: the same bits
/// (printed exactly), and for Rust, whose `f64` functions are the interpreter's, its bits too.
fn check_lines(tape: &Tape, points: &[Vec<f64>], output: &str, language: &str, exact_to_interpreter: bool) {
    let lines: Vec<&str> = output.lines().collect();
    assert_eq!(lines.len(), points.len(), "{language}: one line per point");
    let (ny, no) = (tape.n_states(), tape.n_outputs());
    for (line, point) in lines.iter().zip(points) {
        let values: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(values.len(), 2 * no, "{language}: {line}");
        assert_eq!(values[..no], values[no..], "{language} at {point:?}: whole against cached");
        if exact_to_interpreter {
            let mut out = vec![0.0; no];
            tape.eval(point[0], &point[1..1 + ny], &point[1 + ny..], &mut out);
            for (got, want) in values[..no].iter().zip(&out) {
                let got: f64 = got.parse().expect("a number");
                assert!(same(got, *want), "{language} at {point:?}: {got} against the interpreter's {want}");
            }
        }
    }
}

#[test]
fn exported_c_prelude_and_cached_give_the_whole_functions_bits() {
    let (tape, points) = export_case();
    let (ny, np, no) = (tape.n_states(), tape.n_parameters(), tape.n_outputs());
    let mut src = tape.to_c_with_prelude("rhs").expect("exports");
    // the per-call function reads the prelude's values: no parameter quotient is left in it
    let cached = &src[src.find("void rhs_cached").expect("rhs_cached")..];
    assert!(!cached.contains("p1 / p2") && !cached.contains("sin(p0)"), "{cached}");
    src.push_str(&format!(
        r#"
#include <stdio.h>

int main(void) {{
    double in[{n_in}], out[{no}], cache[RHS_CACHE_LEN];
    for (;;) {{
        for (int i = 0; i < {n_in}; i++)
            if (scanf("%lf", &in[i]) != 1) return 0;
        rhs(in[0], in + 1, in + {p_start}, out);
        for (int k = 0; k < {no}; k++) printf("%.17g ", out[k]);
        rhs_prelude(in + {p_start}, cache);
        rhs_cached(in[0], in + 1, in + {p_start}, cache, out);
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
    check_lines(&tape, &points, &run(&mut Command::new(&exe), &stdin_of(&points)), "C", false);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn exported_rust_prelude_and_cached_give_the_interpreters_bits() {
    let (tape, points) = export_case();
    let (ny, no) = (tape.n_states(), tape.n_outputs());
    let mut src = tape.to_rust_with_prelude("rhs").expect("exports");
    src.push_str(&format!(
        r#"
fn main() {{
    use std::io::BufRead;
    let mut cache = [0.0; RHS_CACHE_LEN];
    for line in std::io::stdin().lock().lines() {{
        let v: Vec<f64> = line.unwrap().split_whitespace().map(|s| s.parse().unwrap()).collect();
        let (mut whole, mut cached) = ([0.0; {no}], [0.0; {no}]);
        rhs(v[0], &v[1..{y_end}], &v[{y_end}..], &mut whole);
        rhs_prelude(&v[{y_end}..], &mut cache);
        rhs_cached(v[0], &v[1..{y_end}], &v[{y_end}..], &cache, &mut cached);
        let text: Vec<String> = whole.iter().chain(&cached).map(|x| format!("{{x:?}}")).collect();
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
    check_lines(&tape, &points, &run(&mut Command::new(&exe), &stdin_of(&points)), "Rust", true);
    std::fs::remove_dir_all(&dir).ok();
}
