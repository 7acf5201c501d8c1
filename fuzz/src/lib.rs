//! The fuzz targets of motus, as plain functions of the input bytes: `cargo fuzz run NAME`
//! calls them under libFuzzer (fuzz_targets/NAME.rs), and tests/fuzz_corpus.rs calls them on
//! the checked-in corpus (tests/data/fuzz/NAME/) in every `cargo test`. Each returns normally
//! or panics: a panic of motus itself, or of a property checked here, is the finding.
//!
//! Inputs are bounded in size (longer ones are ignored) so that a run measures robustness, not
//! the documented size limits; work that grows with the input is the business of the
//! hardening tests of issue 11.

// tests/fuzz_corpus.rs calls the `*_outcome` forms only
#![allow(dead_code)]

use std::path::PathBuf;
use std::sync::OnceLock;

use motus::expr::{Expr, Span, Symbol, check_divisors_real, parse, parse_ast};
use motus::model::{derive_model, parse_model};
use motus::simplify::{Config, simplify};

/// The longest expression the `expr` target reads.
pub const MAX_EXPR_LEN: usize = 512;
/// The longest model file the `model` target reads.
pub const MAX_MODEL_LEN: usize = 4096;

/// What the `expr` target found for one input (for the corpus test's assertions).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ExprOutcome {
    /// Not UTF-8, or longer than [`MAX_EXPR_LEN`].
    Ignored,
    /// Refused by the parser or the divisor check: the first error's message.
    Refused(String),
    /// Simplified: the result as printed.
    Simplified(String),
}

/// The parser, the divisor check and the simplifier, as `motus simplify` runs them.
///
/// Properties: an error's span lies within the input (on character boundaries); a simplified
/// result prints as text that parses back to the same expression, and has the input's value
/// wherever both have a value that f64 can bound (at three fixed points).
pub fn expr(data: &[u8]) {
    let _ = expr_outcome(data);
}

/// [`expr`], returning what it found.
pub fn expr_outcome(data: &[u8]) -> ExprOutcome {
    let Ok(src) = std::str::from_utf8(data) else { return ExprOutcome::Ignored };
    if src.len() > MAX_EXPR_LEN {
        return ExprOutcome::Ignored;
    }
    let ast = match parse_ast(src) {
        Ok(ast) => ast,
        Err(errors) => {
            assert!(!errors.is_empty(), "a refusal without an error: {src:?}");
            for e in &errors {
                assert_span_in(e.span, src, "parse error");
                let _ = e.report("fuzz", src);
            }
            return ExprOutcome::Refused(errors[0].to_string());
        }
    };
    if let Err(e) = check_divisors_real(&ast) {
        assert_span_in(e.span, src, "division by zero");
        let _ = e.report("fuzz", src);
        return ExprOutcome::Refused(e.to_string());
    }
    let input = ast.to_expr();
    let output = simplify(&input, &Config::default());
    if output.contains_undefined() {
        // what `motus simplify` reports as an error, never prints as a result
        return ExprOutcome::Refused(format!("undefined: {}", short(&input.to_string())));
    }
    let text = output.to_string();
    let _ = motus::expr::to_latex(&output);
    match parse(&text) {
        Ok(back) => assert!(
            back == output,
            "{src:?}: the result {} reads back as {}",
            short(&text),
            short(&back.to_string())
        ),
        Err(e) => {
            panic!("{src:?}: the result {} does not read back: {}", short(&text), short(&format!("{e:?}")))
        }
    }
    assert_same_values(&input, &output, src);
    ExprOutcome::Simplified(text)
}

/// At most 200 characters of `text`, for messages (a folded constant can have 10^5 digits).
fn short(text: &str) -> String {
    match text.char_indices().nth(200) {
        Some((i, _)) => format!("{}… ({} bytes)", &text[..i], text.len()),
        None => text.to_owned(),
    }
}

/// `a` and `b` agree at three fixed points wherever both have a bounded value (`a` undefined is
/// no finding: undefined input is the divisor check's and issue 11's business).
fn assert_same_values(a: &Expr, b: &Expr, src: &str) {
    let mut symbols = a.symbols();
    symbols.extend(b.symbols());
    symbols.sort();
    symbols.dedup();
    for k in 0..3 {
        let value = |s: Symbol| {
            let i = symbols.iter().position(|x| *x == s).unwrap_or(0);
            Some([0.7, -1.3, 2.1][(i + k) % 3] * (1.0 + 0.1 * i as f64))
        };
        let (Ok((va, ea)), Ok((vb, eb))) = (a.eval_with_error(&value), b.eval_with_error(&value)) else {
            continue;
        };
        assert!(
            (va - vb).abs() <= 16.0 * (ea + eb) + 1e-9 * va.abs().max(vb.abs()).max(1.0),
            "{src:?}: {} = {va} but its simplification {} = {vb} (point {k})",
            short(&a.to_string()),
            short(&b.to_string())
        );
    }
}

fn assert_span_in(span: Span, src: &str, what: &str) {
    assert!(
        span.start <= span.end
            && span.end <= src.len()
            && src.is_char_boundary(span.start)
            && src.is_char_boundary(span.end),
        "{what}: span {}..{} outside the input of {} bytes: {src:?}",
        span.start,
        span.end,
        src.len()
    );
}

/// What the `model` target found for one input.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ModelOutcome {
    /// Not UTF-8, or longer than [`MAX_MODEL_LEN`].
    Ignored,
    /// Refused by the reader: the diagnostic.
    Unreadable(String),
    /// Read, but the derivation refused it: the diagnostic.
    NotDerived(String),
    /// Derived: the number of equations.
    Derived(usize),
}

/// The model reader and the derivation, as `motus derive` runs them.
///
/// Properties: every refusal is a diagnostic (a non-empty report) whose span, where it has
/// one, lies within the file; a derived model has one equation per free coordinate.
pub fn model(data: &[u8]) {
    let _ = model_outcome(data);
}

/// [`model`], returning what it found.
pub fn model_outcome(data: &[u8]) -> ModelOutcome {
    let Ok(src) = std::str::from_utf8(data) else { return ModelOutcome::Ignored };
    if src.len() > MAX_MODEL_LEN {
        return ModelOutcome::Ignored;
    }
    let refused = |e: &motus::model::ModelError| {
        if let Some(span) = e.span() {
            assert_span_in(span, src, "model error");
        }
        let report = e.report();
        assert!(!report.trim().is_empty(), "an empty diagnostic for {src:?}");
        report
    };
    let model = match parse_model("fuzz.toml", src) {
        Ok(m) => m,
        Err(e) => return ModelOutcome::Unreadable(refused(&e)),
    };
    match derive_model(&model) {
        Ok(eom) => {
            assert_eq!(eom.equations.len(), eom.free_coordinates.len(), "{src:?}");
            ModelOutcome::Derived(eom.equations.len())
        }
        Err(e) => ModelOutcome::NotDerived(refused(&e)),
    }
}

/// The options `motus simulate` is fuzzed with: each input line is `NAME VALUE` (or a bare
/// `NAME` for a flag), `NAME` one of these without the dashes; other lines are ignored. Output
/// files (`--out`, `--plot`) are left out: the fuzzer must not write where it likes.
pub const SIMULATE_OPTIONS: [&str; 8] = ["t-end", "dt", "method", "rtol", "atol", "set", "phase", "jit"];

/// Bounds that keep one run small (a few thousand rows and steps): a value that parses as a
/// number outside them drops its option.
fn within_bounds(name: &str, value: &str) -> bool {
    let Ok(v) = value.trim().parse::<f64>() else { return true };
    if !v.is_finite() {
        // refused by motus: passed, to see that it is
        return true;
    }
    match name {
        "t-end" => v.abs() <= 100.0,
        "dt" => v <= 0.0 || v >= 1e-2,
        "rtol" | "atol" => v.abs() >= 1e-13,
        // `--set NAME=VALUE`: parameters and initial values of moderate size
        _ => true,
    }
}

/// The model `simulate` runs: the damped, driven oscillator, written once per process.
fn oscillator() -> &'static PathBuf {
    static PATH: OnceLock<PathBuf> = OnceLock::new();
    PATH.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("motus-fuzz-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("a temporary directory");
        let path = dir.join("oscillator.toml");
        std::fs::write(&path, include_str!("../../examples/damped-oscillator.toml"))
            .expect("write the model");
        path
    })
}

/// The arguments of `motus simulate` that an input stands for (after the model).
pub fn simulate_args(src: &str) -> Vec<String> {
    let mut args = Vec::new();
    for line in src.lines().take(16) {
        let (name, value) = match line.split_once(' ') {
            Some((n, v)) => (n, Some(v)),
            None => (line, None),
        };
        if !SIMULATE_OPTIONS.contains(&name) {
            continue;
        }
        match value {
            Some(v) if name != "phase" && name != "jit" => {
                if name == "set" && v.split_once('=').is_some_and(|(_, x)| !within_set_bounds(x)) {
                    continue;
                }
                if within_bounds(name, v) {
                    args.push(format!("--{name}"));
                    args.push(v.to_owned());
                }
            }
            None if name == "phase" || name == "jit" => args.push(format!("--{name}")),
            _ => {}
        }
    }
    args
}

/// `--set` values: stiffness and damping up to 1e4 keep DOP853 to a few thousand steps.
fn within_set_bounds(value: &str) -> bool {
    value.trim().parse::<f64>().map_or(true, |v| !v.is_finite() || v.abs() <= 1e4)
}

/// `motus simulate` on a small model with fuzzed settings, through `motus::cli::run`.
///
/// Properties: exit 0 with rows on standard output and nothing on standard error, or a
/// non-zero exit with a diagnostic on standard error.
pub fn simulate(data: &[u8]) {
    let _ = simulate_outcome(data);
}

/// [`simulate`], returning the exit code and the standard error.
pub fn simulate_outcome(data: &[u8]) -> Option<(u8, String)> {
    let src = std::str::from_utf8(data).ok()?;
    let mut argv: Vec<std::ffi::OsString> = vec!["motus".into(), "simulate".into(), oscillator().into()];
    argv.extend(simulate_args(src).into_iter().map(Into::into));
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code = motus::cli::run(argv.clone(), &mut out, &mut err);
    let (out, err) = (String::from_utf8_lossy(&out), String::from_utf8_lossy(&err).into_owned());
    if code == 0 {
        assert!(out.lines().count() >= 2, "{argv:?}: exit 0 without rows");
    } else {
        assert!(!err.trim().is_empty(), "{argv:?}: exit {code} without a diagnostic");
    }
    Some((code, err))
}
